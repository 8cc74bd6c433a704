"""The camera seen from the scene: where a point lands on the film, and how much it adds there.

A camera measures each pixel j as the filtered mean of the radiance arriving through the film,

    I_j = ∫ h_j(x_film) L(ray(x_film)) dA_film,

with the film measured in pixel units (a pixel has area 1) and h_j the pixel's filter (the box:
1 inside the pixel). Write the same integral over directions leaving the pinhole: a film point
at (p_x, p_y) on the plane z = 1 sees the direction ω with cos θ = ω_z, and the patch of that
plane under dω has area dω / cos³θ; one pixel covers a_px of the plane, so dA_film =
dω / (a_px cos³θ). Over area on a surface point x seen along ω at distance d, dω =
|cos θ_x| dA(x) / d². Hence the sensor's importance, the weight a unit of radiance leaving x
toward the pinhole carries into the film position it projects to:

    W = 1 / (a_px · cos³θ · d²)     (times the surface's own |cos θ_x|, which the caller adds).

A particle tracer (integrators/ptracer.py) estimates I_j by carrying light from the emitters to
points x and adding (splatting) β·f·|cos θ_x|·W into the pixels whose filter covers x's film
position (films/splatting.py). A thin lens (sensors/thinlens.py) gives the same W, with θ and d
measured from a point drawn uniformly on the lens and the film position of the point where
that ray meets the plane in focus: the uniform lens density cancels against the lens's own
1/(πR²) in W.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class SensorConnection:
    """The camera as seen from m scene points.

    film_x, film_y: (m,) float64 where each lands on the whole film, in pixels (0 at the
    top-left corner of pixel (0, 0) of the full film, before the crop window); to_camera: (3, m)
    float32 unit direction from the point toward the lens point; distance: (m,) float32 from
    the point to where camera rays start along that line (the near-clip plane), for the shadow
    ray; target: (3, m) float32 that start point; importance: (m,) float32, W above (0 where
    the point is behind the camera, outside the film or outside the clip range).
    """

    film_x: np.ndarray
    film_y: np.ndarray
    to_camera: np.ndarray
    distance: np.ndarray
    target: np.ndarray
    importance: np.ndarray


def projective_connection(camera, x: np.ndarray, lens: np.ndarray | None,
                          infinite: bool = False) -> SensorConnection:
    """Connect points x (3, m) to a pinhole (lens None) or to lens points `lens` (3, m) world
    offsets from the camera's position (a thin lens focused at `camera.focus_distance`).

    infinite: x holds unit directions toward points at infinity (an environment seen by the
    camera); then W has no 1/d² (it is per steradian at the camera) and distance is ∞.
    """
    R = camera._rotation.astype(np.float64)               # columns: left, up, forward
    x = np.asarray(x, np.float64)
    m = x.shape[1]
    lens_w = np.zeros((3, m)) if lens is None else np.asarray(lens, np.float64)
    start = camera.to_world[:3, 3:4] + lens_w
    v = x if infinite else x - start
    local = R.T @ v                                       # camera space: +z forward, +x left
    dist = np.sqrt((local * local).sum(0))
    with np.errstate(divide="ignore", invalid="ignore"):
        d_local = local / dist
        cos = d_local[2]
        ahead = cos > 0
        if lens is None:
            plane = local[:2] / local[2]
        else:
            # the ray from the lens point meets the plane in focus at focus_point; the film
            # position is the pinhole projection of that point (sensors/thinlens.py)
            a = R.T @ lens_w
            plane = (a[:2] + local[:2] * (camera.focus_distance / local[2])) / camera.focus_distance
        # invert `generate_rays`: plane x = (1 − 2 s_x)·tan(fov_x/2), y = (1 − 2 s_y)·tan/aspect
        tan_x = camera.tan_half_x
        sx = 0.5 * (1 - plane[0] / tan_x)
        sy = 0.5 * (1 - plane[1] * camera.aspect / tan_x)
    W, H = camera.full_width, camera.full_height
    fx = (sx - camera.principal_point[0]) * W
    fy = (sy - camera.principal_point[1]) * H
    on_film = ahead & (fx >= 0) & (fx <= W) & (fy >= 0) & (fy <= H)
    if not infinite:
        # camera rays start on the near-clip plane and end at far_clip
        on_film &= (local[2] >= camera.near_clip) & (local[2] <= camera.far_clip)
    # the area of one pixel on the plane z = 1
    a_px = (2 * tan_x / W) * (2 * tan_x / camera.aspect / H)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        W_e = 1.0 / (a_px * cos ** 3 * (1.0 if infinite else dist * dist))
        to_camera = -(v / dist)
        near = camera.near_clip / cos
    importance = np.where(on_film, W_e, 0.0).astype(np.float32)
    direction = np.where(on_film, to_camera, 0.0)
    # where camera rays along this line start: near_clip along the view axis from the lens point
    target = start - direction * np.where(on_film, near, 0.0)
    distance = np.where(on_film, np.inf if infinite else dist - near, 0.0)
    return SensorConnection(np.where(on_film, fx, -1.0), np.where(on_film, fy, -1.0),
                            direction.astype(np.float32), distance.astype(np.float32),
                            target.astype(np.float32), importance)

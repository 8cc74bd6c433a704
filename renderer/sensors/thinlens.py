"""Mitsuba's `thinlens` sensor: a camera with a lens of finite aperture (chapter 8).

A pinhole sees everything sharp because each film point receives light along one ray. A real
lens gathers the light leaving a scene point over its whole aperture and focuses it back onto
one film point — exactly, for points on the plane of focus at `focus_distance`; points nearer
or farther spread over a disk on the film (the circle of confusion): depth of field. A pixel's
value is then an integral over the pixel and over the lens, and one sample of it is a film
position and a lens position:

    the pinhole direction through the film point meets the focus plane at p_focus;
    a point a uniform on the aperture disk (radius `aperture_radius`, density 1/(πR²));
    the ray from a toward p_focus.

Every ray through the same film point meets at p_focus, so the focus plane is sharp. The lens
is ideal (a thin lens): the ray weight is 1, as in Mitsuba.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import uniform_disk
from .perspective import PerspectiveCamera


@register("sensor", "thinlens")
class ThinLensCamera(PerspectiveCamera):
    """A perspective camera with a thin lens.

    Parameters:
    - aperture_radius (float, required): the lens radius in world units (0: a pinhole)
    - focus_distance (float, far_clip): distance of the plane in focus along the view axis
    - to_world (transform, identity): camera to world, without scale (as in Mitsuba)
    - fov (float): field of view in degrees along fov_axis (0 < fov < 180)
    - fov_axis (string, "x"): x, y, diagonal, smaller or larger
    - focal_length (string, "50mm"): 35 mm equivalent, instead of fov (the default when neither)
    - near_clip (float, 0.01): rays start this far along the view axis
    - far_clip (float, 10000): must exceed near_clip
    - film (nested film): required (an hdrfilm with an rfilter)
    - sampler (nested sampler, independent 4 spp): the samples per pixel
    - medium (nested medium, vacuum): the participating medium the camera sits in
    """

    aperture_radius = 0.0
    focus_distance = 10000.0

    @classmethod
    def from_props(cls, props):
        radius = props.float("aperture_radius", nonnegative=True)
        camera = super().from_props(props)
        # the perspective reader accepted focus_distance; read it again for its value
        focus = props.float("focus_distance", camera.far_clip, positive=True)
        camera.aperture_radius, camera.focus_distance = radius, focus
        return camera

    def to_mitsuba(self) -> dict:
        d = super().to_mitsuba()
        d.update(type="thinlens", aperture_radius=float(self.aperture_radius),
                 focus_distance=float(self.focus_distance))
        return d

    def __repr__(self):
        return (f"ThinLensCamera({self.width}x{self.height}, fov={self.fov} ({self.fov_axis}), "
                f"aperture_radius={self.aperture_radius:g}, focus_distance={self.focus_distance:g})")

    def lens_points(self, u: np.ndarray) -> np.ndarray:
        """Points (2, n) float32 on the aperture (camera space x, y) for uniform u (2, n):
        uniform on the disk of radius aperture_radius, density 1/(π R²) per unit area."""
        # BEGIN EXERCISE ch08.thin-lens
        # a uniform point on the unit disk, scaled to the aperture (not a point on a square)
        p, _ = uniform_disk(u)
        return (p * np.float32(self.aperture_radius)).astype(np.float32)
        # END EXERCISE

    def ray_differentials(self, origins, directions):
        """Not given: a lens ray's neighbours depend on its lens point, which an integrator
        does not see (the aov integrator's duv_dx/duv_dy need them)."""
        raise ValueError("aov: duv_dx and duv_dy need ray differentials, which the thinlens "
                         "sensor does not give (the perspective and orthographic sensors do)")

    def pixel_rays(self, sampler, pixels=None):
        from ..samplers import as_stream

        if pixels is None:
            pixels = np.arange(self.width * self.height)
        stream = as_stream(sampler, pixels.size)
        # the film position first (as the pinhole), then the point on the lens
        u = stream.next_2d()
        lens_u = stream.next_2d()
        o, d = self.lens_rays(self.film_positions(pixels, u), lens_u)
        return pixels, o, d

    def connect(self, x: np.ndarray, u: np.ndarray, infinite: bool = False):
        """The lens seen from points x (3, m): a lens point from u (2, m), uniform on the
        aperture, and the film position where the ray from it through x is focused
        (`sensors/importance.py`: W is the pinhole's, measured from the lens point)."""
        from .importance import projective_connection

        lens = self.lens_offsets(self.lens_points(u)).astype(np.float64)
        return projective_connection(self, x, lens, infinite)

    def lens_offsets(self, a: np.ndarray) -> np.ndarray:
        """World offsets (3, n) from the camera's position of lens points a (2, n) (camera
        space x, y on the aperture)."""
        R = self._rotation
        return R[:, 0:1] * a[0] + R[:, 1:2] * a[1]

    def lens_rays(self, film_xy: np.ndarray, lens_u: np.ndarray):
        """Rays (origins (3, n), unit directions (3, n), float32) through film positions (2, n)
        and the lens points of lens_u (2, n)."""
        f32 = np.float32
        _, pinhole = self.generate_rays(film_xy)
        R = self._rotation
        forward = R[:, 2:3]
        lens = self.lens_offsets(self.lens_points(lens_u))
        # BEGIN EXERCISE ch08.thin-lens
        # where the pinhole ray meets the plane in focus (at focus_distance along the view axis)
        cos = (pinhole * forward).sum(0)
        focus_point = pinhole * (f32(self.focus_distance) / cos)
        # from the lens point toward it: every lens point of this film point meets there
        d = focus_point - lens
        d = d / np.sqrt((d * d).sum(0))
        # END EXERCISE
        # start on the near-clip plane, as Mitsuba's mint = near_clip / cos
        o = self.to_world[:3, 3:4].astype(f32) + lens + d * (f32(self.near_clip) / (d * forward).sum(0))
        return o.astype(f32), d.astype(f32)

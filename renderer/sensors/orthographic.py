"""Mitsuba's `orthographic` sensor: parallel rays, no perspective."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import transform
from .perspective import PerspectiveCamera, read_film_and_sampler


@register("sensor", "orthographic")
class OrthographicCamera(PerspectiveCamera):
    """Parallel rays along the camera's +z, starting on the near-clip plane.

    Camera space as Mitsuba's: the film covers x ∈ [−1, 1] (+x is left, so the image's left
    edge is x = +1) and y ∈ [−1/aspect, 1/aspect]; to_world places it and, unlike the
    perspective camera, may scale it (that is how the visible width is chosen).

    Parameters:
    - to_world (transform, identity): camera to world; its scale sets the film's size
    - near_clip (float, 0.01): rays start on this plane
    - far_clip (float, 10000): must exceed near_clip
    - film (nested film): required (an hdrfilm with an rfilter)
    - sampler (nested sampler, independent 4 spp): the samples per pixel
    """

    def __init__(self, to_world, width=256, height=256, near_clip=0.01, far_clip=10000.0,
                 film=None, sampler=None):
        super().__init__(np.asarray(to_world, np.float64), 90.0, "x", width, height, near_clip,
                         far_clip, film, sampler)
        m = self.to_world
        self._axes = m[:3, :3].astype(np.float32)
        self._forward = (m[:3, 2] / np.linalg.norm(m[:3, 2])).astype(np.float32)

    def __repr__(self):
        return f"OrthographicCamera({self.width}x{self.height}, position={self.position.tolist()})"

    @classmethod
    def from_props(cls, props):
        to_world = props.matrix("to_world")
        near = props.float("near_clip", 0.01, positive=True)
        far = props.float("far_clip", 10000.0, positive=True)
        if far <= near:
            raise props.at("far_clip").error(f"far_clip ({far:g}) must exceed near_clip "
                                             f"({near:g})")
        film, sampler = read_film_and_sampler(props)
        return cls(to_world, film.width, film.height, near, far, film, sampler)

    def to_mitsuba(self) -> dict:
        d = {"type": "orthographic", "to_world": transform(self.to_world),
             "near_clip": float(self.near_clip), "far_clip": float(self.far_clip),
             "film": self.film.to_mitsuba()}
        if self.sampler is not None:
            d["sampler"] = self.sampler.to_mitsuba()
        return d

    def connect(self, x: np.ndarray, u: np.ndarray, infinite: bool = False):
        """The film seen from points x (3, m): each point projects along the view axis onto
        the film; a pixel covers a_px of the film plane in world units, so the importance is
        W = 1/a_px per unit area across the view axis (the caller adds |cos θ_x|). No point at
        infinity is seen by parallel rays but along the axis itself: `infinite` gives W = 0."""
        from .importance import SensorConnection

        A = self.to_world[:3, :3]
        v = np.asarray(x, np.float64) - self.to_world[:3, 3:4]
        local = np.linalg.solve(A, v)
        W, H = self.full_width, self.full_height
        fx = (0.5 * (1 - local[0]) - self.principal_point[0]) * W
        fy = (0.5 * (1 - local[1] * self.aspect) - self.principal_point[1]) * H
        on_film = ((fx >= 0) & (fx <= W) & (fy >= 0) & (fy <= H) & (local[2] >= self.near_clip)
                   & (local[2] <= self.far_clip) & (not infinite))
        a_px = (np.linalg.norm(A[:, 0]) * 2 / W) * (np.linalg.norm(A[:, 1]) * 2 / self.aspect / H)
        m = v.shape[1]
        forward = np.broadcast_to(self._forward[:, None].astype(np.float64), (3, m))
        target = self.to_world[:3, 3:4] + A @ np.stack([local[0], local[1],
                                                        np.full(m, self.near_clip)])
        distance = (local[2] - self.near_clip) * np.linalg.norm(A[:, 2])
        return SensorConnection(np.where(on_film, fx, -1.0), np.where(on_film, fy, -1.0),
                                np.where(on_film, -forward, 0.0).astype(np.float32),
                                np.where(on_film, distance, 0.0).astype(np.float32),
                                target.astype(np.float32),
                                np.where(on_film, 1.0 / a_px, 0.0).astype(np.float32))

    def ray_differentials(self, origins: np.ndarray, directions: np.ndarray):
        """The rays one pixel to the right and one pixel down (see the perspective camera's):
        the same direction from an origin moved by one pixel of the film, 2/width of camera
        space's x (or y) carried to the world by to_world (with its scale)."""
        o = np.asarray(origins, np.float64)
        d = np.asarray(directions, np.float64)
        step = 2.0 / self.full_width
        A = self.to_world[:3, :3]
        return o, d, o - A[:, 0:1] * step, d, o - A[:, 1:2] * step, d

    def generate_rays(self, film_xy: np.ndarray):
        """Rays through film positions `film_xy` (2, n) in [0, 1]² (0 at the top-left).

        Returns (origins (3, n), directions (3, n) unit): all directions are the camera's +z,
        origins the film point on the near-clip plane (camera space (x, y, near_clip)).
        """
        f32 = np.float32
        film_xy = np.asarray(film_xy, f32)
        x = f32(1) - f32(2) * film_xy[0]
        y = (f32(1) - f32(2) * film_xy[1]) / f32(self.aspect)
        A = self._axes
        o = (self.to_world[:3, 3:4].astype(f32) + A[:, 0:1] * x + A[:, 1:2] * y
             + A[:, 2:3] * f32(self.near_clip))
        d = np.broadcast_to(self._forward[:, None], o.shape).copy()
        return o.astype(f32), d

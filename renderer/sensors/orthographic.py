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

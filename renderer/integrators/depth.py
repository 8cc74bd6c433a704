"""Mitsuba's `depth` integrator (chapter 1): how far each camera ray travels to its first hit."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import Integrator


@register("integrator", "depth")
class DepthIntegrator(Integrator):
    """The distance t along each camera ray to the first surface, in every channel; 0 where the
    ray escapes. As in Mitsuba 3, t is measured from the ray's origin, which both renderers put
    on the near-clip plane (perspective: at distance near_clip / cos θ from the camera).

    Parameters: none
    """

    name = "depth"
    chapter = 1
    defaults: dict = {}

    def radiance(self, scene, origins, directions, rng):
        hit = scene.accel.intersect(origins, directions)
        t = np.where(hit.valid, hit.t, np.float32(0)).astype(np.float32)
        return np.broadcast_to(t, (3, t.size)).copy()

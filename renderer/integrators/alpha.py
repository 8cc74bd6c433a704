"""The alpha channel an hdrfilm with an alpha pixel format stores: whether the camera ray found
something, as Mitsuba's integrators report it."""
from __future__ import annotations

import numpy as np

from .base import Integrator


class WithAlpha(Integrator):
    """Runs `inner` and adds the channel A after its R, G, B: 1 where the camera ray hits a
    surface, or escapes to an environment the integrator shows (not hide_emitters), else 0 —
    Mitsuba's rule for a sample's alpha. Costs one more camera ray per sample."""

    name = "alpha"
    defaults: dict = {}

    def __init__(self, inner: Integrator):
        super().__init__()
        self.inner, self.type = inner, inner.type
        self.channels = tuple(inner.channels[:3]) + ("A",) + tuple(inner.channels[3:])

    def __repr__(self):
        return f"WithAlpha({self.inner!r})"

    def radiance(self, scene, origins, directions, sampler):
        values = self.inner.radiance(scene, origins, directions, sampler)
        hit = scene.accel.intersect(origins, directions)
        sky = scene.environment is not None and not self.inner.settings.get("hide_emitters")
        alpha = np.where(hit.valid | sky, np.float32(1), np.float32(0))[None]
        return np.concatenate([values[:3], alpha, values[3:]]).astype(np.float32)

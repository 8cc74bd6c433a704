"""Mitsuba's `tent` reconstruction filter: f(x) = max(0, 1 − |x|/r) per axis."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .separable import SeparableFilter


@register("rfilter", "tent")
class TentFilter(SeparableFilter):
    """A separable triangle of radius r pixels, as Mitsuba's tent; sampled by its inverse
    distribution, never splatted: see films/separable.py.

    Parameters:
    - radius (float, 1): half the base of the triangle, in pixels
    """

    def __init__(self, radius: float = 1.0):
        self.radius = float(radius)

    def __repr__(self):
        return f"TentFilter(radius={self.radius:g})"

    @classmethod
    def from_props(cls, props):
        return cls(props.float("radius", 1.0, positive=True))

    def to_mitsuba(self) -> dict:
        return {"type": "tent", "radius": self.radius}

    def eval(self, x):
        return np.maximum(0.0, 1.0 - np.abs(x) / self.radius)

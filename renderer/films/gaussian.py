"""Mitsuba's `gaussian` reconstruction filter, its default: a windowed Gaussian per axis."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .separable import SeparableFilter


@register("rfilter", "gaussian")
class GaussianFilter(SeparableFilter):
    """f(x) = max(0, exp(−x²/(2σ²)) − exp(−r²/(2σ²))) per axis with r = 4σ, as Mitsuba's
    gaussian; sampled by its inverse
    distribution, never splatted: see films/separable.py.

    Parameters:
    - stddev (float, 0.5): σ in pixels; the filter is cut off at 4σ
    """

    def __init__(self, stddev: float = 0.5):
        self.stddev = float(stddev)
        self.radius = 4 * self.stddev
        self.bias = float(np.exp(-self.radius ** 2 / (2 * self.stddev ** 2)))

    def __repr__(self):
        return f"GaussianFilter(stddev={self.stddev:g}, radius={self.radius:g})"

    @classmethod
    def from_props(cls, props):
        return cls(props.float("stddev", 0.5, positive=True))

    def to_mitsuba(self) -> dict:
        return {"type": "gaussian", "stddev": self.stddev}

    def eval(self, x):
        x = np.asarray(x, np.float64)
        return np.maximum(0.0, np.exp(-x * x / (2 * self.stddev ** 2)) - self.bias)

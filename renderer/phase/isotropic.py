"""Mitsuba's `isotropic` phase function: every direction equally likely, p = 1/(4π)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import uniform_sphere
from .base import PhaseFunction, PhaseSample

_INV_FOUR_PI = np.float32(0.25 / np.pi)


@register("phase", "isotropic")
class Isotropic(PhaseFunction):
    """Mitsuba's `isotropic`: p(wo, wi) = 1/(4π) per steradian for every pair of directions.

    Parameters: none
    """

    @classmethod
    def from_props(cls, props):
        return cls()

    def __repr__(self):
        return "Isotropic()"

    def eval(self, wo, wi):
        return np.full(np.asarray(wi).shape[1], _INV_FOUR_PI, np.float32)

    def sample(self, wo, u):
        wi, pdf = uniform_sphere(u)
        return PhaseSample(wi, np.ones(wi.shape[1], np.float32), pdf)

    def to_mitsuba(self) -> dict:
        return {"type": "isotropic"}

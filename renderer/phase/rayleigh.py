"""Mitsuba's `rayleigh` phase function: scattering by particles much smaller than the wavelength."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import PhaseFunction, PhaseSample, around_forward, scattering_cosine

_TWO_PI = np.float32(2 * np.pi)


def rayleigh_value(cos_theta: np.ndarray) -> np.ndarray:
    """p(θ) = 3/(16π)·(1 + cos²θ) per steradian, (n,) float32."""
    c = np.asarray(cos_theta, np.float64)
    return (3.0 / (16.0 * np.pi) * (1.0 + c * c)).astype(np.float32)


def sample_rayleigh_cosine(xi: np.ndarray) -> np.ndarray:
    """cos θ (n,) float64 with density (3/8)(1 + μ²) on [−1, 1] for uniform xi (n,).

    Its CDF (3μ + μ³)/8 + ½ = ξ is the cubic μ³ + 3μ − 2z = 0 with z = 2(2ξ − 1), whose one
    real root (Cardano) is ∛(z + √(z² + 1)) + ∛(z − √(z² + 1))."""
    z = 2.0 * (2.0 * np.asarray(xi, np.float64) - 1.0)
    root = np.sqrt(z * z + 1.0)
    return np.clip(np.cbrt(z + root) + np.cbrt(z - root), -1.0, 1.0)


@register("phase", "rayleigh")
class Rayleigh(PhaseFunction):
    """Mitsuba's `rayleigh`: p = 3/(16π)(1 + cos²θ), symmetric between forward and backward,
    sampled exactly (weight 1, pdf = p).

    Parameters: none
    """

    @classmethod
    def from_props(cls, props):
        return cls()

    def __repr__(self):
        return "Rayleigh()"

    def eval(self, wo, wi):
        return rayleigh_value(scattering_cosine(wo, wi))

    def sample(self, wo, u):
        u = np.asarray(u, np.float32)
        cos_theta = sample_rayleigh_cosine(u[0])
        wi = around_forward(wo, cos_theta.astype(np.float32), _TWO_PI * u[1])
        return PhaseSample(wi, np.ones(wi.shape[1], np.float32), rayleigh_value(cos_theta))

    def to_mitsuba(self) -> dict:
        return {"type": "rayleigh"}

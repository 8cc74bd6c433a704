"""Mitsuba's `hg`: the Henyey–Greenstein phase function (chapter 8).

    p(θ) = (1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2}),

θ the scattering angle (0 = straight on, see `base`). The asymmetry g ∈ (−1, 1) is the mean
cosine E[cos θ]: g > 0 scatters forward (fog, clouds: g ≈ 0.8, Mitsuba's default), g < 0
backward, g = 0 is isotropic. Its cumulative distribution in cos θ inverts in closed form, so
sampling is exact and the weight p/pdf is 1.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import PhaseFunction, PhaseSample, around_forward, scattering_cosine

_INV_FOUR_PI = np.float32(0.25 / np.pi)
_TWO_PI = np.float32(2 * np.pi)
#: below this |g| the closed-form inverse loses its digits; sample cos θ uniformly instead
_G_ISOTROPIC = 1e-3


def hg_value(g: float, cos_theta: np.ndarray) -> np.ndarray:
    """p per steradian at scattering cosines cos_theta (n,) for asymmetry g: (n,) float32."""
    # float64 inside: near the peak of a sharp lobe 1 + g² − 2g cos θ cancels to ~(1 − |g|)²
    g = float(g)
    denom = 1 + g * g - 2 * g * np.asarray(cos_theta, np.float64)
    return (0.25 / np.pi * (1 - g * g) / (denom * np.sqrt(denom))).astype(np.float32)


def sample_hg_cosine(g: float, xi: np.ndarray) -> np.ndarray:
    """cos θ (n,) float64 distributed with the HG density for uniform xi (n,) in [0, 1)."""
    g = float(g)
    xi = np.asarray(xi, np.float64)
    if abs(g) < _G_ISOTROPIC:
        return 1 - 2 * xi
    # BEGIN EXERCISE ch08.hg-sampling
    # invert the CDF of cos θ: with s = (1 − g²)/(1 − g + 2g ξ), cos θ = (1 + g² − s²)/(2g);
    # ξ = 0 gives cos θ = −1 and ξ → 1 gives cos θ = 1
    s = (1 - g * g) / (1 - g + 2 * g * xi)
    cos_theta = (1 + g * g - s * s) / (2 * g)
    # END EXERCISE
    return np.clip(cos_theta, -1, 1)


@register("phase", "hg")
class HenyeyGreenstein(PhaseFunction):
    """Mitsuba's `hg`: Henyey–Greenstein with asymmetry g; g > 0 scatters forward.

    Parameters:
    - g (float, 0.8): the mean cosine of the scattering angle, strictly between -1 and 1
    """

    @classmethod
    def from_props(cls, props):
        g = props.float("g", 0.8)
        if not -1 < g < 1:
            raise props.at("g").error(f"the hg asymmetry 'g' must lie strictly between -1 and 1, got {g:g}")
        return cls(g)

    def __init__(self, g: float = 0.8):
        g = float(g)
        if not np.isfinite(g) or not -1 < g < 1:
            raise ValueError(f"the hg asymmetry g must lie strictly between -1 and 1, got {g}")
        self.g = g

    def __repr__(self):
        return f"HenyeyGreenstein(g={self.g:g})"

    def eval(self, wo, wi):
        return hg_value(self.g, scattering_cosine(wo, wi))

    def sample(self, wo, u):
        u = np.asarray(u, np.float32)
        cos_theta = sample_hg_cosine(self.g, u[0])
        wi = around_forward(wo, cos_theta.astype(np.float32), _TWO_PI * u[1])
        # the density of the cosine drawn, not of the float32 direction: for a sharp lobe
        # (|g| → 1) rounding the direction moves the density by more than float32 resolves
        pdf = hg_value(self.g, cos_theta)
        return PhaseSample(wi, np.ones(wi.shape[1], np.float32), pdf)

    def to_mitsuba(self) -> dict:
        return {"type": "hg", "g": self.g}

"""Mitsuba's `homogeneous` medium: constant coefficients everywhere (chapter 8).

Free flight in a homogeneous medium has the exponential density p(t) = σ exp(−σ t), sampled by
inverting its CDF, t = −ln(1 − u)/σ; the probability of flying past a surface at distance d is
P(t ≥ d) = exp(−σ d). With σ = σ_t[c] of the path's channel c, the one-sample estimator of

    L(x, ω) = ∫₀ᵈ T(t) σ_s L_s(x_t) dt + T(d) L(x_d)

multiplies the throughput by T(t) σ_s / p(t) at a collision and by T(d) / P(t ≥ d) otherwise.
Transmittance is known in closed form, T(d) = exp(−σ_t d), and shadow rays use it directly.
"""
from __future__ import annotations

import numpy as np

from ..phase import Isotropic
from ..registry import register
from ..samplers import draw_1d, draw_2d
from .base import DistanceSample, Medium, medium_coefficients, nested_phase


def _rgb(value, name: str) -> np.ndarray:
    v = np.asarray(value, np.float64).reshape(-1)
    if v.size not in (1, 3) or not np.all(np.isfinite(v)) or np.any(v < 0):
        raise ValueError(f"{name} must be a non-negative finite number or rgb triple, got {value!r}")
    return np.broadcast_to(v, (3,)).astype(np.float32)


@register("medium", "homogeneous")
class Homogeneous(Medium):
    """Mitsuba's `homogeneous`: the same coefficients everywhere; σ_s = scale·σ_t·albedo.

    Parameters:
    - sigma_t (color, 1): extinction per unit length; an rgb must lie in [0, 1] per channel (as
      in Mitsuba's rgb variants), a float is unbounded; use scale for large values
    - albedo (color, 0.75): σ_s/σ_t in [0, 1] per channel
    - scale (float, 1): multiplies sigma_t
    - sample_emitters (bool, true): next-event estimation from inside the medium
    - phase (nested phase, isotropic): its phase function
    """

    is_homogeneous = True

    def __init__(self, sigma_t=1.0, albedo=0.75, scale=1.0, phase=None, sample_emitters=True):
        scale = float(scale)
        if not np.isfinite(scale) or scale < 0:
            raise ValueError(f"scale must be a non-negative finite number, got {scale}")
        self.albedo = _rgb(albedo, "albedo")
        if np.any(self.albedo > 1):
            raise ValueError(f"albedo must lie in [0, 1] per channel, got {self.albedo.tolist()}")
        self.sigma_t_unscaled = _rgb(sigma_t, "sigma_t")
        self.scale = scale
        self.sigma_t = (self.sigma_t_unscaled * np.float32(scale)).astype(np.float32)
        self.sigma_s = (self.sigma_t * self.albedo).astype(np.float32)
        self.phase = phase if phase is not None else Isotropic()
        self.sample_emitters = bool(sample_emitters)

    def __repr__(self):
        return (f"Homogeneous(sigma_t={self.sigma_t.tolist()}, albedo={self.albedo.tolist()}, "
                f"phase={self.phase!r})")

    @classmethod
    def from_props(cls, props):
        sigma_t, albedo = medium_coefficients(props)
        scale = props.float("scale", 1.0, nonnegative=True)
        sample_emitters = props.bool("sample_emitters", True)
        return cls(sigma_t, albedo, scale, nested_phase(props), sample_emitters)

    @property
    def has_spectral_extinction(self) -> bool:
        return bool(np.ptp(self.sigma_t) > 0)

    def sample_distance(self, origins, directions, t_max, channel, sampler, lanes=None):
        u = draw_1d(sampler, lanes, np.asarray(t_max).shape[0])
        return self.sample_distance_u(t_max, channel, u)

    def sample_distance_u(self, t_max: np.ndarray, channel: np.ndarray, u: np.ndarray) -> DistanceSample:
        """`sample_distance` from given uniform numbers u (n,) in [0, 1)."""
        t_max = np.asarray(t_max, np.float32)
        sigma = self.sigma_t[:, None]
        sigma_c = self.sigma_t[np.asarray(channel)].astype(np.float64)
        # u = 0 would give t = 0/0 in a channel with σ_t = 0: such a channel never collides
        u = np.maximum(np.asarray(u, np.float32), np.float32(2.0 ** -24))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # BEGIN EXERCISE ch08.free-flight
            # invert the exponential CDF of the chosen channel: t = −ln(1 − u)/σ_t[c]
            t = -np.log1p(-u.astype(np.float64)) / sigma_c
            scattered = t < t_max
            t = np.where(scattered, t, t_max)
            # T(t)/T_c(t) as one exponential, exp(−(σ_t − σ_t[c]) t): exactly 1 for a grey medium
            # and no 0/0 where both transmittances underflow
            ratio = np.exp(-np.where(sigma == sigma_c, 0, (sigma - sigma_c) * t))
            # collision: T σ_s / (σ_t[c] T_c); no collision: T / T_c
            weight = np.where(scattered, ratio * self.sigma_s[:, None] / sigma_c, ratio)
            # END EXERCISE
        weight = np.where(np.isfinite(weight), weight, 0)
        return DistanceSample(t.astype(np.float32), scattered, weight.astype(np.float32))

    def sample_distance_mis(self, origins, directions, t_max, sampler, lanes=None) -> DistanceSample:
        """Free flight with spectral MIS (volpathmis): a channel c uniform per flight, t drawn
        with σ_t[c], and the integrand divided by the mixture density (1/3)·Σ_k p_k(t) of the
        three channels' strategies (one-sample MIS, balance heuristic). Unbiased per channel for
        any σ_t; where the channels differ a lot no channel's weight explodes, as the
        single-channel weights T/T_c do."""
        t_max = np.asarray(t_max, np.float32)
        n = t_max.shape[0]
        # one 2D draw: the channel of this flight, then its distance
        u_channel, u = draw_2d(sampler, lanes, n)
        channel = np.minimum((u_channel * 3).astype(np.int64), 2)
        u = np.maximum(u, np.float32(2.0 ** -24))
        sigma = self.sigma_t[:, None].astype(np.float64)
        sigma_c = self.sigma_t[channel].astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = -np.log1p(-u.astype(np.float64)) / sigma_c
            scattered = t < t_max
            t = np.where(scattered, t, t_max)
            # every transmittance relative to the largest one, exp(−σ_min t): exponents ≤ 0
            sigma_min = sigma.min()
            rel = np.exp(-np.where(sigma == sigma_min, 0, (sigma - sigma_min) * t))     # (3, n)
            # BEGIN EXERCISE ch08.spectral-mis
            # the density of the event under the one-sample mixture of the three channels'
            # strategies: (1/3) Σ_k σ_k T_k(t) at a collision, (1/3) Σ_k T_k(d) past the surface
            mixture = np.where(scattered, (sigma * rel).mean(0), rel.mean(0))
            # the integrand per channel (σ_s T at a collision, T past the surface) over it
            weight = np.where(scattered, rel * self.sigma_s[:, None], rel) / mixture
            # END EXERCISE
        weight = np.where(np.isfinite(weight), weight, 0)
        return DistanceSample(t.astype(np.float32), scattered, weight.astype(np.float32))

    def transmittance(self, origins, directions, t, channel=None, sampler=None, lanes=None):
        # BEGIN EXERCISE ch08.transmittance
        # Beer–Lambert: T = exp(−σ_t t) per channel
        T = np.exp(-self.sigma_t[:, None] * np.asarray(t, np.float32)[None, :])
        # END EXERCISE
        return T.astype(np.float32)

    def to_mitsuba(self) -> dict:
        def value(rgb):
            # a grey value as a float: Mitsuba bounds rgb values to [0, 1], floats it does not
            return float(rgb[0]) if np.ptp(rgb) == 0 else {"type": "rgb", "value": rgb.tolist()}
        return {"type": "homogeneous", "sigma_t": value(self.sigma_t_unscaled),
                "albedo": value(self.albedo), "scale": self.scale,
                "sample_emitters": self.sample_emitters, "phase": self.phase.to_mitsuba()}

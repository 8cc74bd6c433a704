"""Mitsuba's `heterogeneous` medium: σ_t and the albedo vary in space (chapter 8).

σ_t(x) = scale·sigma_t(x), read from a volume (a `gridvolume` or a `constvolume`); the albedo
is a volume too. Neither free flight nor transmittance has a closed form any more, so both are
estimated with **null collisions**: pad the medium with a fictitious "null" medium up to a
constant majorant μ ≥ σ_t(x) (here μ = scale·max(grid), as Mitsuba), sample tentative collisions
at rate μ (exact, it is homogeneous), and at each one decide what happened.

- Delta tracking (free flight): a tentative collision at x is real with probability σ̄(x)/μ,
  σ̄ the mean of the three channels' σ_t, and the walk goes on otherwise. Weights, integrand
  over probability: σ_s(x)/σ̄(x) for a real collision, σ_n(x)/(μ − σ̄(x)) for a null one
  (σ_n = μ − σ_t); both are 1 or the albedo for a grey σ_t. Unbiased in every channel: the
  tentative collisions see the majorant's exact transmittance, and each is split by
  probabilities that are positive wherever some channel's integrand is. (Deciding by the path's
  channel c alone, our first version, is biased where σ_t[c] reaches μ, as it does
  everywhere in an rgb constvolume: a null collision then has probability 0, yet the other
  channels still have null-collision terms there.) The path's channel still chooses distances in
  homogeneous media, where it has no such gap.
- Ratio tracking (transmittance): walk the same tentative collisions to the end of the segment
  and multiply 1 − σ_t(x_i)/μ at each. E[T̂] = exp(−∫σ_t): the number of collisions is Poisson
  and each factor is the probability that a real collision did not happen there.
Outside σ_t's volume's cube (its to_world unit cube) σ_t = 0: collisions happen only inside it.
This holds for a constvolume, and for a constant σ_t (which is wrapped in one) too: such a
medium fills [0, 1]³, not its whole shape, exactly as Mitsuba 3 renders it.
"""
from __future__ import annotations

import numpy as np

from ..phase import Isotropic
from ..registry import register
from ..samplers import draw_1d, draw_2d
from ..volumes import ConstVolume
from .base import DistanceSample, Medium, checked_color, nested_phase

#: tentative collisions per ray before a walk is stopped (a guard, never reached in practice)
MAX_STEPS = 100_000


def volume_property(props, key, default, upper=None):
    """A property that is a volume (nested or a ref) or a constant (a float or an rgb)."""
    value = props.raw(key)
    if isinstance(value, dict) and value.get("type") not in ("rgb", "spectrum", "uniform", "ref"):
        return props.plugin(key, ("volume",))
    if isinstance(value, dict) and value.get("type") == "ref":
        target = props.builder.resolve(value, props.at(key))[0]
        if target.get("type") not in ("rgb", "spectrum", "uniform"):
            return props.plugin(key, ("volume",))
    return ConstVolume(checked_color(props, key, default, upper))


@register("medium", "heterogeneous")
class Heterogeneous(Medium):
    """Mitsuba's `heterogeneous`: σ_t and the albedo read from volumes; delta tracking for free
    flights, ratio tracking for shadow rays, one majorant scale·max(sigma_t).

    Parameters:
    - sigma_t (volume or color, 1): extinction per unit length, a gridvolume or constvolume;
      the medium exists only inside its unit cube (a constant σ_t: [0, 1]³, as in Mitsuba)
    - albedo (volume or color, 0.75): σ_s/σ_t in [0, 1]
    - scale (float, 1): multiplies sigma_t
    - sample_emitters (bool, true): next-event estimation from inside the medium
    - phase (nested phase, isotropic): its phase function
    """

    @classmethod
    def from_props(cls, props):
        sigma_t = volume_property(props, "sigma_t", 1.0, upper=1.0)
        albedo = volume_property(props, "albedo", 0.75, upper=1.0)
        scale = props.float("scale", 1.0, nonnegative=True)
        sample_emitters = props.bool("sample_emitters", True)
        return cls(sigma_t, albedo, scale, nested_phase(props), sample_emitters)

    is_homogeneous = False

    def __init__(self, sigma_t, albedo, scale=1.0, phase=None, sample_emitters=True):
        self.sigma_t_volume, self.albedo_volume = sigma_t, albedo
        self.scale = float(scale)
        if not np.isfinite(self.scale) or self.scale < 0:
            raise ValueError(f"scale must be a non-negative finite number, got {scale}")
        self.majorant = np.float32(self.scale * max(sigma_t.max(), 0.0))
        self.phase = phase if phase is not None else Isotropic()
        self.sample_emitters = bool(sample_emitters)

    def __repr__(self):
        return (f"Heterogeneous(sigma_t={self.sigma_t_volume!r}, albedo={self.albedo_volume!r}, "
                f"scale={self.scale:g}, majorant={float(self.majorant):g})")

    def coefficients(self, p: np.ndarray):
        """σ_t (3, n) and σ_s (3, n) at world points p (3, n)."""
        n = p.shape[1]
        sigma_t = np.broadcast_to(self.scale * self.sigma_t_volume.eval(p), (3, n))
        albedo = np.broadcast_to(self.albedo_volume.eval(p), (3, n))
        return sigma_t.astype(np.float32), (sigma_t * albedo).astype(np.float32)

    def _interval(self, o, d, t_max):
        t0, t1 = self.sigma_t_volume.ray_interval(o, d)
        return t0, np.minimum(t1, t_max)

    def sample_distance(self, origins, directions, t_max, channel, sampler, lanes=None):
        """Delta tracking (see the module docstring). `channel` is not needed: the collisions are
        decided by the mean σ̄ of the channels, so every channel's weight is unbiased."""
        n = origins.shape[1]
        t_max = np.asarray(t_max, np.float32)
        weight = np.ones((3, n), np.float32)
        scattered = np.zeros(n, bool)
        t_out = t_max.copy()
        mu = float(self.majorant)
        start, end = self._interval(origins, directions, t_max)
        active = np.flatnonzero((start < end) & (mu > 0))
        t = start[active].astype(np.float64)
        lanes = np.arange(n) if lanes is None else np.asarray(lanes)
        for _ in range(MAX_STEPS):
            if active.size == 0:
                break
            # one 2D draw per tentative collision: its distance, then real or null
            u = draw_2d(sampler, lanes[active], active.size)
            t = t - np.log1p(-u[0].astype(np.float64)) / mu
            inside = t < end[active]
            active, t, u = active[inside], t[inside], u[:, inside]
            if active.size == 0:
                break
            x = origins[:, active] + directions[:, active] * t.astype(np.float32)
            sigma_t, sigma_s = self.coefficients(x)
            # the kind of collision is decided by the channels' mean extinction σ̄: it stays below μ
            # wherever some channel does, so a null collision keeps a positive probability wherever
            # any channel's integrand has a null term (the path's channel alone would not)
            sigma_bar = sigma_t.mean(axis=0)
            # BEGIN EXERCISE ch08.delta-tracking
            # the tentative collision is real with probability σ̄/μ, null otherwise
            real = u[1] * mu < sigma_bar
            # β takes the integrand over the probability of the event, per channel: a real
            # collision σ_s/σ̄ (the albedo when grey), a null one σ_n/(μ − σ̄) with σ_n = μ − σ_t
            with np.errstate(divide="ignore", invalid="ignore"):
                w_real = sigma_s / sigma_bar
                w_null = (mu - sigma_t) / (mu - sigma_bar)
            w = np.where(real, w_real, w_null)
            # END EXERCISE
            weight[:, active] *= np.where(np.isfinite(w), w, 0)
            hit = np.flatnonzero(real)
            scattered[active[hit]] = True
            t_out[active[hit]] = t[hit]
            active, t = active[~real], t[~real]
        return DistanceSample(t_out.astype(np.float32), scattered, weight.astype(np.float32))

    def transmittance(self, origins, directions, t, channel=None, sampler=None, lanes=None):
        """Ratio tracking over [0, t] (n,): an unbiased estimate of T per channel, (3, n)."""
        n = origins.shape[1]
        T = np.ones((3, n), np.float32)
        mu = float(self.majorant)
        start, end = self._interval(origins, directions, np.asarray(t, np.float32))
        active = np.flatnonzero((start < end) & (mu > 0))
        s = start[active].astype(np.float64)
        lanes = np.arange(n) if lanes is None else np.asarray(lanes)
        for _ in range(MAX_STEPS):
            if active.size == 0:
                break
            # BEGIN EXERCISE ch08.ratio-tracking
            # the next tentative collision at rate μ (the majorant), as if the medium were uniform
            s = s - np.log1p(-draw_1d(sampler, lanes[active], active.size).astype(np.float64)) / mu
            inside = s < end[active]
            active, s = active[inside], s[inside]
            if active.size == 0:
                break
            x = origins[:, active] + directions[:, active] * s.astype(np.float32)
            sigma_t, _ = self.coefficients(x)
            # instead of deciding real or null, keep the probability that it was null
            T[:, active] *= (1 - sigma_t / np.float32(mu))
            # END EXERCISE
        return T

    def to_mitsuba(self) -> dict:
        return {"type": "heterogeneous", "sigma_t": self.sigma_t_volume.to_mitsuba(),
                "albedo": self.albedo_volume.to_mitsuba(), "scale": self.scale,
                "sample_emitters": self.sample_emitters, "phase": self.phase.to_mitsuba()}

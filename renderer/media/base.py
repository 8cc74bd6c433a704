"""The interface every participating medium implements (chapter 8).

A medium is described by its coefficients per unit length, each RGB `(3,)`:
σ_a (absorption), σ_s (scattering) and σ_t = σ_a + σ_s (extinction); the albedo σ_s/σ_t is the
share of the extinguished light that is scattered rather than absorbed. Along a ray segment of
length t light keeps the fraction T(t) = exp(−∫₀ᵗ σ_t) (the transmittance).

Free-flight sampling follows Mitsuba's volpath in RGB: each camera path picks one colour channel c
(uniformly, once) and samples distances with that channel's σ_t[c]; the throughput is then
multiplied by the full RGB integrand over the channel's density (spectral tracking). For a grey
σ_t every channel agrees and the weights reduce to the albedo per scattering event.
(Heterogeneous media decide null collisions by the channels' mean instead: see heterogeneous.py.)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class DistanceSample:
    """The free-flight sample of n rays inside one medium.

    t: (n,) float32 distance to the sampled collision (the surface distance where there is none);
    scattered: (n,) bool, a real scattering event happens at t before the surface;
    weight: (3, n) float32, the factor the path throughput is multiplied by: T(t)·σ_s(t)/p(t) at a
    collision, T(t_surface)/P(no collision) otherwise.
    """

    t: np.ndarray
    scattered: np.ndarray
    weight: np.ndarray


class Medium:
    """Base class. `phase` is its phase function; `sample_emitters` enables NEE from inside it."""

    phase = None
    sample_emitters = True
    is_homogeneous = True

    def sample_distance(self, origins: np.ndarray, directions: np.ndarray, t_max: np.ndarray,
                        channel: np.ndarray, sampler, lanes=None) -> DistanceSample:
        """Free-flight sampling along rays (3, n) up to the surface at t_max (n,) (inf on a miss),
        with per-ray colour channels (n,) in {0, 1, 2}. sampler: the sample stream (or a numpy
        Generator), drawn for `lanes` (n,), the camera samples of the rays (None: all of them)."""
        raise NotImplementedError(f"{type(self).__name__}.sample_distance")

    def transmittance(self, origins: np.ndarray, directions: np.ndarray, t: np.ndarray,
                      channel: np.ndarray, sampler=None, lanes=None) -> np.ndarray:
        """An unbiased estimate of T over the segments [0, t] (n,) of the rays: (3, n) float32
        (sampler and lanes as for `sample_distance`; a closed form draws nothing)."""
        raise NotImplementedError(f"{type(self).__name__}.transmittance")

    def to_mitsuba(self) -> dict:
        raise NotImplementedError(f"{type(self).__name__}.to_mitsuba")


# -- what homogeneous and heterogeneous media read the same way --------------------------------

def checked_color(props, key, default, upper=None):
    """A colour property; with `upper`, an rgb (not a float) must not exceed it per channel."""
    value = props.raw(key)
    rgb = props.color(key, default)
    given_rgb = isinstance(value, (list, tuple)) or (isinstance(value, dict) and
                                                     props.builder.resolve(value, props.at(key))[0].get("type") == "rgb")
    if upper is not None and given_rgb and np.any(rgb > upper):
        raise props.at(key).error(
            f"an rgb '{key}' must lie in [0, {upper:g}] per channel, got {rgb.tolist()} (as in "
            "Mitsuba's rgb variants); give a float, or put the magnitude in 'scale'")
    return rgb


def medium_coefficients(props):
    """sigma_t (rgb in [0, 1], a float unbounded) and albedo (in [0, 1]) of a homogeneous medium."""
    sigma_t = checked_color(props, "sigma_t", 1.0, upper=1.0)
    albedo = props.color("albedo", 0.75)
    if np.any(albedo > 1):
        raise props.at("albedo").error(f"'albedo' must lie in [0, 1] per channel, got {albedo.tolist()}")
    return sigma_t, albedo


def nested_phase(props):
    """The medium's nested phase function (isotropic when there is none)."""
    from ..phase import Isotropic

    phases = props.plugins(("phase",))
    if len(phases) > 1:
        raise phases[1][2].error("the medium has a second phase function")
    return phases[0][1] if phases else Isotropic()

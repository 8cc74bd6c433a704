"""The interface every phase function implements: the volume's analogue of a BSDF.

Directions are world-space unit vectors `(3, n)` float32 with the BSDF's names: `wo` points back
toward the previous path vertex (wo = −ray direction) and `wi` is the new direction the path
continues in (toward where the light comes from). The scattering angle θ is the angle between
the direction light travels before the event and after it, so cos θ = dot(−wo, wi) = dot(ray
direction, wi): θ = 0 is forward scattering.

A phase function p is a probability density over the sphere (∫ p dω = 1), per steradian, with no
cosine factor: scattering in a volume has no surface to be foreshortened against.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..frame import coordinate_system


@dataclass
class PhaseSample:
    """One sampled direction per ray.

    wi: (3, n) float32 world direction; weight: (n,) float32 p/pdf (1 for exact sampling);
    pdf: (n,) float32 density of wi, per steradian.
    """

    wi: np.ndarray
    weight: np.ndarray
    pdf: np.ndarray


class PhaseFunction:
    """Base class: `eval`, `pdf` and `sample` on `(3, n)` batches of world directions."""

    def eval(self, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """p(wo, wi) per steradian, (n,) float32."""
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def pdf(self, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """Density of `sample` choosing wi given wo, per steradian, (n,) float32."""
        return self.eval(wo, wi)

    def sample(self, wo: np.ndarray, u: np.ndarray) -> PhaseSample:
        """Sample wi given wo (3, n) with uniform numbers u (2, n) in [0, 1)."""
        raise NotImplementedError(f"{type(self).__name__}.sample")

    def to_mitsuba(self) -> dict:
        """This phase function as a Mitsuba `load_dict` entry."""
        raise NotImplementedError(f"{type(self).__name__}.to_mitsuba")


def scattering_cosine(wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """cos θ of the scattering angle (n,): dot(−wo, wi), 1 for forward scattering."""
    return np.clip(-(wo * wi).sum(0), -1, 1).astype(np.float32)


def around_forward(wo: np.ndarray, cos_theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """World directions (3, n) at angle θ (given by its cosine) from the forward direction −wo,
    at azimuth φ about it."""
    forward = -np.asarray(wo, np.float32)
    s, t = coordinate_system(forward)
    sin_theta = np.sqrt(np.maximum(np.float32(0), (1 - cos_theta) * (1 + cos_theta)))
    w = s * (sin_theta * np.cos(phi)) + t * (sin_theta * np.sin(phi)) + forward * cos_theta
    return w.astype(np.float32)

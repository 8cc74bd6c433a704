"""The interface every BSDF implements.

All directions are unit vectors in the local shading frame, `(3, n)` float32, with the shading
normal along +z. `wo` points toward the viewer (the previous path vertex), `wi` toward where the
light comes from, so `cos θ_i = wi[2]`.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np


class BSDFFlags(enum.Flag):
    """Which kinds of lobe a BSDF has; the scene uses them to decide which stages it needs."""

    NONE = 0
    DIFFUSE = enum.auto()
    GLOSSY = enum.auto()
    DELTA = enum.auto()


@dataclass
class BSDFSample:
    """One sampled incident direction per ray.

    wi: (3, n) float32, the sampled direction in the local frame.
    weight: (3, n) float32, f·|cos θ_i| / pdf: the factor the path throughput is multiplied by.
    pdf: (n,) float32, the density of choosing wi, per steradian (0 where a delta lobe was chosen).
    is_delta: (n,) bool, true where wi came from a delta lobe (a mirror or a smooth interface).
    """

    wi: np.ndarray
    weight: np.ndarray
    pdf: np.ndarray
    is_delta: np.ndarray


class BSDF:
    """Base class. Subclasses implement `eval`, `pdf` and `sample` on `(3, n)` batches."""

    flags: BSDFFlags = BSDFFlags.NONE

    def eval(self, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """f(wo, wi) in 1/sr, `(3, n)` float32, without the cosine factor."""
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def pdf(self, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """Density of `sample` choosing wi given wo, per steradian, `(n,)` float32."""
        raise NotImplementedError(f"{type(self).__name__}.pdf")

    def sample(self, wo: np.ndarray, u: np.ndarray) -> BSDFSample:
        """Sample wi given wo and uniform numbers u `(2, n)` in [0, 1)."""
        raise NotImplementedError(f"{type(self).__name__}.sample")

    def albedo(self) -> np.ndarray:
        """A representative reflectance `(3,)` for the albedo AOV."""
        return np.zeros(3, np.float32)

    @property
    def is_delta(self) -> bool:
        """True when every lobe is a delta (no eval/pdf to speak of)."""
        return self.flags == BSDFFlags.DELTA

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
        """A representative reflectance for the albedo AOV: (3, 1), or (3, n) per ray."""
        return np.zeros((3, 1), np.float32)

    def batch_key(self):
        """BSDFs with the same non-None key can be shaded in one call (see `gather`)."""
        return None

    @staticmethod
    def gather(bsdfs, which: np.ndarray) -> "BSDF":
        """One BSDF whose parameters are those of `bsdfs[which[j]]` for ray j.

        Lets a scene with many materials of one kind (the Cornell box's three diffuse walls)
        shade them in a single vectorised call instead of one call per material.
        """
        raise NotImplementedError(f"{type(bsdfs[0]).__name__} cannot be gathered")

    @property
    def is_delta(self) -> bool:
        """True when every lobe is a delta (no eval/pdf to speak of)."""
        return self.flags == BSDFFlags.DELTA


class BSDFGroup:
    """Materials shaded together: their indices into the scene's BSDF list and how to shade them."""

    def __init__(self, members: list[int], bsdfs: list[BSDF], n_materials: int):
        self.members = np.asarray(members)
        self.bsdfs = [bsdfs[m] for m in members]
        self.is_delta = self.bsdfs[0].is_delta
        self.in_group = np.zeros(n_materials, bool)
        self.in_group[self.members] = True
        self.position = np.zeros(n_materials, np.int64)
        self.position[self.members] = np.arange(len(members))

    def select(self, material: np.ndarray):
        """For per-ray material ids (m,): (mask of the rays in this group, the BSDF to call)."""
        if len(self.members) == 1:
            return material == self.members[0], self.bsdfs[0]
        on = self.in_group[material]
        which = self.position[material[on]]
        return on, type(self.bsdfs[0]).gather(self.bsdfs, which)


def group_bsdfs(bsdfs: list[BSDF]) -> list[BSDFGroup]:
    """Partition a scene's BSDFs into groups that can be shaded in one call each."""
    by_key: dict = {}
    groups = []
    for i, bsdf in enumerate(bsdfs):
        key = bsdf.batch_key()
        if key is None:
            groups.append([i])
        elif key in by_key:
            by_key[key].append(i)
        else:
            by_key[key] = [i]
            groups.append(by_key[key])
    return [BSDFGroup(g, bsdfs, len(bsdfs)) for g in groups]

"""Mitsuba's `null`: a surface that is not there for light (chapter 8).

A null BSDF marks the boundary of a participating medium without changing anything about the
light crossing it: it continues in the same direction (wi = −wo) with weight 1. `volpath` does not
count such a crossing as a path vertex (no depth, no NEE, no MIS bookkeeping) and lets shadow rays
through it; the surface integrators treat it as a delta lobe that transmits everything.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import BSDF, BSDFFlags, BSDFSample


@register("bsdf", "null")
class Null(BSDF):
    """Mitsuba's `null`: passes all light straight through (a delta in the direction −wo, of
    weight 1); the boundary of a participating medium.

    Parameters: none
    """

    @classmethod
    def from_props(cls, props):
        return cls()

    flags = BSDFFlags.NULL

    def __repr__(self):
        return "Null()"

    @property
    def is_delta(self) -> bool:
        return True

    def eval(self, wo, wi, hit=None):
        return np.zeros((3, np.asarray(wo).shape[1]), np.float32)

    def pdf(self, wo, wi, hit=None):
        return np.zeros(np.asarray(wo).shape[1], np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        wo = np.asarray(wo, np.float32)
        n = wo.shape[1]
        return BSDFSample(-wo, np.ones((3, n), np.float32), np.zeros(n, np.float32), np.ones(n, bool),
                          is_null=np.ones(n, bool))

    def null_transmission(self, wo, hit=None) -> np.ndarray:
        """What a shadow ray keeps crossing it along −wo (3, n) (local): 1, (3, n)."""
        return np.ones((3, np.asarray(wo).shape[1]), np.float32)

    def to_mitsuba(self) -> dict:
        return {"type": "null"}

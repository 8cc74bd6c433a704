"""Mitsuba's `mask`: a surface that is only partly there (leaves cut out of a plane, lace).

With opacity a ∈ [0, 1] (default 0.5; the scalar lookup of a texture, clipped), the surface is
a·f_nested plus a null lobe of weight 1 − a that lets light pass straight through, wi = −wo,
as if there were no surface. Sampling takes the null pass with probability 1 − a (`u_lobe`,
rescaled for the nested BSDF's own choice otherwise): its weight is 1, and the nested
sample's weight is unchanged (a cancels the probability a of choosing it). `eval` and `pdf`
see only the nested part, scaled by a: the null lobe is a delta.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..textures import as_texture, texture_to_mitsuba
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at, nested_bsdfs


@register("bsdf", "mask")
class Mask(BSDF):
    """opacity: number or texture (default 0.5); nested: the BSDF where the surface is there.
    As in Mitsuba, a bitmap's alpha channel is dropped: give the opacity as its own texture.

    Parameters:
    - opacity (texture, 0.5): where the surface is there (its scalar lookup, clipped)
    - bsdf (nested bsdf): exactly one
    """

    def __init__(self, nested: BSDF, opacity=0.5):
        self.opacity = as_texture(opacity, "opacity")
        self.nested = nested
        self.flags = nested.flags | BSDFFlags.NULL
        if not self.opacity.is_constant:
            self.flags |= BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        return f"Mask({self.opacity!r}, {self.nested!r})"

    @classmethod
    def from_props(cls, props):
        opacity = props.texture("opacity", 0.5)
        inner = nested_bsdfs(props)
        if len(inner) != 1:
            raise props.where.error(f"a mask takes exactly one nested bsdf, found {len(inner)}")
        return cls(inner[0], opacity)

    def to_mitsuba(self) -> dict:
        a = self.opacity
        return {"type": "mask", "opacity": float(a.eval_1(None)[0]) if a.is_constant else texture_to_mitsuba(a),
                "bsdf": self.nested.to_mitsuba()}

    def albedo(self):
        return self.nested.albedo()

    def _a(self, hit, n):
        a = np.clip(self.opacity.eval_1(lookup_at(hit)), 0, 1).astype(np.float64)
        return np.broadcast_to(a, (n,))

    def eval(self, wo, wi, hit=None):
        return (self._a(hit, wo.shape[1]) * self.nested.eval(wo, wi, hit)).astype(np.float32)

    def pdf(self, wo, wi, hit=None):
        return (self._a(hit, wo.shape[1]) * self.nested.pdf(wo, wi, hit)).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("mask chooses between the surface and a null pass: sample() needs u_lobe")
        n = wo.shape[1]
        a = self._a(hit, n)
        u_lobe = np.asarray(u_lobe, np.float64)
        passes = u_lobe < 1 - a
        with np.errstate(divide="ignore", invalid="ignore"):
            rest = np.clip(np.nan_to_num((u_lobe - (1 - a)) / a), 0, np.nextafter(1, 0)).astype(np.float32)
        s = self.nested.sample(wo, u, rest, hit)
        eta = np.ones(n, np.float32) if s.eta is None else s.eta.copy()
        # the null pass: straight through, weight (1 − a)/(1 − a) = 1, a delta
        wi = np.where(passes, -np.asarray(wo, np.float32), s.wi).astype(np.float32)
        weight = np.where(passes, np.float32(1), s.weight).astype(np.float32)
        pdf = np.where(passes, 0, a * s.pdf).astype(np.float32)
        eta[passes] = 1
        return BSDFSample(wi, weight, pdf, passes | s.is_delta, eta, is_null=passes)

    def null_transmission(self, wo, hit=None) -> np.ndarray:
        """What a shadow ray keeps crossing the mask along −wo (volpath): 1 − a, (3, n)."""
        n = np.asarray(wo).shape[1]
        return np.broadcast_to(1 - self._a(hit, n), (3, n)).astype(np.float32)

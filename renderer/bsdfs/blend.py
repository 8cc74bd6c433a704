"""Mitsuba's `blendbsdf`: a mixture (1 − w)·f_0 + w·f_1 of two BSDFs, w ∈ [0, 1] per point.

`weight` is required (a number or a texture, its scalar lookup clipped to [0, 1]); in a scene
file the two nested BSDFs are taken in the alphanumeric order of their ids, as Mitsuba does.
Sampling picks child 1 with probability w (`u_lobe`, rescaled to [0, 1) for the child's own
lobe choice). A smooth sample is then weighted by the whole mixture, f cos / p with
p = (1 − w) p_0 + w p_1, so that `pdf` is the density `sample` really has; a delta sample keeps
its child's weight (the mixture coefficient cancels the probability of picking that child).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..textures import as_texture, texture_to_mitsuba
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at, nested_bsdfs


@register("bsdf", "blendbsdf")
class BlendBSDF(BSDF):
    """weight: number or texture (required); bsdf0, bsdf1: the two BSDFs (weight 0 → bsdf0).

    Parameters:
    - weight (texture): the share of the second BSDF, clipped to [0, 1]; required
    - bsdf (nested bsdf): exactly two, in the alphanumeric order of their ids
    """

    def __init__(self, weight, bsdf0: BSDF, bsdf1: BSDF):
        self.weight = as_texture(weight, "weight")
        self.bsdfs = (bsdf0, bsdf1)
        self.flags = bsdf0.flags | bsdf1.flags
        if not self.weight.is_constant:
            self.flags |= BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        return f"BlendBSDF({self.weight!r}, {self.bsdfs[0]!r}, {self.bsdfs[1]!r})"

    @classmethod
    def from_props(cls, props):
        weight = props.texture("weight")
        inner = nested_bsdfs(props)
        if len(inner) != 2:
            raise props.where.error(f"a blendbsdf takes exactly two nested bsdfs, found {len(inner)}")
        return cls(weight, *inner)

    def to_mitsuba(self) -> dict:
        w = self.weight
        return {"type": "blendbsdf",
                "weight": float(w.eval_1(None)[0]) if w.is_constant else texture_to_mitsuba(w),
                "a_first": self.bsdfs[0].to_mitsuba(), "b_second": self.bsdfs[1].to_mitsuba()}

    def albedo(self):
        w = np.float32(np.clip(self.weight.mean(), 0, 1))
        return (1 - w) * self.bsdfs[0].albedo() + w * self.bsdfs[1].albedo()

    def _w(self, hit, n):
        w = np.clip(self.weight.eval_1(lookup_at(hit)), 0, 1).astype(np.float64)
        return np.broadcast_to(w, (n,))

    def eval(self, wo, wi, hit=None):
        w = self._w(hit, wo.shape[1])
        f0, f1 = (b.eval(wo, wi, hit).astype(np.float64) for b in self.bsdfs)
        return ((1 - w) * f0 + w * f1).astype(np.float32)

    def pdf(self, wo, wi, hit=None):
        w = self._w(hit, wo.shape[1])
        p0, p1 = (b.pdf(wo, wi, hit).astype(np.float64) for b in self.bsdfs)
        return ((1 - w) * p0 + w * p1).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("blendbsdf chooses between two BSDFs: sample() needs u_lobe")
        n = wo.shape[1]
        w = self._w(hit, n)
        u_lobe = np.asarray(u_lobe, np.float64)
        second = u_lobe < w
        # the number left over after the choice, rescaled to [0, 1) for the child's own choice
        with np.errstate(divide="ignore", invalid="ignore"):
            rest = np.where(second, u_lobe / w, (u_lobe - w) / (1 - w))
        rest = np.clip(np.nan_to_num(rest), 0, np.nextafter(1, 0)).astype(np.float32)
        s = BSDFSample(np.zeros((3, n), np.float32), np.zeros((3, n), np.float32),
                       np.zeros(n, np.float32), np.zeros(n, bool), np.ones(n, np.float32))
        for child, on in ((self.bsdfs[0], ~second), (self.bsdfs[1], second)):
            if not on.any():
                continue
            part = child.sample(wo[:, on], u[:, on], rest[on], None if hit is None else hit.take(on))
            s.wi[:, on], s.weight[:, on], s.pdf[on], s.is_delta[on] = part.wi, part.weight, part.pdf, part.is_delta
            if part.eta is not None:
                s.eta[on] = part.eta
        smooth = ~s.is_delta & (s.pdf > 0)
        if smooth.any():
            # a smooth direction could have come from either child: weight by the mixture
            sub = None if hit is None else hit.take(smooth)
            wo_s, wi_s = wo[:, smooth], s.wi[:, smooth]
            f = self.eval(wo_s, wi_s, sub).astype(np.float64)
            p = self.pdf(wo_s, wi_s, sub).astype(np.float64)
            with np.errstate(divide="ignore", invalid="ignore"):
                s.weight[:, smooth] = np.where(p > 0, f * np.abs(wi_s[2]) / p, 0)
            s.pdf[smooth] = p
        return s

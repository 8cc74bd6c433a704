"""Mitsuba's `twosided`: shades the back face with the same one-sided BSDF as the front."""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFSample
from ..registry import register


def _to_upper(w, flip):
    """Mirror directions through the surface (z → −z) where `flip` is set."""
    out = w.copy()
    out[2] = np.where(flip, -w[2], w[2])
    return out


@register("bsdf", "twosided")
class TwoSided(BSDF):
    """Wraps a one-sided BSDF so that both faces reflect.

    Seen from below (wo.z < 0), both directions are mirrored to the upper side, the inner BSDF is
    used there, and a sampled direction is mirrored back.

    Parameters:
    - bsdf (nested bsdf): exactly one; Mitsuba's two different bsdfs per side are not supported
    """

    def __init__(self, inner: BSDF):
        self.inner = inner
        self.flags = inner.flags

    def __repr__(self):
        return f"TwoSided({self.inner!r})"

    @classmethod
    def from_props(cls, props):
        inner = props.plugins(("bsdf",))
        if len(inner) != 1:
            raise props.where.error(f"a twosided bsdf takes exactly one nested bsdf (found "
                                    f"{len(inner)}); a different bsdf per side is not supported")
        return cls(inner[0][1])

    def to_mitsuba(self) -> dict:
        return {"type": "twosided", "bsdf": self.inner.to_mitsuba()}

    def albedo(self):
        return self.inner.albedo()

    def batch_key(self):
        inner = self.inner.batch_key()
        return None if inner is None else ("twosided",) + inner

    @staticmethod
    def gather(bsdfs, which):
        inner = [b.inner for b in bsdfs]
        return TwoSided(type(inner[0]).gather(inner, which))

    def eval(self, wo, wi):
        back = wo[2] < 0
        return self.inner.eval(_to_upper(wo, back), _to_upper(wi, back))

    def pdf(self, wo, wi):
        back = wo[2] < 0
        return self.inner.pdf(_to_upper(wo, back), _to_upper(wi, back))

    def sample(self, wo, u):
        back = wo[2] < 0
        s = self.inner.sample(_to_upper(wo, back), u)
        s.wi = _to_upper(s.wi, back)
        return s

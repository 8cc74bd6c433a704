"""Mitsuba's `twosided`: shades the back face too, with the front's BSDF or a second one."""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFSample, nested_bsdfs
from ..registry import register


def _to_upper(w, flip):
    """Mirror directions through the surface (z → −z) where `flip` is set."""
    out = w.copy()
    out[2] = np.where(flip, -w[2], w[2])
    return out


@register("bsdf", "twosided")
class TwoSided(BSDF):
    """Wraps one-sided BSDFs so that both faces reflect.

    front: the BSDF of the side the normal points to; back: the BSDF of the other side
    (default: the same as the front, Mitsuba's `twosided` with one child). Seen from below
    (wo.z < 0), both directions are mirrored to the upper side, the back BSDF is used there,
    and a sampled direction is mirrored back.

    Parameters:
    - bsdf (nested bsdf): one (both sides) or two (front, back: in the order of their ids)
    """

    def __init__(self, inner: BSDF, back: BSDF | None = None):
        self.inner = inner
        self.back = back
        self.flags = inner.flags if back is None else inner.flags | back.flags

    def __repr__(self):
        return f"TwoSided({self.inner!r})" if self.back is None else f"TwoSided({self.inner!r}, {self.back!r})"

    @classmethod
    def from_props(cls, props):
        inner = nested_bsdfs(props)
        if len(inner) not in (1, 2):
            raise props.where.error(f"a twosided bsdf takes one nested bsdf (both sides) or two "
                                    f"(front, back), found {len(inner)}")
        return cls(*inner)

    def to_mitsuba(self) -> dict:
        if self.back is None:
            return {"type": "twosided", "bsdf": self.inner.to_mitsuba()}
        return {"type": "twosided", "a_front": self.inner.to_mitsuba(), "b_back": self.back.to_mitsuba()}

    def albedo(self):
        return self.inner.albedo()

    def batch_key(self):
        inner = self.inner.batch_key()
        return None if inner is None or self.back is not None else ("twosided",) + inner

    @staticmethod
    def gather(bsdfs, which):
        inner = [b.inner for b in bsdfs]
        return TwoSided(type(inner[0]).gather(inner, which))

    def _split(self, wo):
        """(back-facing mask, wo mirrored up): the side each ray is seen from."""
        back = wo[2] < 0
        return back, _to_upper(wo, back)

    def _each_side(self, back):
        """[(bsdf, mask)] for the front and the back rays; one pair (mask None: all) when one BSDF serves."""
        if self.back is None or not back.any():
            return [(self.inner, None)]
        if back.all():
            return [(self.back, None)]
        return [(self.inner, ~back), (self.back, back)]

    def eval(self, wo, wi, hit=None):
        back, up = self._split(wo)
        wi_up = _to_upper(wi, back)
        sides = self._each_side(back)
        if len(sides) == 1:
            return sides[0][0].eval(up, wi_up, hit)
        f = np.zeros((3, wo.shape[1]), np.float32)
        for bsdf, on in sides:
            f[:, on] = bsdf.eval(up[:, on], wi_up[:, on], None if hit is None else hit.take(on))
        return f

    def pdf(self, wo, wi, hit=None):
        back, up = self._split(wo)
        wi_up = _to_upper(wi, back)
        sides = self._each_side(back)
        if len(sides) == 1:
            return sides[0][0].pdf(up, wi_up, hit)
        p = np.zeros(wo.shape[1], np.float32)
        for bsdf, on in sides:
            p[on] = bsdf.pdf(up[:, on], wi_up[:, on], None if hit is None else hit.take(on))
        return p

    def eval_pdf(self, wo, wi, hit=None):
        """`eval` and `pdf` together, from the inner BSDFs' own `eval_pdf`."""
        back, up = self._split(wo)
        wi_up = _to_upper(wi, back)
        sides = self._each_side(back)
        if len(sides) == 1:
            return sides[0][0].eval_pdf(up, wi_up, hit)
        f = np.zeros((3, wo.shape[1]), np.float32)
        p = np.zeros(wo.shape[1], np.float32)
        for bsdf, on in sides:
            f[:, on], p[on] = bsdf.eval_pdf(up[:, on], wi_up[:, on], None if hit is None else hit.take(on))
        return f, p

    def sample(self, wo, u, u_lobe=None, hit=None):
        back, up = self._split(wo)
        sides = self._each_side(back)
        if len(sides) == 1:
            s = sides[0][0].sample(up, u, u_lobe, hit)
        else:
            n = wo.shape[1]
            s = BSDFSample(np.zeros((3, n), np.float32), np.zeros((3, n), np.float32),
                           np.zeros(n, np.float32), np.zeros(n, bool), np.ones(n, np.float32))
            for bsdf, on in sides:
                part = bsdf.sample(up[:, on], u[:, on], None if u_lobe is None else u_lobe[on],
                                   None if hit is None else hit.take(on))
                s.wi[:, on], s.weight[:, on], s.pdf[on], s.is_delta[on] = part.wi, part.weight, part.pdf, part.is_delta
                if part.eta is not None:
                    s.eta[on] = part.eta
        s.wi = _to_upper(s.wi, back)
        return s

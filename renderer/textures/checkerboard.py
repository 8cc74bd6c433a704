"""Mitsuba's `checkerboard` texture: two colours in 2×2 checks per unit square of uv.

With f = frac(uv') per axis (uv' = to_uv applied to uv), a point is color0 where f_u and f_v
fall on the same side of ½ (so [0, ½)² is color0) and color1 elsewhere. Defaults: color0 0.4,
color1 0.2. Mitsuba's scalar lookup (`eval_1`) swaps the two colours; we follow it so that a
checkerboard roughness or weight renders as in Mitsuba.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import Texture, as_texture, texture_to_mitsuba
from .bitmap import _to_uv_transform, apply_uv_transform, uv_transform


@register("texture", "checkerboard")
class Checkerboard(Texture):
    """color0, color1: constant values (numbers or rgb) or textures; to_uv: 4×4 affine map.

    Parameters:
    - color0 (texture, 0.4): the colour of [0, ½)² (and of the checks like it)
    - color1 (texture, 0.2): the other colour
    - to_uv (transform, identity): affine map applied to uv before the lookup
    """

    def __init__(self, color0=0.4, color1=0.2, to_uv=None):
        self.color0 = as_texture(color0, "color0")
        self.color1 = as_texture(color1, "color1")
        self.to_uv = uv_transform(to_uv)

    def __repr__(self):
        return f"Checkerboard({self.color0!r}, {self.color1!r})"

    @classmethod
    def from_props(cls, props):
        return cls(props.texture("color0", 0.4), props.texture("color1", 0.2), props.matrix("to_uv"))

    def to_mitsuba(self) -> dict:
        return {"type": "checkerboard", "color0": texture_to_mitsuba(self.color0),
                "color1": texture_to_mitsuba(self.color1), "to_uv": _to_uv_transform(self.to_uv)}

    def _same_side(self, uv) -> np.ndarray:
        uv = apply_uv_transform(self.to_uv, self._need_uv(uv))
        f = uv - np.floor(uv)
        return (f[0] > 0.5) == (f[1] > 0.5)

    def eval(self, uv):
        first = self._same_side(uv)
        return np.where(first, self.color0.eval(uv), self.color1.eval(uv)).astype(np.float32)

    def eval_1(self, uv):
        first = self._same_side(uv)
        # Mitsuba's scalar lookup has the colours the other way round
        return np.where(first, self.color1.eval_1(uv), self.color0.eval_1(uv)).astype(np.float32)

    def mean(self):
        return 0.5 * (self.color0.mean() + self.color1.mean())

    def max(self):
        return max(self.color0.max(), self.color1.max())

"""Mitsuba's `normalmap`: a texture that gives the shading normal directly.

The texture's rgb in [0, 1] is a normal n' = 2·rgb − 1 in the hit's tangent frame, whose first
axis follows ∂p/∂u (Mitsuba's shading frame: s = ∂p/∂u made perpendicular to the shading
normal, t = n × s; ours is rotated about n, so the map is read in Mitsuba's). The nested BSDF
then shades in the frame of n' (see `perturbed.py`, which also applies Mitsuba's flip of
invalid normals and its shadow-terminator term). The bitmap should be `raw` (a normal map stores
vectors, not sRGB colours).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..textures import texture_to_mitsuba
from .base import BSDF
from .perturbed import PerturbedFrameBSDF


@register("bsdf", "normalmap")
class NormalMap(PerturbedFrameBSDF):
    """A normal-mapped nested BSDF.

    Parameters:
    - normalmap (texture): the normals, rgb = (n + 1)/2 in the tangent frame
    - bsdf (nested bsdf): exactly one, shaded in the new frame
    - flip_invalid_normals (boolean, true): mirror a normal the viewer sees from behind
    - use_shadowing_function (boolean, true): Estevez et al.'s shadow-terminator term
    """

    def __init__(self, nested: BSDF, normalmap, flip_invalid_normals: bool = True,
                 use_shadowing_function: bool = True):
        self.nested = nested
        self.normalmap = normalmap
        self.flip_invalid_normals = bool(flip_invalid_normals)
        self.use_shadowing_function = bool(use_shadowing_function)
        self._init_flags()

    def __repr__(self):
        return f"NormalMap({self.normalmap!r}, {self.nested!r})"

    @classmethod
    def from_props(cls, props):
        if not props.has("normalmap"):
            raise props.where.error("a normalmap needs its texture named 'normalmap'")
        texture = props.texture("normalmap")
        flip = props.bool("flip_invalid_normals", True)
        shadowing = props.bool("use_shadowing_function", True)
        bsdfs = [obj for _, obj, _ in props.plugins(("bsdf",))]
        if len(bsdfs) != 1:
            raise props.where.error(f"a normalmap takes exactly one nested bsdf, found {len(bsdfs)}")
        return cls(bsdfs[0], texture, flip, shadowing)

    def to_mitsuba(self) -> dict:
        return {"type": "normalmap", "normalmap": texture_to_mitsuba(self.normalmap),
                "flip_invalid_normals": self.flip_invalid_normals,
                "use_shadowing_function": self.use_shadowing_function, "bsdf": self.nested.to_mitsuba()}

    def perturbation(self, hit, s_m, t_m):
        c = 2 * self.normalmap.eval(hit).astype(np.float64) - 1
        return s_m * c[0] + t_m * c[1] + np.stack([np.zeros_like(c[2]), np.zeros_like(c[2]), c[2]])

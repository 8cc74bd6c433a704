"""Mitsuba's `bumpmap`: a height texture that tilts the shading normal (bump mapping).

The scalar texture h(u, v) (scaled by `scale`) displaces the surface along its normal, and the
shading frame follows the displaced surface without moving it (Blinn 1978). With the tangents
∂p/∂u, ∂p/∂v of the hit and the gradient (h_u, h_v) of the texture, in the local frame of the
shading normal n = +z:

  ∂p/∂u' = ∂p/∂u + n·(h_u − n·∂p/∂u),   ∂p/∂v' = ∂p/∂v + n·(h_v − n·∂p/∂v),
  n' = ∂p/∂u' × ∂p/∂v', turned to the geometric normal's side.

(These are Mitsuba's formulas: the normal component of each tangent is *replaced* by the
texture's slope.) The gradient is that of the bilinear interpolant of the texture's luminance
(`Bitmap.eval_1_grad`), so a `nearest` bitmap bumps nothing; the texture is usually `raw`.
The nested BSDF then shades in the frame of n' (see `perturbed.py`, which also applies
Mitsuba's flip of invalid normals and its shadow-terminator term).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..textures import as_texture, texture_to_mitsuba
from .base import BSDF
from .perturbed import PerturbedFrameBSDF, cross


@register("bsdf", "bumpmap")
class BumpMap(PerturbedFrameBSDF):
    """A bump-mapped nested BSDF.

    Parameters:
    - texture (nested texture): the height field (its scalar lookup; any name)
    - scale (float, 1.0): multiplies the height
    - bsdf (nested bsdf): exactly one, shaded in the bumped frame
    - flip_invalid_normals (boolean, true): mirror a bumped normal the viewer sees from behind
    - use_shadowing_function (boolean, true): Estevez et al.'s shadow-terminator term
    """

    def __init__(self, nested: BSDF, texture, scale: float = 1.0, flip_invalid_normals: bool = True,
                 use_shadowing_function: bool = True):
        self.nested = nested
        self.texture = as_texture(texture, "texture")
        self.scale = float(scale)
        self.flip_invalid_normals = bool(flip_invalid_normals)
        self.use_shadowing_function = bool(use_shadowing_function)
        self._init_flags()

    def __repr__(self):
        return f"BumpMap({self.texture!r}, scale={self.scale}, {self.nested!r})"

    @classmethod
    def from_props(cls, props):
        scale = props.float("scale", 1.0)
        flip = props.bool("flip_invalid_normals", True)
        shadowing = props.bool("use_shadowing_function", True)
        found = props.plugins(("bsdf", "texture"))
        bsdfs = [obj for kind, obj, _ in found if kind == "bsdf"]
        textures = [obj for kind, obj, _ in found if kind == "texture"]
        if len(bsdfs) != 1 or len(textures) != 1:
            raise props.where.error(f"a bumpmap takes exactly one nested texture and one nested "
                                    f"bsdf, found {len(textures)} and {len(bsdfs)}")
        try:
            textures[0].eval_1_grad(np.zeros((2, 1), np.float32))
        except ValueError as e:
            raise props.where.error(str(e)) from None
        return cls(bsdfs[0], textures[0], scale, flip, shadowing)

    def to_mitsuba(self) -> dict:
        return {"type": "bumpmap", "scale": self.scale, "texture": texture_to_mitsuba(self.texture),
                "flip_invalid_normals": self.flip_invalid_normals,
                "use_shadowing_function": self.use_shadowing_function, "bsdf": self.nested.to_mitsuba()}

    def reference_tangent(self, hit, s_m):
        return np.asarray(hit.dp_du, np.float64)

    def perturbation(self, hit, s_m, t_m):
        grad = self.scale * self.texture.eval_1_grad(hit.uv).astype(np.float64)
        # replace each tangent's normal (z) component by the height's slope
        du, dv = np.array(hit.dp_du, np.float64), np.array(hit.dp_dv, np.float64)
        du[2], dv[2] = grad[0], grad[1]
        n = cross(du, dv)
        return np.where((np.asarray(hit.ng, np.float64) * n).sum(0) < 0, -n, n)

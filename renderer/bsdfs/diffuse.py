"""Mitsuba's `diffuse`: the one-sided Lambertian BRDF f = ρ/π (chapter 4)."""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFFlags, BSDFSample, lookup_at
from ..registry import register
from ..textures import Texture, texture_to_mitsuba
from ..sampling import cosine_hemisphere
from ..scene.export import rgb


@register("bsdf", "diffuse")
class Diffuse(BSDF):
    """Lambertian reflection with albedo ρ (rgb, each channel in [0, 1]).

    One-sided, as in Mitsuba: it reflects only when both wo and wi are above the surface
    (wrap it in `TwoSided` to shade both faces).

    Parameters:
    - reflectance (texture, 0.5): the albedo ρ, a colour or a texture
    """

    flags = BSDFFlags.DIFFUSE

    def __init__(self, reflectance):
        #: a texture of ρ when it varies over the surface (then `rho` holds its mean)
        self.texture = reflectance if isinstance(reflectance, Texture) and not reflectance.is_constant else None
        if self.texture is not None:
            self.flags = BSDFFlags.DIFFUSE | BSDFFlags.SPATIALLY_VARYING
            try:
                reflectance = self.texture.mean()
            except ValueError:
                # a texture without a mean (mesh_attribute): ρ is only ever looked up per hit
                reflectance = np.nan
        elif isinstance(reflectance, Texture):
            reflectance = reflectance.eval(None)
        rho = np.broadcast_to(np.asarray(reflectance, np.float32).reshape(-1, 1), (3, 1)) \
            if np.size(reflectance) in (1, 3) else np.asarray(reflectance, np.float32)
        # ρ as a column (3, 1), or one column per ray (3, n) when several materials are gathered
        self.rho = rho.reshape(3, 1).copy() if rho.size == 3 else rho.reshape(3, -1)

    def _rho(self, hit):
        """ρ (3, 1) or (3, n): the texture looked up at the hits, or the constant(s)."""
        return self.rho if self.texture is None else self.texture.eval(lookup_at(hit))

    @property
    def reflectance(self) -> np.ndarray:
        """ρ of a single material, (3,)."""
        return self.rho[:, 0]

    def __repr__(self):
        return f"Diffuse(reflectance={self.rho[:, 0].tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.texture("reflectance", 0.5))

    def to_mitsuba(self) -> dict:
        value = rgb(self.reflectance) if self.texture is None else texture_to_mitsuba(self.texture)
        return {"type": "diffuse", "reflectance": value}

    def albedo(self):
        if np.isnan(self.rho).any():
            raise ValueError(f"{self.texture!r} has no mean value: the albedo AOV cannot show it")
        return self.rho

    def batch_key(self):
        return ("diffuse",) if self.texture is None else None

    @staticmethod
    def gather(bsdfs, which):
        # `which` holds positions into bsdfs (the dispatch's groups): every index is in range,
        # so the gather skips numpy's bounds check (mode "clip", about half the cost)
        return Diffuse(np.take(np.concatenate([b.rho for b in bsdfs], 1), which, axis=1, mode="clip"))

    def eval(self, wo, wi, hit=None):
        # BEGIN EXERCISE ch04.lambertian-brdf
        upper = (wo[2] > 0) & (wi[2] > 0)
        # f_r = ρ/π: energy conserving, the same for every pair of directions
        return np.where(upper, self._rho(hit) / np.float32(np.pi), np.float32(0))
        # END EXERCISE

    def pdf(self, wo, wi, hit=None):
        upper = (wo[2] > 0) & (wi[2] > 0)
        # cosine-weighted sampling: p(wi) = cos θ_i / π per steradian
        return np.where(upper, wi[2] / np.float32(np.pi), np.float32(0)).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        wi, pdf = cosine_hemisphere(u)
        valid = (wo[2] > 0) & (pdf > 0)
        # weight = f·cos/pdf = (ρ/π)·cos θ / (cos θ/π) = ρ: the cosine and 1/π cancel
        weight = np.array(np.broadcast_to(self._rho(hit), wi.shape), np.float32)
        # no weight where the sample is invalid: zeroed in place, few lanes (faster than np.where)
        weight[:, ~valid] = 0
        return BSDFSample(wi, weight, np.where(valid, pdf, np.float32(0)), np.zeros(wi.shape[1], bool))

"""Mitsuba's `plastic`: a diffuse base under a smooth dielectric coating (chapter 9 and beyond).

Light meeting the coating is either reflected by it (a delta lobe: the mirror direction, with
the Fresnel reflectance F(cos θ_o)) or refracted into the base, where it scatters diffusely,
possibly many times between the base (albedo ρ) and the underside of the coating (which sends
back a share F_dr of diffuse light, the hemispherical average of Fresnel from inside). Summing
the geometric series of those internal bounces gives the diffuse lobe

    f_d(wo, wi) = ρ / (1 − F_dr) · (1/η²) · (1 − F(cos θ_o)) (1 − F(cos θ_i)) / π,

with `nonlinear` the per-colour series ρ / (1 − ρ F_dr) instead (which saturates colours, as
wet paint does). The 1/η² is the radiance leaving the coating spreading over a wider solid
angle. One-sided: 0 unless both directions are above the surface.

Sampling chooses the specular lobe with probability p_s ∝ F(cos θ_o)·w_s and the diffuse one
with p_d ∝ (1 − F(cos θ_o))(1 − w_s), normalised, where w_s = s̄ / (s̄ + d̄) compares the
means of the specular and diffuse reflectances. `pdf` is the diffuse part p_d·cos θ_i/π (the
delta lobe has no density).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import cosine_hemisphere
from ..scene.properties import located
from ..textures import as_texture, texture_to_mitsuba
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at
from .conductor import reflect
from .dielectric import ior_property, lookup_ior
from .fresnel import fresnel_dielectric, fresnel_diffuse_reflectance


class CoatedBase:
    """What `plastic` and `roughplastic` share: the IORs, reflectances and the lobe weight."""

    def _init_coating(self, int_ior, ext_ior, diffuse_reflectance, specular_reflectance, nonlinear):
        self.int_ior = lookup_ior(int_ior, "int_ior")
        self.ext_ior = lookup_ior(ext_ior, "ext_ior")
        if self.int_ior == self.ext_ior:
            raise ValueError("int_ior and ext_ior must differ: the coating would be invisible")
        #: relative IOR of the coating, inside over outside
        self.eta = self.int_ior / self.ext_ior
        self.diffuse_reflectance = as_texture(diffuse_reflectance, "diffuse_reflectance")
        self.specular_reflectance = as_texture(specular_reflectance, "specular_reflectance")
        self.nonlinear = bool(nonlinear)
        d, s = self.diffuse_reflectance.mean(), self.specular_reflectance.mean()
        #: w_s: how much of the sampling goes to the specular lobe before Fresnel
        self.specular_sampling_weight = s / (d + s) if d + s > 0 else 0.5
        textured = not (self.diffuse_reflectance.is_constant and self.specular_reflectance.is_constant)
        if textured:
            self.flags = self.flags | BSDFFlags.SPATIALLY_VARYING

    def _diffuse_albedo(self, uv, internal_reflectance):
        """ρ / (1 − R) or, nonlinear, ρ / (1 − ρ R): the diffuse base with its internal bounces."""
        rho = self.diffuse_reflectance.eval(uv)
        if self.nonlinear:
            return rho / (1 - rho * np.float32(internal_reflectance))
        return rho / np.float32(1 - internal_reflectance)

    def albedo(self):
        return self.diffuse_reflectance.eval(None) if self.diffuse_reflectance.is_constant \
            else np.full((3, 1), self.diffuse_reflectance.mean(), np.float32)

    @staticmethod
    def _coating_props(props) -> dict:
        return {"int_ior": ior_property(props, "int_ior", "polypropylene"),
                "ext_ior": ior_property(props, "ext_ior", "air"),
                "diffuse_reflectance": props.texture("diffuse_reflectance", 0.5),
                "specular_reflectance": props.texture("specular_reflectance", 1.0),
                "nonlinear": props.bool("nonlinear", False)}

    def _coating_export(self) -> dict:
        return {"int_ior": float(self.int_ior), "ext_ior": float(self.ext_ior),
                "diffuse_reflectance": texture_to_mitsuba(self.diffuse_reflectance),
                "specular_reflectance": texture_to_mitsuba(self.specular_reflectance),
                "nonlinear": self.nonlinear}


@register("bsdf", "plastic")
class Plastic(CoatedBase, BSDF):
    """Mitsuba's `plastic` (see the module docstring); reflectances may be textures.

    Parameters:
    - int_ior (float or string, "polypropylene"): the coating's index, 1.49
    - ext_ior (float or string, "air"): the outside's index, 1.000277
    - diffuse_reflectance (texture, 0.5): the base's albedo ρ
    - specular_reflectance (texture, 1.0): factor on the coating's reflection
    - nonlinear (boolean, false): the per-colour series ρ/(1 − ρ F_dr)
    """

    flags = BSDFFlags.DIFFUSE | BSDFFlags.DELTA

    def __init__(self, int_ior="polypropylene", ext_ior="air", diffuse_reflectance=0.5,
                 specular_reflectance=1.0, nonlinear=False):
        self._init_coating(int_ior, ext_ior, diffuse_reflectance, specular_reflectance, nonlinear)
        #: F_dr of the coating's underside: diffuse light from inside, IOR 1/η
        self.fdr_int = fresnel_diffuse_reflectance(1 / self.eta)

    def __repr__(self):
        return f"Plastic(int_ior={self.int_ior:g}, ext_ior={self.ext_ior:g}, nonlinear={self.nonlinear})"

    @classmethod
    def from_props(cls, props):
        with located(props.where):
            return cls(**cls._coating_props(props))

    def to_mitsuba(self) -> dict:
        return {"type": "plastic", **self._coating_export()}

    def _lobe_probabilities(self, F_o):
        """(p_s, p_d) (n,) float64: the normalised chances of the specular and diffuse lobes."""
        ws = self.specular_sampling_weight
        p_s = F_o * ws
        p_d = (1 - F_o) * (1 - ws)
        total = p_s + p_d
        return p_s / total, p_d / total

    def _diffuse_value(self, wo, wi, uv):
        """f_d (3, n) float64 and the Fresnel factor F(cos θ_o) (n,)."""
        F_o = fresnel_dielectric(wo[2], self.eta)[0].astype(np.float64)
        F_i = fresnel_dielectric(wi[2], self.eta)[0].astype(np.float64)
        transmitted = (1 - F_o) * (1 - F_i) / (self.eta * self.eta * np.pi)
        return self._diffuse_albedo(uv, self.fdr_int) * transmitted, F_o

    def eval(self, wo, wi, hit=None):
        upper = (wo[2] > 0) & (wi[2] > 0)
        f, _ = self._diffuse_value(wo, wi, lookup_at(hit))
        return np.where(upper, f, 0).astype(np.float32)

    def pdf(self, wo, wi, hit=None):
        upper = (wo[2] > 0) & (wi[2] > 0)
        F_o = fresnel_dielectric(wo[2], self.eta)[0].astype(np.float64)
        p_d = self._lobe_probabilities(F_o)[1]
        return np.where(upper, p_d * wi[2] / np.pi, 0).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("plastic chooses between two lobes: sample() needs u_lobe")
        wo = np.asarray(wo, np.float32)
        uv = lookup_at(hit)
        n = wo.shape[1]
        F_o = fresnel_dielectric(wo[2], self.eta)[0].astype(np.float64)
        p_s, p_d = self._lobe_probabilities(F_o)
        specular = np.asarray(u_lobe) < p_s
        wi_d, _ = cosine_hemisphere(u)
        wi = np.where(specular, reflect(wo), wi_d).astype(np.float32)
        f_d, _ = self._diffuse_value(wo, wi, uv)
        pdf_d = p_d * wi[2] / np.pi
        with np.errstate(divide="ignore", invalid="ignore"):
            # specular: F·spec / p_s (the delta's cosine cancels); diffuse: f_d cos / (p_d cos/π)
            w_s = self.specular_reflectance.eval(uv) * (F_o / p_s)
            w_d = f_d * wi[2] / pdf_d
        valid = (wo[2] > 0) & (wi[2] > 0)
        weight = np.where(valid, np.where(specular, w_s, w_d), 0)
        pdf = np.where(valid & ~specular, pdf_d, 0)
        # a reflection: no crossing, η = 1 (None)
        return BSDFSample(wi, weight.astype(np.float32), pdf.astype(np.float32), specular & valid)

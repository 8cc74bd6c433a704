"""Mitsuba's `roughdielectric`: a rough interface between two transparent media (frosted glass).

Each microfacet is a smooth dielectric (`dielectric.py`): light from the viewer is reflected
by a facet with normal m with probability F(wo·m), or refracted through it. For a pair of
directions the facet that connects them is fixed by the generalised half vector

    m ∝ wo + wi            (reflection: both on one side),
    m ∝ wo + η·wi          (transmission; η = η_far/η_near of the crossing, wi on the far side),

turned to the upper side. Counting those facets (D), the unmasked ones (G = G1(wo) G1(wi)),
their Fresnel share and the change of measure from m to wi gives

    f_r = F D G / (4 |cos θ_o| |cos θ_i|),
    f_t = (1 − F) D G |wo·m| |wi·m| / (|cos θ_o| |cos θ_i| (wo·m + η wi·m)²) · (η²/η²),

where, for radiance, the η² of the Jacobian is cancelled by the 1/η² by which refraction
compresses radiance (Mitsuba's convention, as for `dielectric`). The exterior is the side the
normal points to: η = int_ior/ext_ior when the viewer is outside (cos θ_o > 0), 1/η inside.

Sampling draws a facet normal from the visible normals of wo (or ∝ D cos θ_m with α scaled by
1.2 − 0.2 √|cos θ_o|, as Mitsuba does without visible normals), then reflects with probability
F(wo·m) (`u_lobe`) or refracts. The density per steradian of wi is the normal's density times
the lobe probability times |∂m/∂wi|: 1/(4 |wi·m|) for reflection, η² |wi·m|/(wo·m + η wi·m)²
for transmission. A sample that lands on the wrong side for its lobe is rejected.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb
from ..scene.properties import located
from ..textures import as_texture, texture_to_mitsuba
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at, tint_at, tint_parameter, tint_to_mitsuba
from .dielectric import ior_property, lookup_ior
from .fresnel import fresnel_dielectric
from .microfacet import MicrofacetDistribution, _normalize, _uniforms


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@register("bsdf", "roughdielectric")
class RoughDielectric(BSDF):
    """Mitsuba's `roughdielectric` (see the module docstring). Difference from Mitsuba: the
    Beckmann G1 is the exact one (Mitsuba's is a rational fit, within 0.35 %).

    Parameters:
    - distribution (string, "beckmann"): "beckmann" or "ggx"
    - alpha (texture, 0.1): isotropic roughness, a number or a texture
    - alpha_u (texture): roughness along the local x (with alpha_v)
    - alpha_v (texture): roughness along the local y (with alpha_u)
    - int_ior (float or string, "bk7"): interior index
    - ext_ior (float or string, "air"): exterior index
    - specular_reflectance (texture, 1.0): tint of the reflection
    - specular_transmittance (texture, 1.0): tint of the refraction
    - sample_visible (boolean, true): sample the visible normals
    """

    flags = BSDFFlags.GLOSSY | BSDFFlags.TRANSMISSION

    def __init__(self, distribution="beckmann", alpha=None, alpha_u=None, alpha_v=None,
                 int_ior="bk7", ext_ior="air", specular_reflectance=1.0,
                 specular_transmittance=1.0, sample_visible=True, beckmann_g1="exact"):
        if (alpha_u is None) != (alpha_v is None):
            raise ValueError("an anisotropic roughness needs both alpha_u and alpha_v")
        if alpha_u is not None and alpha is not None:
            raise ValueError("give either alpha or alpha_u/alpha_v, not both")
        if alpha_u is None:
            alpha_u = alpha_v = 0.1 if alpha is None else alpha
        self.alpha_u = as_texture(alpha_u, "alpha_u")
        self.alpha_v = as_texture(alpha_v, "alpha_v")
        textured = not (self.alpha_u.is_constant and self.alpha_v.is_constant)
        if textured:
            self.flags = self.flags | BSDFFlags.SPATIALLY_VARYING
        self.int_ior = lookup_ior(int_ior, "int_ior")
        self.ext_ior = lookup_ior(ext_ior, "ext_ior")
        if self.int_ior == self.ext_ior:
            raise ValueError("int_ior and ext_ior must differ (use `null` for no interface)")
        #: relative IOR across the interface, inside over outside
        self.eta = self.int_ior / self.ext_ior
        #: the constant tints (3,) and, where they vary over the surface, their textures
        self.specular_reflectance, self.reflectance_texture = tint_parameter(
            specular_reflectance, "specular_reflectance")
        self.specular_transmittance, self.transmittance_texture = tint_parameter(
            specular_transmittance, "specular_transmittance")
        if self.reflectance_texture is not None or self.transmittance_texture is not None:
            self.flags = self.flags | BSDFFlags.SPATIALLY_VARYING
        self.sample_visible = bool(sample_visible)
        self.distribution = MicrofacetDistribution(
            distribution, float(self.alpha_u.eval_1(None)[0]) if not textured else 0.1,
            float(self.alpha_v.eval_1(None)[0]) if not textured else None, beckmann_g1=beckmann_g1)

    def __repr__(self):
        return (f"RoughDielectric({self.distribution.kind}, alpha_u={self.alpha_u!r}, "
                f"int_ior={self.int_ior:g}, ext_ior={self.ext_ior:g})")

    @classmethod
    def from_props(cls, props):
        kwargs = {"distribution": props.string("distribution", "beckmann", choices=("beckmann", "ggx")),
                  "int_ior": ior_property(props, "int_ior", "bk7"),
                  "ext_ior": ior_property(props, "ext_ior", "air"),
                  "specular_reflectance": props.texture("specular_reflectance", 1.0),
                  "specular_transmittance": props.texture("specular_transmittance", 1.0),
                  "sample_visible": props.bool("sample_visible", True)}
        for key in ("alpha", "alpha_u", "alpha_v"):
            if props.has(key):
                kwargs[key] = props.texture(key, mode="unbounded")
        with located(props.where):
            return cls(**kwargs)

    def to_mitsuba(self) -> dict:
        def alpha(t):
            return float(t.eval_1(None)[0]) if t.is_constant else texture_to_mitsuba(t)
        return {"type": "roughdielectric", "distribution": self.distribution.kind,
                "alpha_u": alpha(self.alpha_u), "alpha_v": alpha(self.alpha_v),
                "int_ior": float(self.int_ior), "ext_ior": float(self.ext_ior),
                "specular_reflectance": tint_to_mitsuba(self.specular_reflectance, self.reflectance_texture),
                "specular_transmittance": tint_to_mitsuba(self.specular_transmittance, self.transmittance_texture),
                "sample_visible": self.sample_visible}

    def albedo(self):
        return self.specular_reflectance[:, None]

    def _distr(self, uv, cos_o=None):
        """The distribution at these hits: per-ray α from textures, and Mitsuba's sampling
        α scale 1.2 − 0.2 √|cos θ_o| when `cos_o` is given and visible normals are off."""
        d = self.distribution
        textured = bool(self.flags & BSDFFlags.SPATIALLY_VARYING)
        if textured:
            d = d.with_alpha(self.alpha_u.eval_1(uv), self.alpha_v.eval_1(uv))
        if cos_o is not None and not self.sample_visible:
            scale = 1.2 - 0.2 * np.sqrt(np.abs(np.asarray(cos_o, np.float64)))
            d = d.with_alpha(d.alpha_u * scale, d.alpha_v * scale)
        return d

    def _geometry(self, wo, wi):
        """The half vector and friends for pairs (wo, wi) (3, n) float64: (reflect, eta, m,
        wo·m, wi·m), m the generalised half vector turned to m_z ≥ 0."""
        cos_o, cos_i = wo[2], wi[2]
        reflect = cos_o * cos_i > 0
        eta = np.where(cos_o > 0, self.eta, 1.0 / self.eta)
        m = _normalize(wo + wi * np.where(reflect, 1.0, eta))
        m = m * np.where(m[2] < 0, -1.0, 1.0)
        return reflect, eta, m, _dot(wo, m), _dot(wi, m)

    def eval(self, wo, wi, hit=None):
        wo = np.asarray(wo, np.float64)
        wi = np.asarray(wi, np.float64)
        d = self._distr(lookup_at(hit))
        reflect, eta, m, dot_o, dot_i = self._geometry(wo, wi)
        D = d._D(m)
        G = d._G1(wo, m) * d._G1(wi, m)
        F = fresnel_dielectric(dot_o, self.eta)[0].astype(np.float64)
        cos_oi = np.abs(wo[2] * wi[2])
        with np.errstate(divide="ignore", invalid="ignore"):
            f_r = F * D * G / (4 * cos_oi)
            f_t = np.abs((1 - F) * D * G * dot_o * dot_i / (cos_oi * (dot_o + eta * dot_i) ** 2))
        f = np.where(reflect, self.specular_reflectance[:, None] * f_r,
                     self.specular_transmittance[:, None] * f_t)
        if self.reflectance_texture is not None or self.transmittance_texture is not None:
            f = f * np.where(reflect, tint_at(self.reflectance_texture, hit),
                             tint_at(self.transmittance_texture, hit))
        ok = (wo[2] != 0) & (wi[2] != 0) & (D > 0)
        return np.where(ok, f, 0).astype(np.float32)

    def _pdf(self, wo, wi, uv):
        reflect, eta, m, dot_o, dot_i = self._geometry(wo, wi)
        # the facet must face both directions from their own sides
        facing = (dot_o * wo[2] > 0) & (dot_i * wi[2] > 0)
        d = self._distr(uv, wo[2])
        wo_up = wo * np.where(wo[2] < 0, -1.0, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.sample_visible:
                p_m = d._D(m) * d._G1(wo_up, m) * np.abs(_dot(wo_up, m)) / wo_up[2]
            else:
                p_m = d._D(m) * m[2]
            jacobian = np.where(reflect, 1 / (4 * np.abs(dot_i)),
                                eta * eta * np.abs(dot_i) / (dot_o + eta * dot_i) ** 2)
        F = fresnel_dielectric(dot_o, self.eta)[0].astype(np.float64)
        pdf = p_m * np.where(reflect, F, 1 - F) * jacobian
        return np.where(facing & (wo[2] != 0) & (wi[2] != 0) & np.isfinite(pdf), pdf, 0)

    def pdf(self, wo, wi, hit=None):
        return self._pdf(np.asarray(wo, np.float64), np.asarray(wi, np.float64), lookup_at(hit)).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("roughdielectric chooses between reflection and refraction: "
                             "sample() needs u_lobe")
        wo = np.asarray(wo, np.float32)
        wo64 = wo.astype(np.float64)
        uv = lookup_at(hit)
        d = self._distr(uv, wo64[2])
        side = np.where(wo64[2] < 0, -1.0, 1.0)
        uu = _uniforms(u)
        m = d._visible_normals(wo64 * side, uu) if self.sample_visible else d._normals(uu)
        dot_o = _dot(wo64, m)
        F, cos_t, eta_it = (a.astype(np.float64) for a in fresnel_dielectric(dot_o, self.eta))
        reflected = np.asarray(u_lobe) <= F
        inv = 1.0 / eta_it
        wi_r = 2 * dot_o * m - wo64
        wi_t = m * (dot_o * inv + cos_t) - wo64 * inv
        wi = np.where(reflected, wi_r, wi_t).astype(np.float32)
        wi64 = wi.astype(np.float64)
        # reflections must stay on the viewer's side and refractions cross; others are lost
        right_side = np.where(reflected, wi64[2] * wo64[2] > 0, wi64[2] * wo64[2] < 0)
        pdf = np.where(right_side, self._pdf(wo64, wi64, uv), 0)
        f = self.eval(wo, wi, hit).astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(pdf > 0, f * np.abs(wi64[2]) / pdf, 0)
        eta = np.where(reflected, 1.0, eta_it)
        n = wo.shape[1]
        return BSDFSample(wi, weight.astype(np.float32), pdf.astype(np.float32), np.zeros(n, bool),
                          eta.astype(np.float32))

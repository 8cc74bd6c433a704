"""Mitsuba's `roughconductor`: a rough metal, the microfacet BRDF of Cook–Torrance/Walter (chapter 9).

Every microfacet is a perfect mirror, so light from wi reaches wo only through the facets whose
normal is the half vector h = (wo + wi)/|wo + wi|. Counting those facets (D), the ones neither
shadowed nor masked (G), their Fresnel reflectance (F) and the change of measure from facet
normals to reflected directions gives

    f(wo, wi) = F(wo·h) D(h) G(wo, wi, h) / (4 cos θ_o cos θ_i).

Sampling draws a facet normal m and mirrors wo about it: wi = 2(wo·m)m − wo. Reflection maps
a solid angle dω_m around m onto dω_i = 4 |wo·m| dω_m around wi, so a normal density p(m) per
steradian of m becomes p(m) / (4 |wo·m|) per steradian of wi.
"""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFFlags, BSDFSample, lookup_at, tint_at, tint_parameter, tint_to_mitsuba
from ..textures import Texture, as_texture, texture_to_mitsuba
from .fresnel import fresnel_conductor
from .microfacet import MicrofacetDistribution, _normalize, _uniforms
from ..registry import register
from ..scene.export import rgb
from ..scene.properties import located

__all__ = ["RoughConductor", "CONDUCTOR_PRESETS", "conductor_ior"]

#: Mitsuba's named conductors (`material`), as the (eta, k) rgb triples its rgb variants use:
#: read from Mitsuba 3.9 (`scalar_rgb`: the tabulated spectra integrated against the sRGB
#: curves without an illuminant, negative channels clamped to 0 as Mitsuba does, with a
#: warning). "none" is Mitsuba's default, η = 0, k = 1, for which the Fresnel factor is exactly 1.
CONDUCTOR_PRESETS = {
    "none": ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
    "a-C": ((2.944046, 2.227136, 1.968162), (0.8874649, 0.7992985, 0.81529)),
    "Ag": ((0.1552762, 0.116728, 0.1383876), (4.828354, 3.122222, 2.146901)),
    "Al": ((1.657501, 0.8804047, 0.5212445), (9.223811, 6.269502, 4.837004)),
    "AlAs": ((3.605296, 3.232938, 2.216319), (0.0006794373, 0, 0.007512709)),
    "AlAs_palik": ((3.605296, 3.232938, 2.216319), (0.0006794373, 0, 0.007512709)),
    "AlSb": ((0, 4.139375, 4.669254), (0, 0.09400908, 1.30057)),
    "AlSb_palik": ((0, 4.139375, 4.669254), (0, 0.09400908, 1.30057)),
    "Au": ((0.143036, 0.3753071, 1.442045), (3.982997, 2.385556, 1.603359)),
    "Be": ((4.185012, 3.185029, 2.784061), (3.835466, 3.010122, 2.868994)),
    "Cr": ((4.369668, 2.916505, 1.654905), (5.206547, 4.231306, 3.754699)),
    "CsI": ((2.1449, 1.702319, 1.662427), (0, 0, 0)),
    "Cu": ((0.2010055, 0.9237495, 1.102215), (3.913262, 2.453045, 2.14209)),
    "Cu_palik": ((0.2132285, 0.9197154, 1.102411), (3.921873, 2.457332, 2.136584)),
    "Cu2O": ((3.551773, 2.94987, 2.751875), (0.114207, 0.1938969, 0.6061339)),
    "CuO": ((3.247541, 2.447805, 2.21022), (0.5210896, 0.5700307, 0.7221789)),
    "d-C": ((2.70872, 2.318826, 2.228898), (0, 0, 0)),
    "Hg": ((2.398939, 1.440028, 0.9095704), (6.327587, 4.371925, 3.421764)),
    "HgTe": ((4.77904, 3.231196, 2.659901), (1.631613, 1.58081, 1.729287)),
    "Ir": ((3.0863, 2.082191, 1.617915), (5.592153, 4.067088, 3.267312)),
    "K": ((0.06404319, 0.04640977, 0.03818491), (2.1042, 1.34894, 0.9131259)),
    "Li": ((0.2657909, 0.1956183, 0.2209486), (3.540155, 2.311123, 1.668607)),
    "MgO": ((2.089584, 1.650723, 1.594879), (4.332695e-12, 0, 2.498646e-11)),
    "Mo": ((4.483974, 3.525131, 2.77631), (4.111437, 3.420827, 3.150607)),
    "Na_palik": ((0.06026936, 0.05614095, 0.06198843), (3.179273, 2.11249, 1.579041)),
    "Nb": ((3.420074, 2.790093, 2.395629), (3.441395, 2.737666, 2.579746)),
    "Ni_palik": ((2.367305, 1.663373, 1.467078), (4.498812, 3.050153, 2.345439)),
    "Rh": ((2.585793, 1.860216, 1.554263), (6.78226, 4.702987, 3.976073)),
    "Se": ((4.058311, 2.842935, 2.820853), (0.7540495, 0.6384435, 0.5218076)),
    "Se_palik": ((4.058311, 2.842935, 2.820853), (0.7540495, 0.6384435, 0.5218076)),
    "SiC": ((3.172342, 2.525972, 2.479371), (7.537664e-07, 0, 1.019253e-05)),
    "SnTe": ((4.52425, 1.981645, 1.281591), (0, 0, 0)),
    "Ta": ((2.062721, 2.392939, 2.627929), (2.40836, 1.741486, 1.947028)),
    "Te": ((7.390234, 4.482105, 2.637106), (3.256022, 3.527059, 3.292054)),
    "ThF4": ((1.830714, 1.442229, 1.387648), (0, 0, 0)),
    "TiC": ((3.700528, 2.837422, 2.582287), (3.265635, 2.351589, 2.172791)),
    "TiN": ((1.64845, 1.150516, 1.379823), (3.368328, 1.943498, 1.102068)),
    "TiO2": ((3.45661, 2.801736, 2.905175), (0.0001052648, 0, 0.0006528865)),
    "VC": ((3.657566, 2.752736, 2.532672), (3.068301, 2.198687, 1.963193)),
    "V_palik": ((4.277582, 3.512949, 2.761071), (3.491301, 2.889455, 3.111522)),
    "VN": ((2.865602, 2.119189, 1.940091), (3.032243, 2.056116, 1.616306)),
    "W": ((4.370817, 3.300246, 2.998407), (3.500641, 2.604874, 2.273233)),
}


def _rgb(value, name: str) -> np.ndarray:
    v = np.asarray(value, dtype=np.float64)
    if v.size not in (1, 3) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be a finite number or an rgb triple, got {value!r}")
    return np.broadcast_to(v.reshape(-1), (3,)).astype(np.float32)


def conductor_ior(material: str = "none", eta=None, k=None):
    """The complex IOR (eta (3,), k (3,) float32) of a conductor, following Mitsuba's rules.

    With `eta` given or `material = "none"`, eta and k default to 0 and 1 (a perfect mirror);
    otherwise `material` names a preset of `CONDUCTOR_PRESETS`. Giving both `eta` and a
    material other than "none" is an error, as in Mitsuba.
    """
    if eta is not None or material == "none":
        if material != "none":
            raise ValueError(f"give either eta/k or material ({material!r}), not both")
        return _rgb(0.0 if eta is None else eta, "eta"), _rgb(1.0 if k is None else k, "k")
    if k is not None:
        raise ValueError(f"k is given without eta for material {material!r}: give both eta and k, "
                         "or a material alone")
    if material not in CONDUCTOR_PRESETS:
        raise ValueError(f"unknown conductor material {material!r}; supported: "
                         f"{', '.join(CONDUCTOR_PRESETS)} (or give eta and k as rgb)")
    e, kk = CONDUCTOR_PRESETS[material]
    return _rgb(e, "eta"), _rgb(kk, "k")


@register("bsdf", "roughconductor")
class RoughConductor(BSDF):
    """Mitsuba's `roughconductor`: microfacet reflection from a metal, one-sided (0 below).

    distribution: "beckmann" (default) or "ggx". alpha: isotropic roughness α (default 0.1),
    or alpha_u and alpha_v together for an anisotropic surface (α along the local x and y).
    material / eta / k: the complex IOR, see `conductor_ior` (default: material "none", F = 1).
    specular_reflectance: rgb factor on top of Fresnel (default 1). sample_visible: sample the
    visible normals (default, as in Mitsuba) or normals ∝ D(m) cos θ_m. beckmann_g1: "exact"
    (default) or "mitsuba" (Mitsuba's rational fit of the Beckmann G1, see `microfacet.py`).
    Difference from Mitsuba: the Beckmann G1 is the exact one (the scene file cannot choose).

    Parameters:
    - distribution (string, "beckmann"): "beckmann" or "ggx"
    - alpha (texture, 0.1): isotropic roughness, a number or a texture
    - alpha_u (texture): roughness along the local x (with alpha_v)
    - alpha_v (texture): roughness along the local y (with alpha_u)
    - material (string, "none"): a named metal of CONDUCTOR_PRESETS, or give eta and k
    - eta (color): real part of the index of refraction
    - k (color): imaginary part
    - specular_reflectance (texture, 1.0): factor on top of the Fresnel term
    - sample_visible (boolean, true): sample the visible normals
    """

    flags = BSDFFlags.GLOSSY
    #: NEE's evaluation and the sample at one vertex share Smith's term of wo (`for_vertex`)
    keeps_wo_terms = True

    def __init__(self, distribution: str = "beckmann", alpha=None, alpha_u=None, alpha_v=None,
                 material: str = "none", eta=None, k=None, specular_reflectance=1.0,
                 sample_visible: bool = True, beckmann_g1: str = "exact"):
        if (alpha_u is None) != (alpha_v is None):
            raise ValueError("an anisotropic roughness needs both alpha_u and alpha_v")
        if alpha_u is not None and alpha is not None:
            raise ValueError("give either alpha or alpha_u/alpha_v, not both")
        if alpha_u is None:
            alpha_u = alpha_v = 0.1 if alpha is None else alpha
        #: roughness textures, when α varies over the surface (None for constant roughness)
        self.alpha_textures = None
        if isinstance(alpha_u, Texture) or isinstance(alpha_v, Texture):
            tu, tv = as_texture(alpha_u, "alpha_u"), as_texture(alpha_v, "alpha_v")
            if tu.is_constant and tv.is_constant:
                alpha_u, alpha_v = float(tu.eval_1(None)[0]), float(tv.eval_1(None)[0])
            else:
                self.alpha_textures = (tu, tv)
                self.flags = BSDFFlags.GLOSSY | BSDFFlags.SPATIALLY_VARYING
                alpha_u, alpha_v = tu.mean(), tv.mean()
        self.distribution = MicrofacetDistribution(distribution, float(alpha_u), float(alpha_v),
                                                   beckmann_g1=beckmann_g1)
        self.eta, self.k = conductor_ior(material, eta, k)
        self.perfect_mirror = bool(np.all(self.eta == 0) and np.all(self.k == 1))
        #: the constant tint (3,) and, when it varies over the surface, its texture
        self.specular_reflectance, self.reflectance_texture = tint_parameter(
            specular_reflectance, "specular_reflectance")
        if self.reflectance_texture is not None:
            self.flags = self.flags | BSDFFlags.SPATIALLY_VARYING
        self.sample_visible = bool(sample_visible)

    def __repr__(self):
        d = self.distribution
        return (f"RoughConductor({d.kind}, alpha_u={d.alpha_u:g}, alpha_v={d.alpha_v:g}, "
                f"eta={self.eta.tolist()}, k={self.k.tolist()}, "
                f"sample_visible={self.sample_visible})")

    @classmethod
    def from_props(cls, props):
        kwargs = {"distribution": props.string("distribution", "beckmann",
                                               choices=("beckmann", "ggx")),
                  "material": props.string("material", "none"),
                  "specular_reflectance": props.texture("specular_reflectance", 1.0),
                  "sample_visible": props.bool("sample_visible", True)}
        for key in ("alpha", "alpha_u", "alpha_v"):
            if props.has(key):
                kwargs[key] = props.texture(key, mode="unbounded")
        for key in ("eta", "k"):
            if props.has(key):
                kwargs[key] = props.color(key, mode="unbounded")
        with located(props.where):
            return cls(**kwargs)

    def to_mitsuba(self) -> dict:
        dist = self.distribution
        d = {"type": "roughconductor", "distribution": dist.kind, "alpha_u": float(dist.alpha_u),
             "alpha_v": float(dist.alpha_v), "sample_visible": bool(self.sample_visible),
             "specular_reflectance": tint_to_mitsuba(self.specular_reflectance, self.reflectance_texture)}
        if self.alpha_textures is not None:
            d["alpha_u"], d["alpha_v"] = (texture_to_mitsuba(t) for t in self.alpha_textures)
        if self.perfect_mirror:
            d["material"] = "none"
        else:
            d.update(eta=rgb(self.eta), k=rgb(self.k))
        return d

    def albedo(self):
        return (self.fresnel(np.ones(1))[:, 0] * self.specular_reflectance).astype(np.float32)

    def fresnel(self, cos_h: np.ndarray) -> np.ndarray:
        """F(cos θ_h) (3, n) for the cosine between the view direction and the facet normal."""
        if self.perfect_mirror:
            return np.ones((3, np.size(cos_h)), np.float32)
        return fresnel_conductor(np.asarray(cos_h), self.eta, self.k)

    def _distr(self, hit):
        """The distribution at these hits (per-ray α from the roughness textures)."""
        if self.alpha_textures is None:
            return self.distribution
        tu, tv = self.alpha_textures
        uv = lookup_at(hit)
        return self.distribution.with_alpha(tu.eval_1(uv), tv.eval_1(uv))

    def _terms(self, wo, wi, shadowing: bool = True, hit=None):
        """The pieces shared by eval, pdf and sample, in the distribution's precision (`dtype`:
        float32 unless the lobe is narrow): (upper, cos_o, cos_i, D, G1(wo), G1(wi), wo·h,
        h_z) for the half vector h of wo and wi, both (3, n). With `shadowing=False` G1(wi) is
        left out (None): the pdf does not need it."""
        d = self._distr(hit)
        wo_given = wo
        wo = np.asarray(wo, dtype=d.dtype)
        wi = np.asarray(wi, dtype=d.dtype)
        cos_o, cos_i = wo[2], wi[2]
        # one-sided: reflection needs both directions above the surface
        upper = (cos_o > 0) & (cos_i > 0)
        h = _normalize(wo + wi)
        D = d._D(h)
        # Smith's 1/(1 + Λ(wo)) depends on wo alone: NEE's evaluation and the sample at one
        # vertex share it (`BSDF._wo_terms`)
        g1_o = d._G1(wo, h, self._wo_terms(wo_given, lambda: d._smith(wo)))
        g1_i = d._G1(wi, h) if shadowing else None
        dot = wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2]
        return upper, cos_o, cos_i, D, g1_o, g1_i, dot, h[2]

    def eval(self, wo, wi, hit=None):
        """f(wo, wi) (3, n) float32 in 1/sr, without the cosine; 0 unless both are above."""
        return self._value(self._terms(wo, wi, hit=hit), hit)

    def eval_pdf(self, wo, wi, hit=None):
        """(f (3, n), pdf (n,)) float32 of `eval` and `pdf` from one evaluation of the terms."""
        terms = self._terms(wo, wi, hit=hit)
        return self._value(terms, hit), self._pdf(*terms).astype(np.float32)

    def _value(self, terms, hit):
        """f (3, n) float32 from the `_terms` of (wo, wi)."""
        upper, cos_o, cos_i, D, g1_o, g1_i, dot, _ = terms
        with np.errstate(divide="ignore", invalid="ignore"):
            # BEGIN EXERCISE ch09.microfacet
            # D G / (4 cos θ_o cos θ_i): the microfacet model without Fresnel, with Smith's
            # separable G = G1(wo, h) G1(wi, h)
            value = D * g1_o * g1_i / (4.0 * cos_o * cos_i)
            # END EXERCISE
        value = np.where(upper & (D > 0), value, 0.0)
        f = self.fresnel(dot) * self.specular_reflectance[:, None] * value * tint_at(self.reflectance_texture, hit)
        return f.astype(np.float32, copy=False)

    def pdf(self, wo, wi, hit=None):
        """Density (n,) float32 of `sample` choosing wi given wo, per steradian of wi."""
        return self._pdf(*self._terms(wo, wi, shadowing=False, hit=hit)).astype(np.float32, copy=False)

    def _pdf(self, upper, cos_o, cos_i, D, g1_o, g1_i, dot, h_z):
        """Density per steradian of wi: the normal density over the Jacobian 4 |wo·h|."""
        with np.errstate(divide="ignore", invalid="ignore"):
            # BEGIN EXERCISE ch09.bsdf-sampling
            if self.sample_visible:
                # D_wo(h) / (4 wo·h) = G1(wo, h) D(h) / (4 cos θ_o): the wo·h cancels
                pdf = g1_o * D / (4.0 * cos_o)
            else:
                # D(h) cos θ_h / (4 wo·h)
                pdf = D * h_z / (4.0 * dot)
            # END EXERCISE
        # the facet must face both directions (G1's χ⁺ tests the same in eval)
        return np.where(upper & (dot > 0) & (D > 0), pdf, 0.0)

    def sample(self, wo, u, u_lobe=None, hit=None):
        """Mirror wo (3, n) about a sampled facet normal; u (2, n) picks the normal.

        Returns BSDFSample(wi, weight = f cos θ_i / pdf, pdf per steradian of wi, is_delta
        False). Directions below the surface get pdf 0 and weight 0 (the sample is lost).
        """
        d = self._distr(hit)
        wo = np.asarray(wo, dtype=d.dtype)
        u = _uniforms(u, d.dtype)
        m = d._visible_normals(wo, u) if self.sample_visible else d._normals(u)
        # BEGIN EXERCISE ch09.bsdf-sampling
        # mirror wo about the facet normal
        wi = (2.0 * (wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2]) * m - wo).astype(np.float32)
        # END EXERCISE
        if d.dtype == np.float32:
            # float32 arithmetic leaves |wi| off 1 by a few 1e-7: renormalised
            wi = _normalize(wi)
        # pdf and weight are evaluated at the float32 direction returned, so that they agree
        # with pdf(wo, wi) and eval(wo, wi) to rounding
        terms = self._terms(wo, wi, hit=hit)
        upper, cos_o, cos_i, D, g1_o, g1_i, dot, h_z = terms
        pdf = self._pdf(*terms)
        valid = pdf > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.sample_visible:
                # f cos θ_i / pdf: D, G1(wo) and 4 cos θ_o cancel, leaving F G1(wi, h)
                scalar = g1_i
            else:
                # f cos θ_i / pdf = F G (wo·h) / (cos θ_o cos θ_h)
                scalar = g1_o * g1_i * dot / (cos_o * h_z)
        scalar = np.where(valid, scalar, 0.0)
        weight = self.fresnel(dot) * self.specular_reflectance[:, None] * scalar
        weight = weight * tint_at(self.reflectance_texture, hit)
        return BSDFSample(wi, weight.astype(np.float32, copy=False), pdf.astype(np.float32, copy=False),
                          np.zeros(wi.shape[1], bool))

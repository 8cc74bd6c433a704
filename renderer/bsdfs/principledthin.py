"""Mitsuba's `principledthin`: the Disney BSDF for thin, two-sided sheets (Burley 2015, §4.3).

A sheet of zero thickness (a leaf, paper, a curtain) looks the same from both sides: the
directions are turned so that the viewer is above (wo' = wo·sign(cos θ_o)) and the lobes are
evaluated there. Light that passes through is not bent (both sides are the same medium, η of
the crossing 1). The lobes, with spec_trans blending the glass part against the diffuse one:

- specular reflection: spec_trans · F_thin D G / (4 cos θ_o |cos θ_i|), GGX (α from roughness,
  anisotropic), F_thin the dielectric F at relative index `eta` blended toward a tinted
  Schlick F (R0 = hue·((η−1)/(η+1))²) by spec_tint;
- specular transmission: the mirror image of a reflection through the sheet, with the
  roughness scaled by (0.65 η − 0.35) (Burley 2015, Figure 15): spec_trans · base_color ·
  (1 − F) D_t G_t / (4 cos θ_o |cos θ_i|), all at the half vector of wo' and wi' mirrored up;
- diffuse reflection: (1 − spec_trans)(1 − diff_trans/2) base_color/π times Burley's shape
  (retro-reflection, flatness), plus the sheen with the same weight;
- diffuse transmission: (1 − spec_trans)(diff_trans/2) base_color/π (diff_trans runs from 0
  to 2, as in Mitsuba).

Sampling picks, with `u_lobe`, specular reflection, specular transmission, diffuse reflection,
diffuse transmission with probabilities ∝ spec_trans·r_sr/2, spec_trans·r_st/2,
(1 − spec_trans)(1 − diff_trans/2)·r_dr, (1 − spec_trans)(diff_trans/2)·r_dt (r: the sampling
rates), normalised; the specular ones reflect wo' about a visible normal of their GGX (and
turn it through the sheet for transmission), the diffuse ones draw a cosine hemisphere on
either side. `pdf` is the mixture's density; the weight is f·|cos θ_i|/pdf.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import cosine_hemisphere
from ..scene.properties import located
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at
from .fresnel import fresnel_dielectric
from .microfacet import _normalize, _uniforms
from .principled_lobes import (DisneyParameters, compatible, diffuse_factor, ggx, hue,
                               main_lobe_alphas, read_parameters, reflect_about, sampling_rates,
                               schlick_fresnel, schlick_r0, sheen_colour)

#: the texture parameters and their defaults
DEFAULTS = {"base_color": 0.5, "roughness": 0.5, "anisotropic": 0.0, "spec_trans": 0.0,
            "eta": 1.5, "spec_tint": 0.0, "sheen": 0.0, "sheen_tint": 0.0, "flatness": 0.0,
            "diff_trans": 0.0}
#: the sampling rates and their defaults
RATES = {"specular_reflectance_sampling_rate": 1.0, "specular_transmittance_sampling_rate": 1.0,
         "diffuse_reflectance_sampling_rate": 1.0, "diffuse_transmittance_sampling_rate": 1.0}


@register("bsdf", "principledthin")
class PrincipledThin(BSDF):
    """Mitsuba's `principledthin` BSDF (see the module docstring for its lobes).

    Parameters:
    - base_color (texture, 0.5): the colour of the diffuse lobes and of the transmission
    - roughness (texture, 0.5): roughness of the specular lobes (α = roughness²)
    - anisotropic (texture, 0.0): stretches the specular lobes along the local x
    - spec_trans (texture, 0.0): blends the diffuse lobes (0) toward the specular ones (1)
    - eta (texture, 1.5): relative IOR of the sheet
    - spec_tint (texture, 0.0): tints the specular reflection toward the base colour's hue
    - sheen (texture, 0.0): strength of the grazing sheen
    - sheen_tint (texture, 0.0): tints the sheen toward the base colour's hue
    - flatness (texture, 0.0): blends the diffuse lobe toward the fake subsurface shape
    - diff_trans (texture, 0.0): the diffuse energy that goes through, 0 (none) to 2 (all)
    - specular_reflectance_sampling_rate (float, 1.0): sampling weight of the specular reflection
    - specular_transmittance_sampling_rate (float, 1.0): sampling weight of the specular transmission
    - diffuse_reflectance_sampling_rate (float, 1.0): sampling weight of the diffuse reflection
    - diffuse_transmittance_sampling_rate (float, 1.0): sampling weight of the diffuse transmission
    """

    def __init__(self, rates=None, **parameters):
        unknown = set(parameters) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"principledthin has no parameter {sorted(unknown)}")
        self.params = DisneyParameters(parameters, DEFAULTS)
        self.rates = sampling_rates(rates, RATES)
        self.flags = BSDFFlags.DIFFUSE | BSDFFlags.GLOSSY | BSDFFlags.TRANSMISSION
        if self.params.spatially_varying:
            self.flags |= BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        given = [k for k, v in self.params.given.items() if v]
        return f"PrincipledThin(given={given})"

    @classmethod
    def from_props(cls, props):
        kwargs = read_parameters(props, DEFAULTS)
        rates = {name: props.float(name, default, nonnegative=True) for name, default in RATES.items()}
        with located(props.where):
            return cls(rates=rates, **kwargs)

    def to_mitsuba(self) -> dict:
        d = {"type": "principledthin", "base_color": self.params.export("base_color"),
             "roughness": self.params.export("roughness"), "eta": self.params.export("eta")}
        d.update({k: self.params.export(k) for k, v in self.params.given.items()
                  if v and k not in d})
        d.update({k: float(v) for k, v in self.rates.items()})
        return d

    def albedo(self):
        t = self.params.textures["base_color"]
        return t.eval(None) if t.is_constant else np.full((3, 1), t.mean(), np.float32)

    # ---------------------------------------------------------------------------------------

    def _lobes(self, at):
        """Per-hit (spec_trans, diff_trans/2, η, roughness, reflection GGX, transmission GGX)."""
        p = self.params
        spec_trans = p.scalar("spec_trans", at)
        diff_trans = 0.5 * p.scalar("diff_trans", at)
        eta = p.scalar("eta", at)
        roughness = p.scalar("roughness", at)
        aniso = p.scalar("anisotropic", at) if p.given["anisotropic"] else None
        d_r = ggx(*main_lobe_alphas(roughness, aniso))
        d_t = ggx(*main_lobe_alphas((0.65 * eta - 0.35) * roughness, aniso))
        return spec_trans, diff_trans, eta, roughness, d_r, d_t

    def _lobe_probabilities(self, spec_trans, diff_trans):
        """(p_spec_reflect, p_spec_trans, p_diffuse_reflect, p_diffuse_trans), normalised."""
        r = self.rates
        glass = self.params.given["spec_trans"]
        p_sr = spec_trans * r["specular_reflectance_sampling_rate"] / 2 if glass else 0.0 * spec_trans
        p_st = spec_trans * r["specular_transmittance_sampling_rate"] / 2 if glass else 0.0 * spec_trans
        p_dr = r["diffuse_reflectance_sampling_rate"] * (1.0 - spec_trans) * (1.0 - diff_trans)
        p_dt = r["diffuse_transmittance_sampling_rate"] * (1.0 - spec_trans) * diff_trans \
            if self.params.given["diff_trans"] else 0.0 * diff_trans
        with np.errstate(divide="ignore", invalid="ignore"):
            total = 1.0 / (p_sr + p_st + p_dr + p_dt)
        return p_sr * total, p_st * total, p_dr * total, p_dt * total

    @staticmethod
    def _turned(wo, wi):
        """wo' = wo·s, wi' = wi·s (s the sign of cos θ_o: the viewer above), wi' mirrored up
        through the sheet, and their half vector h (3, n) float64."""
        side = np.where(wo[2] < 0, -1.0, 1.0)
        wo_t, wi_t = wo * side, wi * side
        wi_up = wi_t * np.array([[1.0], [1.0], [0.0]]) + np.abs(wi_t[2]) * np.array([[0.0], [0.0], [1.0]])
        return wo_t, wi_t, _normalize(wo_t + wi_up)

    def eval(self, wo, wi, hit=None):
        wo = np.asarray(wo, np.float64)
        wi = np.asarray(wi, np.float64)
        at = lookup_at(hit)
        p = self.params
        spec_trans, diff_trans, eta, roughness, d_r, d_t = self._lobes(at)
        base = p.colour("base_color", at)
        wo_t, wi_t, h = self._turned(wo, wi)
        cos_o, cos_i = wo_t[2], np.abs(wi_t[2])
        reflect, refract = wi_t[2] > 0, wi_t[2] < 0
        one = np.ones(1)
        n = wo.shape[1]
        f = np.zeros((3, n))
        dot_o = (wo_t * h).sum(0)
        with np.errstate(divide="ignore", invalid="ignore"):
            if p.given["spec_trans"]:
                F = fresnel_dielectric(dot_o, eta * np.ones(n))[0].astype(np.float64)
                # specular reflection, the dielectric F blended toward a tinted Schlick F
                on = reflect & (spec_trans > 0) & compatible(h, wo_t, wi_t, one, True)
                spec_tint = p.scalar("spec_tint", at)
                schlick = schlick_fresnel(hue(base) * schlick_r0(eta), dot_o, eta) if p.given["spec_tint"] else 0.0
                F_thin = F + spec_tint * (schlick - F)
                G = d_r._G1(wo_t, h) * d_r._G1(wi_t, h)
                f += np.where(on, spec_trans * F_thin * d_r._D(h) * G / (4.0 * cos_o * cos_i), 0.0)
                # specular transmission: a reflection turned through the sheet
                on = refract & (spec_trans > 0) & compatible(h, wo_t, wi_t, one, False)
                G = d_t._G1(wo_t, h) * d_t._G1(wi_t, h)
                f += np.where(on, spec_trans * base * (1.0 - F) * d_t._D(h) * G / (4.0 * cos_o * cos_i), 0.0)
            # diffuse reflection (Burley's shape) and sheen
            on = reflect & (spec_trans < 1) & (diff_trans < 1)
            weight = (1.0 - spec_trans) * (1.0 - diff_trans)
            cos_d = (h * wi_t).sum(0)
            flatness = p.scalar("flatness", at) if p.given["flatness"] else None
            value = base / np.pi * diffuse_factor(cos_o, cos_i, cos_d, roughness, flatness)
            if p.given["sheen"]:
                sheen_tint = p.scalar("sheen_tint", at) if p.given["sheen_tint"] else None
                value = value + sheen_colour(cos_d, p.scalar("sheen", at), sheen_tint, hue(base))
            f += np.where(on, weight * value, 0.0)
            # diffuse transmission
            if p.given["diff_trans"]:
                on = refract & (spec_trans < 1) & (diff_trans > 0)
                f += np.where(on, (1.0 - spec_trans) * diff_trans * base / np.pi, 0.0)
        ok = (wo[2] != 0) & np.isfinite(f).all(0)
        return np.where(ok, f, 0.0).astype(np.float32)

    def _pdf(self, wo, wi, at):
        spec_trans, diff_trans, eta, roughness, d_r, d_t = self._lobes(at)
        p_sr, p_st, p_dr, p_dt = self._lobe_probabilities(spec_trans, diff_trans)
        wo_t, wi_t, h = self._turned(wo, wi)
        reflect, refract = wi_t[2] > 0, wi_t[2] < 0
        one = np.ones(1)
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(reflect, p_dr * wi_t[2] / np.pi, 0.0)
            pdf += np.where(refract, p_dt * -wi_t[2] / np.pi, 0.0)
            if self.params.given["spec_trans"]:
                # |∂h/∂wi| of the reflection (transmission mirrors it): 1/(4 wi'_up·h)
                jacobian = np.abs(1.0 / (4.0 * (wo_t * h).sum(0)))
                on_r = reflect & compatible(h, wo_t, wi_t, one, True)
                on_t = refract & compatible(h, wo_t, wi_t, one, False)
                pdf += np.where(on_r, p_sr * d_r._pdf_visible(wo_t, h) * jacobian, 0.0)
                pdf += np.where(on_t, p_st * d_t._pdf_visible(wo_t, h) * jacobian, 0.0)
        return np.where((wo[2] != 0) & np.isfinite(pdf), pdf, 0.0)

    def pdf(self, wo, wi, hit=None):
        return self._pdf(np.asarray(wo, np.float64), np.asarray(wi, np.float64),
                         lookup_at(hit)).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("principledthin chooses among its lobes: sample() needs u_lobe")
        wo = np.asarray(wo, np.float32)
        wo64 = wo.astype(np.float64)
        at = lookup_at(hit)
        spec_trans, diff_trans, eta, roughness, d_r, d_t = self._lobes(at)
        p_sr, p_st, p_dr, _ = self._lobe_probabilities(spec_trans, diff_trans)
        side = np.where(wo64[2] < 0, -1.0, 1.0)
        wo_t = wo64 * side
        ul = np.asarray(u_lobe, np.float64)
        spec_r = ul < p_sr
        spec_t = ~spec_r & (ul < p_sr + p_st)
        diff_r = ~spec_r & ~spec_t & (ul < p_sr + p_st + p_dr)
        diff_t = ~(spec_r | spec_t | diff_r)
        uu = _uniforms(u)
        one = np.ones(1)
        m_r = d_r._visible_normals(wo_t, uu)
        m_t = d_t._visible_normals(wo_t, uu)
        wi_r = reflect_about(wo_t, m_r)
        wi_t = reflect_about(wo_t, m_t) * np.array([[1.0], [1.0], [-1.0]])
        wi_d = cosine_hemisphere(u)[0].astype(np.float64)
        wi_turned = np.where(spec_r, wi_r, np.where(spec_t, wi_t, np.where(diff_r, wi_d, -wi_d)))
        valid = np.where(spec_r, compatible(m_r, wo_t, wi_r, one, True) & (wi_r[2] > 0),
                         np.where(spec_t, compatible(m_t, wo_t, wi_t, one, False) & (wi_t[2] < 0), True))
        wi = (wi_turned * side).astype(np.float32)
        wi64 = wi.astype(np.float64)
        valid &= wo64[2] != 0
        pdf = np.where(valid, self._pdf(wo64, wi64, at), 0.0)
        f = self.eval(wo, wi, hit).astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(pdf > 0, f * np.abs(wi64[2]) / pdf, 0.0)
        n = wo.shape[1]
        return BSDFSample(wi, weight.astype(np.float32), pdf.astype(np.float32), np.zeros(n, bool),
                          np.ones(n, np.float32))

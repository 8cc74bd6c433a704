"""Mitsuba's `principled`: the Disney BSDF (Burley 2012, 2015) as Mitsuba 3 defines it.

The material is a weighted sum of lobes, with the weights brdf = (1 − metallic)(1 − spec_trans)
for the opaque dielectric base and bsdf = (1 − metallic)·spec_trans for the glass part:

- main specular reflection, GGX (α from roughness and anisotropic, `principled_lobes`), with
  a Fresnel term that blends the dielectric's exact F (weight (1−metallic)(1−spec_tint)), a
  metal's Schlick F with R0 = base_color (weight metallic) and a tinted Schlick F with R0 =
  hue·((η−1)/(η+1))² (weight (1−metallic)·spec_tint): F_p D G / (4 |cos θ_o| |cos θ_i|);
  from inside the surface only bsdf·F;
- main specular transmission (spec_trans): √base_color · bsdf · the rough-dielectric
  transmission of `roughdielectric` with the same facets (the 1/η² of radiance cancels the
  Jacobian's η²);
- clearcoat: a GTR1 lobe (α from clearcoat_gloss), Schlick F with R0 = 0.04 and Smith GGX
  masking with α = 0.25, weighted clearcoat/4. As in Mitsuba the lobe's value is
  (clearcoat/4)·F·D·G without Burley's 1/(4 cos θ_o cos θ_i);
- diffuse: brdf·base_color/π times Burley's retro-reflective shape (flatness blends in the
  fake subsurface one), front side only;
- sheen: sheen·(1 − metallic)·(1 − cos θ_d)⁵, tinted by sheen_tint; front side only (as
  Mitsuba's vectorised variants evaluate it; its scalar variant skips it when brdf = 0).

η (`eta`, or from `specular` by η = 2/(1 − √(0.08 specular)) − 1) is inside over outside.
Sampling picks a lobe with `u_lobe` in the order diffuse, clearcoat, transmission, reflection,
with probabilities ∝ brdf·r_d, clearcoat/4·r_c, bsdf·(1 − F)·r_s, (1 − bsdf(1 − F))·r_s
(r: the sampling rates; F the dielectric Fresnel of the sampled visible normal); from inside
only reflection and transmission, ∝ F and 1 − F. Diffuse draws the cosine hemisphere, the
main lobes GGX's visible normals of wo, the clearcoat GTR1's D cos θ_m. `pdf` is the mixture's
density; the weight is f·|cos θ_i|/pdf. Seen from inside without a transmission part nothing
is reflected (f = 0): there our pdf is 0 (the sampler draws nothing), where Mitsuba reports
the reflection lobe's density.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import cosine_hemisphere
from ..scene.properties import located
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at
from .fresnel import fresnel_dielectric
from .microfacet import MicrofacetDistribution, _normalize, _uniforms
from .principled_lobes import (DisneyParameters, GTR1, compatible, diffuse_factor, ggx, hue,
                               main_lobe_alphas, read_parameters, reflect_about, sampling_rates,
                               schlick_fresnel, schlick_r0, sheen_colour)

#: the texture parameters and their defaults
DEFAULTS = {"base_color": 0.5, "roughness": 0.5, "anisotropic": 0.0, "metallic": 0.0,
            "spec_trans": 0.0, "spec_tint": 0.0, "sheen": 0.0, "sheen_tint": 0.0,
            "flatness": 0.0, "clearcoat": 0.0, "clearcoat_gloss": 0.0}
#: the sampling rates and their defaults
RATES = {"diffuse_reflectance_sampling_rate": 1.0, "main_specular_sampling_rate": 1.0,
         "clearcoat_sampling_rate": 1.0}
#: Smith masking of the clearcoat (GGX, α = 0.25)
_CLEARCOAT_MASKING = MicrofacetDistribution("ggx", 0.25)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@register("bsdf", "principled")
class Principled(BSDF):
    """Mitsuba's `principled` BSDF (see the module docstring for its lobes).

    Parameters:
    - base_color (texture, 0.5): the colour of the diffuse base, the metal and the glass
    - roughness (texture, 0.5): roughness of the main lobes (α = roughness²)
    - anisotropic (texture, 0.0): stretches the main lobes along the local x
    - metallic (texture, 0.0): blend toward a metal with reflectance base_color
    - spec_trans (texture, 0.0): the share of the dielectric that is glass
    - eta (float): relative IOR, inside over outside (instead of specular)
    - specular (float, 0.5): Fresnel reflectance at normal incidence / 0.08 (sets η)
    - spec_tint (texture, 0.0): tints the dielectric's reflection toward the base colour's hue
    - sheen (texture, 0.0): strength of the grazing sheen
    - sheen_tint (texture, 0.0): tints the sheen toward the base colour's hue
    - flatness (texture, 0.0): blends the diffuse lobe toward the fake subsurface shape
    - clearcoat (texture, 0.0): strength of the clearcoat lobe
    - clearcoat_gloss (texture, 0.0): glossiness of the clearcoat (α from 0.1 to 0.001)
    - diffuse_reflectance_sampling_rate (float, 1.0): the diffuse lobe's sampling weight
    - main_specular_sampling_rate (float, 1.0): the main lobes' sampling weight
    - clearcoat_sampling_rate (float, 1.0): the clearcoat's sampling weight
    """

    def __init__(self, eta=None, specular=None, rates=None, **parameters):
        unknown = set(parameters) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"principled has no parameter {sorted(unknown)}")
        self.params = DisneyParameters(parameters, DEFAULTS)
        self.rates = sampling_rates(rates, RATES)
        if eta is not None and specular is not None:
            raise ValueError("give either eta or specular, not both (one sets the other)")
        has_trans = self.params.given["spec_trans"]
        self._eta_given, self._specular_given = eta, specular
        # Mitsuba's float32 arithmetic for η, and its guard against an invisible interface
        if eta is not None:
            e = np.float32(eta)
            if not (np.isfinite(e) and e > 0):
                raise ValueError(f"eta must be a finite number > 0, got {eta!r}")
            self.eta = float(np.float32(1.001) if has_trans and e == 1 else e)
        else:
            s = np.float32(0.5 if specular is None else specular)
            if not (np.isfinite(s) and 0 <= s < 12.5):
                raise ValueError(f"specular must be in [0, 12.5) (0.08·specular is a reflectance), got {specular!r}")
            if has_trans and s == 0:
                s = np.float32(1e-3)
            self.eta = float(np.float32(2) / (np.float32(1) - np.sqrt(np.float32(0.08) * s)) - np.float32(1))
        self.flags = BSDFFlags.DIFFUSE | BSDFFlags.GLOSSY
        if has_trans:
            self.flags |= BSDFFlags.TRANSMISSION
        if self.params.spatially_varying:
            self.flags |= BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        given = [k for k, v in self.params.given.items() if v]
        return f"Principled(eta={self.eta:g}, given={given})"

    @classmethod
    def from_props(cls, props):
        kwargs = read_parameters(props, DEFAULTS)
        for name in ("eta", "specular"):
            if props.has(name):
                kwargs[name] = props.float(name)
        rates = {name: props.float(name, default, nonnegative=True) for name, default in RATES.items()}
        with located(props.where):
            return cls(rates=rates, **kwargs)

    def to_mitsuba(self) -> dict:
        d = {"type": "principled", "base_color": self.params.export("base_color"),
             "roughness": self.params.export("roughness")}
        d.update({k: self.params.export(k) for k, v in self.params.given.items()
                  if v and k not in d})
        if self._eta_given is not None:
            d["eta"] = float(self._eta_given)
        if self._specular_given is not None:
            d["specular"] = float(self._specular_given)
        d.update({k: float(v) for k, v in self.rates.items()})
        return d

    def albedo(self):
        t = self.params.textures["base_color"]
        return t.eval(None) if t.is_constant else np.full((3, 1), t.mean(), np.float32)

    # ---------------------------------------------------------------------------------------

    def _weights(self, at):
        """The per-hit parameters: (metallic, spec_trans, brdf, bsdf, roughness, the GGX)."""
        p = self.params
        metallic, spec_trans = p.scalar("metallic", at), p.scalar("spec_trans", at)
        roughness = p.scalar("roughness", at)
        aniso = p.scalar("anisotropic", at) if p.given["anisotropic"] else None
        brdf = (1.0 - metallic) * (1.0 - spec_trans)
        bsdf = (1.0 - metallic) * spec_trans
        return metallic, spec_trans, brdf, bsdf, roughness, ggx(*main_lobe_alphas(roughness, aniso))

    def _lobe_probabilities(self, front, F, brdf, bsdf, clearcoat):
        """(p_diffuse, p_clearcoat, p_transmission, p_reflection), normalised (n,)."""
        r = self.rates
        rs = r["main_specular_sampling_rate"]
        p_r = np.where(front, rs * (1.0 - bsdf * (1.0 - F)), F)
        p_t = np.where(front, rs * bsdf * (1.0 - F), 1.0 - F) if self.params.given["spec_trans"] \
            else np.zeros_like(p_r)
        p_c = np.where(front, 0.25 * clearcoat * r["clearcoat_sampling_rate"], 0.0)
        p_d = np.where(front, brdf * r["diffuse_reflectance_sampling_rate"], 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            total = 1.0 / (p_d + p_c + p_t + p_r)
        return p_d * total, p_c * total, p_t * total, p_r * total

    def _geometry(self, wo, wi):
        """For pairs (wo, wi) (3, n) float64: (front, reflect, refract, η along the path, the
        generalised half vector h turned up, wo·h, wi·h, dielectric F at wo·h)."""
        cos_o, cos_i = wo[2], wi[2]
        front = cos_o > 0
        reflect = cos_o * cos_i > 0
        refract = cos_o * cos_i < 0
        eta_path = np.where(front, self.eta, 1.0 / self.eta)
        h = _normalize(wo + wi * np.where(reflect, 1.0, eta_path))
        h = h * np.where(h[2] < 0, -1.0, 1.0)
        dot_o, dot_i = _dot(wo, h), _dot(wi, h)
        F = fresnel_dielectric(dot_o, self.eta)[0].astype(np.float64)
        return front, reflect, refract, eta_path, h, dot_o, dot_i, F

    def eval(self, wo, wi, hit=None):
        wo = np.asarray(wo, np.float64)
        wi = np.asarray(wi, np.float64)
        at = lookup_at(hit)
        p = self.params
        metallic, spec_trans, brdf, bsdf, roughness, d = self._weights(at)
        base = p.colour("base_color", at)
        front, reflect, refract, eta_path, h, dot_o, dot_i, F = self._geometry(wo, wi)
        side = np.where(front, 1.0, -1.0)
        compat_r = compatible(h, wo, wi, side, True)
        compat_t = compatible(h, wo, wi, side, False)
        cos_o, cos_i = np.abs(wo[2]), np.abs(wi[2])
        D = d._D(h)
        G = d._G1(wo, h) * d._G1(wi, h)
        n = wo.shape[1]
        f = np.zeros((3, n))
        with np.errstate(divide="ignore", invalid="ignore"):
            # main specular reflection with the principled Fresnel blend
            tint = hue(base)
            spec_tint = p.scalar("spec_tint", at)
            F_front = ((1.0 - metallic) * (1.0 - spec_tint) * F
                       + metallic * schlick_fresnel(base, dot_o, self.eta)
                       + (1.0 - metallic) * spec_tint * schlick_fresnel(tint * schlick_r0(self.eta), dot_o, self.eta))
            F_p = np.where(front, F_front, bsdf * F)
            on = reflect & compat_r & (F > 0)
            f += np.where(on, F_p * D * G / (4.0 * cos_o * cos_i), 0.0)
            # main specular transmission, tinted by √base_color
            on = refract & compat_t & (bsdf > 0) & (F < 1)
            f_t = bsdf * (1.0 - F) * D * G * np.abs(dot_o * dot_i) / (cos_o * cos_i * (dot_o + eta_path * dot_i) ** 2)
            f += np.where(on, np.sqrt(base) * f_t, 0.0)
            # clearcoat
            if p.given["clearcoat"]:
                clearcoat = p.scalar("clearcoat", at)
                on = reflect & compat_r & front & (clearcoat > 0)
                gtr1 = GTR1.from_gloss(p.scalar("clearcoat_gloss", at))
                g_cc = _CLEARCOAT_MASKING._G1(wo, h) * _CLEARCOAT_MASKING._G1(wi, h)
                f_cc = 0.25 * clearcoat * schlick_fresnel(0.04, dot_o, self.eta) * gtr1.D(h) * g_cc
                f += np.where(on, f_cc, 0.0)
            # diffuse base (retro-reflection, flatness) and sheen, above the surface only
            up = reflect & front
            flatness = p.scalar("flatness", at) if p.given["flatness"] else None
            shape = diffuse_factor(cos_o, cos_i, dot_i, roughness, flatness)
            f += np.where(up & (brdf > 0), brdf * base / np.pi * shape, 0.0)
            if p.given["sheen"]:
                sheen = p.scalar("sheen", at)
                sheen_tint = p.scalar("sheen_tint", at) if p.given["sheen_tint"] else None
                on = up & (sheen > 0) & (metallic < 1)
                f += np.where(on, (1.0 - metallic) * sheen_colour(dot_i, sheen, sheen_tint, tint), 0.0)
        ok = (wo[2] != 0) & np.isfinite(f).all(0)
        return np.where(ok, f, 0.0).astype(np.float32)

    def _pdf(self, wo, wi, at):
        metallic, spec_trans, brdf, bsdf, roughness, d = self._weights(at)
        front, reflect, refract, eta_path, h, dot_o, dot_i, F = self._geometry(wo, wi)
        clearcoat = self.params.scalar("clearcoat", at)
        p_d, p_c, p_t, p_r = self._lobe_probabilities(front, F, brdf, bsdf, clearcoat)
        side = np.where(front, 1.0, -1.0)
        compat_r = compatible(h, wo, wi, side, True) & reflect
        compat_t = compatible(h, wo, wi, side, False) & refract
        with np.errstate(divide="ignore", invalid="ignore"):
            # |∂h/∂wi|: reflection 1/(4 |wi·h|), transmission η² |wi·h| / (wo·h + η wi·h)²
            jacobian = np.abs(np.where(reflect, 1.0 / (4.0 * dot_i),
                                       eta_path ** 2 * dot_i / (dot_o + eta_path * dot_i) ** 2))
            visible = d._pdf_visible(wo * side, h)
            pdf = np.where(compat_r, p_r * visible * jacobian, 0.0)
            pdf += np.where(reflect, p_d * np.abs(wi[2]) / np.pi, 0.0)
            pdf += np.where(compat_t, p_t * visible * jacobian, 0.0)
            if self.params.given["clearcoat"]:
                gtr1 = GTR1.from_gloss(self.params.scalar("clearcoat_gloss", at))
                pdf += np.where(compat_r, p_c * gtr1.pdf(h) * jacobian, 0.0)
        # from inside, an opaque principled reflects nothing and its sampler draws nothing
        drawn = (wo[2] != 0) & (front | (bsdf > 0))
        return np.where(drawn & np.isfinite(pdf), pdf, 0.0)

    def pdf(self, wo, wi, hit=None):
        return self._pdf(np.asarray(wo, np.float64), np.asarray(wi, np.float64),
                         lookup_at(hit)).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("principled chooses among its lobes: sample() needs u_lobe")
        wo = np.asarray(wo, np.float32)
        wo64 = wo.astype(np.float64)
        at = lookup_at(hit)
        metallic, spec_trans, brdf, bsdf, roughness, d = self._weights(at)
        front = wo64[2] > 0
        side = np.where(front, 1.0, -1.0)
        uu = _uniforms(u)
        # the main lobes' facet, drawn from the normals visible from wo's side
        m = d._visible_normals(wo64 * side, uu)
        dot_o = _dot(wo64, m)
        F, cos_t, eta_it = (a.astype(np.float64) for a in fresnel_dielectric(dot_o, self.eta))
        clearcoat = self.params.scalar("clearcoat", at)
        p_d, p_c, p_t, _ = self._lobe_probabilities(front, F, brdf, bsdf, clearcoat)
        ul = np.asarray(u_lobe, np.float64)
        diffuse = ul < p_d
        coat = ~diffuse & (ul < p_d + p_c)
        trans = ~diffuse & ~coat & (ul < p_d + p_c + p_t)
        refl = ~(diffuse | coat | trans)
        inv = 1.0 / eta_it
        wi_t = m * (dot_o * inv + cos_t) - wo64 * inv
        wi_r = reflect_about(wo64, m)
        if self.params.given["clearcoat"]:
            m_cc = GTR1.from_gloss(self.params.scalar("clearcoat_gloss", at)).sample(uu)
        else:
            m_cc = m
        wi_c = reflect_about(wo64, m_cc)
        wi_d = cosine_hemisphere(u)[0].astype(np.float64)
        wi = np.where(diffuse, wi_d, np.where(coat, wi_c, np.where(trans, wi_t, wi_r))).astype(np.float32)
        wi64 = wi.astype(np.float64)
        same_side = wi64[2] * wo64[2] > 0
        valid = np.where(refl, compatible(m, wo64, wi64, side, True) & same_side,
                np.where(trans, compatible(m, wo64, wi64, side, False) & (wi64[2] * wo64[2] < 0),
                np.where(coat, compatible(m_cc, wo64, wi64, side, True) & same_side, same_side)))
        valid &= (wo64[2] != 0) & (front | (bsdf > 0))
        pdf = np.where(valid, self._pdf(wo64, wi64, at), 0.0)
        f = self.eval(wo, wi, hit).astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(pdf > 0, f * np.abs(wi64[2]) / pdf, 0.0)
        eta = np.where(trans & valid, eta_it, 1.0)
        n = wo.shape[1]
        return BSDFSample(wi, weight.astype(np.float32), pdf.astype(np.float32), np.zeros(n, bool),
                          eta.astype(np.float32))

"""The pieces Mitsuba's two Disney-style BSDFs (`principled`, `principledthin`) share.

Burley's "Physically Based Shading at Disney" (2012) and "Extending the Disney BRDF to a BSDF
with Integrated Subsurface Scattering" (2015) describe a material by a handful of artist
parameters in [0, 1] instead of physical quantities. What both plugins build from them:

- the roughness map α = roughness² (at least 0.001), stretched by the anisotropy's aspect
  a = √(1 − 0.9·anisotropic): α_x = α/a, α_y = α·a (GGX in both plugins);
- Schlick's Fresnel approximation F ≈ R0 + (1 − R0)(1 − cos)⁵, taken at the refracted angle
  when light leaves the denser side (so that it reaches 1 at total internal reflection), with
  R0 = ((η − 1)/(η + 1))²;
- the diffuse lobe with Burley's retro-reflection and the Hanrahan–Krueger-like "flatness"
  (fake subsurface) blend, as a factor on base_color/π;
- the sheen lobe: a Schlick-weighted grazing rim, tinted toward base_color's hue;
- the generalised-Trowbridge–Reitz γ = 1 distribution (GTR1) of the clearcoat, with its
  normal sampler.

Everything is float64; angles are cosines (n,) and directions (3, n) in the local frame.
"""
from __future__ import annotations

import numpy as np

from ..textures import LUMINANCE, Texture, as_texture
from .microfacet import MicrofacetDistribution, _cos_sin_2pi

#: the smallest α of the main lobes (Mitsuba's clamp)
ALPHA_FLOOR = 0.001


def schlick_weight(cos: np.ndarray) -> np.ndarray:
    """(1 − cos)⁵, with 1 − cos clipped to [0, 1]."""
    m = np.clip(1.0 - cos, 0.0, 1.0)
    return (m * m) * (m * m) * m


def schlick_r0(eta) -> np.ndarray:
    """Reflectance at normal incidence of an interface of relative index η: ((η−1)/(η+1))²."""
    return ((eta - 1.0) / (eta + 1.0)) ** 2


def schlick_fresnel(r0, cos: np.ndarray, eta) -> np.ndarray:
    """Schlick's approximation R0 + (1 − R0) w for light arriving at cosine `cos` (signed: < 0
    from inside) on an interface of relative index η. w = (1 − |cos|)⁵ while light goes into
    the denser side (η_it > 1), else (1 − cos θ_t)⁵ of the refracted angle (0 beyond the
    critical angle, where w = 1). r0: (n,) or (3, n)."""
    eta_it = np.where(cos >= 0, eta, 1.0 / eta)
    cos_t2 = 1.0 - (1.0 - cos * cos) / (eta_it * eta_it)
    cos_t = np.sqrt(np.maximum(cos_t2, 0.0))
    w = np.where(eta_it > 1.0, schlick_weight(np.abs(cos)), schlick_weight(cos_t))
    return r0 + (1.0 - r0) * w


def main_lobe_alphas(roughness, anisotropic):
    """(α_x, α_y) of the GGX lobes from roughness and anisotropy (None: isotropic)."""
    alpha = np.asarray(roughness, np.float64) ** 2
    if anisotropic is None:
        a = np.maximum(ALPHA_FLOOR, alpha)
        return a, a
    aspect = np.sqrt(1.0 - 0.9 * np.asarray(anisotropic, np.float64))
    return np.maximum(ALPHA_FLOOR, alpha / aspect), np.maximum(ALPHA_FLOOR, alpha * aspect)


def ggx(alpha_x, alpha_y) -> MicrofacetDistribution:
    """A GGX distribution with per-ray roughness (arrays (n,) or numbers)."""
    return MicrofacetDistribution("ggx").with_alpha(alpha_x, alpha_y)


def hue(base_color: np.ndarray) -> np.ndarray:
    """base_color divided by its luminance (Rec. 709 weights), 1 where the luminance is 0: the
    colour of the tints, with the brightness taken out. (3, n)."""
    lum = (LUMINANCE.astype(np.float64)[:, None] * base_color).sum(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(lum > 0, base_color / np.where(lum > 0, lum, 1.0), 1.0)


def diffuse_factor(cos_o, cos_i, cos_d, roughness, flatness):
    """Burley's diffuse shape, the factor on base_color/π (n,).

    Both directions lose (1 − F_D/2) to their Schlick weights F_o, F_i; retro-reflection adds
    R_R (F_o + F_i + F_o F_i (R_R − 1)) with R_R = 2·roughness·cos²θ_d (θ_d: between the light
    and the half vector). `flatness` blends toward the fake subsurface shape
    1.25 (F_ss (1/(cos θ_o + cos θ_i) − 0.5) + 0.5), F_ss = (1 + (R_R/2 − 1) F_o)(1 + (R_R/2 − 1) F_i).
    cos_o, cos_i ≥ 0. flatness: None (not given) or (n,).
    """
    fo, fi = schlick_weight(cos_i), schlick_weight(cos_o)
    lambert = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo)
    rr = 2.0 * roughness * cos_d * cos_d
    shape = lambert + rr * (fo + fi + fo * fi * (rr - 1.0))
    if flatness is None:
        return shape
    fss90 = 0.5 * rr
    fss = (1.0 + (fss90 - 1.0) * fo) * (1.0 + (fss90 - 1.0) * fi)
    with np.errstate(divide="ignore", invalid="ignore"):
        subsurface = 1.25 * (fss * (1.0 / (cos_o + cos_i) - 0.5) + 0.5)
    return shape + flatness * (subsurface - shape)


def sheen_colour(cos_d, sheen, sheen_tint, tint):
    """The sheen lobe's value (3, n): sheen·(1 − cos θ_d)⁵ in white blended toward the hue
    `tint` by sheen_tint (None: white)."""
    colour = 1.0 if sheen_tint is None else 1.0 + sheen_tint * (tint - 1.0)
    return sheen * schlick_weight(np.abs(cos_d)) * colour


class GTR1:
    """Burley's GTR1 normal distribution (the clearcoat's), isotropic with roughness α (n,):
    D(m) = (α² − 1) / (π ln α² (1 + (α² − 1) cos²θ_m)), normalised with ∫ D cos θ_m dω = 1."""

    def __init__(self, alpha):
        self.alpha2 = np.asarray(alpha, np.float64) ** 2

    @staticmethod
    def from_gloss(clearcoat_gloss) -> "GTR1":
        """α from clearcoat_gloss: 0.1 (gloss 0) down to 0.001 (gloss 1), linearly."""
        g = np.asarray(clearcoat_gloss, np.float64)
        return GTR1(0.1 + g * (0.001 - 0.1))

    def D(self, m):
        a2 = self.alpha2
        d = (a2 - 1.0) / (np.pi * np.log(a2) * (1.0 + (a2 - 1.0) * m[2] * m[2]))
        return np.where(d * m[2] > 1e-20, d, 0.0)

    def pdf(self, m):
        """Density of `sample` per steradian of m: D(m) cos θ_m (0 below)."""
        return np.where(m[2] < 0, 0.0, m[2] * self.D(m))

    def sample(self, u):
        """Normals m (3, n) ∝ D cos θ_m from u (2, n): φ = 2π u_0 and the inverse CDF
        cos²θ = (1 − α²^(1 − u_1)) / (1 − α²)."""
        cos_p, sin_p = _cos_sin_2pi(u[0])
        cos2 = (1.0 - self.alpha2 ** (1.0 - u[1])) / (1.0 - self.alpha2)
        sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos2))
        return np.stack([cos_p * sin_t, sin_p * sin_t, np.sqrt(np.maximum(0.0, cos2))])


def reflect_about(w, m):
    """w mirrored about the normal m: 2 (w·m) m − w."""
    return 2.0 * (w * m).sum(0) * m - w


def compatible(m, wo, wi, side, reflection: bool):
    """The microsurface agrees with the macrosurface: seen from the viewer's side (`side` = ±1,
    the sign of cos θ_o) the facet m faces wo, and faces wi for a reflection or turns its back
    to wi for a transmission."""
    ms = m * side
    dot_o = (wo * ms).sum(0)
    dot_i = (wi * ms).sum(0)
    return (dot_o > 0) & ((dot_i > 0) if reflection else (dot_i < 0))


class DisneyParameters:
    """The texture-valued parameters of a principled plugin and whether each was given.

    Mitsuba switches a lobe's code off when its parameter is absent or the float 0 (`given`
    false); the values are then 0, which the formulas turn into the same result, except where
    a plugin says otherwise (principled's η adjustment for spec_trans).
    """

    def __init__(self, values: dict, defaults: dict):
        self.textures, self.given = {}, {}
        for name, default in defaults.items():
            value = values.get(name)
            self.given[name] = value is not None and not _is_zero_float(value)
            self.textures[name] = as_texture(default if value is None else value, name)
        self.spatially_varying = any(not t.is_constant for t in self.textures.values())

    def scalar(self, name, hit):
        """The parameter at the hits, (n,) or (1,) float64 (its default where not given)."""
        return np.asarray(self.textures[name].eval_1(hit), np.float64)

    def colour(self, name, hit):
        return np.asarray(self.textures[name].eval(hit), np.float64)

    def export(self, name):
        """The Mitsuba value of a given parameter."""
        from ..textures import texture_to_mitsuba
        return texture_to_mitsuba(self.textures[name])


def read_parameters(props, names) -> dict:
    """The given texture parameters of a principled plugin's properties: a plain number stays a
    number (Mitsuba tells "the float 0" — a lobe switched off — from an rgb or a texture, and
    exports it as a float, which it does not range-check as a reflectance), anything else is a
    texture (base_color as a reflectance, the others unbounded)."""
    kwargs = {}
    for name in names:
        if not props.has(name):
            continue
        raw = props.d.get(name)
        if isinstance(raw, (int, float, np.number)) and not isinstance(raw, bool):
            kwargs[name] = props.float(name)
        else:
            kwargs[name] = props.texture(name, mode="reflectance" if name == "base_color" else "unbounded")
    return kwargs


def sampling_rates(given, defaults: dict) -> dict:
    """The lobe-selection weights: the defaults updated by `given` (name → float), each finite
    and ≥ 0 and not all 0 (then no lobe could be drawn: Mitsuba's pdf is NaN there, its sampler
    draws nothing, and every path would end at the surface)."""
    rates = {**defaults, **(given or {})}
    for name, r in rates.items():
        if not (np.isfinite(r) and r >= 0):
            raise ValueError(f"{name} must be a finite number ≥ 0, got {r!r}")
    if not any(r > 0 for r in rates.values()):
        raise ValueError(f"the sampling rates ({', '.join(rates)}) cannot all be 0: no lobe could be sampled")
    return rates


def _is_zero_float(value) -> bool:
    """Mitsuba's test for an absent lobe: the property is the float 0 (not an rgb, not a texture)."""
    if isinstance(value, Texture):
        return bool(value.is_constant and getattr(value, "scalar", False) and value.value[0] == 0)
    v = np.asarray(value)
    return v.size == 1 and float(v.reshape(-1)[0]) == 0.0

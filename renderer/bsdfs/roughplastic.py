"""Mitsuba's `roughplastic`: a diffuse base under a rough dielectric coating.

The coating is a microfacet interface (`microfacet.py`): light is reflected by it with the
Cook–Torrance lobe F(wo·h) D(h) G / (4 cos θ_o cos θ_i), or enters the base. What enters is
no longer described by one Fresnel factor: the share of light from direction w that the rough
coating lets through is the transmittance

    t(cos θ) = ∫ D_w(m) (1 − F(w·m)) G1(w_t, m) dω_m,

the visible normals D_w(m) of w, each refracting into w_t and letting the part not masked on
the way in through. Inside, diffuse light bounces between base and coating; the coating sends
back the share R_int = 2∫ r_int(μ) μ dμ, r_int(μ) the part of the light from inside (IOR 1/η)
that the rough underside reflects and does not mask. The diffuse lobe, as in `plastic`, is

    f_d = ρ / (1 − R_int) · (1/η²) · t(cos θ_o) t(cos θ_i) / π   (nonlinear: ρ / (1 − ρ R_int)).

Both integrals have no closed form. We tabulate t at 64 cosines μ = 0 … 1 (clamped ≥ 1e-6) by
Gauss–Legendre quadrature over the square of uniform numbers that the visible-normal sampler
maps to m (the same rule for r_int) — 32×32 nodes from outside, 128×128 from inside where total internal reflection
makes the integrand kink — and look t up linearly, as Mitsuba does. The tabulated directions lie
in the xz-plane, where both integrands are even in m_y: half the nodes, weighted twice, sum the
whole rule.

Sampling picks the specular lobe with p_s ∝ (1 − t(cos θ_o)) w_s and the diffuse one with
p_d ∝ t(cos θ_o)(1 − w_s) (w_s as in `plastic`), normalised; the pdf is the mixture
p_s D_wo(h) / (4 wo·h) + p_d cos θ_i / π and the weight is f cos θ_i / pdf of the whole BSDF.
"""
from __future__ import annotations

import copy
from functools import lru_cache

import numpy as np

from ..lazy import lazy_module
from ..registry import register
from ..sampling import _concentric_polar, cosine_hemisphere
from ..scene.properties import located
from .base import BSDF, BSDFFlags, BSDFSample, lookup_at
from .fresnel import fresnel_dielectric, fresnel_dielectric_reflectance
from .microfacet import MicrofacetDistribution, _cos_sin_2pi, _normalize, _uniforms
from .plastic import CoatedBase

special = lazy_module("scipy.special")

#: cosines at which the transmittance is tabulated
TABLE_SIZE = 64


def _gauss_legendre_square(nodes: int):
    """Nodes (2, nodes²) and weights (nodes²,) of the tensor Gauss–Legendre rule on [0, 1]²."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    x, w = 0.5 * x + 0.5, 0.5 * w
    gx, gy = np.meshgrid(x, x, indexing="ij")
    wx, wy = np.meshgrid(w, w, indexing="ij")
    return np.stack([gx.ravel(), gy.ravel()]), (wx * wy).ravel()


def _beckmann_visible_normals_in_xz_plane(d, mu: np.ndarray, u: np.ndarray) -> np.ndarray:
    """`d._visible_normals` for the directions (√(1 − μ²), 0, μ) and every node u (2, k):
    (3, len(mu)·k). Beckmann's visible slope x depends only on (μ, u_0) and y only on u_1, and
    the view lies in the xz-plane (no rotation), so the costly numerical inversion of x runs
    on the distinct (μ, u_0) pairs only."""
    # the view direction in the stretched (α = 1) configuration
    v = _normalize(np.stack([d.alpha_u * np.sqrt(1 - mu * mu), np.zeros_like(mu), mu]))
    u0, i0 = np.unique(u[0], return_inverse=True)
    cos_t = np.repeat(v[2], u0.size)
    sin_t = np.repeat(v[0], u0.size)
    x = d._invert_visible_slope_cdf(cos_t, sin_t, np.tile(u0, mu.size)).reshape(mu.size, u0.size)
    y = special.erfinv(2.0 * u[1] - 1.0)
    return d._normal_from_slopes(x[:, i0].ravel(), np.tile(y, mu.size))


def _ggx_visible_normals_in_xz_plane(d, mu: np.ndarray, polar: np.ndarray) -> np.ndarray:
    """`d._visible_normals` (GGX) for the directions (√(1 − μ²), 0, μ) and every node (2, k) of
    polar parameters (r², φ/2π): (3, len(mu), k), the same numbers as the general sampler.
    The disk point of a node does not depend on the view, and the basis (t1, t2, v) of a view
    in the xz-plane only on μ (v_y = 0), so per (μ, node) only the squash of the disk toward
    the rim and the lift onto the hemisphere remain."""
    v = _normalize(np.stack([d.alpha_u * np.sqrt(1 - mu * mu), np.zeros_like(mu), mu]))
    vx, vz = v[0][:, None], v[2][:, None]
    # t1 horizontal, t2 = v × t1, as `_sample_visible_ggx` builds them (t1 = x at μ = 1)
    tilted = vx != 0
    t1x = np.where(tilted, -0.0, 1.0)
    t1y = np.where(tilted, vx * (1.0 / np.sqrt(np.where(tilted, vx * vx, 1.0))), 0.0)
    t2x, t2y, t2z = -vz * t1y, vz * t1x, vx * t1y
    # the uniform disk point of each node, seen along v
    r = np.sqrt(polar[0])
    cos_p, sin_p = _cos_sin_2pi(polar[1])
    p1, p2 = r * cos_p, r * sin_p
    # the lower half of the disk squashed by v_z, then back onto the hemisphere along v
    s = 0.5 * (1.0 + vz)
    p2 = (1.0 - s) * np.sqrt(np.maximum(0.0, 1.0 - p1 * p1)) + s * p2
    pz = np.sqrt(np.maximum(0.0, 1.0 - p1 * p1 - p2 * p2))
    return _normalize(np.stack([d.alpha_u * (p1 * t1x + p2 * t2x + pz * vx),
                                d.alpha_v * (p1 * t1y + p2 * t2y),
                                np.maximum(p2 * t2z + pz * vz, 0.0)]))


def _coating_quadrature(kind: str, alpha: float, eta: float, beckmann_g1: str):
    """The distribution, the directions w (3, 64, 1), the visible facet normals m (3, 64, k) of
    every node for each of the 64 tabulated cosines, w·m (64, k) and the quadrature weights (k,)."""
    d = MicrofacetDistribution(kind, alpha, beckmann_g1=beckmann_g1)
    mu = np.maximum(1e-6, np.linspace(0.0, 1.0, TABLE_SIZE))
    u, weights = _gauss_legendre_square(32 if eta > 1 else 128)
    # w lies in the xz-plane, so the integrands are even in m_y: the nodes mirrored about
    # m_y = 0 (u_0 ↦ 1 − u_0 under GGX's concentric map, u_1 ↦ 1 − u_1 for Beckmann's y slope)
    # add the same values, and half the rule with doubled weights sums the whole
    half = u[1 if d.kind == "beckmann" else 0] < 0.5
    u, weights = u[:, half], 2.0 * weights[half]
    k = u.shape[1]
    w = np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu])[:, :, None]
    if d.kind == "beckmann":
        m = _beckmann_visible_normals_in_xz_plane(d, mu, _uniforms(u)).reshape(3, TABLE_SIZE, k)
    else:
        # Mitsuba's GGX sampler places the disk point with the concentric map; with the same
        # nodes pushed through it (and back to our polar parameters r = √u_0, φ = 2πu_1) the
        # quadrature sums the same values as Mitsuba's tables
        r, phi = (a.astype(np.float64) for a in _concentric_polar(u))
        # (r, φ) with r < 0 is the point (−r, φ + π)
        phi = np.where(r < 0, phi + np.pi, phi)
        polar = np.stack([r * r, np.mod(phi / (2 * np.pi), 1.0)])
        m = _ggx_visible_normals_in_xz_plane(d, mu, _uniforms(polar))
    return d, w, m, (w * m).sum(0), weights


@lru_cache(maxsize=64)
def rough_transmittance(kind: str, alpha: float, eta: float, beckmann_g1: str = "exact") -> np.ndarray:
    """t(μ_j) (TABLE_SIZE,) float64 for μ_j = linspace(0, 1) clamped ≥ 1e-6: the share of light
    from direction μ that a rough dielectric interface (relative IOR η) lets through,
    ∫ D_w(m) (1 − F(w·m)) G1(w_t, m) dω_m, w_t refracted about m."""
    d, w, m, cos_wm, weights = _coating_quadrature(kind, alpha, eta, beckmann_g1)
    F, cos_t, eta_it = (a.astype(np.float64) for a in fresnel_dielectric(cos_wm, eta))
    inv = 1.0 / eta_it
    wt = _normalize(m * (cos_wm * inv + cos_t) - w * inv)
    transmitted = (1.0 - F) * d._G1(wt, m)
    return transmitted.reshape(TABLE_SIZE, -1) @ weights


@lru_cache(maxsize=64)
def rough_reflectance(kind: str, alpha: float, eta: float, beckmann_g1: str = "exact") -> np.ndarray:
    """r(μ_j) (TABLE_SIZE,) float64: the share reflected and not masked on the way out,
    ∫ D_w(m) F(w·m) G1(w_r, m) dω_m, w_r mirrored about m (same nodes as the transmittance)."""
    d, w, m, cos_wm, weights = _coating_quadrature(kind, alpha, eta, beckmann_g1)
    # m is visible from w (w·m ≥ 0): only the reflectance of light arriving from outside
    F = fresnel_dielectric_reflectance(cos_wm, eta).astype(np.float64)
    wr = 2.0 * cos_wm * m - w
    return (F * d._G1(wr, m)).reshape(TABLE_SIZE, -1) @ weights


def lookup_table(table: np.ndarray, cos_theta: np.ndarray, rows=None) -> np.ndarray:
    """Linear interpolation of a TABLE_SIZE table over [0, 1] at cos θ (n,), in the precision
    of cos θ (float32 for the renderer's batches, float64 otherwise). rows (n,) intp, optional:
    per-ray offsets into several tables laid end to end (table (k·TABLE_SIZE,), the offset of
    table r is r·TABLE_SIZE: a gathered batch of coatings)."""
    dtype = np.float32 if np.asarray(cos_theta).dtype == np.float32 else np.float64
    # clamped to [0, 1] (numpy 2's np.clip is one ufunc, faster than np.maximum and np.minimum)
    x = np.clip(np.asarray(cos_theta, dtype), 0.0, 1.0) * (TABLE_SIZE - 1)
    table = np.asarray(table, dtype)
    # the node below x, as a float of x's precision (an integer array would promote f and
    # the result to float64), and the fraction of the way to the next one
    below = np.clip(np.floor(x), -np.inf, TABLE_SIZE - 2)
    # int32 indices (half the conversion's cost of intp), and takes without numpy's bounds
    # check: every index lies in [0, TABLE_SIZE − 2] of its table by the clamps above
    i = below.astype(np.int32)
    f = x - below
    if rows is not None:
        i += rows
    return np.take(table, i, mode="clip") * (1 - f) + np.take(table[1:], i, mode="clip") * f


@lru_cache(maxsize=64)
def _member_parameters(members: tuple):
    """The parameters of a batch of coatings (`RoughPlastic.gather`) laid side by side once per
    group, each as its own coating computes with it, in the lobes' precision: the tables end
    to end (k·TABLE_SIZE,), their offsets (k,) int32, ρ/(1 − R_int) (3, k), the specular
    reflectance (3, k), or (3, 1) when every member has the same, w_s and 1 − w_s (k,)."""
    dtype = members[0].distribution.dtype

    def side_by_side(values):
        return np.asarray(values, dtype)

    specular = np.concatenate([b.specular_reflectance.eval(None) for b in members], 1)
    if (specular == specular[:, :1]).all():
        specular = specular[:, :1]
    return (np.concatenate([b._transmittance for b in members]),
            np.arange(len(members), dtype=np.int32) * TABLE_SIZE,
            side_by_side(np.concatenate([b._diffuse_albedo(None, b.internal_reflectance) for b in members], 1)),
            side_by_side(specular),
            side_by_side([b.specular_sampling_weight for b in members]),
            side_by_side([1 - b.specular_sampling_weight for b in members]))


@register("bsdf", "roughplastic")
class RoughPlastic(CoatedBase, BSDF):
    """Mitsuba's `roughplastic` (see the module docstring). Differences from Mitsuba: the
    Beckmann G1 is the exact one (Mitsuba's is a rational fit, within 0.35 %); α is a constant.

    Parameters:
    - distribution (string, "beckmann"): "beckmann" or "ggx"
    - alpha (float, 0.1): the coating's roughness (isotropic only, as in Mitsuba)
    - int_ior (float or string, "polypropylene"): the coating's index, 1.49
    - ext_ior (float or string, "air"): the outside's index, 1.000277
    - diffuse_reflectance (texture, 0.5): the base's albedo ρ
    - specular_reflectance (texture, 1.0): factor on the coating's reflection
    - nonlinear (boolean, false): the per-colour series ρ/(1 − ρ R_int)
    - sample_visible (boolean, true): sample the visible normals
    """

    flags = BSDFFlags.DIFFUSE | BSDFFlags.GLOSSY
    #: a gathered batch's per-ray parameters (`gather`); None for one coating, which computes
    #: them from its own numbers: table offsets (n,), ρ/(1 − R_int) and the specular
    #: reflectance (3, n), the lobe weights (w_s, 1 − w_s) (n,) each, ρ (3, n) for the AOV
    _table_rows = _albedo_rays = _specular_rays = _lobe_weights = _gathered = None
    keeps_wo_terms = True

    def __init__(self, distribution="beckmann", alpha=0.1, int_ior="polypropylene", ext_ior="air",
                 diffuse_reflectance=0.5, specular_reflectance=1.0, nonlinear=False,
                 sample_visible=True, beckmann_g1="exact"):
        self._init_coating(int_ior, ext_ior, diffuse_reflectance, specular_reflectance, nonlinear)
        self.distribution = MicrofacetDistribution(distribution, float(alpha), beckmann_g1=beckmann_g1)
        self.sample_visible = bool(sample_visible)
        a = self.distribution.alpha_u
        kind = self.distribution.kind
        #: t(μ) of the coating from outside, and R_int from the inside's transmittance
        self.external_transmittance = rough_transmittance(kind, a, self.eta, beckmann_g1)
        #: the same table in the precision the lobes are evaluated in, converted once
        self._transmittance = self.external_transmittance.astype(self.distribution.dtype)
        r_int = rough_reflectance(kind, a, 1 / self.eta, beckmann_g1)
        mu = np.maximum(1e-6, np.linspace(0.0, 1.0, TABLE_SIZE))
        # cosine-weighted hemispherical average of what the underside reflects back
        self.internal_reflectance = float(2 * np.mean(r_int * mu))

    def batch_key(self):
        """Coatings with constant reflectances, the same distribution kind, precision, IOR and
        options are shaded in one call (their α, tables and reflectances per ray)."""
        if not (self.diffuse_reflectance.is_constant and self.specular_reflectance.is_constant):
            return None
        d = self.distribution
        return ("roughplastic", d.kind, d.beckmann_g1, d.dtype, self.eta, self.nonlinear,
                self.sample_visible)

    @staticmethod
    def gather(bsdfs, which):
        """One RoughPlastic whose parameters for ray j are those of `bsdfs[which[j]]` (bsdfs of
        one `batch_key`): each per-ray number is the one its own coating computes with, in the
        same precision, so that every ray's result is the same to the bit."""
        members = tuple(bsdfs)
        out = copy.copy(members[0])
        table, rows, albedo, specular, ws, wd = _member_parameters(members)

        def per_ray(values):
            return np.take(values, which, axis=-1, mode="clip")

        out.distribution = MicrofacetDistribution.gather([b.distribution for b in members], which)
        out._transmittance = table
        out._table_rows = per_ray(rows)
        out._albedo_rays = per_ray(albedo)
        # one specular reflectance for all (glossy-box's): its (3, 1), not a per-ray copy
        out._specular_rays = specular if specular.shape[1] == 1 else per_ray(specular)
        out._lobe_weights = per_ray(ws), per_ray(wd)
        out._gathered = members, which
        return out

    def albedo(self):
        if self._gathered is None:
            return super().albedo()
        members, which = self._gathered
        return np.take(np.concatenate([b.diffuse_reflectance.eval(None) for b in members], 1), which,
                       axis=1, mode="clip")

    def __repr__(self):
        d = self.distribution
        return f"RoughPlastic({d.kind}, alpha={d.alpha_u:g}, int_ior={self.int_ior:g}, ext_ior={self.ext_ior:g})"

    @classmethod
    def from_props(cls, props):
        kwargs = {"distribution": props.string("distribution", "beckmann", choices=("beckmann", "ggx")),
                  "alpha": props.float("alpha", 0.1, nonnegative=True),
                  "sample_visible": props.bool("sample_visible", True), **cls._coating_props(props)}
        with located(props.where):
            return cls(**kwargs)

    def to_mitsuba(self) -> dict:
        return {"type": "roughplastic", "distribution": self.distribution.kind,
                "alpha": float(self.distribution.alpha_u), "sample_visible": self.sample_visible,
                **self._coating_export()}

    def _of_wo(self, wo):
        """(t(cos θ_o), the lobe probabilities (p_s, p_d), Smith's 1/(1 + Λ(wo))) (n,) each in
        the distribution's precision: the terms of wo alone, which NEE's evaluation and the
        sample at one vertex share (`BSDF._wo_terms`)."""
        def compute():
            d = self.distribution
            w = np.asarray(wo, d.dtype)
            t_o = lookup_table(self._transmittance, w[2], self._table_rows)
            return t_o, self._lobe_probabilities(t_o), d._smith(w)
        return self._wo_terms(wo, compute)

    def _terms(self, wo, wi, uv, of_wo=None):
        """The specular value, diffuse value (3, n), the half vector's D, G1(wo), wo·h, h_z and
        t(cos θ_o), shared by eval, pdf and sample (of_wo: `_of_wo(wo)` when the caller has
        it), in the distribution's precision (`dtype`: float32 unless the lobe is narrow)."""
        d = self.distribution
        t_o, _, smith_o = self._of_wo(wo) if of_wo is None else of_wo
        wo = np.asarray(wo, d.dtype)
        wi = np.asarray(wi, d.dtype)
        h = _normalize(wo + wi)
        D = d._D(h)
        g1_o = d._G1(wo, h, smith_o)
        dot = wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2]
        # wo·h ≥ 0: h lies between wo and wi, so the light meets the coating from outside
        F = fresnel_dielectric_reflectance(dot, self.eta)
        with np.errstate(divide="ignore", invalid="ignore"):
            spec = F * D * g1_o * d._G1(wi, h) / (4 * wo[2] * wi[2])
        t_i = lookup_table(self._transmittance, wi[2], self._table_rows)
        albedo = self._diffuse_albedo(uv, self.internal_reflectance) if self._albedo_rays is None \
            else self._albedo_rays
        diffuse = albedo * (t_o * t_i / (self.eta * self.eta * np.pi))
        specular = (self.specular_reflectance.eval(uv) if self._specular_rays is None
                    else self._specular_rays) * spec
        return specular, diffuse, D, g1_o, dot, h[2], t_o

    def _lobe_probabilities(self, t_o):
        if self._lobe_weights is None:
            ws = self.specular_sampling_weight
            wd = 1 - ws
        else:
            ws, wd = self._lobe_weights
        p_s = (1 - t_o) * ws
        p_d = t_o * wd
        total = p_s + p_d
        return p_s / total, p_d / total

    def _pdf(self, wo, wi, D, g1_o, dot, h_z, t_o, lobes=None, upper=None):
        """The mixture's density per steradian of wi; lobes: (p_s, p_d) of t_o and upper
        (both cosines > 0), when the caller has them."""
        p_s, p_d = self._lobe_probabilities(t_o) if lobes is None else lobes
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.sample_visible:
                # D_wo(h) / (4 wo·h) = G1(wo, h) D(h) / (4 cos θ_o)
                p_spec = g1_o * D / (4 * wo[2])
            else:
                p_spec = D * h_z / (4 * dot)
        p_spec = np.where(dot > 0, p_spec, 0)
        if upper is None:
            upper = (wo[2] > 0) & (wi[2] > 0)
        return np.where(upper, p_s * p_spec + p_d * wi[2] / np.pi, 0)

    def eval(self, wo, wi, hit=None):
        upper = (wo[2] > 0) & (wi[2] > 0)
        specular, diffuse, D, *_ = self._terms(wo, wi, lookup_at(hit))
        f = np.where(D > 0, specular, 0) + diffuse
        return np.where(upper, f, 0).astype(np.float32, copy=False)

    def pdf(self, wo, wi, hit=None):
        of_wo = self._of_wo(wo)
        _, _, D, g1_o, dot, h_z, t_o = self._terms(wo, wi, lookup_at(hit), of_wo)
        return self._pdf(np.asarray(wo, self.distribution.dtype), np.asarray(wi, self.distribution.dtype),
                         D, g1_o, dot, h_z, t_o, of_wo[1]).astype(np.float32, copy=False)

    def eval_pdf(self, wo, wi, hit=None):
        """(f (3, n), pdf (n,)) float32 of `eval` and `pdf` from one evaluation of the terms."""
        upper = (wo[2] > 0) & (wi[2] > 0)
        of_wo = self._of_wo(wo)
        specular, diffuse, D, g1_o, dot, h_z, t_o = self._terms(wo, wi, lookup_at(hit), of_wo)
        f = np.where(upper, np.where(D > 0, specular, 0) + diffuse, 0)
        pdf = self._pdf(np.asarray(wo, self.distribution.dtype), np.asarray(wi, self.distribution.dtype), D, g1_o, dot, h_z, t_o,
                        of_wo[1], upper=upper)
        return f.astype(np.float32, copy=False), pdf.astype(np.float32, copy=False)

    def sample(self, wo, u, u_lobe=None, hit=None):
        if u_lobe is None:
            raise ValueError("roughplastic chooses between two lobes: sample() needs u_lobe")
        uv = lookup_at(hit)
        d = self.distribution
        of_wo = self._of_wo(wo)
        lobes = of_wo[1]
        wo = np.asarray(wo, d.dtype)
        specular = np.flatnonzero(np.asarray(u_lobe) < lobes[0])
        # the diffuse lobe's cosine-weighted directions, replaced where the specular lobe was
        # chosen by wo mirrored about a sampled facet normal (computed for those rays only)
        wi = cosine_hemisphere(u)[0]
        if specular.size:
            wo_s = np.take(wo, specular, axis=1)
            uu = _uniforms(np.take(u, specular, axis=1), d.dtype)
            d_s = d.take(specular)
            m = d_s._visible_normals(wo_s, uu) if self.sample_visible else d_s._normals(uu)
            # renormalised: float32 arithmetic leaves |wi| off 1 by a few 1e-7 (see roughconductor)
            wi_s = _normalize(2 * (wo_s[0] * m[0] + wo_s[1] * m[1] + wo_s[2] * m[2]) * m - wo_s)
            for row, value in zip(wi, wi_s):
                row[specular] = value
        # value and density of the whole BSDF at the direction returned (both lobes could
        # have produced it)
        spec, diffuse, D, g1_o, dot, h_z, t_o = self._terms(wo, wi, uv, of_wo)
        pdf = self._pdf(wo, wi, D, g1_o, dot, h_z, t_o, lobes)
        f = np.where(D > 0, spec, 0) + diffuse
        valid = pdf > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(valid, f * wi[2] / pdf, 0)
        n = wo.shape[1]
        # a reflection: no crossing, η = 1 (None), nothing for the roulette's η² to multiply
        return BSDFSample(wi, weight.astype(np.float32, copy=False), np.where(valid, pdf, 0).astype(np.float32, copy=False),
                          np.zeros(n, bool))

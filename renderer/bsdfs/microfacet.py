"""Microfacet normal distributions, Smith shadowing–masking and normal sampling (chapter 9).

A rough surface is pictured as a field of tiny mirrors (microfacets). Their normals m are spread
around the macroscopic normal n = +z with the *normal distribution function* D(m), a density per
steradian of m normalised so that the microfacets' projected area equals the macro area:

    ∫ D(m) cos θ_m dω_m = 1.

Roughness α follows Mitsuba: it is α itself (not α², not a "roughness" that is squared later).
Two shapes of D are offered, both written with the per-axis roughness α_u (along x) and α_v
(along y) of an anisotropic surface (α_u = α_v for an isotropic one):

- Beckmann (Mitsuba's default): slopes (the tangent of the facet tilt) are Gaussian,
  D(m) = exp(−[(m_x/α_u)² + (m_y/α_v)²] / m_z²) / (π α_u α_v m_z⁴);
- GGX (Trowbridge–Reitz): longer tails,
  D(m) = 1 / (π α_u α_v [(m_x/α_u)² + (m_y/α_v)² + m_z²]²).

Smith's masking function G1(w, m) is the fraction of the facets with normal m that are visible
from w. With the separable Smith model (the one Mitsuba uses), G1 = χ⁺(w·m / w·n) / (1 + Λ(w)),
where Λ(w) measures how much back-facing microsurface a ray from w would pass over; it depends
on w only through a = 1 / (α_w tan θ_w), α_w the roughness in the plane of w:

- Beckmann: Λ = [exp(−a²) / (a √π) − erfc(a)] / 2, exact (Mitsuba uses a rational fit to it);
- GGX:      Λ = [√(1 + 1/a²) − 1] / 2.

Shadowing from the light and masking toward the viewer are treated as independent:
G(wo, wi, m) = G1(wo, m) G1(wi, m).

Two ways of sampling a normal are provided, each with its density per steradian of m:

- `sample_normal`: m ∝ D(m) cos θ_m (the classic choice; pdf D(m) cos θ_m);
- `sample_visible`: only the normals the viewer can see, in proportion to their visible projected
  area, the distribution of visible normals D_wo(m) = G1(wo, m) max(0, wo·m) D(m) / cos θ_o.
  Heitz (2018) for GGX; for Beckmann the slope inversion of Heitz & d'Eon (2014), solved to
  float64 round-off by a safeguarded Newton iteration (so the sampler matches D_wo exactly).

The public methods compute in float64 and return float32: directions (3, n), scalars (n,).
The private ones (`_D`, `_G1`, `_visible_normals`, ...) compute in the precision of the
directions they are given. The BSDFs evaluate in `MicrofacetDistribution.dtype`: float32
(Mitsuba's rgb variants' precision; a float32 pass costs about half a float64 one) unless
the lobe is narrow. Rounding the half vector h = (wo + wi)/|wo + wi| to float32 moves its
tangential part by about ε₃₂ ≈ 6e-8, which D reads stretched by 1/α: D's relative error is
about 4 ε₃₂/α, 5e-6 at α = `FLOAT32_ALPHA_MIN` (0.05), 2.4e-5 at α = 0.01. Below it the
BSDFs keep float64. The Beckmann visible-slope inversion always iterates in float64.
"""
from __future__ import annotations

import copy
from functools import lru_cache

import numpy as np

from ..lazy import lazy_module

special = lazy_module("scipy.special")

__all__ = ["MicrofacetDistribution", "ALPHA_MIN", "FLOAT32_ALPHA_MIN"]

#: Mitsuba clamps α to at least 1e-4 so that D stays finite; we do the same
ALPHA_MIN = 1e-4
#: the narrowest roughness the BSDFs evaluate in float32 (see the module docstring)
FLOAT32_ALPHA_MIN = 0.05

_SQRT_PI = float(np.sqrt(np.pi))
# the visible-slope inversion brackets its root in [−_SLOPE_MAX, _SLOPE_MAX]: a standard
# Gaussian slope beyond 6 has probability below erfc(6) ≈ 2e−17, far under float32 resolution
_SLOPE_MAX = 6.0
# uniform numbers are kept away from 0 and 1, where the inverse CDFs reach ±∞
_U_EPS = 2.0 ** -40


def _as64(w) -> np.ndarray:
    return np.asarray(w, dtype=np.float64)


def _normalize(v: np.ndarray) -> np.ndarray:
    """Unit vectors (3, n) from vectors v (3, n), in v's precision; a zero vector stays zero."""
    length2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    # the floor keeps 1/√ finite for a zero vector; 1e-300 underflows in float32
    tiny = 1e-300 if length2.dtype == np.float64 else 1e-30
    # max(length², tiny) as np.clip: the same bits for a floor > 0, and numpy 2's clip is about
    # twice as fast as np.maximum on float32 batches
    return v * (1.0 / np.sqrt(np.clip(length2, tiny, np.inf)))


def _uniforms(u, dtype=np.float64) -> np.ndarray:
    """u (2, n) as `dtype`, kept inside (0, 1). In float32 the upper bound rounds to 1: the
    samplers' numbers are below 1 already (at most 1 − 2⁻²⁴)."""
    u = np.asarray(u, dtype=dtype)
    if u.ndim != 2 or u.shape[0] != 2:
        raise ValueError(f"u must be a (2, n) array of uniform numbers in [0, 1), got shape {u.shape}")
    return np.clip(u, _U_EPS, 1.0 - _U_EPS)


def _cos_sin_2pi(u: np.ndarray):
    """(cos 2πu, sin 2πu) (n,) in u's precision, evaluated in float32: the angles only place a
    sample, whose direction is returned in float32 anyway, and float32 trigonometry is several
    times faster."""
    phi = (2.0 * np.pi * u).astype(np.float32)
    return np.cos(phi).astype(u.dtype), np.sin(phi).astype(u.dtype)


@lru_cache(maxsize=64)
def _member_roughness(distributions: tuple):
    """The members' α_u, α_v (None when every member is isotropic) and π α_u α_v (k,) in their
    common `dtype` (π α_u α_v multiplied in float64 and rounded once, as a member's D does),
    and (α_u, α_v) in float64: laid out once per group for `MicrofacetDistribution.gather`."""
    dtype = distributions[0].dtype
    alpha_u = np.array([d.alpha_u for d in distributions])
    alpha_v = np.array([d.alpha_v for d in distributions])
    pi_alpha_uv = np.array([np.pi * d.alpha_u * d.alpha_v for d in distributions])
    isotropic = bool(np.array_equal(alpha_u, alpha_v))
    return (alpha_u.astype(dtype), None if isotropic else alpha_v.astype(dtype),
            pi_alpha_uv.astype(dtype), (alpha_u, alpha_v))


class MicrofacetDistribution:
    """A microfacet normal distribution: D, Smith's Λ / G1 / G, and two normal samplers.

    kind: "beckmann" (Mitsuba's default) or "ggx". alpha_u, alpha_v: roughness α along x and y
    of the local frame (alpha_v defaults to alpha_u: isotropic); values below `ALPHA_MIN` are
    raised to it, as Mitsuba does. beckmann_g1: "exact" (the closed-form Λ above, the default)
    or "mitsuba" (the rational approximation of Walter et al. 2007 that Mitsuba 3 evaluates,
    within 0.35 % of the exact G1, for comparisons digit for digit); GGX's G1 is always exact.
    """

    #: a gathered distribution's per-ray π α_u α_v and its precision (see `gather`); None for
    #: one distribution, whose D computes π α_u α_v from its numbers
    pi_alpha_uv = None
    gathered_dtype = None
    #: a gathered distribution's member per ray (n,) and the members' α_u, α_v in float64
    #: (their numbers exactly), for the float64 steps of a float32 batch (Beckmann's slopes)
    gathered_which = members_alpha64 = None

    def __init__(self, kind: str = "beckmann", alpha_u: float = 0.1, alpha_v: float | None = None,
                 beckmann_g1: str = "exact"):
        kind = str(kind).lower()
        if kind not in ("beckmann", "ggx"):
            raise ValueError(f"microfacet distribution must be 'beckmann' or 'ggx', got {kind!r}")
        if beckmann_g1 not in ("exact", "mitsuba"):
            raise ValueError(f"beckmann_g1 must be 'exact' or 'mitsuba', got {beckmann_g1!r}")
        alpha_v = alpha_u if alpha_v is None else alpha_v
        for name, a in (("alpha_u", alpha_u), ("alpha_v", alpha_v)):
            if not np.isfinite(a) or a < 0:
                raise ValueError(f"{name} must be a finite roughness ≥ 0, got {a!r}")
        self.kind = kind
        self.alpha_u = max(float(alpha_u), ALPHA_MIN)
        self.alpha_v = max(float(alpha_v), ALPHA_MIN)
        self.beckmann_g1 = beckmann_g1

    def __repr__(self):
        return f"MicrofacetDistribution({self.kind!r}, alpha_u={self.alpha_u:g}, alpha_v={self.alpha_v:g})"

    @property
    def dtype(self):
        """The precision the BSDFs evaluate this distribution in: float32, or float64 when its
        narrowest roughness is below `FLOAT32_ALPHA_MIN` (float32's rounding of the half vector
        would then move D by more than ~5e-6 of itself)."""
        if self.gathered_dtype is not None:
            return self.gathered_dtype
        a_u, a_v = self.alpha_u, self.alpha_v
        # the constructor's roughnesses are floats (asked for several times per call of a BSDF:
        # np.min of a float costs a few microseconds); with_alpha's are arrays
        if type(a_u) is float and type(a_v) is float:
            narrowest = min(a_u, a_v)
        else:
            narrowest = min(np.min(a_u), np.min(a_v))
        return np.float32 if narrowest >= FLOAT32_ALPHA_MIN else np.float64

    @property
    def isotropic(self) -> bool:
        return bool(np.all(self.alpha_u == self.alpha_v))

    def with_alpha(self, alpha_u, alpha_v=None) -> "MicrofacetDistribution":
        """The same distribution with other roughnesses: numbers, or per-ray arrays (n,) (a
        roughness texture, or Mitsuba's α scaling for sampling without visible normals).
        Raised to at least `ALPHA_MIN`, like the constructor's."""
        d = copy.copy(self)
        alpha_v = alpha_u if alpha_v is None else alpha_v
        d.alpha_u = np.maximum(np.asarray(alpha_u, np.float64), ALPHA_MIN)
        d.alpha_v = np.maximum(np.asarray(alpha_v, np.float64), ALPHA_MIN)
        d.pi_alpha_uv = d.gathered_dtype = d.gathered_which = d.members_alpha64 = None
        return d

    @staticmethod
    def gather(distributions: list, which: np.ndarray) -> "MicrofacetDistribution":
        """One distribution whose roughness for ray j is that of `distributions[which[j]]`
        (which (n,): positions into the list, the dispatch's groups). The distributions share
        kind, G1 and `dtype`; the per-ray α_u, α_v and π α_u α_v are arrays of that precision,
        each the float32 (float64) rounding of the member's own number, so that every ray
        computes what its own distribution computes, to the bit."""
        d = copy.copy(distributions[0])
        alpha_u, alpha_v, pi_alpha_uv, d.members_alpha64 = _member_roughness(tuple(distributions))
        d.alpha_u = np.take(alpha_u, which, mode="clip")
        # isotropic members: one per-ray array for both axes
        d.alpha_v = d.alpha_u if alpha_v is None else np.take(alpha_v, which, mode="clip")
        d.pi_alpha_uv = np.take(pi_alpha_uv, which, mode="clip")
        d.gathered_dtype = alpha_u.dtype.type
        d.gathered_which = which
        return d

    def take(self, rays: np.ndarray) -> "MicrofacetDistribution":
        """The distribution of the rays `rays` (indices) of a batch: itself when its roughness
        is one number, otherwise a copy with the per-ray arrays of those rays."""
        if np.ndim(self.alpha_u) == 0 and np.ndim(self.alpha_v) == 0:
            return self
        d = copy.copy(self)
        for name in ("alpha_u", "alpha_v", "pi_alpha_uv", "gathered_which"):
            value = getattr(self, name)
            if value is not None and np.ndim(value) > 0:
                setattr(d, name, np.take(value, rays, mode="clip"))
        return d

    # -----------------------------------------------------------------------------------------
    # the distribution of normals
    # -----------------------------------------------------------------------------------------

    def D(self, m) -> np.ndarray:
        """Density of microfacet normals m (3, n), per steradian of m; 0 for m_z ≤ 0 and where
        D cos θ_m ≤ 1e-20 (as in Mitsuba). (n,) float32."""
        return self._D(_as64(m)).astype(np.float32)

    def _D(self, m: np.ndarray) -> np.ndarray:
        au, av = self.alpha_u, self.alpha_v
        norm = np.pi * au * av if self.pi_alpha_uv is None else self.pi_alpha_uv
        cos2 = m[2] * m[2]
        # the squared slope in the stretched frame: tan²θ_m weighted per axis by 1/α²
        sx, sy = m[0] / au, m[1] / av
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.kind == "beckmann":
                # Gaussian slopes: exp(−tan²θ/α²) over the Jacobian cos⁴θ from slopes to normals
                d = np.exp(-(sx * sx + sy * sy) / cos2) / (norm * cos2 * cos2)
            else:
                t = sx * sx + sy * sy + cos2
                d = 1.0 / (norm * t * t)
        # below the surface (and at the horizon, where the formulas give 0/0) there are no
        # facets; like Mitsuba, densities with D cos θ_m ≤ 1e-20 are flushed to 0, so that the
        # float32 results of eval and pdf (both ∝ D) become 0 together instead of one of them
        # rounding to a denormal and the other to 0
        with np.errstate(invalid="ignore"):
            return np.where((m[2] > 0) & (d * m[2] > 1e-20), d, 0.0)

    # -----------------------------------------------------------------------------------------
    # Smith shadowing-masking
    # -----------------------------------------------------------------------------------------

    def _a(self, w: np.ndarray) -> np.ndarray:
        """a = 1 / (α_w tan θ_w) for directions w (3, n); +inf at the normal, 0 at the horizon."""
        xy = (self.alpha_u * w[0]) ** 2 + (self.alpha_v * w[1]) ** 2
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.abs(w[2]) / np.sqrt(xy)

    def smith_lambda(self, w) -> np.ndarray:
        """Smith's Λ(w) for directions w (3, n): (n,) float32, 0 at the normal, +inf at the horizon."""
        return self._lambda(self._a(_as64(w))).astype(np.float32)

    def _lambda(self, a: np.ndarray) -> np.ndarray:
        # both formulas give 0 at a = ∞ (looking straight down: nothing hidden) and ∞ at a = 0
        # (grazing: everything hidden) without special cases
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.kind == "beckmann":
                return 0.5 * (np.exp(-a * a) / (a * _SQRT_PI) - special.erfc(a))
            return 0.5 * (np.sqrt(1.0 + 1.0 / (a * a)) - 1.0)

    def G1(self, w, m) -> np.ndarray:
        """Smith's masking: the fraction of facets with normal m seen from w. (n,) float32.

        w, m: (3, n). 0 when w sees the back of the facet (w·m and w·n of opposite signs).
        """
        return self._G1(_as64(w), _as64(m)).astype(np.float32)

    def _G1(self, w: np.ndarray, m: np.ndarray, smith=None) -> np.ndarray:
        """G1(w, m) in w's precision; smith: `_smith(w)` when the caller has it."""
        g = self._smith(w) if smith is None else smith
        # χ⁺: a facet can only be seen from the side its normal points to
        facing = (w[0] * m[0] + w[1] * m[1] + w[2] * m[2]) * w[2] > 0
        return np.where(facing, g, 0.0)

    def _smith(self, w: np.ndarray) -> np.ndarray:
        """1 / (1 + Λ(w)) (n,) in w's precision: G1 without its χ⁺, a function of w alone."""
        a = self._a(w)
        if self.kind == "beckmann" and self.beckmann_g1 == "mitsuba":
            # Mitsuba's rational fit of 1/(1 + Λ), 1 for a ≥ 1.6
            with np.errstate(invalid="ignore"):
                g = np.where(a >= 1.6, 1.0,
                             (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a))
        else:
            g = 1.0 / (1.0 + self._lambda(a))
        return g

    def G(self, wo, wi, m) -> np.ndarray:
        """Separable Smith shadowing–masking G1(wo, m) G1(wi, m). wo, wi, m: (3, n). (n,) float32."""
        wo, wi, m = _as64(wo), _as64(wi), _as64(m)
        return (self._G1(wo, m) * self._G1(wi, m)).astype(np.float32)

    # -----------------------------------------------------------------------------------------
    # sampling normals proportionally to D(m) cos θ_m
    # -----------------------------------------------------------------------------------------

    def sample_normal(self, u):
        """Normals m with density D(m) cos θ_m per steradian of m.

        u: (2, n) uniform in [0, 1). Returns (m (3, n) float32 with m_z > 0, pdf (n,) float32).
        D(m) cos θ_m dω_m is the distribution of slopes (x, y) = (−m_x/m_z, −m_y/m_z), so the
        slopes are drawn from it in the stretched frame (α = 1, isotropic), where the radius r
        and the angle φ separate, and the frame is then stretched back by (α_u, α_v).
        """
        m = self._normals(_uniforms(u)).astype(np.float32)
        return m, self.pdf_normal(m)

    def _normals(self, u: np.ndarray) -> np.ndarray:
        """The normals (3, n) float64 of `sample_normal`, for clamped u (2, n)."""
        if self.kind == "beckmann":
            # Gaussian slopes exp(−r²)/π: P(radius ≤ r) = 1 − exp(−r²)
            r = np.sqrt(-np.log1p(-u[0]))
        else:
            # GGX slopes 1/(π (1 + r²)²): P(radius ≤ r) = r² / (1 + r²)
            r = np.sqrt(u[0] / (1.0 - u[0]))
        cos_p, sin_p = _cos_sin_2pi(u[1])
        return self._normal_from_slopes(r * cos_p, r * sin_p)

    def pdf_normal(self, m) -> np.ndarray:
        """Density of `sample_normal` at m (3, n): D(m) cos θ_m per steradian. (n,) float32."""
        return self._pdf_normal(_as64(m)).astype(np.float32)

    def _pdf_normal(self, m: np.ndarray) -> np.ndarray:
        return self._D(m) * np.maximum(m[2], 0.0)

    def _normal_from_slopes(self, sx: np.ndarray, sy: np.ndarray) -> np.ndarray:
        """Unit normals (3, n) float64 of the facets with stretched-frame slopes (sx, sy).

        Stretching back multiplies the slopes by (α_u, α_v); a facet with slopes (x, y) has the
        normal (−x, −y, 1) / |(−x, −y, 1)|.
        """
        au, av = self.alpha_u, self.alpha_v
        if self.gathered_which is not None and np.result_type(sx, sy) == np.float64:
            # a gathered batch's float64 slopes: its members multiply by their own α
            au, av = (np.take(a, self.gathered_which, mode="clip") for a in self.members_alpha64)
        x, y = au * sx, av * sy
        return _normalize(np.stack([-x, -y, np.ones_like(x)]))

    # -----------------------------------------------------------------------------------------
    # sampling the visible normals
    # -----------------------------------------------------------------------------------------

    def pdf_visible(self, wo, m) -> np.ndarray:
        """Density of `sample_visible` at m (3, n) given the view direction wo (3, n).

        D_wo(m) = G1(wo, m) max(0, wo·m) D(m) / cos θ_o per steradian of m; 0 for wo.z ≤ 0.
        It integrates to 1 over m exactly because Λ is the right one: ∫ max(0, wo·m) D(m) dω_m
        = cos θ_o (1 + Λ(wo)). Returns (n,) float32.
        """
        return self._pdf_visible(_as64(wo), _as64(m)).astype(np.float32)

    def _pdf_visible(self, wo: np.ndarray, m: np.ndarray) -> np.ndarray:
        cos_o = wo[2]
        dot = wo[0] * m[0] + wo[1] * m[1] + wo[2] * m[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = self._G1(wo, m) * np.maximum(dot, 0.0) * self._D(m) / cos_o
        return np.where(cos_o > 0, pdf, 0.0)

    def sample_visible(self, wo, u):
        """Normals m visible from wo, with density D_wo(m) (see `pdf_visible`) per steradian.

        wo: (3, n) unit view directions with wo.z > 0 (others give pdf 0); u: (2, n) uniform in
        [0, 1). Returns (m (3, n) float32, pdf (n,) float32).

        Both distributions are stretch-invariant: stretching the surface by 1/(α_u, α_v) turns
        it into the isotropic α = 1 one, and the view direction with it. The visible normals
        are drawn there and the result is stretched back.
        """
        m = self._visible_normals(_as64(wo), _uniforms(u)).astype(np.float32)
        # the density at the float32 normal returned, so that it equals pdf_visible(wo, m)
        return m, self.pdf_visible(wo, m)

    def _visible_normals(self, wo: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The normals (3, n) float64 of `sample_visible`, for float64 wo (3, n) and clamped u."""
        upper = wo[2] > 0
        # the view direction in the stretched (α = 1) configuration (straight up if wo is below)
        v = _normalize(np.stack([np.where(upper, self.alpha_u * wo[0], 0.0),
                                 np.where(upper, self.alpha_v * wo[1], 0.0),
                                 np.where(upper, wo[2], 1.0)]))
        if self.kind == "ggx":
            return self._sample_visible_ggx(v, u)
        return self._sample_visible_beckmann(v, u)

    def _sample_visible_ggx(self, v: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Heitz (2018). With α = 1 the GGX microsurface is statistically a unit hemisphere:
        its visible normals are the points of the hemisphere seen from v, chosen uniformly in
        the projected area (a disk perpendicular to v, of which the half behind the hemisphere's
        rim is squashed to an ellipse of height v_z)."""
        vx, vy, vz = v
        # an orthonormal basis (t1, t2, v) around the view direction: t1 horizontal
        lensq = vx * vx + vy * vy
        tilted = lensq > 0
        inv = 1.0 / np.sqrt(np.where(tilted, lensq, 1.0))
        t1x = np.where(tilted, -vy * inv, 1.0)
        t1y = np.where(tilted, vx * inv, 0.0)
        # t2 = v × t1 (t1 has no z component)
        t2x, t2y, t2z = -vz * t1y, vz * t1x, vx * t1y - vy * t1x
        # a uniform point (p1, p2) on the unit disk seen along v
        r = np.sqrt(u[0])
        cos_p, sin_p = _cos_sin_2pi(u[1])
        p1, p2 = r * cos_p, r * sin_p
        # the projected hemisphere: the upper half-disk, plus the lower half squashed by v_z;
        # moving p2 toward the rim by (1 − s) keeps the density uniform over that shape
        s = 0.5 * (1.0 + vz)
        p2 = (1.0 - s) * np.sqrt(np.maximum(0.0, 1.0 - p1 * p1)) + s * p2
        # back onto the hemisphere along v
        pz = np.sqrt(np.maximum(0.0, 1.0 - p1 * p1 - p2 * p2))
        # un-stretch: normals transform with the inverse transpose, i.e. multiply by (α_u, α_v)
        return _normalize(np.stack([self.alpha_u * (p1 * t1x + p2 * t2x + pz * vx),
                                    self.alpha_v * (p1 * t1y + p2 * t2y + pz * vy),
                                    np.maximum(p2 * t2z + pz * vz, 0.0)]))

    def _sample_visible_beckmann(self, v: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Float64 whatever the precision of v and u (the inversion needs it).

        Heitz & d'Eon (2014), in slope space with α = 1, the view direction rotated into the
        xz-plane (azimuth 0, polar angle θ).

        A facet with slopes (x, y) has projected area toward v proportional to
        cos θ − x sin θ (for x < cot θ, else it faces away), so the visible slopes have the
        density (cos θ − x sin θ)⁺ exp(−x² − y²) / π, up to normalisation: y stays a Gaussian
        of variance 1/2, and x has the CDF
            C(x) = [cos θ (1 + erf x) / 2 + sin θ exp(−x²) / (2√π)] / C(cot θ),
        inverted numerically. The slopes are rotated back to the view azimuth and stretched.
        """
        v, u = v.astype(np.float64), u.astype(np.float64)
        sin_t = np.sqrt(np.maximum(0.0, 1.0 - v[2] * v[2]))
        cos_t = v[2]
        x = self._invert_visible_slope_cdf(cos_t, sin_t, u[0])
        y = special.erfinv(2.0 * u[1] - 1.0)
        # rotate from azimuth 0 to the azimuth of v
        norm_xy = np.sqrt(v[0] * v[0] + v[1] * v[1])
        safe = np.where(norm_xy > 0, norm_xy, 1.0)
        cos_p = np.where(norm_xy > 0, v[0] / safe, 1.0)
        sin_p = np.where(norm_xy > 0, v[1] / safe, 0.0)
        sx = cos_p * x - sin_p * y
        sy = sin_p * x + cos_p * y
        return self._normal_from_slopes(sx, sy)

    @staticmethod
    def _invert_visible_slope_cdf(cos_t: np.ndarray, sin_t: np.ndarray, u: np.ndarray,
                                  max_iter: int = 60) -> np.ndarray:
        """Solve C(x) = u for the visible-slope CDF of `_sample_visible_beckmann` (float64 (n,)).

        The unknown is t = erf(x) rather than x: as a function of t the unnormalised CDF
        g(t) = cos θ (1 + t)/2 + k exp(−x²), k = sin θ / (2√π), has the simple derivative
        (cos θ − x sin θ)/2 and is concave, so Newton's method converges in a few steps (in x
        the CDF has exponentially flat tails and Newton overshoots). The first guess replaces
        exp(−x²) by 1 − t² (equal at t = 0 and ±1), which makes g a quadratic in t. Every
        iterate shrinks a bracket [lo, hi] around the root and a step that would leave it is
        replaced by bisection, so the iteration cannot diverge. A sample stops once its Newton
        step is below 1e-9 (quadratic convergence: the last step leaves an error far smaller).
        """
        k_all = sin_t / (2.0 * _SQRT_PI)
        with np.errstate(divide="ignore"):
            cot = np.where(sin_t > 0, cos_t / np.where(sin_t > 0, sin_t, 1.0), np.inf)
        # facets with slope x > cot θ face away from the viewer: the support ends there
        x_max = np.minimum(cot, _SLOPE_MAX)
        t_max = special.erf(x_max)
        target_all = u * (0.5 * cos_t * (1.0 + t_max) + k_all * np.exp(-x_max * x_max))
        # the first guess: the smaller root of k t² − (cos θ/2) t − e = 0 (stable form), with the
        # quadratic model's own normalisation so that u ∈ (0, 1) maps into (−1, t_max)
        e = 0.5 * cos_t + k_all - u * (0.5 * cos_t * (1.0 + t_max) + k_all * (1.0 - t_max * t_max))
        disc = np.sqrt(np.maximum(0.25 * cos_t * cos_t + 4.0 * k_all * e, 0.0))
        t_all = np.clip(-2.0 * e / (0.5 * cos_t + disc), -1.0, t_max)

        # the samples still iterating, with their own compact copies of everything they need
        live = np.arange(t_all.size)
        t, lo, hi = t_all.copy(), np.full_like(t_all, -1.0), t_max.copy()
        c, k, s, target = cos_t, k_all, sin_t, target_all
        for _ in range(max_iter):
            x = special.erfinv(t)
            f = 0.5 * c * (1.0 + t) + k * np.exp(-x * x) - target
            above = f > 0
            hi = np.where(above, t, hi)
            lo = np.where(above, lo, t)
            with np.errstate(divide="ignore", invalid="ignore"):
                t_new = t - f / (0.5 * (c - x * s))
            t_new = np.where((t_new >= lo) & (t_new <= hi), t_new, 0.5 * (lo + hi))
            going = ~(np.abs(t_new - t) <= 1e-9)
            t_all[live] = t_new
            if not going.any():
                break
            live, t, lo, hi = live[going], t_new[going], lo[going], hi[going]
            c, k, s, target = c[going], k[going], s[going], target[going]
        # t = −1 would be an infinite slope; the bracket of the support keeps x finite
        return np.clip(special.erfinv(t_all), -_SLOPE_MAX, x_max)

"""What `bumpmap` and `normalmap` share: a nested BSDF seen in a perturbed shading frame.

Both compute a new shading normal n' at each hit from a texture (`perturbation`) and let the
nested BSDF shade in the frame (s', t', n'). Everything is in the local coordinates of the
original shading frame (n = +z); Mitsuba's tangent s_m (∂p/∂u made perpendicular to n: its
shading frame's first axis, which ours, rotated about n, need not be) is read off the hit's
dp_du. As Mitsuba 3 does:

- flip_invalid_normals: where the viewer wo sees n' from behind (cos θ_o · (wo·n') ≤ 0), n' is
  mirrored about n, (x, y, z) → (−x, −y, z) (Schüssler et al. 2017);
- s' = a reference tangent made perpendicular to n' (Gram–Schmidt), t' = n' × s': s_m for
  normalmap, the full ∂p/∂u for bumpmap (Mitsuba 3.9's choices; they differ where ∂p/∂u has a
  normal component, and only anisotropic nested BSDFs can tell);
- a light direction wi on different sides of the two frames' surfaces (cos θ_i · cos θ'_i ≤ 0)
  gets nothing: eval and pdf are 0 there, and a sampled one gets weight 0 and pdf 0;
- use_shadowing_function: the value and the sample weight are multiplied by the shadowing term
  of Estevez et al. 2019, G = 2/(1 + √(1 + α²·tan²θ_i)) with α² = min(tan²θ_n'/8, 1), which
  darkens light arriving at grazing angles of the true surface (the "bump terminator");
- the cosine is the one in the perturbed frame. Our `eval` is f without the cosine (the
  integrator multiplies by |cos θ_i| of the original frame), so it returns
  f'(wo', wi')·|cos θ'_i|·G / |cos θ_i|: times |cos θ_i| that is what Mitsuba's eval returns.
"""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFFlags, BSDFSample


def normalize(v: np.ndarray) -> np.ndarray:
    """v (3, n) float64 divided by its length (0 stays 0)."""
    length = np.sqrt((v * v).sum(0))
    return v / np.where(length > 0, length, 1.0)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def tan2_theta(v: np.ndarray) -> np.ndarray:
    """tan²θ of unit vectors v (3, n) against +z (∞ in the tangent plane)."""
    c2 = v[2] * v[2]
    with np.errstate(divide="ignore"):
        return np.maximum(1 - c2, 0) / c2


def shadow_terminator(n_p: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """Estevez et al.'s shadowing term (n,) for the perturbed normal n_p and the light wi, both
    in the original frame: Smith's G1 of a GGX surface with α² = tan²θ_n'/8."""
    alpha2 = np.minimum(0.125 * tan2_theta(n_p), 1.0)
    return 2 / (1 + np.sqrt(1 + alpha2 * tan2_theta(wi)))


def need_tangents(hit, who: str):
    if hit is None or hit.dp_du is None:
        raise ValueError(f"{who} perturbs the shading frame: it needs the hit's tangents "
                         "(HitAttributes.dp_du, dp_dv, ng)")
    return hit


def tangent_frame(hit):
    """Mitsuba's shading tangents (s_m, t_m) (3, n) float64 in our local coordinates."""
    dp_du = np.asarray(hit.dp_du, np.float64)
    zero = np.zeros_like(dp_du[0])
    s_m = np.stack([dp_du[0], dp_du[1], zero])
    length = np.sqrt((s_m * s_m).sum(0))
    s_m = np.where(length > 0, s_m / np.where(length > 0, length, 1.0), np.array([[1.0], [0.0], [0.0]]))
    return s_m, np.stack([-s_m[1], s_m[0], zero])


class PerturbedFrameBSDF(BSDF):
    """Base class: subclasses set `nested`, `flip_invalid_normals`, `use_shadowing_function`
    and implement `perturbation(hit, s_m, t_m) -> n'` (3, n) float64, not necessarily unit, in
    our local coordinates."""

    nested: BSDF
    flip_invalid_normals = True
    use_shadowing_function = True

    def _init_flags(self):
        self.flags = self.nested.flags | BSDFFlags.SPATIALLY_VARYING | BSDFFlags.TANGENTS

    def perturbation(self, hit, s_m, t_m):
        raise NotImplementedError(f"{type(self).__name__}.perturbation")

    def reference_tangent(self, hit, s_m):
        """The tangent that s' is made from (3, n): Mitsuba's shading tangent s_m."""
        return s_m

    def albedo(self):
        return self.nested.albedo()

    def frame(self, wo, hit):
        """The perturbed frame (s', t', n'), each (3, n) float64 in our local coordinates."""
        hit = need_tangents(hit, type(self).__name__)
        s_m, t_m = tangent_frame(hit)
        n = self.perturbation(hit, s_m, t_m)
        if self.flip_invalid_normals:
            wo = np.asarray(wo, np.float64)
            flip = wo[2] * (wo * n).sum(0) <= 0
            n = np.where(flip, n * np.array([[-1.0], [-1.0], [1.0]]), n)
        length = np.sqrt((n * n).sum(0))
        ok = np.isfinite(length) & (length > 0)
        n = np.where(ok, n / np.where(ok, length, 1.0), np.array([[0.0], [0.0], [1.0]]))
        ref = self.reference_tangent(hit, s_m)
        s = ref - n * (n * ref).sum(0)
        length = np.sqrt((s * s).sum(0))
        s = np.where(length > 0, s / np.where(length > 0, length, 1.0), t_m)
        return s, cross(n, s), n

    @staticmethod
    def _into(frame, v):
        s, t, n = frame
        v = np.asarray(v, np.float64)
        return np.stack([(v * s).sum(0), (v * t).sum(0), (v * n).sum(0)])

    def _perturbed(self, wo, wi, hit):
        frame = self.frame(wo, hit)
        wo_p, wi_p = self._into(frame, wo), self._into(frame, wi)
        # the light direction must be on the same side of both surfaces
        same_side = np.asarray(wi, np.float64)[2] * wi_p[2] > 0
        return frame, wo_p.astype(np.float32), wi_p.astype(np.float32), same_side

    def _shadowing(self, n_p, wi):
        if not self.use_shadowing_function:
            return 1.0
        return shadow_terminator(n_p, np.asarray(wi, np.float64))

    def eval(self, wo, wi, hit=None):
        frame, wo_p, wi_p, same_side = self._perturbed(wo, wi, hit)
        f = self.nested.eval(wo_p, wi_p, hit).astype(np.float64)
        cos_i = np.abs(np.asarray(wi, np.float64)[2])
        # f'·|cos θ'_i|·G / |cos θ_i|: the integrator's |cos θ_i| turns it into Mitsuba's value
        ok = same_side & (cos_i > 0)
        ratio = np.where(ok, np.abs(wi_p[2]) / np.where(cos_i > 0, cos_i, 1.0), 0.0)
        return (f * ratio * self._shadowing(frame[2], wi)).astype(np.float32)

    def pdf(self, wo, wi, hit=None):
        _, wo_p, wi_p, same_side = self._perturbed(wo, wi, hit)
        return np.where(same_side, self.nested.pdf(wo_p, wi_p, hit), 0).astype(np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        frame = self.frame(wo, hit)
        s = self.nested.sample(self._into(frame, wo).astype(np.float32), u, u_lobe, hit)
        fs, ft, fn = frame
        wi_p = np.asarray(s.wi, np.float64)
        # back to the original frame: wi = s'·x' + t'·y' + n'·z'
        wi = fs * wi_p[0] + ft * wi_p[1] + fn * wi_p[2]
        active = (wi[2] * wi_p[2] > 0) & np.any(s.weight != 0, axis=0)
        weight = np.where(active, s.weight * self._shadowing(fn, wi), 0).astype(np.float32)
        pdf = np.where(active, s.pdf, 0).astype(np.float32)
        return BSDFSample(wi.astype(np.float32), weight, pdf, s.is_delta, s.eta, s.is_null)

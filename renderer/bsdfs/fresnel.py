"""Fresnel reflectance of smooth interfaces: conductors (complex IOR) and dielectrics."""
from __future__ import annotations

import numpy as np


def fresnel_conductor(cos_i: np.ndarray, eta: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Unpolarised reflectance of a conductor with complex IOR η + ik, per rgb channel.

    cos_i: (n,) cosine of the incident angle (≥ 0); eta, k: (3,). Returns (3, n) float32.
    Exact formula for the average of the s- and p-polarised reflectances, computed in float32
    for float32 cosines (the renderer's batches) and in float64 otherwise.
    """
    dtype = np.float32 if np.asarray(cos_i).dtype == np.float32 else np.float64
    c = np.clip(np.asarray(cos_i, dtype), 0, 1)[None, :]
    eta = np.asarray(eta, dtype).reshape(3, 1)
    k = np.asarray(k, dtype).reshape(3, 1)
    c2 = c * c
    s2 = 1 - c2
    t0 = eta * eta - k * k - s2
    a2b2 = np.sqrt(t0 * t0 + 4 * eta * eta * k * k)
    a = np.sqrt(np.maximum(0.5 * (a2b2 + t0), 0))
    # s-polarised
    t1 = a2b2 + c2
    t2 = 2 * a * c
    # the denominators' floors as np.clip (the same bits as np.maximum for a floor > 0, faster)
    rs = (t1 - t2) / np.clip(t1 + t2, 1e-30, np.inf)
    # p-polarised
    t3 = c2 * a2b2 + s2 * s2
    t4 = t2 * s2
    rp = rs * (t3 - t4) / np.clip(t3 + t4, 1e-30, np.inf)
    return (0.5 * (rs + rp)).astype(np.float32, copy=False)


def fresnel_dielectric(cos_i: np.ndarray, eta: float):
    """Reflectance of a smooth dielectric interface with relative IOR η = η_inside / η_outside.

    cos_i: (n,) signed cosine of the incident direction with the normal (> 0: arriving from
    outside). Returns (F (n,), cos_t (n,) signed cosine of the refracted direction — negative
    on the opposite side —, eta_it (n,) the relative IOR across the crossing, 1/eta_it = η_t/η_i).
    Total internal reflection gives F = 1 and cos_t = 0.
    """
    cos_i = np.asarray(cos_i, np.float64)
    outside = cos_i >= 0
    eta_it = np.where(outside, eta, 1 / eta)
    eta_ti = 1 / eta_it
    # Snell: sin²θ_t = sin²θ_i / η²
    cos_t2 = 1 - (1 - cos_i * cos_i) * (eta_ti * eta_ti)
    tir = cos_t2 <= 0
    ci = np.abs(cos_i)
    ct = np.sqrt(np.maximum(cos_t2, 0))
    a_s = (ci - eta_it * ct) / np.maximum(ci + eta_it * ct, 1e-30)
    a_p = (eta_it * ci - ct) / np.maximum(eta_it * ci + ct, 1e-30)
    F = np.where(tir, 1.0, 0.5 * (a_s * a_s + a_p * a_p))
    cos_t = np.where(outside, -ct, ct)
    return F.astype(np.float32), np.where(tir, 0.0, cos_t).astype(np.float32), eta_it.astype(np.float32)


def fresnel_dielectric_reflectance(cos_i: np.ndarray, eta: float) -> np.ndarray:
    """F alone of `fresnel_dielectric`, for light arriving from outside (cos_i ≥ 0; negative
    cosines are taken as 0): what a coating's reflection needs. Computed in the precision of
    cos_i (float32 for the renderer's batches). Returns F (n,) float32; 1 under total internal
    reflection (η < 1 beyond the critical angle)."""
    c = np.asarray(cos_i)
    c = np.maximum(c if c.dtype == np.float32 else c.astype(np.float64), 0)
    eta = float(eta)
    # Snell: cos²θ_t = 1 − sin²θ_i / η²
    cos_t2 = 1 - (1 - c * c) * (1 / (eta * eta))
    ct = np.sqrt(np.maximum(cos_t2, 0))
    # the denominators' floors as np.clip (the same bits as np.maximum for a floor > 0, faster)
    a_s = (c - eta * ct) / np.clip(c + eta * ct, 1e-30, np.inf)
    a_p = (eta * c - ct) / np.clip(eta * c + ct, 1e-30, np.inf)
    return np.where(cos_t2 <= 0, 1, 0.5 * (a_s * a_s + a_p * a_p)).astype(np.float32, copy=False)


def fresnel_diffuse_reflectance(eta: float) -> float:
    """The hemispherical average 2∫ F(μ; η) μ dμ of the dielectric Fresnel reflectance, for light
    arriving uniformly (cosine-weighted) on an interface of relative IOR η, as the polynomial
    fits Mitsuba uses: Egan & Hilgeman (1973) for η < 1, d'Eon & Irving (2011) otherwise.
    `tests/materials` checks both against quadrature of `fresnel_dielectric`."""
    eta = float(eta)
    if eta < 1:
        return -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    r = 1.0 / eta
    return (0.919317 - 3.4793 * r + 6.75335 * r ** 2 - 7.80989 * r ** 3
            + 4.98554 * r ** 4 - 1.36881 * r ** 5)

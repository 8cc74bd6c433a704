"""Chapter 6: Russian roulette, the unbiased way to end paths.

A path continues with probability q and, when it does, its throughput is divided by q, so the
expected contribution is unchanged: E = q·(β/q)·L + (1 − q)·0 = β·L.
"""
from __future__ import annotations

import numpy as np

from ..samplers import draw_1d

#: the survival rules we offer: Mitsuba's (to match its references), the seed lesson's, and one
#: whose variance stays bounded (pbrt-v4's)
RR_MODES = ("mitsuba", "seed", "bounded", "none")


def survival_probability(beta: np.ndarray, mode: str, eta_squared: np.ndarray | None = None) -> np.ndarray:
    """q per path from the throughput β (3, n): (n,) float32.

    eta_squared: (n,) the product of η² over the refractions the path made (None: 1). Crossing
    into glass scales radiance, hence β, by 1/η², and crossing out by η²: that is a change of
    units, not a loss of energy, so the rules look at β·η² (Mitsuba's and pbrt's rule) and a
    path inside glass is not killed more often than outside it.

    mitsuba: q = min(max(β), 0.95) — a path whose throughput has dropped is likely to stop.
    seed:    q = clamp(max(β), 0.05, 0.95) — never below 5 %, so dark paths still have a chance.
    bounded: q = min(max(β), 1) — roulette only while max β < 1, and then β/q has max 1 (pbrt-v4).

    The first two cap q at 0.95 even when β ≥ 1, so every surviving step multiplies β by up to
    1/0.95: in a bright closed scene (albedo 0.999) β grows like (a/0.95)^k along long paths
    and the estimator's second moment like (a²/0.95)^k, which diverges with the depth. With
    `bounded` a survivor's max β is at most max(1, its value before the roulette), so every
    vertex's weight stays bounded and so does the variance.
    """
    peak = beta.max(0)
    if eta_squared is not None:
        peak = peak * eta_squared.astype(np.float32)
    if mode == "mitsuba":
        return np.minimum(peak, np.float32(0.95))
    if mode == "seed":
        return np.clip(peak, np.float32(0.05), np.float32(0.95))
    if mode == "bounded":
        return np.minimum(peak, np.float32(1))
    raise ValueError(f"unknown Russian roulette mode '{mode}'; choose one of {', '.join(RR_MODES)}")


def russian_roulette(beta: np.ndarray, depth: int, sampler, mode: str = "mitsuba",
                     rr_depth: int = 5, throughput: np.ndarray | None = None, lanes=None,
                     eta_squared: np.ndarray | None = None):
    """Decide which paths survive this bounce.

    beta: (3, n) the factor to divide by q — the path throughput after this bounce's BSDF weight
    (iterative form) or this bounce's weight alone (recursive form, which then passes the full
    `throughput` (3, n) that q is computed from). depth: path vertices so far. sampler: the
    sample stream (one 1D draw for the lanes `lanes`, the camera samples of the n paths) or a
    numpy Generator. eta_squared: (n,) the paths' accumulated η² (see `survival_probability`).
    Returns (survive (n,) bool, beta (3, n) with survivors divided by their q).
    Before `rr_depth`, or with mode "none", every path survives unchanged.
    """
    n = beta.shape[1]
    if mode == "none" or depth < rr_depth:
        return np.ones(n, bool), beta
    q = survival_probability(beta if throughput is None else throughput, mode, eta_squared)
    # BEGIN EXERCISE ch06.russian-roulette
    survive = draw_1d(sampler, lanes, n) < q
    # divide by the survival probability: keeps the estimator unbiased
    beta = beta / np.where(survive, q, np.float32(1))
    # END EXERCISE
    return survive, beta

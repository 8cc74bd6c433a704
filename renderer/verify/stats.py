"""The statistical test kit: how a Monte Carlo renderer is checked without tuned tolerances.

A Monte Carlo result is random, so "is it right?" becomes a hypothesis test: assume the code is
correct (the null hypothesis), compute how surprising the observed result would then be (the
p-value), and reject when it is more surprising than a fixed significance α. Under a correct
implementation a test then fails with probability α — no more — and a wrong one fails with a
probability that grows with the number of samples. Nothing is tuned to "what passed once".

The kit:

- `sidak(alpha, m)`: the per-test significance that keeps a family of m independent tests at an
  overall false-alarm rate α. Every test below takes `alpha` (the family's) and `m`.
- `z_test_mean`, `t_test_mean`: one estimator's samples against a known value (a closed form).
- `z_test_estimate`: the same from an estimate's (mean, variance of the mean) pair.
- `two_sample_test` (Welch's t-test) and `two_estimate_test`: two estimators against each other.
- `chi2_sphere`, `chi2_planar`: Pearson's χ² goodness of fit of a sampler (directions on the
  sphere, points in a rectangle of the plane) against the density it claims, and
  `chi2_from_counts` for any histogram. `plot_chi2` draws observed against expected counts.
  They live in `chi2.py` (which builds on this module; this one imports nothing of the kit).

Every test returns a result whose `passed` is the verdict and whose `message` is one human line
with the measured numbers (what the course checklist prints when a test fails).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..lazy import lazy_module

_sps = lazy_module("scipy.stats")

__all__ = [
    "sidak", "StatResult",
    "z_test_mean", "t_test_mean", "z_test_estimate", "two_sample_test", "two_estimate_test",
]


# ---------------------------------------------------------------------------------------------
# significance
# ---------------------------------------------------------------------------------------------

def sidak(alpha: float, m: int = 1) -> float:
    """Per-test significance 1 − (1 − α)^(1/m) for a family of m independent tests.

    If each of m independent tests rejects a correct implementation with probability α_test,
    the chance that at least one does is 1 − (1 − α_test)^m; setting that to α gives α_test.
    Computed with log1p/expm1 so that tiny α and large m keep their digits.
    """
    alpha = float(alpha)
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    if int(m) != m or m < 1:
        raise ValueError(f"m (the number of tests in the family) must be a positive integer, got {m}")
    return -math.expm1(math.log1p(-alpha) / int(m))


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------

@dataclass
class StatResult:
    """The outcome of one test.

    test: its name; statistic: z, t or χ²; p_value: probability, under the null hypothesis, of
    a statistic at least this extreme; alpha: the per-test significance used (after Šidák);
    passed: p_value ≥ alpha (and, for χ², no impossible samples); message: one line for people.
    """

    test: str
    statistic: float
    p_value: float
    alpha: float
    passed: bool
    message: str

    def __str__(self) -> str:
        return self.message

    def __bool__(self) -> bool:
        return bool(self.passed)




def _compare(p: float, alpha: float) -> str:
    return f"p = {p:.3g} {'≥' if p >= alpha else '<'} α = {alpha:.3g}"


def _samples_1d(x, name: str) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array of per-sample estimates, got shape {x.shape} "
                         "(test each channel separately)")
    if x.size < 2:
        raise ValueError(f"{name} needs at least 2 samples to estimate a variance, got {x.size}")
    return x


def _nonfinite_result(test: str, x: np.ndarray, name: str, alpha: float) -> StatResult | None:
    bad = int(np.count_nonzero(~np.isfinite(x)))
    if bad == 0:
        return None
    return StatResult(test, float("nan"), 0.0, alpha, False,
                      f"{bad} of {x.size} {name} are NaN or infinite")


def _two_sided_normal(z: float) -> float:
    return float(2.0 * _sps.norm.sf(abs(z)))


def _ratio(diff: float, se: float) -> float:
    """diff / se, with 0/0 = 0 (no spread and no difference) and d/0 = ±inf."""
    if se > 0:
        return diff / se
    return 0.0 if diff == 0 else math.copysign(math.inf, diff)


# ---------------------------------------------------------------------------------------------
# tests of a mean
# ---------------------------------------------------------------------------------------------

def _checked_samples(test: str, samples, alpha: float):
    """The samples as a 1-D float array, and the failed result to return if any is not finite."""
    x = _samples_1d(samples, "samples")
    return x, _nonfinite_result(test, x, "samples", alpha)


def _mean_and_error(x: np.ndarray):
    """(n, sample mean, standard error s/√n) of 1-D samples."""
    n = x.size
    return n, float(x.mean()), float(x.std(ddof=1) / math.sqrt(n))


def z_test_mean(samples, expected: float, alpha: float = 0.01, m: int = 1) -> StatResult:
    """Is the mean of an estimator's samples consistent with the known value `expected`?

    samples: (n,) independent estimates (for example one per pixel sample). The statistic is
    z = (mean − expected) / (s/√n), s the sample standard deviation: by the central limit
    theorem approximately standard normal when the estimator is unbiased. Two-sided p-value.
    Good for large n; use `t_test_mean` when n is small (tens of samples).
    """
    a = sidak(alpha, m)
    x, bad = _checked_samples("z-test", samples, a)
    if bad is not None:
        return bad
    n, mean, se = _mean_and_error(x)
    z = _ratio(mean - float(expected), se)
    p = _two_sided_normal(z)
    message = (f"mean {mean:.4g} vs {float(expected):.4g} ± {se:.2g}, z = {z:.3g} "
               f"(n = {n}, {_compare(p, a)})")
    return StatResult("z-test", z, p, a, p >= a, message)


def t_test_mean(samples, expected: float, alpha: float = 0.01, m: int = 1) -> StatResult:
    """Student's one-sample t-test of the samples' mean against `expected`.

    samples: (n,). The same statistic as `z_test_mean`, compared with Student's t distribution
    with n − 1 degrees of freedom, which accounts for the uncertainty of s itself (exact for
    normal samples, and the safer choice when n is small).
    """
    a = sidak(alpha, m)
    x, bad = _checked_samples("t-test", samples, a)
    if bad is not None:
        return bad
    n, mean, se = _mean_and_error(x)
    t = _ratio(mean - float(expected), se)
    p = float(2.0 * _sps.t.sf(abs(t), n - 1))
    message = (f"mean {mean:.4g} vs {float(expected):.4g} ± {se:.2g}, t = {t:.3g} "
               f"(n = {n}, df = {n - 1}, {_compare(p, a)})")
    return StatResult("t-test", t, p, a, p >= a, message)


def z_test_estimate(estimate, expected: float, alpha: float = 0.01, m: int = 1) -> StatResult:
    """z-test of an estimate given as a (mean, variance of the mean) pair against `expected`.

    For results that were accumulated without keeping the samples (a film pixel stores its mean
    and the variance of that mean). z = (mean − expected)/√var; two-sided p-value.
    """
    a = sidak(alpha, m)
    mean, var = (float(v) for v in estimate)
    if not (math.isfinite(mean) and math.isfinite(var)) or var < 0:
        return StatResult("z-test", float("nan"), 0.0, a, False,
                          f"the estimate (mean {mean}, variance of the mean {var}) is not finite and ≥ 0")
    se = math.sqrt(var)
    z = _ratio(mean - float(expected), se)
    p = _two_sided_normal(z)
    message = f"mean {mean:.4g} vs {float(expected):.4g} ± {se:.2g}, z = {z:.3g} ({_compare(p, a)})"
    return StatResult("z-test", z, p, a, p >= a, message)


def two_sample_test(a, b, alpha: float = 0.01, m: int = 1) -> StatResult:
    """Welch's t-test: do two estimators (samples a (n_a,) and b (n_b,)) have the same mean?

    t = (mean_a − mean_b) / √(s_a²/n_a + s_b²/n_b), compared with Student's t distribution with
    the Welch–Satterthwaite degrees of freedom; it does not assume equal variances (two
    sampling strategies for the same integral usually have very different ones).
    """
    al = sidak(alpha, m)
    x = _samples_1d(a, "a")
    y = _samples_1d(b, "b")
    for arr, name in ((x, "samples of a"), (y, "samples of b")):
        bad = _nonfinite_result("Welch t-test", arr, name, al)
        if bad is not None:
            return bad
    va = float(x.var(ddof=1) / x.size)
    vb = float(y.var(ddof=1) / y.size)
    diff = float(x.mean() - y.mean())
    se = math.sqrt(va + vb)
    t = _ratio(diff, se)
    if va + vb > 0:
        df = (va + vb) ** 2 / (va ** 2 / (x.size - 1) + vb ** 2 / (y.size - 1))
        p = float(2.0 * _sps.t.sf(abs(t), df))
    else:
        df = math.inf
        p = 1.0 if diff == 0 else 0.0
    message = (f"means {x.mean():.4g} vs {y.mean():.4g}, difference {diff:.3g} ± {se:.2g}, "
               f"t = {t:.3g} (df = {df:.3g}, {_compare(p, al)})")
    return StatResult("Welch t-test", t, p, al, p >= al, message)


def two_estimate_test(a, b, alpha: float = 0.01, m: int = 1) -> StatResult:
    """Two-sample z-test from two (mean, variance of the mean) pairs a and b.

    z = (mean_a − mean_b)/√(var_a + var_b): the two estimates must be independent (different
    seeds). The per-pixel image comparison is this test applied to every pixel.
    """
    al = sidak(alpha, m)
    ma, va = (float(v) for v in a)
    mb, vb = (float(v) for v in b)
    if not all(math.isfinite(v) for v in (ma, va, mb, vb)) or va < 0 or vb < 0:
        return StatResult("two-sample z-test", float("nan"), 0.0, al, False,
                          f"estimates ({ma}, {va}) and ({mb}, {vb}) must be finite with variances ≥ 0")
    se = math.sqrt(va + vb)
    z = _ratio(ma - mb, se)
    p = _two_sided_normal(z)
    message = (f"estimates {ma:.4g} ± {math.sqrt(va):.2g} vs {mb:.4g} ± {math.sqrt(vb):.2g}, "
               f"z = {z:.3g} ({_compare(p, al)})")
    return StatResult("two-sample z-test", z, p, al, p >= al, message)

"""Chapter 3: Monte Carlo integration, the tool that turns the rendering equation into code.

To estimate I = ∫ f(x) dx over some domain, draw x₁ … x_N independently from a density p that
is positive wherever f is not zero, and average the ratios

    F_N = (1/N) Σ f(x_i) / p(x_i).

Each ratio has expectation ∫ (f/p) p dx = I, so F_N is unbiased whatever p is: dividing by the
density undoes the preference p shows for some regions. Its standard deviation is σ/√N, with
σ² = Var[f(X)/p(X)]: the error falls as N^(−1/2) (four times the samples for half the noise),
and a p shaped like f makes σ small (importance sampling; σ = 0 when p ∝ f ≥ 0).

This module is the chapter's small toolkit:

- `estimate(f, sample, n, rng)`: the estimator above, returning the mean and its standard error
  (the student's exercise `ch03.mc-estimator`).
- Samplers over the hemisphere of directions around +z (`uniform_hemisphere`,
  `cosine_hemisphere`, `cosine_power_hemisphere`), the whole sphere (`uniform_sphere`) and the
  unit interval (`power_interval`), each returning its samples and their density. They use the
  simplest inversion formulas; chapter 5 builds the renderer's own float32 warps.
- Integrands with closed forms: `cos_power(n)` with ∫_H cosⁿθ dω = 2π/(n + 1)
  (`cos_power_integral`), and `hemisphere_integral` to estimate any ∫_H f dω in one call.
- `convergence_study` and `fit_loglog`: the RMSE of the estimator for growing N, and the slope
  of log RMSE against log N with its standard error (exercise `ch03.convergence`).

Directions are (3, n) float64 unit vectors with cos θ = w[2]; densities over directions are
per steradian, over the interval per unit length.
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

__all__ = [
    "Estimate", "estimate", "hemisphere_integral",
    "uniform_hemisphere", "cosine_hemisphere", "cosine_power_hemisphere", "uniform_sphere",
    "power_interval", "cos_power", "cos_power_integral",
    "ConvergenceStudy", "convergence_study", "fit_loglog",
]


class Estimate(NamedTuple):
    """A Monte Carlo estimate: `mean` of the N ratios f/p and `stderr`, the estimated standard
    deviation of that mean (s/√N, s the sample standard deviation of the ratios)."""

    mean: float
    stderr: float


def estimate(f: Callable, sample: Callable, n: int, rng: np.random.Generator) -> Estimate:
    """One-sample-per-draw Monte Carlo estimate of ∫ f, from `n` independent draws of `sample`.

    f: maps a batch of points x (as `sample` returns them) to the integrand's values, (n,).
    sample: `sample(rng, n) -> (x, pdf)`, n points and their density pdf (n,) in the measure of
        the integral (per steradian for directions).
    n: the number of samples (at least 2, so that a standard error can be estimated).
    Returns `Estimate(mean, stderr)`: the average of f(x_i)/p(x_i) and its standard error.
    A sample with pdf 0 contributes 0: the sampler never produces such a point on purpose, and
    where p = 0 the estimator cannot see f at all (f must vanish there for it to be unbiased).
    """
    n = int(n)
    if n < 2:
        raise ValueError(f"n must be at least 2 to estimate a standard error, got {n}")
    x, pdf = sample(rng, n)
    fx = np.asarray(f(x), dtype=np.float64).reshape(-1)
    pdf = np.asarray(pdf, dtype=np.float64).reshape(-1)
    if fx.size != n or pdf.size != n:
        raise ValueError(f"expected {n} integrand values and densities, got {fx.size} and {pdf.size}")
    # BEGIN EXERCISE ch03.mc-estimator
    # one ratio per sample: the integrand divided by how likely the sample was
    ratios = np.divide(fx, pdf, out=np.zeros(n), where=pdf > 0)
    mean = ratios.mean()
    # the spread of the ratios, scaled down by √n: the uncertainty of their average
    stderr = ratios.std(ddof=1) / math.sqrt(n)
    # END EXERCISE
    return Estimate(float(mean), float(stderr))


# ---------------------------------------------------------------------------------------------
# samplers: (rng, n) -> (x, pdf)
# ---------------------------------------------------------------------------------------------

def _directions(cos_theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    sin_theta = np.sqrt(np.maximum(0.0, 1.0 - cos_theta * cos_theta))
    return np.stack([sin_theta * np.cos(phi), sin_theta * np.sin(phi), cos_theta])


def cosine_power_hemisphere(k: float) -> Callable:
    """A sampler of directions with density p(ω) = (k + 1)/(2π) · cosᵏθ on the hemisphere.

    The cumulative distribution of μ = cos θ is 1 − μ^(k+1), so μ = u^(1/(k+1)) with u uniform
    (1 − u is as uniform as u); φ is uniform. k = 0 is the uniform hemisphere, k = 1 the cosine
    distribution; a larger k crowds the samples around the normal.
    """
    k = float(k)
    if not k >= 0:
        raise ValueError(f"the exponent k must be ≥ 0, got {k}")

    def sample(rng: np.random.Generator, n: int):
        u = rng.random((2, n))
        # 1 − u lies in (0, 1]: μ > 0, never exactly on the horizon
        mu = (1.0 - u[0]) ** (1.0 / (k + 1.0))
        phi = 2.0 * np.pi * u[1]
        return _directions(mu, phi), (k + 1.0) / (2.0 * np.pi) * mu ** k

    sample.__name__ = f"cosine_power_hemisphere({k:g})"
    return sample


def uniform_hemisphere(rng: np.random.Generator, n: int):
    """Directions uniform over the hemisphere around +z: p = 1/(2π) per steradian."""
    return cosine_power_hemisphere(0.0)(rng, n)


def cosine_hemisphere(rng: np.random.Generator, n: int):
    """Directions with density cos θ/π per steradian (p ∝ Lambert's cosine)."""
    return cosine_power_hemisphere(1.0)(rng, n)


def uniform_sphere(rng: np.random.Generator, n: int):
    """Directions uniform over the whole sphere: p = 1/(4π) per steradian.

    Used on hemisphere integrands (zero below the horizon) it wastes half its samples, yet it
    stays unbiased: the wasted ones contribute 0, and 1/p is twice as large for the others.
    """
    u = rng.random((2, n))
    mu = 1.0 - 2.0 * u[0]
    return _directions(mu, 2.0 * np.pi * u[1]), np.full(n, 1.0 / (4.0 * np.pi))


def power_interval(k: float) -> Callable:
    """A sampler of x in (0, 1] with density p(x) = (k + 1)·xᵏ (k = 0: uniform), by x = u^(1/(k+1))."""
    k = float(k)
    if not k >= 0:
        raise ValueError(f"the exponent k must be ≥ 0, got {k}")

    def sample(rng: np.random.Generator, n: int):
        x = (1.0 - rng.random(n)) ** (1.0 / (k + 1.0))
        return x, (k + 1.0) * x ** k

    sample.__name__ = f"power_interval({k:g})"
    return sample


# ---------------------------------------------------------------------------------------------
# integrands with closed forms
# ---------------------------------------------------------------------------------------------

def cos_power(n: float) -> Callable:
    """The integrand ω ↦ max(cos θ, 0)ⁿ over directions (3, m); 0 below the horizon."""
    n = float(n)

    def f(w):
        return np.maximum(np.asarray(w)[2], 0.0) ** n * (np.asarray(w)[2] > 0)

    f.__name__ = f"cos^{n:g}"
    return f


def cos_power_integral(n: float) -> float:
    """∫_H cosⁿθ dω = 2π ∫₀¹ μⁿ dμ = 2π/(n + 1) (dω = sin θ dθ dφ = −dμ dφ).

    n = 0 is the hemisphere's solid angle 2π, n = 1 the projected solid angle π.
    """
    return 2.0 * np.pi / (float(n) + 1.0)


def hemisphere_integral(f: Callable, n: int, rng: np.random.Generator,
                        sampling: str = "uniform") -> Estimate:
    """Estimate ∫_H f(ω) dω with n directions drawn "uniform" or "cosine"-weighted."""
    samplers = {"uniform": uniform_hemisphere, "cosine": cosine_hemisphere}
    if sampling not in samplers:
        raise ValueError(f"sampling must be one of {', '.join(samplers)}, got {sampling!r}")
    return estimate(f, samplers[sampling], n, rng)


# ---------------------------------------------------------------------------------------------
# how fast does the error fall?
# ---------------------------------------------------------------------------------------------

class ConvergenceStudy(NamedTuple):
    """RMSE of an estimator at several sample counts, and the fitted line through
    (log N, log RMSE): slope (−½ for Monte Carlo), its standard error and the intercept."""

    ns: np.ndarray
    rmse: np.ndarray
    slope: float
    slope_stderr: float
    intercept: float


def fit_loglog(ns, errors):
    """Least-squares line log(error) = intercept + slope·log(N).

    ns, errors: (k,) positive, k ≥ 3. Returns (slope, slope_stderr, intercept), the standard
    error from the residuals: √(Σ r² / (k − 2) / Σ (x − x̄)²) with x = log N.
    """
    x = np.log(np.asarray(ns, dtype=np.float64))
    y = np.log(np.asarray(errors, dtype=np.float64))
    if x.shape != y.shape or x.ndim != 1 or x.size < 3:
        raise ValueError("ns and errors must be 1-D arrays of the same length, at least 3")
    # BEGIN EXERCISE ch03.convergence
    dx = x - x.mean()
    sxx = float(dx @ dx)
    slope = float(dx @ (y - y.mean())) / sxx
    intercept = float(y.mean() - slope * x.mean())
    residuals = y - (intercept + slope * x)
    # the residuals' variance, with two degrees of freedom spent on the line itself
    slope_stderr = math.sqrt(float(residuals @ residuals) / (x.size - 2) / sxx)
    # END EXERCISE
    return slope, slope_stderr, intercept


def convergence_study(f: Callable, sample: Callable, exact: float, ns, runs: int,
                      rng: np.random.Generator) -> ConvergenceStudy:
    """Run `estimate` `runs` times at each sample count in `ns` and fit the error's decay.

    The RMSE at N is √(mean over runs of (F_N − exact)²): for an unbiased estimator its square
    is Var[F_N] = σ²/N, so log RMSE = log σ − ½ log N, a line of slope −½.
    """
    ns = np.asarray(ns, dtype=np.int64)
    rmse = np.empty(ns.size)
    for i, n in enumerate(ns):
        errors = np.array([estimate(f, sample, int(n), rng).mean - exact for _ in range(runs)])
        rmse[i] = math.sqrt(float(np.mean(errors * errors)))
    slope, slope_stderr, intercept = fit_loglog(ns, rmse)
    return ConvergenceStudy(ns, rmse, slope, slope_stderr, intercept)

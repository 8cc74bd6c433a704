"""Chapter 3: the Monte Carlo error falls as N^(−1/2).

For an unbiased estimator, E[(F_N − I)²] = σ²/N exactly, so log RMSE = log σ − ½ log N. We
measure the RMSE at 11 sample counts (2² … 2¹², each from independent runs), fit a line to
(log N, log RMSE), and test slope = −½ with a t-test on the slope's standard error from the
fit's residuals (k − 2 = 9 degrees of freedom), at α = 0.01 Šidák-corrected over the M cases.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as sps

from renderer import montecarlo as mc
from renderer.verify import sidak

pytestmark = pytest.mark.chapter(3)

NS = 2 ** np.arange(2, 13)
RUNS = 300
CASES = [("uniform", 3), ("cosine", 2)]        # (sampling, n) for ∫ cosⁿ dω
M = len(CASES)
ALPHA_TEST = sidak(0.01, M)


@pytest.mark.item("ch03.convergence")
@pytest.mark.parametrize("sampling, n", CASES)
def test_rmse_falls_as_one_over_root_n(sampling, n):
    sampler = {"uniform": mc.uniform_hemisphere, "cosine": mc.cosine_hemisphere}[sampling]
    rng = np.random.default_rng([53, n])
    study = mc.convergence_study(mc.cos_power(n), sampler, mc.cos_power_integral(n), NS, RUNS, rng)
    dof = NS.size - 2
    t = (study.slope + 0.5) / study.slope_stderr
    p = 2 * sps.t.sf(abs(t), dof)
    assert p >= ALPHA_TEST, (
        f"slope {study.slope:.4f} ± {study.slope_stderr:.4f} vs −0.5, t = {t:.2f} "
        f"(df = {dof}, p = {p:.3g} < α = {ALPHA_TEST:.3g}); RMSE from {study.rmse[0]:.3g} "
        f"at N = {NS[0]} to {study.rmse[-1]:.3g} at N = {NS[-1]}")


@pytest.mark.item("ch03.convergence")
def test_fit_matches_ordinary_least_squares():
    """fit_loglog is ordinary least squares on the logarithms: compare it with scipy's
    linregress on noisy data (same slope, intercept and slope standard error)."""
    rng = np.random.default_rng(59)
    ns = 2.0 ** np.arange(1, 15)
    errors = 3.0 * ns ** -0.5 * np.exp(0.1 * rng.standard_normal(ns.size))
    slope, stderr, intercept = mc.fit_loglog(ns, errors)
    ref = sps.linregress(np.log(ns), np.log(errors))
    assert slope == pytest.approx(ref.slope, rel=1e-12)
    assert intercept == pytest.approx(ref.intercept, rel=1e-12)
    assert stderr == pytest.approx(ref.stderr, rel=1e-10)


@pytest.mark.item("ch03.convergence")
def test_fit_of_an_exact_power_law():
    """Points exactly on error = 2·N^(−1/2): slope −½, intercept log 2, no residual."""
    ns = np.array([4.0, 16.0, 64.0, 256.0])
    slope, stderr, intercept = mc.fit_loglog(ns, 2.0 / np.sqrt(ns))
    assert slope == pytest.approx(-0.5, abs=1e-12)
    assert intercept == pytest.approx(math.log(2.0), abs=1e-12)
    assert stderr == pytest.approx(0.0, abs=1e-12)

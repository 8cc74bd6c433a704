"""Chapter 9: the multiple importance sampling weights.

With two strategies a and b that could both have produced a sample x, the combined estimator
w_a(x) f(x)/p_a(x) + w_b(y) f(y)/p_b(y) is unbiased as long as w_a + w_b = 1 wherever f ≠ 0.
The power heuristic (β = 2) is w_a = p_a² / (p_a² + p_b²); the balance heuristic p_a/(p_a + p_b).
Checked here: closed-form values, the partition of unity, the edge cases (densities 0 or
infinite, large densities that would overflow float32 when squared), and an unbiased MIS
estimate of ∫ cos³ θ dω = π/2 from the uniform and cosine hemisphere samplers
(α = 0.01 for the one statistical test of this file).
"""

import numpy as np
import pytest

from renderer import sampling
from renderer.verify import sidak, z_test_mean

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.mis-weights")]

ALPHA = sidak(0.01, 1)


def random_pdfs(n, seed):
    """Pairs of densities spread over many orders of magnitude."""
    rng = np.random.default_rng(seed)
    return 10.0 ** rng.uniform(-4, 4, n), 10.0 ** rng.uniform(-4, 4, n)


def test_power_heuristic_values():
    a = np.array([1.0, 2.0, 1.0, 3.0, 0.5, 7.0], np.float32)
    b = np.array([1.0, 1.0, 3.0, 4.0, 0.0, 1e-3], np.float32)
    expected = a.astype(np.float64) ** 2 / (a.astype(np.float64) ** 2 + b.astype(np.float64) ** 2)
    w = sampling.power_heuristic(a, b)
    assert w.shape == a.shape and w.dtype == np.float32
    np.testing.assert_allclose(w, expected, rtol=1e-6)
    # the worked numbers: equal densities share, 2:1 gives 4/5, 3:4 gives 9/25
    np.testing.assert_allclose(w[:4], [0.5, 0.8, 0.1, 9 / 25], rtol=1e-6)


def test_balance_heuristic_values():
    a = np.array([1.0, 2.0, 1.0, 3.0, 0.5], np.float32)
    b = np.array([1.0, 1.0, 3.0, 4.0, 0.0], np.float32)
    np.testing.assert_allclose(sampling.balance_heuristic(a, b), [0.5, 2 / 3, 0.25, 3 / 7, 1.0], rtol=1e-6)


@pytest.mark.parametrize("heuristic", [sampling.power_heuristic, sampling.balance_heuristic])
def test_weights_of_the_two_strategies_sum_to_one(heuristic):
    a, b = random_pdfs(10_000, 1)
    np.testing.assert_allclose(heuristic(a, b) + heuristic(b, a), 1.0, rtol=1e-6)
    w = heuristic(a, b)
    assert ((w >= 0) & (w <= 1)).all()


def test_power_heuristic_favours_the_larger_density_more_than_balance():
    a, b = random_pdfs(10_000, 2)
    power, balance = sampling.power_heuristic(a, b), sampling.balance_heuristic(a, b)
    larger = a > b
    assert (power[larger] >= balance[larger] - 1e-7).all()
    assert (power[~larger] <= balance[~larger] + 1e-7).all()


@pytest.mark.parametrize("heuristic", [sampling.power_heuristic, sampling.balance_heuristic])
def test_edge_cases_are_safe(heuristic):
    a = np.array([0.0, np.inf, np.inf, 1.0, 0.0, 1e30, 3e-30], np.float32)
    b = np.array([0.0, np.inf, 1.0, np.inf, 2.0, 2e30, 0.0], np.float32)
    with np.errstate(all="raise"):            # no warning may escape either
        wa, wb = heuristic(a, b), heuristic(b, a)
    assert np.isfinite(wa).all() and np.isfinite(wb).all()
    # both densities 0: nobody produces the sample; a delta strategy takes all the weight
    np.testing.assert_array_equal(wa[:5], [0.0, 0.5, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(wa[:5] + wb[:5], [0.0, 1.0, 1.0, 1.0, 1.0])
    # large densities: 1e30² overflows float32, the weight must not
    big = 1 / 5 if heuristic is sampling.power_heuristic else 1 / 3
    np.testing.assert_allclose(wa[5], big, rtol=1e-6)
    assert wa[6] == 1.0


def test_mis_estimate_is_unbiased():
    # ∫_Ω cos³ θ dω = 2π ∫₀¹ z³ dz = π/2, one sample from each strategy per estimate
    n = 200_000
    rng = np.random.default_rng(3)
    x, px = sampling.uniform_hemisphere(rng.random((2, n)))
    y, py = sampling.cosine_hemisphere(rng.random((2, n)))
    fx, fy = x[2].astype(np.float64) ** 3, y[2].astype(np.float64) ** 3
    # each sample's weight compares the density of its own strategy with the other one's
    wx = sampling.power_heuristic(px, sampling.cosine_hemisphere_pdf(x))
    wy = sampling.power_heuristic(py, sampling.uniform_hemisphere_pdf(y))
    estimate = wx * fx / px + wy * fy / py
    r = z_test_mean(estimate, np.pi / 2, alpha=ALPHA)
    assert r.passed, r.message

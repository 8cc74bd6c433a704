"""The bounded-variance roulette rule (pbrt-v4's): q = min(max β, 1).

Unbiasedness at depth is checked by the deep furnace of the stress table; here the rule itself
and its point, that a survivor's throughput never grows past max(1, β).
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.integrators.russian_roulette import russian_roulette, survival_probability

pytestmark = pytest.mark.stress


def test_bounded_rule_roulettes_only_below_one():
    beta = np.array([[0.2, 0.9, 1.0, 3.0], [0.1, 0.5, 0.2, 0.1], [0.0, 0.3, 0.1, 0.2]], np.float32)
    q = survival_probability(beta, "bounded")
    np.testing.assert_array_equal(q, np.array([0.2, 0.9, 1.0, 1.0], np.float32))
    # Mitsuba's rule caps at 0.95 even for β ≥ 1: survivors gain a factor 1/0.95
    np.testing.assert_allclose(survival_probability(beta, "mitsuba"), [0.2, 0.9, 0.95, 0.95])


def test_bounded_survivors_keep_throughput_at_most_one():
    rng = np.random.default_rng(7)
    beta = rng.uniform(0, 1, (3, 100_000)).astype(np.float32)
    survive, out = russian_roulette(beta, depth=10, sampler=rng, mode="bounded", rr_depth=5)
    assert np.all(out[:, survive].max(0) <= 1 + 1e-6)
    # E[β_out · 1_survive] = β: the division by q keeps the estimator unbiased
    mean = (out * survive).mean(1)
    se = (out * survive).std(1) / np.sqrt(beta.shape[1])
    assert np.all(np.abs(mean - beta.mean(1)) < 4 * se)

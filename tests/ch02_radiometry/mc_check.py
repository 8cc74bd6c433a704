"""The Monte Carlo cross-check every chapter 2 test file shares."""
from __future__ import annotations

import numpy as np
from scipy.stats import norm


def critical_z(m_tests: int, alpha: float = 0.01) -> float:
    """Two-sided z for a family of m_tests checks at overall level α (Šidák)."""
    return float(norm.isf(0.5 * (1.0 - (1.0 - alpha) ** (1.0 / m_tests))))


def assert_mc_agrees(samples, expected, z: float):
    """The sample mean lies within z·σ/√N of `expected` (plus float64 rounding slack)."""
    mean = samples.mean()
    sigma = samples.std(ddof=1)
    tolerance = z * sigma / np.sqrt(samples.size) + 1e-12 * abs(expected)
    assert abs(mean - expected) <= tolerance, (
        f"Monte Carlo {mean:.6g} ± {sigma / np.sqrt(samples.size):.3g} vs closed form "
        f"{expected:.6g}: {abs(mean - expected) / (sigma / np.sqrt(samples.size)):.1f} σ, "
        f"allowed {z:.2f} σ")

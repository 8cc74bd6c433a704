"""The statistical test kit (`renderer.verify.stats`) tested on both sides.

A hypothesis test is only useful if
- under a correct implementation it fails at its stated rate α and no more often (otherwise
  the course reports bugs that are not there), and
- under a slightly wrong implementation it fails (otherwise it reports nothing).

The first is checked by repeating small tests over many seeds: the number of rejections is
tested against Binomial(runs, α) at a tiny significance (the kit is wrong if its false-alarm
rate is far above α — or far below, which would mean a test without power), and the p-values
must be uniform on [0, 1] (Kolmogorov–Smirnov), which is what "p-value" means under the null
hypothesis and what catches, say, a one-sided p-value reported as two-sided. The second is
checked by feeding the kit samplers and estimators with small, known mistakes.
Each single verdict below uses α = 0.01 Šidák-corrected over the verdicts of this file.
"""

import math

import numpy as np
import pytest
from scipy.stats import binomtest, kstest

from renderer import sampling
from renderer import verify as stats

# the Šidák family: every call of the kit at level ALPHA in this file, each parametrized case
# counted (recount when adding one)
N_VERDICTS = 32
ALPHA = stats.sidak(0.01, N_VERDICTS)

# calibration: RUNS repetitions of a test at level ALPHA_RUN; the rejection count is checked
# with a binomial test at level ALPHA_META (a false alarm here needs a very unlikely count)
RUNS = 200
ALPHA_RUN = 0.05
ALPHA_META = 1e-3


def assert_calibrated(results, rate: float = ALPHA_RUN):
    """Results of repeated tests of a true null hypothesis, at level `rate`: the rejection
    count is consistent with Binomial(runs, rate) (not significantly above, nor below) and the
    p-values are uniform."""
    runs = len(results)
    rejections = sum(not r.passed for r in results)
    above = binomtest(rejections, runs, rate, alternative="greater").pvalue
    below = binomtest(rejections, runs, rate, alternative="less").pvalue
    assert above >= ALPHA_META, f"{rejections}/{runs} rejections: false alarms above α = {rate} (p = {above:.2g})"
    assert below >= ALPHA_META, f"{rejections}/{runs} rejections: far fewer than α = {rate} (p = {below:.2g})"
    uniform = kstest([r.p_value for r in results], "uniform").pvalue
    assert uniform >= ALPHA_META, f"the p-values of {runs} runs are not uniform on [0, 1] (KS p = {uniform:.2g})"


# --- samplers with a known, small mistake -------------------------------------------------

def cosine_power_sampler(exponent: float):
    """Directions with density ∝ cos^e θ (inversion z = u^(1/(e+1))); e = 1 is the cosine."""
    def sample(u):
        z = u[0] ** (1.0 / (exponent + 1.0))
        r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        phi = 2.0 * np.pi * u[1]
        return np.stack([r * np.cos(phi), r * np.sin(phi), z]).astype(np.float32)
    return sample


def thinned_sphere_sampler(accept: float, rounds: int, flag_rejections: bool):
    """Uniform sphere directions, each with φ < π kept with probability `accept`.

    u has 3 rows per round (2 for the direction, 1 for the accept test). With
    `flag_rejections` a refused sample is returned with pdf 0 (one round); otherwise it is
    redrawn (up to `rounds` times), which makes the density 5 % lower on φ < π relative to
    φ ≥ π while the sampler keeps claiming a uniform pdf.
    """
    def sample(u):
        w, pdf = sampling.uniform_sphere(u[0:2])
        keep = (np.arctan2(w[1], w[0]) < 0) | (u[2] < accept)   # φ ∈ [π, 2π) ⇔ atan2 < 0
        if flag_rejections:
            return w, np.where(keep, pdf, np.float32(0))
        for r in range(1, rounds):
            redo = ~keep
            w2, _ = sampling.uniform_sphere(u[3 * r:3 * r + 2, redo])
            w[:, redo] = w2
            keep[redo] = (np.arctan2(w2[1], w2[0]) < 0) | (u[3 * r + 2, redo] < accept)
        return w, pdf
    return sample


def thinned_sphere_pdf(accept: float):
    """The honest density of the flagged thinning sampler: accept/(4π) on φ < π, 1/(4π) on φ ≥ π."""
    def pdf(w):
        lower = np.arctan2(w[1], w[0]) >= 0
        return np.where(lower, accept / (4 * np.pi), 1 / (4 * np.pi)).astype(np.float32)
    return pdf


# --- Šidák -----------------------------------------------------------------------------------

def test_sidak_keeps_the_family_rate():
    assert stats.sidak(0.01, 1) == pytest.approx(0.01, rel=1e-12)
    for alpha, m in [(0.01, 7), (0.05, 10), (1e-6, 1000)]:
        a = stats.sidak(alpha, m)
        # m independent tests at level a: at least one false alarm with probability alpha
        assert 1 - (1 - a) ** m == pytest.approx(alpha, rel=1e-9)
        assert alpha / m <= a <= alpha          # between Bonferroni and no correction
    assert stats.sidak(0.05, 10) == pytest.approx(0.0051162, rel=1e-4)
    for bad in [(0.0, 3), (1.0, 3), (0.01, 0), (0.01, 2.5)]:
        with pytest.raises(ValueError):
            stats.sidak(*bad)


# --- the χ² machinery itself ----------------------------------------------------------------

def test_pearson_pooling_and_degrees_of_freedom():
    # two cells below 5 are pooled into one of expected 6: 3 regular cells + pool → dof 3
    expected = np.array([2.0, 4.0, 100.0, 150.0, 144.0])
    observed = np.array([3.0, 1.0, 110.0, 140.0, 146.0])
    r = stats.chi2_from_counts(observed, expected, alpha=0.01)
    by_hand = ((4 - 6) ** 2 / 6 + (110 - 100) ** 2 / 100 + (140 - 150) ** 2 / 150
               + (146 - 144) ** 2 / 144)
    assert r.dof == 3 and r.cells == 4 and r.pooled == 2
    assert r.statistic == pytest.approx(by_hand)
    # a pool still below 5 (1 + 2 = 3) borrows the smallest regular cell
    r = stats.chi2_from_counts([1, 2, 10, 50, 40], [1.0, 2.0, 9.0, 48.0, 43.0])
    assert r.pooled == 3 and r.dof == 2
    assert r.statistic == pytest.approx((13 - 12) ** 2 / 12 + 4 / 48 + 9 / 43)


def test_pearson_fails_on_samples_where_the_pdf_is_zero():
    r = stats.chi2_from_counts([0, 3, 500, 497], [0.0, 0.0, 500.0, 500.0], alpha=ALPHA)
    assert not r.passed and r.p_value == 0.0
    assert "3 samples where the pdf is 0" in r.message
    # empty cells with no samples are simply left out
    r = stats.chi2_from_counts([0, 0, 500, 500], [0.0, 0.0, 500.0, 500.0], alpha=ALPHA)
    assert r.passed and r.dof == 1


@pytest.mark.parametrize("exponent", [1, 4])
def test_expected_counts_are_the_integrals_of_the_pdf(exponent):
    # the density (e + 1)/(2π) cos^e θ on the upper hemisphere has closed-form cell integrals:
    # ∫∫ (e + 1)/(2π) z^e dz dφ = (z1^(e+1) − z0^(e+1))/(2π) · Δφ on z > 0, and 0 below;
    # e = 4 is curved enough that a crude rule (one midpoint per piece) would be visibly off
    e = exponent
    n, res = 100_000, (8, 12)

    def pdf(w):
        return np.where(w[2] > 0, (e + 1) / (2 * np.pi) * np.maximum(w[2], 0) ** e, 0.0)

    r = stats.chi2_sphere(cosine_power_sampler(e), pdf, n=n, res=res, seed=3, alpha=ALPHA)
    z = np.linspace(-1, 1, res[0] + 1)
    z0, z1 = np.maximum(z[:-1], 0), np.maximum(z[1:], 0)
    closed = n * (z1 ** (e + 1) - z0 ** (e + 1))[:, None] / (2 * np.pi) * (2 * np.pi / res[1]) * np.ones(res[1])
    np.testing.assert_allclose(r.expected, closed, rtol=1e-6, atol=1e-9 * n)
    assert r.integral == pytest.approx(1.0, abs=1e-6)
    assert r.observed.sum() == n and r.observed[: res[0] // 2].sum() == 0
    assert r.passed, r.message


def test_zero_cells_next_to_the_support_are_pooled_far_ones_fail():
    # density 2 on x < 1/2 of the unit square; 8 × 8 cells, so x = 1/2 is a cell boundary
    def pdf(p):
        return np.where(p[0] < 0.5, 2.0, 0.0)

    def sampler(shift):
        def sample(u):
            p = np.stack([0.5 * u[0], u[1]])
            p[0, :20] = shift          # 20 strays in the column at x = shift
            return p.astype(np.float32)
        return sample

    # strays just across the edge of the support fall in cells a quadrature can miss a sliver
    # of: they are pooled (and 20 of 100 000 do not decide the test)
    near = stats.chi2_planar(sampler(0.52), pdf, n=100_000, res=(8, 8), seed=27, alpha=ALPHA)
    assert near.passed, near.message
    # strays far from the support are impossible samples
    far = stats.chi2_planar(sampler(0.9), pdf, n=100_000, res=(8, 8), seed=27, alpha=ALPHA)
    assert not far.passed and "20 samples where the pdf is 0" in far.message, far.message


# --- calibration: a correct sampler or estimator fails at rate α ----------------------------

def test_chi2_sphere_false_alarm_rate_is_alpha():
    assert_calibrated([
        stats.chi2_sphere(sampling.uniform_sphere, sampling.uniform_sphere_pdf, n=20_000,
                          res=(8, 16), seed=[101, k], alpha=ALPHA_RUN)
        for k in range(RUNS)])


def test_chi2_planar_false_alarm_rate_is_alpha():
    # density 4xy on the unit square, sampled by inversion (x = √u₀, y = √u₁)
    def sample(u):
        return np.sqrt(u).astype(np.float32)

    def pdf(p):
        return 4.0 * p[0] * p[1]

    assert_calibrated([
        stats.chi2_planar(sample, pdf, n=20_000, res=(10, 10), seed=[202, k], alpha=ALPHA_RUN)
        for k in range(RUNS)])


def uniform_hemisphere_estimates(rng, n, bias=1.0):
    """n Monte Carlo estimates of ∫ cos θ dω = π over the hemisphere (uniform sampling)."""
    w, pdf = sampling.uniform_hemisphere(rng.random((2, n)))
    return bias * w[2].astype(np.float64) / pdf


def test_z_test_false_alarm_rate_is_alpha():
    assert_calibrated([
        stats.z_test_mean(uniform_hemisphere_estimates(np.random.default_rng([303, k]), 2_000),
                          np.pi, alpha=ALPHA_RUN)
        for k in range(RUNS)])


def test_t_test_false_alarm_rate_is_alpha_for_small_samples():
    # Student's t is exact for normal samples, even with n = 4 (where the normal
    # approximation would reject about 15 % of the time instead of 5 %)
    assert_calibrated([
        stats.t_test_mean(np.random.default_rng([404, k]).normal(2.0, 3.0, size=4), 2.0,
                          alpha=ALPHA_RUN)
        for k in range(RUNS)])


def test_welch_false_alarm_rate_is_alpha():
    # two unbiased estimators of π with very different variances and sample counts
    results = []
    for k in range(RUNS):
        rng = np.random.default_rng([505, k])
        a = uniform_hemisphere_estimates(rng, 3_000)
        b = rng.normal(np.pi, 0.1, size=200)
        results.append(stats.two_sample_test(a, b, alpha=ALPHA_RUN))
    assert_calibrated(results)


def test_welch_false_alarm_rate_is_alpha_for_small_unequal_samples():
    # three noisy samples against forty precise ones: the difference's variance is almost all
    # from the three, so t has about 2 degrees of freedom (Welch–Satterthwaite), not 41; with
    # 41 (the pooled test's n_a + n_b − 2) the 5 % test rejects about three times too often
    results = []
    for k in range(RUNS):
        rng = np.random.default_rng([606, k])
        results.append(stats.two_sample_test(rng.normal(2.0, 4.0, size=3),
                                             rng.normal(2.0, 0.2, size=40), alpha=ALPHA_RUN))
    assert_calibrated(results)


# --- power: small mistakes are rejected -----------------------------------------------------

def test_chi2_rejects_density_five_percent_low_on_half_the_sphere():
    sampler = thinned_sphere_sampler(0.95, rounds=8, flag_rejections=False)
    r = stats.chi2_sphere(sampler, sampling.uniform_sphere_pdf, n=1_000_000, u_dim=24, seed=11,
                          alpha=ALPHA)
    assert not r.passed and r.p_value < ALPHA, r.message
    assert r.rejected == 0 and r.pdf_mismatch == 0          # only the histogram can tell


def test_chi2_rejects_rejections_the_pdf_does_not_account_for():
    sampler = thinned_sphere_sampler(0.95, rounds=1, flag_rejections=True)
    r = stats.chi2_sphere(sampler, sampling.uniform_sphere_pdf, n=1_000_000, u_dim=3, seed=12,
                          alpha=ALPHA)
    assert not r.passed and r.rejected > 20_000, r.message
    assert "rejected (pdf 0)" in r.message


def test_chi2_accepts_rejections_the_pdf_accounts_for():
    # the same sampler with its honest pdf (integral 0.975): rejections are an expected cell
    accept = 0.95
    sampler = thinned_sphere_sampler(accept, rounds=1, flag_rejections=True)

    def sample(u):
        w, pdf = sampler(u)
        # a kept sample's density is the honest one, not the uniform pdf it was drawn with
        return w, np.where(pdf > 0, thinned_sphere_pdf(accept)(w), np.float32(0))

    r = stats.chi2_sphere(sample, thinned_sphere_pdf(accept), n=1_000_000, u_dim=3, seed=13,
                          alpha=ALPHA)
    assert r.integral == pytest.approx((1 + accept) / 2, abs=1e-6)
    assert r.passed, r.message


def test_chi2_rejects_a_slightly_wrong_cosine_exponent():
    good = stats.chi2_sphere(cosine_power_sampler(1.0), sampling.cosine_hemisphere_pdf, seed=14,
                             alpha=ALPHA)
    assert good.passed, good.message
    bad = stats.chi2_sphere(cosine_power_sampler(1.05), sampling.cosine_hemisphere_pdf, seed=14,
                            alpha=ALPHA)
    assert not bad.passed, bad.message


def test_chi2_rejects_a_pdf_that_does_not_match_the_samples():
    # cosine samples returned with the uniform pdf: the histogram is right, the pdf is not
    def sample(u):
        w, _ = sampling.cosine_hemisphere(u)
        return w, sampling.uniform_hemisphere_pdf(w)
    r = stats.chi2_sphere(sample, sampling.cosine_hemisphere_pdf, seed=15, alpha=ALPHA)
    assert not r.passed and r.pdf_mismatch > 900_000, r.message
    assert "differs from pdf_fn" in r.message


def test_chi2_rejects_an_unnormalised_pdf():
    # cos θ without the 1/π: integrates to π
    r = stats.chi2_sphere(sampling.cosine_hemisphere, lambda w: np.maximum(w[2], 0), seed=16,
                          alpha=ALPHA)
    assert not r.passed and r.integral == pytest.approx(np.pi, rel=1e-5), r.message
    assert "integrates to 3.14" in r.message


def test_chi2_rejects_invalid_and_out_of_domain_samples():
    # directions that are not unit length
    r = stats.chi2_sphere(lambda u: 1.01 * sampling.uniform_sphere(u)[0],
                          sampling.uniform_sphere_pdf, n=100_000, res=(8, 16), seed=17, alpha=ALPHA)
    assert not r.passed and r.invalid == 100_000, r.message
    # a few NaN samples among good ones
    def with_nans(u):
        w, pdf = sampling.uniform_sphere(u)
        w[:, :3] = np.nan
        return w, pdf
    r = stats.chi2_sphere(with_nans, sampling.uniform_sphere_pdf, n=100_000, res=(8, 16), seed=18,
                          alpha=ALPHA)
    assert not r.passed and r.invalid == 3 and "3 invalid samples" in r.message
    # points outside a planar domain that carries all of the pdf
    r = stats.chi2_planar(lambda u: (1.001 * u).astype(np.float32), lambda p: np.ones(p.shape[1]),
                          n=100_000, res=(8, 8), seed=19, alpha=ALPHA)
    assert not r.passed and r.outside > 0, r.message


def test_z_test_rejects_a_two_percent_bias():
    rng = np.random.default_rng(20)
    x = uniform_hemisphere_estimates(rng, 100_000, bias=1.02)
    r = stats.z_test_mean(x, np.pi, alpha=ALPHA)
    assert not r.passed and r.statistic > 0, r.message
    t = stats.t_test_mean(x, np.pi, alpha=ALPHA)
    assert not t.passed, t.message
    # and the unbiased estimator at the same sample count passes
    ok = stats.z_test_mean(uniform_hemisphere_estimates(rng, 100_000), np.pi, alpha=ALPHA)
    assert ok.passed, ok.message


def test_welch_rejects_a_two_percent_difference():
    rng = np.random.default_rng(21)
    a = uniform_hemisphere_estimates(rng, 100_000)
    b = uniform_hemisphere_estimates(rng, 100_000, bias=1.02)
    r = stats.two_sample_test(a, b, alpha=ALPHA)
    assert not r.passed, r.message
    ok = stats.two_sample_test(a, uniform_hemisphere_estimates(rng, 50_000), alpha=ALPHA)
    assert ok.passed, ok.message


def test_tests_from_mean_and_variance_agree_with_tests_from_samples():
    rng = np.random.default_rng(22)
    a = uniform_hemisphere_estimates(rng, 50_000)
    b = uniform_hemisphere_estimates(rng, 80_000, bias=1.01)
    pair = lambda x: (x.mean(), x.var(ddof=1) / x.size)
    one = stats.z_test_estimate(pair(a), np.pi, alpha=ALPHA)
    assert one.statistic == pytest.approx(stats.z_test_mean(a, np.pi, alpha=ALPHA).statistic)
    two = stats.two_estimate_test(pair(a), pair(b), alpha=ALPHA)
    welch = stats.two_sample_test(a, b, alpha=ALPHA)
    assert two.statistic == pytest.approx(welch.statistic)
    assert two.p_value == pytest.approx(welch.p_value, rel=1e-3)


# --- what a student sees ----------------------------------------------------------------------

def test_messages_carry_the_measured_numbers():
    x = uniform_hemisphere_estimates(np.random.default_rng(23), 10_000, bias=0.5)
    r = stats.z_test_mean(x, np.pi, alpha=ALPHA)
    se = x.std(ddof=1) / math.sqrt(x.size)
    assert r.message.startswith(f"mean {x.mean():.4g} vs {np.pi:.4g} ± {se:.2g}, z = ")
    assert "<" in r.message and str(r) == r.message and not r
    c = stats.chi2_sphere(cosine_power_sampler(2.0), sampling.cosine_hemisphere_pdf,
                          n=100_000, res=(8, 16), seed=24, alpha=ALPHA)
    assert c.message.startswith("χ² = ") and "dof = " in c.message
    assert "largest deviation: cos θ ∈ [" in c.message


def test_failure_writes_a_picture(tmp_path):
    path = tmp_path / "fail" / "chi2.png"
    r = stats.chi2_sphere(cosine_power_sampler(2.0), sampling.cosine_hemisphere_pdf,
                          n=100_000, res=(8, 16), seed=25, alpha=ALPHA, plot_path=path)
    assert not r.passed and r.plot_path == str(path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ok_path = tmp_path / "pass.png"
    r = stats.chi2_planar(lambda u: u.astype(np.float32), lambda p: np.ones(p.shape[1]),
                          n=100_000, res=(8, 8), seed=26, alpha=ALPHA, plot_path=ok_path)
    assert r.passed and r.plot_path is None and not ok_path.exists(), r.message
    # and the picture can be drawn on demand
    assert stats.plot_chi2(r, ok_path).exists()


def test_nonfinite_estimates_fail_with_a_reason():
    x = np.ones(100)
    x[5] = np.nan
    r = stats.z_test_mean(x, 1.0, alpha=ALPHA)
    assert not r.passed and "1 of 100 samples are NaN or infinite" in r.message
    # a zero-variance estimator is exact: equal means pass, unequal ones fail
    assert stats.z_test_mean(np.full(10, 2.0), 2.0, alpha=ALPHA).passed
    assert not stats.z_test_mean(np.full(10, 2.0), 2.5, alpha=ALPHA).passed
    with pytest.raises(ValueError):
        stats.z_test_mean(np.ones((3, 10)), 1.0)

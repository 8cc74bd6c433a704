"""Image metrics and the statistical image test (`renderer.verify.metrics`).

Three kinds of checks:
- closed forms for RMSE / relMSE / SSIM and the edge-mask rule, on small synthetic images;
- calibration of `image_z_test` on synthetic data where the null hypothesis holds by
  construction: over RUNS seeds it may reject no more often than its α (Gaussian pixels, and
  heavy-tailed pixels where most samples are 0 — the regime of a BSDF-sampled path tracer at
  low spp), while the same data without the variance floor is rejected far too often;
- power on real renders of the Cornell box (64 × 64, max_depth 4, our `path_bsdf` integrator): a
  correct render passes against a render with another seed, at low and at high spp, and the test
  fails for a render that is 2 % too dark, blurred by a gaussian filter of σ = 0.5 pixel (what
  Mitsuba's default reconstruction filter does), or missing one bounce (max_depth 3).

Calibration counts are judged with a binomial test at ALPHA_META = 1e-3: a false alarm of this
file needs a very unlikely count. The render comparisons use fixed seeds and α = 0.01
Šidák-corrected over the three comparisons that must pass (RENDER_ALPHA); the broken renders
miss by many standard deviations (their messages say how many).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage
from scipy.stats import binomtest

import renderer
from renderer.verify import metrics
from renderer.verify import sidak

RUNS = 100
ALPHA_RUN = 0.1
ALPHA_META = 1e-3


# ---------------------------------------------------------------------------------------------
# closed forms
# ---------------------------------------------------------------------------------------------

def test_rmse_and_relmse_closed_forms():
    b = np.full((4, 5, 3), 0.5)
    a = b + 0.1
    assert metrics.rmse(a, b) == pytest.approx(0.1)
    assert metrics.mse(a, b) == pytest.approx(0.01)
    # (0.1)² / (0.25 + 0.01)
    assert metrics.relmse(a, b) == pytest.approx(0.01 / 0.26)
    assert metrics.RELMSE_EPSILON == 0.01
    with pytest.raises(ValueError, match="shape"):
        metrics.rmse(a, b[:3])


def test_ssim_is_one_for_identical_images_and_drops_with_noise():
    rng = np.random.default_rng(0)
    b = rng.random((32, 32, 3)) * 0.5
    assert metrics.ssim(b, b) == pytest.approx(1.0)
    noisy = b + rng.normal(0, 0.1, b.shape)
    assert metrics.ssim(noisy, b) < 0.9
    # values above 1 are clipped by the tone mapping: they cannot score worse than 1 itself
    assert metrics.ssim(np.full_like(b, 5.0), np.ones_like(b)) == pytest.approx(1.0)


def _square(h=24, w=24, value=20.0, background=0.2):
    img = np.full((h, w, 3), background)
    img[8:14, 10:16] = value
    return img


def test_edge_mask_marks_one_pixel_on_each_side_of_a_bright_edge():
    ref = _square()
    mask = metrics.edge_mask(ref)
    expected = np.zeros(ref.shape[:2], bool)
    expected[7:15, 9:17] = True            # the square grown by one pixel...
    expected[9:13, 11:15] = False          # ...minus its inside shrunk by one pixel
    np.testing.assert_array_equal(mask, expected)
    # the rule depends on the reference only and not on its scale
    np.testing.assert_array_equal(metrics.edge_mask(ref * 7.0), mask)
    # a faint edge (a jump of 0.3 on a background of 0.2) is not an emitter's rim
    assert not metrics.edge_mask(_square(value=0.5)).any()


def test_rmse_masked_leaves_out_exactly_the_masked_pixels():
    ref = _square()
    rng = np.random.default_rng(1)
    a = ref + rng.normal(0, 0.05, ref.shape)
    mask = metrics.edge_mask(ref)
    a[mask] += 3.0                          # large errors on the rim only
    expected = np.sqrt(np.mean((a[~mask] - ref[~mask]) ** 2))
    assert metrics.rmse_masked(a, ref) == pytest.approx(expected)
    assert metrics.rmse(a, ref) > 5 * metrics.rmse_masked(a, ref)


# ---------------------------------------------------------------------------------------------
# calibration on synthetic data (the null hypothesis holds)
# ---------------------------------------------------------------------------------------------

def _truth(h=32, w=32):
    """An expected image with structure: a gradient, a dark corner and a bright block."""
    y, x = np.mgrid[0:h, 0:w] / max(h, w)
    base = 0.05 + 0.5 * x + 0.2 * y
    img = np.stack([base, 0.7 * base, 0.4 * base], -1)
    img[:6, :6] = 0.01
    img[20:26, 4:12] *= 6.0
    return img


def _gaussian_estimate(mu, n, rng):
    """Mean and variance of the mean of n samples per pixel with σ² = μ (Poisson-like)."""
    samples = mu[None] + np.sqrt(mu)[None] * rng.standard_normal((n,) + mu.shape)
    return samples.mean(0), samples.var(0, ddof=1) / n


def _heavy_estimate(mu, n, lam, rng):
    """n samples per pixel, each 0 except with probability lam / n, then an exponential jump.

    The pixel sees about `lam` non-zero samples (as a BSDF-sampled path finds a small light);
    the channels share their paths (one jump scaled per channel), E[sample] = mu.
    """
    h, w, _ = mu.shape
    hit = rng.random((n, h, w)) < lam / n
    jump = rng.exponential(1.0, (n, h, w)) * hit
    samples = jump[..., None] * (mu * n / lam)[None]
    return samples.mean(0), samples.var(0, ddof=1) / n


def _reference_estimate(mu, rng, chunks=16, rel_sigma=0.02):
    """A reference as ours are built: the mean of `chunks` chunk means, var from their spread."""
    chunk = mu[None] * (1 + rel_sigma * np.sqrt(chunks) * rng.standard_normal((chunks,) + mu.shape))
    return chunk.mean(0), chunk.var(0, ddof=1) / chunks


def _rejections(make_a, make_b, alpha=ALPHA_RUN, **kwargs):
    counts = {"any": 0, "count": 0, "bias": 0}
    for seed in range(RUNS):
        rng = np.random.default_rng([7, seed])
        a, va = make_a(rng)
        b, vb = make_b(rng)
        r = metrics.image_z_test(a, va, b, vb, alpha=alpha, **kwargs)
        part = 1 - (1 - alpha) ** 0.5
        counts["any"] += not r.passed
        counts["count"] += r.count_p < part
        counts["bias"] += r.bias_p < part
    return counts


def assert_not_above(rejections: int, rate: float):
    p = binomtest(rejections, RUNS, rate, alternative="greater").pvalue
    assert p >= ALPHA_META, (f"{rejections}/{RUNS} rejections of a correct image at "
                             f"α = {rate:.3g} (binomial p = {p:.2g})")


def assert_near(rejections: int, rate: float):
    assert_not_above(rejections, rate)
    p = binomtest(rejections, RUNS, rate, alternative="less").pvalue
    assert p >= ALPHA_META, f"only {rejections}/{RUNS} rejections at α = {rate:.3g}: the test " \
                            f"has lost its calibration (binomial p = {p:.2g})"


@pytest.mark.parametrize("method", ["binomial", "bh"])
def test_calibrated_on_gaussian_pixels(method):
    mu = _truth()
    counts = _rejections(lambda rng: _gaussian_estimate(mu, 32, rng),
                         lambda rng: _gaussian_estimate(mu, 32, rng), method=method)
    part = 1 - (1 - ALPHA_RUN) ** 0.5
    assert_not_above(counts["any"], ALPHA_RUN)
    assert_not_above(counts["count"], part)
    # the image-sum part has no floor: it is calibrated, not merely conservative
    assert_near(counts["bias"], part)


def test_calibrated_against_a_chunked_reference():
    mu = _truth()
    counts = _rejections(lambda rng: _gaussian_estimate(mu, 16, rng),
                         lambda rng: _reference_estimate(mu, rng))
    assert_not_above(counts["any"], ALPHA_RUN)


def test_heavy_tails_are_held_by_the_variance_floor():
    """About 2 non-zero samples per pixel: without the floor almost every run is rejected."""
    mu = _truth()
    heavy = (lambda rng: _heavy_estimate(mu, 64, 2.0, rng))
    ref = (lambda rng: _reference_estimate(mu, rng))
    counts = _rejections(heavy, ref)
    assert_not_above(counts["any"], ALPHA_RUN)
    no_floor = _rejections(heavy, ref, window=1)
    assert no_floor["count"] > RUNS // 2, no_floor


def test_default_alpha_rejects_correct_images_rarely():
    mu = _truth()
    counts = _rejections(lambda rng: _heavy_estimate(mu, 64, 4.0, rng),
                         lambda rng: _gaussian_estimate(mu, 64, rng), alpha=0.01)
    assert_not_above(counts["any"], 0.01)


def test_fewer_failing_pixels_than_expected_is_no_evidence_of_a_bug():
    """The count part is one-sided: a conservative variance (a reference's floor, an estimate
    compared with the expected image itself) leaves fewer pixels beyond |z| > z_crit than
    n_tested·alpha_pixel, often none. That is a passing image, not a suspicious one."""
    rng = np.random.default_rng(11)
    mu = _truth(128, 128)
    a, va = _gaussian_estimate(mu, 32, rng)
    for b, vb, what in ((a, va, "the image against itself"),
                        (mu + 0.25 * (a - mu), 4 * va, "an image whose variance is 4x overestimated")):
        r = metrics.image_z_test(a, va, b, vb, alpha=0.01)
        assert r.n_expected > 10 and r.n_fail < r.n_expected, (what, r.n_fail, r.n_expected)
        assert r.passed and r.count_p > 0.5, f"{what}: {r.message}"


# ---------------------------------------------------------------------------------------------
# rules for special pixels
# ---------------------------------------------------------------------------------------------

def test_noise_free_pixels_compare_within_float32_rounding():
    rng = np.random.default_rng(3)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    # a block both renderers see without noise (the inside of a light, the sky)
    for img, var in ((a, va), (b, vb)):
        img[4:8, 4:8] = 18.387
        var[4:8, 4:8] = 0.0
    ok = metrics.image_z_test(a, va, b, vb)
    assert ok.passed and ok.n_exact == 16, ok.message
    b32 = b.astype(np.float32)
    b32[5, 5] = np.nextafter(np.float32(18.387), np.float32(100), dtype=np.float32)
    assert metrics.image_z_test(a, va, b32, vb).passed
    b[5, 5] = 18.387 * (1 + 1e-3)           # far beyond rounding, however small
    bad = metrics.image_z_test(a, va, b, vb)
    assert not bad.passed
    assert (bad.worst[0]["row"], bad.worst[0]["col"]) == (5, 5)


def test_the_float32_bound_holds_for_float32_sums_and_follows_the_number_of_terms():
    """float32_mean_rtol(n) bounds the error of a float32 weighted mean of n terms (sums
    accumulated one term at a time, as a film does), and the image test given the term count
    accepts such an error where the fixed 2⁻¹⁶ would not, while a 1e-3 difference still fails."""
    rng = np.random.default_rng(8)
    for n in (16, 256, 4096):
        for value in (0.14, 0.4, 18.387):
            w = rng.uniform(0.01, 1.0, n).astype(np.float32)
            v = np.float32(value)
            num = np.add.accumulate(w * v, dtype=np.float32)[-1]
            den = np.add.accumulate(w, dtype=np.float32)[-1]
            got = float(np.float32(num / den))
            assert abs(got / float(v) - 1) <= metrics.float32_mean_rtol(n)
    assert metrics.float32_mean_rtol(2**7) == pytest.approx(metrics.EXACT_RTOL, rel=1e-4)
    # a box-filtered pixel of 4096 samples of 0.14 summed in float32: 5.6e-5 off, beyond 2⁻¹⁶
    v = np.float32(0.14)
    mean32 = float(np.add.accumulate(np.full(4096, v, np.float32), dtype=np.float32)[-1] / 4096)
    assert 2.0**-16 < abs(mean32 / float(v) - 1) <= metrics.float32_mean_rtol(4096)
    rng = np.random.default_rng(9)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    a[4:12, 4:12], va[4:12, 4:12] = float(v), 0.0      # a closed form of the noise-free block
    b[4:12, 4:12], vb[4:12, 4:12] = mean32, 0.0        # the float32 film's value
    assert not metrics.image_z_test(a, va, b, vb).passed
    ok = metrics.image_z_test(a, va, b, vb, terms_b=4096)
    assert ok.passed and ok.n_exact == 64, ok.message
    b[7, 7] = float(v) * (1 + 1e-3)
    bad = metrics.image_z_test(a, va, b, vb, terms_b=4096)
    assert not bad.passed and bad.n_exact_fail == 1, bad.message


def test_quiet_pixels_within_a_wide_filters_reach_of_noise_are_not_noise_free():
    """Found on the gaussian-filter conformance example: a sky pixel 1-2 pixels above the
    horizon gets 1e-4 of its filter weight from the floor. Mitsuba splats every sample and sees
    it (0.39995, with a spread of its own below the noise-free rule); our 256 samples of that
    pixel, drawn from the filter, all missed it (0.4, variance 0). With the filter's radius the
    pixel is tested with the variance floors; a difference of 1e-3 farther from the noise than
    the filter reaches still fails as a noise-free pixel, and within reach a difference of many
    floor standard deviations still fails."""
    rng = np.random.default_rng(10)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    for img, var in ((a, va), (b, vb)):                 # the sky: rows 0-7 without noise
        img[:8], var[:8] = 0.4, 0.0
    b[7, 3:6] = 0.4 * (1 - 1.2e-4)                      # the tail of the filter, seen by Mitsuba
    vb[7, 3:6] = (1.2e-5 * 0.4) ** 2
    assert not metrics.image_z_test(a, va, b, vb).passed          # box filter: exact rule
    ok = metrics.image_z_test(a, va, b, vb, filter_radius=2.0)
    assert ok.passed and ok.n_exact == 16 * 6, ok.message        # rows 0-5 stay noise-free
    far = b.copy()
    far[5, 8] = 0.4 * (1 + 1e-3)                        # three rows above the noise
    assert metrics.image_z_test(a, va, far, vb, filter_radius=2.0).n_exact_fail == 1
    near = b.copy()
    floor = np.sqrt(metrics._variance_floor(va + vb, metrics.FLOOR_WINDOW)[7, 8, 0])
    near[7, 8] = 0.4 + 8 * floor
    assert not metrics.image_z_test(a, va, near, vb, filter_radius=2.0).passed
    assert metrics.filter_reach(0.5) == 0 and metrics.filter_reach(1.0) == 1
    assert metrics.filter_reach(2.0) == 2 and metrics.filter_reach(1.5) == 1


def test_nearly_noise_free_channels_compare_within_their_own_noise():
    """A channel whose relative spread (4e-6) is below the noise-free rule (2⁻¹⁶ = 1.5e-5) is
    compared within its own standard deviations, not within rounding alone (found on the
    material-preview reference: a mirror reflecting a smooth sky, whose two halves differed by
    more than rounding); a difference of 1e-3 still fails it."""
    rng = np.random.default_rng(5)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    sd = 4e-6 * 0.2345
    a[7, 7, 2], va[7, 7, 2] = 0.2345, sd**2
    # beyond float32 rounding (2⁻¹⁶ · 0.2345 = 3.6e-6) and within z_crit·√2·sd (4.8e-6)
    b[7, 7, 2], vb[7, 7, 2] = 0.2345 + 5e-6, sd**2
    assert metrics.image_z_test(a, va, b, vb).passed
    b[7, 7, 2] = 0.2345 * (1 + 1e-3)
    assert not metrics.image_z_test(a, va, b, vb).passed


def test_faint_but_noisy_pixels_are_not_noise_free():
    """A pixel of value ~1e-7 whose variance is ~1e-15 is noisy relative to itself: it must be
    z-tested, not compared as an exact pixel (found on Veach's plates: 5.1e-8 vs 2.1e-7)."""
    rng = np.random.default_rng(4)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    a[3, 3], va[3, 3] = 5.142914e-08, 2.6449565e-15
    b[3, 3], vb[3, 3] = 2.0672368e-07, 4.3377574e-15
    result = metrics.image_z_test(a, va, b, vb)
    assert result.passed, result.message


def test_a_quiet_side_is_tested_only_where_enough_of_its_window_is_noisy():
    rng = np.random.default_rng(4)
    mu = _truth(24, 24)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    lo, hi = 6, 18                          # a 12 x 12 block where every sample of a was equal
    va[lo:hi, lo:hi] = 0.0
    r = metrics.image_z_test(a, va, b, vb)
    # a pixel of the block is left out when fewer than 17 of the 49 pixels of its 7 x 7 window
    # are noisy, i.e. when at least 33 of them lie inside the block
    half = metrics.FLOOR_WINDOW // 2
    need = int(np.ceil(metrics.MIN_NOISY_FRACTION * metrics.FLOOR_WINDOW**2))
    expected = 0
    for i in range(lo, hi):
        for j in range(lo, hi):
            rows = min(i + half, hi - 1) - max(i - half, lo) + 1
            cols = min(j + half, hi - 1) - max(j - half, lo) + 1
            expected += metrics.FLOOR_WINDOW**2 - rows * cols < need
    assert r.n_untestable == expected > 0
    assert r.n_tested == 24 * 24 - expected
    assert r.passed, r.message


def test_against_a_closed_form_given_without_variance():
    rng = np.random.default_rng(6)
    mu = _truth()
    a, va = _gaussian_estimate(mu, 64, rng)
    ok = metrics.image_z_test(a, va, mu, None)
    assert ok.passed and ok.n_untestable == 0 and ok.n_tested == mu.shape[0] * mu.shape[1], \
        ok.message
    assert not metrics.image_z_test(a, va, mu * 1.05, None).passed


def test_non_finite_values_fail_and_bad_shapes_raise():
    a = np.ones((8, 8, 3))
    v = np.full((8, 8, 3), 0.01)
    a_nan = a.copy()
    a_nan[2, 3, 1] = np.nan
    r = metrics.image_z_test(a_nan, v, a, v)
    assert not r.passed and "NaN" in r.message
    with pytest.raises(ValueError):
        metrics.image_z_test(a, v, a[:4], v[:4])
    with pytest.raises(ValueError):
        metrics.image_z_test(a, -v, a, v)


def test_result_carries_the_z_map_and_the_worst_pixels():
    rng = np.random.default_rng(5)
    mu = _truth(16, 16)
    a, va = _gaussian_estimate(mu, 64, rng)
    b, vb = _gaussian_estimate(mu, 64, rng)
    a[3, 7] += 1.0
    r = metrics.image_z_test(a, va, b, vb)
    assert r.z.shape == a.shape and r.z_pixel.shape == a.shape[:2]
    assert r.worst[0]["row"] == 3 and r.worst[0]["col"] == 7 and r.worst[0]["z"] > 0
    assert r.n_expected == pytest.approx(r.alpha_pixel * r.n_tested) and r.n_tested == 256
    assert "image z-test" in r.message and "\n" not in r.message


# ---------------------------------------------------------------------------------------------
# real renders: a correct render passes, broken ones fail
# ---------------------------------------------------------------------------------------------

# the 2 % darkening moves the image sums by about 7 standard deviations at 2048 spp per image
# (z grows as the square root of the samples), far beyond the test's critical z of about 3
RES, DEPTH, SPP, SHORT_SPP = 64, 4, 2048, 512
RENDER_ALPHA = sidak(0.01, 3)


@pytest.fixture(scope="module")
def cornell():
    return renderer.load_builtin("cornell-box", res=RES, max_depth=DEPTH)


@pytest.fixture(scope="module")
def other_seed(cornell):
    """The comparison image: the same scene and integrator with another seed."""
    return renderer.render(cornell, spp=SPP, seed=101, integrator="path_bsdf")


@pytest.fixture(scope="module")
def correct(cornell):
    return renderer.render(cornell, spp=SPP, seed=202, integrator="path_bsdf")


def test_correct_render_passes_at_high_spp(correct, other_seed):
    r = metrics.image_z_test(correct.image, correct.variance, other_seed.image, other_seed.variance,
                             alpha=RENDER_ALPHA)
    assert r.passed, r.message


@pytest.mark.parametrize("spp", [64, 128])
def test_correct_render_passes_at_low_spp(cornell, other_seed, spp):
    low = renderer.render(cornell, spp=spp, seed=303 + spp, integrator="path_bsdf")
    r = metrics.image_z_test(low.image, low.variance, other_seed.image, other_seed.variance,
                             alpha=RENDER_ALPHA)
    assert r.passed, r.message


def test_fails_when_two_percent_too_dark(correct, other_seed):
    dark = correct.image * 0.98
    r = metrics.image_z_test(dark, correct.variance * 0.98**2, other_seed.image,
                             other_seed.variance, alpha=RENDER_ALPHA)
    assert not r.passed, r.message
    assert (r.bias_z < 0).all()


@pytest.mark.parametrize("method", ["binomial", "bh"])
def test_fails_when_blurred_by_a_gaussian_filter(correct, other_seed, method):
    blurred = ndimage.gaussian_filter(correct.image, sigma=(0.5, 0.5, 0))
    r = metrics.image_z_test(blurred, correct.variance, other_seed.image, other_seed.variance,
                             alpha=RENDER_ALPHA, method=method)
    assert not r.passed, r.message
    assert r.n_fail > 3 * r.n_expected


def test_fails_when_missing_one_bounce(cornell, other_seed):
    short = renderer.render(cornell, spp=SHORT_SPP, seed=404, integrator="path_bsdf",
                            max_depth=DEPTH - 1)
    r = metrics.image_z_test(short.image, short.variance, other_seed.image, other_seed.variance,
                             alpha=RENDER_ALPHA)
    assert not r.passed, r.message
    assert (r.bias_z < 0).all()

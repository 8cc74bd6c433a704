"""How far apart are two images? Error metrics, and the statistical image test.

The metrics say *how much* two renders differ:

- `rmse`: root mean squared error over all pixels and channels (the same units as radiance);
- `relmse`: the mean of (a − b)² / (b² + ε), with ε = `RELMSE_EPSILON` = 0.01, so that dark
  pixels do not dominate and black pixels do not divide by zero (b is the reference);
- `ssim`: structural similarity of the two images tone-mapped to sRGB in [0, 1];
- `rmse_masked`: the RMSE without the pixels next to the reference's brightest edges (the rim of
  a light source), where a fraction of a pixel's area decides most of its value and the error of
  any low-sample render is largest; `edge_mask` states the rule.

None of them says whether a difference is *noise*. For that `image_z_test` uses the variance of
each pixel mean (both renders carry it) and asks how likely the observed differences are if both
images estimate the same expected image. See its docstring for the rules.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..imageio import linear_to_srgb
from ..lazy import lazy_module
from .stats import sidak

ndimage = lazy_module("scipy.ndimage")
_sps = lazy_module("scipy.stats")

__all__ = ["RELMSE_EPSILON", "EDGE_RATIO", "FLOAT32_UNIT_ROUNDOFF", "EXACT_RTOL", "EXACT_ATOL", "FLOOR_WINDOW",
           "MIN_NOISY_FRACTION", "float32_mean_rtol", "float32_terms", "filter_reach", "rmse", "mse", "relmse", "ssim", "edge_mask", "rmse_masked",
           "luminance", "ImageTestResult", "image_z_test"]

#: ε in relMSE = mean((a − b)² / (b² + ε))
RELMSE_EPSILON = 1e-2
#: a pixel is an edge pixel when the reference's luminance varies by more than this many times
#: the image's mean luminance inside its 3 × 3 neighbourhood (see `edge_mask`)
EDGE_RATIO = 8.0
#: the unit roundoff of float32, u = 2^-24: a float32 operation's result is exact · (1 + δ), |δ| ≤ u
FLOAT32_UNIT_ROUNDOFF = 2.0**-24
#: the smallest relative tolerance for pixels without noise on either side: two float32 renderers
#: evaluating the same value per sample (a texture lookup, a colour conversion) and accumulating
#: it over a few samples differ by a few hundred ulps at most; this is also the tolerance when
#: no term counts are given: `float32_mean_rtol` for 2^7 terms is 2 · 2^7 · 2^-24 to first order
EXACT_RTOL = 2.0**-16
#: absolute tolerance for noise-free pixels, for values near zero
EXACT_ATOL = 1e-7
#: side of the square neighbourhood whose mean variance is each pixel's variance floor
FLOOR_WINDOW = 7
#: a pixel without noise of its own is tested only if at least this fraction of its window has
#: noise on that side (17 of 49 pixels): a floor from fewer rests on a handful of samples
MIN_NOISY_FRACTION = 1 / 3


def float32_mean_rtol(n_terms) -> float:
    """The relative error bound of a pixel computed in float32 as Σ w_i·L_i / Σ w_i over n
    terms with positive weights (n = 1 with unit weights: a plain mean).

    Recursive summation of n terms in float32 returns Σ x_i (1 + θ_i) with |θ_i| ≤ γ_{n−1},
    γ_k = k·u / (1 − k·u), u = 2^-24 (Higham, Accuracy and Stability of Numerical Algorithms,
    §4.2); with every x_i ≥ 0 the error of the sum is at most γ_{n−1} times the sum itself.
    Each term w_i·L_i of the numerator meets at most n roundings (its product and n − 1
    additions), the weights' sum n − 1, the division one: 2n factors (1 + δ)^±1 with |δ| ≤ u,
    whose product is 1 + θ with |θ| ≤ γ_{2n} (Higham's Lemma 3.1). So the computed pixel is the
    exact weighted mean times (1 + θ), |θ| ≤ γ_{2n}, whatever the weights. The mean of K such
    chunk images in float64 keeps the bound (a mean of values within it is within it).
    γ_{2n} for n = 2^7 is EXACT_RTOL (to 1 part in 2^16). It is a worst case: round-to-nearest
    errors partly cancel, and the sky pixels of Mitsuba's 16-spp chunks with a gaussian filter
    (n ≤ 400) were measured within 1.3e-6 of the exact value where the bound allows 4.8e-5.
    """
    k = 2.0 * float(n_terms) * FLOAT32_UNIT_ROUNDOFF
    if not 0 <= k < 1:
        raise ValueError(f"float32_mean_rtol needs 0 ≤ n_terms < 2^23, got {n_terms}")
    return k / (1.0 - k)


def float32_terms(spp_per_render: int, filter_radius: float) -> int:
    """A bound on the terms a splatting film (Mitsuba's) adds into one pixel in one render: the
    samples of every pixel whose area meets the filter's support, a square of side 2·radius
    around the pixel centre, i.e. at most (2·radius + 1)² pixels' spp (the box filter's
    radius ½ counts 4 pixels, a generous bound; the gaussian's radius 2 counts 25)."""
    return int(np.ceil((2.0 * float(filter_radius) + 1.0) ** 2)) * int(spp_per_render)


def filter_reach(filter_radius: float) -> int:
    """How many pixels away a pixel's samples can land: ⌈radius − ½⌉ (0 for the box filter,
    1 for the tent, 2 for the gaussian of σ = ½)."""
    return max(0, int(np.ceil(float(filter_radius) - 0.5 - 1e-9)))


def _pair(a, b) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    if a.shape != b.shape:
        raise ValueError(f"images differ in shape: {a.shape} and {b.shape}")
    if a.ndim not in (2, 3):
        raise ValueError(f"expected (H, W) or (H, W, C) images, got shape {a.shape}")
    return a, b


def mse(a, b) -> float:
    """Mean squared error over all pixels and channels."""
    a, b = _pair(a, b)
    return float(np.mean((a - b) ** 2))


def rmse(a, b) -> float:
    """Root mean squared error over all pixels and channels."""
    return float(np.sqrt(mse(a, b)))


def relmse(a, b, epsilon: float = RELMSE_EPSILON) -> float:
    """Relative MSE of `a` against the reference `b`: mean((a − b)² / (b² + ε)), ε = 0.01."""
    a, b = _pair(a, b)
    return float(np.mean((a - b) ** 2 / (b * b + epsilon)))


def ssim(a, b) -> float:
    """SSIM of the two images after sRGB tone mapping (clipped to [0, 1], data_range = 1).

    Uses `skimage.metrics.structural_similarity` with its default 7 × 7 window (smaller on
    images under 7 pixels wide) and channel_axis = -1.
    """
    from skimage.metrics import structural_similarity

    a, b = _pair(a, b)
    x, y = linear_to_srgb(a), linear_to_srgb(b)
    win = min(7, min(a.shape[:2]))
    if win % 2 == 0:
        win -= 1
    if win < 3:
        raise ValueError(f"SSIM needs images at least 3 pixels wide, got {a.shape[:2]}")
    return float(structural_similarity(x, y, data_range=1.0, win_size=win,
                                       channel_axis=-1 if a.ndim == 3 else None))


def luminance(image) -> np.ndarray:
    """Rec. 709 luminance of a linear RGB image (H, W, 3), or the image itself if it is (H, W)."""
    image = np.asarray(image, np.float64)
    if image.ndim == 2:
        return image
    return image[..., :3] @ np.array([0.2126, 0.7152, 0.0722])


def edge_mask(reference, ratio: float = EDGE_RATIO) -> np.ndarray:
    """The reference's brightest edges: (H, W) bool, True for pixels to leave out.

    Rule: a pixel is masked when, inside its 3 × 3 neighbourhood, the reference's luminance
    ranges (max − min) over more than `ratio` × the mean luminance of the whole reference.
    This marks every pixel within one pixel of a jump that is large compared with the image's
    overall brightness — in practice the rim of a visible emitter — and depends on the
    reference alone, so it is the same whichever image is tested against it. It does not change
    when the image is scaled (the threshold scales with it).
    """
    y = luminance(reference)
    spread = ndimage.maximum_filter(y, size=3, mode="nearest") - \
        ndimage.minimum_filter(y, size=3, mode="nearest")
    scale = float(np.mean(y))
    if scale <= 0:
        return np.zeros(y.shape, bool)
    return spread > ratio * scale


def rmse_masked(a, b, mask=None, ratio: float = EDGE_RATIO) -> float:
    """RMSE of `a` against the reference `b` leaving out `mask` (default `edge_mask(b)`)."""
    a, b = _pair(a, b)
    mask = edge_mask(b, ratio) if mask is None else np.asarray(mask, bool)
    if mask.shape != a.shape[:2]:
        raise ValueError(f"mask has shape {mask.shape}, images {a.shape[:2]}")
    keep = ~mask
    if not keep.any():
        return float("nan")
    return float(np.sqrt(np.mean((a[keep] - b[keep]) ** 2)))


# ---------------------------------------------------------------------------------------------
# the statistical image test
# ---------------------------------------------------------------------------------------------

@dataclass
class ImageTestResult:
    """The outcome of `image_z_test`.

    passed: the verdict at the family significance `alpha`; p_value: the combined p-value
    (Šidák over the two statistical parts; 0 when noise-free pixels disagree); message: one
    line with the numbers.
    Count part: n_fail of the n_tested pixels had a channel beyond |z| > z_crit; n_expected =
    n_tested · alpha_pixel is what a correct render produces on average (or fewer: the variance
    floors make each pixel's test conservative); count_p is the binomial p-value (or, with
    method "bh", Simes' p-value) and n_discoveries the pixels Benjamini–Hochberg flags.
    Bias part: bias_z (C,) the z of the image sum per channel, bias_p its p-value.
    n_exact: pixels without noise on either side; n_exact_fail: those that differ beyond float
    rounding. n_untestable: pixels left out of the count (one side without any noise in the
    whole window). z: (H, W, C) per-channel z map; z_pixel: (H, W) the z of each pixel's worst
    channel (signed: positive where the first image is brighter); worst: the largest |z| as
    dicts (row, col, channel, z, a, b, sigma).
    """

    passed: bool
    p_value: float
    alpha: float
    message: str
    n_pixels: int
    n_tested: int
    n_fail: int
    n_expected: float
    alpha_pixel: float
    z_crit: float
    count_p: float
    bias_z: np.ndarray
    bias_p: float
    z: np.ndarray
    z_pixel: np.ndarray
    n_exact: int = 0
    n_exact_fail: int = 0
    n_untestable: int = 0
    method: str = "binomial"
    n_discoveries: int = 0
    worst: list = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.passed)

    def __str__(self) -> str:
        return self.message


def _as_hwc(x, name: str) -> np.ndarray:
    x = np.asarray(x, np.float64)
    if x.ndim == 2:
        x = x[..., None]
    if x.ndim != 3:
        raise ValueError(f"{name} must be an (H, W) or (H, W, C) array, got shape {x.shape}")
    return x


def _variance_floor(var: np.ndarray, window: int) -> np.ndarray:
    """The mean of each pixel's window × window neighbourhood (itself included), per channel."""
    return ndimage.uniform_filter(var, size=(window, window, 1), mode="nearest")


def _sidak_p(p: np.ndarray | float, m: int):
    """P(the smallest of m independent p-values ≤ p) = 1 − (1 − p)^m."""
    p = np.minimum(np.asarray(p, np.float64), 1.0)
    return np.where(p >= 1.0, 1.0, -np.expm1(m * np.log1p(-np.minimum(p, 1 - 1e-16))))


def _simes(p: np.ndarray, alpha: float) -> tuple[float, int]:
    """Simes' global p-value and the number of Benjamini–Hochberg discoveries at FDR alpha."""
    n = p.size
    if n == 0:
        return 1.0, 0
    order = np.sort(p)
    ranks = np.arange(1, n + 1)
    p_global = float(min(1.0, np.min(order * n / ranks)))
    below = np.flatnonzero(order <= alpha * ranks / n)
    return p_global, int(below[-1] + 1) if below.size else 0


def image_z_test(a, var_a, b, var_b, alpha: float = 0.01, alpha_pixel: float = 0.001,
                 method: str = "binomial", window: int = FLOOR_WINDOW,
                 n_worst: int = 5, sum_var_b=None, sum_var_a=None, terms_a=None,
                 terms_b=None, filter_radius: float = 0.5) -> ImageTestResult:
    """Do images `a` and `b` (each the mean of independent samples) have the same expectation?

    a, b: (H, W, C) pixel means; var_a, var_b: the variance of each pixel mean (s² / N), or
    None for an image without noise (a closed form), which is then taken at its word: no floor,
    and its pixels are never "quiet by bad luck".
    alpha: the significance of the whole test (the family); alpha_pixel: of each pixel.

    Per pixel and channel, z = (a − b) / sqrt(v_a + v_b + r²), with
    - v = max(own variance, the mean variance of the window × window neighbourhood) on each
      side (window = 7). A pixel that few samples reached (the rim of a light at low spp, a
      dark pixel whose paths all missed the light) has a variance estimate that is small
      exactly when its mean is too small: on its own it would turn ordinary noise into huge
      |z|. Its neighbours see much the same light, and the mean of their variances is an honest
      floor; where the own estimate is larger it is kept (a lucky pixel with many hits is not
      made to look significant either). The floor makes each pixel's test conservative: under
      a correct render a pixel fails at most about alpha_pixel of the time, usually less. The
      floor needs about one non-zero sample per pixel on average; below that (e.g. 16 spp of a
      BSDF-sampled path tracer in the Cornell box) correct renders are rejected.
    - r = max(EXACT_RTOL · max(|a|, |b|), ρ_a·|a| + ρ_b·|b|) + EXACT_ATOL: float rounding,
      where ρ = float32_mean_rtol(terms) is the error bound of a float32 weighted mean of
      `terms_a` / `terms_b` terms (the most float32 terms one render of that side adds into a
      pixel, see `float32_terms`; None: 0, a side that sums in float64). A side is noise-free
      at a pixel when its variance is at most (max(EXACT_RTOL, ρ) · value)².
    Special pixels:
    - noise-free on both sides (a pixel that sees only the sky, or only the inside of a light,
      in both images): no statistics, the values must agree within r (plus z_crit times the
      square root of their own variances, for a channel whose tiny noise is below the
      noise-free rule), and any that do not fail the test outright. Except, with a
      reconstruction filter wider than a pixel (`filter_radius` > ½, in pixels), within
      filter_reach(filter_radius) pixels of a pixel with noise on either side: there a pixel's
      samples land on its noisy neighbours with a small density (the gaussian of σ = ½ puts
      2.4e-3 of them more than 1.4 pixels below the centre), a few hundred samples often miss
      them all, and
      "every sample was equal" is luck, not a noise-free pixel (Mitsuba splats every sample
      into its neighbours and sees the same tail with noise of its own). Such pixels are
      tested as quiet-by-luck pixels below, with the variance floors;
    - noise-free on one side, in its whole window, while the other side is noisy: there is no
      variance to test that side with; such pixels are left out of the count (n_untestable) but
      stay in the image sums.

    Two statistical parts, each at Šidák(alpha, 2), make the verdict:
    - count: a pixel fails when its worst channel has |z| > z_crit (the two-sided quantile at
      Šidák(alpha_pixel, C), so that a pixel, not a channel, is one trial: the channels share
      their paths and are not independent). Under a correct render the number of failing
      pixels is at most Binomial(n_tested, alpha_pixel); `method="binomial"` tests the count
      with a one-sided binomial test, `method="bh"` applies Benjamini–Hochberg to the pixel
      p-values (Simes' p-value; the part fails when BH flags any pixel). This part finds local
      errors: blurred or shifted edges, a wrong shadow.
    - bias: for each channel, the z of the image sums, Σ(a − b) / sqrt(Σ(var_a + var_b + r²))
      over the pixels with noise on at least one side, with the own variances: their sum over
      thousands of pixels is a precise estimate of the variance of the sum, and the sum itself
      is close to normal. When b's pixels are correlated (a reference whose filter splats each
      sample into several pixels) the sum of its pixel variances is not the variance of its
      image sum: give `sum_var_b` (C,), measured from independent renders of b, and it is used
      for b's part instead (`sum_var_a` likewise for a: a particle tracer's image, whose
      film measures it from its light paths, `Film.image_sum_variance`). A render that is 2 % too dark
      moves each pixel's z by only a few hundredths — invisible to the count — but moves the
      sum by many standard deviations. The channels are combined with Šidák.
    Non-finite values fail the test.
    """
    a, b = _as_hwc(a, "a"), _as_hwc(b, "b")
    exact_a, exact_b = var_a is None, var_b is None
    var_a = np.zeros(a.shape) if exact_a else _as_hwc(var_a, "var_a")
    var_b = np.zeros(b.shape) if exact_b else _as_hwc(var_b, "var_b")
    for name, x in (("b", b), ("var_a", var_a), ("var_b", var_b)):
        if x.shape != a.shape:
            raise ValueError(f"{name} has shape {x.shape}, expected {a.shape} like a")
    if method not in ("binomial", "bh"):
        raise ValueError(f"method must be 'binomial' or 'bh', got {method!r}")
    if not 0 < alpha < 1 or not 0 < alpha_pixel < 1:
        raise ValueError(f"alpha and alpha_pixel must lie in (0, 1), got {alpha}, {alpha_pixel}")
    if int(window) != window or window < 1 or window % 2 == 0:
        raise ValueError(f"window must be a positive odd integer, got {window}")
    h, w, c = a.shape
    n_pixels = h * w
    part_alpha = sidak(alpha, 2)
    z_crit = float(_sps.norm.isf(sidak(alpha_pixel, c) / 2))

    finite = np.isfinite(a) & np.isfinite(b) & np.isfinite(var_a) & np.isfinite(var_b)
    if not finite.all():
        bad = int((~finite.all(-1)).sum())
        return ImageTestResult(
            False, 0.0, alpha, f"image z-test FAILED: {bad} pixels are NaN or infinite in an "
            "image or its variance", n_pixels, 0, bad, 0.0, alpha_pixel, z_crit, 0.0,
            np.full(c, np.nan), 0.0, np.zeros(a.shape, np.float32), np.zeros((h, w), np.float32),
            method=method)
    if (var_a < 0).any() or (var_b < 0).any():
        raise ValueError("variances must not be negative")

    # --- per-pixel z with the variance floors ---
    acc_a = 0.0 if terms_a is None else float32_mean_rtol(terms_a)
    acc_b = 0.0 if terms_b is None else float32_mean_rtol(terms_b)
    rounding = np.maximum(EXACT_RTOL * np.maximum(np.abs(a), np.abs(b)),
                          acc_a * np.abs(a) + acc_b * np.abs(b)) + EXACT_ATOL
    # noise-free: a spread within the rounding of its own value (the absolute part of `rounding`
    # is for comparing values near 0, not for calling a faint but noisy pixel noise-free)
    quiet_a = var_a <= (max(EXACT_RTOL, acc_a) * np.abs(a)) ** 2
    quiet_b = var_b <= (max(EXACT_RTOL, acc_b) * np.abs(b)) ** 2
    exact = quiet_a & quiet_b
    reach = filter_reach(filter_radius)
    if reach:
        # quiet within the filter's reach of noise: quiet by luck, not noise-free
        near_noise = ndimage.maximum_filter(~exact, size=(2 * reach + 1, 2 * reach + 1, 1),
                                            mode="nearest")
        exact &= ~near_noise
    floor_a = _variance_floor(var_a, window)
    floor_b = _variance_floor(var_b, window)
    enough = int(np.ceil(MIN_NOISY_FRACTION * window * window))
    noisy_a = _variance_floor((~quiet_a).astype(np.float64), window) * window * window
    noisy_b = _variance_floor((~quiet_b).astype(np.float64), window) * window * window
    untestable = (((quiet_a & (noisy_a < enough - 0.5)) & (not exact_a)) |
                  ((quiet_b & (noisy_b < enough - 0.5)) & (not exact_b))) & ~exact
    total = np.where(exact, 0.0, np.maximum(var_a, floor_a) + np.maximum(var_b, floor_b)) \
        + rounding**2
    z = np.where(untestable, 0.0, (a - b) / np.sqrt(total))

    exact_pixel = exact.all(-1)
    # a channel can be "noise-free" by the rule above yet carry a little true noise (a mirror
    # reflecting a smooth sky: relative spread 4e-6 < 2⁻¹⁶); its own variances widen the
    # tolerance by z_crit standard deviations, which changes nothing where they are 0
    exact_fail = (exact & (np.abs(a - b) > rounding + z_crit * np.sqrt(var_a + var_b))).any(-1)
    n_exact_fail = int(exact_fail.sum())
    worst_channel = np.argmax(np.abs(z), axis=-1)
    z_pixel = np.take_along_axis(z, worst_channel[..., None], -1)[..., 0]
    tested = ~untestable.any(-1) & ~exact_pixel
    n_tested = int(tested.sum())
    n_fail = int(((np.abs(z_pixel) > z_crit) & tested).sum())
    n_expected = n_tested * alpha_pixel

    # --- count part ---
    n_disc = 0
    if n_tested == 0:
        count_p = 1.0
    elif method == "binomial":
        count_p = float(_sps.binomtest(n_fail, n_tested, alpha_pixel, alternative="greater").pvalue)
    else:
        p_pixel = _sidak_p(2 * _sps.norm.sf(np.abs(z_pixel[tested])), c)
        count_p, n_disc = _simes(p_pixel, part_alpha)

    # --- bias part ---
    # noise-free pixels are judged above, one by one; their rounding errors need not cancel
    noisy = ~exact
    diff_sum = np.where(noisy, a - b, 0.0).sum(axis=(0, 1))
    var_b_sum = np.where(noisy, var_b, 0.0).sum(axis=(0, 1)) if sum_var_b is None else \
        np.broadcast_to(np.asarray(sum_var_b, np.float64), (c,))
    var_a_sum = np.where(noisy, var_a, 0.0).sum(axis=(0, 1)) if sum_var_a is None else \
        np.broadcast_to(np.asarray(sum_var_a, np.float64), (c,))
    var_sum = np.where(noisy, rounding**2, 0.0).sum(axis=(0, 1)) + var_a_sum + var_b_sum
    bias_z = np.where(var_sum > 0, diff_sum / np.sqrt(np.maximum(var_sum, 1e-300)), 0.0)
    bias_p = float(_sidak_p(float((2 * _sps.norm.sf(np.abs(bias_z))).min()), c))

    p_value = 0.0 if n_exact_fail else float(_sidak_p(min(count_p, bias_p), 2))
    passed = p_value >= alpha

    worst = []
    for flat in np.argsort(-np.abs(z_pixel), axis=None)[:n_worst]:
        row, col = divmod(int(flat), w)
        ch = int(worst_channel[row, col])
        worst.append({"row": row, "col": col, "channel": "RGB"[ch] if c == 3 else ch,
                      "z": float(z[row, col, ch]), "a": float(a[row, col, ch]),
                      "b": float(b[row, col, ch]), "sigma": float(np.sqrt(total[row, col, ch]))})

    verdict = "passed" if passed else "FAILED"
    cmp = "≥" if passed else "<"
    if method == "binomial":
        count_text = (f"{n_fail} of {n_tested} pixels beyond |z| > {z_crit:.2f} (expected ≤ "
                      f"{n_expected:.2g}, binomial p = {count_p:.2g})")
    else:
        count_text = (f"{n_disc} Benjamini–Hochberg discoveries among {n_tested} pixels (Simes "
                      f"p = {count_p:.2g}; {n_fail} beyond |z| > {z_crit:.2f})")
    extra = ""
    if n_exact_fail:
        extra += f"; {n_exact_fail} of {int(exact_pixel.sum())} noise-free pixels differ"
    if n_pixels - n_tested - int(exact_pixel.sum()) > 0:
        extra += f"; {n_pixels - n_tested - int(exact_pixel.sum())} pixels untestable"
    where = ""
    if worst:
        w0 = worst[0]
        where = (f"; worst pixel (row {w0['row']}, col {w0['col']}) {w0['channel']}: "
                 f"{w0['a']:.4g} vs {w0['b']:.4g}, z = {w0['z']:+.1f}")
    bias_text = "/".join(f"{v:+.1f}" for v in bias_z)
    message = (f"image z-test {verdict} (p = {p_value:.3g} {cmp} α = {alpha:g}): {count_text}; "
               f"image-sum z = {bias_text} (p = {bias_p:.2g}){extra}{where}")
    return ImageTestResult(passed, p_value, alpha, message, n_pixels, n_tested, n_fail,
                           n_expected, alpha_pixel, z_crit, count_p, bias_z, bias_p,
                           z.astype(np.float32), z_pixel.astype(np.float32),
                           int(exact_pixel.sum()), n_exact_fail,
                           int(untestable.any(-1).sum()), method, n_disc, worst)

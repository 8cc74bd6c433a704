"""Chapter 3: padded samplers keep the dimensions of a pixel's samples apart.

A padded sampler (Kollig and Keller 2002) stratifies each draw on its own and shuffles the order
in which a pixel's samples visit the points, with a different shuffle per dimension. Without the
shuffle, sample k would take point k in every dimension and the dimensions would be strongly
correlated inside the pixel — even though each dimension on its own, and each sample pooled over
pixels, still looks perfectly uniform (a digital shift per dimension hides the shared order from
any test of the marginals).

The statistic: for one pixel's n samples, Pearson's r between dimension a and dimension b. If the
pairing of the two dimensions' points were a uniformly random permutation, E[r²] = 1/(n − 1)
exactly (for any fixed sets of values), so (n − 1)·r² averages 1. Hash-based shuffles (Kensler's
permutation, as Mitsuba uses) are not uniformly random permutations, and measured on 20 000
pixels the averages are above 1: 1.05 for `stratified` at 16 samples, 1.30 for our `ldsampler` at
16 (1.08 at 64), 1.5 for `sobol` (its nested index scramble keeps every power-of-two prefix a net
in every dimension, which correlates them on purpose); Mitsuba's own ldsampler gives 1.53 at 16
and 3.5 at 64. An unshuffled ldsampler gives 9 at 16 samples and 38 at 64.
So the test is one-sided against a bound: the dependence must be significantly below twice that
of a random pairing, (n − 1)·E[r²] < 2 (a one-sided z-test on the per-pixel values, α = 0.01,
Šidák over the tests of this file). `orthogonal` is left out: its orthogonal array stratifies
every pair of dimensions jointly, so its pairs are dependent by construction (tested by
test_samplers' pairwise stratification test instead).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import norm

from renderer.samplers import make_sampler
from renderer.verify import sidak

pytestmark = pytest.mark.chapter(3)

#: the padded samplers and sample counts that need no rounding
PADDED = [("independent", 16), ("stratified", 16), ("multijitter", 20), ("ldsampler", 16),
          ("ldsampler", 64), ("sobol", 16)]
#: pairs of coordinates of the draws "2D, 1D, 2D": (draw 0 x, draw 2 x), (draw 0 y, draw 2 y),
#: (the 1D draw, draw 0 x), (the 1D draw, draw 2 y)
PAIRS = [(0, 3), (1, 4), (2, 0), (2, 4)]
BOUND = 2.0
ALPHA = sidak(0.01, len(PADDED) * len(PAIRS))
PIXELS = 4000


def coordinates(name, n, pixels, seed=11):
    """The five coordinates of the draws 2D, 1D, 2D, each (n, pixels): sample k of pixel p at [k, p]."""
    s = make_sampler(name, n, randomizations=1)
    st = s.stream(np.arange(pixels * s.sample_count), pixels, seed, np.random.default_rng(seed))
    first, middle, last = st.next_2d(), st.next_1d(), st.next_2d()
    return [c.reshape(s.sample_count, pixels) for c in (first[0], first[1], middle, last[0], last[1])]


def correlation_per_pixel(a, b):
    """Pearson's r over the samples of each pixel: (pixels,)."""
    a = a - a.mean(0)
    b = b - b.mean(0)
    return (a * b).sum(0) / np.sqrt((a * a).sum(0) * (b * b).sum(0))


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name,n", PADDED, ids=[f"{a}-{b}" for a, b in PADDED])
def test_dimensions_of_a_pixels_samples_are_shuffled_apart(name, n):
    coords = [c.astype(np.float64) for c in coordinates(name, n, PIXELS)]
    for a, b in PAIRS:
        v = (n - 1) * correlation_per_pixel(coords[a], coords[b]) ** 2
        mean, se = v.mean(), v.std(ddof=1) / np.sqrt(v.size)
        upper = mean + norm.isf(ALPHA) * se
        assert upper < BOUND, (
            f"{name} ({n} spp): coordinates {a} and {b} of one pixel's samples are correlated: "
            f"(n − 1)·E[r²] = {mean:.2f} ± {se:.2f} (a random pairing of the points gives 1; "
            f"upper bound at α = {ALPHA:.1e}: {upper:.2f}, must be < {BOUND}) — are the point "
            f"orders shuffled per dimension?")

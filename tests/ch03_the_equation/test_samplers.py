"""Chapter 3: the samplers — uniform marginals, exact stratification, stable sequences.

For every sampler:
- each point is uniform on [0, 1)^k: one point per pixel over many pixels (independent
  randomisations) binned in a χ² test, for a 1D draw, a 2D draw and a pair of draws (dimensions
  must not be correlated with each other);
- the points of one pixel are not correlated across dimensions: all points of all pixels,
  (x of draw 0, x of draw 1) binned in a χ² test (a sampler that reused one permutation for every
  dimension puts them on a line);
- the stratification each promises holds exactly (one point per stratum, per cell, per dyadic box);
- lanes and chunks do not change a sample's numbers (the wavefront compacts lanes);
- `independent` draws exactly what the chunk's Generator gives, in order;
- sample counts are rounded as Mitsuba 3 rounds them, with a warning.
α = 0.01, Šidák-corrected over the χ² tests of this file.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from renderer.samplers import SAMPLERS, make_sampler
from renderer.verify import chi2_from_counts, sidak

pytestmark = pytest.mark.chapter(3)

#: sample counts that need no rounding for each sampler
COUNTS = {"independent": 16, "stratified": 16, "multijitter": 20, "orthogonal": 25,
          "ldsampler": 16, "sobol": 16}
NAMES = sorted(SAMPLERS)
CHI2_TESTS = 4 * len(NAMES)
ALPHA = 0.01
PIXELS = 20_000
BINS = 16


def stream_of(sampler, pixels, spp=None, seed=7):
    """A stream over every sample of `pixels` pixels (sample i in pixel i mod pixels)."""
    spp = spp or sampler.sample_count
    rng = np.random.default_rng(seed)
    return sampler.stream(np.arange(pixels * spp), pixels, seed, rng)


def draws(sampler, pixels, pattern):
    """Run the stream through a pattern of draws ('1' or '2'); returns the list of arrays."""
    st = stream_of(sampler, pixels)
    return [st.next_1d() if kind == "1" else st.next_2d() for kind in pattern]


def per_pixel(x, spp):
    """(…, P·spp) values in sample-index order → (…, spp, P): sample k of pixel p at [k, p]."""
    return x.reshape(x.shape[:-1] + (spp, -1))


def chi2_uniform(points, bins, what):
    counts, _ = np.histogramdd(points.T, bins=bins, range=[(0, 1)] * points.shape[0])
    expected = np.full(counts.shape, points.shape[1] / counts.size)
    r = chi2_from_counts(counts, expected, alpha=ALPHA, m=CHI2_TESTS)
    assert r.passed, f"{what}: {r}"


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", NAMES)
def test_each_point_is_uniform(name):
    s = make_sampler(name, COUNTS[name])
    spp = s.sample_count
    a1, a2, b1 = draws(s, PIXELS, "121")
    # one point per pixel (sample 3 of each), over independent pixels: i.i.d. uniform
    k = 3
    chi2_uniform(per_pixel(a1, spp)[k][None], BINS * BINS, f"{name}: a 1D draw")
    chi2_uniform(per_pixel(a2, spp)[:, k], BINS, f"{name}: a 2D draw")
    chi2_uniform(np.stack([per_pixel(a1, spp)[k], per_pixel(b1, spp)[k]]), BINS,
                 f"{name}: two 1D draws of one sample")


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", NAMES)
def test_dimensions_are_not_correlated(name):
    s = make_sampler(name, COUNTS[name])
    a, b = draws(s, 4000, "22")
    chi2_uniform(np.stack([a[0], b[0]]), BINS, f"{name}: x of draw 0 against x of draw 1")


def strata_counts(x, n):
    """How many of each pixel's points fall in each of n equal intervals: (P, n)."""
    idx = np.minimum((x * n).astype(np.int64), n - 1)      # (spp, P)
    P = x.shape[1]
    flat = idx + n * np.arange(P)[None, :]
    return np.bincount(flat.ravel(), minlength=n * P).reshape(P, n)


def cell_counts(x, y, nx, ny):
    ix = np.minimum((x * nx).astype(np.int64), nx - 1)
    iy = np.minimum((y * ny).astype(np.int64), ny - 1)
    P = x.shape[1]
    flat = ix + nx * iy + nx * ny * np.arange(P)[None, :]
    return np.bincount(flat.ravel(), minlength=nx * ny * P).reshape(P, nx * ny)


def assert_one_each(counts, what, each=1):
    bad = np.flatnonzero((counts != each).any(1))
    detail = f" (pixel {bad[0]}: counts {counts[bad[0]].tolist()[:32]})" if bad.size else ""
    assert bad.size == 0, f"{what}: {bad.size} of {counts.shape[0]} pixels do not have exactly " \
                          f"{each} point(s) in every stratum{detail}"


PIX = 64


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", ["stratified", "multijitter", "orthogonal", "ldsampler", "sobol"])
def test_1d_draws_are_stratified(name):
    s = make_sampler(name, COUNTS[name], randomizations=1)
    n = s.sample_count
    for d, x in enumerate(draws(s, PIX, "1121")):
        x = per_pixel(x, n)
        # a stratified 2D draw is stratified on its grid only: √N points in each of √N columns
        strata = math.isqrt(n) if (name == "stratified" and x.ndim == 3) else n
        for axis in ((x,) if x.ndim == 2 else (x[0], x[1])):
            assert_one_each(strata_counts(axis, strata), f"{name}, draw {d}: 1D strata of size "
                            f"1/{strata}", each=n // strata)


def dyadic_boxes(n):
    k = int(math.log2(n))
    return [(2**a, 2**(k - a)) for a in range(k + 1)]


@pytest.mark.item("ch03.stratification")
def test_stratified_fills_every_cell_once():
    s = make_sampler("stratified", 36)
    for d, u in enumerate(draws(s, PIX, "222")):
        u = per_pixel(u, 36)
        assert_one_each(cell_counts(u[0], u[1], 6, 6), f"draw {d}: 6 × 6 cells")


@pytest.mark.item("ch03.stratification")
def test_multijitter_is_n_rooks_inside_its_grid():
    s = make_sampler("multijitter", 20)          # Mitsuba's 4 rows of 5 columns
    for d, u in enumerate(draws(s, PIX, "22")):
        u = per_pixel(u, 20)
        assert_one_each(cell_counts(u[0], u[1], 5, 4), f"draw {d}: 5 × 4 cells")
        assert_one_each(strata_counts(u[0], 20), f"draw {d}: 20 columns")
        assert_one_each(strata_counts(u[1], 20), f"draw {d}: 20 rows")


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("pattern", ["2222", "1212", "11111111"])
def test_orthogonal_stratifies_every_pair_of_dimensions(pattern):
    s = make_sampler("orthogonal", 49)            # p = 7: 8 columns, 4 draws per array
    coords = []
    for u in draws(s, PIX, pattern):
        coords += [u] if u.ndim == 1 else [u[0], u[1]]
    # columns of the first array: each 1D draw uses one column of its pair, a 2D draw both
    per_draw = [(u,) if u.ndim == 1 else (u[0], u[1]) for u in draws(s, PIX, pattern)]
    first_array = [c for draw in per_draw[:4] for c in draw]
    for a in range(len(first_array)):
        for b in range(a + 1, len(first_array)):
            assert_one_each(cell_counts(per_pixel(first_array[a], 49), per_pixel(first_array[b], 49),
                                        7, 7), f"dimensions {a} and {b}: 7 × 7 cells")


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", ["ldsampler", "sobol"])
def test_2d_draws_are_nets(name):
    """Every dyadic box of area 1/N (all 2^a × 2^(k−a) shapes) holds exactly one point."""
    s = make_sampler(name, 64, randomizations=1)
    for d, u in enumerate(draws(s, PIX, "212")):
        if u.ndim == 1:
            continue
        u = per_pixel(u, 64)
        for nx, ny in dyadic_boxes(64):
            assert_one_each(cell_counts(u[0], u[1], nx, ny), f"{name}, draw {d}: {nx} × {ny} boxes")


@pytest.mark.item("ch03.stratification")
def test_sobol_randomisations_and_prefixes_are_nets():
    """With K randomisations each one's points are a net; so is every power-of-two prefix."""
    K, m = 4, 16
    s = make_sampler("sobol", K * m, randomizations=K)
    u = per_pixel(draws(s, PIX, "2")[0], K * m)           # (2, K·m, P); sample k is rep k mod K
    for r in range(K):
        pts = u[:, r::K]                                   # (2, m, P) in point order j
        for size in (4, 8, 16):
            for nx, ny in dyadic_boxes(size):
                assert_one_each(cell_counts(pts[0, :size], pts[1, :size], nx, ny),
                                f"randomisation {r}, first {size} points: {nx} × {ny} boxes")


@pytest.mark.item("ch03.stratification")
@pytest.mark.parametrize("name", NAMES)
def test_lanes_and_chunks_do_not_change_a_samples_numbers(name):
    s = make_sampler(name, COUNTS[name])
    n = s.sample_count * 10
    whole = stream_of(s, 10)
    full = [whole.next_2d(), whole.next_1d()]
    if name == "independent":
        # independent numbers follow the call order, not the sample: only the count matters
        rng = np.random.default_rng(7)
        assert np.array_equal(full[0], rng.random((2, n), dtype=np.float32))
        assert np.array_equal(full[1], rng.random(n, dtype=np.float32))
        return
    lanes = np.random.default_rng(1).permutation(n)[: n // 3]
    part = stream_of(s, 10)
    assert np.array_equal(part.next_2d(lanes), full[0][:, lanes]), "a subset of lanes got other numbers"
    assert np.array_equal(part.next_1d(lanes), full[1][lanes])
    # the same samples cut into two chunks at another boundary
    cut = n // 2 + 3
    for lo, hi in ((0, cut), (cut, n)):
        chunk = s.stream(np.arange(lo, hi), 10, 7, np.random.default_rng(0))
        assert np.array_equal(chunk.next_2d(), full[0][:, lo:hi])
        assert np.array_equal(chunk.next_1d(), full[1][lo:hi])


#: what Mitsuba 3.9.1 renders when asked for these sample counts (checked against Mitsuba below)
MITSUBA_COUNTS = {
    "stratified": {16: 16, 50: 64, 128: 144},
    "multijitter": {16: 16, 50: 56, 128: 132},
    "ldsampler": {16: 16, 50: 64, 128: 256},
    "orthogonal": {16: 25, 50: 121, 256: 289},
    "independent": {50: 50},
    "sobol": {50: 50},
}


@pytest.mark.parametrize("name", NAMES)
def test_sample_counts_are_rounded_as_mitsuba_does(name):
    for asked, rendered in MITSUBA_COUNTS[name].items():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            s = make_sampler(name, asked, randomizations=1)
        assert s.sample_count == rendered, f"{name}: {asked} → {s.sample_count}, Mitsuba {rendered}"
        said = [str(w.message) for w in caught if "samples per pixel" in str(w.message)]
        assert bool(said) == (asked != rendered), f"{name} {asked}: warnings {said}"


def test_rounding_table_is_mitsubas():
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    mi.set_log_level(mi.LogLevel.Error)
    for name, table in MITSUBA_COUNTS.items():
        if name == "sobol":
            continue
        for asked, rendered in table.items():
            got = mi.load_dict({"type": name, "sample_count": asked}).sample_count()
            assert got == rendered, f"Mitsuba {name} {asked} → {got}, our table says {rendered}"

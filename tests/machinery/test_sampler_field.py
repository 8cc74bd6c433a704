"""The shuffles of stratified and multijitter: affine maps of a finite field GF(q) (field.py).

Exact checks, no statistics: over the q(q − 1) keys below q(q − 1) every map a·x + b (a ≠ 0)
appears once, each is a bijection of [0, q), and any two distinct points go to every ordered pair
of distinct points exactly once (sharply 2-transitive: a pair of points has the law it has under
a uniform permutation, which is all the variance of a stratified pixel mean depends on).
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.samplers.field import LARGEST, FieldShuffle, prime_power, shuffler
from renderer.samplers.hashing import permute
from renderer.verify import sidak

U32 = np.uint32


def test_prime_powers_are_recognised():
    assert [n for n in range(1, 65) if prime_power(n)] == [
        2, 3, 4, 5, 7, 8, 9, 11, 13, 16, 17, 19, 23, 25, 27, 29, 31, 32, 37, 41, 43, 47, 49,
        53, 59, 61, 64]
    assert prime_power(64) == (2, 6) and prime_power(81) == (3, 4) and prime_power(121) == (11, 2)


@pytest.mark.parametrize("q", [2, 3, 4, 7, 8, 9, 16, 25, 27, 49, 64, 81, 121, 128])
def test_field_maps_are_a_sharply_two_transitive_family(q):
    shuffle = FieldShuffle(q)
    keys = np.arange(q * (q - 1), dtype=U32)
    images = np.stack([shuffle(np.full(keys.size, x, U32), keys) for x in range(q)])
    assert images.dtype == U32
    # every key's map is a bijection of [0, q)
    assert (np.sort(images, axis=0) == np.arange(q)[:, None]).all(), "a map is not a bijection"
    rng = np.random.default_rng(q)
    pairs = [(0, 1), (1, q - 1), (q - 1, 0)] + [tuple(rng.choice(q, 2, replace=False))
                                                for _ in range(4)]
    for x, y in pairs:
        if x != y:
            seen = np.unique(images[x].astype(np.int64) * q + images[y]).size
            assert seen == q * (q - 1), f"points {x}, {y}: {seen} of {q * (q - 1)} image pairs"


@pytest.mark.parametrize("q", [8, 9, 64, 256, 1024])
def test_large_keys_choose_the_map_of_their_residues(q):
    """a − 1 = key mod (q − 1), b = (key div (q − 1)) mod q for keys up to 2^32 − 1 (the
    wrap-around arithmetic of the product's place is exact)."""
    shuffle = FieldShuffle(q)
    rng = np.random.default_rng(7)
    keys = np.concatenate([rng.integers(0, 2**32, 500, dtype=np.uint64).astype(U32),
                           np.array([2**32 - 1, 2**31, q * (q - 1) - 1], U32)])
    small = (keys % (q - 1)) + (q - 1) * ((keys // (q - 1)) % q)
    x = rng.integers(0, q, keys.size).astype(U32)
    assert np.array_equal(shuffle(x, keys), shuffle(x, small.astype(U32)))


@pytest.mark.parametrize("n", [6, 12, 36, 100, LARGEST * 2])
def test_counts_without_a_field_keep_kenslers_permutation(n):
    rng = np.random.default_rng(n)
    i = rng.integers(0, n, 300).astype(U32)
    key = rng.integers(0, 2**32, 300, dtype=np.uint64).astype(U32)
    assert not isinstance(shuffler(n), FieldShuffle)
    assert np.array_equal(shuffler(n)(i, key), permute(i, n, key))
    assert isinstance(shuffler(64), FieldShuffle) and isinstance(shuffler(49), FieldShuffle)


def test_multijitters_two_sub_stratum_orders_are_independent():
    """Over 4096 pixels (fixed seed), the point in cell (0, 0) of a 64-spp multijitter draw sits
    in x sub-stratum sy(0) and y sub-stratum sx(0): the two orders are drawn from one hash, and
    the pair must be uniform over the 8 × 8 pairs (χ² at α = 0.01). Orders tied to each other
    would put it on the diagonal."""
    from scipy import stats

    from renderer.samplers import make_sampler

    s = make_sampler("multijitter", 64)
    rx, ry, n = s.cols, s.rows, s.pattern_count
    pixels = 4096
    u = s.stream(np.arange(n * pixels), pixels, 11).next_2d()        # sample k of pixel p
    strata = np.floor(u * n).astype(np.int64)                         # thin column, thin row
    corner = (strata[0] < ry) & (strata[1] < rx)                      # cell (0, 0)
    assert corner.sum() == pixels
    counts = np.bincount(strata[0][corner] * rx + strata[1][corner], minlength=rx * ry)
    p = stats.chisquare(counts).pvalue
    assert p > 0.01, f"(sy(0), sx(0)) not uniform over {rx * ry} pairs: p = {p:.3g}"


#: field-shuffled samplers without jitter (each dimension's values are then a fixed set, ordered
#: by the dimension's field map), the counts, and their draws: "2" a 2D draw, "1" a 1D draw
PAIRED = [("stratified", 16, "212"), ("ldsampler", 16, "212"), ("ldsampler", 64, "212"),
          ("orthogonal", 25, "2122"), ("orthogonal", 49, "21222")]
#: Šidák over the 13 pairs of coordinates tested (3 per sampler, 2 for orthogonal)
PAIRED_ALPHA = sidak(0.01, 13)


def _draws(name, n, pattern, pixels=4000, seed=23):
    """The coordinates of the draws in `pattern`, each (n, pixels): sample k of pixel p at [k, p]."""
    from renderer.samplers import make_sampler

    props = {} if name == "ldsampler" else {"jitter": False}
    s = make_sampler(name, n, randomizations=1, **props)
    assert s.sample_count == n
    st = s.stream(np.arange(pixels * n), pixels, seed)
    coords = []
    for kind in pattern:
        u = st.next_2d() if kind == "2" else st.next_1d()[None]
        coords += [c.reshape(n, pixels).astype(np.float64) for c in u]
    return coords


@pytest.mark.parametrize("name,n,pattern", PAIRED, ids=[f"{a}-{b}" for a, b, _ in PAIRED])
def test_two_dimensions_pair_their_points_as_a_uniform_permutation_would(name, n, pattern):
    """Pearson's r over one pixel's n samples between two dimensions whose orders are independent
    field maps. Each dimension's values are a fixed set (no jitter), so r² = Σ_k Σ_k' ã_π(k) ã_π(k')
    b̃_σ(k) b̃_σ(k') depends on the maps only through the law of pairs of points, which is that of
    a uniform permutation (sharply 2-transitive): E[(n − 1)·r²] = 1 exactly, a closed-form null
    (Kensler's hashed permutation gives 1.3 for ldsampler at 16; unshuffled orders far more).
    orthogonal's pairs are taken across its arrays (p + 1 columns each: its draws 0 and
    (p + 1)/2 are in different arrays), whose rows are shuffled by independent maps; inside
    an array its columns are tied on purpose. Two-sided z-test over 4000 pixels, seed 23."""
    from scipy.stats import norm

    coords = _draws(name, n, pattern)
    if name == "orthogonal":
        first = len(coords) - 2             # the last 2D draw: the first of the second array
        pairs = [(0, first), (1, first + 1)]
    else:
        pairs = [(0, 3), (1, 4), (2, 0)]
    for a, b in pairs:
        x = coords[a] - coords[a].mean(0)
        y = coords[b] - coords[b].mean(0)
        r = (x * y).sum(0) / np.sqrt((x * x).sum(0) * (y * y).sum(0))
        v = (n - 1) * r ** 2
        z = (v.mean() - 1) / (v.std(ddof=1) / np.sqrt(v.size))
        assert abs(z) < norm.isf(PAIRED_ALPHA / 2), (
            f"{name} ({n} spp): coordinates {a} and {b}: (n − 1)·E[r²] = {v.mean():.3f} "
            f"(z = {z:+.2f}; a uniform pairing gives 1 exactly)")

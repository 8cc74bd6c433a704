"""The samplers' integer hashes against their definitions, written here in Python integers.

`renderer/samplers/hashing.py` computes them on numpy arrays with shortcuts (Kensler's hash in
16 bits when the range allows, x mod n by a division, in-place steps); each must give exactly
the numbers of the plain 32-bit definition, or every sampler's sequence changes.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.samplers import hashing

M32 = 0xFFFFFFFF


def kensler(i: int, n: int, p: int) -> int:
    """Element i of permutation p of {0, …, n−1}: Kensler 2013, listing 3, in 32-bit ints."""
    w = n - 1
    for s in (1, 2, 4, 8, 16):
        w |= w >> s
    while True:
        i ^= p
        i = (i * 0xE170893D) & M32
        i ^= p >> 16
        i ^= (i & w) >> 4
        i ^= p >> 8
        i = (i * 0x0929EB3F) & M32
        i ^= p >> 23
        i ^= (i & w) >> 1
        i = (i * (1 | p >> 27)) & M32
        i = (i * 0x6935FA69) & M32
        i ^= (i & w) >> 11
        i = (i * 0x74DCB303) & M32
        i ^= (i & w) >> 2
        i = (i * 0x9E501CC3) & M32
        i ^= (i & w) >> 2
        i = (i * 0xC860A3DF) & M32
        i &= w
        i ^= i >> 5
        if i < n:
            return (i + p) % n


def burley(v: int, key: int) -> int:
    """Burley 2020's hash on a bit-reversed value, in 32-bit ints."""
    v ^= (v * 0x3D20ADEA) & M32
    v = (v + key) & M32
    v = (v * ((key >> 16) | 1)) & M32
    v ^= (v * 0x05526C56) & M32
    v ^= (v * 0x53A22864) & M32
    return v


RNG = np.random.default_rng(20261216)
KEYS = RNG.integers(0, 2**32, 400, dtype=np.uint32)


@pytest.mark.parametrize("n", [2, 3, 5, 8, 11, 25, 64, 121, 1000, 2**15, 2**15 + 1, 70_001])
def test_permute_is_kenslers_permutation(n):
    i = RNG.integers(0, n, KEYS.size).astype(np.uint32)
    got = hashing.permute(i, n, KEYS)
    want = [kensler(int(a), n, int(p)) for a, p in zip(i, KEYS)]
    assert got.dtype == np.uint32
    assert got.tolist() == want


def test_permute_of_one_key_is_a_bijection():
    for n in (7, 121, 2**15 + 3):
        got = hashing.permute(np.arange(n, dtype=np.uint32), n, np.uint32(0x1234ABCD))
        assert sorted(got.tolist()) == list(range(n))


@pytest.mark.parametrize("n", [1, 2, 3, 11, 121, 65_537, 2**31 - 1, 2**32 - 1])
def test_mod_u32_is_the_remainder(n):
    x = np.concatenate([KEYS, np.array([0, 1, n - 1, M32, M32 - 1], np.uint32)])
    assert hashing.mod_u32(x, n).tolist() == [int(a) % n for a in x]


def test_mix_reverse_and_scramble_match_their_definitions():
    x = KEYS
    assert hashing.mix32(x).tolist() == [hashing._mix_int(int(a)) for a in x]
    assert hashing.reverse_bits(x).tolist() == [int(f"{int(a):032b}"[::-1], 2) for a in x]
    key = KEYS[::-1].copy()
    assert hashing.scramble_reversed(x, key).tolist() == [burley(int(a), int(k)) for a, k in zip(x, key)]
    # the inputs are left alone (the samplers share a stream's j and key between draws)
    assert np.array_equal(x, KEYS) and np.array_equal(key, KEYS[::-1])


@pytest.mark.parametrize("name", ["stratified", "sobol"])
def test_a_stream_reused_for_other_lanes_gives_their_numbers(name):
    """A stream keeps the last draw's lanes with their (j, key); lanes of the same size but other
    values, or the same array changed in place, must get their own numbers."""
    from renderer.samplers import make_sampler

    s = make_sampler(name, 16)
    index = np.arange(3000, 3000 + 512)
    a = np.arange(0, 512, 2)
    b = np.arange(1, 512, 2)
    stream = s.stream(index, 200, 9)
    first = [stream.next_2d(a), stream.next_2d(b), stream.next_1d(a)]
    a[:10] = b[:10]                        # the same array, changed in place
    first.append(stream.next_1d(a))
    for d, lanes in enumerate([np.arange(0, 512, 2), b, np.arange(0, 512, 2), a]):
        fresh = s.stream(index, 200, 9)
        fresh.dimension = d
        want = fresh.next_2d(lanes) if d < 2 else fresh.next_1d(lanes)
        assert np.array_equal(first[d], want), d


@pytest.mark.parametrize("p", [2, 3, 5, 11, 13])
def test_orthogonals_relabelling_is_a_sharply_two_transitive_family(p):
    """The keys 0 … p(p − 1) − 1 give every affine map (a ≠ 0, b) once: each is a bijection of
    [0, p), and any two distinct levels go to every ordered pair of distinct levels exactly once
    (so a pair of points has the two-level law of a uniform permutation)."""
    from renderer.samplers.orthogonal import relabel

    keys = np.arange(p * (p - 1), dtype=np.uint32)
    levels = np.arange(p, dtype=np.uint32)
    images = np.stack([relabel(np.full(keys.size, x, np.uint32), p, keys) for x in levels])
    for k in range(keys.size):
        assert sorted(images[:, k]) == list(range(p)), f"key {k}: not a bijection of [0, {p})"
    for x, y in [(0, 1), (1, p - 1), (p - 1, 0)]:
        if x != y:
            pairs = set(zip(images[x].tolist(), images[y].tolist()))
            assert len(pairs) == p * (p - 1), f"levels {x}, {y}: {len(pairs)} distinct image pairs"
    # large keys: the same formula in Python integers
    big = np.array([2**32 - 1, 2**31 + 12345, 987654321], np.uint32)
    for key in big.tolist():
        a, b = 1 + key % (p - 1), (key // (p - 1)) % p
        got = relabel(levels, p, np.full(p, key, np.uint32))
        assert got.tolist() == [(a * x + b) % p for x in range(p)]

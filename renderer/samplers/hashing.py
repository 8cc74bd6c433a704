"""Counter-based randomness for the samplers: integer hashes, hash-driven permutations, scrambles.

Every correlated sampler here is *stateless*: the value of dimension d of sample j in pixel p is a
function of (seed, p, j, d) alone, computed with the 32-bit integer hashes below. So lanes can
be dropped and reordered freely (the wavefront compacts dead paths), chunks can be cut anywhere,
and the same sample always gets the same numbers.

All functions take and return numpy uint32 arrays and wrap around modulo 2^32 (numpy's unsigned
arithmetic does; no overflow warnings on arrays). Scalars are passed as Python ints or uint32.
"""
from __future__ import annotations

import numpy as np

U32 = np.uint32
#: 2^-24: turns the top 24 bits of a uint32 into a float32 in [0, 1) exactly
_INV_2_24 = np.float32(2.0**-24)


def mix32(x) -> np.ndarray:
    """A bijective avalanche hash of uint32 values (Wellons' "lowbias32" mixer).

    Every input bit affects every output bit with probability close to 1/2, so consecutive
    counters give unrelated outputs.
    """
    x = np.asarray(x, U32)
    x = x ^ (x >> U32(16))
    x = x * U32(0x7FEB352D)
    x = x ^ (x >> U32(15))
    x = x * U32(0x846CA68B)
    return x ^ (x >> U32(16))


def _mix_int(x: int) -> int:
    """`mix32` on one Python int (no numpy scalars: their wrap-around warns)."""
    x &= 0xFFFFFFFF
    x ^= x >> 16
    x = (x * 0x7FEB352D) & 0xFFFFFFFF
    x ^= x >> 15
    x = (x * 0x846CA68B) & 0xFFFFFFFF
    return x ^ (x >> 16)


def mix_scalar(*keys: int) -> int:
    """Hash a few Python integers (seed, dimension, salt ...) into one uint32, as a Python int."""
    h = 0x9E3779B9
    for k in keys:
        h = (_mix_int(h ^ (int(k) & 0xFFFFFFFF)) + 0x9E3779B9) & 0xFFFFFFFF
    return _mix_int(h)


def combine(lane_key: np.ndarray, key: int) -> np.ndarray:
    """Hash per-lane keys (n,) uint32 together with one scalar key: (n,) uint32."""
    return mix32(lane_key ^ U32(key & 0xFFFFFFFF))


def to_unit_float(x: np.ndarray) -> np.ndarray:
    """uint32 → float32 in [0, 1): the top 24 bits, so every value is exact and below 1."""
    return (x >> U32(8)).astype(np.float32) * _INV_2_24


def reverse_bits(x: np.ndarray) -> np.ndarray:
    """Reverse the 32 bits of each value (the base-2 radical inverse as a fixed-point number).

    Swap neighbouring bits, pairs and nibbles inside each byte, then reverse the byte order.
    """
    x = np.asarray(x, U32)
    x = ((x >> U32(1)) & U32(0x55555555)) | ((x & U32(0x55555555)) << U32(1))
    x = ((x >> U32(2)) & U32(0x33333333)) | ((x & U32(0x33333333)) << U32(2))
    x = ((x >> U32(4)) & U32(0x0F0F0F0F)) | ((x & U32(0x0F0F0F0F)) << U32(4))
    return x.byteswap()


def _mask_for(n: int) -> int:
    """The smallest 2^k − 1 ≥ n − 1."""
    w = max(n - 1, 0)
    for s in (1, 2, 4, 8, 16):
        w |= w >> s
    return w


def permute(i: np.ndarray, n: int, key: np.ndarray) -> np.ndarray:
    """A pseudo-random permutation of {0, …, n−1}, one per key: element i of permutation `key`.

    i: (m,) values in [0, n); key: (m,) uint32 (or a scalar). Kensler's hash-based permutation
    ("Correlated multi-jittered sampling", 2013): a bijective hash on the smallest power-of-two
    range that holds n, walked in cycles until it lands below n (so the result stays a bijection
    of [0, n)), then rotated by the key.
    """
    i = np.asarray(i, U32).copy()
    key = np.broadcast_to(np.asarray(key, U32), i.shape)
    if n <= 1:
        return np.zeros(i.shape, U32)
    w = U32(_mask_for(n))
    todo = np.arange(i.size)
    out = i
    p_all = key
    while todo.size:
        x = out[todo]
        p = p_all[todo]
        x = x ^ p
        x = x * U32(0xE170893D)
        x = x ^ (p >> U32(16))
        x = x ^ ((x & w) >> U32(4))
        x = x ^ (p >> U32(8))
        x = x * U32(0x0929EB3F)
        x = x ^ (p >> U32(23))
        x = x ^ ((x & w) >> U32(1))
        x = x * (U32(1) | (p >> U32(27)))
        x = x * U32(0x6935FA69)
        x = x ^ ((x & w) >> U32(11))
        x = x * U32(0x74DCB303)
        x = x ^ ((x & w) >> U32(2))
        x = x * U32(0x9E501CC3)
        x = x ^ ((x & w) >> U32(2))
        x = x * U32(0xC860A3DF)
        x = x & w
        x = x ^ (x >> U32(5))
        out[todo] = x
        # cycle walking: a value outside [0, n) is hashed again until it falls inside
        todo = todo[x >= U32(n)]
    return ((out.astype(np.uint64) + p_all.astype(np.uint64)) % np.uint64(n)).astype(U32)


def scramble_reversed(v: np.ndarray, key) -> np.ndarray:
    """Burley's hash on bit-reversed values v: each bit flipped by a hash of the bits below it
    (multiplications carry information only from low bits to high bits)."""
    key = np.asarray(key, U32)
    v = v ^ (v * U32(0x3D20ADEA))
    v = v + key
    v = v * ((key >> U32(16)) | U32(1))
    v = v ^ (v * U32(0x05526C56))
    return v ^ (v * U32(0x53A22864))


def owen_scramble(x: np.ndarray, key: np.ndarray) -> np.ndarray:
    """A nested uniform (Owen) scramble of 32-bit fixed-point values x/2^32, one tree per key.

    Each bit is flipped by a hash of the bits above it, so every dyadic interval is mapped onto a
    dyadic interval of the same size: nets stay nets, and each point becomes uniform on [0, 1).
    Implemented as Burley's hash ("Practical hash-based Owen scrambling", 2020) on the reversed
    bits (`scramble_reversed`).
    """
    return reverse_bits(scramble_reversed(reverse_bits(x), key))

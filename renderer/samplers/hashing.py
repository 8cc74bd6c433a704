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


def _kensler_hash(x: np.ndarray, p: np.ndarray, w: np.uint32) -> np.ndarray:
    """One pass of Kensler's bijective hash of x on [0, w] (w = 2^k − 1) with keys p, both (m,)
    uint32: x is overwritten and returned. The steps are written in place through one scratch
    array t (each line is `x = x op (...)` of the paper), so a pass makes no temporaries."""
    t = np.empty_like(x)
    x ^= p
    x *= U32(0xE170893D)
    x ^= np.right_shift(p, U32(16), out=t)
    x ^= np.right_shift(np.bitwise_and(x, w, out=t), U32(4), out=t)
    x ^= np.right_shift(p, U32(8), out=t)
    x *= U32(0x0929EB3F)
    x ^= np.right_shift(p, U32(23), out=t)
    x ^= np.right_shift(np.bitwise_and(x, w, out=t), U32(1), out=t)
    x *= np.bitwise_or(np.right_shift(p, U32(27), out=t), U32(1), out=t)
    x *= U32(0x6935FA69)
    x ^= np.right_shift(np.bitwise_and(x, w, out=t), U32(11), out=t)
    x *= U32(0x74DCB303)
    x ^= np.right_shift(np.bitwise_and(x, w, out=t), U32(2), out=t)
    x *= U32(0x9E501CC3)
    x ^= np.right_shift(np.bitwise_and(x, w, out=t), U32(2), out=t)
    x *= U32(0xC860A3DF)
    x &= w
    x ^= np.right_shift(x, U32(5), out=t)
    return x


def permute(i: np.ndarray, n: int, key: np.ndarray) -> np.ndarray:
    """A pseudo-random permutation of {0, …, n−1}, one per key: element i of permutation `key`.

    i: (m,) values in [0, n); key: (m,) uint32 (or a scalar). Kensler's hash-based permutation
    ("Correlated multi-jittered sampling", 2013): a bijective hash on the smallest power-of-two
    range that holds n, walked in cycles until it lands below n (so the result stays a bijection
    of [0, n)), then rotated by the key.
    """
    i = np.asarray(i, U32)
    key = np.broadcast_to(np.asarray(key, U32), i.shape)
    if n <= 1:
        return np.zeros(i.shape, U32)
    w = U32(_mask_for(n))
    # the first pass hashes every lane; only the lanes that land at or above n go round again
    out = _kensler_hash(i.copy(), key, w)
    todo = np.flatnonzero(out >= U32(n))
    while todo.size:
        # cycle walking: a value outside [0, n) is hashed again until it falls inside
        x = _kensler_hash(out[todo], key[todo], w)
        out[todo] = x
        todo = todo[x >= U32(n)]
    # the rotation (out + key) mod n in uint32: out < n, so out + (key mod n) < 2n; then
    # subtract n where that sum reached n — min(s, s − n) does it, since s − n wraps around to
    # a value above s exactly where s < n
    out += key % U32(n)
    np.minimum(out, out - U32(n), out=out)
    return out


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

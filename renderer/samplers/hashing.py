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
    counters give unrelated outputs. Returns a new array; x is not changed.
    """
    return mix32_inplace(np.array(x, U32))


def mix32_inplace(x: np.ndarray) -> np.ndarray:
    """`mix32` overwriting x, a uint32 array of its own (no temporaries but one scratch)."""
    t = np.empty_like(x)
    x ^= np.right_shift(x, U32(16), out=t)
    x *= U32(0x7FEB352D)
    x ^= np.right_shift(x, U32(15), out=t)
    x *= U32(0x846CA68B)
    x ^= np.right_shift(x, U32(16), out=t)
    return x


def mod_u32(x: np.ndarray, n: int) -> np.ndarray:
    """x mod n for uint32 x and a constant n ≥ 1, as x − (x div n)·n: numpy divides an integer
    array by a constant with a multiply and a shift, but its `%` takes the slow division."""
    q = np.floor_divide(x, U32(n))
    q *= U32(n)
    return np.subtract(x, q, out=q)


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
    return mix32_inplace(np.bitwise_xor(lane_key, U32(key & 0xFFFFFFFF), dtype=U32))


def to_unit_float(x: np.ndarray) -> np.ndarray:
    """uint32 → float32 in [0, 1): the top 24 bits, so every value is exact and below 1."""
    f = (x >> U32(8)).astype(np.float32)
    f *= _INV_2_24
    return f


def to_unit_float_into(x: np.ndarray, out: np.ndarray) -> np.ndarray:
    """`to_unit_float` written into the float32 array out, overwriting x (a uint32 array of its
    own): the top 24 bits converted and scaled in one pass (exact: they fit float32's
    significand), at most (2^24 − 1)/2^24, so no clamp below 1 is needed."""
    x >>= U32(8)
    return np.multiply(x, _INV_2_24, out=out, dtype=np.float32, casting="unsafe")


def reverse_bits(x: np.ndarray) -> np.ndarray:
    """Reverse the 32 bits of each value (the base-2 radical inverse as a fixed-point number).

    Swap neighbouring bits, pairs and nibbles inside each byte, then reverse the byte order.
    Returns a new array (in place on a copy, through one scratch array).
    """
    return reverse_bits_inplace(np.array(x, U32))


def reverse_bits_inplace(x: np.ndarray) -> np.ndarray:
    """`reverse_bits` overwriting x, a uint32 array of its own (through one scratch array)."""
    t = np.empty_like(x)
    for shift, mask in ((1, 0x55555555), (2, 0x33333333), (4, 0x0F0F0F0F)):
        m = U32(mask)
        np.bitwise_and(np.right_shift(x, U32(shift), out=t), m, out=t)    # high halves down
        x &= m
        x <<= U32(shift)                                                  # low halves up
        x |= t
    return x.byteswap(inplace=True)


def _mask_for(n: int) -> int:
    """The smallest 2^k − 1 ≥ n − 1."""
    w = max(n - 1, 0)
    for s in (1, 2, 4, 8, 16):
        w |= w >> s
    return w


#: Kensler's multipliers (in the order of the hash's steps)
_KENSLER = (0xE170893D, 0x0929EB3F, 0x6935FA69, 0x74DCB303, 0x9E501CC3, 0xC860A3DF)
_KENSLER_32 = tuple(U32(k) for k in _KENSLER)
_KENSLER_16 = tuple(np.uint16(k & 0xFFFF) for k in _KENSLER)
_KENSLER_8 = tuple(np.uint8(k & 0xFF) for k in _KENSLER)
_CONSTANTS = {U32: _KENSLER_32, np.uint16: _KENSLER_16, np.uint8: _KENSLER_8}


def _key_terms(p: np.ndarray, dtype) -> tuple:
    """The parts of the key that Kensler's hash mixes in (p, p >> 16, p >> 8, p >> 23 and
    p >> 27 | 1), truncated to the working type."""
    if dtype is U32:
        return p, p >> U32(16), p >> U32(8), p >> U32(23), (p >> U32(27)) | U32(1)
    if dtype is np.uint8:
        return (p.astype(dtype), (p >> U32(16)).astype(dtype), (p >> U32(8)).astype(dtype),
                (p >> U32(23)).astype(dtype), ((p >> U32(27)) | U32(1)).astype(dtype))
    low, high = p.astype(np.uint16), (p >> U32(16)).astype(np.uint16)
    # p >> 23 and p >> 27 have at most 9 and 5 bits: shifts of the high half
    return (low, high, (p >> U32(8)).astype(np.uint16), high >> np.uint16(7),
            (high >> np.uint16(11)) | np.uint16(1))


def _kensler_hash(x: np.ndarray, terms: tuple, w) -> np.ndarray:
    """One pass of Kensler's bijective hash of x on [0, w] (w = 2^k − 1) with the key's terms
    (`_key_terms`): x is overwritten and returned. The steps are written in place through one
    scratch array t (each line is `x = x op (...)` of the paper), so a pass makes no temporaries.

    Every step maps the low k bits of x to low k bits that depend on nothing above them
    (products and sums carry only upwards; each right shift acts on x & w), and the result is
    masked to [0, w]: so the hash may run in any unsigned type of at least k bits, with its
    constants truncated to that type, and give the same values. A 16-bit type halves the work,
    an 8-bit one saves a quarter more. A shift by s of x & w is 0 when w < 2^s: such steps
    (the 11-bit one for n ≤ 2048, the 4- and 5-bit ones for n ≤ 16 and 32) are left out.
    """
    dt = x.dtype.type
    c = _CONSTANTS[dt]
    p, p16, p8, p23, p27 = terms
    t = np.empty_like(x)

    def xor_shifted(s):
        # x ^= (x & w) >> s, a no-op when w >> s == 0
        if w >> s:
            x.__ixor__(np.right_shift(np.bitwise_and(x, dt(w), out=t), dt(s), out=t))

    x ^= p
    x *= c[0]
    x ^= p16
    xor_shifted(4)
    x ^= p8
    x *= c[1]
    x ^= p23
    xor_shifted(1)
    x *= p27
    x *= c[2]
    xor_shifted(11)
    x *= c[3]
    xor_shifted(2)
    x *= c[4]
    xor_shifted(2)
    x *= c[5]
    x &= dt(w)
    xor_shifted(5)
    return x


def permute(i: np.ndarray, n: int, key: np.ndarray) -> np.ndarray:
    """A pseudo-random permutation of {0, …, n−1}, one per key: element i of permutation `key`.

    i: (m,) values in [0, n); key: (m,) uint32 (or a scalar). Kensler's hash-based permutation
    ("Correlated multi-jittered sampling", 2013): a bijective hash on the smallest power-of-two
    range that holds n, walked in cycles until it lands below n (so the result stays a bijection
    of [0, n)), then rotated by the key. Returns (m,) uint32.
    """
    i = np.asarray(i)
    key = np.broadcast_to(np.asarray(key, U32), i.shape)
    if n <= 1:
        return np.zeros(i.shape, U32)
    w = _mask_for(n)
    # the hash and the rotation below stay under 2n: 8 bits hold them for n ≤ 2^7, 16 for 2^15
    dt = np.uint8 if n <= 1 << 7 else np.uint16 if n <= 1 << 15 else U32
    # the first pass hashes every lane; only the lanes that land at or above n go round again
    terms = _key_terms(key, dt)
    out = _kensler_hash(i.astype(dt), terms, w)
    if n <= w:
        todo = np.flatnonzero(out >= n)
        if todo.size:
            # cycle walking: a value outside [0, n) is hashed again until it falls inside; the
            # lanes still walking keep their values and key terms side by side (x, sub)
            x = out[todo]
            sub = tuple(term[todo] for term in terms)
            while True:
                _kensler_hash(x, sub, w)
                out[todo] = x
                again = np.flatnonzero(x >= n)
                if not again.size:
                    break
                todo, x = todo[again], x[again]
                sub = tuple(term[again] for term in sub)
    # the rotation (out + key) mod n: out < n, so out + (key mod n) < 2n; then subtract n
    # where that sum reached n — min(s, s − n) does it, since s − n wraps around to a value
    # above s exactly where s < n
    out += mod_u32(key, n).astype(dt)
    np.minimum(out, out - dt(n), out=out)
    return out.astype(U32)


def scramble_reversed(v: np.ndarray, key) -> np.ndarray:
    """Burley's hash on bit-reversed values v: each bit flipped by a hash of the bits below it
    (multiplications carry information only from low bits to high bits). Returns a new array."""
    return scramble_reversed_inplace(np.array(v, U32), key)


def scramble_reversed_inplace(v: np.ndarray, key) -> np.ndarray:
    """`scramble_reversed` overwriting v, a uint32 array of its own; key: one value, or an array
    of v's shape (through one scratch array)."""
    key = np.asarray(key, U32)
    t = np.empty_like(v)
    v ^= np.multiply(v, U32(0x3D20ADEA), out=t)
    v += key
    v *= np.bitwise_or(np.right_shift(key, U32(16), out=t), U32(1), out=t) if key.shape == v.shape \
        else (key >> U32(16)) | U32(1)
    v ^= np.multiply(v, U32(0x05526C56), out=t)
    v ^= np.multiply(v, U32(0x53A22864), out=t)
    return v


def owen_scramble(x: np.ndarray, key: np.ndarray) -> np.ndarray:
    """A nested uniform (Owen) scramble of 32-bit fixed-point values x/2^32, one tree per key.

    Each bit is flipped by a hash of the bits above it, so every dyadic interval is mapped onto a
    dyadic interval of the same size: nets stay nets, and each point becomes uniform on [0, 1).
    Implemented as Burley's hash ("Practical hash-based Owen scrambling", 2020) on the reversed
    bits (`scramble_reversed`).
    """
    return reverse_bits(scramble_reversed(reverse_bits(x), key))

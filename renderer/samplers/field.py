"""Shuffles as good as uniform random permutations for a pixel's variance, at a third of the cost
of Kensler's: the affine maps x ↦ a·x + b (a ≠ 0) of the finite field GF(q), q a prime power.

Why they are enough. A stratified draw gives point j of a pixel the stratum π(j). The variance
of the pixel mean is a sum over pairs of points, Σ_j Σ_j' Cov(f(X_j), f(X_j')), so it depends on
each dimension's π only through the law of the pair (π(j), π(j')), j ≠ j' (the dimensions'
maps and the jitters are independent of each other). The affine maps of a field are sharply
2-transitive: over its q(q − 1) maps, any two distinct elements go to every ordered pair of
distinct elements exactly once. A map drawn uniformly therefore gives every pair of points the
law it has under a uniform permutation of all q! orders, and the pixel mean the variance of
uniform permutations, for any integrand (Kensler's hashed permutation approximates that).
Each point alone is uniform over the strata, so the mean stays unbiased.

How. The elements of GF(p^k) are the integers 0 … q − 1 read as polynomials of degree < k whose
coefficients are their base-p digits. Products come from a table built once from the powers of a
root of a primitive polynomial (exp and log); sums add digits mod p (XOR for p = 2, a table
otherwise). A draw is then a gather for a·x and an XOR (or a second gather) for + b. Lane
keys choose the map: a = 1 + key mod (q − 1), b = (key div (q − 1)) mod q, uniform up to
q²/2^32.

No sharply 2-transitive family exists when the count is not a prime power (6, 10, 12, 36, 100,
…), and above `LARGEST` the tables grow to megabytes: `shuffler` falls back on Kensler's
permutation (`hashing.permute`) there.
"""
from __future__ import annotations

import functools

import numpy as np

from .hashing import U32, mod_u32, permute

#: the largest field whose product table (q − 1)·q (16-bit entries above 256) is kept: 2 MiB
LARGEST = 1024


def prime_power(n: int) -> tuple[int, int] | None:
    """(p, k) with n = p^k, p prime and k ≥ 1; None when n is not a prime power."""
    if n < 2:
        return None
    p = next(d for d in range(2, n + 1) if n % d == 0)     # the smallest prime factor
    k = 0
    while n % p == 0:
        n //= p
        k += 1
    return (p, k) if n == 1 else None


def _times_root(v: int, p: int, k: int, poly: tuple) -> int:
    """v·x reduced modulo the monic x^k + Σ poly[d]·x^d, on base-p digit integers."""
    digits = [0] + [(v // p**d) % p for d in range(k)]      # shifted up one degree
    top = digits.pop()                                      # the coefficient of x^k
    return sum(((digits[d] - top * poly[d]) % p) * p**d for d in range(k))


def _exp_table(p: int, k: int) -> np.ndarray:
    """exp[i] = g^i for i < q − 1, g a root of the first primitive polynomial of degree k over
    GF(p) found (its powers run through every nonzero element)."""
    q = p**k
    for code in range(q):
        poly = tuple((code // p**d) % p for d in range(k))
        if poly[0] == 0:
            continue                                        # divisible by x: not irreducible
        powers, v = [], 1
        for _ in range(q - 1):
            powers.append(v)
            v = _times_root(v, p, k, poly)
            if v == 1:
                break
        if len(powers) == q - 1:
            return np.array(powers, np.int64)
    raise AssertionError(f"no primitive polynomial of degree {k} over GF({p})")


def _unsigned_for(q: int):
    return np.uint8 if q <= 1 << 8 else np.uint16 if q <= 1 << 16 else U32


@functools.lru_cache(maxsize=None)
def _tables(q: int) -> tuple[np.ndarray, np.ndarray | None]:
    """The product table a·x, flat at x·(q − 1) + (a − 1) for a = 1 … q − 1 and x < q: one run
    of q − 1 entries per x (a chunk's lanes often share their point x), and the sum table u + v
    flat at u·q + v for odd characteristic (None for p = 2, whose sum is XOR)."""
    p, k = prime_power(q)
    exp = _exp_table(p, k)
    log = np.zeros(q, np.int64)
    log[exp] = np.arange(q - 1)
    x = np.arange(q)[:, None]
    a = np.arange(1, q)[None, :]
    product = np.where(x > 0, exp[(log[a] + log[x]) % (q - 1)], 0)
    dt = _unsigned_for(q)
    if p == 2:
        return product.astype(dt).ravel(), None
    u, v = np.arange(q)[:, None], np.arange(q)[None, :]
    total = sum((((u // p**d) + (v // p**d)) % p) * p**d for d in range(k))
    return product.astype(dt).ravel(), total.astype(dt).ravel()


class FieldShuffle:
    """The affine maps of GF(q) as permutations of [0, q), one per key: element i of map `key`.

    i: (m,) uint32 in [0, q); key: (m,) uint32. Returns (m,) uint32.
    """

    def __init__(self, q: int):
        if prime_power(q) is None:
            raise ValueError(f"GF(q) needs a prime power q, got {q}")
        self.q = q
        self.product, self.total = _tables(q)

    def __call__(self, i: np.ndarray, key: np.ndarray) -> np.ndarray:
        q = self.q
        quot = np.floor_divide(key, U32(q - 1))
        # the product's place x·(q − 1) + (a − 1) with a − 1 = key − quot·(q − 1): that is
        # key + (x − quot)·(q − 1), exact in wrapping uint32 arithmetic
        at = np.subtract(i, quot, dtype=U32)
        at *= U32(q - 1)
        at += key
        ax = np.take(self.product, at, mode="clip")         # at < q·(q − 1): no bounds check
        if self.total is None:
            # + b is XOR in characteristic 2, and b = quot mod q is quot's low bits
            quot &= U32(q - 1)
            return np.bitwise_xor(ax, quot, out=quot)
        at = mod_u32(quot, q)
        at += ax.astype(U32) * U32(q)
        return np.take(self.total, at, mode="clip").astype(U32)


def shuffler(n: int):
    """The permutation of [0, n) by lane key that a stratified draw uses: a `FieldShuffle` for a
    prime power n ≤ `LARGEST`, else Kensler's (`hashing.permute`). Called as f(i, key)."""
    if n >= 2 and n <= LARGEST and prime_power(n) is not None:
        return FieldShuffle(n)
    return functools.partial(_kensler, n=n)


def _kensler(i, key, n):
    return permute(i, n, key)

"""Mitsuba's `orthogonal` sampler: orthogonal-array Latin hypercubes (Jarosz et al. 2019).

With N = p² points per pixel (p prime), Bose's construction gives p + 1 columns (dimensions)
whose every *pair* takes each of the p² stratum pairs exactly once: write the shuffled point
index as i = a0·p + a1, then column t < p is (a0 + t·a1) mod p and column p is a1. Each column
is refined to N strata with the help of a partner column (the pair (column, partner) is unique
per point, so the sub-strata inside a stratum are all different), giving 1D stratification into
N intervals and 2D stratification into p × p cells for every pair of dimensions at once.

Only p + 1 columns are orthogonal; after them we start a new array with a fresh shuffle (Mitsuba
reuses the columns modulo p, which correlates dimension t with t + p). Each draw, 1D or 2D,
takes a pair of columns (2c, 2c + 1), so that a 2D draw never straddles two arrays.
Mitsuba rounds N up to the square of the next prime.

The levels of each column (its strata, and its sub-strata inside a partner's stratum) are
relabelled by a random affine map x ↦ (a·x + b) mod p, a ≠ 0, not by a random permutation of
all p! (Mitsuba uses Kensler's hashed permutation, whose cycle walking on a count that is not a
power of two made these draws the costliest of all samplers). p is prime, so the affine maps
are sharply 2-transitive: any two distinct levels go to a uniformly random pair of distinct
levels, exactly as under a uniform permutation. Each point is uniform (one level) and the
variance of the pixel mean, a sum over pairs of points, depends only on those two-level laws
per column (the columns' maps are independent): so it is that of uniform permutations, for
any integrand. The rows (points) of each array are shuffled alike, by an affine map of the
field GF(p²) (p ≤ 31: the pixel's variance is a sum over pairs of points, and the arrays' maps
are independent, so again it is that of uniform permutations), by Kensler's permutation above.
"""
from __future__ import annotations

import math

import numpy as np

from ..registry import register
from .base import Sampler, unit
from .field import shuffler
from .hashing import U32, combine, mix_scalar, mod_u32
from .jitter import jitter


def is_prime(n: int) -> bool:
    return n >= 2 and all(n % q for q in range(2, math.isqrt(n) + 1))


def relabel(level: np.ndarray, p: int, key: np.ndarray) -> np.ndarray:
    """The levels (m,) uint32 in [0, p) of a column under the affine map of each lane's key
    (m,) uint32: (a·level + b) mod p with a = 1 + key mod (p − 1), b = (key div (p − 1)) mod p.
    A bijection of [0, p) for prime p; (m,) uint32."""
    q = np.floor_divide(key, U32(p - 1))
    a = key - q * U32(p - 1)
    a += U32(1)
    a *= level                                   # a·level + b < p² ≤ 2^32 for p ≤ 2^16
    a += mod_u32(q, p)
    return mod_u32(a, p)


@register("sampler", "orthogonal")
class OrthogonalSampler(Sampler):
    """Orthogonal-array Latin hypercubes: every pair of dimensions stratified at once.

    Parameters:
    - sample_count (integer, 4): samples per pixel, rounded up to the square of a prime
    - seed (integer, 0): added to the render's seed
    - jitter (boolean, true): a uniform position inside each sub-stratum (else its centre)
    - strength (integer, 2): the array's strength; only 2 is supported
    """

    name = "orthogonal"
    defaults = {"jitter": True, "strength": 2}
    rounding_rule = "needs the square of a prime (Mitsuba rounds up to the next one)"

    @classmethod
    def round_count(cls, n):
        p = max(2, math.ceil(math.sqrt(n)))
        while not is_prime(p):
            p += 1
        return p * p

    def prepare(self):
        if int(self.strength) != 2:
            raise ValueError(f"the orthogonal sampler supports strength 2 only, got {self.strength}")
        self.p = math.isqrt(self.pattern_count)
        self.pairs = (self.p + 1) // 2     # column pairs per array
        # the rows' order per array: an affine map of the field GF(p²) (p ≤ 31), as good as a
        # uniform permutation for the pixel's variance; Kensler's above (field.py)
        self.shuffle = shuffler(self.p * self.p)

    def _columns(self, j, key, d):
        """The point's shuffled index digits and its column pair for draw d."""
        p = self.p
        block, c = divmod(d, self.pairs)
        kb = combine(key, mix_scalar(block, 0x71))
        i = self.shuffle(j, kb)
        a0 = i // p
        a1 = i - a0 * p
        col = lambda t: a1 if t == p else mod_u32(a0 + t * a1, p)
        return kb, col, 2 * c

    def _value(self, kb, level, partner, t, j, axis, out):
        """Column t's coordinate, written into out (m,) float32: its level's stratum, refined
        by the partner column's level and the jitter."""
        p = self.p
        kt = combine(kb, mix_scalar(t, 0x72))
        stratum = relabel(level, p, kt).astype(np.float32)
        sub = relabel(partner, p, combine(kt, 0x73)).astype(np.float32)
        # (stratum + (sub + jitter) / p) / p, step by step in place
        np.add(sub, jitter(self.jitter, kt, j, axis), out=out)
        out /= np.float32(p)
        out += stratum
        out /= np.float32(p)
        return out

    def sample_1d(self, j, key, d):
        kb, col, t = self._columns(j, key, d)
        return unit(self._value(kb, col(t), col(t + 1), t, j, 0, np.empty(j.shape, np.float32)))

    def sample_2d(self, j, key, d):
        kb, col, t = self._columns(j, key, d)
        # p = 2 has three columns: its only pair is (0, 1); odd p has (p + 1) / 2 full pairs.
        # The two columns are each other's partners: each level is computed once
        first, second = col(t), col(t + 1)
        out = np.empty((2,) + j.shape, np.float32)
        self._value(kb, first, second, t, j, 0, out[0])
        self._value(kb, second, first, t + 1, j, 1, out[1])
        return unit(out)

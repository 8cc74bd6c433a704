"""Mitsuba's `multijitter` sampler: correlated multi-jittered points (Kensler 2013).

A 2D draw puts one point in each cell of an rx × ry grid *and* one point in each of the N = rx·ry
thin columns and thin rows (an N-rooks pattern inside the grid): sample s sits in cell
(s mod rx, s div rx), and inside its cell at the sub-column given by a permutation of its row
and the sub-row given by a permutation of its column. Because every cell uses the same two
permutations ("correlated"), the projections on x and on y are stratified into N intervals.
1D draws are stratified into N intervals. Points are shuffled per pixel and dimension.
Mitsuba 3.9 rounds N to ⌊√N⌋ rows of ⌈N / ⌊√N⌋⌉ columns.
"""
from __future__ import annotations

import math

import numpy as np

from ..registry import register
from .base import Sampler, unit
from .field import FieldShuffle, shuffler
from .hashing import U32, combine, mix_scalar
from .jitter import jitter


def grid(n: int) -> tuple[int, int]:
    """(columns, rows) of Mitsuba's multi-jitter grid for n points."""
    rows = max(1, math.isqrt(n))
    return math.ceil(n / rows), rows


@register("sampler", "multijitter")
class MultijitterSampler(Sampler):
    """Correlated multi-jittered points: grid cells and N-rooks columns and rows at once.

    Parameters:
    - sample_count (integer, 4): samples per pixel, rounded up to ⌊√n⌋ full rows
    - seed (integer, 0): added to the render's seed
    - jitter (boolean, true): a uniform position inside each sub-stratum (else its centre)
    """

    name = "multijitter"
    defaults = {"jitter": True}
    rounding_rule = "needs a rows × columns sample count (Mitsuba rounds ⌊√n⌋ rows up to full)"

    @classmethod
    def round_count(cls, n):
        cols, rows = grid(n)
        return cols * rows

    def prepare(self):
        self.cols, self.rows = grid(self.pattern_count)
        # the orders of the N points and of the sub-strata: affine maps of a finite field where
        # the count is a prime power (field.py), Kensler's permutation elsewhere
        self.shuffle = shuffler(self.pattern_count)
        self.shuffle_x, self.shuffle_y = shuffler(self.cols), shuffler(self.rows)
        # two field maps take their parameters from one hash: the x map reads key mod
        # cols·(cols − 1), the y map the quotient (jointly uniform up to N²/2^32)
        self.maps_x = self.cols * (self.cols - 1) if all(
            isinstance(f, FieldShuffle) for f in (self.shuffle_x, self.shuffle_y)) else None

    def sample_1d(self, j, key, d):
        n = self.pattern_count
        kd = combine(key, mix_scalar(d, 0x61))
        stratum = self.shuffle(j, kd).astype(np.float32)
        return unit((stratum + jitter(self.jitter, kd, j, 0)) * np.float32(1 / n))

    def sample_2d(self, j, key, d):
        rx, ry = self.cols, self.rows
        kd = combine(key, mix_scalar(d, 0x62))
        s = self.shuffle(j, kd)
        # the cell: column s mod rx, row s div rx (x = s − y·rx: numpy's % is a slow division)
        y = s // rx
        x = s - y * rx
        # the sub-stratum inside the cell: the same permutation for every cell of a row/column
        kx = combine(kd, 0x63)
        ky = kx // self.maps_x if self.maps_x else combine(kd, 0x64)
        sx = self.shuffle_x(x, kx)
        sy = self.shuffle_y(y, ky)
        # thin column x·ry + sy(y) of N and thin row y·rx + sx(x), jittered: (stratum + u) / N
        u = np.empty((2, s.size), np.float32)
        x *= U32(ry)
        x += sy
        y *= U32(rx)
        y += sx
        u[0] = x
        u[1] = y
        u[0] += jitter(self.jitter, kd, j, 0)
        u[1] += jitter(self.jitter, kd, j, 1)
        u *= np.float32(1 / (rx * ry))
        return unit(u)

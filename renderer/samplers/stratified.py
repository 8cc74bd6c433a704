"""Mitsuba's `stratified` sampler: jittered strata, a fresh random order of them per dimension.

With N = r² points per pixel, a 1D draw puts exactly one point in each of the N intervals
[s/N, (s+1)/N) and a 2D draw one point in each cell of the r × r grid; which point gets which
stratum is a random permutation that differs per pixel and dimension (so dimensions are not
correlated with each other), and the position inside the stratum is uniform (`jitter`, default
on; without it the centre). The permutation is an affine map of the field GF(N) when N is a
prime power (as good as a uniform permutation for the variance, field.py), else Kensler's.
"""
from __future__ import annotations

import math

import numpy as np

from ..registry import register
from .base import Sampler, unit
from .field import shuffler
from .hashing import combine, mix_scalar
from .jitter import jitter


@register("sampler", "stratified")
class StratifiedSampler(Sampler):
    """Jittered strata, one per point, in a random order per pixel and dimension.

    Parameters:
    - sample_count (integer, 4): samples per pixel, rounded up to a square
    - seed (integer, 0): added to the render's seed
    - jitter (boolean, true): a uniform position inside each stratum (else its centre)
    """

    name = "stratified"
    defaults = {"jitter": True}
    rounding_rule = "needs a square sample count (Mitsuba rounds up to the next square)"

    @classmethod
    def round_count(cls, n):
        return math.ceil(math.sqrt(n)) ** 2

    def prepare(self):
        self.resolution = math.isqrt(self.pattern_count)
        # the order of the N strata (1D) or r × r cells (2D): an affine map of GF(N) when N is
        # a prime power (16, 64, 256, 9, 25 …), as good as a uniform permutation and cheaper
        # than Kensler's, which orders the others (field.py)
        self.shuffle = shuffler(self.pattern_count)

    def sample_1d(self, j, key, d):
        n = self.pattern_count
        kd = combine(key, mix_scalar(d, 0x51))
        # BEGIN EXERCISE ch03.stratification
        # point j gets stratum π(j) of the N intervals, and a uniform position inside it
        stratum = self.shuffle(j, kd).astype(np.float32)
        return unit((stratum + jitter(self.jitter, kd, j, 0)) * np.float32(1 / n))
        # END EXERCISE

    def sample_2d(self, j, key, d):
        r = self.resolution
        kd = combine(key, mix_scalar(d, 0x52))
        # BEGIN EXERCISE ch03.stratification
        # point j gets cell π(j) of the r × r grid (row π div r, column π mod r = π − row·r:
        # numpy's % divides slowly), uniform inside
        s = self.shuffle(j, kd)
        row = s // r
        cell = np.empty((2, s.size), np.float32)
        cell[0] = s - row * r
        cell[1] = row
        cell[0] += jitter(self.jitter, kd, j, 0)
        cell[1] += jitter(self.jitter, kd, j, 1)
        cell *= np.float32(1 / r)
        return unit(cell)
        # END EXERCISE

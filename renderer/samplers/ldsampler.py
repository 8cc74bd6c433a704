"""Mitsuba's `ldsampler`: one (0, 2)-sequence for every dimension, scrambled and shuffled
(Kollig and Keller 2002).

Every 2D draw takes the first N points of van der Corput × Sobol (a (0, log2 N, 2)-net),
XORed with a random digital shift, in an order that a per-dimension permutation of the point index
shuffles (an affine map of the field GF(N) for N ≤ 1024, which gives every pair of points the
law of a uniform permutation, field.py; Kensler's hashed permutation above); a 1D draw takes
van der Corput alone. The shuffle is what keeps dimensions apart:
without it every bounce would reuse the same point. Inside its stratum each coordinate sits at
the shift's offset, with no further jitter.
Mitsuba draws one shift per pixel for all dimensions; then two dimensions of a sample share their
offset inside the stratum (x − y is a multiple of 1/N), which correlates them below the stratum
size and biases integrands that depend on both. We draw a shift per pixel *and dimension*.
Mitsuba rounds N up to a power of two that is also a square (4, 16, 64, 256, …).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import Sampler
from .field import shuffler
from .hashing import U32, combine, mix_scalar, to_unit_float_into
from .sequences import sobol_second, van_der_corput


@register("sampler", "ldsampler")
class LowDiscrepancySampler(Sampler):
    """A scrambled and shuffled (0, 2)-sequence in every pair of dimensions.

    Parameters:
    - sample_count (integer, 4): samples per pixel, rounded up to a power of 4
    - seed (integer, 0): added to the render's seed
    """

    name = "ldsampler"
    rounding_rule = "needs a power of two that is a square (Mitsuba rounds up to 4, 16, 64, 256, …)"

    @classmethod
    def round_count(cls, n):
        k = 4
        while k < n:
            k *= 4
        return k

    def prepare(self):
        idx = np.arange(self.pattern_count, dtype=U32)
        self.vdc = van_der_corput(idx)
        self.sobol = sobol_second(idx)
        # the point order per dimension: an affine map of the field GF(N) (N = 4^k up to 1024),
        # as good as a uniform permutation for the pixel's variance and cheaper than Kensler's,
        # which orders larger counts (field.py)
        self.shuffle = shuffler(self.pattern_count)

    def sample_1d(self, j, key, d, out=None):
        """(m,) float32, written into out when given."""
        kd = combine(key, mix_scalar(d, 0x81))
        i = self.shuffle(j, kd)
        out = np.empty(kd.shape, np.float32) if out is None else out
        return to_unit_float_into(self._shifted(self.vdc, i, combine(kd, 0x82)), out)

    def sample_2d(self, j, key, d, out=None):
        """(2, m) float32, written into out when given."""
        kd = combine(key, mix_scalar(d, 0x81))
        i = self.shuffle(j, kd)
        out = np.empty((2,) + kd.shape, np.float32) if out is None else out
        to_unit_float_into(self._shifted(self.vdc, i, combine(kd, 0x83)), out[0])
        to_unit_float_into(self._shifted(self.sobol, i, combine(kd, 0x84)), out[1])
        return out

    def sample_1d_2d(self, j, key, d, out):
        """Dimension d's 1D draw and dimension d + 1's 2D draw written into out's rows (3, m)."""
        self.sample_1d(j, key, d, out[0])
        self.sample_2d(j, key, d + 1, out[1:])
        return out

    @staticmethod
    def _shifted(table, i, shift):
        """Point i of a table XORed with the digital shift (the shift's array is overwritten);
        i < N, the table's size, so the gather needs no bounds check. Its float (the top 24
        bits, `to_unit_float_into`) is at most 1 − 2^−24: no clamp below 1 is needed."""
        shift ^= np.take(table, i, mode="clip")
        return shift

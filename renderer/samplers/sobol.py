"""Our default: the (0, 2)-sequence with Owen scrambling and per-dimension padding ("sobol").

Each draw (dimension) d of a pixel's randomisation takes the first N points of van der Corput ×
Sobol, shuffles their order with a nested scramble of the index (so that every prefix of 2^k
points is still a net) and Owen-scrambles each coordinate, with keys hashed from (pixel,
randomisation, d). Owen scrambling makes every point uniform on [0, 1)², keeps the net's
stratification in every dyadic box, and randomises the rest of each point; a separate key per
dimension (padding) leaves different dimensions independent of each other.

Keys. One hash per (pixel, randomisation, dimension) gives the draw's key kd; the index scramble
uses kd itself, the x and y scrambles kd rotated left by 16 and 8 bits (one pass each instead of
three more hashes). Burley's scramble adds its key and multiplies by the key's top half, so a
rotation hands each of them other bits of kd; tested: every point of a draw is uniform on the
square over pixels, jointly in x and y (tests/machinery/test_sampler_hashing.py). Keys hashed
from kd XOR a small salt (0x93, 0x94) failed that test at 4 and 16 points, as does any fixed
XOR of kd (its pairs of keys differ by one pattern).
Owen-scrambled nets converge at O(N^-3/2) in variance for smooth 2D integrands and are never
much worse than independent sampling; any N is allowed (powers of two are best).
Burley, "Practical hash-based Owen scrambling" (JCGT 2020).

The variance of one randomisation. Bit b of the shuffled index s depends only on the bits of j
at b and above, so the aligned blocks of j, [g·L, (g + 1)·L) with L = 2^(k−2) (k = ⌈log2 N⌉),
map onto aligned blocks of s: in every draw each block is itself an Owen-scrambled (0, k−2, 2)-net
of L points, with an unbiased mean, and the four blocks tile the full net. The film keeps the
four block means apart (`variance_groups` = 4, `group_block` = L) and estimates the variance of
the pixel mean from their spread, as it would from four randomisations of L points. That is the
variance of four *independent* nets of L points, and the full net of 4L points does better
whenever its variance falls at least as fast as 1/N from L to 4L points (for Owen-scrambled nets
it falls as N^−3/2 across a discontinuity, faster where the integrand is smooth; not a theorem
for every integrand, so the chapter 3 tests measure it): the estimate is then conservative,
about 4^{1/2} = 2 times the true variance at N^−3/2 (1.4–2.5× measured), while the image has
the error of one net of N points.
"""
from __future__ import annotations

import numpy as np

from .base import Sampler
from .hashing import (U32, combine, mix_scalar, reverse_bits, reverse_bits_inplace,
                      scramble_reversed_inplace, to_unit_float_into)
from .sequences import sobol_second


class SobolSampler(Sampler):
    """Owen-scrambled, padded (0, 2)-sequence; ours, not a Mitsuba plugin (so a scene file cannot
    name it: choose it with `--sampler sobol` or `render(sampler="sobol")`).

    Parameters:
    - sample_count (integer, 4): samples per pixel (any; powers of two are best)
    - seed (integer, 0): added to the render's seed
    """

    name = "sobol"
    #: one randomisation: its variance comes from the blocks of the sequence (module docstring)
    default_randomizations = 1

    def to_mitsuba(self) -> dict:
        # Mitsuba has no Owen-scrambled Sobol sampler: its closest is ldsampler
        return {"type": "ldsampler", "sample_count": self.sample_count, "seed": self.seed}

    def prepare(self):
        self.bits = max(int(self.pattern_count - 1).bit_length(), 0)
        k = self.bits
        # tables indexed by u, the top k bits of the scrambled *reversed* index: the index is
        # s = reverse_k(u), and each table holds its coordinate bit-reversed (the domain in which
        # the scramble works), so that a draw needs no bit reversal before the last one
        u = np.arange(1 << k, dtype=U32)
        s = reverse_bits(u) >> U32(32 - k) if k else u
        self.x_rev = s.astype(U32)                      # reverse(van der Corput(s)) = s
        self.y_rev = reverse_bits(sobol_second(s))
        # both tables side by side: a 2D draw gathers its two coordinates in one call
        self.xy_rev = np.stack([self.x_rev, self.y_rev])
        self.j_shift = U32(32 - k) if k else None
        # the 32-bit reversal of every point index j < 2^k (a gather is cheaper than reversing)
        self.j_rev = reverse_bits(np.arange(1 << k, dtype=U32))
        if self.randomizations == 1:
            # aligned blocks of 2^(k−2) points of the sequence (single points for N ≤ 4)
            self.group_block = 1 << max(k - 2, 0)
            self.variance_groups = -(-self.pattern_count // self.group_block)

    def _index(self, j, kd):
        """u (m,): the point's shuffled index, as the top bits of a nested scramble of j (with
        the draw's key kd itself)."""
        if self.j_shift is None:
            return np.zeros(j.shape, U32)
        j_rev = (np.take(self.j_rev, j, mode="clip") if j.size and int(j.max()) < self.j_rev.size
                 else reverse_bits(j))
        u = scramble_reversed_inplace(j_rev, kd)
        u >>= self.j_shift
        return u

    @staticmethod
    def _coordinates(v, keys, out):
        """Owen-scramble the gathered reversed coordinates v with their keys (both of out's
        shape, uint32, overwritten) and write them to out as float32 in [0, 1)."""
        scramble_reversed_inplace(v, keys)
        return to_unit_float_into(reverse_bits_inplace(v), out)

    def sample_1d(self, j, key, d, out=None):
        """(m,) float32, written into out when given."""
        kd = combine(key, mix_scalar(d, 0x90))
        u = self._index(j, kd)
        out = np.empty(kd.shape, np.float32) if out is None else out
        # u < 2^k, the table's size: no bounds check needed
        return self._coordinates(np.take(self.x_rev, u, mode="clip"), rotated(kd, X_TURN), out)

    def sample_2d(self, j, key, d, out=None):
        """(2, m) float32, written into out when given."""
        kd = combine(key, mix_scalar(d, 0x90))
        u = self._index(j, kd)
        out = np.empty((2,) + kd.shape, np.float32) if out is None else out
        # one coordinate at a time: a chunk's arrays stay in the processor's cache
        for row, turn in ((0, X_TURN), (1, Y_TURN)):
            self._coordinates(np.take(self.xy_rev[row], u, mode="clip"), rotated(kd, turn), out[row])
        return out

    def sample_1d_2d(self, j, key, d, out):
        """Dimension d's 1D draw and dimension d + 1's 2D draw written into out's rows (3, m)."""
        self.sample_1d(j, key, d, out[0])
        self.sample_2d(j, key, d + 1, out[1:])
        return out


#: the coordinates' keys are the draw's key rotated left by these many bits (module docstring)
X_TURN, Y_TURN = 16, 8


def rotated(key: np.ndarray, turn: int) -> np.ndarray:
    """(m,) uint32: key rotated left by `turn` bits (a new array)."""
    out = np.left_shift(key, U32(turn))
    out |= np.right_shift(key, U32(32 - turn))
    return out

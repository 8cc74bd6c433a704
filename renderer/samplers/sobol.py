"""Our default: the (0, 2)-sequence with Owen scrambling and per-dimension padding ("sobol").

Each draw (dimension) d of a pixel's randomisation takes the first N points of van der Corput ×
Sobol, shuffles their order with a nested scramble of the index (so that every prefix of 2^k
points is still a net) and Owen-scrambles each coordinate, with keys hashed from (pixel,
randomisation, d). Owen scrambling makes every point uniform on [0, 1)², keeps the net's
stratification in every dyadic box, and randomises the rest of each point; a separate key per
dimension (padding) leaves different dimensions independent of each other.
Owen-scrambled nets converge at O(N^-3/2) in variance for smooth 2D integrands and are never
much worse than independent sampling; any N is allowed (powers of two are best).
Burley, "Practical hash-based Owen scrambling" (JCGT 2020).
"""
from __future__ import annotations

import numpy as np

from .base import Sampler, unit
from .hashing import U32, combine, mix_scalar, owen_scramble, shuffle_index, to_unit_float
from .sequences import sobol_second, van_der_corput


class SobolSampler(Sampler):
    """Owen-scrambled, padded (0, 2)-sequence; ours, not a Mitsuba plugin (so a scene file cannot
    name it: choose it with `--sampler sobol` or `render(sampler="sobol")`).

    Parameters:
    - sample_count (integer, 4): samples per pixel (any; powers of two are best)
    - seed (integer, 0): added to the render's seed
    """

    name = "sobol"
    #: four randomisations: the variance layer of a default render is an honest estimate
    default_randomizations = 4

    def to_mitsuba(self) -> dict:
        # Mitsuba has no Owen-scrambled Sobol sampler: its closest is ldsampler
        return {"type": "ldsampler", "sample_count": self.sample_count, "seed": self.seed}

    def prepare(self):
        self.bits = max(int(self.pattern_count - 1).bit_length(), 0)
        idx = np.arange(1 << self.bits, dtype=U32)
        self.vdc = van_der_corput(idx)
        self.sobol = sobol_second(idx)

    def _index(self, j, kd):
        return shuffle_index(j, self.bits, combine(kd, 0x91))

    def sample_1d(self, j, key, d):
        kd = combine(key, mix_scalar(d, 0x90))
        s = self._index(j, kd)
        return unit(to_unit_float(owen_scramble(np.take(self.vdc, s), combine(kd, 0x92))))

    def sample_2d(self, j, key, d):
        kd = combine(key, mix_scalar(d, 0x90))
        s = self._index(j, kd)
        return unit(np.stack([
            to_unit_float(owen_scramble(np.take(self.vdc, s), combine(kd, 0x93))),
            to_unit_float(owen_scramble(np.take(self.sobol, s), combine(kd, 0x94)))]))

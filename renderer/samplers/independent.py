"""Mitsuba's `independent` sampler: every number independent and uniform on [0, 1).

The numbers come from the chunk's numpy Generator in the order they are asked for, exactly as the
renderer drew them before it had samplers, so its images are unchanged bit for bit.
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import IndependentStream, Sampler


@register("sampler", "independent")
class IndependentSampler(Sampler):
    """Independent uniform samples (Mitsuba's default): any sample count, per-sample variance.

    Parameters:
    - sample_count (integer, 4): samples per pixel
    - seed (integer, 0): added to the render's seed
    """

    name = "independent"
    correlated = False

    def stream(self, sample_index, n_pixels, seed, rng=None):
        if rng is None:
            raise ValueError("the independent sampler draws from the chunk's Generator; pass rng")
        sample_index = np.asarray(sample_index, np.int64)
        k = sample_index // n_pixels
        # i mod P as i − (i div P)·P, and likewise mod K (the indices are never negative):
        # numpy's % on int64 is about eight times slower than the division and the product
        K = self.randomizations
        return IndependentStream(rng, sample_index.size, sample_index - k * n_pixels,
                                 k - (k // K) * K)

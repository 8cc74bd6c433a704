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
from .hashing import combine, mix_scalar, permute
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

    def sample_1d(self, j, key, d):
        n = self.pattern_count
        kd = combine(key, mix_scalar(d, 0x61))
        stratum = permute(j, n, kd).astype(np.float32)
        return unit((stratum + jitter(self.jitter, kd, j, 0)) * np.float32(1 / n))

    def sample_2d(self, j, key, d):
        rx, ry = self.cols, self.rows
        kd = combine(key, mix_scalar(d, 0x62))
        s = permute(j, rx * ry, kd)
        # the cell: column s mod rx, row s div rx (x = s − y·rx: numpy's % is a slow division)
        y = s // rx
        x = s - y * rx
        # the sub-stratum inside the cell: the same permutation for every cell of a row/column
        sx = permute(x, rx, combine(kd, 0x63))
        sy = permute(y, ry, combine(kd, 0x64))
        u = np.empty((2, s.size), np.float32)
        u[0] = _in_cell(x, sy, jitter(self.jitter, kd, j, 0), rx, ry)
        u[1] = _in_cell(y, sx, jitter(self.jitter, kd, j, 1), ry, rx)
        return unit(u)


def _in_cell(cell, sub, jit, cells, subs):
    """(cell + (sub + jit) / subs) / cells in float64 (the integer strata with a float32 jitter
    promote to it), in place on one temporary: (m,) float64."""
    t = sub.astype(np.float64)
    t += jit
    t /= subs
    t += cell
    t /= cells
    return t

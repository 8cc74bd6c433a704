"""Sampling a grid of bilinear patches in proportion to their value (a texture's or an
environment map's luminance).

The domain is a grid of ny × nx cells; cell (j, i) carries a bilinear function with corner
values c00, c10 (its first row, left and right) and c01, c11 (its second row). A bilinear
function's integral over its cell is the mean of its corners, c̄, so we choose a cell with
probability c̄ / Σ c̄ and then a point (fx, fy) ∈ [0, 1)² inside it with density bilinear / c̄:
fy from the marginal, which is linear between (c00 + c10)/2 and (c01 + c11)/2, then fx from
the conditional, linear between the two values of that row. The density per unit of the
grid's own (x, y) ∈ [0, 1)² is then

    p(x, y) = bilinear(fx, fy) · nx · ny / Σ c̄,

so it is exactly proportional to the interpolated value. Piecewise-constant grids are the
special case of four equal corners (inside the cell the point is then uniform).
"""
from __future__ import annotations

import numpy as np


def sample_linear(u: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x ∈ [0, 1] with density ∝ (1 − x)·a + x·b (a, b ≥ 0), from uniform u (any shape):
    the inverse of the quadratic CDF, written so that a ≈ b loses no digits (x = u at a = b,
    and where a = b = 0 too)."""
    u, a, b = (np.asarray(z, np.float64) for z in (u, a, b))
    root = np.sqrt((1 - u) * a * a + u * b * b)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = u * (a + b) / (a + root)
    return np.clip(np.where(a + b > 0, x, u), 0.0, 1.0)


def bilinear(c00, c10, c01, c11, fx, fy):
    """The bilinear function with those corners at (fx, fy) (broadcasting)."""
    return (1 - fy) * ((1 - fx) * c00 + fx * c10) + fy * ((1 - fx) * c01 + fx * c11)


class PatchDistribution:
    """Cells with bilinear values, sampled in proportion to them (see the module docstring).

    corners: (4, ny, nx) float64, non-negative: c00, c10, c01, c11 of every cell.
    """

    def __init__(self, corners: np.ndarray):
        c = np.asarray(corners, np.float64)
        if c.ndim != 3 or c.shape[0] != 4 or np.any(c < 0) or not np.all(np.isfinite(c)):
            raise ValueError("a patch distribution needs finite non-negative corners (4, ny, nx)")
        self.corners = c
        self.ny, self.nx = c.shape[1:]
        mass = c.mean(0).ravel()
        self.total = float(mass.sum())
        #: True when every cell is black: nothing can be sampled (the density is 0 everywhere)
        self.black = not self.total > 0
        self._cdf = np.cumsum(mass)
        if not self.black:
            self._cdf /= self._cdf[-1]

    def sample(self, u2: np.ndarray):
        """Cells and points in them for uniform numbers u2 (2, n): (j, i) (n,) int64, (fx, fy)
        (n,) float64 in [0, 1), and the density (n,) float64 per unit of the grid's (x, y)."""
        u2 = np.asarray(u2, np.float64)
        cell = np.minimum(np.searchsorted(self._cdf, u2[0], side="right"), self._cdf.size - 1)
        lo = np.where(cell > 0, self._cdf[np.maximum(cell - 1, 0)], 0.0)
        width = self._cdf[cell] - lo
        # the choice's leftover of u2[0], rescaled to [0, 1), places fx
        with np.errstate(divide="ignore", invalid="ignore"):
            ux = np.clip(np.where(width > 0, (u2[0] - lo) / width, 0.5), 0.0, 1.0)
        j, i = np.divmod(cell, self.nx)
        c00, c10, c01, c11 = self.corners[:, j, i]
        fy = sample_linear(u2[1], 0.5 * (c00 + c10), 0.5 * (c01 + c11))
        fx = sample_linear(ux, (1 - fy) * c00 + fy * c01, (1 - fy) * c10 + fy * c11)
        below = 1.0 - 2.0 ** -40
        fx, fy = np.minimum(fx, below), np.minimum(fy, below)
        return j, i, fx, fy, self.density(j, i, fx, fy)

    def density(self, j, i, fx, fy) -> np.ndarray:
        """The density (n,) float64 per unit of the grid's (x, y) at (fx, fy) in cells (j, i)."""
        if self.black:
            return np.zeros(np.shape(fx))
        c00, c10, c01, c11 = self.corners[:, j, i]
        return bilinear(c00, c10, c01, c11, fx, fy) * (self.nx * self.ny / self.total)

"""What the tent and gaussian reconstruction filters share: a separable filter f(x)·f(y) of
finite radius, and drawing film positions from it (filter importance sampling).

Mitsuba draws each camera sample uniformly inside a pixel and *splats* it into every pixel
within the filter radius with weight f(x − p); a pixel is Σ f·L / Σ f. We draw, for each pixel,
samples whose offset from the pixel centre has the density f(x)·f(y) / ∫∫f (restricted to the
film, as Mitsuba's samples never leave it) and average them with weight 1. Both estimate

    I(p) = ∫_film f(x − p) L(x) dx / ∫_film f(x − p) dx,

Mitsuba's as a ratio (consistent), ours exactly (unbiased per sample). Each of our samples
belongs to one pixel, so pixels stay independent and the film's per-pixel variance of the mean
stays honest; splatted pixels share samples and are correlated with their neighbours.
"""
from __future__ import annotations

import numpy as np

#: a guard on the rejection loops (never reached: the acceptance rate is above 1/4)
MAX_ROUNDS = 200


#: points of the tabulated cumulative distribution over [−radius, radius]
TABLE = 8193


class SeparableFilter:
    """Base class: `radius` in pixels and `eval(x)` the 1-D profile (x in pixels). Offsets are
    drawn by inverting the profile's cumulative distribution, tabulated on TABLE points
    (piecewise linear: the density is exact to the table's spacing, radius/4096 pixel)."""

    radius = 0.5

    def eval(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _table(self):
        table = getattr(self, "_cdf_table", None)
        if table is None:
            x = np.linspace(-self.radius, self.radius, TABLE)
            f = self.eval(x)
            cdf = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))])
            table = self._cdf_table = (x, cdf / cdf[-1])
        return table

    def sample_offsets(self, u: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Offsets (n,) float64 from the pixel centre with density ∝ f(x) on [lo, hi] (n,) (the
        part of the support inside the film), from uniform numbers u (n,)."""
        x, cdf = self._table()
        a = np.interp(lo, x, cdf)
        b = np.interp(hi, x, cdf)
        return np.interp(a + np.asarray(u, np.float64) * (b - a), cdf, x)

    def film_positions(self, u: np.ndarray, columns: np.ndarray, rows: np.ndarray, width: int,
                       height: int):
        """Film positions (2, n) float32 in [0, 1]² for pixels at (columns, rows) (n,), from the
        sample's uniform numbers u (2, n)."""
        cx, cy = columns + 0.5, rows + 0.5
        x = cx + self.sample_offsets(u[0], -cx, width - cx)
        y = cy + self.sample_offsets(u[1], -cy, height - cy)
        return np.stack([x / width, y / height]).astype(np.float32)

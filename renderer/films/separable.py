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


class SeparableFilter:
    """Base class: `radius` in pixels, `eval(x)` the 1-D profile (x in pixels), and
    `propose(rng, n)` offsets from a density that dominates the profile, with
    `accept_probability(x)` turning them into samples of the profile itself."""

    radius = 0.5

    def eval(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def propose(self, rng: np.random.Generator, n: int) -> np.ndarray:
        raise NotImplementedError

    def accept_probability(self, x: np.ndarray) -> np.ndarray:
        return np.ones_like(x)

    def sample_offsets(self, rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Offsets (n,) float64 from the pixel centre with density ∝ f(x) on [lo, hi] (n,)
        (the part of the filter's support inside the film), by rejection."""
        n = lo.shape[0]
        out = np.zeros(n)
        todo = np.arange(n)
        for _ in range(MAX_ROUNDS):
            if todo.size == 0:
                return out
            x = self.propose(rng, todo.size)
            ok = (x >= lo[todo]) & (x <= hi[todo]) & (rng.random(todo.size) < self.accept_probability(x))
            out[todo[ok]] = x[ok]
            todo = todo[~ok]
        raise RuntimeError(f"{type(self).__name__}: filter sampling did not converge")

    def film_positions(self, rng, columns: np.ndarray, rows: np.ndarray, width: int, height: int):
        """Film positions (2, n) float32 in [0, 1]² for pixels at (columns, rows) (n,)."""
        cx, cy = columns + 0.5, rows + 0.5
        x = cx + self.sample_offsets(rng, -cx, width - cx)
        y = cy + self.sample_offsets(rng, -cy, height - cy)
        return np.stack([x / width, y / height]).astype(np.float32)

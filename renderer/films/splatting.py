"""Splatting: a value that lands at a film position, spread over the pixels its filter covers.

The camera's estimators (films/separable.py) draw each pixel's samples from its own filter; a
particle tracer cannot: its light paths land wherever the scene sends them. A pixel's value is

    I_j = ∫_film h_j(x) L(x) dx,    h_j(x) = f(x − c_j) / ∫_film f(x' − c_j) dx',

the pixel's filter f around its centre c_j, normalised over the film (what our camera samples
estimate: a filter cut off by the film's edge is renormalised, as in separable.py). A value v
that lands at x with a density p(x) per unit film area (pixels) is one sample of I_j for every
pixel j at once: it adds v·h_j(x)/p(x) to each — the weights here, which the caller multiplies
by its v/p. For the box filter h_j is 1 inside pixel j; a separable filter's h_j is the
product of the x and y profiles, each divided by its mass inside the film.

Mitsuba's particle tracer normalises each splat's weights to sum to 1 over the pixels it
touches instead; for the box filter the two agree, for the tent and the gaussian the images
differ by the filter's ripple (a percent or so where the radiance changes within the filter).
"""
from __future__ import annotations

import numpy as np

from .box import BoxFilter


def _profile_mass(rfilter, centres: np.ndarray, size: int) -> np.ndarray:
    """∫ f over the film [0, size] around each pixel centre (n,), in units of ∫ f over the
    filter's whole support (the tabulated cumulative distribution of separable.py)."""
    x, cdf = rfilter._table()
    return np.interp(size - centres, x, cdf) - np.interp(-centres, x, cdf)


def _profile_integral(rfilter) -> float:
    """∫ f over the filter's support (the normaliser of separable.py's density)."""
    x = np.linspace(-rfilter.radius, rfilter.radius, 8193)
    f = rfilter.eval(x)
    return float((0.5 * (f[1:] + f[:-1]) * np.diff(x)).sum())


class Splatter:
    """The splat weights of one film: its full size, its crop window and its rfilter."""

    def __init__(self, film_width: int, film_height: int, crop: tuple, rfilter):
        self.W, self.H = int(film_width), int(film_height)
        self.crop_x, self.crop_y, self.width, self.height = (int(c) for c in crop)
        self.rfilter = rfilter
        self.box = rfilter is None or isinstance(rfilter, BoxFilter)
        if not self.box:
            r = float(rfilter.radius)
            self.taps = int(np.ceil(2 * r)) + 1
            z = _profile_integral(rfilter)
            # 1 / (∫f · mass inside the film) per column and per row of the whole film
            self.col_norm = 1.0 / (z * _profile_mass(rfilter, np.arange(self.W) + 0.5, self.W))
            self.row_norm = 1.0 / (z * _profile_mass(rfilter, np.arange(self.H) + 0.5, self.H))

    def weights(self, fx: np.ndarray, fy: np.ndarray):
        """The pixels of the image (the crop window) that splats at film positions (fx, fy)
        (m,) (pixels of the whole film; negative: nowhere) reach, with their weights h_j.

        Returns (which (k,) positions into the m splats, pixel (k,) flat pixel indices of the
        image, row-major, weight (k,) float64)."""
        fx = np.asarray(fx, np.float64)
        fy = np.asarray(fy, np.float64)
        if self.box:
            col = np.minimum(np.floor(fx), self.W - 1).astype(np.int64)
            row = np.minimum(np.floor(fy), self.H - 1).astype(np.int64)
            which = np.arange(fx.size)
            weight = np.ones(fx.size)
        else:
            r = float(self.rfilter.radius)
            k = np.arange(self.taps)
            # the columns whose centre c + ½ lies within the radius, first one at c0
            col = np.ceil(fx - 0.5 - r).astype(np.int64)[None] + k[:, None]        # (K, m)
            row = np.ceil(fy - 0.5 - r).astype(np.int64)[None] + k[:, None]
            on_x = (col >= 0) & (col < self.W)
            on_y = (row >= 0) & (row < self.H)
            wx = np.where(on_x, self.rfilter.eval(col + 0.5 - fx[None]) *
                          self.col_norm[np.clip(col, 0, self.W - 1)], 0.0)
            wy = np.where(on_y, self.rfilter.eval(row + 0.5 - fy[None]) *
                          self.row_norm[np.clip(row, 0, self.H - 1)], 0.0)
            K, m = col.shape
            weight = (wy[:, None, :] * wx[None, :, :]).reshape(K * K, m)
            col = np.broadcast_to(col[None], (K, K, m)).reshape(K * K, m)
            row = np.broadcast_to(row[:, None], (K, K, m)).reshape(K * K, m)
            which = np.broadcast_to(np.arange(m)[None], (K * K, m)).reshape(-1)
            col, row, weight = col.reshape(-1), row.reshape(-1), weight.reshape(-1)
        # the crop window is the image
        c, rr = col - self.crop_x, row - self.crop_y
        inside = (c >= 0) & (c < self.width) & (rr >= 0) & (rr < self.height) & (weight > 0)
        inside &= (fx >= 0)[which] & (fy >= 0)[which]
        keep = np.flatnonzero(inside)
        return which[keep], (rr * self.width + c)[keep], weight[keep]

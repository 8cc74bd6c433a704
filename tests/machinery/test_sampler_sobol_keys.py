"""sobol's keys: each point of a 2D draw is uniform on the unit square, jointly in x and y.

An Owen-scrambled net gives every one of its points the uniform law on [0, 1)² (Owen 1995), and
the x and y scrambles are meant to be independent. Over pixels (independent keys), the j-th
point of a draw must therefore be uniform on the square: a χ² test of its counts on a G × G grid
has a closed-form null (χ² with G² − 1 degrees of freedom). The scrambles' keys are all derived
from one hash per (pixel, dimension), so this is where a derivation that ties the x and y
scrambles together shows: the marginals stay uniform, the joint law does not. (Keys hashed from
the draw's key XOR small salts failed here at 4 and 16 points per pixel; a fixed XOR of the key
fails at 16 × 16 cells.)

Family: 3 sample counts × 3 draws × 4 points, α = 0.01 with a Šidák correction, seed 31,
2^16 pixels, G = 16 (256 cells, 256 expected counts each).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from renderer.samplers import make_sampler
from renderer.verify import sidak

COUNTS = [4, 16, 64]
DRAWS = 3
POINTS = 4
ALPHA = sidak(0.01, len(COUNTS) * DRAWS * POINTS)
PIXELS = 1 << 16
GRID = 16


@pytest.mark.parametrize("n", COUNTS)
def test_every_point_of_a_sobol_draw_is_jointly_uniform_over_pixels(n):
    s = make_sampler("sobol", n)
    st = s.stream(np.arange(PIXELS * n), PIXELS, 31)
    for d in range(DRAWS):
        u = st.next_2d()
        x, y = (c.reshape(n, PIXELS) for c in u)
        for j in sorted({0, 1, n // 2, n - 1}):
            cell = (x[j] * GRID).astype(np.int64) * GRID + (y[j] * GRID).astype(np.int64)
            counts = np.bincount(cell, minlength=GRID * GRID)
            p = stats.chisquare(counts).pvalue
            assert p > ALPHA, (
                f"sobol ({n} spp), draw {d}, point {j}: not uniform on the square over "
                f"{PIXELS} pixels (χ² p = {p:.2e} < {ALPHA:.1e}; the x and y scrambles' keys "
                f"are tied?)")

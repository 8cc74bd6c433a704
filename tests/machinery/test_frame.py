"""The shading frame's change of basis: to_local gives the dot products with s, t, n exactly as
`(v * s).sum(0)` adds them (the same floats, so images do not change with its implementation)."""
from __future__ import annotations

import numpy as np

from renderer.frame import coordinate_system, to_local, to_world


def test_to_local_is_the_three_dot_products_bit_for_bit():
    rng = np.random.default_rng(3)
    v, s, t, n = (rng.standard_normal((3, 5000)).astype(np.float32) for _ in range(4))
    expected = np.stack([(v * s).sum(0), (v * t).sum(0), (v * n).sum(0)])
    local = to_local(v, s, t, n)
    assert local.dtype == np.float32
    assert np.array_equal(local.view(np.int32), expected.view(np.int32))
    # one direction against many frames broadcasts; a single (3,) vector stays (3,)
    np.testing.assert_array_equal(to_local(v[:, :1], s, t, n), np.stack([(v[:, :1] * a).sum(0) for a in (s, t, n)]))
    assert to_local(v[:, 0], s[:, 0], t[:, 0], n[:, 0]).shape == (3,)


def test_to_local_and_to_world_are_inverse_in_an_orthonormal_frame():
    rng = np.random.default_rng(4)
    n = rng.standard_normal((3, 1000)).astype(np.float32)
    n /= np.sqrt((n * n).sum(0))
    s, t = coordinate_system(n)
    v = rng.standard_normal((3, 1000)).astype(np.float32)
    local = to_local(v, s, t, n)
    np.testing.assert_allclose(local[2], (v * n).sum(0), rtol=1e-6)
    np.testing.assert_allclose(to_world(local, s, t, n), v, rtol=1e-4, atol=1e-5)

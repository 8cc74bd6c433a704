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


def test_to_world_is_the_weighted_sum_of_the_frame_bit_for_bit():
    rng = np.random.default_rng(5)
    v, s, t, n = (rng.standard_normal((3, 5000)).astype(np.float32) for _ in range(4))
    expected = s * v[0] + t * v[1] + n * v[2]
    world = to_world(v, s, t, n)
    assert world.dtype == np.float32
    assert np.array_equal(world.view(np.int32), expected.view(np.int32))
    # one local direction in many frames, one frame for many directions, and (3,) vectors
    for args in ((v[:, :1], s, t, n), (v, s[:, :1], t[:, :1], n[:, :1])):
        a, b, c, d = args
        assert np.array_equal(to_world(*args), b * a[0] + c * a[1] + d * a[2])
    np.testing.assert_array_equal(to_world(v[:, 0], s[:, 0], t[:, 0], n[:, 0]),
                                  s[:, 0] * v[0, 0] + t[:, 0] * v[1, 0] + n[:, 0] * v[2, 0])

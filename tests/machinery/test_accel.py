"""Embree ray queries on (3, n) batches: hits, misses, occlusion, input checks, the origin offset."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.accel import Accel, barycentric_error, spawn_origin, step_one_float


@pytest.fixture(scope="module")
def quad():
    """The square [-1, 1]² in the plane z = 0, as two triangles."""
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    f = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    return Accel(v, f)


def test_hits_and_misses(quad):
    rng = np.random.default_rng(1)
    n = 10_000
    xy = rng.uniform(-2, 2, (2, n))
    o = np.vstack([xy, np.full(n, 3.0)]).astype(np.float32)
    d = np.tile(np.array([[0], [0], [-1]], np.float32), n)
    hit = quad.intersect(o, d)
    inside = (np.abs(xy) < 1).all(0)
    edge = (np.abs(np.abs(xy) - 1) < 1e-5).any(0)
    assert np.array_equal(hit.valid[~edge], inside[~edge])
    np.testing.assert_allclose(hit.t[hit.valid], 3.0, rtol=1e-6)
    assert (hit.prim[~hit.valid] == -1).all()
    # barycentrics reproduce the hit point
    p0 = np.array([[-1, -1, 0]], np.float32).T
    e = {0: (np.array([2, 0, 0]), np.array([2, 2, 0])), 1: (np.array([2, 2, 0]), np.array([0, 2, 0]))}
    for prim, (e1, e2) in e.items():
        sel = hit.prim == prim
        p = p0 + e1[:, None] * hit.u[sel] + e2[:, None] * hit.v[sel]
        np.testing.assert_allclose(p[:2], xy[:, sel], atol=1e-5)


def test_occluded_respects_t_max(quad):
    o = np.array([[0, 0], [0, 0], [2, 2]], np.float32)
    d = np.array([[0, 0], [0, 0], [-1, -1]], np.float32)
    blocked = quad.occluded(o, d, np.array([1.5, 2.5], np.float32))
    assert blocked.tolist() == [False, True]


def test_shape_checks(quad):
    o = np.zeros((3, 4), np.float32)
    with pytest.raises(ValueError, match=r"\(3, n\)"):
        quad.intersect(o.T, o.T)
    with pytest.raises(ValueError, match="expected 4"):
        quad.intersect(o, np.zeros((3, 5), np.float32))
    with pytest.raises(ValueError, match="t_max"):
        quad.occluded(o, o, np.ones(3))


def test_empty_batch(quad):
    hit = quad.intersect(np.zeros((3, 0), np.float32), np.zeros((3, 0), np.float32))
    assert hit.valid.size == 0


def test_spawn_offset_prevents_self_hits(quad):
    """Rays leaving the surface do not re-hit it; without the offset many would."""
    rng = np.random.default_rng(2)
    n = 20_000
    p = np.vstack([rng.uniform(-0.9, 0.9, (2, n)), np.zeros(n)]).astype(np.float32)
    ng = np.tile(np.array([[0], [0], [1]], np.float32), n)
    d = rng.normal(size=(3, n)).astype(np.float32)
    d[2] = np.abs(d[2]) + 1e-3
    d /= np.linalg.norm(d, axis=0)
    # the points as p0 + u·e1 + v·e2 on the first triangle's plane carry its error bound
    p0 = np.tile(np.array([[-1], [-1], [0]], np.float32), n)
    e1 = np.tile(np.array([[2], [0], [0]], np.float32), n)
    e2 = np.tile(np.array([[0], [2], [0]], np.float32), n)
    err = barycentric_error(p0, e1, e2, (p[0] + 1) / 2, (p[1] + 1) / 2)
    offset = spawn_origin(p, ng, d, err)
    assert not quad.intersect(offset, d).valid.any()
    # leaving toward the back side offsets to the back
    below = spawn_origin(p, ng, -d, err)
    assert (below[2] < 0).all() and not quad.intersect(below, -d).valid.any()


def test_step_one_float_is_nextafter_bit_for_bit():
    """The integer-bit step equals np.nextafter toward ±inf (by the sign of `toward`, no step
    where it is ±0) on every kind of float32: normal and subnormal of both signs, ±0, the
    largest finite, ±inf and NaN, against both signs of `toward` and its zeros."""
    rng = np.random.default_rng(5)
    special = np.array([0.0, -0.0, 1e-45, -1e-45, 1.1754942e-38, -1.1754942e-38, 3.4028235e38,
                        -3.4028235e38, np.inf, -np.inf, np.nan, 1.0, -1.0], np.float32)
    along = np.array([1.0, -1.0, 0.0, -0.0, 1e-30, -1e-30], np.float32)
    # every special value against every kind of direction, then random magnitudes over the whole range
    xs, ts = np.meshgrid(special, along)
    n = 30_000
    x = np.concatenate([xs.ravel(), (rng.standard_normal(n) * 10.0 ** rng.uniform(-45, 38, n)).astype(np.float32)])
    t = np.concatenate([ts.ravel(), rng.choice(along, n)])
    x, t = np.tile(x, (3, 1)), np.tile(t, (3, 1))
    expected = x.copy()
    with np.errstate(over="ignore"):
        np.nextafter(expected, np.copysign(np.float32(np.inf), t), out=expected, where=t != 0)
        step_one_float(x, t)
    assert np.array_equal(x.view(np.int32), expected.view(np.int32))

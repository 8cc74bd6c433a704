"""Embree ray queries on (3, n) batches: hits, misses, occlusion, input checks, the origin offset."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.accel import (Accel, Departure, barycentric_error, leaves_back, spawn_origin, step_one_float,
                            surface_offset)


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


@pytest.mark.parametrize("value", [0.0, -0.0, np.inf, -np.inf, np.nan, 3.4028235e38])
def test_step_one_float_finds_a_lone_special_value(value):
    """A batch of ordinary floats with a single ±0, ±inf, NaN or largest finite among them
    steps exactly as np.nextafter does: the cheap test for "any special value here?" must not
    miss one of its kinds on its own (the extremes of the unsigned comparison: 0 and inf)."""
    x = np.full((3, 64), 1.5, np.float32)
    x[1, 17] = value
    t = np.ones((3, 64), np.float32)
    expected = x.copy()
    with np.errstate(over="ignore"):
        np.nextafter(expected, np.float32(np.inf), out=expected)
        step_one_float(x, t)
    assert np.array_equal(x.view(np.int32), expected.view(np.int32))


def _departure_inputs(rng, m):
    """m surface points with error bounds and unit normals, and two directions per point: one
    toward the viewer (wo) and one that leaves by its side or by the other, at random; among
    them points at 0 exactly, axis-aligned normals, tangent and NaN directions."""
    p = rng.uniform(-4, 4, (3, m)).astype(np.float32)
    p[:, :8] = 0
    ng = rng.normal(size=(3, m)).astype(np.float32)
    ng[:, 8:40] = np.eye(3, dtype=np.float32)[:, rng.integers(0, 3, 32)]
    ng /= np.sqrt((ng * ng).sum(0))
    err = (np.abs(p) * np.float32(1e-6)).astype(np.float32)
    offset = surface_offset(ng, err)
    wo = rng.normal(size=(3, m)).astype(np.float32)
    wi = rng.normal(size=(3, m)).astype(np.float32)
    # a third of the rays leave by the viewer's side, as a reflection does
    same = rng.uniform(size=m) < 1 / 3
    wi[:, same] *= np.sign((ng * wi).sum(0) * (ng * wo).sum(0))[same]
    # tangent directions (ng·ω = 0) for wo and wi, and a NaN direction
    wo[:, 40:44] = np.cross(ng[:, 40:44].T, wo[:, 40:44].T).T
    wi[:, 44:48] = np.cross(ng[:, 44:48].T, wi[:, 44:48].T).T
    wi[:, 48] = np.nan
    return p, ng, err, offset, wo, wi


def test_departure_gives_every_ray_the_origin_spawn_origin_gives_it():
    """`Departure` offsets the points once, to the viewer's side, and again only the rays that
    leave by the other: the origins of every ray, and of a subset of the rays, are those of
    `spawn_origin` bit for bit (both sides, tangent and NaN directions, points at 0)."""
    rng = np.random.default_rng(12)
    m = 4000
    p, ng, err, offset, wo, wi = _departure_inputs(rng, m)
    leave = Departure(p, ng, offset, wo)
    expected = spawn_origin(p, ng, wi, err)
    sides = leaves_back(ng, wi) != leaves_back(ng, wo)
    assert sides.sum() > 100 and (~sides).sum() > 100  # both cases are exercised
    got = leave.origins(wi)
    assert got.dtype == np.float32
    assert np.array_equal(got.view(np.int32), expected.view(np.int32))
    lanes = np.flatnonzero(rng.uniform(size=m) < 0.6)
    sub = leave.origins(wi, lanes)
    assert np.array_equal(sub.view(np.int32), expected[:, lanes].view(np.int32))
    assert np.array_equal(leave.origins(wi, np.arange(m)).view(np.int32), expected.view(np.int32))
    # the rays along wo itself all leave by the viewer's side: the points offset once
    assert np.array_equal(leave.origins(wo).view(np.int32), spawn_origin(p, ng, wo, err).view(np.int32))
    # asking for origins does not change the ones already handed out
    assert np.array_equal(leave.origins(wi).view(np.int32), expected.view(np.int32))


def test_a_flat_frames_local_z_says_the_side_leaves_back_says():
    """On a flat frame (n = ng) the local z of a direction (`to_local`) is ng·ω to the bit, so
    the path tracer may hand its sign to `Departure` instead of a second dot product: the same
    sides, the same origins."""
    from renderer.frame import coordinate_system, to_local

    rng = np.random.default_rng(13)
    m = 4000
    p, ng, err, offset, wo, wi = _departure_inputs(rng, m)
    s, t = coordinate_system(ng)
    wo_z, wi_z = to_local(wo, s, t, ng)[2], to_local(wi, s, t, ng)[2]
    assert np.array_equal(wo_z < 0, leaves_back(ng, wo))
    assert np.array_equal(wi_z < 0, leaves_back(ng, wi))
    told = Departure(p, ng, offset, wo, wo_z < 0)
    lanes = np.flatnonzero(rng.uniform(size=m) < 0.6)
    expected = spawn_origin(p, ng, wi, err)
    assert np.array_equal(told.origins(wi, lanes, wi_z < 0).view(np.int32),
                          expected[:, lanes].view(np.int32))


def test_shadow_rays_offset_the_light_point_as_spawn_origin_does_along_minus_wi():
    """`shadow_rays_from` offsets the light point to the side the ray leaves it by (along −wi)
    from the sign of ng_y·wi, without negating wi: the targets, and so the rays, are those of
    `spawn_origin(y, ng_y, −wi, y_error)` bit for bit, tangent and NaN directions included."""
    from renderer.accel import SHADOW_EPSILON, shadow_rays_from

    rng = np.random.default_rng(14)
    m = 4000
    y, ng_y, y_err, _, wi, _ = _departure_inputs(rng, m)
    origin = rng.uniform(-4, 4, (3, m)).astype(np.float32)
    distance = np.ones(m, np.float32)
    assert (leaves_back(ng_y, -wi)).sum() > 100 and (~leaves_back(ng_y, -wi)).sum() > 100
    got_o, got_d, got_t = shadow_rays_from(origin, wi, distance, y, ng_y, y_err)
    to_y = spawn_origin(y, ng_y, -wi, y_err) - origin
    length = np.sqrt((to_y * to_y).sum(0))
    expected_d = to_y / np.maximum(length, np.float32(1e-38))
    assert got_o is origin
    assert np.array_equal(got_d.view(np.int32), expected_d.view(np.int32))
    assert np.array_equal(got_t.view(np.int32), (length * (1 - SHADOW_EPSILON)).view(np.int32))

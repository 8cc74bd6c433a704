"""Ray offsets from the hit point's float32 error bound: no self-intersection at any scale or
distance from the origin, and offsets that stay a tiny fraction of the scene."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.accel import barycentric_error, gamma, spawn_origin
from renderer.stress.selfhits import TILT, measure

pytestmark = pytest.mark.stress


@pytest.mark.parametrize("size, center, rotation", [
    (1e-4, (0, 0, 0), None), (1e6, (0, 0, 0), None), (1e4, (0, 0, 0), TILT),
    (1.0, (1e5, 0, 0), None), (1.0, (1e5, 1e5, 1e5), TILT)])
def test_no_self_hits_at_any_scale(size, center, rotation):
    rows = {r.rule: r for r in measure(size, center, rays=5000, rotation=rotation)}
    ours = rows["error bound"]
    assert ours.self_hits == 0
    # left on the surface, about half the origins (all of them on axis-aligned walls) round to
    # the wrong side and hit their own wall again: the measure can fail
    assert rows["none"].self_hits > 0.3 * rows["none"].rays
    # far from the origin a point is only known to ~ulp(1e5) = 0.008: the offset follows that,
    # near the origin it is a few float32 roundings of the scene's size
    limit = 0.1 if max(np.abs(center)) >= 1e5 else 1e-5
    assert ours.offset_over_size < limit
    if rotation is None:
        # axis-aligned walls are exact planes in float32: nothing leaks through the box
        assert ours.leaks == 0


def test_offset_clears_the_error_bound_and_no_more():
    """The origin lies beyond the error box's projection on the normal, within a float of it."""
    rng = np.random.default_rng(5)
    n = 1000
    p0 = rng.uniform(-1e5, 1e5, (3, n)).astype(np.float32)
    e1 = rng.uniform(-1, 1, (3, n)).astype(np.float32)
    e2 = rng.uniform(-1, 1, (3, n)).astype(np.float32)
    u, v = rng.random(n).astype(np.float32) / 2, rng.random(n).astype(np.float32) / 2
    p = (p0 + e1 * u + e2 * v).astype(np.float32)
    ng = np.cross(e1.T.astype(float), e2.T.astype(float)).T
    ng = (ng / np.linalg.norm(ng, axis=0)).astype(np.float32)
    err = barycentric_error(p0, e1, e2, u, v)
    assert np.all(err >= gamma(7) * np.abs(p0) * 0.999)
    o = spawn_origin(p, ng, ng, err)
    moved = ((o.astype(float) - p.astype(float)) * ng).sum(0)
    bound = (np.abs(ng) * err).sum(0)
    assert np.all(moved >= bound * (1 - 1e-3))
    # the sum rounds by half a float per axis and the last step adds one float per axis:
    # along the unit normal that is at most 1.5·√3 floats of the largest coordinate
    ulp = np.spacing(np.abs(p).max(0)).astype(float)
    assert np.all(moved <= bound + 1.5 * np.sqrt(3) * ulp)
    # leaving toward the back moves the other way
    back = spawn_origin(p, ng, -ng, err)
    assert np.all(((back.astype(float) - p.astype(float)) * ng).sum(0) < 0)

"""Shading dispatch: `each_group` serves every ray of a group with the parameters of its own
plugin, whether the group holds every plugin of the scene (one call over all rays, the ids
used as positions) or only some (an index array per group)."""
from __future__ import annotations

import numpy as np

from renderer.bsdfs.conductor import Conductor
from renderer.bsdfs.diffuse import Diffuse
from renderer.integrators.dispatch import ALL, each_group, make_groups


def _walls():
    return [Diffuse([0.8, 0.1, 0.1]), Diffuse([0.1, 0.8, 0.1]), Diffuse([0.1, 0.1, 0.8]), Diffuse(0.5)]


def test_a_group_of_every_plugin_serves_all_rays_with_each_rays_own_albedo():
    walls = _walls()
    groups = make_groups(walls)
    assert len(groups) == 1 and groups[0].holds_all
    ids = np.random.default_rng(1).integers(0, len(walls), 1000)
    (rays, bsdf), = each_group(groups, ids)
    assert rays is ALL
    np.testing.assert_array_equal(bsdf.rho, np.concatenate([w.rho for w in walls], 1)[:, ids])
    # one plugin in all: the plugin itself
    (rays, bsdf), = each_group(make_groups(walls[:1]), np.zeros(5, np.int32))
    assert rays is ALL and bsdf is walls[0]


def test_groups_of_some_plugins_serve_their_own_rays():
    walls = _walls()
    plugins = [walls[0], Conductor(), walls[1], walls[2]]
    groups = make_groups(plugins)
    assert [g.holds_all for g in groups] == [False, False]
    ids = np.random.default_rng(2).integers(0, len(plugins), 1000)
    served = np.zeros(ids.size, int)
    for rays, plugin in each_group(groups, ids):
        served[rays] += 1
        if isinstance(plugin, Diffuse):
            assert set(ids[rays]) == {0, 2, 3}
            np.testing.assert_array_equal(plugin.rho, np.concatenate([p.rho for p in plugins if isinstance(p, Diffuse)], 1)[:, np.searchsorted([0, 2, 3], ids[rays])])
        else:
            assert set(ids[rays]) == {1}
    assert (served == 1).all()


def test_taking_and_putting_a_groups_rays_is_numpys_indexing():
    from renderer.integrators.dispatch import put_rays, take_rays

    rng = np.random.default_rng(3)
    a = rng.standard_normal((3, 200)).astype(np.float32)
    rays = np.flatnonzero(rng.random(200) < 0.3)
    np.testing.assert_array_equal(take_rays(a, rays), a[:, rays])
    np.testing.assert_array_equal(take_rays(a[0], rays), a[0, rays])
    assert take_rays(a, ALL) is a
    for values in (rng.standard_normal((3, rays.size)), np.float32([[1], [2], [3]]), np.float32(7)):
        out, expected = np.zeros((3, 200), np.float32), np.zeros((3, 200), np.float32)
        put_rays(out, rays, values)
        expected[:, rays] = values
        np.testing.assert_array_equal(out, expected)
    flags, expected = np.zeros(200, bool), np.zeros(200, bool)
    put_rays(flags, rays, rays % 2 == 0)
    expected[rays] = rays % 2 == 0
    np.testing.assert_array_equal(flags, expected)


def test_accumulating_into_the_paths_is_numpys_scatter_add():
    """`accumulate` (one gather, the sum, a scatter per row) adds exactly what
    `L[:, paths] += values` adds, float32 and float64 values alike, and touches no other path."""
    from renderer.integrators.base import accumulate

    rng = np.random.default_rng(5)
    n = 1000
    L = rng.uniform(0, 3, (3, n)).astype(np.float32)
    paths = np.flatnonzero(rng.uniform(size=n) < 0.4)
    for values in (rng.uniform(0, 1, (3, paths.size)).astype(np.float32),
                   rng.uniform(0, 1, (3, paths.size))):
        expected = L.copy()
        expected[:, paths] += values
        got = L.copy()
        accumulate(got, paths, values)
        assert got.dtype == np.float32
        assert np.array_equal(got.view(np.int32), expected.view(np.int32))

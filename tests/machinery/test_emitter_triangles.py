"""Choosing an emitter's triangle in proportion to its area: the comparisons with each bin edge
that an emitter of a few triangles uses give the triangles and rescaled numbers of the binary
search (`EmitterTriangles.choose_triangles`), bit for bit, at the bin edges too."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.emitters import area
from renderer.emitters.area import EmitterTriangles
from tests import scenes_for_tests as sc


def _table(tri_area, owner):
    """An EmitterTriangles over triangles of the given areas (float64) and emitters."""
    t = EmitterTriangles.__new__(EmitterTriangles)
    owner = np.asarray(owner)
    n = owner.max() + 1
    t.tri_area = np.asarray(tri_area, np.float64)
    t.cum = np.cumsum(t.tri_area)
    t.area = np.bincount(owner, weights=t.tri_area, minlength=n)
    t.first = np.searchsorted(owner, np.arange(n), side="left")
    t.last = np.searchsorted(owner, np.arange(n), side="right") - 1
    t.start = t.cum[t.first] - t.tri_area[t.first]
    return t


def _both(t, e, u, monkeypatch):
    monkeypatch.setattr(area, "FEW_TRIANGLES", 1000)
    few = t.choose_triangles(e, u)
    monkeypatch.setattr(area, "FEW_TRIANGLES", 0)
    searched = t.choose_triangles(e, u)
    return few, searched


@pytest.mark.parametrize("e", [0, 1, 2])
def test_few_triangles_are_chosen_as_the_binary_search_chooses_them(e, monkeypatch):
    # emitter 0: one triangle; 1: three of areas 1/4, 1/4, 1/2 (bin edges exact in float32);
    # 2: five of uneven areas
    t = _table([2.0, 0.25, 0.25, 0.5, 0.1, 0.7, 0.05, 1.3, 0.2], [0, 1, 1, 1, 2, 2, 2, 2, 2])
    rng = np.random.default_rng(7)
    u = rng.random((2, 20000)).astype(np.float32)
    # the ends of [0, 1), the exact bin edges of emitter 1, and a NaN
    u[0, :6] = [0, np.float32(1 - 2 ** -24), 0.25, 0.5, np.nextafter(np.float32(0.25), 0), np.nan]
    (k_few, u_few), (k_searched, u_searched) = _both(t, e, u, monkeypatch)
    assert k_few.dtype == k_searched.dtype
    np.testing.assert_array_equal(k_few, k_searched)
    assert np.array_equal(u_few, u_searched, equal_nan=True)
    assert set(np.unique(k_few)) == set(range(t.first[e], t.last[e] + 1))


def test_the_cornell_light_samples_the_same_points_either_way(monkeypatch):
    scene = sc.cornell_box(res=4, spp=1).build()
    u = np.random.default_rng(8).random((2, 5000)).astype(np.float32)
    (k_few, u_few), (k_searched, u_searched) = _both(scene.emitter_triangles, 0, u, monkeypatch)
    np.testing.assert_array_equal(k_few, k_searched)
    np.testing.assert_array_equal(u_few, u_searched)


def test_triangles_of_emitters_per_ray_are_chosen_as_the_binary_search_chooses_them(monkeypatch):
    # emitters of 1, 3 and 5 triangles, chosen per ray (many small lights): the table of bin
    # edges, padded where an emitter has fewer, gives the search's triangles and numbers
    t = _table([2.0, 0.25, 0.25, 0.5, 0.1, 0.7, 0.05, 1.3, 0.2], [0, 1, 1, 1, 2, 2, 2, 2, 2])
    rng = np.random.default_rng(9)
    u = rng.random((2, 30000)).astype(np.float32)
    u[0, :6] = [0, np.float32(1 - 2 ** -24), 0.25, 0.5, np.nextafter(np.float32(0.25), 0), np.nan]
    e = rng.integers(0, 3, u.shape[1])
    e[:18] = np.repeat([0, 1, 2], 6)
    u[0, 6:18] = np.tile(u[0, :6], 2)
    (k_few, u_few), (k_searched, u_searched) = _both(t, e, u, monkeypatch)
    assert k_few.dtype == k_searched.dtype
    np.testing.assert_array_equal(k_few, k_searched)
    assert np.array_equal(u_few, u_searched, equal_nan=True)
    for emitter in range(3):
        assert set(np.unique(k_few[e == emitter])) == set(range(t.first[emitter], t.last[emitter] + 1))


def test_gathered_area_emitters_follow_their_radiances_and_indices():
    # a gathered group of area emitters carries, per ray, the radiance and index of each ray's
    # own emitter, also after an emitter is bound again under another index
    lights = [area.AreaEmitter([1.0 + i, 2.0, 3.0 * i], index=i) for i in range(5)]
    which = np.array([4, 0, 2, 2, 1, 3])
    g = area.AreaEmitter.gather(lights, which)
    np.testing.assert_array_equal(g.rad, np.stack([[1.0 + i, 2.0, 3.0 * i] for i in which], 1))
    np.testing.assert_array_equal(g.index, which)
    lights[2].index = 7
    np.testing.assert_array_equal(area.AreaEmitter.gather(lights, which).index, [4, 0, 7, 7, 1, 3])
    lights[3] = area.AreaEmitter([9.0, 9.0, 9.0], index=3)
    np.testing.assert_array_equal(area.AreaEmitter.gather(lights, which).rad[:, 5], [9.0, 9.0, 9.0])
    np.testing.assert_array_equal(area.AreaEmitter.gather(lights[:3], which[1:4]).index, [0, 7, 7])


def test_a_flat_emitter_among_smooth_shapes_has_its_hits_shading_normal():
    # a tilted rectangle light in a scene with a smooth sphere: the sampled points' shading
    # normal is the triangle's n_g exactly, the one a hit on the flat triangle shades with
    import renderer
    from renderer.interaction import surface_interaction

    scene = renderer.load_dict({
        "type": "scene", "sensor": sc.sensor([0, -3, 0.5], [0, 0, 0.5], [0, 0, 1], 40, 8),
        "ball": {"type": "sphere", "center": [0, 0, 0], "radius": 0.3},
        "light": {"type": "rectangle", "to_world": sc.facing([0.2, 0.1, 1.3], [0.5, -0.3, -0.8], 0.4),
                  "emitter": {"type": "area", "radiance": sc.rgb(2.0)}},
    }, source="<flat light by a smooth sphere>").build()
    table = scene.emitter_triangles
    assert scene.has_smooth and not table.smooth
    u = np.random.default_rng(12).random((2, 20000)).astype(np.float32)
    y, n_y, ng_y, _, at = table.sample_points(0, u)
    np.testing.assert_array_equal(n_y, ng_y)
    b = np.random.default_rng(13).random((2, 20000)).astype(np.float32) * 0.5
    hit = surface_interaction(scene, at.prim, b[0], b[1], np.ones(20000, np.float32))
    np.testing.assert_array_equal(hit.n, np.take(ng_y, np.arange(20000), axis=1))

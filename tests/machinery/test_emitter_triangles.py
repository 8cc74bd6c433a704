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


# -- rectangles: points drawn along their edges -------------------------------------------
def _quad_scene(tmp_path, far=(1.0, 1.0, 0.0)):
    """A unit square light in the plane z = 1 facing down (its far corner moved to `far` + z),
    faces (b, a, c) and (a, d, c) with corner b at the origin of the plane."""
    d = np.asarray(far) + [0, 0, 1]
    (tmp_path / "quad.obj").write_text(
        "v 0 0 1\nv 1 0 1\nv 0 1 1\n" + "v {:.9g} {:.9g} {:.9g}\n".format(*d) + "f 1 3 2\nf 2 3 4\n")
    import renderer
    return renderer.load_dict({
        "type": "scene", "sensor": sc.sensor([0.5, 0.5, -2], [0.5, 0.5, 1], [0, 1, 0], 40, 4),
        "light": {"type": "obj", "filename": str(tmp_path / "quad.obj"), "face_normals": True,
                  "emitter": {"type": "area", "radiance": sc.rgb(1.0)}},
    }, source="<quad light>").build()


@pytest.mark.parametrize("per_ray", [False, True])
def test_a_rectangle_light_draws_its_points_uniformly_over_its_area(per_ray):
    # the Cornell box's light: its points, in coordinates along its two edges (an isometry of
    # its plane: the edges are orthogonal), against the density 1/A its pdf reports
    from renderer.verify.chi2 import chi2_planar

    table = sc.cornell_box(res=4, spp=1).build().emitter_triangles
    assert table.parallelogram[0] and table.all_parallelograms
    corner, ex, ey = table.shapes.corner[:, 0], table.shapes.ex[:, 0], table.shapes.ey[:, 0]
    lx, ly = np.linalg.norm(ex), np.linalg.norm(ey)

    def sample(u):
        e = np.zeros(u.shape[1], np.intp) if per_ray else 0
        y = table.sample_points(e, u.astype(np.float32))[0].astype(np.float64)
        return np.stack([(y - corner[:, None]).T @ ex / lx, (y - corner[:, None]).T @ ey / ly])

    result = chi2_planar(sample, lambda p: np.full(p.shape[1], 1.0 / table.area[0]),
                         domain=((0.0, lx), (0.0, ly)), n=200_000, res=(16, 16), seed=31,
                         alpha=0.01, m=2)
    assert result.passed, result.message


def test_rectangle_points_lie_within_their_error_bound_of_their_own_triangle(tmp_path):
    # a quad whose far corner is 3e-6 off the parallelogram (a "rectangle" to 1e-5): a point
    # drawn on the second half lies up to that far from the mesh's second triangle, and its
    # error bound must cover it, as it covers the float32 roundings on the first half
    scene = _quad_scene(tmp_path, far=(1.0 + 3e-6, 1.0, 0.0))
    table = scene.emitter_triangles
    assert table.parallelogram[0]
    u = np.random.default_rng(32).random((2, 20000)).astype(np.float32)
    u[:, :4] = [[0, np.float32(1 - 2 ** -24), 0, np.float32(1 - 2 ** -24)],
                [0, 0, np.float32(1 - 2 ** -24), np.float32(1 - 2 ** -24)]]
    y, n_y, ng_y, error, at = table.sample_points(0, u)
    # the corners as the mesh has them (float32, exact in float64): b, a = b + ex, c = b + ey, d
    sh = table.shapes
    b, a, c, d = (x[:, :1] for x in (sh.corner, sh.corner + sh.ex, sh.corner + sh.ey, sh.far))
    np.testing.assert_allclose(d[:, 0], [1 + 3e-6, 1, 1], rtol=0, atol=1e-7)
    s, t = u.astype(np.float64)
    second = s + t > 1
    # the exact point at (s, t) on the triangle it lies over: (b, a, c), else (a, d, c)
    exact = np.where(second, d * (s + t - 1) + a * (1 - t) + c * (1 - s),
                     b + (a - b) * s + (c - b) * t)
    assert second.any() and (~second).any()
    assert np.all(np.abs(y - exact) <= error)
    tris = table.tris[table.first[0]:table.last[0] + 1]
    np.testing.assert_array_equal(at.prim, np.where(second, tris[1], tris[0]))
    np.testing.assert_array_equal(n_y, ng_y)
    np.testing.assert_array_equal(ng_y, np.take(scene.tri_hit_table[9:12], at.prim, axis=1))


def test_an_emitter_that_is_no_parallelogram_draws_by_its_triangles(tmp_path):
    # a quad whose far corner leaves the plane: its halves' normals differ, its points are
    # drawn by triangle (the same points as the triangle choice gives)
    scene = _quad_scene(tmp_path, far=(1.0, 1.0, 3e-6))
    table = scene.emitter_triangles
    assert not table.parallelogram[0] and not table.all_parallelograms
    u = np.random.default_rng(33).random((2, 1000)).astype(np.float32)
    k, u0 = table.choose_triangles(0, u)
    np.testing.assert_array_equal(table.sample_points(0, u)[4].prim, table.tris[k])

"""Scene.build: the per-triangle arrays, filled mesh by mesh in steps of `Scene.BUILD_STEP`
triangles, against the same quantities computed here triangle by triangle (float64 from the
float32 vertices, rounded once), whatever the step; and the face a degenerate triangle is
reported at."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.frame import coordinate_system
from renderer.scene import transform as tf
from renderer.scene.errors import SceneError
from renderer.scene.load_dict import load_dict
from renderer.scene.scene import Mesh, Scene

SENSOR = {"type": "perspective", "to_world": tf.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0]),
          "film": {"type": "hdrfilm", "width": 8, "height": 8, "rfilter": {"type": "box"}}}


def three_shapes():
    """A smooth sphere (vertex normals), a flat cube and a rectangle emitter, unbuilt."""
    return load_dict({"type": "scene", "sensor": SENSOR,
                      "ball": {"type": "sphere", "radius": 0.5, "segments": 8},
                      "box": {"type": "cube", "to_world": tf.translate([2, 0, 0])},
                      "lamp": {"type": "rectangle", "to_world": tf.translate([0, 2, 0]),
                               "emitter": {"type": "area"}}})


def expected_arrays(scene):
    """Each triangle's arrays, one triangle at a time in float64, rounded to float32 once."""
    rows = {k: [] for k in ("p0", "e1", "e2", "ng", "n0", "n1", "n2", "area", "emitter", "smooth")}
    for index, mesh in enumerate(scene.meshes):
        v = mesh.vertices.astype(np.float64)
        for face in mesh.faces:
            a, b, c = v[face]
            e1, e2 = b - a, c - a
            cross = np.array([e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                              e1[0] * e2[1] - e1[1] * e2[0]])
            length = np.sqrt(cross @ cross)
            ng = cross / length
            rows["p0"].append(a), rows["e1"].append(e1), rows["e2"].append(e2)
            rows["ng"].append(ng), rows["area"].append(0.5 * length)
            for k in range(3):
                rows[f"n{k}"].append(ng if mesh.normals is None else mesh.normals[face[k]])
            rows["emitter"].append(-1 if mesh.emitter is None else 0)
            rows["smooth"].append(mesh.normals is not None)
    out = {k: np.array(x, np.float32).T for k, x in rows.items()
           if k not in ("emitter", "smooth")}
    out["s"], out["t"] = coordinate_system(out["ng"])
    out["emitter"], out["smooth"] = np.array(rows["emitter"]), np.array(rows["smooth"])
    return out


@pytest.mark.parametrize("step", [5, 7, Scene.BUILD_STEP])
def test_the_arrays_are_each_triangles_own_whatever_the_step(monkeypatch, step):
    monkeypatch.setattr(Scene, "BUILD_STEP", step)
    scene = three_shapes()
    want = expected_arrays(scene)
    scene.build()
    assert scene.tri_hit_table.shape == (18, sum(len(m.faces) for m in scene.meshes))
    for name in ("p0", "e1", "e2", "ng", "s", "t", "n0", "n1", "n2"):
        got = getattr(scene, f"tri_{name}")
        # rounding the float64 values once gives the same floats; the norm may differ in its
        # last bit from numpy's (its sum of squares is ordered differently), hence 1 ulp
        np.testing.assert_array_max_ulp(got, want[name], maxulp=1 if name in "ngst" else 0)
        assert np.shares_memory(got, scene.tri_hit_table) == (name in ("p0", "e1", "e2", "ng",
                                                                         "s", "t"))
    np.testing.assert_array_max_ulp(scene.tri_area, want["area"], maxulp=1)
    np.testing.assert_array_equal(scene.tri_emitter, want["emitter"])
    np.testing.assert_array_equal(scene.tri_smooth, want["smooth"])
    materials = [scene.bsdfs[i] for i in scene.tri_material]
    owners = [m for m in scene.meshes for _ in m.faces]
    assert all(b is m.bsdf for b, m in zip(materials, owners))
    # Embree's vertex and index arrays: every mesh's faces offset by the vertices before it
    v, f = scene.all_vertices, scene.all_faces
    np.testing.assert_array_equal(v[f[:, 0]].T, scene.tri_p0)


def test_a_smaller_step_builds_the_same_floats(monkeypatch):
    whole = three_shapes().build()
    monkeypatch.setattr(Scene, "BUILD_STEP", 3)
    stepped = three_shapes().build()
    for name in ("tri_hit_table", "tri_n0", "tri_n1", "tri_n2", "tri_area", "all_vertices",
                 "all_faces"):
        assert getattr(whole, name).tobytes() == getattr(stepped, name).tobytes(), name


def test_a_degenerate_triangle_is_named_by_its_face_in_its_mesh(monkeypatch):
    monkeypatch.setattr(Scene, "BUILD_STEP", 4)
    scene = three_shapes()
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32)
    faces = np.array([[0, 1, 2], [1, 3, 2]] * 5 + [[0, 1, 1]] + [[0, 1, 2]] * 3)
    scene.meshes.append(Mesh("sliver", v, faces, scene.meshes[0].bsdf))
    with pytest.raises(SceneError, match=r"shape 'sliver' has a degenerate \(zero-area\) "
                                         r"triangle \(face 10\)"):
        scene.build()


def a_mesh_with_slivers():
    """A perturbed sphere's vertices (float64) and faces, with three zero-area faces."""
    from renderer.shapes import geometry

    v, f, _ = geometry.sphere(16)
    v = v * (1 + 0.1 * np.sin(7 * v[:, :1]))
    f = np.concatenate([f, [[0, 1, 1], [5, 5, 5], [2, 3, 2]]])
    return v, f


def test_the_face_passes_give_the_same_floats_in_any_step(monkeypatch):
    """Vertex normals and areas computed 2 or 7 faces at a time equal those of one pass, and
    the areas equal |np.cross| / 2 exactly."""
    from renderer.shapes import geometry

    v, f = a_mesh_with_slivers()
    whole_n, whole_a = geometry.angle_weighted_normals(v, f), geometry.triangle_areas(v, f)
    e1, e2 = v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]
    assert whole_a.tobytes() == (0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)).tobytes()
    assert np.count_nonzero(whole_a == 0) == 3 and np.all(np.isfinite(whole_n))
    for step in (2, 7):
        monkeypatch.setattr(geometry, "FACE_STEP", step)
        assert geometry.angle_weighted_normals(v, f).tobytes() == whole_n.tobytes()
        assert geometry.triangle_areas(v, f).tobytes() == whole_a.tobytes()


def test_a_degenerate_triangle_among_small_shapes_filled_together_names_its_shape():
    """The cube, the lamp and the sliver (all flat, all small) are filled in one piece."""
    scene = three_shapes()
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32)
    faces = np.array([[0, 1, 2], [1, 3, 2], [0, 1, 2], [2, 2, 3], [1, 3, 2]])
    scene.meshes.append(Mesh("sliver", v, faces, scene.meshes[0].bsdf))
    with pytest.raises(SceneError, match=r"shape 'sliver' has a degenerate \(zero-area\) "
                                         r"triangle \(face 3\)"):
        scene.build()

"""Shapes as triangles: areas against closed forms, outward normals, flip_normals, to_world,
the documented tessellation accuracy of disks and spheres, and meshes read from files."""
from __future__ import annotations

import math

import numpy as np
import pytest

from renderer.shapes import geometry as sh
from renderer.scene import transform as tf
from renderer.scene.errors import SceneError
from renderer.scene.load_dict import load_dict

SENSOR = {"type": "perspective", "to_world": tf.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0]),
          "film": {"type": "hdrfilm", "width": 8, "height": 8, "rfilter": {"type": "box"}}}


def load_shape(**shape):
    scene = load_dict({"type": "scene", "sensor": SENSOR, "s": shape})
    return scene.meshes[0]


def winding_normals(mesh):
    v = mesh.vertices.astype(np.float64)
    f = mesh.faces
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True), v[f].mean(1)


def test_rectangle_area_and_normal():
    m = load_shape(type="rectangle")
    assert m.surface_area() == pytest.approx(4.0)
    n, _ = winding_normals(m)
    np.testing.assert_allclose(n, [[0, 0, 1]] * 2)
    np.testing.assert_array_equal(m.vertices.min(0), [-1, -1, 0])
    np.testing.assert_array_equal(m.vertices.max(0), [1, 1, 0])


def test_cube_area_and_outward_normals():
    m = load_shape(type="cube")
    assert len(m.faces) == 12
    assert m.surface_area() == pytest.approx(24.0)
    n, centroid = winding_normals(m)
    # outward: the normal points away from the centre, along one axis
    assert np.all((n * centroid).sum(1) > 0)
    np.testing.assert_allclose(np.abs(n).max(1), 1.0)


def test_disk_area_within_the_documented_error():
    m = load_shape(type="disk")
    err = 1 - m.surface_area() / math.pi
    n_seg = sh.DISK_SEGMENTS
    closed = 1 - math.sin(2 * math.pi / n_seg) / (2 * math.pi / n_seg)
    assert err == pytest.approx(closed, rel=1e-3)          # the fan's exact area
    assert 0 < err < 1.1e-4                                 # the documented 1.0e-4
    n, _ = winding_normals(m)
    np.testing.assert_allclose(n, np.tile([0, 0, 1], (len(n), 1)), atol=1e-6)
    np.testing.assert_allclose(m.vertices.min(0), [-1, -1, 0])
    np.testing.assert_allclose(m.vertices.max(0), [1, 1, 0])
    finer = load_shape(type="disk", segments=1024)
    assert 1 - finer.surface_area() / math.pi < err / 10


def test_sphere_area_normals_and_bbox():
    m = load_shape(type="sphere", center=[1, 2, 3], radius=0.5)
    assert 1 - m.surface_area() / (4 * math.pi * 0.25) < 1e-3   # < 0.1 % as documented
    np.testing.assert_allclose(m.vertices.min(0), [0.5, 1.5, 2.5], atol=1e-6)
    np.testing.assert_allclose(m.vertices.max(0), [1.5, 2.5, 3.5], atol=1e-6)
    # smooth normals: radial and unit length; the winding agrees with them (outward)
    radial = (m.vertices - [1, 2, 3]) / 0.5
    np.testing.assert_allclose(m.normals, radial, atol=1e-5)
    n, centroid = winding_normals(m)
    assert np.all((n * (centroid - [1, 2, 3])).sum(1) > 0)


def _solid_angles(p, v, f):
    """Signed solid angle of each triangle seen from p (Van Oosterom and Strackee, 1983)."""
    a, b, c = v[f[:, 0]] - p, v[f[:, 1]] - p, v[f[:, 2]] - p
    la, lb, lc = (np.sqrt((x * x).sum(1)) for x in (a, b, c))
    num = (a * np.cross(b, c)).sum(1)
    den = la * lb * lc + (a * b).sum(1) * lc + (a * c).sum(1) * lb + (b * c).sum(1) * la
    return 2 * np.arctan2(num, den)


def _directions(n_segments):
    """Viewing directions over one longitude wedge 2π/N (the tessellation repeats with it),
    with extra polar angles near the poles, where the polar fans make the far-view error peak."""
    wedge = 2 * math.pi / n_segments
    fine = np.linspace(0, 2 * wedge, 9)
    theta = np.unique(np.concatenate([fine, math.pi - fine, np.linspace(0, math.pi, 9)]))
    phi = np.linspace(0, wedge, 4, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    return np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)


# the table in renderer/shapes/geometry.py: N -> (area, Ω far away, Ω from 2r, Ω from 1.2r)
DOCUMENTED = {64: (2.0e-3, 2.9e-3, 2.6e-3, 3.4e-3), 128: (5.0e-4, 7.2e-4, 6.5e-4, 8.4e-4),
              256: (1.3e-4, 1.8e-4, 1.6e-4, 2.0e-4)}


def _sphere_errors(segments, near_views: bool):
    v, f, _ = sh.sphere(segments)
    area = sh.triangle_areas(v, f)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    dirs = _directions(segments)
    errors = [1 - area.sum() / (4 * math.pi)]
    # far away: the solid angle is the projected area / distance², π r² / d² for the sphere
    projected = np.clip(n @ dirs.T, 0, None).T @ area
    errors.append(float((1 - projected / math.pi).max()))
    for d in (2.0, 1.2) if near_views else ():
        exact = 2 * math.pi * (1 - math.sqrt(1 - 1 / d ** 2))
        omega = []
        for w in dirs:
            p = d * w
            facing = f[((v[f[:, 0]] - p) * n).sum(1) < 0]     # the visible faces (convex mesh)
            # counter-clockwise around the outward normal: negative seen from outside
            omega.append(-_solid_angles(p, v, facing).sum())
        errors.append(float((1 - np.array(omega) / exact).max()))
    return errors


@pytest.mark.parametrize("segments, near_views", [
    (64, True), (128, True), (256, False), pytest.param(256, True, marks=pytest.mark.slow)])
def test_sphere_tessellation_accuracy_is_as_documented(segments, near_views):
    measured = _sphere_errors(segments, near_views)
    for got, doc in zip(measured, DOCUMENTED[segments]):
        # the documented worst case bounds these directions, and is not loose
        assert 0.9 * doc <= got <= doc * 1.02, (measured, DOCUMENTED[segments])


def test_default_sphere_meets_the_area_requirement():
    v, f, _ = sh.sphere()
    assert 1 - sh.triangle_areas(v, f).sum() / (4 * math.pi) < 1e-3


def test_flip_normals_reverses_winding_and_normals():
    for shape in ({"type": "rectangle"}, {"type": "cube"}, {"type": "disk"},
                  {"type": "sphere", "segments": 16}):
        a = load_shape(**shape)
        b = load_shape(**shape, flip_normals=True)
        na, _ = winding_normals(a)
        nb, _ = winding_normals(b)
        np.testing.assert_allclose(nb, -na, atol=1e-6)
        np.testing.assert_array_equal(a.vertices, b.vertices)
        if a.normals is not None:
            np.testing.assert_allclose(b.normals, -a.normals)


def test_to_world_moves_positions_and_normals():
    m = tf.translate([0, 0, 2]) @ tf.rotate([1, 0, 0], 90) @ tf.scale([2, 3, 1])
    r = load_shape(type="rectangle", to_world=m)
    assert r.surface_area() == pytest.approx(4 * 6)
    n, _ = winding_normals(r)
    np.testing.assert_allclose(n, [[0, -1, 0]] * 2, atol=1e-6)      # +z rotated by 90° about x
    # a non-uniformly scaled sphere is refused (Mitsuba ignores the stretch): use a mesh
    with pytest.raises(SceneError, match="non-uniform"):
        load_shape(type="sphere", to_world=tf.scale([1, 2, 1]))
    # an ellipsoid-like stretched cube keeps outward normals
    c = load_shape(type="cube", to_world=tf.scale([1, 5, 0.2]))
    n, centroid = winding_normals(c)
    assert np.all((n * centroid).sum(1) > 0)


def test_a_mirroring_to_world_keeps_the_front_on_the_transformed_normal():
    r = load_shape(type="rectangle", to_world=tf.scale([1, 1, -1]))
    n, _ = winding_normals(r)
    np.testing.assert_allclose(n, [[0, 0, -1]] * 2)       # (M⁻¹)ᵀ (0, 0, 1) = (0, 0, -1)
    c = load_shape(type="cube", to_world=tf.scale([-1, 1, 1]))
    n, centroid = winding_normals(c)
    assert np.all((n * centroid).sum(1) > 0)              # still outward


def test_zero_area_shapes_are_errors():
    with pytest.raises(SceneError, match="singular"):
        load_shape(type="rectangle", to_world=tf.scale([1, 0, 1]))
    with pytest.raises(SceneError, match="radius"):
        load_shape(type="sphere", radius=0.0)
    with pytest.raises(SceneError, match="segments"):
        load_shape(type="disk", segments=6)


# -- meshes from files ------------------------------------------------------------------------
OBJ = """# a unit square (two triangles) and a third triangle, no normals
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 1 0 1
f 1 2 3
f 1 3 4
f 2 5 3
"""

OBJ_NORMALS = """v 0 0 0
v 1 0 0
v 0 1 0
vn 0 0.6 0.8
vn 0 0.6 0.8
vn 0 0.6 0.8
f 1//1 2//2 3//3
"""

#: OBJ as a PLY file (same vertices and faces, no normals)
OBJ_AS_PLY = """ply
format ascii 1.0
element vertex 5
property float x
property float y
property float z
element face 3
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
1 1 0
0 1 0
1 0 1
3 0 1 2
3 0 2 3
3 1 4 2
"""

PLY = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 0
2 0 0
2 2 0
0 2 0
4 0 1 2 3
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("fmt,text", [("obj", OBJ), ("ply", OBJ_AS_PLY)])
def test_a_mesh_file_without_normals_gets_smooth_vertex_normals_by_default(tmp_path, fmt, text):
    write(tmp_path, f"m.{fmt}", text)
    m = load_dict({"type": "scene", "sensor": SENSOR, "m": {"type": fmt, "filename": f"m.{fmt}"}},
                  base_dir=tmp_path).meshes[0]
    assert len(m.faces) == 3
    assert m.surface_area() == pytest.approx(1.5)
    assert m.normals is not None
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1, atol=1e-6)
    # vertex 4 (0, 1, 0) only touches the square: its normal is +z
    i = int(np.flatnonzero((m.vertices == [0, 1, 0]).all(1))[0])
    np.testing.assert_allclose(m.normals[i], [0, 0, 1], atol=1e-6)
    flat = load_dict({"type": "scene", "sensor": SENSOR,
                      "m": {"type": fmt, "filename": str(tmp_path / f"m.{fmt}"),
                            "face_normals": True}}).meshes[0]
    assert flat.normals is None


def test_obj_normals_from_the_file_follow_to_world(tmp_path):
    write(tmp_path, "n.obj", OBJ_NORMALS)
    m = load_dict({"type": "scene", "sensor": SENSOR,
                   "m": {"type": "obj", "filename": "n.obj", "to_world": tf.scale([1, 2, 1]),
                         "flip_normals": True}}, base_dir=tmp_path).meshes[0]
    expect = -np.array([0, 0.3, 0.8]) / np.linalg.norm([0, 0.3, 0.8])   # (M⁻¹)ᵀ n, flipped
    np.testing.assert_allclose(m.normals, np.tile(expect, (3, 1)), atol=1e-6)


def test_ply_quads_are_triangulated(tmp_path):
    write(tmp_path, "q.ply", PLY)
    m = load_dict({"type": "scene", "sensor": SENSOR, "q": {"type": "ply", "filename": "q.ply"}},
                  base_dir=tmp_path).meshes[0]
    assert len(m.faces) == 2
    assert m.surface_area() == pytest.approx(4.0)
    n, _ = winding_normals(m)
    np.testing.assert_allclose(n, [[0, 0, 1]] * 2)


def test_mesh_file_errors(tmp_path):
    with pytest.raises(SceneError, match="not found"):
        load_dict({"type": "scene", "sensor": SENSOR, "m": {"type": "obj", "filename": "x.obj"}},
                  base_dir=tmp_path)
    write(tmp_path, "empty.obj", "v 0 0 0\n")
    with pytest.raises(SceneError, match="no faces"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "m": {"type": "obj", "filename": "empty.obj"}}, base_dir=tmp_path)
    write(tmp_path, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
    with pytest.raises(SceneError, match="zero area"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "m": {"type": "obj", "filename": "flat.obj"}}, base_dir=tmp_path)


def test_degenerate_triangles_in_a_file_are_dropped_with_a_warning(tmp_path):
    write(tmp_path, "d.obj", OBJ + "f 1 2 2\n")
    with pytest.warns(UserWarning, match="dropped 1 zero-area"):
        m = load_dict({"type": "scene", "sensor": SENSOR,
                       "m": {"type": "obj", "filename": "d.obj"}}, base_dir=tmp_path).meshes[0]
    assert len(m.faces) == 3


def test_cylinder_area_and_outward_normals_within_its_tessellation_error():
    from renderer.shapes.cylinder import CYLINDER_SEGMENTS

    scene = load_dict({"type": "scene", "sensor": SENSOR,
                       "c": {"type": "cylinder", "p0": [1, 0, 0], "p1": [1, 2, 3], "radius": 0.5}})
    mesh = scene.meshes[0]
    length = math.sqrt(13)
    n = CYLINDER_SEGMENTS
    exact = 2 * math.pi * 0.5 * length
    # the inscribed polygon's perimeter is smaller by sin(π/N)/(π/N)
    assert mesh.surface_area() == pytest.approx(exact * math.sin(math.pi / n) / (math.pi / n),
                                                rel=1e-6)
    v, f, normals = mesh.vertices.astype(float), mesh.faces, mesh.normals.astype(float)
    axis = np.array([0, 2, 3]) / length
    radial = (v - [1, 0, 0]) - np.outer((v - [1, 0, 0]) @ axis, axis)
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), 0.5, rtol=1e-6)
    np.testing.assert_allclose(normals, radial / 0.5, atol=1e-6)
    face_n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    assert np.all((face_n * normals[f[:, 0]]).sum(1) > 0), "faces wound around the outward normal"

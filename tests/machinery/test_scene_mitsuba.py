"""Our loaders against Mitsuba 3's own (scalar_rgb): the same geometry, cameras and settings.

Mitsuba merges shapes that share a BSDF unless `optimize=False`, so every load here turns that off.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.scene.builtin import BUILTIN_SCENES, builtin_path
from renderer.scene.errors import SceneError
from renderer.samplers import rounded_sample_count
from renderer.scene.load_dict import load_dict
from renderer.scene.load_xml import load_file, load_string

mi = pytest.importorskip("mitsuba")
pytestmark = pytest.mark.mitsuba

CORNELL = builtin_path("cornell-box")


@pytest.fixture(scope="module", autouse=True)
def variant():
    mi.set_variant("scalar_rgb")


def mi_mesh(shape):
    v = np.array(shape.vertex_positions_buffer(), np.float64).reshape(-1, 3)
    f = np.array(shape.faces_buffer(), np.int64).reshape(-1, 3)
    return v, f


def planar_pieces(v, f):
    """Triangles grouped by their unit normal: {normal: (sorted corner set, total area)}.

    Two triangulations of the same oriented surface agree on this even when they split quads
    along different diagonals.
    """
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    area = 0.5 * np.linalg.norm(n, axis=1)
    unit = np.round(n / (2 * area[:, None]), 4) + 0.0
    out = {}
    for key in {tuple(u) for u in unit}:
        on = (unit == key).all(1)
        corners = np.unique(np.round(v[f[on]].reshape(-1, 3), 5) + 0.0, axis=0)
        out[key] = (corners, area[on].sum())
    return out


def assert_same_surface(ours, v, f, name):
    a = planar_pieces(ours.vertices.astype(np.float64), ours.faces)
    b = planar_pieces(v, f)
    assert sorted(a) == sorted(b), name
    for key in a:
        np.testing.assert_allclose(a[key][0], b[key][0], atol=2e-5, err_msg=name)
        assert a[key][1] == pytest.approx(b[key][1], rel=1e-5), name


def test_cornell_box_matches_mitsubas_load_of_the_same_file():
    ours = load_file(CORNELL)
    ref = mi.load_file(str(CORNELL), optimize=False)
    shapes = {s.id(): s for s in ref.shapes()}
    assert sorted(shapes) == sorted(m.name for m in ours.meshes)
    for mesh in ours.meshes:
        s = shapes[mesh.name]
        v, f = mi_mesh(s)
        box = s.bbox()
        np.testing.assert_allclose(mesh.vertices.min(0), np.array(box.min), atol=1e-6)
        np.testing.assert_allclose(mesh.vertices.max(0), np.array(box.max), atol=1e-6)
        assert_same_surface(mesh, v, f, mesh.name)
        assert mesh.surface_area() == pytest.approx(s.surface_area(), rel=1e-5)
        assert (mesh.emitter is not None) == (s.emitter() is not None)
    sensor = ref.sensors()[0]
    np.testing.assert_allclose(ours.camera.to_world, np.array(sensor.world_transform().matrix),
                               atol=1e-6)
    assert ours.camera.fov_x == pytest.approx(mi.traverse(sensor)["x_fov"], abs=1e-4)
    assert (ours.camera.width, ours.camera.height) == tuple(sensor.film().size())
    assert ours.camera.near_clip == pytest.approx(sensor.near_clip())
    assert ours.camera.far_clip == pytest.approx(sensor.far_clip())
    assert ours.spp == sensor.sampler().sample_count()
    assert "BoxFilter" in str(sensor.film().rfilter())


def boxed_cornell_dict():
    d = mi.cornell_box()
    d["sensor"]["film"]["rfilter"] = {"type": "box"}
    return d


def test_the_builtin_file_is_mitsubas_cornell_box():
    """Mitsuba loads our XML and its own mi.cornell_box() into the same scene."""
    from_xml = mi.load_file(str(CORNELL), optimize=False)
    from_dict = mi.load_dict(boxed_cornell_dict(), optimize=False)
    a = {s.id(): s for s in from_xml.shapes()}
    b = {s.id(): s for s in from_dict.shapes()}
    assert sorted(a) == sorted(b)
    for name in a:
        va, fa = mi_mesh(a[name])
        vb, fb = mi_mesh(b[name])
        np.testing.assert_allclose(va, vb, atol=2e-7, err_msg=name)
        np.testing.assert_array_equal(fa, fb)
        assert str(a[name].bsdf()) == str(b[name].bsdf())
        if a[name].emitter() is not None:
            assert str(a[name].emitter()) == str(b[name].emitter())
    sa, sb = from_xml.sensors()[0], from_dict.sensors()[0]
    np.testing.assert_allclose(np.array(sa.world_transform().matrix),
                               np.array(sb.world_transform().matrix), atol=1e-7)
    assert mi.traverse(sa)["x_fov"] == mi.traverse(sb)["x_fov"]
    assert str(from_xml.integrator()) == str(from_dict.integrator())


def test_our_load_dict_reads_mitsubas_own_dict():
    """mi.cornell_box() (with ScalarTransform4f objects) through our load_dict equals our XML."""
    ours_dict = load_dict(boxed_cornell_dict())
    ours_xml = load_file(CORNELL)
    assert [m.name for m in ours_dict.meshes] == [m.name for m in ours_xml.meshes]
    for a, b in zip(ours_dict.meshes, ours_xml.meshes):
        np.testing.assert_allclose(a.vertices[a.faces], b.vertices[b.faces], atol=1e-6)
        np.testing.assert_allclose(a.bsdf.reflectance, b.bsdf.reflectance)
    np.testing.assert_allclose(ours_dict.camera.to_world, ours_xml.camera.to_world, atol=1e-6)
    assert ours_dict.spp == ours_xml.spp == 64


SENSOR = """<sensor type="perspective">
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="box"/></film></sensor>"""


def both(body: str, tmp_path=None):
    text = f'<scene version="3.0.0">{SENSOR}{body}</scene>'
    if tmp_path is None:
        return load_string(text), mi.load_string(text, optimize=False)
    path = tmp_path / "scene.xml"
    path.write_text(text)
    return load_file(path), mi.load_file(str(path), optimize=False)


@pytest.mark.parametrize("body", [
    '<shape type="sphere"><point name="center" x="1" y="-2" z="0.5"/>'
    '<float name="radius" value="0.7"/></shape>',
    '<shape type="sphere"><float name="radius" value="2"/><transform name="to_world">'
    '<rotate x="0.6" y="0.8" angle="30"/><scale value="0.5"/><translate x="3"/>'
    '</transform></shape>',
    '<shape type="disk"><transform name="to_world"><scale x="2" y="0.5"/>'
    '<rotate y="1" angle="40"/><translate value="0, 1, 2"/></transform></shape>',
    '<shape type="rectangle"><transform name="to_world"><matrix value="1 0.5 0 1  0 2 0 0  '
    '0 0 1 -3  0 0 0 1"/></transform></shape>',
])
def test_shapes_have_mitsubas_placement(body):
    ours, ref = both(body)
    (mesh,), (shape,) = ours.meshes, ref.shapes()
    box = shape.bbox()
    lo, hi = np.array(box.min), np.array(box.max)
    if "sphere" in body:
        # Mitsuba bounds a rotated sphere loosely; its centre and area give the exact sphere
        center, radius = (lo + hi) / 2, np.sqrt(shape.surface_area() / (4 * np.pi))
        np.testing.assert_allclose(np.linalg.norm(mesh.vertices - center, axis=1), radius,
                                   rtol=1e-5)
    else:
        np.testing.assert_allclose(mesh.vertices.min(0), lo, atol=1e-5)
        np.testing.assert_allclose(mesh.vertices.max(0), hi, atol=1e-5)
    # areas agree up to the documented tessellation error (disks and spheres are inscribed)
    assert mesh.surface_area() == pytest.approx(shape.surface_area(), rel=1e-3)


def test_mitsuba_does_not_normalise_rotation_axes_so_we_refuse_non_unit_ones():
    shape = ('<shape type="rectangle"><transform name="to_world">'
             '<rotate x="1" y="1" angle="30"/></transform></shape>')
    text = f'<scene version="3.0.0">{SENSOR}{shape}</scene>'
    v, _ = mi_mesh(mi.load_string(text, optimize=False).shapes()[0])
    # Mitsuba's rectangle is no longer a 2 x 2 square: the axis (1, 1, 0) also scaled it
    assert not np.isclose(np.linalg.norm(v[1] - v[0]), 2.0)
    with pytest.raises(SceneError, match="not a unit vector"):
        load_string(text)


def test_mirrored_cube_faces_out_like_mitsubas_normals():
    ours, ref = both('<shape type="cube"><transform name="to_world"><scale x="-1" y="2"/>'
                     '</transform></shape>')
    (mesh,), (shape,) = ours.meshes, ref.shapes()
    v, f = mi_mesh(shape)
    normals = np.array(shape.vertex_normals_buffer(), np.float64).reshape(-1, 3)
    # Mitsuba's shading normals (which decide the front) point out of the box ...
    centroid = v[f].mean(1)
    assert np.all((normals[f[:, 0]] * centroid).sum(1) > 0)
    # ... and so do our windings
    corners = mesh.vertices.astype(np.float64)[mesh.faces]
    n = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    assert np.all((n * corners.mean(1)).sum(1) > 0)


STRIP_VERTICES = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0.5), (0, 2, 1.5), (1, 2, 1)]
STRIP_FACES = [(0, 1, 3), (0, 3, 2), (2, 3, 5), (2, 5, 4)]


def write_strip(path, fmt):
    """A bent strip without normals, as an OBJ or an ASCII PLY file."""
    if fmt == "obj":
        lines = [f"v {x} {y} {z}" for x, y, z in STRIP_VERTICES]
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in STRIP_FACES]
    else:
        lines = ["ply", "format ascii 1.0", f"element vertex {len(STRIP_VERTICES)}",
                 "property float x", "property float y", "property float z",
                 f"element face {len(STRIP_FACES)}", "property list uchar int vertex_indices",
                 "end_header"]
        lines += [f"{x} {y} {z}" for x, y, z in STRIP_VERTICES]
        lines += [f"3 {a} {b} {c}" for a, b, c in STRIP_FACES]
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("fmt", ["obj", "ply"])
def test_mesh_file_vertex_normals_match_mitsubas(tmp_path, fmt):
    # a bent strip without normals in the file: both loaders compute smooth ones (by default,
    # in world space: the scale changes them)
    write_strip(tmp_path / f"strip.{fmt}", fmt)
    ours, ref = both(f'<shape type="{fmt}"><string name="filename" value="strip.{fmt}"/>'
                     '<transform name="to_world"><scale x="2"/></transform></shape>', tmp_path)
    (mesh,), (shape,) = ours.meshes, ref.shapes()
    v, _ = mi_mesh(shape)
    normals = np.array(shape.vertex_normals_buffer(), np.float64).reshape(-1, 3)
    for p, n in zip(mesh.vertices, mesh.normals):
        i = int(np.argmin(np.linalg.norm(v - p, axis=1)))
        np.testing.assert_allclose(v[i], p, atol=1e-6)
        np.testing.assert_allclose(n, normals[i], atol=1e-5)


def test_default_perspective_fov_matches_mitsuba():
    sensor = ('<sensor type="perspective"><string name="focal_length" value="28mm"/>'
              '<film type="hdrfilm"><integer name="width" value="300"/>'
              '<integer name="height" value="200"/><rfilter type="box"/></film></sensor>')
    for s in (sensor, sensor.replace('<string name="focal_length" value="28mm"/>', "")):
        text = f'<scene version="3.0.0">{s}</scene>'
        ours, ref = load_string(text), mi.load_string(text)
        assert ours.camera.fov_x == pytest.approx(mi.traverse(ref.sensors()[0])["x_fov"], abs=1e-4)


@pytest.mark.parametrize("sampler", ["stratified", "multijitter", "ldsampler", "orthogonal"])
def test_sample_count_rounding_matches_mitsuba(sampler):
    for n in (1, 2, 3, 5, 10, 17, 33, 64, 100):
        expect = mi.load_dict({"type": sampler, "sample_count": n}).sample_count()
        assert rounded_sample_count(sampler, n) == expect, (sampler, n)


@pytest.mark.parametrize("name", sorted(BUILTIN_SCENES))
def test_mitsuba_loads_every_builtin_scene(name):
    ref = mi.load_file(str(builtin_path(name)), optimize=False)
    ours = load_file(builtin_path(name))
    assert len(ref.shapes()) == len(ours.meshes)
    assert ref.sensors()[0].sampler().sample_count() == ours.spp
    assert "BoxFilter" in str(ref.sensors()[0].film().rfilter())

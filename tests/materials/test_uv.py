"""UV coordinates: Mitsuba's parameterisations of the built-in shapes and OBJ texture
coordinates, checked against Mitsuba's own intersections and mesh buffers.

For each built-in shape under a rotated, translated (and, where Mitsuba allows it, scaled)
to_world, rays are traced in Mitsuba; our uv of the object-space hit point equals its `si.uv`
to float32 rounding (angular coordinates compared modulo 1). An OBJ with a UV seam (one
position with two texture coordinates) and a quad is read into the same vertices, faces and
(flipped) texture coordinates as Mitsuba's `obj` shape.
"""
import numpy as np
import pytest

from renderer.obj_reader import read_obj
from renderer.uv_maps import UV_MAPS

from .mitsuba_kit import mitsuba_scalar

PERIODIC = {"sphere": 0, "cylinder": 0, "disk": 1}


@pytest.mark.mitsuba
@pytest.mark.parametrize("name", sorted(UV_MAPS))
def test_builtin_shape_uv_matches_mitsuba(name):
    mi = mitsuba_scalar()
    rng = np.random.default_rng(1)
    T = mi.ScalarTransform4f
    if name in ("sphere", "cylinder"):
        t = T().translate([0.3, -0.2, 0.5]) @ T().rotate([0.6, 0.8, 0], 35) @ T().scale(1.2)
    else:
        t = T().translate([0.3, -0.2, 0.5]) @ T().rotate([0.6, 0.8, 0], 35) @ T().scale([1.3, 0.7, 1.1])
    m = np.array(t.matrix, np.float64)
    to_object = np.linalg.inv(m)
    scene = mi.load_dict({"type": "scene", "s": {"type": name, "to_world": t}})
    ours, theirs = [], []
    for _ in range(300):
        o = rng.normal(size=3) * 3
        target = m @ np.r_[rng.uniform(-0.9, 0.9, 3), 1]
        d = target[:3] - o
        d /= np.linalg.norm(d)
        si = scene.ray_intersect(mi.Ray3f(mi.Point3f(*o), mi.Vector3f(*d)))
        if si.is_valid():
            p = (to_object @ np.r_[np.array(si.p, np.float64), 1])[:3]
            ours.append(UV_MAPS[name](p.reshape(3, 1))[:, 0])
            theirs.append(np.array(si.uv))
    ours, theirs = np.array(ours), np.array(theirs)
    assert len(ours) > 100
    diff = np.abs(ours - theirs)
    if name in PERIODIC:
        k = PERIODIC[name]
        diff[:, k] = np.minimum(diff[:, k], 1 - diff[:, k])
    # float32 hit points: 3e-6 of the shape's size
    assert diff.max() < 3e-6, f"{name}: uv differs from Mitsuba's by up to {diff.max():.3g}"


@pytest.mark.mitsuba
def test_obj_texture_coordinates_match_mitsuba(tmp_path):
    mi = mitsuba_scalar()
    path = tmp_path / "seam.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0\n"
                    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.25\nvn 0 0 1\n"
                    "f 1/1/1 2/2/1 3/3/1 4/4/1\nf 1/5/1 3/3/1 4/4/1\nf 2/2/1 5/5/1 3/3/1\n")
    for flip in (True, False):
        m = mi.load_dict({"type": "obj", "filename": str(path), "flip_tex_coords": flip})
        v, f, n, uv = read_obj(path, flip_tex_coords=flip)
        np.testing.assert_allclose(v, np.array(m.vertex_positions_buffer()).reshape(-1, 3), atol=1e-7)
        np.testing.assert_array_equal(f, np.array(m.faces_buffer()).reshape(-1, 3))
        np.testing.assert_allclose(uv, np.array(m.vertex_texcoords_buffer()).reshape(-1, 2), atol=1e-7)

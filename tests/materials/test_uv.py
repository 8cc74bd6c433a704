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


@pytest.mark.mitsuba
@pytest.mark.parametrize("name, tolerance", [("rectangle", 2e-5), ("cube", 2e-5), ("sphere", 2e-3),
                                             ("disk", 2e-3)])
def test_hit_uv_through_our_loader_matches_mitsuba(name, tolerance):
    """The same textured shape loaded by us and by Mitsuba, the same rays: our interaction's uv
    equals Mitsuba's si.uv — to float32 rounding for the flat shapes, and within the
    tessellation's offset of the hit point for the curved ones (the sagitta of a 128-segment
    sphere, ~3e-4 of the radius, moves uv by up to ~1e-3)."""
    import renderer
    from renderer.interaction import surface_interaction

    mi = mitsuba_scalar()
    rng = np.random.default_rng(2)
    rot = np.eye(4)
    c, s = np.cos(0.6), np.sin(0.6)
    rot[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    rot[:3, 3] = [0.2, -0.1, 0.3]
    shape = {"type": name, "to_world": rot,
             "bsdf": {"type": "diffuse", "reflectance": {"type": "checkerboard"}}}
    sensor = {"type": "perspective", "film": {"type": "hdrfilm", "width": 4, "height": 4,
                                              "rfilter": {"type": "box"}}}
    ours = renderer.load_dict({"type": "scene", "sensor": sensor, "s": shape}).build()
    theirs = mi.load_dict({"type": "scene", "s": {**shape, "to_world": mi.ScalarTransform4f(rot.tolist())}})
    o = rng.normal(size=(3, 400)) * 3
    target = rot[:3, :3] @ rng.uniform(-0.8, 0.8, (3, 400)) + rot[:3, 3:]
    d = target - o
    d /= np.linalg.norm(d, axis=0)
    hit = ours.accel.intersect(o.astype(np.float32), d.astype(np.float32))
    ok = np.flatnonzero(hit.valid)
    si = surface_interaction(ours, hit.prim[ok], hit.u[ok], hit.v[ok], hit.t[ok])
    diffs = []
    for j, k in enumerate(ok):
        m = theirs.ray_intersect(mi.Ray3f(mi.Point3f(*o[:, k]), mi.Vector3f(*d[:, k])))
        if m.is_valid():
            e = np.abs(si.uv[:, j] - np.array(m.uv))
            if name in PERIODIC:
                e[PERIODIC[name]] = min(e[PERIODIC[name]], 1 - e[PERIODIC[name]])
            diffs.append(e.max())
    assert len(diffs) > 100
    assert max(diffs) < tolerance, f"{name}: uv differs from Mitsuba's by up to {max(diffs):.3g}"


def test_textured_rectangle_under_a_uniform_sky_is_its_texture():
    """A diffuse rectangle textured by a checkerboard, seen from above under a constant sky L
    with nothing else in the scene: every point reflects ρ(uv)·L exactly (the irradiance is
    π L). Pixels away from the checks' edges must equal color0 where x < 0, y < 0 and x > 0,
    y > 0 (rectangle uv = ((x + 1)/2, (y + 1)/2), checks of ½), color1 elsewhere — to the
    render's own noise (z-test per pixel, α = 0.01 Šidák over the pixels)."""
    import renderer
    from renderer.verify import sidak
    from scipy import stats as sps

    res = 24
    d = {"type": "scene", "integrator": {"type": "path", "max_depth": 2},
         "sensor": {"type": "perspective", "fov": 30,
                    "to_world": renderer.look_at([0, 0, 8], [0, 0, 0], [0, 1, 0]),
                    "film": {"type": "hdrfilm", "width": res, "height": res, "rfilter": {"type": "box"}}},
         "sky": {"type": "constant", "radiance": 1.5},
         "plane": {"type": "rectangle", "to_world": np.diag([3.0, 3, 1, 1]),
                   "bsdf": {"type": "diffuse", "reflectance": {
                       "type": "checkerboard", "color0": {"type": "rgb", "value": [0.8, 0.2, 0.1]},
                       "color1": {"type": "rgb", "value": [0.1, 0.3, 0.6]}}}}}
    result = renderer.render(renderer.load_dict(d), spp=32, seed=5)
    # the pixel centres in the world: x to the right, y up (row 0 at the top)
    half = 8 * np.tan(np.radians(15))
    c = (np.arange(res) + 0.5) / res * 2 - 1
    x, y = np.meshgrid(c * half, -c * half)
    inside = (np.abs(x) < 2.8) & (np.abs(y) < 2.8)
    # away from the checks' edges (x = 0, y = 0 and the rim) by more than a pixel
    pixel = 2 * half / res
    clear = inside & (np.abs(x) > pixel) & (np.abs(y) > pixel)
    first = (x < 0) == (y < 0)
    rho = np.where(first[..., None], [0.8, 0.2, 0.1], [0.1, 0.3, 0.6])
    expected = 1.5 * rho
    z = (result.image - expected) / np.sqrt(np.maximum(result.variance, 1e-12))
    p = 2 * sps.norm.sf(np.abs(z[clear]))
    assert clear.sum() > 200
    assert p.min() >= sidak(0.01, p.size), f"worst pixel z = {np.abs(z[clear]).max():.2f}"

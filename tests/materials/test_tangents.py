"""Surface tangents ∂p/∂u, ∂p/∂v (what bump and normal maps perturb) against Mitsuba's
`si.dp_du`, `si.dp_dv`.

The built-in shapes' analytic tangents (the derivatives of their parameterisations, carried to
world space by to_world) at Mitsuba's own hit points agree to float32 rounding; through our
loader and Embree (tessellated curved shapes, per-triangle tangents of meshes from their
corners' uv) the same rays give the same tangents within the tessellation's offset of the hit.
"""
import numpy as np
import pytest

from renderer.uv_maps import UV_TANGENTS

from .mitsuba_kit import mitsuba_scalar


def relative_error(ours, theirs, scale=None):
    """Largest |ours − theirs| / |theirs| over the rays (3, k); with `scale`, relative to the
    largest |theirs| instead (tangents that shrink toward a pole keep an absolute error)."""
    norms = np.linalg.norm(theirs, axis=0)
    return float((np.linalg.norm(ours - theirs, axis=0) / (norms.max() if scale else norms)).max())


@pytest.mark.mitsuba
@pytest.mark.parametrize("name", sorted(UV_TANGENTS))
def test_builtin_shape_tangents_match_mitsuba(name):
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
            p = (to_object @ np.r_[np.array(si.p, np.float64), 1])[:3].reshape(3, 1)
            du, dv = UV_TANGENTS[name](p)
            ours.append(np.concatenate([m[:3, :3] @ du, m[:3, :3] @ dv])[:, 0])
            theirs.append(np.r_[np.array(si.dp_du), np.array(si.dp_dv)])
    ours, theirs = np.array(ours).T, np.array(theirs).T
    assert ours.shape[1] > 100
    for k, what in ((slice(0, 3), "dp_du"), (slice(3, 6), "dp_dv")):
        err = relative_error(ours[k], theirs[k])
        assert err < 1e-5, f"{name} {what}: differs from Mitsuba's by {err:.3g} (relative)"


@pytest.mark.mitsuba
@pytest.mark.parametrize("name, tolerance", [("rectangle", 1e-5), ("cube", 1e-5), ("sphere", 1e-2),
                                             ("disk", 3e-3), ("cylinder", 3e-3), ("obj", 1e-5)])
def test_hit_tangents_through_our_loader_match_mitsuba(name, tolerance, tmp_path):
    """A bump-mapped shape loaded by us and by Mitsuba, the same rays: our interaction's
    tangents equal Mitsuba's, relative to the largest tangent (curved shapes: within the
    tessellation's offset of the hit: on the sphere uv moves by up to 2e-3, test_uv.py, which
    turns the tangents by up to π·2e-3)."""
    import renderer
    from renderer.imageio import write_exr
    from renderer.interaction import surface_interaction

    mi = mitsuba_scalar()
    height = tmp_path / "h.exr"
    write_exr(height, np.random.default_rng(0).random((4, 4, 3)).astype(np.float32))
    rng = np.random.default_rng(2)
    rot = np.eye(4)
    c, s = np.cos(0.6), np.sin(0.6)
    rot[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    rot[:3, 3] = [0.2, -0.1, 0.3]
    bsdf = {"type": "bumpmap", "texture": {"type": "bitmap", "filename": str(height), "raw": True},
            "bsdf": {"type": "diffuse"}}
    shape = {"type": name, "to_world": rot, "bsdf": bsdf}
    if name == "obj":
        mesh = tmp_path / "quad.obj"
        # a quad whose texture coordinates are sheared and scaled: ∂p/∂u, ∂p/∂v not orthogonal
        mesh.write_text("v -1 -1 0\nv 1 -1 0.2\nv 1 1 0\nv -1 1 0.3\n"
                        "vt 0 0\nvt 2 0.3\nvt 1.7 1.1\nvt -0.2 0.9\n"
                        "f 1/1 2/2 3/3 4/4\n")
        shape["filename"] = str(mesh)
    sensor = {"type": "perspective", "film": {"type": "hdrfilm", "width": 4, "height": 4,
                                              "rfilter": {"type": "box"}}}
    ours = renderer.load_dict({"type": "scene", "sensor": sensor, "s": shape}).build()
    assert ours.needs_tangents
    theirs = mi.load_dict({"type": "scene", "s": {**shape, "to_world": mi.ScalarTransform4f(rot.tolist())}})
    o = rng.normal(size=(3, 400)) * 3
    target = rot[:3, :3] @ rng.uniform(-0.8, 0.8, (3, 400)) + rot[:3, 3:]
    d = target - o
    d /= np.linalg.norm(d, axis=0)
    hit = ours.accel.intersect(o.astype(np.float32), d.astype(np.float32))
    ok = np.flatnonzero(hit.valid)
    si = surface_interaction(ours, hit.prim[ok], hit.u[ok], hit.v[ok], hit.t[ok])
    mine, theirs_t = [], []
    for j, k in enumerate(ok):
        m = theirs.ray_intersect(mi.Ray3f(mi.Point3f(*o[:, k]), mi.Vector3f(*d[:, k])))
        if m.is_valid() and np.linalg.norm(np.array(m.p) - si.p[:, j]) < 1e-2:
            mine.append(np.r_[si.dp_du[:, j], si.dp_dv[:, j]])
            theirs_t.append(np.r_[np.array(m.dp_du), np.array(m.dp_dv)])
    mine, theirs_t = np.array(mine).T, np.array(theirs_t).T
    assert mine.shape[1] > 100
    for k, what in ((slice(0, 3), "dp_du"), (slice(3, 6), "dp_dv")):
        err = relative_error(mine[k], theirs_t[k], scale=True)
        assert err < tolerance, f"{name} {what}: differs from Mitsuba's by {err:.3g} (relative)"

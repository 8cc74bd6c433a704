"""aov types dp_du, dp_dv (the surface tangents ∂p/∂u, ∂p/∂v) and duv_dx, duv_dy (how uv changes
one pixel over, from the camera's ray differentials scaled by 1/√spp, as Mitsuba's): a closed
form on a rectangle seen by an orthographic camera, and ray by ray against Mitsuba's own ray
differentials and `compute_uv_partials` on its exact shapes."""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.scene.load_dict import load_dict
from renderer.scene.transform import look_at

AOVS = "a:dp_du,b:dp_dv,x:duv_dx,y:duv_dy"


def scene(shape, sensor="perspective", width=32, height=24, spp=16):
    s = {"type": sensor, "to_world": look_at([0.3, -3.5, 0.8], [0, 0, 0], [0, 0, 1]),
         "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}},
         "sampler": {"type": "independent", "sample_count": spp}}
    if sensor == "orthographic":
        s["to_world"] = s["to_world"] @ np.diag([1.3, 1.3, 1.0, 1.0])
    else:
        s["fov"] = 40.0
    return {"type": "scene", "integrator": {"type": "aov", "aovs": AOVS}, "sensor": s,
            "shape": shape}


@pytest.mark.parametrize("spp", [4, 16])
def test_a_rectangle_under_an_orthographic_camera_in_closed_form(spp):
    """Looking straight down at the rectangle scaled by (sx, sy): ∂p/∂u = (2sx, 0, 0) and
    ∂p/∂v = (0, 2sy, 0) everywhere, and one pixel (2c/W of the film's world width 2c) moves uv
    by (2c/W) / (2sx) (or / (2sy)) along one axis, times 1/√spp."""
    sx, sy, c, width = 3.0, 2.5, 2.0, 16
    d = scene({"type": "rectangle", "to_world": np.diag([sx, sy, 1.0, 1.0])}, "orthographic",
              width, width, spp)
    d["sensor"]["to_world"] = look_at([0, 0, 5], [0, 0, 0], [0, 1, 0]) @ np.diag([c, c, 1, 1])
    img = renderer.render(load_dict(d), spp=spp, seed=1).image
    step = 2 * c / width / np.sqrt(spp)
    np.testing.assert_allclose(img[..., 0:3], np.broadcast_to([2 * sx, 0, 0], img[..., 0:3].shape),
                               atol=1e-6)
    np.testing.assert_allclose(img[..., 3:6], np.broadcast_to([0, 2 * sy, 0], img[..., 3:6].shape),
                               atol=1e-6)
    # image x runs along world ∓x, image y along world ∓y: one axis each, the magnitude exact
    np.testing.assert_allclose(np.abs(img[..., 6:8]), np.broadcast_to([step / (2 * sx), 0],
                                                                    img[..., 6:8].shape),
                               rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(np.abs(img[..., 8:10]), np.broadcast_to([0, step / (2 * sy)],
                                                                     img[..., 8:10].shape),
                               rtol=1e-5, atol=1e-7)


def test_the_thin_lens_refuses_uv_derivatives():
    d = scene({"type": "rectangle"}, "thinlens")
    d["sensor"].update(aperture_radius=0.05, focus_distance=3.0)
    with pytest.raises(ValueError, match="duv_dx and duv_dy need ray differentials"):
        renderer.render(load_dict(d), spp=1, seed=0)


FLAT = {
    "rectangle": {"type": "rectangle", "to_world": look_at([0, 0, 0], [0.2, -1, 0.4], [0, 0, 1])
                  @ np.diag([0.9, 0.6, 1, 1])},
    "cube": {"type": "cube", "to_world": np.diag([0.5, 0.6, 0.7, 1.0])},
    "disk": {"type": "disk", "to_world": look_at([0, 0, 0], [0.3, -1, 0.2], [0, 0, 1])},
    "obj_uv": {"type": "obj", "filename": "uvtri.obj",
               "to_world": look_at([0, 0, 0], [0, -1, 0.2], [0, 0, 1])},
    "obj": {"type": "obj", "filename": "tri.obj",
            "to_world": look_at([0, 0, 0], [0, -1, 0.2], [0, 0, 1])},
}
CURVED = {
    "sphere": {"type": "sphere", "center": [0.1, 0.2, 0.3], "radius": 0.8},
    "cylinder": {"type": "cylinder", "p0": [0, 0, -0.6], "p1": [0.1, 0, 0.6], "radius": 0.5},
}


def _to_mitsuba(mi, x, folder):
    if isinstance(x, dict):
        return {k: (str(folder / v) if k == "filename" else _to_mitsuba(mi, v, folder))
                for k, v in x.items()}
    if isinstance(x, np.ndarray) and x.shape == (4, 4):
        return mi.ScalarTransform4f(x.tolist())
    return x


@pytest.mark.mitsuba
@pytest.mark.parametrize("sensor", ["perspective", "orthographic"])
@pytest.mark.parametrize("name", list(FLAT) + list(CURVED))
def test_ray_by_ray_against_mitsuba(name, sensor, tmp_path):
    """The same film positions through both cameras; Mitsuba's ray differentials scaled by
    1/√spp, its intersection and compute_uv_partials. On flat shapes (ours exact) every value
    agrees to 1e-3 relative (measured ≤ 4e-4: float32); on our tessellated sphere and cylinder
    the hit points are the facets', so the median is compared (measured ≤ 4e-4)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    (tmp_path / "uvtri.obj").write_text("v -1 -1 0\nv 1 -1 0.3\nv 0 1 0.1\nvt 0 0\nvt 2 0.5\n"
                                        "vt 0.3 1.5\nf 1/1 2/2 3/3\n")
    (tmp_path / "tri.obj").write_text("v -1 -1 0\nv 1 -1 0.3\nv 0 1 0.1\nf 1 2 3\n")
    spp = 16
    d = scene({**FLAT, **CURVED}[name], sensor, spp=spp)
    ours = load_dict(d, base_dir=tmp_path)
    ours.build()
    aov = ours.integrator
    aov.check_render(ours, spp)
    film = np.random.default_rng(1).uniform(0.05, 0.95, (2, 200))
    o, di = ours.camera.generate_rays(film)
    values = aov.radiance(ours, o, di, None)
    mi_scene = mi.load_dict(_to_mitsuba(mi, d, tmp_path))
    camera = mi_scene.sensors()[0]
    theirs = np.full((10, film.shape[1]), np.nan)
    for k in range(film.shape[1]):
        ray, _ = camera.sample_ray_differential(0.0, 0.5, mi.Point2f(*film[:, k]),
                                                mi.Point2f(0.5, 0.5))
        ray.scale_differential(1 / np.sqrt(spp))
        si = mi_scene.ray_intersect(ray)
        if si.is_valid():
            si.compute_uv_partials(ray)
            theirs[:, k] = np.concatenate([np.array(si.dp_du), np.array(si.dp_dv),
                                           np.array(si.duv_dx), np.array(si.duv_dy)])
    hit = np.isfinite(theirs[0]) & (np.abs(values).sum(0) > 0)
    assert hit.sum() > 50
    for label, rows in (("dp_du", slice(0, 3)), ("dp_dv", slice(3, 6)),
                        ("duv_dx", slice(6, 8)), ("duv_dy", slice(8, 10))):
        a, b = values[rows][:, hit], theirs[rows][:, hit]
        err = np.abs(a - b).max(0) / np.maximum(np.abs(b).max(0), 1e-6)
        worst = float(err.max() if name in FLAT else np.median(err))
        assert worst < 1e-3, f"{name} {sensor} {label}: relative error {worst:.2g}"


def test_inside_moment_the_differentials_follow_the_render_sample_count():
    d = scene({"type": "rectangle", "to_world": np.diag([3.0, 2.5, 1.0, 1.0])}, "orthographic",
              8, 8, spp=64)
    d["sensor"]["to_world"] = look_at([0, 0, 5], [0, 0, 0], [0, 1, 0]) @ np.diag([2, 2, 1, 1])
    d["integrator"] = {"type": "moment", "inner": {"type": "aov", "aovs": "x:duv_dx"}}
    result = renderer.render(load_dict(d), spp=4, seed=0)
    u = result.image[..., result.channels.index("inner.x.U")]
    # one pixel of 2·2/8 world units at 4 spp (scaled by 1/2) over the rectangle's width 6
    assert np.allclose(np.abs(u), 4 / 8 / 2 / 6, rtol=1e-5)

"""`mesh_attribute` textures: PLY vertex and face attributes, read and interpolated as Mitsuba.

A PLY triangle pair with uchar vertex colours (red/green/blue: `vertex_color`, not divided by
255), a float group n_x, n_y, n_z (`vertex_n`) and face colours bar_r/g/b (`face_bar_color`),
loaded by us and by Mitsuba: at the same rays, our texture values equal Mitsuba's
`mesh_attribute` texture's to float32 rounding. And a rendered check in closed form: a plate
whose vertex colours are all ρ, under a uniform sky of radiance 1 seen through one bounce
(max_depth 2, the sky hidden), reads exactly ρ in every pixel.
"""
import numpy as np
import pytest

import renderer
from renderer.bsdfs.base import BSDFFlags
from renderer.integrators.dispatch import hit_attributes
from renderer.interaction import surface_interaction
from renderer.textures.mesh_attribute import MeshAttribute

from .mitsuba_kit import mitsuba_scalar

PLY = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
property float n_x
property float n_y
property float n_z
element face 2
property list uchar int vertex_indices
property float bar_r
property float bar_g
property float bar_b
end_header
-1 -1 0 255 0 0 1 2 3
1 -1 0 0 255 0 4 5 6
1 1 0 0 0 128 7 8 9
-1 1 0 10 20 30 -1 0 0.5
3 0 1 2 0.25 0.5 0.75
3 0 2 3 0.9 0.1 0.3
"""


def scene_dict(path, name, scale=1.0):
    texture = {"type": "mesh_attribute", "name": name, "scale": scale}
    sensor = {"type": "perspective", "film": {"type": "hdrfilm", "width": 4, "height": 4,
                                              "rfilter": {"type": "box"}}}
    return {"type": "scene", "sensor": sensor,
            "m": {"type": "ply", "filename": str(path), "bsdf": {"type": "diffuse", "reflectance": texture}}}


@pytest.mark.mitsuba
@pytest.mark.parametrize("name, scale", [("vertex_color", 1 / 255), ("vertex_n", 0.5), ("face_bar_color", 2.0)])
def test_mesh_attributes_match_mitsuba(name, scale, tmp_path):
    mi = mitsuba_scalar()
    path = tmp_path / "quad.ply"
    path.write_text(PLY)
    d = scene_dict(path, name, scale)
    ours = renderer.load_dict(d).build()
    assert ours.bsdfs[0].flags & BSDFFlags.SPATIALLY_VARYING
    theirs = mi.load_dict({k: v for k, v in d.items() if k != "sensor"})
    texture = mi.load_dict({"type": "mesh_attribute", "name": name, "scale": scale})
    rng = np.random.default_rng(1)
    o = np.vstack([rng.uniform(-0.95, 0.95, (2, 200)), np.full((1, 200), 3.0)])
    d = np.tile([[0.0], [0.0], [-1.0]], (1, 200))
    hit = ours.accel.intersect(o.astype(np.float32), d.astype(np.float32))
    assert hit.valid.all()
    si = surface_interaction(ours, hit.prim, hit.u, hit.v, hit.t)
    got = MeshAttribute(name, scale).eval(hit_attributes(si))
    want = []
    for j in range(200):
        m = theirs.ray_intersect(mi.Ray3f(mi.Point3f(*o[:, j]), mi.Vector3f(*d[:, j])))
        want.append(np.array(texture.eval(m)))
    np.testing.assert_allclose(got, np.array(want).T, rtol=1e-5, atol=1e-6)


def test_vertex_coloured_plate_under_a_uniform_sky_reads_its_colour(tmp_path):
    rho = np.array([0.2, 0.5, 0.8])
    rgb = (rho * 255).round().astype(int)
    path = tmp_path / "plate.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                    + "".join(f"{x} {y} 0 {rgb[0]} {rgb[1]} {rgb[2]}\n" for x, y in ((-9, -9), (9, -9), (9, 9), (-9, 9)))
                    + "3 0 1 2\n3 0 2 3\n")
    d = scene_dict(path, "vertex_color", 1 / 255)
    d["sensor"]["to_world"] = renderer.look_at([0, 0, 2], [0, 0, 0], [0, 1, 0])
    d["sky"] = {"type": "constant", "radiance": {"type": "rgb", "value": [1, 1, 1]}}
    result = renderer.render(renderer.load_dict(d), spp=4, seed=1, integrator="path_bsdf", max_depth=2,
                             hide_emitters=True)
    # one cosine-sampled bounce off a diffuse plate under a uniform sky: every sample is ρ·1
    np.testing.assert_allclose(result.image, np.broadcast_to(rgb / 255, result.image.shape), rtol=1e-5)

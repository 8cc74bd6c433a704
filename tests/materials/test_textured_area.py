"""Textured area emitters: L_e looked up at the uv of hits and of sampled points, points drawn
by the texture as Mitsuba draws them.

- closed form (quadrature): the irradiance E(x) = ∫ L_e(uv) cos θ_x cos θ_y / r² dA at points
  below a tilted rectangle emitter, computed here by Gauss–Legendre over its uv square, equals
  the mean of NEE's weight·cos θ_x (z-tests, α = 0.01 Šidák over every texture × channel), for
  a bilinear and a nearest bitmap (drawn by their luminance), a checkerboard (uniform in uv),
  and, drawn by area (their uv does not tile the square affinely), a sphere carrying a bitmap
  and a PLY plate whose radiance is its vertex colours (mesh_attribute), against quadrature
  over their own triangles;
- consistency: the rays NEE chose hit the emitter where the BSDF path would see it, and there
  `eval` (the hit's uv) equals the sample's L_e and the light sampler's `pdf_area_hit` (MIS's
  density for the hit) equals the sample's pdf;
- χ²: the sampled points' uv against the texture's density (α = 0.01 Šidák over two);
- Mitsuba: its area emitter draws the same density (`pdf_direction`) for the same point.
"""
from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.emitters.uv_sampling import tiles_unit_square, uv_triangles
from renderer.integrators.dispatch import emitter_points
from renderer.integrators.light_sampler import LightSampler
from renderer.interaction import surface_interaction
from renderer.verify import chi2_planar, sidak, z_test_mean

from scenes_for_tests import diffuse, facing, sensor
from .mitsuba_kit import mitsuba_scalar

ALPHA = 0.01
#: a 4 × 4 image with a bright texel, a green one and a black row: luminance sampling matters
TEXELS = np.full((4, 4, 3), 0.3, np.float32)
TEXELS[0, 0] = 10.0
TEXELS[0, 1:] = 0.0
TEXELS[2, 3] = [0.0, 3.0, 0.0]
LIGHT = facing([0.3, 0.1, 1.0], [0.0, 0.3, -1.0], [0.6, 0.4], up=(0, 1, 0))
#: the PLY plate with vertex colours of the textured-tints reference
PLATE = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "maps" / "coloured-plate.ply"


def texel_file(tmp_path):
    path = tmp_path / "texels.exr"
    renderer.write_exr(path, TEXELS)
    return str(path)


def radiance(kind, tmp_path):
    if kind == "mesh_attribute":
        return None                     # set with the PLY plate (emitter_scene)
    if kind == "checkerboard":
        return {"type": "checkerboard", "color0": {"type": "rgb", "value": [0.9, 0.5, 0.1]},
                "color1": 0.2}
    filter_type = "nearest" if kind.endswith("nearest") else "bilinear"
    return {"type": "bitmap", "filename": texel_file(tmp_path), "filter_type": filter_type}


def emitter_scene(kind, tmp_path, shape="rectangle"):
    light = {"type": shape, "bsdf": diffuse(0.0),
             "emitter": {"type": "area", "radiance": radiance(kind, tmp_path)}}
    if shape == "rectangle":
        light["to_world"] = LIGHT
    elif shape == "ply":
        # a plate of 32 triangles whose radiance is its uchar vertex colours × 2/255
        light.update(filename=str(PLATE), to_world=LIGHT)
        light["emitter"]["radiance"] = {"type": "mesh_attribute", "name": "vertex_color",
                                        "scale": 2 / 255}
    else:
        light.update(center=[0.2, 0.0, 1.6], radius=0.5)
    return renderer.load_dict({"type": "scene", "sensor": sensor([0, 0, -3], [0, 0, 0], [0, 1, 0], 30, 4),
                               "light": light}, source=f"<textured {shape} emitter>").build()


def receivers(m):
    """Three points below the emitter, normal +z, each repeated m times: (x (3, 3m), n)."""
    x = np.array([[0.0, 0.0, 0.0], [0.8, -0.3, 0.2], [-0.5, 0.6, -0.1]]).T
    return np.repeat(x, m, axis=1).astype(np.float32), np.array([0.0, 0.0, 1.0])


def rectangle_irradiance(texture, x, n_x, order=8, cells=32):
    """E (3, k) at points x (3, k) with normals n_x from the emitter `LIGHT` whose radiance is
    `texture`: Gauss–Legendre over the uv square, cells × cells pieces of order² nodes each."""
    g, w = np.polynomial.legendre.leggauss(order)
    edges = np.arange(cells) / cells
    nodes = (edges[:, None] + (g[None, :] + 1) / (2 * cells)).ravel()
    weights = np.tile(w / (2 * cells), cells)
    u, v = np.meshgrid(nodes, nodes, indexing="ij")
    wuv = np.outer(weights, weights).ravel()
    uv = np.stack([u.ravel(), v.ravel()])
    L = texture.eval(uv.astype(np.float32)).astype(np.float64)
    M = np.asarray(LIGHT, np.float64)
    local = np.stack([2 * uv[0] - 1, 2 * uv[1] - 1, np.zeros(uv.shape[1]), np.ones(uv.shape[1])])
    y = (M @ local)[:3]
    du, dv = 2 * M[:3, 0], 2 * M[:3, 1]
    jac = np.linalg.norm(np.cross(du, dv))
    n_y = np.cross(du, dv) / jac
    out = []
    for j in range(x.shape[1]):
        d = y - x[:, j:j + 1].astype(np.float64)
        r2 = (d * d).sum(0)
        wi = d / np.sqrt(r2)
        cos_x = np.maximum((n_x[:, None] * wi).sum(0), 0)
        cos_y = np.maximum(-(n_y[:, None] * wi).sum(0), 0)
        out.append((L * (wuv * jac * cos_x * cos_y / r2)).sum(1))
    return np.array(out).T


def nee_contributions(emitter, x, n_x, seed):
    u = np.random.default_rng(seed).random((2, x.shape[1])).astype(np.float32)
    s = emitter.sample_direction(x, u)
    cos_x = np.maximum((n_x[:, None] * s.wi).sum(0), 0)
    return s, s.weight * cos_x


KINDS = ["bitmap-bilinear", "bitmap-nearest", "checkerboard"]


def test_textured_rectangles_are_drawn_by_their_texture(tmp_path):
    for kind in KINDS:
        scene = emitter_scene(kind, tmp_path)
        emitter = scene.area_emitters[0]
        assert emitter.uv_sampler is not None, kind
    # a sphere's and a cube's uv do not tile the square affinely: drawn by area
    sphere = emitter_scene("bitmap-bilinear", tmp_path, shape="sphere")
    assert sphere.area_emitters[0].uv_sampler is None
    t = sphere.emitter_triangles
    corners, affine = uv_triangles(sphere, t.tris)
    assert not (affine and tiles_unit_square(corners))


def test_nee_irradiance_matches_quadrature(tmp_path):
    m = 200_000
    family = (len(KINDS) + 2) * 3 * 3
    results = []
    for kind in KINDS:
        scene = emitter_scene(kind, tmp_path)
        emitter = scene.area_emitters[0]
        x, n_x = receivers(m)
        s, c = nee_contributions(emitter, x, n_x, seed=11)
        expected = rectangle_irradiance(emitter.texture, x[:, ::m], n_x)
        for j in range(3):
            for ch in range(3):
                r = z_test_mean(c[ch, j * m:(j + 1) * m], float(expected[ch, j]), alpha=ALPHA, m=family)
                results.append((kind, j, ch, r))
    # drawn by area (their uv does not tile the square): a bitmap on a sphere, vertex colours
    # on a PLY plate; NEE's mean against quadrature over their own triangles
    for kind, shape, seed in (("bitmap-bilinear", "sphere", 12), ("mesh_attribute", "ply", 13)):
        scene = emitter_scene(kind, tmp_path, shape=shape)
        emitter = scene.area_emitters[0]
        assert emitter.uv_sampler is None
        x, n_x = receivers(m)
        s, c = nee_contributions(emitter, x, n_x, seed=seed)
        expected = triangle_irradiance(scene, emitter, x[:, ::m], n_x)
        for j in range(3):
            for ch in range(3):
                results.append((shape, j, ch, z_test_mean(c[ch, j * m:(j + 1) * m],
                                                          float(expected[ch, j]), alpha=ALPHA, m=family)))
    for kind, j, ch, r in results:
        print(f"{kind} receiver {j} channel {ch}: {r.message}")
    failed = [f"{kind} receiver {j} channel {ch}: {r.message}" for kind, j, ch, r in results if not r.passed]
    assert not failed, "\n".join(failed)


def triangle_irradiance(scene, emitter, x, n_x, order=6):
    """E (3, k) at x from the emitter's own triangles: a Dunavant-free rule, the triangle's
    Gauss–Legendre square collapsed (Duffy), L_e at each node's uv as hits see it."""
    t = emitter.table
    tris = t.tris[t.first[emitter.index]:t.last[emitter.index] + 1]
    g, w = np.polynomial.legendre.leggauss(order)
    g, w = (g + 1) / 2, w / 2
    a, b = np.meshgrid(g, g, indexing="ij")
    wa = np.outer(w, w).ravel()
    a, b = a.ravel(), b.ravel()
    # (a, b) ∈ [0,1]² → barycentrics (a(1 − b), a·b), Jacobian a (times 2·area for dA)
    b1, b2, jac = a * (1 - b), a * b, a
    k, q = tris.size, a.size
    tri = np.repeat(tris, q)
    bb = np.stack([1 - np.tile(b1 + b2, k), np.tile(b1, k), np.tile(b2, k)]).astype(np.float32)
    y, n_y, _, _, at = t.points_on(tri, bb)
    L = emitter.radiance_at(at).astype(np.float64)
    dA = np.repeat(2 * scene.tri_area[tris].astype(np.float64), q) * np.tile(wa * jac, k)
    out = []
    for j in range(x.shape[1]):
        d = y.astype(np.float64) - x[:, j:j + 1]
        r2 = (d * d).sum(0)
        wi = d / np.sqrt(r2)
        cos_x = np.maximum((n_x[:, None] * wi).sum(0), 0)
        cos_y = np.maximum(-(n_y * wi).sum(0), 0)
        out.append((L * (dA * cos_x * cos_y / r2)).sum(1))
    return np.array(out).T


@pytest.mark.parametrize("kind", KINDS)
def test_hits_see_what_nee_sampled(kind, tmp_path):
    scene = emitter_scene(kind, tmp_path)
    emitter = scene.area_emitters[0]
    x, n_x = receivers(2000)
    s, _ = nee_contributions(emitter, x, n_x, seed=5)
    ok = s.pdf > 0
    hit = scene.accel.intersect(x[:, ok], s.wi[:, ok])
    assert hit.valid.all()
    si = surface_interaction(scene, hit.prim, hit.u, hit.v, hit.t)
    at = emitter_points(si, np.arange(hit.prim.size))
    np.testing.assert_allclose(hit.t, s.distance[ok], rtol=1e-4)
    Le = emitter.eval(s.wi[:, ok], si.n, at)
    np.testing.assert_allclose(Le, s.weight[:, ok] * s.pdf[ok], rtol=2e-3, atol=1e-6)
    lights = LightSampler(scene)
    p = lights.pdf_area_hit(x[:, ok], si.p, si.n, si.emitter, si.prim, at)
    np.testing.assert_allclose(p, s.pdf[ok], rtol=2e-3)


@pytest.mark.parametrize("kind", ["bitmap-bilinear", "bitmap-nearest"])
def test_sampled_points_follow_the_texture_density(kind, tmp_path):
    scene = emitter_scene(kind, tmp_path)
    emitter = scene.area_emitters[0]
    sampler = emitter.uv_sampler
    # on the rectangle the uv area per unit surface area is one constant
    ratio = float(sampler.uv_per_area[0])

    def sample(u):
        tri, b, pdf_area = sampler.sample(u)
        at = emitter.table.points_on(tri, b)[4]
        return at.uv, (pdf_area / ratio).astype(np.float32)

    r = chi2_planar(sample, emitter.texture.pdf_position, n=400_000, res=(16, 16), seed=3,
                    alpha=ALPHA, m=2)
    print(f"{kind}: {r.message}")
    assert r.passed, r.message


@pytest.mark.mitsuba
@pytest.mark.parametrize("kind", ["bitmap-bilinear", "bitmap-nearest"])
def test_density_matches_mitsubas(kind, tmp_path):
    """Mitsuba's area emitter on the same rectangle and texture: its pdf_direction for the
    points we sampled equals ours (it draws points by the texture the same way)."""
    mi = mitsuba_scalar()
    scene = emitter_scene(kind, tmp_path)
    emitter = scene.area_emitters[0]
    x, n_x = receivers(50)
    s, _ = nee_contributions(emitter, x, n_x, seed=8)
    theirs = mi.load_dict({"type": "scene", "light": {
        "type": "rectangle", "to_world": mi.ScalarTransform4f(np.asarray(LIGHT).tolist()),
        "emitter": {"type": "area", "radiance": {
            "type": "bitmap", "filename": texel_file(tmp_path), "raw": True,
            "filter_type": "nearest" if kind.endswith("nearest") else "bilinear"}}}})
    em = theirs.emitters()[0]
    got, want = [], []
    for j in np.flatnonzero(s.pdf > 0):
        it = mi.Interaction3f()
        it.p = mi.Point3f(*x[:, j].astype(float))
        ray = mi.Ray3f(it.p, mi.Vector3f(*s.wi[:, j].astype(float)))
        si = theirs.ray_intersect(ray)
        ds = mi.DirectionSample3f(theirs, si, it)
        want.append(em.pdf_direction(it, ds))
        got.append(s.pdf[j])
    np.testing.assert_allclose(got, want, rtol=2e-3)

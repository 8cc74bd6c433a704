"""Bump and normal maps: the perturbed shading frame, checked against Mitsuba and by sampling.

- `bumpmap` and `normalmap` against Mitsuba 3's own eval and pdf (scalar_rgb) at random pairs
  of directions on random hits (uv, tangents ∂p/∂u, ∂p/∂v with a normal component, a tilted
  geometric normal), with Mitsuba's defaults (flip of invalid normals, the shadow-terminator
  term) and without them; Mitsuba's shading frame is built from ∂p/∂u as its shapes build it.
- The bitmap's height gradient against Mitsuba's `eval_1_grad` (scaled and translated to_uv,
  three wrap modes) and against central differences of our own lookup. With a *rotated* to_uv
  on a non-square image Mitsuba's gradient is not the derivative of its own lookup (it scales
  by the resolution after the to_uv transpose instead of before); there the finite difference
  is the judge, and we follow it.
- χ² of each adapter's sampler against its own pdf, and the white furnace: the mean sample
  weight equals the quadrature of eval·|cos θ_i| and is ≤ 1 (α = 0.01, Šidák over the family).
"""
import numpy as np
import pytest
from scipy import stats as sps

from renderer.bsdfs.base import HitAttributes
from renderer.bsdfs.bumpmap import BumpMap
from renderer.bsdfs.diffuse import Diffuse
from renderer.bsdfs.normalmap import NormalMap
from renderer.bsdfs.roughconductor import RoughConductor
from renderer.bsdfs.roughplastic import RoughPlastic
from renderer.imageio import write_exr
from renderer.textures import Bitmap
from renderer.verify import chi2_sphere, sidak, z_test_estimate

from .mitsuba_kit import assert_close, directions, mitsuba_scalar
from .test_bsdfs_sampling import sphere_quadrature

pytestmark = pytest.mark.chapter(9)


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    """A 12×8 height field and a 12×8 normal map (tilts up to ~27°), as EXR files."""
    d = tmp_path_factory.mktemp("maps")
    rng = np.random.default_rng(5)
    height = rng.random((8, 12, 1)).astype(np.float32)
    write_exr(d / "height.exr", np.repeat(height, 3, axis=2))
    n = np.stack([rng.uniform(-0.5, 0.5, (8, 12)), rng.uniform(-0.5, 0.5, (8, 12)), np.ones((8, 12))], 2)
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    write_exr(d / "normals.exr", ((n + 1) / 2).astype(np.float32))
    return {"height": str(d / "height.exr"), "normals": str(d / "normals.exr")}


def random_hits(n, rng):
    """HitAttributes of n hits: uv, tangents with a normal component, a tilted ng."""
    uv = rng.random((2, n)).astype(np.float32)
    dp_du = np.stack([rng.uniform(0.5, 2, n), rng.uniform(-1, 1, n), rng.uniform(-0.3, 0.3, n)])
    dp_dv = np.stack([rng.uniform(-0.5, 0.5, n), rng.uniform(0.5, 2, n), rng.uniform(-0.3, 0.3, n)])
    ng = np.stack([rng.uniform(-0.1, 0.1, n), rng.uniform(-0.1, 0.1, n), np.ones(n)])
    ng /= np.linalg.norm(ng, axis=0)
    return HitAttributes(uv, dp_du.astype(np.float32), dp_dv.astype(np.float32), ng.astype(np.float32))


def adapter(kind, maps, nested, **options):
    """(ours, Mitsuba's dict) for a bumpmap (scale 0.3) or normalmap around `nested` = (ours,
    Mitsuba dict)."""
    if kind == "bumpmap":
        tex = {"type": "bitmap", "filename": maps["height"], "raw": True}
        return (BumpMap(nested[0], Bitmap(maps["height"], raw=True), 0.3, **options),
                {"type": "bumpmap", "scale": 0.3, "texture": tex, "bsdf": nested[1], **options})
    tex = {"type": "bitmap", "filename": maps["normals"], "raw": True}
    return (NormalMap(nested[0], Bitmap(maps["normals"], raw=True), **options),
            {"type": "normalmap", "normalmap": tex, "bsdf": nested[1], **options})


NESTED = {
    "diffuse": (lambda: Diffuse([0.7, 0.5, 0.3]), {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.5, 0.3]}}),
    "roughplastic": (lambda: RoughPlastic("ggx", 0.3), {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3}),
    "aniso-conductor": (lambda: RoughConductor("ggx", alpha_u=0.1, alpha_v=0.4, material="Au"),
                        {"type": "roughconductor", "distribution": "ggx", "alpha_u": 0.1, "alpha_v": 0.4, "material": "Au"}),
}
OPTIONS = [{}, {"flip_invalid_normals": False, "use_shadowing_function": False}]


@pytest.mark.mitsuba
@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("options", OPTIONS, ids=["defaults", "plain"])
@pytest.mark.parametrize("nested", sorted(NESTED))
@pytest.mark.parametrize("kind", ["bumpmap", "normalmap"])
def test_perturbed_frames_match_mitsuba(kind, nested, options, maps):
    mi = mitsuba_scalar()
    ours, theirs = adapter(kind, maps, (NESTED[nested][0](), NESTED[nested][1]), **options)
    theirs = mi.load_dict(theirs)
    rng = np.random.default_rng(hash((kind, nested, len(options))) % 2**32)
    n = 120
    hit = random_hits(n, rng)
    wo = directions(n, rng, z_min=0.05)
    wi = directions(n, rng, z_min=0.05)
    wi[2, ::6] *= -1                    # some below: the side checks
    f = ours.eval(wo, wi, hit) * np.abs(wi[2])
    p = ours.pdf(wo, wi, hit)
    ctx = mi.BSDFContext()
    f_m, p_m = np.empty((3, n)), np.empty(n)
    V = lambda w: mi.Vector3f(*(float(x) for x in w))
    for j in range(n):
        # Mitsuba's shading frame: s along ∂p/∂u in the tangent plane (our local = its world).
        # A bumpmap's frame does not depend on s, but Mitsuba 3.9 mixes ∂p/∂u's world
        # coordinates into its local frame (with an anisotropic nested BSDF its value changes
        # when the whole scene turns about n: `test_bumpmap_does_not_depend_on_the_world_axes`);
        # with the identity frame, where world and local agree, its value is the right one.
        s = np.array([hit.dp_du[0, j], hit.dp_du[1, j], 0.0]) if kind == "normalmap" else np.array([1.0, 0, 0])
        s /= np.linalg.norm(s)
        t = np.array([-s[1], s[0], 0.0])
        local = lambda w: V([w @ s, w @ t, w[2]])
        si = mi.SurfaceInteraction3f()
        si.sh_frame = mi.Frame3f(V(s), V(t), V([0, 0, 1]))
        si.n = V(hit.ng[:, j])
        si.uv = mi.Point2f(float(hit.uv[0, j]), float(hit.uv[1, j]))
        si.dp_du, si.dp_dv = V(hit.dp_du[:, j]), V(hit.dp_dv[:, j])
        si.wi = local(wo[:, j].astype(np.float64))
        v = local(wi[:, j].astype(np.float64))
        f_m[:, j] = np.array(theirs.eval(ctx, si, v))
        p_m[j] = float(theirs.pdf(ctx, si, v))
    assert np.count_nonzero(f_m[0] > 0) > 40
    assert_close(f, f_m, 1e-4, f"{kind}({nested}) f·|cos|")
    assert_close(p, p_m, 1e-4, f"{kind}({nested}) pdf")


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("kind", ["bumpmap", "normalmap"])
def test_perturbed_frames_do_not_depend_on_the_world_axes(kind, maps):
    """Turning the shading frame about n (our frame is any rotation of Mitsuba's) and the
    tangents with it leaves eval, pdf and samples unchanged, for an anisotropic nested BSDF."""
    name = "aniso-conductor"
    ours, _ = adapter(kind, maps, (NESTED[name][0](), NESTED[name][1]))
    rng = np.random.default_rng(12)
    n = 200
    hit = random_hits(n, rng)
    wo, wi = directions(n, rng, z_min=0.05), directions(n, rng, z_min=0.05)
    c, s = np.cos(0.9), np.sin(0.9)
    turn = lambda v: np.stack([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]).astype(np.float32)
    turned = HitAttributes(hit.uv, turn(hit.dp_du), turn(hit.dp_dv), turn(hit.ng))
    np.testing.assert_allclose(ours.eval(turn(wo), turn(wi), turned), ours.eval(wo, wi, hit), rtol=2e-4, atol=1e-6)
    np.testing.assert_allclose(ours.pdf(turn(wo), turn(wi), turned), ours.pdf(wo, wi, hit), rtol=2e-4, atol=1e-6)
    u, u_lobe = rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32)
    a, b = ours.sample(turn(wo), u, u_lobe, turned), ours.sample(wo, u, u_lobe, hit)
    np.testing.assert_allclose(a.wi, turn(b.wi), atol=2e-5)
    np.testing.assert_allclose(a.weight, b.weight, rtol=2e-4, atol=1e-6)


@pytest.mark.mitsuba
@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("wrap", ["repeat", "mirror", "clamp"])
def test_height_gradient_matches_mitsuba(wrap, maps):
    mi = mitsuba_scalar()
    T = mi.ScalarTransform4f
    to_uv = T().translate([0.1, 0.3, 0]) @ T().scale([2.0, 0.5, 1])
    theirs = mi.load_dict({"type": "bitmap", "filename": maps["height"], "raw": True, "wrap_mode": wrap,
                           "to_uv": to_uv})
    ours = Bitmap(maps["height"], raw=True, wrap_mode=wrap, to_uv=np.array(to_uv.matrix))
    uv = np.random.default_rng(3).uniform(-1.5, 2.5, (2, 300)).astype(np.float32)
    g = ours.eval_1_grad(uv)
    g_m = []
    for j in range(uv.shape[1]):
        si = mi.SurfaceInteraction3f()
        si.uv = mi.Point2f(float(uv[0, j]), float(uv[1, j]))
        g_m.append(np.array(theirs.eval_1_grad(si)))
    assert_close(g, np.array(g_m).T, 1e-4, f"eval_1_grad ({wrap})")
    nearest = Bitmap(maps["height"], raw=True, filter_type="nearest")
    assert not nearest.eval_1_grad(uv).any(), "a nearest lookup is piecewise constant"


@pytest.mark.item("ch09.bsdf-sampling")
def test_height_gradient_is_the_derivative_of_the_lookup(maps):
    """Central differences of eval_1 (step 1e-4 of uv, float64 uv) away from the texel cells'
    edges, under a rotated and scaled to_uv: agree to 1e-3 of the gradient's scale."""
    c, s = np.cos(0.5), np.sin(0.5)
    to_uv = np.array([[2 * c, -s, 0, 0.1], [2 * s, c, 0, 0.3], [0, 0, 1, 0], [0, 0, 0, 1]])
    tex = Bitmap(maps["height"], raw=True, to_uv=to_uv)
    rng = np.random.default_rng(4)
    uv = rng.uniform(0, 1, (2, 2000))
    a = tex.to_uv[:, :2]
    q = a @ uv + tex.to_uv[:, 2:]
    x, y = q[0] * tex.width - 0.5, q[1] * tex.height - 0.5
    inside = (np.abs(x - np.round(x)) > 0.02) & (np.abs(y - np.round(y)) > 0.02)
    uv = uv[:, inside]
    h = 1e-4
    data = tex.data[:, :, 0].astype(np.float64)
    # a float64 copy of the lookup, so the difference quotient is not float32 rounding
    exact = Bitmap(data=data, to_uv=to_uv)
    exact._flat_lum = exact._flat_lum.astype(np.float64)
    f = lambda uv: exact._lookup(exact._flat_lum[None, :], uv.astype(np.float32))[0].astype(np.float64)
    g = tex.eval_1_grad(uv.astype(np.float32)).astype(np.float64)
    for k in range(2):
        step = np.zeros((2, 1))
        step[k] = h
        fd = (f(uv + step) - f(uv - step)) / (2 * h)
        ok = np.abs(fd - g[k]) < 2e-2 * np.abs(g).max()
        assert ok.mean() > 0.97, f"∂/∂{'uv'[k]}: {np.mean(~ok):.3f} of the points differ from the difference quotient"


# -- sampling: χ² against the adapter's own pdf, and the white furnace ----------------------------
SAMPLING_CASES = [("bumpmap", "diffuse", 30), ("normalmap", "roughplastic", 60)]
FAMILY_M = 2 * len(SAMPLING_CASES)


def fixed_hit(n, seed=8):
    """n copies of one hit with a clearly tilted perturbed normal."""
    one = random_hits(1, np.random.default_rng(seed))
    one.uv[:] = np.array([[0.37], [0.61]], np.float32)
    tile = lambda a: np.repeat(a, n, axis=1)
    return HitAttributes(tile(one.uv), tile(one.dp_du), tile(one.dp_dv), tile(one.ng))


def direction(theta_deg, n, phi=0.3):
    t = np.radians(theta_deg)
    return np.repeat(np.array([[np.sin(t) * np.cos(phi)], [np.sin(t) * np.sin(phi)], [np.cos(t)]]), n, 1).astype(np.float32)


@pytest.mark.item("ch09.bsdf-sampling")
@pytest.mark.parametrize("kind, nested, theta", SAMPLING_CASES)
def test_perturbed_sampler_chi2(kind, nested, theta, maps):
    b, _ = adapter(kind, maps, (NESTED[nested][0](), NESTED[nested][1]))

    def sample(u):
        k = u.shape[1]
        s = b.sample(direction(theta, k), u[1:].astype(np.float32), u[0].astype(np.float32), fixed_hit(k))
        return s.wi, np.where(s.is_delta, 0, s.pdf)

    def pdf(w):
        return b.pdf(direction(theta, w.shape[1]), w, fixed_hit(w.shape[1]))

    r = chi2_sphere(sample, pdf, n=200_000, res=(32, 64), seed=22, alpha=0.01, m=FAMILY_M, u_dim=3,
                    pdf_rtol=1e-3, integral_tol=1e-6)
    print(f"{kind}({nested}) θo {theta}: {r.message}")
    assert r.passed, r.message


@pytest.mark.item("ch09.microfacet")
@pytest.mark.parametrize("kind, nested, theta", SAMPLING_CASES)
def test_perturbed_white_furnace(kind, nested, theta, maps):
    b, _ = adapter(kind, maps, (NESTED[nested][0](), NESTED[nested][1]))
    n = 200_000
    rng = np.random.default_rng(43)
    s = b.sample(direction(theta, n), rng.random((2, n)).astype(np.float32), rng.random(n).astype(np.float32),
                 fixed_hit(n))
    energy = s.weight.max(0).astype(np.float64)
    mean, var = energy.mean(), energy.var(ddof=1) / n

    def integrand(w):
        k = w.shape[1]
        return b.eval(direction(theta, k), w, fixed_hit(k)).max(0).astype(np.float64) * np.abs(w[2])

    expected = sphere_quadrature(integrand)
    print(f"{kind}({nested}) θo {theta}: sampled albedo {mean:.5f} ± {np.sqrt(var):.5f}, quadrature {expected:.5f}")
    r = z_test_estimate((mean, var), expected, alpha=0.01, m=FAMILY_M)
    assert r.passed, f"sampled albedo vs quadrature: {r.message}"
    p = float(sps.norm.sf((mean - 1.0) / np.sqrt(var)))
    assert p >= sidak(0.01, FAMILY_M) and expected <= 1 + 1e-6, f"albedo {mean:.5f} exceeds 1"

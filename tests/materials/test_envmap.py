"""The `envmap` emitter: Mitsuba's orientation and lookup, and its importance sampler.

- closed forms: on a map coded by direction (a different colour per face of the cube of axes)
  the probes ±X, ±Y, ±Z return the texels Mitsuba's convention puts there (u = 0 looks along
  −Z, ¼ along +X, ½ along +Z, ¾ along −X, v = 0 is +Y); rows are corner-aligned in v, texel
  centres in u wrap around; `scale` multiplies; to_world rotates, a mirror mirrors; a scale or a
  shear is refused with a located one-line error, and a probe of Mitsuba shows why (its sampler
  and its lookup are two different maps then);
- Mitsuba: eval on random directions of a random map with a rotated to_world and a scale
  (and a rotated, mirrored one) equals Mitsuba's `envmap` eval to float32 rounding, and the sampling density equals
  Mitsuba's pdf_direction (the bilinear interpolant of luminance × sin θ, rtol 1e-4);
- the sampler: χ² of its directions against its pdf on structured maps (a bright texel, a
  bright pole row, a black half) in the map's (u, v), from a rotated frame, and on the sphere
  for a smooth map, α = 0.01 Šidák over the four; the
  returned L/p is eval/pdf of the direction returned; pdf integrates to 1 over the sphere;
  the mean of L/p over its own samples is the map's integral ∫ L dω computed here (Welch).
"""
from pathlib import Path

import numpy as np
import pytest

from renderer.emitters.envmap import EnvironmentMap, direction_to_uv, uv_to_direction
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_string
from renderer.verify import chi2_planar, chi2_sphere, z_test_mean

from .mitsuba_kit import mitsuba_scalar

SKY = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "maps" / "sky.exr"


def rotation(axis, degrees):
    a = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    t = np.radians(degrees)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K
    return m


def test_orientation_follows_mitsuba():
    # u = 0 → −Z, ¼ → +X, ½ → +Z, ¾ → −X; v = 0 → +Y, 1 → −Y
    for (u, v), d in [((0.0, 0.5), (0, 0, -1)), ((0.25, 0.5), (1, 0, 0)), ((0.5, 0.5), (0, 0, 1)),
                      ((0.75, 0.5), (-1, 0, 0))]:
        w, _ = uv_to_direction(np.array([u]), np.array([v]))
        np.testing.assert_allclose(w[:, 0], d, atol=1e-12)
        uu, vv = direction_to_uv(np.array(d, np.float64).reshape(3, 1))
        assert (uu[0], vv[0]) == pytest.approx((u, v))
    assert direction_to_uv(np.array([[0.0], [1.0], [0.0]]))[1][0] == 0
    # a 4 × 3 map: each column a colour; u texel-centred: column i at u = (i + ½)/4
    data = np.zeros((3, 4, 3), np.float32)
    data[:, :, 0] = np.arange(4)[None, :]
    data[:, :, 1] = np.arange(3)[:, None]
    env = EnvironmentMap(data=data, scale=2.0)
    probe = lambda d: env.eval(np.array(d, np.float64).reshape(3, 1))[:, 0]
    # the equator (v = ½ is row 1 exactly: corner-aligned rows at v = y/2)
    # −Z is u = 0: halfway between columns 3 and 0 (they wrap), so red = 2·(3 + 0)/2
    np.testing.assert_allclose(probe((0, 0, -1)), [3.0, 2.0, 0], atol=1e-5)
    # +X is u = ¼: between columns 0 and 1
    np.testing.assert_allclose(probe((1, 0, 0)), [1.0, 2.0, 0], atol=1e-5)
    # +Y is the top row, −Y the bottom row
    assert probe((0, 1, 0))[1] == pytest.approx(0) and probe((0, -1, 0))[1] == pytest.approx(4)
    # to_world: rotating the map by 90° about +Y brings what was at −Z to +X... (x → z)
    turned = EnvironmentMap(data=data, scale=2.0, to_world=rotation((0, 1, 0), 90))
    np.testing.assert_allclose(turned.eval(np.array([[-1.0], [0], [0]]))[:, 0], probe((0, 0, -1)), atol=1e-5)
    # a mirror is orthogonal: x → −x reads at +X what the unmirrored map has at −X
    mirrored = EnvironmentMap(data=data, scale=2.0, to_world=np.diag([-1.0, 1, 1, 1]))
    np.testing.assert_allclose(mirrored.eval(np.array([[1.0], [0], [0]]))[:, 0], probe((-1, 0, 0)), atol=1e-5)


SHEAR = np.array([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


@pytest.mark.parametrize("to_world", [np.diag([2.0, 1, 1, 1]), np.diag([2.0, 2, 2, 1]), SHEAR],
                         ids=["scale-x", "uniform-scale", "shear"])
def test_scale_and_shear_are_refused_with_the_file_and_element(to_world):
    matrix = " ".join(f"{x:g}" for x in to_world.ravel())
    xml = f"""<scene version="3.0.0"><emitter type="envmap" id="sky">
      <string name="filename" value="{SKY}"/><transform name="to_world"><matrix value="{matrix}"/></transform>
    </emitter></scene>"""
    with pytest.raises(SceneError, match="orthogonal") as info:
        load_string(xml, source="scaled-sky.xml")
    text = str(info.value)
    assert "scaled-sky.xml" in text and "envmap" in text and "\n" not in text.strip()


@pytest.mark.mitsuba
def test_mitsuba_scaled_envmap_is_two_maps():
    """Why a scale or shear is refused: under to_world = scale(2, 1, 1) Mitsuba's sampler returns
    un-normalised directions A·d(u, v), and its lookup along the unit direction of such a sample
    is not the radiance the sample carries (weight·pdf), so light reaching a point depends on
    whether the path found it by emitter or by BSDF sampling. A rotation keeps both equal."""
    mi = mitsuba_scalar()
    data = np.ones((8, 16, 3), np.float32)
    data[:, :, 0] += np.linspace(0, 3, 8)[:, None]
    rng = np.random.default_rng(21)

    def probe(m):
        env = mi.load_dict({"type": "envmap", "bitmap": mi.Bitmap(data), "to_world": mi.ScalarTransform4f(m.tolist())})
        norms, mismatch = [], []
        for u in rng.random((40, 2)):
            ds, weight = env.sample_direction(mi.Interaction3f(), mi.Point2f(*u))
            d = np.array(ds.d)
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(*(-d / np.linalg.norm(d)))
            norms.append(np.linalg.norm(d))
            mismatch.append(abs(np.array(env.eval(si))[0] / (np.array(weight)[0] * ds.pdf) - 1))
        return max(abs(np.array(norms) - 1)), max(mismatch)

    norm_err, mismatch = probe(rotation((0.3, 1.0, 0.2), 40))
    assert norm_err < 1e-5 and mismatch < 1e-4
    norm_err, mismatch = probe(np.diag([2.0, 1, 1, 1]))
    assert norm_err > 0.1 and mismatch > 0.05


MIRROR_Z = np.diag([1.0, 1, -1, 1])


@pytest.mark.mitsuba
@pytest.mark.parametrize("mirrored", [False, True], ids=["rotation", "rotation-and-mirror"])
def test_eval_matches_mitsuba(tmp_path, mirrored):
    mi = mitsuba_scalar()
    rng = np.random.default_rng(3)
    img = rng.random((6, 10, 3)).astype(np.float32)
    img[2, 3] = 40
    mi.Bitmap(img).write(str(tmp_path / "env.exr"))
    m = rotation((0.3, 1.0, 0.2), 40) @ (MIRROR_Z if mirrored else np.eye(4))
    theirs = mi.load_dict({"type": "envmap", "filename": str(tmp_path / "env.exr"), "scale": 2.5,
                           "to_world": mi.ScalarTransform4f(m.tolist())})
    ours = EnvironmentMap(tmp_path / "env.exr", scale=2.5, to_world=m)
    d = rng.normal(size=(3, 400))
    d /= np.linalg.norm(d, axis=0)
    values = []
    for j in range(d.shape[1]):
        si = mi.SurfaceInteraction3f()
        si.wi = mi.Vector3f(*(-d[:, j]))
        values.append(np.array(theirs.eval(si)))
    np.testing.assert_allclose(ours.eval(d), np.array(values).T, rtol=2e-5, atol=2e-6)


@pytest.mark.mitsuba
@pytest.mark.parametrize("mirrored", [False, True], ids=["rotation", "rotation-and-mirror"])
def test_sampling_density_matches_mitsuba(tmp_path, mirrored):
    """Mitsuba's envmap draws directions by the bilinear interpolant of luminance × sin θ; its
    pdf_direction equals ours at random directions (away from the poles, where a float32
    sin θ loses digits), for a rotated (and a rotated, mirrored) map with a bright texel."""
    mi = mitsuba_scalar()
    rng = np.random.default_rng(13)
    img = (rng.random((7, 12, 3)) ** 3 * 4).astype(np.float32)
    img[2, 3] = 40
    mi.Bitmap(img).write(str(tmp_path / "env.exr"))
    m = rotation((0.3, 1.0, 0.2), 40) @ (MIRROR_Z if mirrored else np.eye(4))
    scene = mi.load_dict({"type": "scene", "env": {
        "type": "envmap", "filename": str(tmp_path / "env.exr"), "scale": 2.5,
        "to_world": mi.ScalarTransform4f(m.tolist())}})
    theirs = scene.emitters()[0]
    ours = EnvironmentMap(tmp_path / "env.exr", scale=2.5, to_world=m)
    d = rng.normal(size=(3, 400))
    d /= np.linalg.norm(d, axis=0)
    away = np.abs((ours.orientation.T @ d)[1]) < 0.995
    want = []
    for j in np.flatnonzero(away):
        it = mi.Interaction3f()
        ds = mi.DirectionSample3f()
        ds.d = mi.Vector3f(*d[:, j])
        want.append(theirs.pdf_direction(it, ds))
    np.testing.assert_allclose(ours.pdf(d[:, away]), want, rtol=1e-4)


def structured_maps():
    rng = np.random.default_rng(4)
    spot = np.full((16, 32, 3), 0.05, np.float32)
    spot[5, 20] = [200, 100, 50]
    pole = np.full((12, 24, 3), 0.1, np.float32)
    pole[0] = 30
    half = rng.random((10, 20, 3)).astype(np.float32)
    half[:, :10] = 0
    return {"bright-texel": spot, "bright-pole": pole, "black-half": half}


MAPS = structured_maps()


CHI2_M = len(MAPS) + 1


@pytest.mark.parametrize("name", list(MAPS))
def test_sampler_chi2_and_weights(name):
    """χ² of the (u, v) the sampler draws against `pdf_uv`, on histogram cells half a texel
    wide that tile the sampler's cells exactly (its density is bilinear on them, which the
    cells' Gauss quadrature integrates exactly); then the solid-angle density is pdf_uv / (2π² sin θ), and L/p
    over its own samples integrates the map (which a wrong Jacobian would miss)."""
    data = MAPS[name]
    h, w = data.shape[:2]
    env = EnvironmentMap(data=data, scale=1.5, to_world=rotation((1, 0.5, 0.2), 30))

    def sample(u):
        uu, vv = env.sample_uv(u)
        return np.stack([uu, vv]), env.pdf_uv(uu, vv)

    r = chi2_planar(sample, lambda x: env.pdf_uv(x[0].astype(np.float64), x[1].astype(np.float64)),
                    n=300_000, res=(2 * w, 2 * (h - 1)), seed=5, alpha=0.01, m=CHI2_M, pdf_rtol=1e-6)
    print(f"envmap {name}: {r.message}")
    assert r.passed, f"{name}: {r.message}"
    # the solid-angle density, away from the poles where sin θ of a float32 direction is exact
    rng = np.random.default_rng(8)
    uu, vv = rng.random(1000), 0.02 + 0.96 * rng.random(1000)
    d, sin_t = uv_to_direction(uu, vv)
    np.testing.assert_allclose(env.pdf(env.orientation @ d), env.pdf_uv(uu, vv) / (2 * np.pi ** 2 * sin_t),
                               rtol=2e-5)
    rng = np.random.default_rng(6)
    d, p, ratio = env.sample(rng.random((2, 100_000)))
    ok = p > 0
    np.testing.assert_allclose(p[ok], env.pdf(d[:, ok]), rtol=1e-6)
    np.testing.assert_allclose(ratio[:, ok], env.eval(d[:, ok]) / p[ok], rtol=1e-5)
    # no light is missed: L/p averages to ∫ L dω (luminance channel mean via the red channel
    # of a grey check: here the first channel), computed by quadrature over (u, v)
    U, V = np.meshgrid((np.arange(1024) + 0.5) / 1024, (np.arange(512) + 0.5) / 512)
    w, sin_t = uv_to_direction(U.ravel(), V.ravel())
    world = env.orientation @ w
    integral = float((env.eval(world)[0] * sin_t).mean() * 2 * np.pi ** 2)
    res = z_test_mean(ratio[0].astype(np.float64), integral, alpha=0.01, m=len(MAPS))
    assert res.passed, f"{name}: ∫ L dω by sampling vs quadrature: {res.message}"


def test_sampler_chi2_on_the_sphere():
    """The same sampler judged on the sphere (cos θ × φ cells of the world frame) for a smooth
    map, whose density has no jumps for the cell quadrature to miss."""
    v = np.linspace(0, 1, 16)[:, None, None]
    u = np.linspace(0, 1, 32, endpoint=False)[None, :, None]
    data = (1.2 + np.sin(2 * np.pi * u) * np.cos(np.pi * v) + 0 * np.ones(3)).astype(np.float32)
    env = EnvironmentMap(data=data, to_world=rotation((0.2, 1, 0.4), 70))
    r = chi2_sphere(lambda uu: env.sample(uu)[:2], env.pdf, n=300_000, res=(32, 64), seed=7,
                    alpha=0.01, m=CHI2_M, quad=(6, 4), integral_tol=2e-3)
    print(f"envmap on the sphere: {r.message}")
    assert r.passed, r.message


PLANE_STRATEGIES = ["path", "path_nee", "path_bsdf"]


@pytest.mark.parametrize("integrator", PLANE_STRATEGIES)
def test_diffuse_plane_under_the_sky_matches_quadrature(integrator):
    """A diffuse plane alone under the reference sky (with its sun): every pixel's expectation
    is ρ/π·E, E = ∫ L cos θ dω over the upper hemisphere (midpoint quadrature of the
    map's own bilinear lookup, 2048 × 512 cells, converged to 4e-5). The pixels' mean at 256 spp
    must agree for MIS, environment sampling alone and BSDF sampling alone (z-test over the 256
    independent pixels, α = 0.01 Šidák over strategies × channels; standard error 0.2 % with
    MIS). The closed-form judge of the materials grid's floor, which is lit the same way."""
    import renderer
    from renderer.scene.transform import look_at

    rho, scale = 0.5, 0.8
    env = EnvironmentMap(SKY, scale=scale)
    U, V = np.meshgrid((np.arange(2048) + 0.5) / 2048, (np.arange(512) + 0.5) / 1024)
    d, sin_t = uv_to_direction(U.ravel(), V.ravel())
    E = (env.eval(d).astype(np.float64) * d[1] * sin_t).sum(1) * 2 * np.pi ** 2 / (2048 * 1024)
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 2},
        "sensor": {"type": "perspective", "fov": 30, "to_world": look_at([0, 2, 0.01], [0, 0, 0], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": 16, "height": 16, "rfilter": {"type": "box"}}},
        "sky": {"type": "envmap", "filename": str(SKY), "scale": scale},
        "plane": {"type": "rectangle", "to_world": np.array(
            [[30, 0, 0, 0], [0, 0, 30, 0], [0, -30, 0, 0], [0, 0, 0, 1]], np.float64),
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [rho] * 3}}}})
    image = renderer.render(scene, spp=256, seed=17, integrator=integrator, max_depth=2).image
    want = rho / np.pi * E
    for c in range(3):
        r = z_test_mean(image[..., c].ravel().astype(np.float64), want[c], alpha=0.01,
                        m=3 * len(PLANE_STRATEGIES))
        print(f"diffuse plane under the sky, {integrator}, channel {c}: {r.message}")
        assert r.passed, f"{integrator} channel {c}: {r.message}"

"""Chapter 9: the light sampler behind next-event estimation (`renderer/integrators/light_sampler.py`, the emitters' own sampling in `renderer/emitters/`).

NEE needs, at a shading point x, a direction ω toward a light and the density of that choice
*per steradian*, so that L_e(y → x)·|cos θ_x| / p(ω) estimates the irradiance. The sampler picks
a light (uniformly, as Mitsuba, or in proportion to power), then a triangle of that light in
proportion to its area and a point y uniformly on it: a density 1/A per unit area, times the
probability of the light. Seen from x, dA = r² dω / |cos θ_y|, so

    p_ω(ω) = p_select · (1/A) · r² / |cos θ_y|.

Checked here:
- points are uniform by area over an emitter made of triangles of very different areas
  (χ² in the emitter's plane, with the sampler's own pdf converted back to area by the test's
  Jacobian), and over the curved triangles of a sphere (χ² of the per-triangle counts);
- `pdf` of a sample equals `pdf_area_hit` for the same point (the density MIS uses when a BSDF
  ray hits the emitter), and the closed form above; `pdf_environment` for sky samples;
- the light-sampling estimate of irradiance equals the closed forms: Lambert's polygon formula
  for a square and a triangle, E = I cos θ / r² for a point light (exact, it has no noise),
  the same times Mitsuba's linear falloff for a spot, E = π L under a uniform sky, and the sum
  of all of them for a scene with every kind of light — with uniform and with power-based
  selection, which must agree with each other;
- the selection probabilities: uniform over lights, or in the ratio of the lights' powers.
Statistical tests: α = 0.01 for the file, Šidák-corrected over its M tests. Shadow rays are not
part of the sampler: these estimates leave visibility out, and so do their closed forms.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.emitters import SpotLight
from renderer.interaction import surface_interaction
from renderer.radiometry import point_light_irradiance, polygon_irradiance, uniform_sky_irradiance
from renderer.verify import chi2_from_counts, chi2_planar, two_estimate_test, z_test_estimate

from scenes_for_tests import rgb, sensor

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.light-sampling")]

ALPHA = 0.01
# χ²: fan square, sphere triangles, light choice (uniform, power) = 4;
# z: square (2 points), triangle, sky, all lights (uniform, power) = 6; two-sample: 1
M = 11
N = 400_000           # light samples per irradiance estimate
FLOAT32 = 2.0 ** -24

#: the fan emitter: the square [-1, 1]² at height 1, facing down, cut into six triangles of
#: very different areas (0.42, 0.28, 0.5, 1.3, 0.45, 1.05) around an off-centre point
FAN_CENTRE = (0.5, -0.3)
FAN_RIM = [(-1, -1), (0.2, -1), (1, -1), (1, 1), (-1, 1), (-1, 0.4)]   # counter-clockwise from above
FAN_HEIGHT = 1.0
#: its corners counter-clockwise seen from below, its lit side (for Lambert's formula)
SQUARE_CORNERS = np.array([[-1, -1, 1], [-1, 1, 1], [1, 1, 1], [1, -1, 1]], float).T
#: a tilted triangle emitter, counter-clockwise seen from its lit side (which faces the origin)
TRIANGLE = np.array([[2.1, 0.3, 1.6], [2.8, 0.9, 1.1], [3.3, -0.2, 1.4]], float).T
#: the spot light of the all-lights scene: from, to (its axis)
SPOT = ([-0.5, -0.4, 0.9], [-0.9, 0.5, 0.0])


def write_obj(path, vertices, faces):
    with open(path, "w") as f:
        for v in vertices:
            f.write("v {:.9g} {:.9g} {:.9g}\n".format(*v))
        for t in faces:
            f.write("f {} {} {}\n".format(*(int(i) + 1 for i in t)))
    return str(path)


def fan_obj(folder):
    vertices = [(FAN_CENTRE[0], FAN_CENTRE[1], FAN_HEIGHT)] + [(x, y, FAN_HEIGHT) for x, y in FAN_RIM]
    k = len(FAN_RIM)
    # clockwise from above = counter-clockwise around the downward normal
    faces = [(0, 1 + (i + 1) % k, 1 + i) for i in range(k)]
    return write_obj(folder / "fan.obj", vertices, faces)


def triangle_obj(folder):
    # polygon_irradiance's order (counter-clockwise seen from the lit side) is Mitsuba's winding
    return write_obj(folder / "triangle.obj", TRIANGLE.T, [(0, 1, 2)])


def area(obj, radiance):
    return {"type": "obj", "filename": obj, "bsdf": {"type": "diffuse", "reflectance": rgb(0.0)},
            "emitter": {"type": "area", "radiance": rgb(radiance)}}


def light_scene(**shapes_and_lights):
    d = {"type": "scene", "sensor": sensor([0, -3, 0.5], [0, 0, 0.5], [0, 0, 1], 40, 8)}
    d.update(shapes_and_lights)
    return renderer.load_dict(d, source="<light sampler test>")


@pytest.fixture(scope="module")
def objs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lights")
    return {"fan": fan_obj(folder), "triangle": triangle_obj(folder)}


def column(v, n):
    return np.repeat(np.asarray(v, np.float32).reshape(3, 1), n, axis=1)


def draw(sampler, x, n, seed):
    """n light samples at the point x (3,), with fixed-seed uniforms (3, n)."""
    u = np.random.default_rng(seed).random((3, n), dtype=np.float32)
    return sampler.sample(column(x, n), u)


def irradiance_estimate(ls, normal, channel=0):
    """(mean, variance of the mean) of L_e/p · max(cos θ, 0): one sample of E per light sample."""
    cos = np.maximum((np.asarray(normal, np.float64)[:, None] * ls.wi).sum(0), 0.0)
    f = ls.radiance_over_pdf[channel].astype(np.float64) * cos
    return f.mean(), f.var(ddof=1) / f.size, f


def trace(scene, x, wi):
    """The surface each direction hits from x: (hit, SurfaceInteraction of the hits)."""
    o = np.ascontiguousarray(x, np.float32)
    d = np.ascontiguousarray(wi, np.float32)
    hit = scene.accel.intersect(o, d)
    si = surface_interaction(scene, hit.prim[hit.valid], hit.u[hit.valid], hit.v[hit.valid],
                             hit.t[hit.valid])
    return hit, si


# ------------------------------------------------------------------------------------------
# where the points land
# ------------------------------------------------------------------------------------------

def test_points_are_uniform_by_area_over_triangles_of_different_areas(objs):
    """χ² of the sampled points in the emitter's plane against the uniform density 1/4 on
    the square; the sampler's pdf per steradian, turned back into a density per unit area with
    the Jacobian |cos θ_y| / r², must be that 1/4 too. Choosing the triangle uniformly instead
    of by area would crowd the small triangles."""
    scene = light_scene(fan=area(objs["fan"], 3.0))
    tri_area = scene.build().tri_area
    assert np.ptp(tri_area) > 1.0, f"the fan's triangles should differ in area: {tri_area}"
    sampler = scene.light_sampler("uniform")
    x = np.array([0.1, 0.2, 0.0])

    def sample(u):
        ls = sampler.sample(column(x, u.shape[1]), u.astype(np.float32))
        y = x[:, None] + ls.wi.astype(np.float64) * ls.distance
        cos_y = np.abs(ls.wi[2].astype(np.float64))          # the emitter's normal is -z
        return y[:2], ls.pdf * cos_y / ls.distance.astype(np.float64) ** 2

    r = chi2_planar(sample, lambda p: np.full(p.shape[1], 0.25), domain=((-1, 1), (-1, 1)),
                    n=1_000_000, res=(24, 24), seed=1, u_dim=3, alpha=ALPHA, m=M)
    print(f"fan emitter, {len(tri_area)} triangles: {r.message}")
    assert r.passed, r.message


def test_triangles_of_a_sphere_are_chosen_in_proportion_to_their_area():
    """From the centre of an emitting sphere every sampled point is seen along its own ray:
    the triangle the ray hits is the one the point was drawn on. χ² of the per-triangle counts
    against n·A_k/A (1e6 samples). The same points check, on interpolated normals, that the
    reported pdf is `pdf_area_hit` of the hit point and the closed form p_select/A·r²/|cos θ_y|."""
    scene = light_scene(ball={"type": "sphere", "radius": 1.0, "bsdf": {"type": "diffuse"},
                              "emitter": {"type": "area", "radiance": rgb(1.0)}})
    scene.build()
    assert scene.has_smooth
    # the lesson's strategy (by default a sphere is drawn by its cone, by area only from inside)
    sampler = scene.light_sampler("uniform", "area")
    n = 1_000_000
    x = column([0, 0, 0], n)
    ls = draw(sampler, [0, 0, 0], n, seed=2)
    hit, si = trace(scene, x, ls.wi)
    assert hit.valid.all(), f"{(~hit.valid).sum()} rays from the centre missed the sphere"
    counts = np.bincount(hit.prim, minlength=scene.tri_area.size)
    expected = n * scene.tri_area.astype(np.float64) / scene.tri_area.sum()
    r = chi2_from_counts(counts, expected, alpha=ALPHA, m=M,
                         describe=lambda i: f"triangle {i} (area {scene.tri_area[i]:.3g})")
    print(f"sphere, {scene.tri_area.size} triangles, areas {scene.tri_area.min():.3g}"
          f"–{scene.tri_area.max():.3g}: {r.message}")
    assert r.passed, r.message

    assert np.abs(si.distance - ls.distance).max() < 1e-4, "the sampled point is not where its ray hits"
    p_hit = sampler.pdf_area_hit(x, si.p, si.n, si.emitter)
    d2 = (si.p.astype(np.float64) ** 2).sum(0)
    cos_y = np.abs((si.n.astype(np.float64) * si.p).sum(0)) / np.sqrt(d2)
    closed = 1.0 / float(scene.tri_area.sum()) * d2 / cos_y
    for name, other in (("pdf_area_hit", p_hit), ("p_select/A · r²/|cos θ_y|", closed)):
        rel = np.abs(ls.pdf / other - 1).max()
        assert rel < 1e-4, f"sample pdf vs {name}: relative difference up to {rel:.3g}"


# ------------------------------------------------------------------------------------------
# densities and selection
# ------------------------------------------------------------------------------------------

def all_lights_scene(objs):
    """Two area lights (the fan, radiance 3; the triangle, radiance 8), a point light, a
    spot light and a constant sky — every kind the sampler knows."""
    scene = light_scene(
        fan=area(objs["fan"], 3.0), triangle=area(objs["triangle"], 8.0),
        bulb={"type": "point", "position": [0.6, 0.5, 0.8], "intensity": rgb(0.5)},
        sky={"type": "constant", "radiance": rgb(0.25)})
    scene.lights.append(SpotLight(renderer.look_at(*SPOT, [0, 1, 0]), 2.0, cutoff_angle=50.0))
    return scene


@pytest.mark.parametrize("selection", ["uniform", "power"])
def test_the_sampler_reports_the_density_it_samples(objs, selection):
    """Every sample's pdf is what `pdf_area_hit` (area lights) or `pdf_environment` (the sky)
    gives for the same direction, delta lights report pdf 0 and is_delta; the lights are
    chosen with the probabilities those densities imply (χ² of the counts): 1/5 each when
    uniform, and with power selection the two area lights in the ratio of π·A·L_e."""
    scene = all_lights_scene(objs)
    sampler = scene.light_sampler(selection)
    n = 400_000
    x0 = np.array([0.1, 0.3, -0.2])
    ls = draw(sampler, x0, n, seed=3 + (selection == "power"))
    x = column(x0, n)
    env = ~np.isfinite(ls.distance)
    delta = ls.is_delta
    surf = ~env & ~delta
    assert np.all(ls.pdf[delta] == 0), "delta lights must report pdf 0 (no BSDF ray finds them)"
    assert np.all(ls.pdf[surf] > 0) and np.all(ls.pdf[env] > 0)
    np.testing.assert_allclose(ls.pdf[env], sampler.pdf_environment(ls.wi[:, env]), rtol=1e-6,
                               err_msg="sky samples: pdf vs pdf_environment")

    hit, si = trace(scene, x[:, surf], ls.wi[:, surf])
    assert hit.valid.all() and np.all(si.emitter >= 0), "an area-light sample does not lie on an emitter"
    assert np.abs(si.distance - ls.distance[surf]).max() < 1e-4
    p_hit = sampler.pdf_area_hit(x[:, surf], si.p, si.n, si.emitter)
    rel = np.abs(ls.pdf[surf] / p_hit - 1).max()
    assert rel < 1e-4, f"area-light samples: pdf vs pdf_area_hit differ by up to {rel:.3g}"

    # the probability of each light, from the densities the sampler reports
    d = ls.distance[surf].astype(np.float64)
    cos_y = np.abs((si.n * ls.wi[:, surf]).sum(0))
    emitter_area = np.bincount(scene.tri_emitter[scene.tri_emitter >= 0],
                               weights=scene.tri_area[scene.tri_emitter >= 0])
    p_light = ls.pdf[surf] * cos_y / d ** 2 * emitter_area[si.emitter]   # p_select of the light
    p_area = [float(np.median(p_light[si.emitter == e])) for e in range(2)]
    for e in range(2):
        spread = np.ptp(p_light[si.emitter == e]) / p_area[e]
        assert spread < 1e-3, f"area light {e}: p_select varies by {spread:.3g} across its points"
    p_env = float(ls.pdf[env][0]) * 4 * np.pi
    if selection == "uniform":
        np.testing.assert_allclose(p_area + [p_env], 0.2, rtol=1e-4,
                                   err_msg="uniform selection: each of the five lights has 1/5")
    else:
        powers = [np.pi * emitter_area[e] * L for e, L in enumerate((3.0, 8.0))]
        ratio = p_area[0] / p_area[1]
        assert ratio == pytest.approx(powers[0] / powers[1], rel=1e-4), (
            f"power selection: the fan/triangle probabilities are in the ratio {ratio:.4g}, "
            f"their powers in {powers[0] / powers[1]:.4g}")
    counts = [int((si.emitter == 0).sum()), int((si.emitter == 1).sum()), int(delta.sum()), int(env.sum())]
    probs = np.array(p_area + [1 - sum(p_area) - p_env, p_env])
    r = chi2_from_counts(counts, n * probs, alpha=ALPHA, m=M,
                         describe=lambda i: ("fan", "triangle", "point + spot", "sky")[i])
    print(f"{selection} selection, p = {np.round(probs, 4).tolist()}: {r.message}")
    assert r.passed, r.message


# ------------------------------------------------------------------------------------------
# irradiance by light sampling, against closed forms
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("where", ["below", "tilted-outside"])
def test_irradiance_under_a_square_emitter_matches_lambert(objs, where):
    x, normal = {"below": ([0.1, 0.2, 0.0], [0, 0, 1]),
                 "tilted-outside": ([1.8, -0.6, 0.3], [-0.45, 0.15, 0.88])}[where]
    normal = np.asarray(normal) / np.linalg.norm(normal)
    L = 3.0
    sampler = light_scene(fan=area(objs["fan"], L)).light_sampler()
    mean, var, _ = irradiance_estimate(draw(sampler, x, N, seed=5 + len(where)), normal)
    E = float(polygon_irradiance(np.array(x, float)[:, None], normal[:, None], SQUARE_CORNERS, L)[0])
    r = z_test_estimate((mean, var), E, alpha=ALPHA, m=M)
    print(f"square emitter, point {where}: {r.message}")
    assert r.passed, r.message


def test_irradiance_under_a_tilted_triangle_matches_lambert(objs):
    L = 8.0
    x, normal = np.array([0.05, 0.1, 0.0]), np.array([0.2, 0.1, 1.0]) / np.sqrt(1.05)
    sampler = light_scene(triangle=area(objs["triangle"], L)).light_sampler()
    mean, var, _ = irradiance_estimate(draw(sampler, x, N, seed=7), normal)
    E = float(polygon_irradiance(x[:, None], normal[:, None], TRIANGLE, L)[0])
    r = z_test_estimate((mean, var), E, alpha=ALPHA, m=M)
    print(f"triangle emitter: {r.message}")
    assert r.passed, r.message


def test_nothing_reaches_the_back_of_an_area_light(objs):
    """Area lights are one-sided: above the fan (its back) every sample carries 0."""
    sampler = light_scene(fan=area(objs["fan"], 3.0)).light_sampler()
    ls = draw(sampler, [0.2, 0.1, 1.5], 10_000, seed=8)
    assert np.all(ls.radiance_over_pdf == 0), f"the back of the light sends {ls.radiance_over_pdf.max()}"


def test_point_light_irradiance_is_exact():
    """One point light: every sample is the same, E = I cos θ / r², to float32 rounding."""
    I, pos = 2.5, np.array([0.3, -0.2, 1.2])
    sampler = light_scene(plane={"type": "rectangle"},
                          bulb={"type": "point", "position": pos.tolist(), "intensity": rgb(I)}).light_sampler()
    x, normal = np.array([-0.4, 0.5, 0.0]), np.array([0.3, 0.0, 1.0]) / np.sqrt(1.09)
    ls = draw(sampler, x, 1000, seed=9)
    assert ls.is_delta.all() and np.all(ls.pdf == 0)
    _, _, f = irradiance_estimate(ls, normal)
    r = np.linalg.norm(pos - x)
    E = float(point_light_irradiance(I, r, np.dot(normal, (pos - x) / r)))
    err = np.abs(f / E - 1).max()
    assert err < 16 * FLOAT32, f"point light: samples {f.min():.7g}–{f.max():.7g} vs I cos θ / r² = {E:.7g}"
    np.testing.assert_allclose(ls.distance, r, rtol=1e-6)


def test_spot_light_irradiance_follows_mitsubas_falloff():
    """A spot pointing straight down (cutoff 30°, beam 20°): at angle θ from its axis,
    E = I · s(θ) · cos θ_x / r² with s = 1 inside the beam, (cutoff − θ)/(cutoff − beam) on the
    ramp and 0 beyond the cutoff; exact per sample."""
    I, h, cutoff, beam = 4.0, 1.5, 30.0, 20.0
    scene = light_scene(plane={"type": "rectangle"})
    scene.lights = [SpotLight(renderer.look_at([0, 0, h], [0, 0, 0], [0, 1, 0]), I, cutoff, beam)]
    sampler = scene.light_sampler()
    for angle in (0.0, 12.0, 19.0, 22.5, 27.0, 29.5, 31.0, 60.0):
        x = np.array([h * np.tan(np.radians(angle)), 0.0, 0.0])
        _, _, f = irradiance_estimate(draw(sampler, x, 64, seed=10), [0, 0, 1])
        s = 1.0 if angle <= beam else max(0.0, (cutoff - angle) / (cutoff - beam))
        r = np.linalg.norm(x - [0, 0, h])
        E = I * s * (h / r) / r ** 2
        assert np.abs(f - E).max() <= 1e-5 * I, (
            f"spot at {angle}° from its axis: E = {f[0]:.6g}, expected I·s·cos/r² = {E:.6g} (s = {s:.4g})")


def test_irradiance_under_a_uniform_sky_is_pi_L():
    L = 0.7
    sampler = light_scene(plane={"type": "rectangle"}, sky={"type": "constant", "radiance": rgb(L)}).light_sampler()
    normal = np.array([0.3, -0.5, 0.81])
    normal /= np.linalg.norm(normal)
    mean, var, _ = irradiance_estimate(draw(sampler, [0.0, 0.0, 0.0], N, seed=11), normal)
    r = z_test_estimate((mean, var), float(uniform_sky_irradiance(L)), alpha=ALPHA, m=M)
    print(f"uniform sky: {r.message}")
    assert r.passed, r.message


def test_uniform_and_power_selection_give_the_same_irradiance(objs):
    """All five lights at once, unoccluded: E is the sum of the closed forms, whichever way
    the lights are chosen."""
    scene = all_lights_scene(objs)
    x, normal = np.array([0.1, 0.3, -0.2]), np.array([0.1, -0.2, 1.0]) / np.sqrt(1.05)
    E = float(polygon_irradiance(x[:, None], normal[:, None], SQUARE_CORNERS, 3.0)[0]
              + polygon_irradiance(x[:, None], normal[:, None], TRIANGLE, 8.0)[0]
              + uniform_sky_irradiance(0.25))
    bulb = np.array([0.6, 0.5, 0.8]) - x
    E += float(point_light_irradiance(0.5, np.linalg.norm(bulb), np.dot(normal, bulb) / np.linalg.norm(bulb)))
    # the spot: axis from its position to its target, cutoff 50°, beam ¾ of it (Mitsuba's default)
    origin, target = np.array(SPOT[0]), np.array(SPOT[1])
    axis = (target - origin) / np.linalg.norm(target - origin)
    to_x = x - origin
    r_spot = np.linalg.norm(to_x)
    angle = np.degrees(np.arccos(np.dot(axis, to_x) / r_spot))
    s = 1.0 if angle <= 37.5 else max(0.0, (50.0 - angle) / (50.0 - 37.5))
    assert 0 < s < 1, f"the point should lie on the spot's ramp (angle {angle:.3g}°)"
    E += 2.0 * s * max(np.dot(normal, -to_x / r_spot), 0) / r_spot ** 2

    estimates = {}
    for k, selection in enumerate(("uniform", "power")):
        mean, var, _ = irradiance_estimate(draw(scene.light_sampler(selection), x, N, seed=12 + k), normal)
        estimates[selection] = (mean, var)
        r = z_test_estimate((mean, var), E, alpha=ALPHA, m=M)
        print(f"all lights, {selection} selection: {r.message}")
        assert r.passed, f"{selection} selection: {r.message}"
    r = two_estimate_test(estimates["uniform"], estimates["power"], alpha=ALPHA, m=M)
    print(f"uniform vs power: {r.message}; variance ratio uniform/power "
          f"{estimates['uniform'][1] / estimates['power'][1]:.3g}")
    assert r.passed, r.message

"""Chapter 9: next-event estimation (`path_nee`): sample the lights, trace a shadow ray.

At every non-delta vertex x the direct light is estimated from one light sample y:

    L_direct ≈ f(x, ω_o, ω_i) · |cos θ_i| · L_e(y → x) / p(ω_i)      (0 when y is hidden),

with p per steradian (`renderer.integrators.light_sampler`). Emission that a BSDF-sampled ray then happens to hit
is *not* added again (it would be counted twice), except after a delta bounce (a mirror), where
no light sample could have found it.

Checked here, each against a closed form computed in the test:
- a diffuse plane under a square light, small and large: L = ρ/π · E (Lambert's polygon
  formula), averaged over each pixel's footprint by Gauss–Legendre; per-quadrant z-tests;
- on a small Cornell box, NEE and BSDF sampling (`path_bsdf`) agree (two-sample tests per quadrant
  and channel);
- NEE's variance under a small bright light is lower than BSDF sampling's, by a measured
  factor (an F-test on the image averages of independent renders);
- a point light over the plane: L = ρ/π · I cos θ / r²; BSDF sampling can never hit a point
  light (a delta in position), so `path_bsdf` renders exactly 0;
- a spot light: inside its beam exactly the point light's image, beyond its cutoff exactly 0,
  and Mitsuba's linear falloff in between; against Mitsuba's own render when it is installed;
- a Lambertian cube under a constant sky: ρ·L_env with light samples of the sky; a tinted
  mirror under the sky and an emitter seen only in a mirror: exact, because emission found
  after a delta bounce keeps its full weight;
- a plane lit by a point light and seen in a tinted mirror: the light sample at the second
  vertex carries the throughput β (the tint, exactly) and the mirrored closed form.
Statistical tests: α = 0.01 for the file, Šidák-corrected over its M tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

import renderer
from renderer.verify import image_z_test
from renderer.radiometry import polygon_irradiance
from renderer.scene import transform as tf
from renderer.verify import sidak, two_estimate_test, z_test_estimate

from scenes_for_tests import (agree_with_each_other, cornell_box, cube_coverage, cube_under_sky,
                              diffuse, facing, failures, footprint_rays, mirror_to_emitter,
                              pixel_average, quadrants, rgb, sensor, summary)

pytestmark = pytest.mark.chapter(9)

ALPHA = 0.01
# z-tests: two square lights (4 quadrants each), point light (4 quadrants + 1 image test),
# spot (4 quadrants + the ramp), the cube under the sky (1), the two small-light means (2);
# two-sample: Cornell box (4 quadrants × 3 channels), Mitsuba's spot (4 quadrants + the ramp);
# the plane seen in a mirror: 1; F-test: 1
M = 8 + 5 + 5 + 1 + 2 + 12 + 5 + 1 + 1
FLOAT32 = 2.0 ** -24
ALBEDO = 0.8

# --------------------------------------------------------------------------------------------
# scenes: a diffuse plane under one light, with the light's irradiance in closed form
# --------------------------------------------------------------------------------------------

LIGHT_HEIGHT = 1.0


def plane_scene(lights: dict, albedo=ALBEDO, res=16, spp=64):
    """The plane z = 0 (diffuse ρ, 20 × 20), seen from (0, −2, 0.9) looking at the origin, under
    `lights` (a dict of Mitsuba emitters or emitting shapes). No camera ray can reach anything
    above height 0.9: every pixel sees the plane."""
    d = {"type": "scene",
         "sensor": sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, res, spp=spp),
         "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]), "bsdf": diffuse(albedo)}}
    d.update(lights)
    return d


def square_light(half, radiance):
    """A one-sided square emitter (side 2·half) at LIGHT_HEIGHT facing down, with a black BSDF."""
    return {"light": {"type": "rectangle",
                      "to_world": facing([0, 0, LIGHT_HEIGHT], [0, 0, -1], half, up=(0, 1, 0)),
                      "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(radiance)}}}


def square_corners(half):
    """The square light's corners, counter-clockwise seen from below (its lit side)."""
    h = half
    return np.array([[-h, -h, LIGHT_HEIGHT], [-h, h, LIGHT_HEIGHT], [h, h, LIGHT_HEIGHT],
                     [h, -h, LIGHT_HEIGHT]], float).T


def square_light_irradiance(half, radiance):
    corners = square_corners(half)
    return lambda x: polygon_irradiance(x, np.tile([[0.0], [0.0], [1.0]], (1, x.shape[1])), corners, radiance)


def point_irradiance(position, intensity, falloff=None):
    """E = I · s(ω) · cos θ / r² on the plane z = 0 (normal +z); s = 1 for a point light."""
    position = np.asarray(position, float)

    def E(x):
        to_light = position[:, None] - x
        r2 = (to_light * to_light).sum(0)
        cos = np.maximum(to_light[2] / np.sqrt(r2), 0.0)
        s = 1.0 if falloff is None else falloff(-to_light / np.sqrt(r2))
        return intensity * s * cos / r2
    return E


def spot_falloff(axis, cutoff_deg, beam_deg):
    """Mitsuba's spot profile, written out here: 1 inside the beam, linear in the angle down
    to 0 at the cutoff, 0 beyond (float64, independent of renderer.emitters)."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)

    def s(directions):
        angle = np.degrees(np.arccos(np.clip((axis[:, None] * directions).sum(0), -1, 1)))
        ramp = (cutoff_deg - angle) / (cutoff_deg - beam_deg)
        return np.where(angle <= beam_deg, 1.0, np.where(angle < cutoff_deg, ramp, 0.0))
    return s


def footprint_points(scene, order):
    """Plane points (3, H·W·order²) seen through an order × order Gauss–Legendre rule inside
    each pixel (film coordinates, the box filter), with the rule's weights (order²,)."""
    o, d, weights = footprint_rays(scene, order)
    t = -o[2] / d[2]
    return o + t * d, weights


def plane_image(scene, irradiance, albedo=ALBEDO, order=8):
    """The expected image (H, W): ρ/π · E(x) averaged over each pixel's footprint."""
    cam = scene.camera
    x, w = footprint_points(scene, order)
    L = albedo / np.pi * irradiance(x)
    return (L.reshape(cam.height, cam.width, -1) * w).sum(-1)


def against_closed_form(result, expected, masks, m=None, channel=0):
    """z-tests of the average over each mask of one channel against the expected image, at
    α = 0.01 Šidák-corrected over m tests (default: this file's M)."""
    out = []
    for mask in masks:
        mean, var = pixel_average(result, mask)
        out.append(z_test_estimate((mean[channel], var[channel]), expected[mask].mean(), alpha=ALPHA,
                                   m=m or M))
    return out


def replicate(scene, integrator, k, spp, seed, **params):
    """Image averages (k, 3) of k independent renders, and their total render time."""
    means, seconds = [], 0.0
    for i in range(k):
        r = renderer.render(scene, spp=spp, seed=seed + i, integrator=integrator, **params)
        means.append(r.image.astype(float).mean((0, 1)))
        seconds += r.stats["time_s"]
    return np.array(means), seconds


def variance_ratio_test(a, b, alpha, m):
    """One-sided F-test that the image averages a (k,) vary more than b (k,):
    (ratio of the sample variances, p-value of H0: Var a ≤ Var b, passed = p < α_test)."""
    ratio = a.var(ddof=1) / b.var(ddof=1)
    p = float(sps.f.sf(ratio, a.size - 1, b.size - 1))
    return ratio, p, p < sidak(alpha, m)


def mitsuba_dict(d):
    """A copy of a scene dict with every 4 × 4 transform turned into Mitsuba's type."""
    import mitsuba as mi

    def convert(v):
        if isinstance(v, dict):
            return {k: convert(x) for k, x in v.items()}
        if isinstance(v, np.ndarray) and v.shape == (4, 4):
            return mi.ScalarTransform4f(v.tolist())
        return v
    return convert(d)


def mitsuba_render(d, spp, chunks=16, seed=0):
    """Mitsuba's path tracer (scalar_rgb) on the scene dict: per-pixel mean (H, W, 3) and the
    variance of that mean from the spread of `chunks` renders with different seeds."""
    mi = pytest.importorskip("mitsuba", reason="Mitsuba 3 is not installed (pip install mitsuba)")
    previous = mi.variant()
    mi.set_variant("scalar_rgb")
    try:
        scene = mi.load_dict(mitsuba_dict({"integrator": {"type": "path"}, **d}))
        stack = np.stack([np.array(mi.render(scene, spp=spp // chunks, seed=seed + k), np.float64)[..., :3]
                          for k in range(chunks)])
    finally:
        if previous is not None:
            mi.set_variant(previous)
    return stack.mean(0), stack.var(0, ddof=1) / chunks


# --------------------------------------------------------------------------------------------
# area lights: Lambert's formula
# --------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.nee")
@pytest.mark.parametrize("half, radiance, spp", [(0.05, 400.0, 16), (0.5, 4.0, 16)], ids=["small-light", "large-light"])
def test_nee_under_a_square_light_matches_lambert(half, radiance, spp):
    """L = ρ/π · E on the plane; every sample of NEE is f·cos·L_e/p, plus the BSDF ray's
    emission only if it bounced off a delta lobe (never here)."""
    d = plane_scene(square_light(half, radiance), res=16)
    scene = renderer.load_dict(d, source="<square light over a plane>")
    result = renderer.render(scene, spp=spp, seed=int(100 * half), integrator="path_nee")
    expected = plane_image(scene, square_light_irradiance(half, radiance))
    results = against_closed_form(result, expected, quadrants(16, 16))
    print(f"half-size {half}: " + summary(results))
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.nee")
def test_nee_and_bsdf_sampling_agree_on_a_cornell_box():
    scene = cornell_box(res=16)
    a = renderer.render(scene, spp=256, seed=201, integrator="path_bsdf")
    b = renderer.render(scene, spp=128, seed=202, integrator="path_nee")
    results = agree_with_each_other(a, b, quadrants(16, 16), ALPHA, M)
    ratio = a.variance.mean() / b.variance.mean() * 2
    print(f"Cornell box, path vs path_nee: {summary(results)}; per-sample variance ratio {ratio:.3g}")
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.nee")
def test_nee_has_lower_variance_than_bsdf_sampling_under_a_small_light():
    """Under a 0.1 × 0.1 light a cosine-sampled ray finds the light with probability ≈ 0.3 %:
    a few samples carry all the light. NEE aims every sample at it. The image averages of 16
    independent renders of each give a one-sided F-test (H0: NEE varies at least as much);
    both are also z-tested against the closed form (they are unbiased, only the noise differs)."""
    half, radiance = 0.05, 400.0
    scene = renderer.load_dict(plane_scene(square_light(half, radiance), res=16))
    expected = plane_image(scene, square_light_irradiance(half, radiance)).mean()
    k = 16
    path, t_path = replicate(scene, "path_bsdf", k, 64, 300)
    nee, t_nee = replicate(scene, "path_nee", k, 64, 400)
    ratio, p, passed = variance_ratio_test(path[:, 0], nee[:, 0], ALPHA, M)
    efficiency = ratio * t_path / t_nee
    print(f"small light: Var[path_bsdf]/Var[path_nee] = {ratio:.3g} (F-test p = {p:.3g}), "
          f"time {t_path:.2f} s vs {t_nee:.2f} s, efficiency ratio {efficiency:.3g}")
    assert passed, f"NEE is not significantly less noisy: variance ratio {ratio:.3g}, F-test p = {p:.3g}"
    # both unbiased: the mean of all 16 renders against the closed form (the path one too,
    # as a control that the scene's closed form is right for BSDF sampling as well)
    for name, v in (("path_bsdf", path[:, 0]), ("path_nee", nee[:, 0])):
        r = z_test_estimate((v.mean(), v.var(ddof=1) / k), expected, alpha=ALPHA, m=M)
        print(f"  {name}: {r.message}")
        assert r.passed, f"{name} under a small light: {r.message}"


# --------------------------------------------------------------------------------------------
# delta lights
# --------------------------------------------------------------------------------------------

POINT = ([0.2, 0.1, 1.0], 3.0)        # position, intensity (W/sr)


@pytest.mark.item("ch09.nee")
def test_point_light_over_a_plane_and_why_bsdf_sampling_cannot_see_it():
    """L = ρ/π · I cos θ / r² at every pixel; `path_bsdf` can never hit a point (probability 0):
    its image is exactly black."""
    position, intensity = POINT
    d = plane_scene({"bulb": {"type": "point", "position": position, "intensity": rgb(intensity)}}, res=16)
    scene = renderer.load_dict(d, source="<point light over a plane>")
    bsdf_only = renderer.render(scene, spp=16, seed=500, integrator="path_bsdf")
    assert np.all(bsdf_only.image == 0), f"path sees a point light: max {bsdf_only.image.max()}"

    result = renderer.render(scene, spp=32, seed=501, integrator="path_nee")
    expected = plane_image(scene, point_irradiance(position, intensity))
    results = against_closed_form(result, expected, quadrants(16, 16))
    image = image_z_test(result.image[..., :1], result.variance[..., :1], expected, None,
                         alpha=sidak(ALPHA, M))
    print(summary(results) + "\n" + image.message)
    assert all(r.passed for r in results), failures(results)
    assert image.passed, image.message


SPOT = dict(position=[0.0, 0.0, 1.0], target=[0.05, 0.1, 0.0], intensity=3.0, cutoff=25.0, beam=15.0)


def spot_dict(res):
    s = SPOT
    return plane_scene({"spot": {"type": "spot", "intensity": rgb(s["intensity"]),
                                 "to_world": tf.look_at(s["position"], s["target"], [0, 1, 0]),
                                 "cutoff_angle": s["cutoff"], "beam_width": s["beam"]}}, res=res)


def spot_regions(scene, order=16, margin=0.25):
    """Pixels whose whole footprint is inside the beam, beyond the cutoff, or neither
    (`margin` degrees of slack), and the expected image with the falloff."""
    s = SPOT
    axis = np.subtract(s["target"], s["position"])
    x, w = footprint_points(scene, order)
    to_x = x - np.asarray(s["position"], float)[:, None]
    cam = scene.camera
    angle = np.degrees(np.arccos((axis[:, None] * to_x).sum(0) / np.linalg.norm(axis)
                                 / np.linalg.norm(to_x, axis=0))).reshape(cam.height, cam.width, -1)
    inside = angle.max(-1) < s["beam"] - margin
    outside = angle.min(-1) > s["cutoff"] + margin
    falloff = spot_falloff(axis, s["cutoff"], s["beam"])
    expected = plane_image(scene, point_irradiance(s["position"], s["intensity"], falloff), order=order)
    return inside, outside, ~inside & ~outside, expected


@pytest.mark.item("ch09.nee")
def test_spot_light_beam_ramp_and_cutoff():
    """Inside the beam the spot is a point light: the same seed gives the same pixels, to the
    last bit. Beyond the cutoff nothing: exactly 0. In between Mitsuba's linear falloff in
    angle, integrated over each pixel: z-tests per quadrant and over the ramp's pixels."""
    scene = renderer.load_dict(spot_dict(24), source="<spot over a plane>")
    inside, outside, ramp, expected = spot_regions(scene)
    assert inside.sum() > 20 and outside.sum() > 20 and ramp.sum() > 20, (inside.sum(), outside.sum(), ramp.sum())
    spot = renderer.render(scene, spp=32, seed=600, integrator="path_nee")

    point = renderer.load_dict(plane_scene({"bulb": {"type": "point", "position": SPOT["position"],
                                                     "intensity": rgb(SPOT["intensity"])}}, res=24))
    bulb = renderer.render(point, spp=32, seed=600, integrator="path_nee")
    diff = np.abs(spot.image[inside] - bulb.image[inside]).max()
    assert diff <= 4 * FLOAT32 * bulb.image[inside].max(), f"inside the beam the spot differs from a point light by {diff:.3g}"
    assert np.all(spot.image[outside] == 0), f"beyond the cutoff the spot gives up to {spot.image[outside].max():.3g}"

    # (no per-pixel test here: a pixel the cutoff crosses may, by chance, get no sample inside
    # the cone, and then looks noise-free and wrong; region averages do not have that problem)
    results = against_closed_form(spot, expected, quadrants(24, 24) + [ramp])
    print(f"spot: {inside.sum()} pixels in the beam, {ramp.sum()} on the ramp, {outside.sum()} beyond: "
          f"{summary(results)}")
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.nee")
@pytest.mark.mitsuba
def test_spot_light_matches_mitsuba():
    """The same scene dict rendered by Mitsuba's `path` (scalar_rgb, 16 seeds) and by path_nee:
    two-sample z-tests per quadrant and over the ramp's pixels (the falloff's home)."""
    d = spot_dict(24)
    mean, var = mitsuba_render(d, spp=256, seed=7)
    scene = renderer.load_dict(d)
    ours = renderer.render(scene, spp=64, seed=601, integrator="path_nee")
    _, _, ramp, _ = spot_regions(scene)
    results = []
    for mask in quadrants(24, 24) + [ramp]:
        m_ours, v_ours = pixel_average(ours, mask)
        p = int(mask.sum())
        results.append(two_estimate_test((m_ours[0], v_ours[0]), (mean[mask][:, 0].mean(), var[mask][:, 0].sum() / p ** 2),
                                         alpha=ALPHA, m=M))
    print("spot vs Mitsuba: " + summary(results))
    assert all(r.passed for r in results), failures(results)


# --------------------------------------------------------------------------------------------
# the environment, and delta BSDFs
# --------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.nee")
def test_cube_under_the_sky_with_light_samples_of_the_sky():
    """Light samples of the constant sky: uniform directions, L_env/p · f · cos, half of them
    below the face and worth 0. The cube's pixels average ρ·L_env (with the silhouette's
    covered fraction), the sky seen directly is exactly L_env."""
    albedo, sky = 0.6, 1.5
    scene = cube_under_sky(albedo, sky, res=24)
    cover = cube_coverage(scene)
    result = renderer.render(scene, spp=32, seed=700, integrator="path_nee")
    background = cover == 0
    assert np.abs(result.image[background] - sky).max() <= 4 * FLOAT32 * sky
    expected = cover * albedo * sky + (1 - cover) * sky
    r = against_closed_form(result, expected, [~background])[0]
    print(f"cube under the sky, path_nee: {r.message}")
    assert r.passed, r.message


def mirror_under_sky(sky=2.0, tint=(0.9, 0.6, 0.3), res=8):
    """A large tinted mirror (z = 0, facing up) seen from above: every camera ray is reflected
    into a constant sky."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, -3, 2], [0, 0, 0], [0, 0, 1], 30, res, spp=4),
        "mirror": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                   "bsdf": {"type": "conductor", "specular_reflectance": rgb(tint)}},
        "sky": {"type": "constant", "radiance": rgb(sky)},
    }, source="<mirror under the sky>")


TINT = np.array([0.9, 0.6, 0.3])
MIRROR_CENTRE, MIRROR_NORMAL, MIRROR_HALF = np.array([0.0, 0.0, 1.0]), np.array([0, -1.0, -1.0]) / np.sqrt(2), 0.5


def mirror_over_lit_plane(res=12):
    """The camera looks horizontally at a tinted mirror tilted by 45°, which fills its view and
    shows the plane z = 0 below it, lit from the side by a point light. Only one path reaches
    the light: camera → mirror → plane → (light sample) → light."""
    return plane_scene({"mirror": {"type": "rectangle",
                                   "to_world": facing(MIRROR_CENTRE, MIRROR_NORMAL, MIRROR_HALF, up=(0, 0, 1)),
                                   "bsdf": {"type": "conductor", "specular_reflectance": rgb(TINT)}},
                        "bulb": {"type": "point", "position": [1.5, 0.0, 0.5], "intensity": rgb(2.0)}},
                       res=res) | {"sensor": sensor([0, -3, 1], [0, 0, 1], [0, 0, 1], 10, res, spp=16)}


def mirrored_plane_image(scene, order=8):
    """Red channel (H, W) of `mirror_over_lit_plane`: camera ray → mirror (reflect about its
    normal) → plane point x, L = R · ρ/π · I cos θ / r², averaged over each pixel."""
    cam = scene.camera
    o, d, weights = footprint_rays(scene, order)
    n = MIRROR_NORMAL[:, None]
    t = ((MIRROR_CENTRE[:, None] - o) * n).sum(0) / (d * n).sum(0)
    m = o + t * d
    assert np.abs(m - MIRROR_CENTRE[:, None]).max() < MIRROR_HALF, "the mirror must fill the view"
    r = d - 2 * (d * n).sum(0) * n
    x = m - m[2] / r[2] * r
    L = TINT[0] * ALBEDO / np.pi * point_irradiance([1.5, 0.0, 0.5], 2.0)(x)
    return (L.reshape(cam.height, cam.width, -1) * weights).sum(-1)


@pytest.mark.item("ch09.nee")
def test_the_throughput_carries_a_mirrors_tint_into_the_light_found_after_it():
    """NEE at the second vertex is weighted by β = the mirror's tint: the pixel's colour is the
    tint exactly (the light and the plane are grey), and its value the mirrored closed form.
    max_depth 3 keeps the path camera → mirror → plane → light."""
    scene = renderer.load_dict(mirror_over_lit_plane(), source="<mirror over a lit plane>")
    result = renderer.render(scene, spp=16, seed=900, integrator="path_nee", max_depth=3)
    image = result.image.astype(float)
    assert image[..., 0].min() > 0, "the plane seen in the mirror is black"
    for c in (1, 2):
        ratio = image[..., c] / image[..., 0]
        assert np.abs(ratio - TINT[c] / TINT[0]).max() < 1e-5, (
            f"channel {'RGB'[c]}/R is {ratio.min():.6g}–{ratio.max():.6g}, the tint says {TINT[c] / TINT[0]:.6g}")
    r = against_closed_form(result, mirrored_plane_image(scene), [np.ones(image.shape[:2], bool)])[0]
    print(f"plane seen in a tinted mirror: {r.message}")
    assert r.passed, r.message


def check_delta_bounces(integrator):
    """A mirror cannot use light samples (f is a delta: eval gives 0), so the sky or emitter it
    reflects must be counted when the reflected ray finds it: R·L_env and L_e, exactly."""
    sky, tint = 2.0, np.array([0.9, 0.6, 0.3])
    result = renderer.render(mirror_under_sky(sky, tint), spp=4, seed=800, integrator=integrator)
    err = np.abs(result.image - tint * sky).max()
    assert err <= 8 * FLOAT32 * sky, f"{integrator}: mirror under the sky gives {result.image.reshape(-1, 3).min(0)}–" \
                                      f"{result.image.reshape(-1, 3).max(0)} vs R·L_env = {tint * sky}"
    seen = renderer.render(mirror_to_emitter(3.0), spp=4, seed=801, integrator=integrator)
    assert np.abs(seen.image - 3.0).max() <= 8 * FLOAT32 * 3.0, \
        f"{integrator}: emitter seen in a mirror gives {seen.image.min()}–{seen.image.max()} vs L_e = 3"


@pytest.mark.item("ch09.nee")
def test_emission_after_a_delta_bounce_keeps_its_full_weight():
    check_delta_bounces("path_nee")

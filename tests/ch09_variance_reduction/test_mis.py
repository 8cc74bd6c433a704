"""Chapter 9: multiple importance sampling (`path`, as Mitsuba's `path`).

Direct light is found two ways at every non-delta vertex: by a light sample (density p_light
per steradian) and by the BSDF sample that happens to hit an emitter (density p_bsdf). MIS
weights each estimate, w_light = p_light^β / (p_light^β + p_bsdf^β) and w_bsdf = 1 − w_light for
the *same* direction (β = 2: power heuristic, β = 1: balance), so nothing is counted twice and
each strategy handles the directions it is good at.

Checked here:
- for light-sampled and for BSDF-sampled directions, the two weights the integrator computes
  for the same path sum to one, and equal the heuristic's closed form (no statistics: exact);
- power and balance MIS under small and large square lights: L = ρ/π · E (Lambert's polygon
  formula), per-quadrant z-tests; on a small Cornell box MIS agrees with BSDF sampling;
- a point light (delta: its light sample keeps all the weight) and the constant sky;
- emission after a delta bounce keeps weight 1: a mirror under the sky, an emitter in a mirror;
- variance: MIS is far less noisy than BSDF sampling under a small light, and far less noisy
  than NEE alone on a glossy metal under a large light (F-tests on independent renders);
- against Mitsuba 3's `path` on its Cornell box, when Mitsuba is installed.
Statistical tests: α = 0.01 for the file, Šidák-corrected over its M tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.integrators.path_nee import MISPathIntegrator
from renderer.interaction import surface_interaction
from renderer.verify import image_z_test
from renderer.sampling import cosine_hemisphere
from renderer.verify import sidak, two_estimate_test

from ch09_variance_reduction.test_nee import (POINT, against_closed_form, check_delta_bounces,
                                              plane_image, plane_scene, point_irradiance,
                                              replicate, square_light, square_light_irradiance,
                                              variance_ratio_test)
from scenes_for_tests import (agree_with_each_other, cornell_box, cube_coverage, cube_under_sky,
                              diffuse, facing, failures, quadrants, rgb, summary)

pytestmark = pytest.mark.chapter(9)

ALPHA = 0.01
HEURISTICS = ("power", "balance")
# Lambert: 2 heuristics × 2 lights × 4 quadrants; Cornell box: 2 × 4 quadrants × 3 channels;
# point light: 4; sky: 1; variance: 2 F-tests + 2 agreement tests on the glossy plate;
# Mitsuba: 16 regions × 3 channels + 1 image test
M = 16 + 24 + 4 + 1 + 4 + 49
BETA = {"power": 2.0, "balance": 1.0}


def heuristic_closed_form(p_a, p_b, beta):
    a, b = np.asarray(p_a, np.float64) ** beta, np.asarray(p_b, np.float64) ** beta
    return a / (a + b)


# --------------------------------------------------------------------------------------------
# the weights themselves
# --------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_the_two_weights_of_one_path_sum_to_one(heuristic):
    """At points of a diffuse plane under a large square light and a sky, take directions
    from both strategies. For each: p_light (the sampler's pdf, or `pdf_area_hit` /
    `pdf_environment` for a BSDF direction), p_bsdf = cos θ/π (Lambert, written out here). The
    integrator's weight for the light sample (`_weight`) and for the emission a BSDF ray would
    find along the same direction (`_emission_weight`) must sum to 1, and each must be the
    heuristic's closed form."""
    scene = renderer.load_dict({**plane_scene(square_light(0.5, 4.0)),
                                "sky": {"type": "constant", "radiance": rgb(0.5)}})
    scene.build()
    integrator = MISPathIntegrator(heuristic=heuristic)
    sampler = scene.light_sampler("uniform")
    rng = np.random.default_rng(1000 + len(heuristic))
    n = 20_000
    x = np.zeros((3, n), np.float32)
    x[:2] = rng.uniform(-1.5, 1.5, (2, n))
    x[2] = 1e-4          # just above the plane, so that rays from x do not hit it

    def light_density(wi):
        """p_light (per sr) of the direction a BSDF ray would take: what it hits decides."""
        hit = scene.accel.intersect(x, wi)
        p = np.zeros(n, np.float32)
        on = hit.valid & (np.take(scene.tri_emitter, np.maximum(hit.prim, 0)) >= 0)
        si = surface_interaction(scene, hit.prim[on], hit.u[on], hit.v[on], hit.t[on])
        p[on] = sampler.pdf_area_hit(x[:, on], si.p, si.n, si.emitter)
        p[~hit.valid] = sampler.pdf_environment(wi[:, ~hit.valid])
        return p, on, ~hit.valid

    # light-sampled directions (keep those above the plane that reach the light they sampled)
    ls = sampler.sample(x, rng.random((3, n), dtype=np.float32))
    p_hit, on_light, to_sky = light_density(ls.wi)
    p_bsdf = np.maximum(ls.wi[2], 0) / np.pi
    sky_sample = ~np.isfinite(ls.distance)
    # a sky sample that the light blocks is another path (its shadow ray fails): leave it out
    use = ((on_light & ~sky_sample) | (to_sky & sky_sample)) & (p_bsdf > 0) & ~ls.is_delta
    assert use.mean() > 0.3
    np.testing.assert_allclose(p_hit[use], ls.pdf[use], rtol=1e-4,
                               err_msg="a light sample's pdf vs the pdf of hitting the same point")
    # BSDF-sampled directions (cosine-weighted, as the diffuse BSDF samples them)
    wi_b, p_b = cosine_hemisphere(rng.random((2, n), dtype=np.float32))
    p_l, on_light, to_sky = light_density(wi_b)
    keep = (on_light | to_sky) & (p_b > 0)

    for name, p_light, p_bsdf_, sel in (("light-sampled", ls.pdf, p_bsdf, use), ("BSDF-sampled", p_l, p_b, keep)):
        p_light, p_bsdf_ = p_light[sel], p_bsdf_[sel]
        w_light = integrator._weight(p_light, p_bsdf_)
        w_bsdf = integrator._emission_weight(np.zeros(p_light.size, bool), p_bsdf_, p_light)
        total = w_light.astype(np.float64) + w_bsdf
        worst = int(np.argmax(np.abs(total - 1)))
        assert np.abs(total - 1).max() < 1e-5, (
            f"{heuristic}, {name}: w_light + w_bsdf = {total[worst]:.6g} for p_light = "
            f"{p_light[worst]:.4g}, p_bsdf = {p_bsdf_[worst]:.4g} (w_light {w_light[worst]:.4g}, "
            f"w_bsdf {w_bsdf[worst]:.4g})")
        expected = heuristic_closed_form(p_light, p_bsdf_, BETA[heuristic])
        err = np.abs(w_light - expected).max()
        assert err < 1e-5, f"{heuristic}, {name}: w_light differs from p_l^β/(p_l^β + p_b^β) by {err:.3g}"
        print(f"{heuristic}, {sel.sum()} {name} directions: w_light from {w_light.min():.3g} to "
              f"{w_light.max():.3g}, |w_light + w_bsdf − 1| ≤ {np.abs(total - 1).max():.2g}")
    # after a delta bounce (or for a camera ray) the emission is not weighted at all
    w = integrator._emission_weight(np.ones(8, bool), np.zeros(8, np.float32), np.full(8, 3.0, np.float32))
    assert np.all(w == 1), f"emission after a delta bounce gets weight {w}"


# --------------------------------------------------------------------------------------------
# unbiased: closed forms and agreement with BSDF sampling
# --------------------------------------------------------------------------------------------

@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
@pytest.mark.parametrize("heuristic", HEURISTICS)
@pytest.mark.parametrize("half, radiance", [(0.05, 400.0), (0.5, 4.0)], ids=["small-light", "large-light"])
def test_mis_under_a_square_light_matches_lambert(half, radiance, heuristic):
    """With the large light the BSDF rays find the emitter often, and their weighted emission
    is a sizeable share of the image: weights that do not sum to one show up as a bias."""
    scene = renderer.load_dict(plane_scene(square_light(half, radiance), res=16))
    result = renderer.render(scene, spp=16, seed=1100 + int(10 * half) + len(heuristic),
                             integrator="path", heuristic=heuristic)
    expected = plane_image(scene, square_light_irradiance(half, radiance))
    results = against_closed_form(result, expected, quadrants(16, 16), m=M)
    print(f"{heuristic}, half-size {half}: {summary(results)}")
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_mis_and_bsdf_sampling_agree_on_a_cornell_box(heuristic):
    scene = cornell_box(res=16)
    a = renderer.render(scene, spp=256, seed=1200, integrator="path_bsdf")
    b = renderer.render(scene, spp=128, seed=1201 + len(heuristic), integrator="path", heuristic=heuristic)
    results = agree_with_each_other(a, b, quadrants(16, 16), ALPHA, M)
    print(f"Cornell box, path_bsdf vs path ({heuristic}): {summary(results)}")
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
def test_mis_with_a_point_light_and_with_the_sky():
    """A point light cannot be hit by a BSDF ray, so its light sample keeps the full weight
    (weighting it against p_bsdf would darken it to 0); the sky can be found both ways."""
    position, intensity = POINT
    scene = renderer.load_dict(plane_scene({"bulb": {"type": "point", "position": position,
                                                     "intensity": rgb(intensity)}}, res=16))
    result = renderer.render(scene, spp=32, seed=1300, integrator="path")
    results = against_closed_form(result, plane_image(scene, point_irradiance(position, intensity)),
                                  quadrants(16, 16), m=M)
    albedo, sky = 0.6, 1.5
    cube = cube_under_sky(albedo, sky, res=24)
    cover = cube_coverage(cube)
    seen = renderer.render(cube, spp=32, seed=1301, integrator="path")
    results += against_closed_form(seen, cover * albedo * sky + (1 - cover) * sky, [cover > 0], m=M)
    print(f"point light and sky: {summary(results)}")
    assert all(r.passed for r in results), failures(results)


@pytest.mark.item("ch09.mis-emission")
def test_mis_emission_after_a_delta_bounce_keeps_its_full_weight():
    check_delta_bounces("path")


# --------------------------------------------------------------------------------------------
# where each strategy wins
# --------------------------------------------------------------------------------------------

def glossy_plate(alpha=0.05, res=16):
    """A GGX rough metal plane (F = 1, roughness α) under a large light placed where the
    camera sees its reflection: the BSDF lobe is narrow, the light is wide."""
    d = plane_scene({"light": {
        "type": "rectangle", "to_world": facing([0, 2.2, 1.0], [0, 0, -1], 0.6, up=(0, 1, 0)),
        "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(2.0)}}}, res=res)
    d["plane"]["bsdf"] = {"type": "roughconductor", "distribution": "ggx", "alpha": alpha}
    return renderer.load_dict(d, source="<glossy plate>")


@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
def test_mis_is_never_much_worse_than_the_better_strategy():
    """Small light over a diffuse plane: BSDF sampling rarely finds it, MIS (like NEE) always
    does. Glossy metal (GGX α = 0.05) under a large light: light samples mostly land where the
    narrow lobe is ~0, BSDF samples land in it; MIS keeps the BSDF samples' low noise. One-sided
    F-tests on the image averages of 16 (small light) and 32 (plate) independent renders each;
    on the plate the three estimators must also agree."""
    k = 16
    small = renderer.load_dict(plane_scene(square_light(0.05, 400.0), res=16))
    path, t_path = replicate(small, "path_bsdf", k, 32, 1400)
    mis, t_mis = replicate(small, "path", k, 32, 1500)
    nee, t_nee = replicate(small, "path_nee", k, 32, 1600)
    ratio, p, passed = variance_ratio_test(path[:, 0], mis[:, 0], ALPHA, M)
    print(f"small light: Var[path_bsdf]/Var[path] = {ratio:.3g} (F-test p = {p:.3g}), "
          f"Var[path_nee]/Var[path] = {nee[:, 0].var(ddof=1) / mis[:, 0].var(ddof=1):.3g}; "
          f"time path_bsdf {t_path:.2f} s, path_nee {t_nee:.2f} s, path {t_mis:.2f} s")
    assert passed, f"small light: MIS is not less noisy than BSDF sampling: ratio {ratio:.3g}, p = {p:.3g}"

    # the expected ratio is ~7 (measured at 1024 spp): 32 renders give the F-test a wide margin
    k = 32
    plate = glossy_plate(0.05)
    path, t_path = replicate(plate, "path_bsdf", k, 16, 1700)
    nee, t_nee = replicate(plate, "path_nee", k, 16, 1800)
    mis, t_mis = replicate(plate, "path", k, 16, 1900)
    ratio, p, passed = variance_ratio_test(nee[:, 0], mis[:, 0], ALPHA, M)
    print(f"glossy plate: Var[path_nee]/Var[path] = {ratio:.3g} (F-test p = {p:.3g}), "
          f"Var[path_bsdf]/Var[path] = {path[:, 0].var(ddof=1) / mis[:, 0].var(ddof=1):.3g}; "
          f"time path_bsdf {t_path:.2f} s, path_nee {t_nee:.2f} s, path {t_mis:.2f} s")
    assert passed, f"glossy plate: MIS is not less noisy than NEE: ratio {ratio:.3g}, p = {p:.3g}"
    results = [two_estimate_test((a[:, 0].mean(), a[:, 0].var(ddof=1) / k), (mis[:, 0].mean(), mis[:, 0].var(ddof=1) / k),
                                 alpha=ALPHA, m=M) for a in (path, nee)]
    print(f"glossy plate, path_bsdf and path_nee vs path: {summary(results)}")
    assert all(r.passed for r in results), failures(results)


# --------------------------------------------------------------------------------------------
# against Mitsuba
# --------------------------------------------------------------------------------------------

def blocks(height, width, n=4):
    rows, cols = np.mgrid[0:height, 0:width]
    return [(rows * n // height == i) & (cols * n // width == j) for i in range(n) for j in range(n)]


@pytest.mark.item("ch09.mis-emission")
@pytest.mark.item("ch09.mis-weights")
@pytest.mark.mitsuba
def test_path_matches_mitsubas_path_on_its_cornell_box():
    """Mitsuba's Cornell box (our built-in copy of `mi.cornell_box()` with a box filter), max_depth
    8, loaded by Mitsuba from the same XML file: 16 renders of 64 spp with different seeds give
    its per-pixel mean and variance. Ours: path at 1024 spp. Two-sample z-tests on 16
    blocks × 3 channels and the per-pixel image z-test."""
    mi = pytest.importorskip("mitsuba", reason="Mitsuba 3 is not installed (pip install mitsuba)")
    from renderer.scene.builtin import builtin_path

    res, depth = 16, 8
    path = str(builtin_path("cornell-box"))
    previous = mi.variant()
    mi.set_variant("scalar_rgb")
    try:
        theirs = mi.load_file(path, res=res, max_depth=depth)
        stack = np.stack([np.array(mi.render(theirs, spp=64, seed=2000 + k), np.float64)[..., :3]
                          for k in range(16)])
    finally:
        if previous is not None:
            mi.set_variant(previous)
    mean, var = stack.mean(0), stack.var(0, ddof=1) / 16

    scene = renderer.load_file(path, res=res, max_depth=depth)
    ours = renderer.render(scene, spp=1024, seed=2100, integrator="path", max_depth=depth)
    results = []
    for mask in blocks(res, res):
        p = int(mask.sum())
        m_o, v_o = ours.image[mask].astype(float).mean(0), ours.variance[mask].astype(float).sum(0) / p ** 2
        m_t, v_t = mean[mask].mean(0), var[mask].sum(0) / p ** 2
        results += [two_estimate_test((m_o[c], v_o[c]), (m_t[c], v_t[c]), alpha=ALPHA, m=M) for c in range(3)]
    image = image_z_test(ours.image, ours.variance, mean, var, alpha=sidak(ALPHA, M))
    print(f"Cornell box vs Mitsuba: {summary(results)}\n{image.message}")
    assert all(r.passed for r in results), failures(results)
    assert image.passed, image.message

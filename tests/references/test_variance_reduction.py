"""Chapter 9's integrators against the committed Mitsuba 3 references in `reference/`.

Mitsuba's `path` samples lights and BSDFs and combines them with the power heuristic; our
`path` must agree with it on scenes where each strategy matters: the Cornell box (a small
light: NEE), mirror and glass spheres (delta BSDFs: emission after a delta bounce weighs 1), a
rough gold sphere under a sky (glossy BSDF sampling against environment sampling) and Veach's
plates (every mix of roughness and light size). `path_nee` must agree on the Cornell box too.
Mitsuba samples the rectangle by area and the spheres by cone, as our default ("auto") does;
the other strategies must agree too, a wrong density would bias NEE or unbalance MIS: the
Cornell box with `light_sampling = "solid_angle"` (its rectangle by its spherical rectangle
near it), Veach's plates with "area" (the spheres by area: chapter 9's lesson), and the
near-lights scene (a large panel and a sphere light just above a floor) with the default and
with "solid_angle".
The statistical image test is `renderer.verify.metrics.image_z_test`, at α = 0.01 Šidák-corrected over
the N_TESTS comparisons of this file; nothing here needs Mitsuba, only the EXR files.
"""
from __future__ import annotations

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

pytestmark = pytest.mark.chapter(9)

N_TESTS = 9
ALPHA = sidak(0.01, N_TESTS)


def _render_and_compare(name: str, integrator: str, spp: int, seed: int, request, **params):
    ref = load_reference(name)
    scene = ref.scene()
    result = renderer.render(scene, spp=spp, seed=seed, integrator=integrator, **params)
    return assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                               name=request.node.name, alpha=ALPHA, request=request)


@pytest.mark.item("ch09.nee")
@pytest.mark.parametrize("integrator", ["path_nee", "path"])
def test_nee_and_mis_match_mitsuba_on_the_cornell_box(integrator, request):
    _render_and_compare("cornell-box", integrator, spp=32, seed=21, request=request)


@pytest.mark.item("ch09.mis-emission")
def test_mis_matches_mitsuba_through_mirror_and_glass(request):
    """Caustics and reflections reach the camera only along BSDF-sampled delta bounces."""
    _render_and_compare("cornell-glass-mirror", "path", spp=64, seed=22, request=request)


@pytest.mark.item("ch09.bsdf-sampling")
def test_mis_matches_mitsuba_on_a_rough_gold_sphere_under_a_sky(request):
    _render_and_compare("gold-sphere-env", "path", spp=32, seed=23, request=request)


@pytest.mark.item("ch09.mis-weights")
def test_mis_matches_mitsuba_on_veach_plates(request):
    _render_and_compare("veach-mis", "path", spp=64, seed=24, request=request)


@pytest.mark.item("ch09.light-sampling")
@pytest.mark.parametrize("name, strategy, spp, seed", [("cornell-box", "solid_angle", 16, 25),
                                                       ("veach-mis", "area", 32, 26),
                                                       ("near-lights", "auto", 64, 27),
                                                       ("near-lights", "solid_angle", 64, 28)])
def test_each_light_sampling_strategy_matches_mitsuba(name, strategy, spp, seed, request):
    _render_and_compare(name, "path", spp=spp, seed=seed, request=request,
                        light_sampling=strategy)

"""Our integrators against the committed Mitsuba 3 references in `reference/`.

Each test loads a reference's scene file with *our* loader (the reference was rendered by
Mitsuba from exactly that loaded scene), renders it with a fixed seed at a modest spp, and runs
the statistical image test (`renderer.verify.metrics.image_z_test`) against the reference's mean and
variance, at α = 0.01 Šidák-corrected over the N_TESTS comparisons of this file. Nothing here
needs Mitsuba, only the EXR files. When a test fails, `assert_images_agree` writes ours /
reference / difference / z-map pictures to tests/output/.

The references themselves are checked in tests/machinery/test_reference.py (fresh against their
scene files, their noise consistent, their closed forms right).
"""
from __future__ import annotations

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

N_TESTS = 5
ALPHA = sidak(0.01, N_TESTS)


def _render_and_compare(name: str, integrator: str, spp: int, seed: int, request):
    ref = load_reference(name)
    scene = ref.scene()
    assert (scene.camera.width, scene.camera.height) == tuple(ref.entry["resolution"])
    result = renderer.render(scene, spp=spp, seed=seed, integrator=integrator)
    return assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                               name=request.node.name, alpha=ALPHA, request=request)


@pytest.mark.chapter(1)
@pytest.mark.item("ch01.emission-only")
def test_emission_only_matches_mitsuba_max_depth_1(request):
    """Only L_e at the first hit: the light's rim is the only noise, the rest must match exactly."""
    _render_and_compare("cornell-box-emission", "emission", spp=16, seed=11, request=request)


@pytest.mark.chapter(7)
@pytest.mark.item("ch07.iterative-path")
def test_path_matches_mitsuba_cornell_box(request):
    """The BSDF-sampled path tracer at 64 spp against Mitsuba's path tracer at 8192 spp."""
    _render_and_compare("cornell-box", "path_bsdf", spp=64, seed=12, request=request)


@pytest.mark.chapter(7)
@pytest.mark.item("ch07.iterative-path")
def test_path_matches_mitsuba_on_a_wide_film_with_vertical_fov(request):
    """160 x 96 pixels, fov_axis y: the camera's aspect-ratio conventions and the path tracer."""
    _render_and_compare("cornell-box-wide", "path_bsdf", spp=64, seed=13, request=request)


@pytest.mark.chapter(7)
@pytest.mark.item("ch07.iterative-path")
def test_path_matches_mitsuba_in_the_closed_furnace(request):
    """Unlimited depth with Russian roulette inside an emitting, reflecting cube (L = 2)."""
    _render_and_compare("furnace-box", "path_bsdf", spp=32, seed=14, request=request)


@pytest.mark.chapter(7)
@pytest.mark.item("ch07.environment")
def test_path_matches_mitsuba_for_a_sphere_under_a_constant_sky(request):
    """Escaping paths pick up the environment; the sphere reflects about ρ · L_env.

    Our BSDF-sampled paths off the convex sphere nearly all escape, so most sphere pixels have
    no noise at all while Mitsuba's (light-sampled) ones do: the count leaves those pixels out
    and they are judged by the image sums.
    """
    _render_and_compare("sphere-env", "path_bsdf", spp=32, seed=15, request=request)

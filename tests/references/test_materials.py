"""Materials and environment maps against committed Mitsuba 3 references (`reference/`).

- `envmap-spheres`: a diffuse and a rough copper sphere lit only by an environment map with a
  sun. BSDF sampling alone (`path_bsdf`), environment sampling alone (`path_nee`) and both with
  MIS (`path`, Mitsuba's path tracer) must each agree with Mitsuba's `path`; their mean per-pixel variances at the
  same spp are printed (the note quotes them): NEE wins on the sun, BSDF sampling cannot find
  it, MIS has the lowest variance of the three.

- `bump-plates`: a normal-mapped diffuse plate and a bump-mapped rough plastic plate under the
  same sky: the tangents, the height gradient, the normal map's tangent frame, the flip of
  invalid normals and the shadow-terminator term against Mitsuba's render.

- `material-preview`: plastic, roughplastic, roughdielectric, a gold conductor and a blendbsdf
  on an sRGB-textured floor under the sky (Mitsuba's two halves agree, p = 0.42, since the
  image test compares nearly noise-free channels within their own noise).

- `principled-preview`: Mitsuba's Disney BSDFs on the same floor under the same sky —
  principled with a checkerboard base_color, sheen and clearcoat; a metallic one with
  spec_tint; a rough glass; a half-glass (seen from both sides); a principledthin sphere.

Each comparison is the statistical image test at α = 0.01, Šidák-corrected over N_TESTS.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

N_TESTS = 6
ALPHA = sidak(0.01, N_TESTS)
VARIANCES = {}


def _render(name, integrator, spp, seed):
    ref = load_reference(name)
    scene = ref.scene()
    result = renderer.render(scene, spp=spp, seed=seed, integrator=integrator)
    return ref, result


@pytest.mark.chapter(9)
@pytest.mark.item("ch09.mis-emission")
@pytest.mark.parametrize("integrator, spp", [("path_bsdf", 128), ("path_nee", 32), ("path", 32)])
def test_envmap_spheres_match_mitsuba_with_each_strategy(integrator, spp, request):
    ref, result = _render("envmap-spheres", integrator, spp, seed=21)
    VARIANCES[integrator] = float(result.variance.mean()) * spp
    print(f"envmap-spheres {integrator}: mean per-pixel variance × spp = {VARIANCES[integrator]:.4g}")
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)



@pytest.mark.chapter(9)
@pytest.mark.item("ch09.bsdf-sampling")
def test_bump_and_normal_mapped_plates_match_mitsuba(request):
    ref, result = _render("bump-plates", "path", 64, seed=23)
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)


@pytest.mark.chapter(9)
@pytest.mark.item("ch09.microfacet")
def test_material_preview_matches_mitsuba(request):
    ref, result = _render("material-preview", "path", 32, seed=25)
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)


@pytest.mark.chapter(9)
@pytest.mark.item("ch09.microfacet")
def test_principled_preview_matches_mitsuba(request):
    ref, result = _render("principled-preview", "path", 32, seed=27)
    test = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                               name=request.node.name, alpha=ALPHA, request=request)
    print(f"principled-preview path 32 spp: {test.message}")

"""Textured lights and textured tints against committed Mitsuba 3 references (`reference/`).

- `textured-lights`: a diffuse floor lit by an area emitter whose radiance is a bitmap (seen by
  the camera too), a spot light projecting a bitmap and a projector with the same slide. Our
  `path` (NEE drawn by the lamp's luminance + BSDF sampling + MIS) and `path_nee` (NEE alone)
  must each agree with Mitsuba's `path`: the texture at camera hits, at the points NEE draws,
  in MIS's density; the spot's uv over its cutoff cone; the projector's normalisation.
- `textured-tints`: a mirror with a bitmap specular_reflectance, a glass cube with a bitmap
  specular_transmittance (per face in the cube's uv) and a PLY plate whose diffuse reflectance
  is its vertex colours read by mesh_attribute, under the sky envmap.

Each comparison is the statistical image test at α = 0.01, Šidák-corrected over N_TESTS.
"""
from __future__ import annotations

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

N_TESTS = 3
ALPHA = sidak(0.01, N_TESTS)


def _render(name, integrator, spp, seed):
    ref = load_reference(name)
    result = renderer.render(ref.scene(), spp=spp, seed=seed, integrator=integrator)
    return ref, result


@pytest.mark.parametrize("integrator, spp", [("path", 64), ("path_nee", 64)])
def test_textured_lights_match_mitsuba(integrator, spp, request):
    ref, result = _render("textured-lights", integrator, spp, seed=31)
    print(f"textured-lights {integrator}: mean per-pixel variance × spp = "
          f"{float(result.variance.mean()) * spp:.4g}")
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)


def test_textured_tints_match_mitsuba(request):
    ref, result = _render("textured-tints", "path", 64, seed=33)
    assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                        name=request.node.name, alpha=ALPHA, request=request)

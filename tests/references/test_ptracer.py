"""Chapter 9 against Mitsuba 3: our particle tracer on the committed `cornell-caustic` reference.

The reference (reference/cornell-caustic.exr) is Mitsuba's `ptracer` (max_depth 8) at 4096 spp
in the Cornell box with a glass sphere, whose caustic on the floor a light tracer finds easily,
and a rough metal sphere; the glass itself is black in both images (no light path can reach a
pinhole from a delta BSDF). We render (64 spp) the scene our loader reads from
reference/scenes/cornell-caustic.xml with our `ptracer` and run the image test. Both images are
splatted, so each side's pixels are correlated: the bias part takes the reference's image-sum
variance from its 32 chunk renders (the manifest's `image_sum_variance`) and ours from our light
paths' own image sums (`stats["image_sum_variance"]`). One test: α = 0.01.
"""
from __future__ import annotations

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference


@pytest.mark.chapter(9)
@pytest.mark.item("ch09.particle-tracer")
def test_ptracer_matches_mitsubas_ptracer(request):
    ref = load_reference("cornell-caustic")
    assert ref.entry["integrator"]["type"] == "ptracer"
    scene = ref.scene()
    result = renderer.render(scene, spp=64, seed=31)
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=0.01, request=request,
                            sum_var_ref=ref.entry["noise"]["image_sum_variance"],
                            sum_var_ours=result.stats["image_sum_variance"])
    print(f"cornell-caustic, ptracer vs Mitsuba's ptracer: {r.message}")

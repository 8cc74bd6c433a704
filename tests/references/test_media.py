"""Chapter 8 against Mitsuba 3: our `volpath` on the committed fog-box and cloud references.

The reference (reference/fog-box.exr) is Mitsuba's volpath at 2048 spp on exactly the scene our
loader reads from reference/scenes/fog-box.xml: a box of forward-scattering HG fog with a
coloured albedo inside a null boundary, on a diffuse floor under an area light, unlimited depth.
We render it at 64 spp and run the per-pixel image z-test (`renderer.verify.image_z_test`)
against the reference's mean and variance. The cloud (reference/cloud.exr, Mitsuba volpath at
1024 spp) is a heterogeneous medium from a 16³ `.vol` grid: delta tracking for free flights and
ratio tracking for shadow rays on both sides. α = 0.01 for the file, Šidák over its tests.

A reference is rendered from the scene our loader built, so it goes stale when the loader's
reading of the file changes: both were rebuilt when an emitter without a bsdf became black (as
in Mitsuba) instead of grey; the grey light under-side had made the old ones 0.4 % brighter,
which the image sums saw at 2–5 σ.
"""
from __future__ import annotations

import pytest

import renderer
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

ALPHA = sidak(0.01, 2)


@pytest.mark.chapter(8)
@pytest.mark.item("ch08.nee-medium")
@pytest.mark.item("ch08.null-boundary")
def test_volpath_matches_mitsuba_fog_box(request):
    ref = load_reference("fog-box")
    scene = ref.scene()
    assert (scene.camera.width, scene.camera.height) == tuple(ref.entry["resolution"])
    result = renderer.render(scene, spp=64, seed=21, integrator="volpath")
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request)
    print(f"fog box vs Mitsuba volpath: {r.message}")


@pytest.mark.chapter(8)
@pytest.mark.item("ch08.free-flight")
def test_volpath_matches_mitsuba_heterogeneous_cloud(request):
    ref = load_reference("cloud")
    scene = ref.scene()
    result = renderer.render(scene, spp=32, seed=22, integrator="volpath")
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request)
    print(f"cloud vs Mitsuba volpath: {r.message}")

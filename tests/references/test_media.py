"""Chapter 8 against Mitsuba 3: our `volpath` on the committed fog-box and cloud references.

The reference (reference/fog-box.exr) is Mitsuba's volpath at 2048 spp on exactly the scene our
loader reads from reference/scenes/fog-box.xml: a box of forward-scattering HG fog with a
coloured albedo inside a null boundary, on a diffuse floor under an area light, unlimited depth.
We render it at 64 spp and run the per-pixel image z-test (`renderer.verify.image_z_test`)
against the reference's mean and variance. The cloud (reference/cloud.exr, Mitsuba volpath at
1024 spp) is a heterogeneous medium from a 16³ `.vol` grid: delta tracking for free flights and
ratio tracking for shadow rays on both sides. α = 0.01 for the file, Šidák over its tests.

The other references of the chapter, each rendered by us at 32 spp against Mitsuba at 2048:
- glass-fog: a dielectric sphere with a scattering medium inside (refraction switches the
  medium; NEE from inside is blocked by the glass), volpath;
- chroma-fog: σ_t differing tenfold per channel, our volpathmis against Mitsuba's volpathmis
  (per-flight versus per-path spectral MIS: both unbiased, so the same expectation);
- dof: the thinlens camera (depth of field) with Mitsuba's path;
- cornell-gaussian, cornell-tent: the pixel filters. Mitsuba splats every sample into all the
  pixels within the filter radius, so its neighbouring pixels share samples and are
  correlated; we draw each pixel's samples from the filter (the same expectation, independent
  pixels). The reference's per-pixel variance is honest (it is the spread of 32 independent
  Mitsuba renders), but the sum of those variances is not the variance of its image sum, which
  the bias part of the image test needs: that is measured from the same 32 renders (the spread
  of their image sums, stored as `image_sum_variance` in the manifest) and passed in as the
  reference's image-sum variance. The per-pixel count part keeps its binomial tail; the
  reference's noise is 1/64 of ours in variance there, so its correlation barely moves our
  pixels' z. These tests see a wrong filter family (a box filter against the gaussian reference
  fails, p = 4.5e-18) but not a tent of radius 1 for the gaussian of σ = 0.5 (similar blurs at
  this noise); the filters' exact shapes are checked in tests/ch08_media/test_pixel_filters.py.
The glass-fog, dof and tent cases run with `-m slow`.

A reference is rendered from the scene our loader built, so it goes stale when the loader's
reading of the file changes: both were rebuilt when an emitter without a bsdf became black (as
in Mitsuba) instead of grey; the grey light under-side had made the old ones 0.4 % brighter,
which the image sums saw at 2–5 σ.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.emitters import solid_angle
from renderer.compare import assert_images_agree
from renderer.reference import load_reference
from renderer.verify import sidak

ALPHA = sidak(0.01, 8)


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
@pytest.mark.item("ch08.nee-medium")
def test_volpath_with_solid_angle_light_sampling_matches_mitsuba_fog_box(request):
    """The volumetric loop draws the light by its spherical rectangle where the rule says so
    (A/d² ≥ 0.1: in and around the fog box, under the 1.2 × 1.2 light about 2.3 above it):
    from medium points and surfaces alike, with the density MIS uses for phase- and
    BSDF-sampled hits. Mitsuba draws it by area: the same expectation."""
    ref = load_reference("fog-box")
    scene = ref.scene().build()
    # the fog box's centre and corners (0.8 from the centre, turned 30° about y) are solid-angle
    # points; the floor's far corner is not
    box = np.array([[0, 0.9, 0], [0.8, 1.7, 0.8], [-0.8, 0.1, -0.8], [0.8, 0.1, -0.8]]).T
    far = np.array([[3.9, 0.0, 3.9]]).T
    assert not solid_angle.drawn_by_area(scene.emitter_triangles, 0, box.astype(np.float32)).any()
    assert solid_angle.drawn_by_area(scene.emitter_triangles, 0, far.astype(np.float32)).all()
    result = renderer.render(scene, spp=64, seed=25, integrator="volpath", light_sampling="solid_angle")
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request)
    print(f"fog box, lights by solid angle, vs Mitsuba volpath: {r.message}")


def test_volpath_draws_lights_by_solid_angle_from_points_in_the_fog(monkeypatch):
    """With light_sampling = "solid_angle" the volumetric loop samples the light's spherical
    rectangle from medium points (inside the fog box, on no surface) too."""
    scene = load_reference("fog-box").scene().build()
    seen = []
    sample = solid_angle.sample

    def recording(table, e, x, u):
        seen.append(np.asarray(x, np.float64).copy())
        return sample(table, e, x, u)

    monkeypatch.setattr(solid_angle, "sample", recording)
    renderer.render(scene, spp=2, seed=26, integrator="volpath", light_sampling="solid_angle")
    assert seen, "no light was drawn by solid angle"
    x = np.concatenate(seen, axis=1)
    # in the box's frame (turned 30° about y, centre 0.9 up): strictly inside, off its faces
    c, s_ = np.cos(np.radians(30)), np.sin(np.radians(30))
    local = np.stack([c * x[0] - s_ * x[2], x[1] - 0.9, s_ * x[0] + c * x[2]])
    inside = (np.abs(local) < 0.79).all(0)
    assert inside.sum() > 100, f"{inside.sum()} of {x.shape[1]} solid-angle samples from medium points"


@pytest.mark.chapter(8)
@pytest.mark.item("ch08.delta-tracking")
@pytest.mark.item("ch08.ratio-tracking")
def test_volpath_matches_mitsuba_heterogeneous_cloud(request):
    ref = load_reference("cloud")
    scene = ref.scene()
    result = renderer.render(scene, spp=32, seed=22, integrator="volpath")
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request)
    print(f"cloud vs Mitsuba volpath: {r.message}")


@pytest.mark.chapter(8)
@pytest.mark.parametrize("name", [
    pytest.param("glass-fog", marks=[pytest.mark.item("ch08.free-flight"), pytest.mark.slow]),
    pytest.param("chroma-fog", marks=[pytest.mark.item("ch08.spectral-mis"),
                                      pytest.mark.item("ch08.null-boundary")]),
    pytest.param("dof", marks=[pytest.mark.item("ch08.thin-lens"), pytest.mark.slow])])
def test_chapter8_scene_matches_mitsuba(request, name):
    ref = load_reference(name)
    result = renderer.render(ref.scene(), spp=32, seed=23)
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request)
    print(f"{name} ({ref.entry['integrator']['type']}) vs Mitsuba: {r.message}")


@pytest.mark.chapter(8)
@pytest.mark.parametrize("rfilter", ["gaussian", pytest.param("tent", marks=pytest.mark.slow)])
def test_pixel_filter_matches_mitsubas_splatting(request, rfilter):
    ref = load_reference(f"cornell-{rfilter}")
    scene = ref.scene()
    assert type(scene.camera.film.rfilter).__name__.lower().startswith(rfilter)
    result = renderer.render(scene, spp=32, seed=24)
    r = assert_images_agree(result.image, result.variance, ref.image, ref.variance,
                            name=request.node.name, alpha=ALPHA, request=request,
                            sum_var_ref=ref.entry["noise"]["image_sum_variance"])
    print(f"Cornell box, {rfilter} filter, vs Mitsuba's splatting: {r.message}")

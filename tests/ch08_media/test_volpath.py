"""Chapter 8: the volumetric path tracer against closed forms (media.md's exact cases).

Each scene is a Mitsuba scene dict; each expected image is computed here, per pixel, by an
8 × 8 Gauss–Legendre rule over the pixel's footprint (the box filter):

- Beer–Lambert slab: an absorbing slab (albedo 0) of thickness d between the camera and a
  constant backlight L: L exp(−σ_t d/|cos θ|), grey and with an RGB σ_t (spectral tracking; the
  mean over the channel choice is unbiased per channel);
- absorbing sphere: L exp(−σ_t ℓ) with ℓ the ray's chord through the (tessellated) sphere;
- volumetric furnace: a scattering sphere of albedo 1 (HG g = 0.6, null boundary) under a
  constant sky L, max_depth −1: every pixel is L. With a grey σ_t, no NEE and no Russian roulette
  every sample is exactly L (zero variance); with NEE, MIS and roulette it is L on average; a
  finite max_depth must come out low (the negative control);
- single scattering from a slab under a constant sky (max_depth 2, isotropic, albedo α):
  L e^{−τ/μ} + α L/2 ∫₀^τ [E₂(t) + E₂(τ − t)] e^{−t/μ} dt/μ, the second term the light scattered
  once toward the camera, whose in-scattered radiance at optical depth t is the sky seen through
  the slab above and below (E₂ the exponential integral);
- a point light in absorbing fog over a diffuse plane, the camera in the fog:
  exp(−σ r_cam) (ρ/π) I cos θ exp(−σ r)/r²;
- volpath on a scene without media is path_mis, sample for sample, and its volumetric loop
  agrees with it there too.
Statistical tests: z-tests of the image average over each quadrant and channel, α = 0.01 for the
file, Šidák-corrected over its M tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, special

import renderer
from renderer.integrators.volpath import VolPathIntegrator
from renderer.samplers import make_sampler
from renderer.scene import transform as tf
from renderer.verify import sidak, z_test_estimate

from scenes_for_tests import (agree_with_closed_form, agree_with_each_other, cornell_box, diffuse,
                              failures, footprint_rays, pixel_average, quadrants, rgb, sensor,
                              summary)

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
# quadrant × channel z-tests: slab grey (12) + rgb (12), sphere (12), furnace with NEE (12),
# single scattering (12), chromatic single scattering with volpath and volpathmis (24), point
# light in fog (12), forced volumetric loop vs path_mis (12), the furnace with NEE on a stateless
# sampler with volpath and volpathmis (24); the furnace's negative control (1)
M = 11 * 12 + 1
RES = 12


def medium(sigma_t, albedo, **extra):
    sigma = rgb(sigma_t) if np.size(sigma_t) == 3 else float(sigma_t)
    return {"type": "homogeneous", "sigma_t": sigma, "albedo": rgb(albedo) if np.size(albedo) == 3
            else float(albedo), **extra}


def footprint_image(scene, radiance, order=8):
    """The expected image (H, W, 3): radiance(o, d) (3, k) averaged over each pixel's footprint."""
    cam = scene.camera
    o, d, w = footprint_rays(scene, order)
    L = np.broadcast_to(radiance(o, d), (3, o.shape[1]))
    return np.einsum("chwk,k->hwc", L.reshape(3, cam.height, cam.width, -1), w)


def check(result, expected, label):
    tests = agree_with_closed_form(result, expected, quadrants(*expected.shape[:2]), ALPHA, M)
    assert not failures(tests), f"{label}:\n{failures(tests)}"
    print(f"{label}: {summary(tests)}")


# --------------------------------------------------------------------------------------------
# Beer–Lambert: an absorbing slab in front of a backlight
# --------------------------------------------------------------------------------------------

BACKLIGHT = 2.0


def backlit(shapes, spp, max_depth=-1, res=RES, fov=20, origin=(0, 0, 4)):
    """The camera looks down −z at a constant backlight (30 × 30 at z = −3, facing +z, black:
    it reflects nothing back)."""
    d = {"type": "scene", "integrator": {"type": "volpath", "max_depth": max_depth},
         "sensor": sensor(list(origin), [0, 0, 0], [0, 1, 0], fov, res, spp=spp),
         "backlight": {"type": "rectangle", "to_world": tf.translate([0, 0, -3]) @ tf.scale([30, 30, 1]),
                       "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(BACKLIGHT)}}}
    d.update(shapes)
    return renderer.load_dict(d)


def slab(thickness, fog, half_width=20.0):
    """A box z ∈ [−thickness/2, thickness/2] with a null boundary, filled with `fog`."""
    return {"type": "cube", "to_world": tf.scale([half_width, half_width, thickness / 2]),
            "bsdf": {"type": "null"}, "interior": fog}


@pytest.mark.item("ch08.free-flight")
@pytest.mark.item("ch08.null-boundary")
@pytest.mark.parametrize("sigma_t, scale", [(1.0, 1.0), ([0.3, 0.6, 0.9], 2.0)])
def test_beer_lambert_slab(sigma_t, scale):
    thickness = 1.0
    scene = backlit({"slab": slab(thickness, medium(sigma_t, 0.0, scale=scale))}, spp=256)
    sigma = np.broadcast_to(np.asarray(sigma_t, float) * scale, (3,))[:, None]
    expected = footprint_image(scene, lambda o, d: BACKLIGHT * np.exp(-sigma * thickness / np.abs(d[2])))
    result = renderer.render(scene, seed=1)
    check(result, expected, f"Beer–Lambert slab σ_t = {sigma[:, 0].tolist()}")


@pytest.mark.item("ch08.free-flight")
def test_absorbing_sphere():
    sigma, radius = 1.0, 1.0
    scene = backlit({"ball": {"type": "sphere", "radius": radius, "bsdf": {"type": "null"},
                              "interior": medium(sigma, 0.0)}}, spp=256, fov=35)
    scene.build()

    def through_sphere(o, d):
        # the chord of the tessellated sphere along each ray, from its two crossings
        o32, d32 = o.astype(np.float32), d.astype(np.float32)
        first = scene.accel.intersect(o32, d32)
        on_ball = first.valid & scene.material_null[scene.tri_material[np.maximum(first.prim, 0)]]
        inside = (o32 + d32 * (first.t + 1e-4)).astype(np.float32)
        second = scene.accel.intersect(inside, d32)
        chord = np.where(on_ball, second.t + 1e-4, 0.0)
        return BACKLIGHT * np.exp(-sigma * chord)

    expected = footprint_image(scene, through_sphere)
    result = renderer.render(scene, seed=2)
    check(result, expected, "absorbing sphere τ = 1")


def test_disc_average_of_the_absorbing_sphere_formula():
    """media.md's orthographic average over the disc, L[1 − (1 + 2τ)e^{−2τ}]/(2τ²), is the mean
    of L exp(−2σ√(R² − b²)) over the disc: 0.2969971 L for τ = 1 (a check of the formula)."""
    tau = 1.0
    value = (1 - (1 + 2 * tau) * np.exp(-2 * tau)) / (2 * tau * tau)
    mean, _ = integrate.quad(lambda b: np.exp(-2 * tau * np.sqrt(1 - b * b)) * 2 * b, 0, 1)
    assert abs(value - 0.2969971) < 1e-7 and abs(mean - value) < 1e-9


# --------------------------------------------------------------------------------------------
# the volumetric furnace
# --------------------------------------------------------------------------------------------

SKY = 1.5


def furnace(sample_emitters, max_depth=-1, rr_depth=5, spp=64, integrator="volpath", **shapes):
    fog = medium(2.0, 1.0, sample_emitters=sample_emitters, phase={"type": "hg", "g": 0.6})
    return renderer.load_dict({
        "type": "scene",
        "integrator": {"type": integrator, "max_depth": max_depth, "rr_depth": rr_depth},
        "sensor": sensor([0, 0, 3], [0, 0, 0], [0, 1, 0], 45, RES, spp=spp),
        "ball": {"type": "sphere", "radius": 1.0, "bsdf": {"type": "null"}, "interior": fog},
        "sky": {"type": "constant", "radiance": rgb(SKY)}, **shapes})


@pytest.mark.item("ch08.free-flight")
@pytest.mark.item("ch08.null-boundary")
def test_volumetric_furnace_has_zero_variance():
    """Albedo 1, grey σ_t, no NEE, no roulette: every path carries β = 1 until it leaves the
    sphere and sees the sky, so every sample is exactly L. (max_depth 1000 instead of −1: no
    path in this sphere comes near it, and a broken boundary cannot trap a path forever.)"""
    result = renderer.render(furnace(sample_emitters=False, max_depth=1000, rr_depth=100_000), seed=3)
    np.testing.assert_allclose(result.image, SKY, rtol=1e-6, err_msg="the furnace is not exactly L")
    np.testing.assert_array_equal(result.variance, 0)


@pytest.mark.item("ch08.nee-medium")
def test_volumetric_furnace_with_nee_and_roulette():
    scene = furnace(sample_emitters=True)
    check(renderer.render(scene, seed=4), np.full((RES, RES, 3), SKY), "furnace with NEE, MIS, RR")


@pytest.mark.item("ch08.nee-medium")
@pytest.mark.parametrize("integrator", ["volpath", "volpathmis"])
def test_volpath_draws_every_number_from_the_sample_stream(integrator):
    """volpath and volpathmis take every number from the stream's dimensions (next_1d /
    next_2d for the paths' lanes): with Owen-scrambled Sobol points (8 randomisations, so the
    film's variance is honest for correlated samples) the furnace with NEE, MIS and roulette is
    still L. A stateless stream has nothing else to draw from, so a draw outside it fails."""
    scene = furnace(sample_emitters=True, integrator=integrator)
    result = renderer.render(scene, seed=15, sampler=make_sampler("sobol", 64, randomizations=8))
    check(result, np.full((RES, RES, 3), SKY), f"furnace with NEE, MIS, RR on sobol, {integrator}")


def test_stateless_sampler_gives_the_same_image_for_any_chunking():
    """Each draw of a volpath step has its own dimension, whichever branch (medium point,
    surface, null crossing, thindielectric lobe choice) the path is in: with a stateless
    sampler the image does not depend on how the samples are cut into wavefronts."""
    pane = {"type": "rectangle", "to_world": tf.translate([0, 0, 1.5]) @ tf.scale([0.6, 0.6, 1]),
            "bsdf": {"type": "thindielectric"}}
    floor = {"type": "rectangle", "to_world": tf.translate([0, -1.2, 0]) @ tf.rotate([1, 0, 0], -90)
             @ tf.scale([3, 3, 1]), "bsdf": diffuse(0.5)}
    scene = furnace(sample_emitters=True, rr_depth=2, spp=8, pane=pane, floor=floor)
    images = [renderer.render(scene, seed=16, sampler=make_sampler("sobol", 8), chunk=chunk).image
              for chunk in (RES * RES * 8, 250)]
    np.testing.assert_array_equal(images[0], images[1])


def test_volumetric_furnace_negative_control():
    """max_depth 3 drops every path that scatters more than twice: the image must be darker
    than L, significantly (this is the test's power: a finite depth is detected)."""
    result = renderer.render(furnace(sample_emitters=False, max_depth=3, rr_depth=100_000), seed=5)
    mean, var = pixel_average(result)
    r = z_test_estimate((mean[0], var[0]), SKY, alpha=ALPHA, m=M)
    assert not r.passed and mean[0] < SKY, f"max_depth 3 was not detected: {r.message}"


# --------------------------------------------------------------------------------------------
# single scattering from a slab under the sky
# --------------------------------------------------------------------------------------------

def single_scattering_slab(mu, tau, albedo, sky):
    """Radiance (float64) seen through a slab of optical thickness τ under a constant sky, at
    view cosine μ, with scattering orders 0 and 1 only (isotropic phase)."""
    source = lambda t: 0.5 * albedo * sky * (special.expn(2, t) + special.expn(2, tau - t))
    scattered, _ = integrate.quad(lambda t: source(t) * np.exp(-t / mu) / mu, 0, tau, limit=200)
    return sky * np.exp(-tau / mu) + scattered


@pytest.mark.item("ch08.nee-medium")
@pytest.mark.item("ch08.null-boundary")
def test_single_scattering_from_a_slab():
    sigma, thickness, albedo = 2.0, 0.5, 0.5
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath", "max_depth": 2},
        "sensor": sensor([0, 0, 5], [0, 0, 0], [0, 1, 0], 2, RES, spp=512),
        "slab": slab(thickness, medium(sigma, albedo), half_width=30.0),
        "sky": {"type": "constant", "radiance": rgb(SKY)}})
    tau = sigma * thickness
    cam = scene.camera
    o, d, w = footprint_rays(scene, 2)
    centre_mu = np.abs(d[2]).reshape(cam.height, cam.width, -1).mean(-1)
    # μ varies by < 1e-4 over the 2° field of view: the pixel-centre value is exact to 1e-8
    expected = np.vectorize(lambda mu: single_scattering_slab(mu, tau, albedo, SKY))(centre_mu)
    check(renderer.render(scene, seed=6), np.repeat(expected[..., None], 3, 2),
          "single scattering from a slab, τ = 1, α = 0.5")


@pytest.mark.item("ch08.free-flight")
@pytest.mark.parametrize("integrator", ["volpath", pytest.param("volpathmis", marks=pytest.mark.item("ch08.spectral-mis"))])
def test_single_scattering_in_a_chromatic_slab(integrator):
    """σ_t differs 10× between the channels (τ = 0.15, 0.5, 1.5): volpath's one channel per path
    and volpathmis' spectral MIS must both give each channel its own closed form."""
    sigma, scale, thickness, albedo = [0.1, 0.33, 1.0], 3.0, 0.5, 0.5
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": integrator, "max_depth": 2},
        "sensor": sensor([0, 0, 5], [0, 0, 0], [0, 1, 0], 2, RES, spp=256),
        "slab": slab(thickness, medium(sigma, albedo, scale=scale), half_width=30.0),
        "sky": {"type": "constant", "radiance": rgb(SKY)}})
    cam = scene.camera
    _, d, _ = footprint_rays(scene, 2)
    centre_mu = np.abs(d[2]).reshape(cam.height, cam.width, -1).mean(-1)
    expected = np.stack([np.vectorize(lambda mu, t=tau: single_scattering_slab(mu, t, albedo, SKY))(centre_mu)
                         for tau in np.array(sigma) * scale * thickness], axis=-1)
    result = renderer.render(scene, seed=14)
    check(result, expected, f"chromatic single scattering, {integrator}")
    print(f"  {integrator}: mean variance of the pixel means per channel {result.variance.mean((0, 1))}")


# --------------------------------------------------------------------------------------------
# a point light in absorbing fog
# --------------------------------------------------------------------------------------------

@pytest.mark.item("ch08.nee-medium")
@pytest.mark.item("ch08.transmittance")
def test_point_light_in_fog():
    sigma, rho, intensity, light = 0.4, 0.8, 3.0, np.array([0.3, 0.2, 1.0])
    camera = sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, RES, spp=256)
    camera["medium"] = {"type": "ref", "id": "fog"}
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath", "max_depth": 2},
        "fog": medium(sigma, 0.0),
        "sensor": camera,
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]), "bsdf": diffuse(rho)},
        "light": {"type": "point", "position": light.tolist(), "intensity": rgb(intensity)}})

    def radiance(o, d):
        t = -o[2] / d[2]
        x = o + t * d
        to_light = light[:, None] - x
        r = np.linalg.norm(to_light, axis=0)
        cos = to_light[2] / r
        return np.exp(-sigma * t) * rho / np.pi * intensity * cos * np.exp(-sigma * r) / r ** 2

    check(renderer.render(scene, seed=7), footprint_image(scene, radiance), "point light in fog")


# --------------------------------------------------------------------------------------------
# no media: volpath is the surface path tracer
# --------------------------------------------------------------------------------------------

def test_volpath_without_media_is_path_mis_sample_for_sample():
    scene = cornell_box(res=12, spp=16)
    a = renderer.render(scene, seed=8, integrator="volpath")
    b = renderer.render(scene, seed=8, integrator="path_mis")
    np.testing.assert_array_equal(a.image, b.image)


class _VolumetricLoop(VolPathIntegrator):
    """volpath with its volumetric loop run on every scene, media or not."""

    def radiance(self, scene, origins, directions, rng):
        return self.volumetric_radiance(scene, origins, directions, rng)


def test_volumetric_loop_without_media_agrees_with_path_mis():
    scene = cornell_box(res=12, spp=128)
    a = renderer.render(scene, seed=9, integrator=_VolumetricLoop(max_depth=-1))
    b = renderer.render(scene, seed=10, integrator="path_mis")
    tests = agree_with_each_other(a, b, quadrants(12, 12), ALPHA, M)
    assert not failures(tests), failures(tests)
    print(f"volumetric loop vs path_mis (Cornell box): {summary(tests)}")


def test_hidden_emitter_stays_hidden_behind_a_null_boundary():
    """hide_emitters hides what the camera sees directly, also through an empty null box (a
    crossing is not a vertex)."""
    scene = backlit({"box": slab(1.0, medium(0.0, 0.0))}, spp=4)
    result = renderer.render(scene, seed=11, hide_emitters=True)
    np.testing.assert_array_equal(result.image, 0)
    shown = renderer.render(scene, seed=11)
    np.testing.assert_allclose(shown.image, BACKLIGHT, rtol=1e-6)


# --------------------------------------------------------------------------------------------
# stress: extreme coefficients and phase functions
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("sigma", [1e-6, 1e4])
def test_stress_extreme_extinction_in_a_slab(sigma):
    """σ_t = 1e-6 lets the backlight through (a collision is a one-in-a-million event) and
    σ_t = 1e4 blocks it (T = e^−10⁴ = 0): both images are exact, finite, without warnings."""
    scene = backlit({"slab": slab(1.0, medium(sigma, 0.0))}, spp=16, fov=5)
    result = renderer.render(scene, seed=12)
    assert result.stats["non_finite_samples"] == 0
    expected = BACKLIGHT * np.exp(-sigma)
    mean, var = pixel_average(result)
    # a Bernoulli estimator: each sample is L or 0; with T = 1 − 1e-6 almost surely all are L
    assert np.all(np.isfinite(result.image))
    assert abs(mean[0] - expected) <= 6 * np.sqrt(var[0]) + 1e-6 * BACKLIGHT, (mean, expected)


@pytest.mark.parametrize("g", [-0.999, 0.999])
def test_stress_sharp_phase_functions_keep_the_furnace_exact(g):
    fog = medium(20.0, 1.0, sample_emitters=False, phase={"type": "hg", "g": g})
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath", "max_depth": 20_000, "rr_depth": 100_000},
        "sensor": sensor([0, 0, 3], [0, 0, 0], [0, 1, 0], 30, 6, spp=4),
        "ball": {"type": "sphere", "radius": 1.0, "bsdf": {"type": "null"}, "interior": fog},
        "sky": {"type": "constant", "radiance": rgb(SKY)}})
    result = renderer.render(scene, seed=13)
    np.testing.assert_allclose(result.image, SKY, rtol=1e-6)

"""Chapter 4: the other extreme of f_r, a perfect mirror (Mitsuba's `conductor`).

A mirror's BRDF is a delta: all the light from ω_i leaves along its mirror direction. It cannot
be evaluated (f and pdf are 0 for any pair one could pick), only sampled, and its sample weight
f·cos/p is just the reflectance. The render test is exact: the camera sees an emitter of
constant radiance through the mirror, so every camera sample is ρ_s·L_e (zero variance).
Float32 values are compared to a relative FLOAT32 = 4·2⁻²⁴.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.bsdfs import Conductor
from renderer.bsdfs.fresnel import fresnel_conductor

from scenes_for_tests import mirror_to_emitter

pytestmark = pytest.mark.chapter(4)

FLOAT32 = 4 * 2.0 ** -24


def upper_directions(n, seed):
    g = np.random.default_rng(seed).standard_normal((3, n))
    g[2] = np.abs(g[2]) + 1e-3
    return (g / np.linalg.norm(g, axis=0)).astype(np.float32)


def uniforms(n, seed):
    return np.random.default_rng(seed).random((2, n)).astype(np.float32)


@pytest.mark.item("ch04.mirror")
def test_reflects_about_the_normal():
    """ω_i = 2(n·ω_o) n − ω_o with n = +z in the local frame: same angle to the normal, the
    opposite azimuth, unit length, in the plane of ω_o and n."""
    wo = upper_directions(1000, 1)
    s = Conductor().sample(wo, uniforms(1000, 2))
    n = np.array([[0.0], [0.0], [1.0]])
    expected = 2 * (wo * n).sum(0) * n - wo
    assert np.abs(s.wi - expected).max() <= FLOAT32, "ω_i is not the mirror image of ω_o"
    assert np.abs(np.linalg.norm(s.wi, axis=0) - 1).max() <= 8 * FLOAT32


@pytest.mark.item("ch04.mirror")
def test_weight_is_the_reflectance_and_the_sample_is_a_delta():
    wo = upper_directions(200, 3)
    ideal = Conductor().sample(wo, uniforms(200, 4))
    assert np.all(ideal.weight == 1), "an ideal mirror reflects everything: weight 1"
    assert np.all(ideal.is_delta), "a mirror sample comes from a delta lobe"
    assert np.all(ideal.pdf == 0), "a delta has no density per steradian (pdf is reported as 0)"
    tint = np.array([0.9, 0.5, 0.2], np.float32)
    tinted = Conductor(specular_reflectance=tint).sample(wo, uniforms(200, 5))
    assert np.abs(tinted.weight - tint[:, None]).max() <= FLOAT32 * tint.max(), \
        f"weight {tinted.weight[:, 0]} vs specular_reflectance {tint}"


@pytest.mark.item("ch04.mirror")
def test_weight_of_a_metal_is_its_fresnel_reflectance():
    """At normal incidence a conductor with complex IOR η + ik reflects
    F = ((η − 1)² + k²) / ((η + 1)² + k²); at any angle the weight is F(cos θ_o)."""
    eta, k = np.array([0.2, 0.9, 1.1]), np.array([3.9, 2.4, 2.2])
    wo = np.tile(np.array([[0.0], [0.0], [1.0]], np.float32), (1, 4))
    s = Conductor(eta=eta, k=k).sample(wo, uniforms(4, 6))
    F = ((eta - 1) ** 2 + k ** 2) / ((eta + 1) ** 2 + k ** 2)
    assert np.abs(s.weight - F[:, None]).max() <= 16 * FLOAT32, f"weight {s.weight[:, 0]} vs F = {F}"
    # at other angles the weight is the (given) exact conductor formula at cos θ_o
    oblique = upper_directions(200, 11)
    s = Conductor(eta=eta, k=k, specular_reflectance=0.8).sample(oblique, uniforms(200, 12))
    expected = 0.8 * fresnel_conductor(oblique[2], eta, k)
    assert np.abs(s.weight - expected).max() <= 16 * FLOAT32, "weight ≠ specular_reflectance · F(cos θ_o)"


@pytest.mark.item("ch04.mirror")
def test_no_reflection_from_below():
    wo = upper_directions(100, 7) * np.array([[1], [1], [-1]], np.float32)
    s = Conductor().sample(wo, uniforms(100, 8))
    assert np.all(s.weight == 0), "a one-sided mirror seen from behind reflects nothing"


@pytest.mark.item("ch04.mirror")
def test_eval_and_pdf_are_zero():
    """No pair of directions chosen independently is ever exactly the mirror pair."""
    wo, wi = upper_directions(100, 9), upper_directions(100, 10)
    bsdf = Conductor()
    assert np.all(bsdf.eval(wo, wi) == 0) and np.all(bsdf.pdf(wo, wi) == 0)
    mirrored = wo * np.array([[-1], [-1], [1]], np.float32)
    assert np.all(bsdf.eval(wo, mirrored) == 0) and np.all(bsdf.pdf(wo, mirrored) == 0)


@pytest.mark.item("ch04.mirror")
@pytest.mark.parametrize("reflectance", [None, (0.9, 0.5, 0.2)], ids=["ideal", "tinted"])
def test_camera_sees_the_emitter_through_the_mirror(reflectance):
    """Camera → mirror → emitter is a path of two vertices (max_depth = 2): every pixel is
    exactly ρ_s·L_e, with zero variance. With max_depth = 1 the mirror is black."""
    radiance = 3.0
    scene = mirror_to_emitter(radiance=radiance, reflectance=reflectance)
    result = renderer.render(scene, spp=4, seed=1, integrator="path_bsdf", max_depth=2)
    rho = np.ones(3) if reflectance is None else np.asarray(reflectance)
    expected = rho * radiance
    err = np.abs(result.image - expected).max((0, 1)) / expected
    assert np.all(err <= FLOAT32), \
        f"pixels {result.image.reshape(-1, 3).min(0)}–{result.image.reshape(-1, 3).max(0)} vs ρ_s·L_e = {expected}"
    direct = renderer.render(scene, spp=1, seed=2, integrator="path_bsdf", max_depth=1)
    assert np.all(direct.image == 0), "with one vertex only, nothing emits toward the camera"

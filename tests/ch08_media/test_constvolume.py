"""Chapter 8: a `constvolume` read from a scene is its value everywhere in its cube.

A heterogeneous medium whose σ_t and albedo are constvolumes (an rgb and a float value) must
behave, inside σ_t's unit cube placed by its to_world (here [−20, 20]³), as the homogeneous medium
with the same coefficients:
- σ_t(x) = scale·value and σ_s(x) = σ_t(x)·albedo at points inside and outside the cube (eval
  reads the value anywhere), with the majorant scale·max(value); and with Mitsuba installed, the
  same three numbers read back from Mitsuba's own heterogeneous medium loaded from the same file;
- the medium exists only inside the cube, as in Mitsuba 3 (which clips the medium's rays to σ_t's
  bounding box, a constvolume's too): ratio tracking along a segment that leaves the cube halfway
  estimates exp(−scale·value_k·(the length inside)); Mitsuba's bounding box of the same
  constvolume is the same cube;
- ratio tracking through the loaded medium, on a segment far from the origin, estimates the
  transmittance exp(−scale·value_k·d) of each channel k; and delta tracking in channel c flies
  through with probability exp(−scale·value_c·d). Ratio tracking is unbiased for any majorant
  (its factors 1 − σ/μ just turn negative below σ), so only the delta-tracking test sees a
  majorant that is too small. z-tests, α = 0.01 Šidák over the twelve; fixed seeds.
- Spectral delta tracking through the rgb constvolume, one random channel per flight, is
  unbiased in every channel k: E[β_k·1{through}] = exp(−scale·value_k·d). This test found a bias
  when collisions were decided by the path's channel c (our first version): where σ_t[c]
  equals the majorant — everywhere in an rgb constvolume, whose majorant is scale·max(value) — a
  null collision had probability 0 in channel c, while channel k's integrand σ_n[k] > 0 there
  is not zero, so that part of channel k's expectation was never sampled (E[β_0·1{through}] ≈
  0.36 instead of 0.51). Collisions are now decided by the channels' mean σ_t.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.scene.load_xml import load_string
from renderer.verify import z_test_mean

pytestmark = pytest.mark.chapter(8)

SIGMA_T = np.array([0.5, 1.0, 2.0])
ALBEDO = 0.6
SCALE = 1.5
SCENE = f"""<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <shape type="cube">
        <bsdf type="null"/>
        <medium type="heterogeneous" name="interior">
            <volume type="constvolume" name="sigma_t">
                <rgb name="value" value="{', '.join(str(s) for s in SIGMA_T)}"/>
                <transform name="to_world"><translate value="-0.5, -0.5, -0.5"/><scale value="40"/></transform>
            </volume>
            <volume type="constvolume" name="albedo"><float name="value" value="{ALBEDO}"/></volume>
            <float name="scale" value="{SCALE}"/>
        </medium>
    </shape>
</scene>"""
#: points inside the cube and far outside it, (3, n)
POINTS = np.array([[0, 0, 0], [0.3, -0.7, 0.9], [10, -3, 2], [-250, 40, 7]], np.float32).T
ALPHA = 0.01
#: z-tests in this file: three channels × (ratio tracking inside and across the cube's face,
#: delta tracking, spectral delta tracking)
M = 12
N = 100_000


def far_rays():
    """N rays (3, N) starting far from the origin, along a unit direction."""
    o = np.tile(np.array([[10], [-3], [2]], np.float32), (1, N))
    w = np.tile(np.array([[0.6], [0.0], [0.8]], np.float32), (1, N))
    return o, w


def loaded_medium():
    (mesh,) = load_string(SCENE).meshes
    assert mesh.interior is not None
    return mesh.interior


def test_constvolume_coefficients_are_the_same_everywhere():
    medium = loaded_medium()
    sigma_t, sigma_s = medium.coefficients(POINTS)
    expect_t = np.tile((SCALE * SIGMA_T)[:, None], (1, POINTS.shape[1]))
    np.testing.assert_allclose(sigma_t, expect_t, rtol=1e-6)
    np.testing.assert_allclose(sigma_s, ALBEDO * expect_t, rtol=1e-6)
    assert float(medium.majorant) == pytest.approx(SCALE * SIGMA_T.max(), rel=1e-6)


def test_constvolume_coefficients_match_mitsuba():
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    ours = loaded_medium()
    sigma_t, sigma_s = ours.coefficients(POINTS)
    theirs = mi.load_string(SCENE).shapes()[0].interior_medium()
    for i, p in enumerate(POINTS.T):
        mei = mi.MediumInteraction3f()
        mei.p = mi.Point3f(*map(float, p))
        mi_sigma_s, _, mi_sigma_t = theirs.get_scattering_coefficients(mei)
        np.testing.assert_allclose(sigma_t[:, i], np.array(mi_sigma_t), rtol=1e-6)
        np.testing.assert_allclose(sigma_s[:, i], np.array(mi_sigma_s), rtol=1e-6)
        np.testing.assert_allclose(float(ours.majorant), np.array(theirs.get_majorant(mei)),
                                   rtol=1e-6)


@pytest.mark.item("ch08.transmittance")
def test_ratio_tracking_through_a_loaded_constvolume_is_beer_lambert():
    medium = loaded_medium()
    d = 0.9
    o, w = far_rays()
    T = medium.transmittance(o, w, np.full(N, d, np.float32),
                             sampler=np.random.default_rng(17)).astype(np.float64)
    for k in range(3):
        expected = np.exp(-SCALE * SIGMA_T[k] * d)
        r = z_test_mean(T[k], expected, alpha=ALPHA, m=M)
        assert r.passed, f"channel {k}: E[T] vs exp(−scale·σ_t·d) = {expected:.5f}: {r.message}"


@pytest.mark.item("ch08.transmittance")
def test_the_medium_ends_at_the_constvolumes_cube():
    medium = loaded_medium()
    # from x = 19 along +x for 2 units: 1 inside the cube [−20, 20]³, 1 outside it
    o, w = np.tile(np.array([[19], [0.5], [-3]], np.float32), (1, N)), np.tile(
        np.array([[1], [0], [0]], np.float32), (1, N))
    T = medium.transmittance(o, w, np.full(N, 2.0, np.float32),
                             sampler=np.random.default_rng(23)).astype(np.float64)
    for k in range(3):
        expected = np.exp(-SCALE * SIGMA_T[k] * 1.0)
        r = z_test_mean(T[k], expected, alpha=ALPHA, m=M)
        assert r.passed, f"channel {k}: E[T] vs exp(−scale·σ_t·1) = {expected:.5f}: {r.message}"


def test_constvolume_cube_matches_mitsubas_bounding_box():
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    ours = load_string(SCENE).meshes[0].interior.sigma_t_volume
    theirs = mi.load_dict(ours.to_mitsuba())
    box = theirs.bbox()
    corners = ours.to_world @ np.array([[0, 1], [0, 1], [0, 1], [1, 1]], np.float64)
    np.testing.assert_allclose(np.array(box.min), corners[:3, 0], atol=1e-5)
    np.testing.assert_allclose(np.array(box.max), corners[:3, 1], atol=1e-5)


@pytest.mark.item("ch08.delta-tracking")
def test_delta_tracking_through_a_loaded_constvolume_is_beer_lambert_in_its_channel():
    medium = loaded_medium()
    d = 0.9
    o, w = far_rays()
    for c in range(3):
        s = medium.sample_distance(o, w, np.full(N, d, np.float32), np.full(N, c, np.int64),
                                   np.random.default_rng(18 + c))
        expected = np.exp(-SCALE * SIGMA_T[c] * d)
        through = np.where(s.scattered, 0.0, s.weight[c]).astype(np.float64)
        r = z_test_mean(through, expected, alpha=ALPHA, m=M)
        assert r.passed, (f"channel {c}: E[β_c·1{{through}}] vs exp(−scale·σ_t·d) = "
                          f"{expected:.5f}: {r.message}")


@pytest.mark.item("ch08.delta-tracking")
def test_spectral_delta_tracking_through_an_rgb_constvolume_is_unbiased_in_every_channel():
    medium = loaded_medium()
    d = 0.9
    o, w = far_rays()
    channel = np.random.default_rng(21).integers(0, 3, N)
    s = medium.sample_distance(o, w, np.full(N, d, np.float32), channel, np.random.default_rng(22))
    for k in range(3):
        expected = np.exp(-SCALE * SIGMA_T[k] * d)
        through = np.where(s.scattered, 0.0, s.weight[k]).astype(np.float64)
        r = z_test_mean(through, expected, alpha=ALPHA, m=M)
        assert r.passed, f"channel {k}: E[β_k·1{{through}}] vs {expected:.5f}: {r.message}"

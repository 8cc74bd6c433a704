"""`<spectrum type="blackbody">`: Planck's law (W/(m²·sr·nm), Mitsuba's unit) converted to
linear sRGB as every emission spectrum is.

Mitsuba 3.9's rgb variants load a blackbody but refuse to render it ("Not implemented for
non-spectral modes"), so there is no rgb-variant value to copy. Two comparisons instead:
- the rgb Mitsuba's rgb variants give the same Planck spectrum written as wavelength:value
  pairs (`mi.spectrum_list_to_srgb`): equal to rtol 1e-4 (the same integration);
- the pixel value of Mitsuba's scalar_spectral render of a black-body lamp (REFERENCE below):
  our rgb differs by at most 0.25 % per channel between 2000 and 10000 K (green and blue
  0.1-0.25 % lower: the spectral film's own colour integration, a systematic difference many
  standard errors wide), and at 1000 K the spectral render's blue is slightly negative where
  the rgb conversion clamps to 0.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_file, load_string
from renderer.scene.spectra import _LAMBDA, blackbody_to_rgb, planck

HERE = Path(__file__).parent / "language"
TEMPERATURES = (1000, 2000, 3000, 5000, 6500, 10000)

#: Mitsuba 3.9.1 scalar_spectral: a 2×2 box-filtered view filled by an area emitter with
#: <spectrum type="blackbody"><float name="temperature" value="T"/></spectrum>, the mean pixel
#: of 16 renders of 1024 spp (seeds 0..15) and its standard error: T -> (rgb, standard error)
REFERENCE = {
    1000: ((1.6978862e-04, 1.4660885e-06, -3.3236192e-06), (1.77e-07, 2.71e-08, 3.30e-10)),
    2000: ((16.011253, 4.118949, 0.1296418), (0.0099654, 0.0019535, 0.0013852)),
    3000: ((732.82227, 350.08212, 112.80188), (0.40130, 0.07149, 0.28991)),
    5000: ((15257.379, 12096.960, 9610.3008), (7.7303, 0.8021, 20.509)),
    6500: ((43907.156, 41451.047, 43677.051), (21.301, 4.2005, 90.218)),
    10000: ((158408.16, 180874.73, 260679.44), (73.735, 36.238, 524.30)),
}


def test_plancks_law_at_its_peak():
    # Wien: the peak is at b/T with b = 2.897771955e-3 m·K; L there in closed form
    T = 5000.0
    peak = 2.897771955e-3 / T * 1e9
    grid = np.linspace(peak - 50, peak + 50, 2001)
    assert grid[np.argmax(planck(grid, T))] == pytest.approx(peak, abs=0.1)
    h, c, k = 6.62607015e-34, 2.99792458e8, 1.380649e-23
    lam = peak * 1e-9
    expected = 2 * h * c ** 2 / lam ** 5 / np.expm1(h * c / (lam * k * T)) * 1e-9
    assert planck(peak, T) == pytest.approx(expected, rel=1e-12)


def test_the_scene_file_gives_each_lamp_its_black_body():
    scene = load_file(HERE / "blackbody.xml")
    warm, cool = (m.emitter.radiance for m in scene.meshes)
    np.testing.assert_allclose(warm, blackbody_to_rgb(3000.0), rtol=1e-6)
    np.testing.assert_allclose(cool, blackbody_to_rgb(6500.0, 450.0, 700.0), rtol=1e-6)
    # the narrower range drops light at both ends: less luminance Y (Rec. 709 weights)
    luminance = np.array([0.2126, 0.7152, 0.0722])
    assert cool @ luminance < blackbody_to_rgb(6500.0) @ luminance


@pytest.mark.parametrize("xml, needle", [
    ('<spectrum type="blackbody" name="radiance"/>', "needs the property 'temperature'"),
    ('<spectrum type="blackbody" name="radiance"><float name="temperature" value="-5"/>'
     '</spectrum>', "positive"),
    ('<spectrum type="blackbody" name="radiance"><float name="temperature" value="5"/>'
     '<float name="scale" value="2"/></spectrum>', "unknown property 'scale'"),
    ('<spectrum type="regular" name="radiance"/>', "supported: blackbody"),
])
def test_blackbody_errors_are_one_located_line(xml, needle):
    text = ('<scene version="3.0.0"><sensor type="perspective"/><shape type="rectangle">'
            f'<emitter type="area">{xml}</emitter></shape></scene>')
    with pytest.raises(SceneError, match=needle) as info:
        load_string(text, source="b.xml")
    assert "\n" not in str(info.value) and "b.xml:1" in str(info.value)


def test_a_blackbody_reflectance_is_refused():
    text = ('<scene version="3.0.0"><sensor type="perspective"/><shape type="rectangle">'
            '<bsdf type="diffuse"><spectrum type="blackbody" name="reflectance">'
            '<float name="temperature" value="3000"/></spectrum></bsdf></shape></scene>')
    with pytest.raises(SceneError, match="emission spectrum"):
        load_string(text)


@pytest.mark.mitsuba
@pytest.mark.parametrize("T", TEMPERATURES)
def test_the_rgb_variants_convert_the_same_planck_spectrum_to_the_same_rgb(T):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    theirs = np.array(mi.spectrum_list_to_srgb(_LAMBDA.tolist(), planck(_LAMBDA, T).tolist(),
                                               bounded=False, d65=False))
    np.testing.assert_allclose(blackbody_to_rgb(T), np.maximum(theirs, 0), rtol=1e-4,
                               atol=1e-9 * theirs.max())


@pytest.mark.parametrize("T", TEMPERATURES[1:])
def test_the_spectral_render_of_mitsuba_differs_by_at_most_a_quarter_percent(T):
    # the documented systematic bound (0.25 %) plus the reference's own error: z at α = 0.01,
    # Šidák over the 15 channels compared
    from scipy.stats import norm

    from renderer.verify import sidak

    mean, se = (np.array(x) for x in REFERENCE[T])
    z = norm.isf(sidak(0.01, 15) / 2)
    assert np.all(np.abs(blackbody_to_rgb(T) - mean) <= 2.5e-3 * mean + z * se)

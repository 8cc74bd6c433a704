"""Defaults that Mitsuba 3 fixes, pinned: a scene file that leaves a setting out must render
what Mitsuba renders.

A changed default passes every test that sets the value explicitly, so each default is checked
here on a scene or plugin that leaves it out: the integrators' settings (max_depth, rr_depth,
hide_emitters, the MIS heuristic of Mitsuba's `path`), the sensor, film and sampler, the BSDFs'
parameters, the emitters' radiance and intensity. The values are Mitsuba's documented defaults;
where Mitsuba is installed the same plugins are loaded there too and the values read back.
"""
from __future__ import annotations

import importlib.util

import numpy as np
import pytest

import renderer
from renderer.integrators import from_scene, make_integrator
from renderer.registry import registered

HAVE_MITSUBA = importlib.util.find_spec("mitsuba") is not None

#: Mitsuba's `path`: no depth limit, roulette from the fifth vertex, emitters visible, and the
#: power heuristic in its MIS weights
PATH_DEFAULTS = {"max_depth": -1, "rr_depth": 5, "hide_emitters": False}
IOR_BK7, IOR_AIR = 1.5046, 1.000277


SENSOR = {"type": "perspective", "fov": 45.0, "film": {"type": "hdrfilm", "rfilter": {"type": "box"}}}


def load(sensor=SENSOR, **objects):
    """A scene of `objects` seen by a sensor that leaves every default alone."""
    return renderer.load_dict({"type": "scene", "sensor": sensor, **objects}, source="<defaults>")


@pytest.fixture(scope="module")
def mi():
    if not HAVE_MITSUBA:
        pytest.skip("Mitsuba 3 is not installed (pip install '.[reference]')")
    import mitsuba

    mitsuba.set_variant("scalar_rgb")
    return mitsuba


@pytest.mark.parametrize("name", ["path_bsdf", "path_nee", "path"])
def test_path_tracers_default_to_mitsubas_depths(name):
    """The iterative tracers take Mitsuba's settings (the chapter 5 recursive tracer is a
    lesson, not a Mitsuba plugin: its own max_depth 8 and no roulette)."""
    integrator = make_integrator(name)
    for key, value in PATH_DEFAULTS.items():
        if key in integrator.defaults:
            assert getattr(integrator, key) == value, f"{name}: default {key} = {getattr(integrator, key)}"
    # roulette's survival rule is Mitsuba's q = min(max β, 0.95)
    assert integrator.rr == "mitsuba"


def test_mitsubas_path_is_mis_with_the_power_heuristic():
    """A scene asking for Mitsuba's `path` without settings gets NEE + MIS with the power
    heuristic and Mitsuba's depths; `path` alone also defaults to the power heuristic."""
    scene = load(integrator={"type": "path"})
    integrator = from_scene(scene.integrator)
    assert integrator.name == "path"
    assert integrator.heuristic == "power"
    assert make_integrator("path").heuristic == "power"
    assert make_integrator("path_nee").heuristic == "none"
    for key, value in PATH_DEFAULTS.items():
        assert getattr(integrator, key) == value, f"scene's path: {key} = {getattr(integrator, key)}"


def test_the_light_sampler_chooses_lights_uniformly_by_default():
    assert make_integrator("path_nee").light_selection == "uniform"
    assert make_integrator("path").light_selection == "uniform"


def test_sensor_film_and_sampler_defaults():
    scene = load()
    cam = scene.camera
    assert (cam.width, cam.height) == (768, 576)
    assert cam.fov_axis == "x"
    assert (cam.near_clip, cam.far_clip) == (0.01, 10000.0)
    assert scene.spp == 4, "the independent sampler's default sample_count is 4"


@pytest.mark.parametrize("name", sorted(registered("sampler")))
def test_every_sampler_defaults_to_four_samples(name):
    """A `<sampler type="...">` without sample_count: Mitsuba's 4 for every sampler (the
    sensor's own default sampler above does not read the sampler plugin's default)."""
    scene = load({**SENSOR, "sampler": {"type": name}})
    assert scene.spp == 4, f"the {name} sampler's default sample_count is 4, got {scene.spp}"


def test_bsdf_defaults():
    scene = load(
        plain={"type": "rectangle"},
        lambert={"type": "rectangle", "bsdf": {"type": "diffuse"}},
        glass={"type": "rectangle", "bsdf": {"type": "dielectric"}},
        metal={"type": "rectangle", "bsdf": {"type": "roughconductor"}},
        mirror={"type": "rectangle", "bsdf": {"type": "conductor"}})
    plain, lambert, glass, metal, mirror = (m.bsdf for m in scene.meshes)
    for b in (plain, lambert):
        np.testing.assert_allclose(b.reflectance, 0.5)
    assert glass.int_ior == IOR_BK7 and glass.ext_ior == IOR_AIR
    np.testing.assert_allclose(glass.specular_reflectance, 1.0)
    np.testing.assert_allclose(glass.specular_transmittance, 1.0)
    d = metal.distribution
    assert d.kind == "beckmann" and d.alpha_u == d.alpha_v == pytest.approx(0.1)
    assert metal.sample_visible
    assert metal.perfect_mirror, "roughconductor's default material is 'none' (F = 1)"
    wo = np.array([[0.3], [0.1], [0.9]], np.float32)
    wo /= np.linalg.norm(wo)
    s = mirror.sample(wo, np.full((2, 1), 0.5, np.float32))
    np.testing.assert_allclose(s.weight, 1.0, atol=1e-6, err_msg="conductor's default is a perfect mirror")


def test_emitter_defaults():
    scene = load(light={"type": "rectangle", "emitter": {"type": "area"}},
                 sky={"type": "constant"},
                 bulb={"type": "point"},
                 spot={"type": "spot"})
    np.testing.assert_allclose(scene.meshes[0].emitter.radiance, 1.0)
    np.testing.assert_allclose(scene.environment.radiance, 1.0)
    point, spot = scene.lights
    np.testing.assert_allclose(point.intensity, 1.0)
    np.testing.assert_allclose(point.position, 0.0)
    np.testing.assert_allclose(spot.intensity, 1.0)
    assert np.degrees(spot.cutoff) == pytest.approx(20.0)
    assert np.degrees(spot.beam) == pytest.approx(15.0), "beam_width defaults to 3/4 of the cutoff"


@pytest.mark.mitsuba
def test_the_pinned_values_are_mitsubas(mi):
    """Load the same plugins in Mitsuba without settings and read its values back."""
    path = mi.load_dict({"type": "path"})
    text = str(path)
    # max_depth is printed as the unsigned 32-bit integer that -1 becomes
    assert ("max_depth = -1" in text or "max_depth = 4294967295" in text) and "rr_depth = 5" in text, text
    sensor = mi.load_dict({"type": "perspective", "fov": 45.0})
    assert list(sensor.film().size()) == [768, 576]
    assert sensor.near_clip() == pytest.approx(0.01) and sensor.far_clip() == pytest.approx(10000.0)
    assert sensor.sampler().sample_count() == 4
    for name in registered("sampler"):
        assert mi.load_dict({"type": name}).sample_count() == 4, name
    params = mi.traverse(mi.load_dict({"type": "diffuse"}))
    assert params["reflectance.value"] == pytest.approx(0.5)
    params = mi.traverse(mi.load_dict({"type": "dielectric"}))
    assert params["eta"] == pytest.approx(IOR_BK7 / IOR_AIR, rel=1e-6)
    params = mi.traverse(mi.load_dict({"type": "roughconductor"}))
    alpha = [v for k, v in params.items() if "alpha" in k]
    assert alpha and all(np.allclose(np.asarray(a), 0.1) for a in alpha), dict(params.items())
    text = str(mi.load_dict({"type": "roughconductor"}))
    assert "beckmann" in text.lower() and "sample_visible = 1" in text, text
    params = mi.traverse(mi.load_dict({"type": "constant"}))
    assert np.allclose(np.asarray(params["radiance.value"]), 1.0)


@pytest.mark.parametrize("name", ["path_bsdf", "path_nee", "path"])
def test_max_depth_zero_renders_nothing(name):
    """Mitsuba's path tracer returns 0 at max_depth 0 (not even emitters seen directly); only
    negative values mean 'no limit'."""
    small = {**SENSOR, "film": {**SENSOR["film"], "width": 4, "height": 4}}
    scene = load(small, sky={"type": "constant"},
                 light={"type": "rectangle", "emitter": {"type": "area"},
                        "to_world": renderer.look_at([0, 0, 1], [0, 0, 0], [0, 1, 0]) @ renderer.scale(0.2)})
    result = renderer.render(scene, spp=2, integrator=name, max_depth=0)
    assert np.all(result.image == 0), f"{name} at max_depth 0 rendered {result.image.max()}"
    seen = renderer.render(scene, spp=2, integrator=name, max_depth=1)
    assert np.all(seen.image > 0), "the light and the sky are in view at max_depth 1"

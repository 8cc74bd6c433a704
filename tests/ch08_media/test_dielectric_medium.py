"""Chapter 8: a `dielectric` boundary with a medium inside (a glass sphere full of fog).

Unlike a null boundary, the glass is a path vertex: the camera path refracts into the sphere,
enters its interior medium, scatters there, and refracts out again. The closed form is a
furnace: a smooth dielectric loses no energy (R + T = 1), an albedo-1 medium loses none either,
and under a uniform sky L the radiance outside is L everywhere; inside the glass it is η² L, and
refraction's 1/η² in the weight brings it back to L. So every pixel is L, whatever the
scattering and the internal reflections do. A furnace cannot see whether the fog is entered at
all (glass alone is a furnace too), so a second case absorbs: a glass slab (η = 1.5) of
thickness d filled with an absorbing medium σ, seen against a backlight L: each ray refracts to
the angle θ_t inside, crosses with a = exp(−σ d / cos θ_t), and the light reflected back and
forth between the faces sums to L (1 − R)² a / (1 − R² a²), R the Fresnel reflectance of one
face at that angle (the η² of entering and leaving cancel). Russian roulette looks at β·η² as Mitsuba's volpath
does: a path inside the sphere has crossed one refraction with η² = 1.5² (β ≈ 1/η²), so its
roulette must see 2.25, outside 1.

z-tests of the quadrant averages per channel, α = 0.01 Šidák over the file's M tests.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
import renderer.integrators.volpath as volpath

from renderer.scene import transform as tf

from scenes_for_tests import (agree_with_closed_form, diffuse, failures, footprint_rays, quadrants, rgb,
                              sensor, summary)

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
M = 3 * 12
RES = 12
SKY = 1.5
ETA = 1.5


def glass_of_fog(integrator="volpath", spp=64, max_depth=-1, rr_depth=5):
    fog = {"type": "homogeneous", "sigma_t": 2.0, "albedo": 1.0, "phase": {"type": "hg", "g": 0.5}}
    return renderer.load_dict({
        "type": "scene",
        "integrator": {"type": integrator, "max_depth": max_depth, "rr_depth": rr_depth},
        "sensor": sensor([0, 0, 3], [0, 0, 0], [0, 1, 0], 45, RES, spp=spp),
        "ball": {"type": "sphere", "radius": 1.0, "interior": fog,
                 "bsdf": {"type": "dielectric", "int_ior": ETA, "ext_ior": 1.0}},
        "sky": {"type": "constant", "radiance": rgb(SKY)}})


@pytest.mark.item("ch08.null-boundary")
@pytest.mark.parametrize("integrator", ["volpath", "volpathmis"])
def test_glass_sphere_full_of_fog_is_a_furnace(integrator):
    result = renderer.render(glass_of_fog(integrator), seed=51)
    assert result.stats["non_finite_samples"] == 0
    tests = agree_with_closed_form(result, np.full((RES, RES, 3), SKY), quadrants(RES, RES), ALPHA, M)
    assert not failures(tests), failures(tests)
    print(f"glass sphere of fog under the sky, {integrator}: {summary(tests)}")


def fresnel(cos_i, eta=ETA):
    """Unpolarised Fresnel reflectance of a face entered at cos_i from the outside, and cos θ_t."""
    cos_t = np.sqrt(1 - (1 - cos_i ** 2) / eta ** 2)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return 0.5 * (rs ** 2 + rp ** 2), cos_t


@pytest.mark.item("ch08.free-flight")
def test_backlight_through_a_glass_slab_of_absorbing_fog():
    sigma, thickness, L = 1.0, 0.5, 2.0
    fog = {"type": "homogeneous", "sigma_t": sigma, "albedo": 0.0}
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath"},
        "sensor": sensor([0, 0, 4], [0, 0, 0], [0, 1, 0], 20, RES, spp=256),
        "slab": {"type": "cube", "to_world": tf.scale([20, 20, thickness / 2]), "interior": fog,
                 "bsdf": {"type": "dielectric", "int_ior": ETA, "ext_ior": 1.0}},
        "backlight": {"type": "rectangle", "to_world": tf.translate([0, 0, -3]) @ tf.scale([30, 30, 1]),
                      "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(L)}}})
    cam = scene.camera
    o, d, w = footprint_rays(scene, 6)
    R, cos_t = fresnel(np.abs(d[2]))
    a = np.exp(-sigma * thickness / cos_t)
    through = L * (1 - R) ** 2 * a / (1 - (R * a) ** 2)
    expected = np.repeat((through.reshape(cam.height, cam.width, -1) * w).sum(-1)[..., None], 3, 2)
    result = renderer.render(scene, seed=53)
    tests = agree_with_closed_form(result, expected, quadrants(RES, RES), ALPHA, M)
    assert not failures(tests), failures(tests)
    print(f"backlight through a glass slab of absorbing fog: {summary(tests)}")


def test_volpath_roulette_sees_eta_squared_inside_the_glass(monkeypatch):
    seen = []
    real = volpath.russian_roulette

    def spy(*args, eta_squared=None, **kw):
        seen.append(None if eta_squared is None else eta_squared.copy())
        return real(*args, eta_squared=eta_squared, **kw)

    monkeypatch.setattr(volpath, "russian_roulette", spy)
    renderer.render(glass_of_fog(spp=4, max_depth=12, rr_depth=1), seed=52)
    assert seen and all(e is not None for e in seen), "volpath does not pass eta_squared"
    values = np.concatenate(seen)
    inside = np.isclose(values, ETA ** 2, rtol=1e-6)
    outside = np.isclose(values, 1.0, rtol=1e-6)
    assert (inside | outside).all(), f"η² products {np.unique(values)} (expected 1 and {ETA ** 2})"
    assert inside.any() and outside.any(), f"η² products {np.unique(values)}"

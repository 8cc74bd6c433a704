"""Chapter 8: the `thindielectric` boundary — a thin glass sheet whose transmission is a null lobe.

A sheet reflects R' = 2R/(1 + R) (R the Fresnel reflectance of one face, written out here in
float64) and lets 1 − R' through without deflecting it. Checked with volpath against closed forms:
- a backlight seen through a pane: L (1 − R'(cos θ)) per camera ray (the transmission sampled
  with probability 1 − R' and weight 1);
- a diffuse plane lit by a point light through a horizontal pane, the camera looking through the
  pane too, max_depth 2: (1 − R'(θ_cam)) (ρ/π) I cos θ / r² (1 − R'(θ_light)) — the shadow ray
  passes the pane with the weight 1 − R' (its null transmission), the camera ray by sampling.
z-tests of the quadrant averages per channel, α = 0.01 Šidák over the file's M tests.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.scene import transform as tf

from scenes_for_tests import agree_with_closed_form, diffuse, failures, footprint_rays, quadrants, rgb, sensor, summary

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
M = 2 * 12
RES = 12
ETA = 1.5046 / 1.000277       # Mitsuba's defaults: bk7 in air


def sheet_reflectance(cos_i, eta=ETA):
    """R' = 2R/(1 + R) with R the unpolarised Fresnel reflectance of a dielectric face."""
    cos_i = np.abs(cos_i)
    sin_t2 = (1 - cos_i ** 2) / eta ** 2
    cos_t = np.sqrt(np.maximum(1 - sin_t2, 0))
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    R = 0.5 * (rs ** 2 + rp ** 2)
    return 2 * R / (1 + R)


def footprint_image(scene, radiance, order=6):
    cam = scene.camera
    o, d, w = footprint_rays(scene, order)
    L = radiance(o, d)
    return np.repeat((L.reshape(cam.height, cam.width, -1) * w).sum(-1)[..., None], 3, 2)


def check(result, expected, label):
    tests = agree_with_closed_form(result, expected, quadrants(RES, RES), ALPHA, M)
    assert not failures(tests), f"{label}:\n{failures(tests)}"
    print(f"{label}: {summary(tests)}")


@pytest.mark.item("ch08.null-boundary")
def test_backlight_through_a_thin_pane():
    L = 2.0
    pane_to_world = tf.rotate([0, 1, 0], 40) @ tf.scale([3, 3, 1])
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath"},
        "sensor": sensor([0, 0, 4], [0, 0, 0], [0, 1, 0], 25, RES, spp=256),
        "pane": {"type": "rectangle", "to_world": pane_to_world, "bsdf": {"type": "thindielectric"}},
        "backlight": {"type": "rectangle", "to_world": tf.translate([0, 0, -3]) @ tf.scale([30, 30, 1]),
                      "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(L)}}})
    normal = pane_to_world[:3, 2] / np.linalg.norm(pane_to_world[:3, 2])
    expected = footprint_image(scene, lambda o, d: L * (1 - sheet_reflectance(normal @ d)))
    check(renderer.render(scene, seed=31), expected, "backlight through a thin pane")


@pytest.mark.item("ch08.nee-medium")
def test_point_light_through_a_thin_pane():
    rho, intensity, light, pane_height = 0.8, 3.0, np.array([0.2, 0.3, 1.0]), 0.5
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath", "max_depth": 2},
        "sensor": sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, RES, spp=256),
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]), "bsdf": diffuse(rho)},
        "pane": {"type": "rectangle", "to_world": tf.translate([0, 0, pane_height]) @ tf.scale([20.0, 20.0, 1.0]),
                 "bsdf": {"type": "thindielectric"}},
        "light": {"type": "point", "position": light.tolist(), "intensity": rgb(intensity)}})

    def radiance(o, d):
        x = o + (-o[2] / d[2]) * d
        to_light = light[:, None] - x
        r = np.linalg.norm(to_light, axis=0)
        cos = to_light[2] / r
        return ((1 - sheet_reflectance(d[2])) * rho / np.pi * intensity * cos / r ** 2
                * (1 - sheet_reflectance(cos)))

    check(renderer.render(scene, seed=32), footprint_image(scene, radiance), "point light through a thin pane")

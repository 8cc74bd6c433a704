"""Chapter 8: a `mask` (a surface that is only partly there) crossed by volpath's paths and
shadow rays.

A mask of opacity a is its nested BSDF with weight a and a null lobe of weight 1 − a. In volpath
the null lobe is a boundary crossing: a camera path takes it with probability 1 − a (weight 1,
no vertex), and a shadow ray passes the mask with the weight 1 − a (its null transmission), as
Mitsuba's volpath does (its `path` lets a mask block shadow rays, and so does ours).

Closed form: a diffuse plane (ρ) lit by a point light (I) through a horizontal mask sheet with a
black nested BSDF, the camera looking through the sheet too, max_depth 2:
(1 − a) (ρ/π) I cos θ / r² (1 − a). The opacity is given as a number and as a (uniform)
checkerboard texture, so that the shadow ray's crossing reads it through its uv. z-tests of the
quadrant averages per channel, α = 0.01 Šidák over the file's M tests.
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
OPACITY = 0.3


@pytest.mark.item("ch08.nee-medium")
@pytest.mark.item("ch08.null-boundary")
@pytest.mark.parametrize("opacity", [OPACITY, {"type": "checkerboard", "color0": OPACITY,
                                               "color1": OPACITY}], ids=["number", "texture"])
def test_point_light_through_a_mask(opacity):
    rho, intensity, light = 0.8, 3.0, np.array([0.2, 0.3, 1.0])
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "volpath", "max_depth": 2},
        "sensor": sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, RES, spp=256),
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]), "bsdf": diffuse(rho)},
        "sheet": {"type": "rectangle", "to_world": tf.translate([0, 0, 0.5]) @ tf.scale([20.0, 20.0, 1.0]),
                  "bsdf": {"type": "mask", "opacity": opacity, "bsdf": diffuse(0.0)}},
        "light": {"type": "point", "position": light.tolist(), "intensity": rgb(intensity)}})

    def radiance(o, d):
        x = o + (-o[2] / d[2]) * d
        to_light = light[:, None] - x
        r = np.linalg.norm(to_light, axis=0)
        cos = to_light[2] / r
        return (1 - OPACITY) * rho / np.pi * intensity * cos / r ** 2 * (1 - OPACITY)

    cam = scene.camera
    o, d, w = footprint_rays(scene, 6)
    expected = np.repeat((radiance(o, d).reshape(cam.height, cam.width, -1) * w).sum(-1)[..., None], 3, 2)
    result = renderer.render(scene, seed=41)
    tests = agree_with_closed_form(result, expected, quadrants(RES, RES), ALPHA, M)
    assert not failures(tests), failures(tests)
    print(f"point light through a mask (opacity {OPACITY}): {summary(tests)}")

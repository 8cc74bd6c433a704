"""Chapter 4: L_e, the light a surface emits by itself.

Mitsuba's `area` emitter is Lambertian and one-sided: the radiance L_e leaves the front side
(the side of the shading normal) in every direction, and nothing leaves the back. The render
tests are exact (one constant emitter filling the view: zero variance); float32 values are
compared to a relative FLOAT32 = 4·2⁻²⁴.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.emitters import AreaEmitter

from scenes_for_tests import facing_emitter

pytestmark = pytest.mark.chapter(4)

FLOAT32 = 4 * 2.0 ** -24


@pytest.mark.item("ch04.emission")
def test_area_emitter_is_one_sided():
    radiance = np.array([1.0, 2.5, 4.0], np.float32)
    cos_o = np.array([1.0, 0.3, 1e-6, 0.0, -1e-6, -0.7, -1.0], np.float32)
    Le = AreaEmitter(radiance).emitted(cos_o)
    front = cos_o > 0
    assert np.array_equal(Le[:, front], np.repeat(radiance[:, None], front.sum(), 1)), \
        "the front side emits L_e in every direction (Lambertian: no cosine falloff in radiance)"
    assert np.all(Le[:, ~front] == 0), "nothing leaves the back (or along the surface)"


@pytest.mark.item("ch04.emission")
@pytest.mark.parametrize("integrator, params",
                         [("emission", {}), ("path_bsdf", {"max_depth": 1})],
                         ids=["emission", "path-depth1"])
def test_camera_sees_L_e_on_the_front_and_nothing_behind(integrator, params):
    radiance = 2.0
    front = renderer.render(facing_emitter(radiance, front=True), spp=4, seed=1,
                            integrator=integrator, **params)
    err = np.abs(front.image - radiance).max() / radiance
    assert err <= FLOAT32, f"front side: pixels {front.image.min()}–{front.image.max()} vs L_e = {radiance}"
    back = renderer.render(facing_emitter(radiance, front=False), spp=4, seed=2,
                           integrator=integrator, **params)
    assert np.all(back.image == 0), f"back side: pixels up to {back.image.max()} vs 0"

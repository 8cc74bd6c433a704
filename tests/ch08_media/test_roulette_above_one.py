"""Chapters 6 and 8: Russian roulette stays unbiased where the throughput climbs above one.

Refraction no longer lifts β·η² above 1 (the roulette looks at β·η²), so an end-to-end case
needs a sampling weight above one. A chromatic medium gives one: volpathmis draws a free-flight
distance from one channel and divides each channel's integrand by the mixture density of the
three channels' strategies, so the weight of a channel whose transmittance is larger than the
mixture's exceeds 1 (up to 3 per event). Then max β > 1, roulette's q must be clamped at 0.95,
and a rule that lets q = max β > 1 keeps the path (u < q always) yet divides it by q > 1.

The scene: the furnace box (a closed cube, every face diffuse with albedo a, emitting L_e
inward) around a null-bounded sphere of a non-absorbing chromatic medium (σ_t = 0.2, 1, 3,
albedo 1, isotropic). Radiance in the furnace is uniform, L = L_e/(1 − a); a medium that only
scatters leaves a uniform isotropic field unchanged (in-scattering equals out-scattering), so
every pixel reads L_e/(1 − a) in every channel. Roulette from the first vertex; max_depth 256
only guards against a roulette that never ends a path (the light beyond it is negligible: a
path of 256 vertices has met the walls, which keep 0.6 of it, dozens of times).
z-tests of the image mean per channel, α = 0.01 Šidák over the 4 renders × 3 channels; seeds fixed
in advance; Mitsuba's rule at three seeds and the lesson's (clamped to [0.05, 0.95]) at one.
`volpath` (one hero channel, weights T_k/T_c and σ_k/σ_c unbounded) is left out:
its heavy-tailed weights make a variance estimated from 64 samples per pixel unreliable.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import z_test_estimate

from scenes_for_tests import diffuse, furnace_radiance, pixel_average, rgb, sensor

pytestmark = [pytest.mark.chapter(8)]

#: (roulette rule, seed): Mitsuba's rule at three seeds, the lesson's at one
CASES = [("mitsuba", 800), ("mitsuba", 801), ("mitsuba", 802), ("seed", 803)]
ALPHA = 0.01
M = 3 * len(CASES)
ALBEDO, LE = 0.6, 1.0
SIGMA_T = np.array([0.2, 1.0, 3.0])


def chromatic_fog_furnace(rr, res=12, spp=64):
    top = float(SIGMA_T.max())
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, -0.85], [0, 0, 1], [0, 1, 0], 70, res, spp=spp),
        "integrator": {"type": "volpathmis", "max_depth": 256, "rr_depth": 1, "rr": rr},
        "box": {"type": "cube", "flip_normals": True, "bsdf": diffuse(ALBEDO),
                "emitter": {"type": "area", "radiance": rgb(LE)}},
        "fog": {"type": "sphere", "center": [0, 0, 0.25], "radius": 0.6,
                "bsdf": {"type": "null"},
                "interior": {"type": "homogeneous", "sigma_t": rgb(SIGMA_T / top),
                             "scale": top, "albedo": rgb(1.0)}},
    }, source="<chromatic fog furnace>")


@pytest.mark.parametrize("rr, seed", CASES)
def test_roulette_is_unbiased_when_a_chromatic_medium_lifts_the_throughput_above_one(rr, seed):
    result = renderer.render(chromatic_fog_furnace(rr), seed=seed)
    mean, var = pixel_average(result)
    expected = furnace_radiance(ALBEDO, LE, -1)
    for k in range(3):
        r = z_test_estimate((mean[k], var[k]), expected, alpha=ALPHA, m=M)
        assert r.passed, f"rr {rr}, channel {k} (σ_t = {SIGMA_T[k]:g}): furnace {r.message}"

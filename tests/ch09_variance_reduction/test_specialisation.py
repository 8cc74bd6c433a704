"""Skipping what a scene does not need changes nothing: the specialised bounce (`BouncePlan`
chosen from the scene's features) renders the same image, bit for bit, as the general one that
runs every step, for the tracers that use a plan and scenes that lack, or have, each feature.

Exact comparisons (no statistics): both renders draw the same numbers from the same stream.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.integrators import from_scene
from renderer.integrators.plan import BouncePlan, compact
from tests import scenes_for_tests as sc

pytestmark = pytest.mark.chapter(9)


def _two_lights_and_sky():
    """Two area lights, a point light and a sky over a diffuse floor, a mirror in between."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sc.sensor([0, -4, 2], [0, 0, 0], [0, 0, 1], 45, 12, spp=4),
        "floor": {"type": "rectangle", "to_world": renderer.scale([3, 3, 1]), "bsdf": sc.diffuse(0.6)},
        "mirror": {"type": "rectangle", "to_world": sc.facing([1, 0, 0.6], [-1, -0.2, 0.3], 0.5),
                   "bsdf": {"type": "conductor"}},
        "a": {"type": "rectangle", "to_world": sc.facing([0, 0, 2], [0, 0, -1], 0.4, up=(0, 1, 0)),
              "bsdf": sc.diffuse(0.0), "emitter": {"type": "area", "radiance": sc.rgb(5.0)}},
        "b": {"type": "rectangle", "to_world": sc.facing([-1.5, 0, 1], [1, 0, -1], 0.3),
              "bsdf": sc.diffuse(0.0), "emitter": {"type": "area", "radiance": sc.rgb([1, 3, 2])}},
        "lamp": {"type": "point", "position": [0.5, -1, 1.5], "intensity": sc.rgb(2.0)},
        "sky": {"type": "constant", "radiance": sc.rgb(0.3)},
    }, source="<two lights and a sky>")


SCENES = {
    # closed scenes before the roulette: nothing to compact; one light: no choice
    "cornell box": lambda: sc.cornell_box(res=10, spp=4),
    # many emitters (every face), closed, no environment
    "furnace box": lambda: sc.furnace_box(res=8, spp=4),
    # an environment and no area light: no emitter hits
    "cube under sky": lambda: sc.cube_under_sky(res=10, spp=4),
    # open scene without an environment: misses are compacted but not shaded; a delta BSDF
    "mirror to emitter": lambda: sc.mirror_to_emitter(res=8, spp=4),
    # every feature at once
    "two lights and sky": _two_lights_and_sky,
}

EXPECTED_SKIPS = {
    "cornell box": {"miss_shading", "light_choice", "always_compact"},
    "furnace box": {"miss_shading", "light_choice", "always_compact"},
    "cube under sky": {"emitter_hits", "light_choice", "always_compact"},
    "mirror to emitter": {"miss_shading", "light_choice", "always_compact"},
    "two lights and sky": {"always_compact"},
}


@pytest.mark.parametrize("name", SCENES)
def test_the_plan_skips_exactly_the_absent_features(name):
    scene = SCENES[name]().build()
    assert set(BouncePlan.for_scene(scene).skipped()) == EXPECTED_SKIPS[name]
    assert BouncePlan.general().skipped() == []


@pytest.mark.parametrize("integrator", ["path", "path_nee", "path_bsdf"])
@pytest.mark.parametrize("name", SCENES)
def test_the_specialised_bounce_renders_the_general_image_bit_for_bit(name, integrator):
    scene = SCENES[name]()
    _assert_same_image(scene, [(None, from_scene(scene.integrator, integrator, max_depth=12)),
                               (BouncePlan.general(),
                                from_scene(scene.integrator, integrator, max_depth=12))])


def _assert_same_image(scene, runs):
    """Render `scene` once per (plan, tracer) of `runs` (a plan of None: the scene's own) and
    check that the images and their variances are equal bit for bit, and not all black."""
    images = []
    for plan, tracer in runs:
        tracer.plan = plan
        result = renderer.render(scene, integrator=tracer, seed=3, threads=1)
        images.append((np.asarray(result.image), np.asarray(result.variance)))
    assert np.isfinite(images[0][0]).all() and images[0][0].max() > 0
    np.testing.assert_array_equal(images[0][0], images[1][0])
    np.testing.assert_array_equal(images[0][1], images[1][1])


def test_compact_keeps_arrays_when_no_path_ended_and_gathers_otherwise():
    a, b = np.arange(12.0).reshape(3, 4), np.arange(4)
    same = compact(np.arange(4), 4, a, b)
    assert same[0] is a and same[1] is b
    forced = compact(np.arange(4), 4, a, b, always=True)
    assert forced[0] is not a and np.array_equal(forced[0], a)
    kept = compact(np.array([0, 3]), 4, a, b)
    np.testing.assert_array_equal(kept[0], a[:, [0, 3]])
    np.testing.assert_array_equal(kept[1], [0, 3])


def test_carry_keeps_the_arrays_when_few_paths_ended_and_compacts_when_many_did():
    plan = BouncePlan.for_scene(sc.cornell_box(res=4, spp=1).build())
    n = 20
    d, beta = np.arange(3.0 * n).reshape(3, n), np.arange(n)
    live = np.ones(n, bool)
    assert plan.carry(live, beta, d, direction=1) == (None, (beta, d))
    live[3] = False   # one in twenty ended: it rides along, its ray aimed along +z
    mask, (kept_beta, kept_d) = plan.carry(live, beta, d.copy(), direction=1)
    assert mask is live and kept_beta is beta
    np.testing.assert_array_equal(kept_d[:, 3], [0, 0, 1])
    np.testing.assert_array_equal(np.delete(kept_d, 3, 1), np.delete(d, 3, 1))
    live[:5] = False  # a quarter ended: compacted
    mask, (kept_beta, kept_d) = plan.carry(live, beta, d, direction=1)
    assert mask is None
    np.testing.assert_array_equal(kept_beta, np.arange(5, n))
    np.testing.assert_array_equal(kept_d, d[:, 5:])
    # the general plan compacts whatever ended, even nothing
    mask, (kept_beta,) = BouncePlan.general().carry(np.ones(n, bool), beta, direction=0)
    assert mask is None and kept_beta is not beta and np.array_equal(kept_beta, beta)


@pytest.mark.parametrize("name", SCENES)
def test_carrying_every_ended_path_renders_the_compacted_image_bit_for_bit(name, monkeypatch):
    """The NEE tracer with every path that ends carried to the next bounce (never compacted
    after the roulette, which starts at the first bounce so that many end with β > 0) against
    the general plan, which compacts them at once."""
    from renderer.integrators import plan as plan_module

    scene = SCENES[name]()
    # CARRY_FRACTION 1: the scene's plan never compacts after the roulette; the general plan
    # compacts at once whatever the fraction
    monkeypatch.setattr(plan_module, "CARRY_FRACTION", 1.0)
    _assert_same_image(scene, [
        (plan, from_scene(scene.integrator, "path", max_depth=12, rr_depth=1))
        for plan in (None, BouncePlan.general())])


def test_the_plan_bench_reports_the_same_image_and_what_it_skipped():
    from renderer.bench_plans import plan_table

    rows = plan_table(sc.cornell_box(res=6, spp=1), ["path", "path_bsdf"], spp=1, repeats=1, log=None)
    assert [r["integrator"] for r in rows] == ["path", "path_bsdf"]
    assert all(r["same"] for r in rows)
    assert all(r["general_s"] > 0 and r["plan_s"] > 0 and 0 <= r["embree_plan"] <= 1 for r in rows)
    assert rows[0]["skipped"] == "miss_shading, light_choice, always_compact"

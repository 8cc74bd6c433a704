"""Chapter 6: Russian roulette ends paths at random without changing the expected value.

At each bounce from `rr_depth` on, a path survives with probability q and its throughput is
divided by q: E[β'] = q·(β/q) + (1 − q)·0 = β. Two survival rules: "mitsuba", q = min(max β,
0.95), and the lesson's "seed", q = clamp(max β, 0.05, 0.95).

The checks are z-tests at α = 0.01, Šidák-corrected over the M statistical tests of this file:
the survival rate and the expectation of β' of the function itself, also for β > 1 (q clamped
at 0.95); the white furnace without a depth limit, whose closed form is L_e/(1 − a) (a the
albedo), also with a glass sphere inside, which lifts the throughput above one, for every tracer
that uses roulette, at several seeds; and roulette against no roulette at the same max_depth,
which must agree while the paths get shorter. Path lengths are
measured as rays traced per camera sample (`stats['rays'] / stats['samples']`).
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.integrators.russian_roulette import russian_roulette, survival_probability
from renderer.verify import z_test_estimate, z_test_mean

from scenes_for_tests import (agree_with_each_other, cornell_box, diffuse, failures, furnace_box,
                              furnace_radiance, pixel_average, quadrants, rgb, sensor, summary)

pytestmark = pytest.mark.chapter(6)

MODES = ("mitsuba", "seed")
# mode, max β, q: q follows β below 0.95, is clamped there above it (β > 1 after glass, where
# refraction scales radiance by η²), and "seed" keeps it at least 0.05
UNIT_CASES = [("mitsuba", 0.3, 0.3), ("seed", 0.3, 0.3), ("seed", 0.01, 0.05),
              ("mitsuba", 0.97, 0.95), ("mitsuba", 2.25, 0.95), ("seed", 2.25, 0.95)]
FURNACE_CASES = [(mode, integrator) for mode in MODES for integrator in ("path_recursive", "path_bsdf")]
FURNACES = [(0.7, 2), (0.2, 3)]                                                  # albedo, rr_depth
GLASS_CASES = [("path_bsdf", "mitsuba"), ("path_bsdf", "seed"), ("path_nee", "mitsuba"), ("path", "mitsuba")]
GLASS_SEEDS = (0, 1, 2)
# statistical tests: survival rate and expectation (2 per unit case), furnaces (2 × 4), truncated
# furnace (2), Cornell box roulette vs none (4 quadrants × 3 channels), glass furnace (4 × 3)
M = (2 * len(UNIT_CASES) + len(FURNACES) * len(FURNACE_CASES) + len(MODES) + 12
     + len(GLASS_CASES) * len(GLASS_SEEDS))
ALPHA = 0.01
FLOAT32 = 2.0 ** -24
N = 200_000


def throughputs(peak, n):
    """(3, n) float32 throughputs whose largest channel is `peak`."""
    return np.tile(np.array([[peak], [0.5 * peak], [0.2 * peak]], np.float32), (1, n))


@pytest.mark.item("ch06.russian-roulette")
def test_no_roulette_before_rr_depth_or_when_off():
    beta = throughputs(0.3, 1000)
    rng = np.random.default_rng(1)
    for depth, mode in [(2, "mitsuba"), (4, "seed"), (9, "none")]:
        survive, out = russian_roulette(beta, depth, rng, mode, rr_depth=5)
        assert survive.all() and np.array_equal(out, beta), f"depth {depth}, mode {mode}"


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("mode, peak, q", UNIT_CASES)
def test_paths_survive_with_probability_q(mode, peak, q):
    beta = throughputs(peak, N)
    assert np.allclose(survival_probability(beta, mode), q, rtol=FLOAT32 * 4)
    survive, _ = russian_roulette(beta, 5, np.random.default_rng([2, int(peak * 100)]), mode, rr_depth=5)
    r = z_test_mean(survive.astype(float), q, alpha=ALPHA, m=M)
    assert r.passed, f"survival rate with max β = {peak} ({mode}): {r.message}"


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("mode, peak, q", UNIT_CASES)
def test_survivors_are_divided_by_q_so_the_mean_is_unchanged(mode, peak, q):
    beta = throughputs(peak, N)
    survive, out = russian_roulette(beta, 5, np.random.default_rng([3, int(peak * 100)]), mode, rr_depth=5)
    assert np.abs(out[:, survive] - beta[:, survive] / np.float32(q)).max() <= 4 * FLOAT32 * peak / q, \
        "a survivor's throughput must be β/q"
    r = z_test_mean(np.where(survive, out[0], 0).astype(float), peak, alpha=ALPHA, m=M)
    assert r.passed, f"E[β'] with max β = {peak} ({mode}): {r.message}"


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("albedo, rr_depth", FURNACES)
@pytest.mark.parametrize("mode, integrator", FURNACE_CASES)
def test_white_furnace_converges_to_the_infinite_series(mode, integrator, albedo, rr_depth):
    """No depth limit: E[L] = L_e Σ a^j = L_e/(1 − a). With a = 0.2 the throughput falls below
    0.05 by the third vertex, where the two survival rules differ (q = β against q = 0.05)."""
    Le = 1.0
    case = FURNACE_CASES.index((mode, integrator)) + 10 * FURNACES.index((albedo, rr_depth))
    result = renderer.render(furnace_box(albedo, Le, res=16), spp=64, seed=7 + case,
                             integrator=integrator, max_depth=-1, rr=mode, rr_depth=rr_depth)
    mean, var = pixel_average(result)
    r = z_test_estimate((mean[0], var[0]), furnace_radiance(albedo, Le, -1), alpha=ALPHA, m=M)
    print(f"furnace a = {albedo}, {integrator}, rr {mode} from vertex {rr_depth}: {r.message}, "
          f"{result.stats['rays'] / result.stats['samples']:.3f} rays per sample")
    assert r.passed, f"{integrator} with rr = {mode}, a = {albedo}: {r.message}"


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("mode", MODES)
def test_roulette_keeps_the_truncated_furnace_and_shortens_paths(mode):
    """At max_depth 12 the furnace without roulette is exactly L_e (1 − a¹²)/(1 − a) and
    traces 12 rays per sample; with roulette the expectation is the same, the paths shorter."""
    a, Le, depth = 0.7, 1.0, 12
    scene = furnace_box(a, Le, res=16)
    exact = furnace_radiance(a, Le, depth)
    plain = renderer.render(scene, spp=64, seed=11, integrator="path_bsdf", max_depth=depth, rr="none")
    rr = renderer.render(scene, spp=64, seed=12 + MODES.index(mode), integrator="path_bsdf", max_depth=depth,
                         rr=mode, rr_depth=2)
    assert np.abs(plain.image - exact).max() <= 2 * (depth + 1) * FLOAT32 * exact
    mean, var = pixel_average(rr)
    r = z_test_estimate((mean[0], var[0]), exact, alpha=ALPHA, m=M)
    length_plain = plain.stats["rays"] / plain.stats["samples"]
    length_rr = rr.stats["rays"] / rr.stats["samples"]
    print(f"truncated furnace, rr {mode}: {r.message}; rays per sample {length_rr:.3f} with "
          f"roulette vs {length_plain:.3f} without")
    assert r.passed, f"rr = {mode}: {r.message}"
    assert length_plain == depth
    assert length_rr < length_plain, f"{length_rr:.3f} rays per sample with roulette vs {length_plain}"


@pytest.mark.item("ch06.russian-roulette")
def test_roulette_agrees_with_no_roulette_on_a_cornell_box():
    scene = cornell_box(res=16)
    plain = renderer.render(scene, spp=256, seed=21, integrator="path_bsdf", max_depth=10, rr="none")
    rr = renderer.render(scene, spp=256, seed=22, integrator="path_bsdf", max_depth=10, rr="mitsuba", rr_depth=2)
    results = agree_with_each_other(plain, rr, quadrants(16, 16), ALPHA, M)
    length_plain = plain.stats["rays"] / plain.stats["samples"]
    length_rr = rr.stats["rays"] / rr.stats["samples"]
    print(f"Cornell box at max_depth 10: rays per sample {length_rr:.3f} with roulette vs "
          f"{length_plain:.3f} without; worst p = {min(r.p_value for r in results):.3g}")
    print(summary(results))
    assert all(r.passed for r in results), failures(results)
    assert length_rr < length_plain, f"{length_rr:.3f} rays per sample with roulette vs {length_plain:.3f}"


def glass_furnace(albedo=0.6, radiance=1.0, res=12, spp=64):
    """The furnace box (a closed cube [-1, 1]³, every face diffuse with albedo a and emitting
    L_e inward) with a lossless glass sphere in front of the camera. Radiance is uniform in the
    furnace, L = L_e/(1 − a), and a lossless dielectric leaves a uniform field unchanged (inside
    the glass L·η², outside L again), so every pixel is L_e/(1 − a) still. A path through the
    sphere has β·η⁻² inside it and is divided by q there; on the way out refraction multiplies
    β by η² = 2.25, so the next roulette sees β > 1 and must clamp q."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, -0.85], [0, 0, 1], [0, 1, 0], 70, res, spp=spp),
        "box": {"type": "cube", "flip_normals": True, "bsdf": diffuse(albedo),
                "emitter": {"type": "area", "radiance": rgb(radiance)}},
        "glass": {"type": "sphere", "center": [0, 0, 0.25], "radius": 0.6,
                  "bsdf": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}},
    }, source="<glass furnace>")


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("seed", GLASS_SEEDS)
@pytest.mark.parametrize("integrator, mode", GLASS_CASES)
def test_roulette_is_unbiased_when_glass_lifts_the_throughput_above_one(integrator, mode, seed):
    """Roulette from the first vertex: the glass furnace must read L_e/(1 − a) (see
    `glass_furnace`) with every tracer that uses roulette, at several seeds. A q that is not
    clamped at β > 1 keeps the path (u < q always) yet divides it by q > 1. max_depth 64 only
    guarantees that a broken roulette cannot keep a path alive forever: a path of 64 vertices
    has at least 21 diffuse ones (crossing the sphere takes two glass vertices between walls),
    so the light beyond the limit is below a²¹ ≈ 2·10⁻⁵ of L."""
    a, Le = 0.6, 1.0
    case = GLASS_CASES.index((integrator, mode))
    result = renderer.render(glass_furnace(a, Le), seed=500 + 10 * case + seed,
                             integrator=integrator, max_depth=64, rr=mode, rr_depth=1)
    mean, var = pixel_average(result)
    r = z_test_estimate((mean[0], var[0]), furnace_radiance(a, Le, -1), alpha=ALPHA, m=M)
    print(f"glass furnace, {integrator}, rr {mode}, seed {seed}: {r.message}")
    assert r.passed, f"{integrator} with rr = {mode} in the glass furnace: {r.message}"


# -- the roulette looks at β·η² (Mitsuba's rule): refraction's 1/η² is not a loss of energy ---
@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("mode, peak, eta_squared, q", [
    ("mitsuba", 0.3, 2.25, 0.675), ("mitsuba", 0.5, 2.25, 0.95), ("mitsuba", 0.9, 1 / 2.25, 0.4),
    ("seed", 0.01, 2.25, 0.05), ("bounded", 0.44, 2.25, 0.99)])
def test_survival_probability_uses_the_throughput_times_eta_squared(mode, peak, eta_squared, q):
    beta = throughputs(peak, 4)
    got = survival_probability(beta, mode, np.full(4, eta_squared, np.float32))
    np.testing.assert_allclose(got, q, rtol=1e-6)


def recorded_eta_squared(monkeypatch, module, integrator):
    """Render the glass furnace with roulette from the first vertex and record the η² products
    the tracer hands to `russian_roulette` (one array per call)."""
    import importlib

    mod = importlib.import_module(module)
    seen = []
    real = mod.russian_roulette

    def spy(*args, eta_squared=None, **kw):
        seen.append(None if eta_squared is None else eta_squared.copy())
        return real(*args, eta_squared=eta_squared, **kw)

    monkeypatch.setattr(mod, "russian_roulette", spy)
    renderer.render(glass_furnace(res=6, spp=4), seed=3, integrator=integrator, max_depth=12,
                    rr="mitsuba", rr_depth=1)
    return seen


@pytest.mark.item("ch06.russian-roulette")
@pytest.mark.parametrize("integrator, module", [
    ("path_bsdf", "renderer.integrators.path"), ("path", "renderer.integrators.path_nee"),
    ("path_recursive", "renderer.integrators.path_recursive")])
def test_tracers_accumulate_eta_squared_through_the_glass(monkeypatch, integrator, module):
    """A path in the glass furnace is outside (η² = 1) or inside the sphere (η² = 1.5² = 2.25):
    the product over its refractions must be exactly one of these, and both must occur."""
    seen = recorded_eta_squared(monkeypatch, module, integrator)
    assert seen and all(e is not None for e in seen), f"{integrator} does not pass eta_squared"
    values = np.concatenate(seen)
    inside = np.isclose(values, 2.25, rtol=1e-6)
    outside = np.isclose(values, 1.0, rtol=1e-6)
    assert (inside | outside).all(), f"η² products {np.unique(values)} (expected 1 and 2.25)"
    assert inside.any() and outside.any(), f"η² products {np.unique(values)}"

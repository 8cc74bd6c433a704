"""Chapter 9: the light sampler's densities describe the directions it really draws.

NEE divides by the light sampler's density and MIS compares it with the BSDF's for the same
direction, so the density `pdf_area_hit` (area lights) and `pdf_environment` (the sky) give for
a direction must be what the sampler draws there. The other tests check the pieces (points
uniform by area on one light, the sample's pdf equal to `pdf_area_hit`); this one checks the
whole: from a shading point, the directions of all light samples, binned on the sphere, against
the sum of the densities of every light along each direction (χ² on the sphere). Each light's
probability of being chosen, every triangle's share, and the area-to-solid-angle Jacobian enter
that sum; a delta light (point) draws no direction the sphere can bin: its samples are the
"rejected" cell, whose expected mass is the probability the densities leave out.

The lights: a fan of six triangles of very different areas (facing down), a tilted triangle, a
point light and a constant sky; their materials are black and nothing else is in the scene, so
no shadow matters. (A closed emitter would do too — each direction crosses it twice and both
densities count — but its density diverges at the silhouette, where faces are seen edge-on, and
the cell integrals of the χ² test would need far more quadrature there.) The lights' edges cut
through cells of the histogram, so their integrals take many quadrature points per cell (8
pieces of 3 Gauss points along each axis). Uniform and power selection, one shading point each,
with area lights sampled by area and by solid angle (`light_sampling`). Family: α = 0.01, Šidák over the tests.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.interaction import surface_interaction
from renderer.verify import chi2_sphere

from ch09_variance_reduction.test_lights import area, fan_obj, light_scene, triangle_obj
from scenes_for_tests import rgb

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.light-sampling")]

ALPHA = 0.01
CASES = [("uniform", (0.1, 0.3, -0.2), "area"), ("power", (-0.6, -0.5, 0.4), "area"),
         ("uniform", (0.1, 0.3, -0.2), "solid_angle"), ("power", (0.3, -0.2, 0.7), "solid_angle")]
M = len(CASES)
N = 300_000
MAX_CROSSINGS = 3      # a direction crosses at most the fan and the triangle


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lights")
    return light_scene(
        fan=area(fan_obj(folder), 3.0), triangle=area(triangle_obj(folder), 8.0),
        bulb={"type": "point", "position": [0.6, 0.5, 0.8], "intensity": rgb(0.5)},
        sky={"type": "constant", "radiance": rgb(0.25)})


def direction_density(scene, sampler, x, w):
    """The light sampler's density (k,) per steradian of drawing direction w (3, k) from the
    point x (3,): p_environment plus, for every emitter the ray x + t·w crosses, `pdf_area_hit`
    of that crossing (the sampler chooses points on emitters regardless of what lies between)."""
    k = w.shape[1]
    total = sampler.pdf_environment(w).astype(np.float64)
    origin = np.repeat(np.asarray(x, np.float32).reshape(3, 1), k, axis=1)
    d = np.ascontiguousarray(w, np.float32)
    o = origin.copy()
    active = np.arange(k)
    for _ in range(MAX_CROSSINGS):
        hit = scene.accel.intersect(np.ascontiguousarray(o), np.ascontiguousarray(d))
        if not hit.valid.any():
            break
        on = np.flatnonzero(hit.valid)
        si = surface_interaction(scene, hit.prim[on], hit.u[on], hit.v[on], hit.t[on])
        lit = si.emitter >= 0
        rows = active[on[lit]]
        total[rows] += sampler.pdf_area_hit(origin[:, rows], si.p[:, lit], si.n[:, lit], si.emitter[lit],
                                            si.prim[lit])
        # continue just past each crossing
        o = (si.p + d[:, on] * np.float32(1e-4)).astype(np.float32)
        d = d[:, on]
        active = active[on]
    return total


@pytest.mark.parametrize("selection, point, strategy", CASES)
def test_light_directions_follow_the_summed_light_densities(scene, selection, point, strategy):
    scene.build()
    sampler = scene.light_sampler(selection, strategy)
    x = np.asarray(point, np.float64)

    def sample(u):
        k = u.shape[1]
        ls = sampler.sample(np.repeat(x.reshape(3, 1), k, axis=1).astype(np.float32),
                            u.astype(np.float32))
        # delta lights draw no direction of the sphere: mark them rejected (pdf 0); for the
        # others hand the χ² kit the density it checks against (the per-sample pdf, one
        # light's share, is compared with pdf_area_hit in test_lights.py)
        p = np.where(ls.is_delta, 0.0, 1.0)
        keep = ~ls.is_delta
        p[keep] = direction_density(scene, sampler, x, ls.wi[:, keep])
        return ls.wi, p

    seed = [11, CASES.index((selection, point, strategy))]
    r = chi2_sphere(sample, lambda w: direction_density(scene, sampler, x, w), n=N,
                    res=(16, 32), seed=seed, u_dim=3, quad=(8, 3), alpha=ALPHA, m=M)
    print(f"light directions from {point}, {selection} selection, {strategy}: {r.message}")
    assert r.passed, f"{selection} selection from {point}, {strategy}: {r.message}"


#: the emitter types the scene above samples (area, constant: by density; point: delta), the
#: delta ones tested elsewhere (spot: its falloff in test_lights.py), and envmap, whose (u, v)
#: sampler is χ²-tested against its density, with the solid-angle Jacobian, in
#: tests/materials/test_envmap.py (not yet through the light sampler here)
#: directional is a delta in direction: its one direction and irradiance are checked against
#: the closed form ρ/π·E·cos in tests/machinery/test_new_plugin_types.py; projector is a delta
#: in position: its irradiance π·scale·T/d² on a facing plane is checked in closed form (and
#: against Mitsuba) in tests/materials/test_projected_lights.py
COVERED_EMITTERS = {"area", "constant", "point", "spot", "envmap", "directional", "projector"}


def test_every_registered_emitter_is_covered():
    """A new emitter plugin must join the scene above (or, if it is a delta light, the set
    COVERED_EMITTERS with a test of its own), so that its density is tested against the
    directions the light sampler draws for it."""
    from renderer.registry import registered

    missing = sorted(set(registered("emitter")) - COVERED_EMITTERS)
    assert not missing, (f"emitter plugins whose sampling density is not tested: {', '.join(missing)}; "
                         f"add them to the scene of {__file__}")

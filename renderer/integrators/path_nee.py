"""Chapter 9: the path tracer with next-event estimation, and with multiple importance sampling.

At every non-delta vertex a light is sampled directly and a shadow ray checks that it is visible
(next-event estimation). A BSDF-sampled ray that then hits an emitter finds the same light a
second way; the two estimates are combined with MIS weights that sum to one:

- `heuristic = "none"` (path_nee): the light sample takes all the weight; emitters hit by BSDF
  rays count only after delta bounces (mirrors, glass), where NEE cannot help.
- `heuristic = "balance"` or `"power"` (`path`, the default power): w_s = p_s^β / Σ_k p_k^β
  with β = 1 or 2, the densities compared per steradian. This is Mitsuba's `path`, under its
  name and with its defaults (max_depth −1, rr_depth 5, power heuristic).
"""
from __future__ import annotations

import numpy as np

from ..accel import Departure, shadow_rays_from
from ..frame import to_local
from ..interaction import surface_interaction
from ..samplers import as_stream, draw_1d_2d
from ..sampling import balance_heuristic, power_heuristic
from .base import Integrator, accumulate, depth_limit
from .dispatch import emitter_hits, emitter_points, eval_bsdfs, sample_bsdfs, take_rays
from .light_sampler import STRATEGIES
from .russian_roulette import russian_roulette

HEURISTICS = {"balance": balance_heuristic, "power": power_heuristic}


class NEEPathIntegrator(Integrator):
    """Iterative path tracer with next-event estimation (no MIS).

    Same settings as `path_bsdf` plus `light_selection` ("uniform", as Mitsuba, or "power") and
    `light_sampling` for area lights (not a Mitsuba parameter; `light_sampler.STRATEGIES`):
    "auto" (the default: Mitsuba's rules, a sphere by the cone it subtends and every other
    emitter by a point uniform by area), "area" (every emitter by area: the course's lesson) or
    "solid_angle" (`renderer/emitters/solid_angle.py`): a rectangle by its spherical rectangle
    near it, a sphere by its cone, other meshes a triangle by area and then its spherical
    triangle. Solid angle lowers the variance under large or nearby lights and on spheres,
    whose area sampling wastes the far half (measured: 13× under a 1 × 1 light one unit above
    a plane, 17× under a sphere light just above one, 1.0× on the Cornell box, whose small
    light is sampled by area either way); each sample costs more.
    """

    name = "path_nee"
    chapter = 9
    defaults = {"max_depth": -1, "rr_depth": 5, "rr": "mitsuba", "hide_emitters": False,
                "light_sampling": "auto",
                "light_selection": "uniform"}
    heuristic = "none"
    #: every lane is shaded on its own and draws for increasing lanes: the engine may trace
    #: several wavefronts as one batch (engine/stacked.py)
    stacks_wavefronts = True
    #: area-light sampling for integrators built on this one that do not list it (direct)
    light_sampling = "auto"

    def __init__(self, **params):
        super().__init__(**params)
        if self.light_sampling not in STRATEGIES:
            raise ValueError(f"light_sampling '{self.light_sampling}' is not one of {', '.join(STRATEGIES)}")

    def _weight(self, p_this, p_other):
        """MIS weight of a strategy with density p_this against the other's p_other."""
        if self.heuristic == "none":
            return None
        return HEURISTICS[self.heuristic](p_this, p_other)

    def radiance(self, scene, origins, directions, sampler):
        lights = scene.light_sampler(self.light_selection, self.light_sampling)
        plan = self.bounce_plan(scene)
        n = origins.shape[1]
        sampler = as_stream(sampler, n)
        L = np.zeros((3, n), np.float32)
        beta = np.ones((3, n), np.float32)
        eta_squared = np.ones(n, np.float32)  # Π η² over the refractions, for the roulette
        alive = np.arange(n)
        o, d = origins, directions
        prev_p = origins.copy()               # previous vertex, for the MIS density of hits
        prev_pdf = np.zeros(n, np.float32)    # BSDF pdf of the ray that got here (0: camera)
        prev_delta = np.ones(n, bool)         # camera rays and delta bounces: no NEE competed
        max_depth = depth_limit(self.max_depth)
        depth = 0
        # the lanes of o, d whose paths are still live (None: all); the paths that ended at
        # the last bounce ride along to this one's compaction when they are few (`plan.carry`)
        live = None
        while alive.size and depth < max_depth:
            hit = scene.accel.intersect(o, d)
            found = hit.valid if live is None else hit.valid & live
            show = not (self.hide_emitters and depth == 0)
            # --- L_i from the sky for escaping paths, weighted against NEE's environment samples ---
            if plan.miss_shading:
                miss = np.flatnonzero(~hit.valid if live is None else ~hit.valid & live)
                if scene.environment is not None and miss.size and show:
                    w = self._emission_weight(prev_delta[miss], prev_pdf[miss],
                                              lights.pdf_environment(d[:, miss]))
                    accumulate(L, alive[miss], w * take_rays(beta, miss) * scene.environment.eval(take_rays(d, miss)))
            # the hits: what the previous vertex left (prev_p, prev_pdf, prev_delta) stays in
            # the lanes of the rays traced, read through `hits` where an emitter is hit
            hits = np.flatnonzero(found)
            alive, beta, d, eta_squared, prim, u, v, t = plan.compact(
                hits, alive.size, alive, beta, d, eta_squared, hit.prim, hit.u, hit.v, hit.t)
            si = surface_interaction(scene, prim, u, v, t)
            wo = -d
            # --- L_e found by the BSDF sample, weighted against NEE's density for the same point ---
            if plan.emitter_hits and show:
                lit, Le = emitter_hits(scene, si, wo)
                if lit.size:
                    before = hits[lit]
                    p_light = lights.pdf_area_hit(np.take(prev_p, before, axis=1), np.take(si.p, lit, axis=1),
                                                  np.take(si.n, lit, axis=1), si.emitter[lit],
                                                  si.prim[lit], emitter_points(si, lit))
                    w = self._emission_weight(prev_delta[before], prev_pdf[before], p_light)
                    accumulate(L, alive[lit], w * take_rays(beta, lit) * Le)
            depth += 1
            if depth >= max_depth:
                break
            wo_local = to_local(wo, si.s, si.t, si.n)
            # the origins of the rays leaving this vertex, offset off the surface once (on a
            # flat frame, n = ng, the local z says which side a direction leaves by)
            leave = Departure(si.p, si.ng, si.p_offset, wo, wo_local[2] < 0 if si.n is si.ng else None)
            # --- next-event estimation: a light sample and a shadow ray ---
            if not lights.empty:
                self._next_event(scene, lights, si, wo_local, beta, alive, L, sampler, plan, leave)
            # --- sample ω_i from the BSDF: β *= f·cos/pdf ---
            wi, weight, pdf, is_delta = sample_bsdfs(scene, si, wo, draw_1d_2d(sampler, alive, alive.size),
                                                     wo_local=wo_local, eta_squared=eta_squared)
            beta = beta * weight
            survive, beta = russian_roulette(beta, depth, sampler, self.rr, self.rr_depth, lanes=alive,
                                             eta_squared=eta_squared)
            # the next rays, and what MIS needs of this vertex: its point, BSDF pdf and delta flag
            live, (alive, beta, eta_squared, prev_p, prev_pdf, prev_delta, d, o) = plan.carry(
                survive & (beta.max(0) > 0), alive, beta, eta_squared, si.p, pdf, is_delta, wi,
                leave.origins(wi), direction=6)
        return L

    def _emission_weight(self, prev_delta, prev_pdf, p_light):
        """Weight (m,) of emission found by a BSDF ray: 1 after a delta bounce or the camera."""
        if self.heuristic == "none":
            # BEGIN EXERCISE ch09.nee
            # NEE already counted this light at the previous vertex, unless it was a delta bounce
            return np.where(prev_delta, np.float32(1), np.float32(0))
            # END EXERCISE
        # BEGIN EXERCISE ch09.mis-emission
        w = self._weight(prev_pdf, p_light)
        # END EXERCISE
        return np.where(prev_delta, np.float32(1), w)

    def _next_event(self, scene, lights, si, wo_local, beta, alive, L, sampler, plan, leave):
        """Add β·f·cos·L_e/p_light (times its MIS weight) for one light sample per path;
        leave: the `Departure` of the hit points si, where the shadow rays start."""
        # the light (1D: which light and triangle), then the point on it (2D)
        u = draw_1d_2d(sampler, alive, alive.size)
        ls = lights.sample(si.p, u, choose=plan.light_choice)
        wi_local = to_local(ls.wi, si.s, si.t, si.n)
        f, bsdf_pdf = eval_bsdfs(scene, si, wo_local, wi_local)
        # BEGIN EXERCISE ch09.nee
        # f·|cos θ_i|·L_e/p: one sample of the direct-light integral
        contrib = beta * f * np.abs(wi_local[2]) * ls.radiance_over_pdf
        # END EXERCISE
        w = self._weight(ls.pdf, bsdf_pdf)
        if w is not None:
            # a delta light cannot be found by a BSDF sample: its sample keeps all the weight
            w[ls.is_delta] = 1
            contrib *= w
        useful = np.flatnonzero(contrib.max(0) > 0)
        if useful.size == 0:
            return
        # shadow rays from the offset hit points, aimed at the sampled light points
        wi, distance, y, ng_y, y_error = plan.compact(
            useful, contrib.shape[1], ls.wi, ls.distance, ls.point, ls.ng, ls.point_error)
        back = wi_local[2] < 0 if si.n is si.ng else None
        origin, direction, t_max = shadow_rays_from(leave.origins(ls.wi, useful, back), wi, distance,
                                                    y, ng_y, y_error)
        blocked = scene.accel.occluded(origin, direction, t_max)
        visible = useful[~blocked]
        accumulate(L, alive[visible], np.take(contrib, visible, axis=1, mode="clip"))


class MISPathIntegrator(NEEPathIntegrator):
    """The path tracer with NEE and MIS (power heuristic by default): Mitsuba's `path`, under
    the same name (`path_mis` is accepted for it too)."""

    name = "path"
    defaults = {**NEEPathIntegrator.defaults, "heuristic": "power"}

    def __init__(self, **params):
        super().__init__(**params)
        if self.heuristic not in HEURISTICS:
            raise ValueError(f"heuristic '{self.heuristic}' is not one of {', '.join(HEURISTICS)}")

"""Chapter 7: the iterative path tracer (throughput form) with Russian roulette (chapter 6).

Only BSDF sampling: a path finds light by hitting an emitter, hence its name `path_bsdf`. NEE
and MIS come in chapter 9, in `path` (Mitsuba's path tracer).
"""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction
from ..samplers import as_stream, draw_1d_2d
from .base import Integrator, continue_rays, depth_limit
from .dispatch import emitter_hits, sample_bsdfs
from .russian_roulette import russian_roulette


class PathIntegrator(Integrator):
    """Iterative unidirectional path tracer, L = Σ_k β_k·L_e(x_k).

    β (beta) is the path throughput, the product of f·cos/pdf over the bounces so far.
    Russian roulette (chapter 6) starts at depth `rr_depth`; `rr` picks the survival rule:
    "mitsuba" (q = min(max β, 0.95), the default, to match Mitsuba), "seed" (the lesson's
    clamp(max β, 0.05, 0.95)) or "none" (stop only at max_depth).
    """

    name = "path_bsdf"
    chapter = 7
    #: every lane is shaded on its own and draws for increasing lanes: the engine may trace
    #: several wavefronts as one batch (engine/stacked.py)
    stacks_wavefronts = True
    defaults = {"max_depth": -1, "rr_depth": 5, "rr": "mitsuba", "hide_emitters": False}

    def radiance(self, scene, origins, directions, sampler):
        plan = self.bounce_plan(scene)
        n = origins.shape[1]
        sampler = as_stream(sampler, n)
        L = np.zeros((3, n), np.float32)
        beta = np.ones((3, n), np.float32)
        eta_squared = np.ones(n, np.float32)   # Π η² over the refractions, for the roulette
        alive = np.arange(n)          # which camera sample each live path belongs to
        o, d = origins, directions
        max_depth = depth_limit(self.max_depth)
        depth = 0
        while alive.size and depth < max_depth:
            hit = scene.accel.intersect(o, d)
            # --- L_i from the sky: paths that escape ---
            miss = ~hit.valid
            # BEGIN EXERCISE ch07.environment
            if scene.environment is not None and miss.any() and not (self.hide_emitters and depth == 0):
                L[:, alive[miss]] += beta[:, miss] * scene.environment.eval(d[:, miss])
            # END EXERCISE
            keep = np.flatnonzero(hit.valid)
            alive, beta, d, eta_squared, prim, u, v, t = plan.compact(
                keep, alive.size, alive, beta, d, eta_squared, hit.prim, hit.u, hit.v, hit.t)
            si = surface_interaction(scene, prim, u, v, t)
            wo = -d
            # BEGIN EXERCISE ch07.iterative-path
            # --- L_e: emission at the hit point, weighted by the throughput ---
            if scene.area_emitters and not (self.hide_emitters and depth == 0):
                lit, Le = emitter_hits(scene, si, wo)
                L[:, alive[lit]] += beta[:, lit] * Le
            # this hit was path vertex number `depth`: stop after max_depth of them
            depth += 1
            if depth >= max_depth:
                break
            # END EXERCISE
            # --- sample ω_i from the BSDF: β *= f·cos/pdf ---
            # BEGIN EXERCISE ch07.iterative-path
            wi, weight, pdf, _ = sample_bsdfs(scene, si, wo, draw_1d_2d(sampler, alive, alive.size),
                                              eta_squared=eta_squared)
            beta = beta * weight
            # END EXERCISE
            # --- Russian roulette: survive with q (from β·η²), divide by q to stay unbiased ---
            survive, beta = russian_roulette(beta, depth, sampler, self.rr, self.rr_depth, lanes=alive,
                                             eta_squared=eta_squared)
            keep = np.flatnonzero(survive & (beta.max(0) > 0))
            alive, beta, eta_squared, d, o = plan.compact(
                keep, alive.size, alive, beta, eta_squared, wi, continue_rays(scene, si, wi))
        return L

"""Chapters 5–7: the path tracer as the seed writes it — a recursive function.

trace(x, ω) = L_e + f·cos/p · trace(x', ω_i): each level of the recursion is one bounce, and
every level is vectorised over the rays still alive at that depth.
"""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction
from ..samplers import as_stream, draw_1d_2d
from .base import HEMISPHERE_STRATEGIES, Integrator, continue_rays, depth_limit, sample_hemisphere
from .dispatch import emitted_radiance, sample_bsdfs
from .russian_roulette import russian_roulette


class RecursivePathIntegrator(Integrator):
    """Recursive path tracer with Mitsuba's `max_depth` (path vertices), and optional Russian
    roulette (`rr`: "none", "seed" or "mitsuba", from `rr_depth`).

    `sampling` chooses ω_i: "bsdf" (the BSDF's own sampler, handles mirrors), "cosine" or
    "uniform" (hemisphere sampling, chapter 5; delta lobes then stay black).
    Leaves out next-event estimation: light is found only by hitting it.
    """

    name = "path_recursive"
    chapter = 5
    defaults = {"max_depth": 8, "rr_depth": 5, "rr": "none", "sampling": "bsdf",
                "hide_emitters": False}

    def radiance(self, scene, origins, directions, sampler):
        if self.sampling not in ("bsdf",) + HEMISPHERE_STRATEGIES:
            raise ValueError(f"sampling '{self.sampling}' is not one of bsdf, "
                             f"{', '.join(HEMISPHERE_STRATEGIES)}")
        n = origins.shape[1]
        return self.trace(scene, origins, directions, 1, np.ones((3, n), np.float32),
                          as_stream(sampler, n), np.arange(n), np.ones(n, np.float32))

    def trace(self, scene, o, d, depth, beta, sampler, lanes, eta_squared):
        """L arriving along rays (o, d) whose hit will be path vertex number `depth`: (3, n).

        beta: (3, n) throughput of the path so far, used only to choose Russian roulette's q.
        sampler: the sample stream; lanes: (n,) the camera sample each ray belongs to.
        eta_squared: (n,) Π η² over the path's refractions so far (roulette looks at β·η²).
        """
        n = o.shape[1]
        L = np.zeros((3, n), np.float32)
        if n == 0:
            return L
        hit = scene.accel.intersect(o, d)
        show = not (self.hide_emitters and depth == 1)
        # miss: L_i from the sky
        if scene.environment is not None and show and (~hit.valid).any():
            L[:, ~hit.valid] = scene.environment.eval(d[:, ~hit.valid])
        idx = np.flatnonzero(hit.valid)
        if idx.size == 0:
            return L
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        wo = -d[:, idx]
        # BEGIN EXERCISE ch05.recursive-path
        # L_e: emission at this vertex
        if show:
            L[:, idx] = emitted_radiance(scene, si, wo)
        # this hit is path vertex number `depth`: a path of max_depth vertices ends here
        if depth >= depth_limit(self.max_depth):
            return L
        # END EXERCISE
        u = draw_1d_2d(sampler, lanes[idx], idx.size)
        eta_squared = eta_squared[idx]
        if self.sampling == "bsdf":
            wi, weight, _, _ = sample_bsdfs(scene, si, wo, u, eta_squared=eta_squared)
        else:
            wi, weight, _ = sample_hemisphere(scene, si, wo, u[1:], self.sampling)
        # Russian roulette: q from the whole throughput, this level divides its own weight by q
        survive, weight = russian_roulette(weight, depth, sampler, self.rr, self.rr_depth,
                                           throughput=beta[:, idx] * weight, lanes=lanes[idx],
                                           eta_squared=eta_squared)
        go = np.flatnonzero(survive & (weight.max(0) > 0))
        # BEGIN EXERCISE ch05.recursive-path
        # L_i(x, ω_i) = L_o(x', −ω_i): the same question one bounce further
        Li = self.trace(scene, continue_rays(scene, si, wi)[:, go], wi[:, go], depth + 1,
                        beta[:, idx[go]] * weight[:, go], sampler, lanes[idx[go]], eta_squared[go])
        L[:, idx[go]] += weight[:, go] * Li
        # END EXERCISE
        return L

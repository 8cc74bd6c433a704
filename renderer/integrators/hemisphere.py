"""Chapter 5: one bounce of the rendering equation by sampling the hemisphere.

L_o(x, ω_o) ≈ L_e(x, ω_o) + f(ω_o, ω_i)·L_e(x', −ω_i)·cos θ_i / p(ω_i), with ω_i drawn uniformly
or cosine-weighted and x' the first surface along ω_i: direct lighting found by chance.
"""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction
from ..samplers import draw_2d
from .base import Integrator, continue_rays, sample_hemisphere
from .dispatch import emitted_radiance


class HemisphereIntegrator(Integrator):
    """Emission plus one hemisphere-sampled bounce; the same expectation as Mitsuba's
    `path` (and our `path_bsdf`) with max_depth = 2 for non-delta materials.

    Leaves out: light that bounces more than once, and mirrors (delta lobes cannot be found by
    hemisphere sampling, see `sample_hemisphere`). `sampling` is "uniform" or "cosine".
    """

    name = "hemisphere"
    chapter = 5
    defaults = {"sampling": "cosine", "hide_emitters": False}

    def radiance(self, scene, origins, directions, sampler):
        n = origins.shape[1]
        L = np.zeros((3, n), np.float32)
        hit = scene.accel.intersect(origins, directions)
        miss = ~hit.valid
        if scene.environment is not None and miss.any() and not self.hide_emitters:
            L[:, miss] = scene.environment.eval(directions[:, miss])
        idx = np.flatnonzero(hit.valid)
        if idx.size == 0:
            return L
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        wo = -directions[:, idx]
        # L_e: the surface's own emission
        if not self.hide_emitters:
            L[:, idx] = emitted_radiance(scene, si, wo)
        # one sample of the integral: f·cos/p times the emitted radiance found along ω_i
        wi, weight, _ = sample_hemisphere(scene, si, wo, draw_2d(sampler, idx, idx.size),
                                          self.sampling)
        L[:, idx] += weight * _emitted_along(scene, continue_rays(scene, si, wi), wi)
        return L


def _emitted_along(scene, origins, directions):
    """L_i = L_e of the first surface along each ray, or the environment where it escapes."""
    Li = np.zeros_like(directions)
    hit = scene.accel.intersect(origins, directions)
    if scene.environment is not None and (~hit.valid).any():
        Li[:, ~hit.valid] = scene.environment.eval(directions[:, ~hit.valid])
    idx = np.flatnonzero(hit.valid)
    if idx.size and scene.area_emitters:
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        Li[:, idx] = emitted_radiance(scene, si, -directions[:, idx])
    return Li

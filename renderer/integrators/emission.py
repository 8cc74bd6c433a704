"""Chapter 1: the first hit only. Shows emitted light seen directly (Mitsuba's max_depth = 1)."""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction
from .base import Integrator
from .dispatch import emitted_radiance


class EmissionIntegrator(Integrator):
    """L = L_e at the first hit, or the environment's radiance for rays that escape.

    Leaves out every bounce: no reflected light at all. `hide_emitters` makes it black.
    """

    name = "emission"
    chapter = 1
    defaults = {"hide_emitters": False}

    def radiance(self, scene, origins, directions, sampler):
        n = origins.shape[1]
        L = np.zeros((3, n), np.float32)
        if self.hide_emitters:
            return L
        hit = scene.accel.intersect(origins, directions)
        miss = ~hit.valid
        # BEGIN EXERCISE ch01.emission-only
        # L_i from the sky for rays that hit nothing
        if scene.environment is not None and miss.any():
            L[:, miss] = scene.environment.eval(directions[:, miss])
        # END EXERCISE
        # only hits on emitting triangles can contribute: shade just those
        on_emitter = hit.valid & (np.take(scene.tri_emitter, hit.prim) >= 0)
        idx = np.flatnonzero(on_emitter)
        if idx.size:
            si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
            # BEGIN EXERCISE ch01.emission-only
            # L_e: what the surface emits back along the camera ray, toward ω_o = −d
            L[:, idx] = emitted_radiance(scene, si, -np.take(directions, idx, axis=1))
            # END EXERCISE
        return L

"""Chapter 1: arbitrary output variables of the first hit (albedo, shading normal, depth)."""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction
from .base import Integrator
from .dispatch import each_group


class AOVIntegrator(Integrator):
    """Writes what the camera ray hits rather than light: albedo (rgb), shading normal (xyz,
    world space) and depth (distance along the ray). Misses are 0 everywhere.
    """

    name = "aov"
    chapter = 1
    channels = ("albedo.R", "albedo.G", "albedo.B", "nn.X", "nn.Y", "nn.Z", "depth.Y")
    defaults = {}

    def radiance(self, scene, origins, directions, sampler):
        n = origins.shape[1]
        out = np.zeros((7, n), np.float32)
        hit = scene.accel.intersect(origins, directions)
        idx = np.flatnonzero(hit.valid)
        if idx.size == 0:
            return out
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        albedo = np.zeros((3, idx.size), np.float32)
        for rays, bsdf in each_group(scene.bsdf_groups, si.material):
            albedo[:, rays] = bsdf.albedo()
        out[0:3, idx] = albedo
        out[3:6, idx] = si.n
        out[6, idx] = si.distance
        return out

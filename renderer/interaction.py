"""What an integrator needs to know about the surface point a ray hit."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frame import coordinate_system


@dataclass
class SurfaceInteraction:
    """Hit points of m rays (the ones that hit something).

    p: (3, m) position; ng: (3, m) unit geometric normal (front side of the triangle);
    n, s, t: (3, m) the shading frame (n is the interpolated vertex normal on smooth meshes);
    prim: (m,) triangle index; material: (m,) BSDF index; emitter: (m,) area-emitter index or -1;
    distance: (m,) distance from the ray origin.
    """

    p: np.ndarray
    ng: np.ndarray
    n: np.ndarray
    s: np.ndarray
    t: np.ndarray
    prim: np.ndarray
    material: np.ndarray
    emitter: np.ndarray
    distance: np.ndarray


def surface_interaction(scene, prim: np.ndarray, u: np.ndarray, v: np.ndarray,
                        distance: np.ndarray) -> SurfaceInteraction:
    """Reconstruct hit points from triangle ids and barycentrics (more precise than o + t·d)."""
    take = lambda a: np.take(a, prim, axis=1)
    p = take(scene.tri_p0) + take(scene.tri_e1) * u + take(scene.tri_e2) * v
    ng = take(scene.tri_ng)
    w = 1 - u - v
    n = take(scene.tri_n0) * w + take(scene.tri_n1) * u + take(scene.tri_n2) * v
    n /= np.sqrt((n * n).sum(0))
    s, t = coordinate_system(n)
    return SurfaceInteraction(p.astype(np.float32), ng, n.astype(np.float32), s, t, prim,
                              np.take(scene.tri_material, prim), np.take(scene.tri_emitter, prim),
                              distance)

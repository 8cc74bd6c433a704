"""Ray queries against the scene's triangles: the only module that imports embreex.

Every query takes structure-of-arrays batches — origins and directions as `(3, n)` float32 — and
checks their shapes before calling Embree, which does not check lengths itself.
Embree always starts rays at t = 0, so callers offset origins with `spawn_origin`.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

# relative origin offset, times the scene scale: enough to leave the surface at float32 precision
RAY_EPSILON = 1e-5


@dataclass
class Hit:
    """First hits of a batch of n rays.

    valid: (n,) bool, the ray hit a triangle; prim: (n,) int32 triangle index (-1 on a miss);
    t: (n,) float32 distance along the (unit) direction; u, v: (n,) float32 barycentrics of the
    hit point, p = (1 − u − v)·p0 + u·p1 + v·p2.
    """

    valid: np.ndarray
    prim: np.ndarray
    t: np.ndarray
    u: np.ndarray
    v: np.ndarray


def _checked(name: str, a: np.ndarray, n: int | None = None) -> np.ndarray:
    if a.ndim != 2 or a.shape[0] != 3:
        raise ValueError(f"{name} must be a (3, n) array, got shape {a.shape}")
    if n is not None and a.shape[1] != n:
        raise ValueError(f"{name} has {a.shape[1]} rays, expected {n}")
    # Embree wants (n, 3) contiguous float32
    return np.ascontiguousarray(a.T, dtype=np.float32)


class Accel:
    """An Embree BVH over a triangle soup, built once at construction.

    vertices: (V, 3) float32 world positions; faces: (F, 3) int32; scale: a length typical of the
    scene, used for the self-intersection offset.
    """

    def __init__(self, vertices: np.ndarray, faces: np.ndarray, scale: float = 1.0):
        self._scene = rtcore_scene.EmbreeScene()
        self._mesh = TriangleMesh(self._scene, np.ascontiguousarray(vertices, np.float32),
                                  np.ascontiguousarray(faces, np.int32))
        self.n_triangles = len(faces)
        self.epsilon = RAY_EPSILON * max(scale, 1e-3)
        self._lock = threading.Lock()
        self.rays_traced = 0
        # seconds spent inside Embree, summed over threads: the engine reports its share
        self.seconds = 0.0
        # Embree builds the BVH on the first query: do it now, on one thread, before any pool
        self._scene.run(np.zeros((1, 3), np.float32), np.array([[0, 0, 1]], np.float32))

    def _run(self, o, d, **kwargs):
        start = time.perf_counter()
        result = self._scene.run(o, d, **kwargs)
        elapsed = time.perf_counter() - start
        with self._lock:
            self.rays_traced += o.shape[0]
            self.seconds += elapsed
        return result

    def intersect(self, origins: np.ndarray, directions: np.ndarray) -> Hit:
        """Closest hit along each ray; directions should be unit length so t is a distance."""
        o = _checked("origins", origins)
        d = _checked("directions", directions, o.shape[0])
        n = o.shape[0]
        if n == 0:
            z = np.zeros(0, np.float32)
            return Hit(np.zeros(0, bool), np.zeros(0, np.int32), z, z, z)
        res = self._run(o, d, output=1)
        prim = res["primID"]
        return Hit(prim >= 0, prim, res["tfar"], res["u"], res["v"])

    def occluded(self, origins: np.ndarray, directions: np.ndarray, t_max: np.ndarray) -> np.ndarray:
        """True where something blocks the segment from each origin to origin + t_max·direction.

        t_max: (n,) distances; callers shorten them by the offset so the target is not hit.
        """
        o = _checked("origins", origins)
        d = _checked("directions", directions, o.shape[0])
        n = o.shape[0]
        t_max = np.ascontiguousarray(t_max, np.float32).reshape(-1)
        if t_max.size != n:
            raise ValueError(f"t_max has {t_max.size} values, expected {n}")
        if n == 0:
            return np.zeros(0, bool)
        # embreex mutates `dists` in place, hence the copy; 0 means occluded, -1 visible
        res = self._run(o, d, dists=t_max.copy(), query="OCCLUDED")
        return res == 0


def spawn_origin(p: np.ndarray, ng: np.ndarray, direction: np.ndarray, epsilon: float) -> np.ndarray:
    """Offset surface points p (3, n) along the geometric normal ng, to the side `direction` leaves.

    Embree's rays start at t = 0; without the offset most of them would hit their own triangle.
    """
    side = np.sign((ng * direction).sum(0))
    side[side == 0] = 1
    return (p + ng * (np.float32(epsilon) * side)).astype(np.float32)


#: how far a shadow ray toward the environment may go
_FAR = np.float32(3.0e38)


def shadow_rays(p: np.ndarray, ng: np.ndarray, wi: np.ndarray, distance: np.ndarray,
                epsilon: float):
    """Shadow rays from surface points p (3, m) (geometric normals ng) toward light samples in
    directions wi (3, m) at `distance` (m,) (inf for the environment).

    Returns (origins, directions, t_max) for `Accel.occluded`. The origin is offset off the
    surface, then the ray is aimed from that offset origin at the sampled point itself: along
    the original wi, the offset would reach a light seen at a grazing angle up to ε/cos θ_light
    early, and the light would shadow itself. t_max stops short of the light point.
    """
    origin = spawn_origin(p, ng, wi, epsilon)
    direction = wi.copy()
    distance = np.array(distance, np.float32)
    finite = np.flatnonzero(np.isfinite(distance))
    if finite.size:
        to_y = p[:, finite] + wi[:, finite] * distance[finite] - origin[:, finite]
        distance[finite] = np.sqrt((to_y * to_y).sum(0))
        direction[:, finite] = to_y / distance[finite]
    t_max = np.maximum(distance * np.float32(1 - 1e-4) - np.float32(epsilon), 0)
    return origin, direction, np.where(np.isfinite(distance), t_max, _FAR).astype(np.float32)


"""Ray queries against the scene's triangles: the only module that imports embreex.

Every query takes structure-of-arrays batches — origins and directions as `(3, n)` float32 — and
checks their shapes before calling Embree, which does not check lengths itself.
Embree always starts rays at t = 0, so callers offset origins with `spawn_origin`.

Offsets follow the floating-point error of the point they leave (pbrt-v4's error bounds,
Pharr, Jakob & Humphreys, 4th ed., §6.8): a reconstructed hit point carries a per-axis absolute
error bound, and the origin moves along the geometric normal just past that bound's projection,
then one float further away. The offset therefore grows with the point's distance from the origin and
with its triangle's size, and never depends on one epsilon for the whole scene.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

from .frame import dot

#: float32 unit roundoff (half an ulp of 1)
_UNIT_ROUNDOFF = float(np.finfo(np.float32).eps) / 2
#: shadow rays stop this fraction of their length short of the light point (pbrt's ShadowEpsilon)
SHADOW_EPSILON = np.float32(1e-4)


def gamma(n: int) -> float:
    """γ_n = n·u / (1 − n·u): bounds the relative error of n chained float32 roundings."""
    return n * _UNIT_ROUNDOFF / (1 - n * _UNIT_ROUNDOFF)


#: roundings in p = p0 + u·e1 + v·e2: the stored edges e1, e2 (rounded from float64), the two
#: products and the two sums make 4 in the worst case; pbrt-v4 uses γ_7 for its three-term
#: barycentric sum, and we keep that margin because Embree's own plane test rounds as well
_POINT_GAMMA = np.float32(gamma(7))


def barycentric_error(p0: np.ndarray, e1: np.ndarray, e2: np.ndarray, u: np.ndarray,
                      v: np.ndarray) -> np.ndarray:
    """Per-axis absolute error bound (3, n) float32 of p = p0 + u·e1 + v·e2 computed in float32.

    p0, e1, e2: (3, n) a triangle's first vertex and edges; u, v: (n,) barycentrics.
    The bound is γ·(|p0| + |u·e1| + |v·e2|): it grows with the point's distance from the world
    origin and with the size of its triangle.
    """
    err = np.abs(p0)
    # one scratch array for both products, made absolute in place
    term = e1 * u
    err += np.abs(term, out=term)
    err += np.abs(np.multiply(e2, v, out=term), out=term)
    err *= _POINT_GAMMA
    return err.astype(np.float32, copy=False)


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
    # Embree reads (n, 3) float32 rows; embreex takes them with any strides, so the transposed
    # view of our (3, n) batch goes in as it is, without a copy (a float32 copy only when the
    # batch is of another type)
    return np.asarray(a, np.float32).T


#: the calling thread's rays and seconds inside Embree over every BVH (the scene's, and the
#: small ones of emitter sampling: the sphere emitters' cone casts, a texture's uv lookup)
_every_bvh = threading.local()


def thread_counts() -> tuple[int, float]:
    """(rays traced, seconds inside Embree) by the calling thread so far, over every BVH."""
    return getattr(_every_bvh, "rays", 0), getattr(_every_bvh, "seconds", 0.0)


class Accel:
    """An Embree BVH over a triangle soup, built once at construction.

    vertices: (V, 3) float32 world positions; faces: (F, 3) int32.
    """

    def __init__(self, vertices: np.ndarray, faces: np.ndarray):
        self._scene = rtcore_scene.EmbreeScene()
        self._mesh = TriangleMesh(self._scene, np.ascontiguousarray(vertices, np.float32),
                                  np.ascontiguousarray(faces, np.int32))
        self.n_triangles = len(faces)
        self._lock = threading.Lock()
        self.rays_traced = 0
        # seconds spent inside Embree, summed over threads: the engine reports its share
        self.seconds = 0.0
        # the same two counts for the calling thread alone: a chunk reads its own, exact even
        # when other threads of the process trace rays meanwhile
        self._per_thread = threading.local()
        # Embree builds the BVH on the first query: do it now, on one thread, before any pool
        self._scene.run(np.zeros((1, 3), np.float32), np.array([[0, 0, 1]], np.float32))

    def _run(self, o, d, **kwargs):
        start = time.perf_counter()
        result = self._scene.run(o, d, **kwargs)
        elapsed = time.perf_counter() - start
        with self._lock:
            self.rays_traced += o.shape[0]
            self.seconds += elapsed
        for mine in (self._per_thread, _every_bvh):
            mine.rays = getattr(mine, "rays", 0) + o.shape[0]
            mine.seconds = getattr(mine, "seconds", 0.0) + elapsed
        return result

    def thread_counts(self) -> tuple[int, float]:
        """(rays traced, seconds inside Embree) by the calling thread so far, in this BVH."""
        mine = self._per_thread
        return getattr(mine, "rays", 0), getattr(mine, "seconds", 0.0)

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


def surface_offset(ng: np.ndarray, p_error: np.ndarray) -> np.ndarray:
    """(n,) how far rays leaving points with error bounds p_error (3, n) step along their unit
    geometric normals ng (3, n): |ng|·p_error, the projection of the error box on the normal."""
    return np.multiply(np.abs(ng), p_error).sum(0)


def leaves_back(ng: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """(n,) bool: the rays along `direction` (3, n) leave their surface through its back,
    ng·ω < 0, for unit geometric normals ng (3, n); a ray in the tangent plane leaves by the
    front. The dot product is summed row by row, (x + y) + z, as `frame.to_local` sums a local
    z: on a flat frame (n = ng) that z is the same float, and its sign the same answer."""
    return dot(ng, direction) < 0


def spawn_origin(p: np.ndarray, ng: np.ndarray, direction: np.ndarray,
                 p_error: np.ndarray | None, offset: np.ndarray | None = None) -> np.ndarray:
    """Origins (3, n) float32 for rays leaving surface points p (3, n) along `direction` (3, n).

    ng: (3, n) unit geometric normals; p_error: (3, n) per-axis absolute error bound of p (see
    `barycentric_error`; 0 for points known exactly). The point moves along ±ng, to the side the
    ray leaves, by d = |ng|·p_error, the projection of its error box on the normal, so the true
    surface lies behind the new origin. Each coordinate is then rounded one float further from
    the surface (on every axis the normal has a component along), so that the addition's own
    rounding cannot pull the origin back onto it, and a point without error (a floor at y = 0
    exactly) still leaves its plane.
    Embree's rays start at t = 0: without the offset most of them would hit their own triangle.
    offset: (n,) that distance d when the caller has it (`surface_offset`; p_error is then not
    read), as a hit point's rays share it.
    """
    d = surface_offset(ng, p_error) if offset is None else offset
    return offset_origin(p, ng, leaves_back(ng, direction), d)


def offset_origin(p: np.ndarray, ng: np.ndarray, back: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The origins of `spawn_origin` for rays that leave the points p (3, n) through the back
    (back (n,) True) or the front of their surfaces: p moved by d (n,) along ∓ng, then one
    float further on every axis ng has a component along."""
    # ±1 as 1 − 2·back (exact, and several times faster than np.where with two numbers)
    side = np.float32(1) - np.float32(2) * back
    toward = ng * side
    origin = p + toward * d
    if origin.dtype != np.float32:
        origin = origin.astype(np.float32)
    # one float further from the surface on every axis the normal has a component along
    step_one_float(origin, toward)
    return origin


class Departure:
    """The origins of the rays that leave m surface points, offset once for most of them.

    A hit point's BSDF ray and its shadow ray each step off the surface to the side they leave
    by (`spawn_origin`). After a reflection both leave by the side the viewer is on, so the
    points are offset once, to the side of wo, and `origins` offsets again only the lanes whose
    ray leaves by the other side (a refraction, a light behind the surface): every lane gets the
    floats `spawn_origin` gives it, with one offset per point instead of one per ray.
    p, ng: (3, m) the points and their unit geometric normals; offset: (m,) their
    `surface_offset`; wo: (3, m) the directions toward the viewer; back: (m,) bool
    `leaves_back(ng, wo)` when the caller has it (on a flat frame, the local z of wo < 0).
    """

    def __init__(self, p: np.ndarray, ng: np.ndarray, offset: np.ndarray, wo: np.ndarray,
                 back: np.ndarray | None = None):
        self.p, self.ng, self.offset = p, ng, offset
        self.back = leaves_back(ng, wo) if back is None else back
        self.origin = offset_origin(p, ng, self.back, offset)

    def origins(self, direction: np.ndarray, lanes: np.ndarray | None = None,
                back: np.ndarray | None = None) -> np.ndarray:
        """Origins (3, k) float32 of rays along `direction` (3, m), one per point, from the
        points `lanes` (k,) (increasing indices, as np.flatnonzero gives them; None: all m):
        `spawn_origin` of those points along their directions, bit for bit. back: (m,)
        `leaves_back(ng, direction)` when the caller has it."""
        other_side = (leaves_back(self.ng, direction) if back is None else back) != self.back
        every = lanes is None or lanes.size == other_side.size
        if not every:
            other_side = other_side[lanes]
        flip = np.flatnonzero(other_side)
        if every:
            origin = self.origin.copy() if flip.size else self.origin
            at = flip
        else:
            origin = np.take(self.origin, lanes, axis=1, mode="clip")
            at = lanes[flip]
        if flip.size:
            # the rays that leave by the side the viewer is not on: offset to theirs
            take = lambda a: np.take(a, at, axis=-1, mode="clip")
            origin[:, flip] = offset_origin(take(self.p), take(self.ng), ~take(self.back),
                                            take(self.offset))
        return origin


#: the bits of a float32 other than its sign
_MAGNITUDE_BITS = np.int32(0x7FFFFFFF)
#: the largest finite magnitude's bits: patterns above it are inf or NaN
_MAX_FINITE_BITS = np.uint32(0x7F7FFFFF)
_NO_LANES = np.zeros(0, np.intp)


def step_one_float(x: np.ndarray, toward: np.ndarray) -> None:
    """Move each float32 of x (in place) to its next representable neighbour in the direction
    of the sign of `toward` (float32, same shape), and leave it where toward is 0: the result of
    `np.nextafter(x, copysign(inf, toward), where=toward != 0)` bit for bit, several times
    faster than numpy's nextafter, which steps one element at a time.

    Floats of one sign are ordered like their bit patterns read as integers, so adding 1 to the
    pattern gives the next float away from zero and subtracting 1 the next one toward zero: the
    step is +1 where x and toward have the same sign bit, −1 where they differ. Zeros (from the
    wrong side the step would land on a NaN pattern), infinities and NaNs are rare: those few
    go to np.nextafter itself.
    """
    bits = x.view(np.int32)
    # (bits ^ toward's bits) >> 31 is −1 where the sign bits differ, else 0: or-ing in the
    # lowest bit makes it −1 or +1
    step = np.bitwise_xor(bits, toward.view(np.int32))
    np.right_shift(step, 31, out=step)
    step |= 1
    # no step where toward is ±0 (the normal has no component along that axis)
    step *= toward != 0
    # magnitude − 1, unsigned: zero wraps to the top, so one comparison finds ±0, inf and NaN
    magnitude = np.bitwise_and(bits, _MAGNITUDE_BITS)
    magnitude -= 1
    magnitude = magnitude.view(np.uint32)
    # usually there are none: one reduction (about twice as fast as the comparison and the
    # search) says whether to look for them
    special = (np.flatnonzero(magnitude >= _MAX_FINITE_BITS)
               if magnitude.size and magnitude.max() >= _MAX_FINITE_BITS else _NO_LANES)
    before = x.flat[special]
    bits += step
    if special.size:
        along = toward.flat[special]
        x.flat[special] = np.where(along != 0, np.nextafter(before, np.copysign(np.float32(np.inf), along)),
                                   before)


#: how far a shadow ray toward the environment may go
_FAR = np.float32(3.0e38)


def shadow_rays(p: np.ndarray, ng: np.ndarray, p_error: np.ndarray | None, wi: np.ndarray,
                distance: np.ndarray, y: np.ndarray, ng_y: np.ndarray, y_error: np.ndarray):
    """Shadow rays from surface points p (3, m) toward light samples.

    ng, p_error: the points' geometric normals and error bounds (3, m); wi: (3, m) unit
    directions toward the samples; distance: (m,) to the sampled point (inf for the environment);
    y, ng_y, y_error: (3, m) the sampled light points, their geometric normals and error bounds
    (zeros for point lights, whose position is exact, and for the environment).
    Returns (origins, directions, t_max) for `Accel.occluded`: see `shadow_rays_from`, whose
    origins are the points p offset off their surfaces by their error bounds (`spawn_origin`).
    """
    return shadow_rays_from(spawn_origin(p, ng, wi, p_error), wi, distance, y, ng_y, y_error)


def shadow_rays_from(origin: np.ndarray, wi: np.ndarray, distance: np.ndarray, y: np.ndarray,
                     ng_y: np.ndarray, y_error: np.ndarray):
    """Shadow rays from origins (3, m) already offset off their surfaces toward light samples
    (`spawn_origin`, `Departure.origins`); wi, distance, y, ng_y, y_error as in `shadow_rays`.
    Returns (origins, directions, t_max) for `Accel.occluded`. The light point is offset off
    its surface by its error bound as well and the ray joins the two offset points, so neither
    the shading point's triangle nor the light's (even seen at a grazing angle) can block it;
    t_max stops SHADOW_EPSILON of the length short of the offset light point.
    """
    distance = np.asarray(distance, np.float32)
    finite = np.flatnonzero(np.isfinite(distance))
    if finite.size == 0:
        # every target is the environment: along wi, as far as a float goes
        return origin, wi, np.full(distance.shape, _FAR, np.float32)
    # gathers and scatters only when some targets (and not all) are the environment
    every = finite.size == distance.size
    take = (lambda a: a) if every else (lambda a: np.take(a, finite, axis=1))
    y, ng_y, wi_y = take(y), take(ng_y), take(wi)
    # the ray leaves the light point along −wi, through the light's back where ng_y·(−wi) < 0:
    # where ng_y·wi > 0, the same dot product negated exactly (spawn_origin's side, with no
    # negated copy of wi)
    target = offset_origin(y, ng_y, dot(ng_y, wi_y) > 0, surface_offset(ng_y, take(y_error)))
    to_y = target - take(origin)
    length = np.sqrt(dot(to_y, to_y))
    to_target = to_y / np.maximum(length, np.float32(1e-38))
    stop = length * (1 - SHADOW_EPSILON)
    if every:
        return origin, to_target, stop
    direction = wi.copy()
    t_max = np.full(distance.shape, _FAR, np.float32)
    direction[:, finite], t_max[finite] = to_target, stop
    return origin, direction, t_max

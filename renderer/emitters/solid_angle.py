"""Area emitters sampled by solid angle (`light_sampling = "solid_angle"`, chapter 9).

`AreaEmitter.sample_direction_solid_angle` and `pdf_direction_solid_angle` call these. Per
emitter, its shape (`emitter_shapes.EmitterShapes`) picks the construction:

- TRIANGLES (any mesh): a triangle k by area, then a direction uniform in its spherical
  triangle (`spherical_triangle`, Arvo 1995): density (A_k/A)/Ω_k(x) per steradian;
- RECTANGLE: a direction uniform in the whole spherical rectangle (`spherical_rectangle`,
  Ureña et al. 2013): density 1/S(x), from points near it (A/d² ≥ `emitter_shapes.NEAR`);
- SPHERE: a direction uniform in the cone the sphere subtends (`sampling.uniform_cone`):
  density 1/(2π(1 − cos θ_max)), the direction cast against the sphere emitters' triangles
  (`emitter_shapes.SphereTessellations`) to find the triangle of the tessellation it meets.

Each falls back to area sampling (density r²/(A·|cos θ_light|)) where its rule says so (see
`emitter_shapes`, `MIN_SOLID_ANGLE`); the density functions apply the same rules, so MIS sees
the density the sampler really has. The rays whose rule is known before drawing (a far
rectangle, a sphere seen from inside: `drawn_by_area`) go to `AreaEmitter.sample_direction`
itself. The constructions are float64.
"""
from __future__ import annotations

import numpy as np

from ..frame import coordinate_system, to_world
from ..sampling import uniform_cone, uniform_triangle_barycentric
from .emitter_shapes import RECTANGLE, SPHERE, TRIANGLES, column
from .spherical_rectangle import SphericalRectangles
from .spherical_triangle import MIN_SOLID_ANGLE, sample_spherical_triangle, solid_angle


def barycentrics(q: np.ndarray, e1: np.ndarray, e2: np.ndarray, clamp: bool = True):
    """(b1, b2) (m,) float64 of points p0 + q in the planes of triangles with edges e1, e2
    (3, m) (q = b1·e1 + b2·e2, solved by the normal equations), clamped into the triangle
    unless clamp=False."""
    d11, d12, d22 = (e1 * e1).sum(0), (e1 * e2).sum(0), (e2 * e2).sum(0)
    q1, q2 = (q * e1).sum(0), (q * e2).sum(0)
    det = d11 * d22 - d12 * d12
    with np.errstate(divide="ignore", invalid="ignore"):
        b1 = (d22 * q1 - d12 * q2) / det
        b2 = (d11 * q2 - d12 * q1) / det
    b1, b2 = np.nan_to_num(b1), np.nan_to_num(b2)
    if not clamp:
        return b1, b2
    b1 = np.clip(b1, 0.0, 1.0)
    return b1, np.clip(b2, 0.0, 1.0 - b1)


def _take(scene, tri):
    tri = np.atleast_1d(tri)
    take = lambda a: np.take(a, tri, axis=1, mode="clip").astype(np.float64)
    return take(scene.tri_p0), take(scene.tri_e1), take(scene.tri_e2)


def _sub(e, rays):
    """The emitters of the rays `rays`: e itself when it is one emitter (an int)."""
    return e if np.ndim(e) == 0 else e[rays]


def _by_area(table, e, u):
    """Triangles (m,) and barycentrics (3, m) uniform by area on the emitters e (m,)."""
    k, u0 = table.choose_triangles(e, u)
    return table.tris[k], uniform_triangle_barycentric(
        np.stack([u0.astype(np.float32), u[1]])).astype(np.float64)


def _triangles(table, e, x, u):
    k, u0 = table.choose_triangles(e, u)
    tri = table.tris[k]
    p0, e1, e2 = _take(table.scene, tri)
    x64 = x.astype(np.float64)
    w, omega = sample_spherical_triangle(x64, p0, p0 + e1, p0 + e2,
                                         np.stack([u0, u[1].astype(np.float64)]))
    # the point where the direction meets the triangle's plane, as barycentrics
    n = np.cross(e1, e2, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = (n * (p0 - x64)).sum(0) / (n * w).sum(0)
    b1, b2 = barycentrics(x64 + w * dist - p0, e1, e2)
    by_solid_angle = (omega >= MIN_SOLID_ANGLE) & np.isfinite(dist) & (dist > 0)
    # where the spherical triangle is too small: uniform by area, with u₀ and u₁ as usual
    b_area = uniform_triangle_barycentric(np.stack([u0.astype(np.float32), u[1]])).astype(np.float64)
    b1 = np.where(by_solid_angle, b1, b_area[1])
    b2 = np.where(by_solid_angle, b2, b_area[2])
    share = table.tri_area[k] / table.area[e]
    with np.errstate(divide="ignore"):
        p = np.where(by_solid_angle, share / omega, 0.0)
    return tri, np.stack([1 - b1 - b2, b1, b2]), p, np.ones(tri.size, bool), None


def _rectangles(table, e, x, u):
    sh = table.shapes
    m = x.shape[1]
    tri, b, p = np.zeros(m, np.int64), np.zeros((3, m)), np.zeros(m)
    near = sh.near_rectangle(x, e, table.area[e])
    whole = bool(near.all())
    if whole:
        en, xn, un = e, x, u
    else:
        far = np.flatnonzero(~near)
        tri[far], b[:, far] = _by_area(table, _sub(e, far), u[:, far])
        near = np.flatnonzero(near)
        if near.size == 0:
            return tri, b, p, np.ones(m, bool), None
        en, xn, un = _sub(e, near), x[:, near], u[:, near]
    q = SphericalRectangles(xn, column(sh.corner, en), column(sh.ex, en), column(sh.ey, en))
    s_, t_ = q.sample_fractions(un)
    # the point's barycentrics in the rectangle's first triangle, or else in its second
    maps = sh.rect_bary[..., en] if np.ndim(en) else sh.rect_bary[..., en:en + 1]
    bary = lambda j: (maps[j, 0, 0] * s_ + maps[j, 0, 1] * t_ + maps[j, 0, 2],
                      maps[j, 1, 0] * s_ + maps[j, 1, 1] * t_ + maps[j, 1, 2])
    b1, b2 = bary(0)
    in_first = (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1)
    c1, c2 = bary(1)
    b1 = np.clip(np.where(in_first, b1, c1), 0.0, 1.0)
    b2 = np.clip(np.where(in_first, b2, c2), 0.0, 1.0 - b1)
    tri_q = np.where(in_first, sh.rect_tris[0, en], sh.rect_tris[1, en])
    b_q = np.stack([1 - b1 - b2, b1, b2])
    usable = q.usable()
    with np.errstate(divide="ignore"):
        p_q = np.where(usable, 1.0 / q.solid_angle, 0.0)
    if not usable.all():
        # too small a spherical rectangle (edge-on, or o in its plane): by area
        bad = np.flatnonzero(~usable)
        tri_q[bad], b_q[:, bad] = _by_area(table, _sub(en, bad), un[:, bad])
    if whole:
        return tri_q, b_q, p_q, np.ones(m, bool), None
    tri[near], b[:, near], p[near] = tri_q, b_q, p_q
    return tri, b, p, np.ones(m, bool), None


def _spheres(table, e, x, u):
    sh, scene = table.shapes, table.scene
    axis, d, h, usable = sh.cap(x, e)
    local, _ = uniform_cone(u, np.where(usable, 1.0 - h, 0.0))
    s, t = coordinate_system(axis)
    w = to_world(local.astype(np.float64), s, t, axis)
    w /= np.sqrt((w * w).sum(0))
    # cast against the spheres' own triangles from just before the true sphere (the
    # tessellation lies inside it): occluders, medium boundaries and the stretch before are
    # the shadow ray's business
    r = sh.radius[e]
    b_ = d * (w * axis).sum(0)
    c_ = np.maximum(d * d - r * r, 0.0)
    t_in = c_ / np.maximum(b_ + np.sqrt(np.maximum(b_ * b_ - c_, 0.0)), 1e-300)
    origin = (x.astype(np.float64) + w * (0.999 * t_in)).astype(np.float32)
    valid, prim, hu, hv = sh.spheres.hit(origin, w.astype(np.float32))
    # a direction carries light only where it meets this emitter first (not the rim's gap
    # between the tessellation and the sphere, nor another sphere emitter in front)
    carries = valid & (np.take(scene.tri_emitter, prim) == e)
    bu, bv = hu.astype(np.float64), hv.astype(np.float64)
    b_hit = np.stack([1 - bu - bv, bu, bv])
    # a direction that carries nothing keeps a stand-in point of the emitter (its first
    # triangle's centre), replaced by its entry point below
    tri = np.where(carries, prim, table.tris[table.first[e]])
    b = np.where(carries, b_hit, 1.0 / 3.0)
    p = np.where(usable, 1.0 / (2.0 * np.pi * h), 0.0)
    if not usable.all():
        # from inside or on the sphere, or too small a cap: by area
        bad = np.flatnonzero(~usable)
        tri[bad], b[:, bad] = _by_area(table, _sub(e, bad), u[:, bad])
    # a direction that carries nothing still reports where it was drawn: the point where it
    # enters the true sphere (NaN: the triangle point stands)
    entry = np.where(usable & ~carries, x.astype(np.float64) + w * t_in, np.nan)
    return tri, b, p, carries | ~usable, entry


_SAMPLERS = ((TRIANGLES, _triangles), (RECTANGLE, _rectangles), (SPHERE, _spheres))


def _each_kind(table, e, m):
    """(kind, rays) for the kinds of the emitters e present among m rays (rays: an index array,
    or slice(None) when every ray's emitter has that kind)."""
    kind = table.shapes.kind[e]
    if np.ndim(kind) == 0:
        yield int(kind), slice(None)
        return
    for k in np.flatnonzero(np.bincount(kind, minlength=3)):
        rays = np.flatnonzero(kind == k)
        yield int(k), (slice(None) if rays.size == m else rays)


def drawn_by_area(table, e, x: np.ndarray) -> np.ndarray:
    """(m,) bool: the rays from x (3, m) toward the emitters e (an int, or (m,)) that the rules
    draw by area whatever the triangle: a rectangle too far (A/d² < `NEAR`), a sphere seen
    from inside or too small a cap. (A mesh's rule depends on its chosen triangle: False.)"""
    m = x.shape[1]
    sh = table.shapes
    out = np.zeros(m, bool)
    for kind, rays in _each_kind(table, e, m):
        er, xr = _one(_sub(e, rays)), x[:, rays]
        if kind == RECTANGLE:
            out[rays] = ~sh.near_rectangle(xr, er, table.area[er])
        elif kind == SPHERE:
            out[rays] = ~sh.cap(xr, er)[3]
    return out


def _one(e):
    """e itself, or the one emitter (an int) when every ray's is the same: per-emitter values
    then broadcast instead of being gathered per ray."""
    if np.ndim(e) == 0 or e.size == 0 or e[0] != e[-1] or not (e == e[0]).all():
        return e
    return int(e[0])


def sample(table, e, x: np.ndarray, u: np.ndarray):
    """Points on the area emitters e (an int, or (m,)) for shading points x (3, m), u (2, m):
    (tri (m,) scene triangle ids, b (3, m) float64 barycentrics, p (m,) float64 the density per
    steradian where drawn by solid angle and 0 where drawn by area (the caller's r²/(A·|cos|)),
    carries (m,) bool: False where a sphere's direction met no point of the emitter, entry
    (3, m) float64: where such a direction enters the true sphere (NaN elsewhere), the point
    to report for it; None without spheres)."""
    m = x.shape[1]
    kinds = list(_each_kind(table, e, m))
    if len(kinds) == 1:
        return dict(_SAMPLERS)[kinds[0][0]](table, _one(e), x, u)
    tri, p = np.zeros(m, np.int64), np.zeros(m)
    b, carries = np.zeros((3, m)), np.ones(m, bool)
    entry = np.full((3, m), np.nan) if any(k == SPHERE for k, _ in kinds) else None
    for kind, rays in kinds:
        fn = dict(_SAMPLERS)[kind]
        tri[rays], b[:, rays], p[rays], carries[rays], at_entry = fn(
            table, _one(_sub(e, rays)), x[:, rays], u[:, rays])
        if at_entry is not None:
            entry[:, rays] = at_entry
    return tri, b, p, carries, entry


def pdf(table, e, x: np.ndarray, y: np.ndarray, n_y: np.ndarray, prim: np.ndarray) -> np.ndarray:
    """The density (m,) float64 per steradian with which `sample` draws the points y (3, m)
    (normals n_y, on triangles prim (m,)) of the emitters e ((m,), or an int) from x (3, m)."""
    m = x.shape[1]
    x64 = x.astype(np.float64)
    to_y = y.astype(np.float64) - x64
    d2 = (to_y * to_y).sum(0)
    cos_light = np.abs((n_y * to_y).sum(0)) / np.maximum(np.sqrt(d2), 1e-30)
    out = d2 / (table.area[e] * np.maximum(cos_light, 1e-12))
    sh = table.shapes
    for kind, rays in _each_kind(table, e, m):
        er, xr = _one(_sub(e, rays)), x64[:, rays]
        if kind == TRIANGLES:
            p0, e1, e2 = _take(table.scene, prim[rays])
            omega = solid_angle(xr, p0, p0 + e1, p0 + e2)
            share = table.scene.tri_area[prim[rays]].astype(np.float64) / table.area[er]
            with np.errstate(divide="ignore"):
                out[rays] = np.where(omega >= MIN_SOLID_ANGLE, share / omega, out[rays])
        elif kind == RECTANGLE:
            near = np.flatnonzero(sh.near_rectangle(xr, er, table.area[er]))
            en = _sub(er, near)
            q = SphericalRectangles(xr[:, near], column(sh.corner, en), column(sh.ex, en),
                                    column(sh.ey, en))
            idx = np.arange(m)[rays][near]
            with np.errstate(divide="ignore"):
                out[idx] = np.where(q.usable(), 1.0 / q.solid_angle, out[idx])
        else:
            _, _, h, usable = sh.cap(xr, er)
            out[rays] = np.where(usable, 1.0 / (2.0 * np.pi * h), out[rays])
    return out

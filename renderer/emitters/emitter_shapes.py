"""Which area emitters solid-angle sampling can take whole: rectangles and spheres.

`light_sampling = "solid_angle"` draws a direction uniform in the solid angle an emitter
subtends. For a general mesh that is one triangle at a time (`spherical_triangle`: a triangle
chosen by area, density (A_k/A)/Ω_k). Two shapes are sampled whole, with one density for the
whole light:

- a rectangle (an emitter of two triangles that form a rectangle: Mitsuba's `rectangle`, or a
  mesh quad) by its spherical rectangle (`spherical_rectangle`): density 1/S per steradian;
- a sphere (Mitsuba's `sphere`, tessellated here) by the cone of directions the true sphere
  subtends from an outside point: density 1/(2π(1 − cos θ_max)), sin θ_max = r/d. The cone
  holds the whole tessellation (its vertices lie on the sphere, its faces inside); a direction
  is cast against the sphere emitters' own triangles (`SphereTessellations`: a small BVH of
  them alone, so that occluders and medium boundaries are left to the shadow ray) to find the
  triangle it meets; one that misses the tessellation near the rim carries nothing. Area
  sampling of a sphere puts half of its points on the far side, which the shading point
  cannot see. This is the default for spheres (`light_sampling = "auto"`, Mitsuba's rule).

Each rule falls back to area sampling where it is inaccurate, undefined or no better, and
`pdf_direction_solid_angle` applies the same rule: a rectangle farther than A/d² < `NEAR` (the
two strategies' variances are then equal and area sampling is cheaper) or whose S <
`MIN_SOLID_ANGLE` (edge-on, or a shading point in its plane); a sphere seen from inside or on it (d ≤ r·(1 + 1e-5)) or whose cap
is below `MIN_CAP_SOLID_ANGLE` (the cap's closed form stays accurate much further away than
the polygons', so the threshold is smaller).
"""
from __future__ import annotations

import numpy as np

TRIANGLES, RECTANGLE, SPHERE = 0, 1, 2
#: a rectangle is sampled by solid angle only from points where A/d² ≥ NEAR (d: to its centre;
#: about 0.1 sr): farther away its area density r²/(A·|cos θ_light|) is nearly constant over it,
#: both strategies have the same variance (Cornell box: ratio 1.0) and area sampling is cheaper
NEAR = 0.1
#: caps smaller than this (sr, a sphere farther than ~5500 radii) are sampled by area
MIN_CAP_SOLID_ANGLE = 1e-7
#: a shading point nearer the centre than r·(1 + OUTSIDE) is inside or on the sphere
OUTSIDE = 1e-5


def _rectangle(mesh):
    """(corner, edge x, edge y, far corner) (3,) float64 when the mesh's two triangles form a
    rectangle, else None. The first triangle holds the corner, the second the far corner (to
    within 1e-5 of the edges' lengths, corner + ex + ey)."""
    if len(mesh.faces) != 2 or len(mesh.vertices) != 4:
        return None
    f0, f1 = (set(int(i) for i in f) for f in mesh.faces)
    shared = sorted(f0 & f1)
    if len(shared) != 2:
        return None
    a, c = shared
    b, d = (f0 - f1).pop(), (f1 - f0).pop()
    v = mesh.vertices.astype(np.float64)
    ex, ey = v[a] - v[b], v[c] - v[b]
    lx, ly = np.linalg.norm(ex), np.linalg.norm(ey)
    square = abs(ex @ ey) <= 1e-5 * lx * ly
    closed = np.linalg.norm(v[a] + v[c] - v[b] - v[d]) <= 1e-5 * (lx + ly)
    return (v[b], ex, ey, v[d]) if square and closed else None


def _sphere(mesh):
    """(centre (3,), radius) when the mesh is a sphere shape whose vertices lie on it."""
    if mesh.sphere is None:
        return None
    centre, radius = mesh.sphere
    r = np.linalg.norm(mesh.vertices.astype(np.float64) - centre, axis=1)
    return (centre, radius) if np.all(np.abs(r - radius) <= 1e-4 * radius) else None


def column(a: np.ndarray, e) -> np.ndarray:
    """a[:, e] as (3, m) for emitters e (m,), or (3, 1) for one emitter (an int): it broadcasts
    against (3, m) without a gather per ray."""
    return a[:, e] if np.ndim(e) else a[:, e:e + 1]


class SphereTessellations:
    """The triangles of a scene's sphere emitters alone, in their own BVH: a direction drawn in
    a sphere's cone is cast against them to find the triangle of the tessellation it meets.

    meshes: the sphere emitters' meshes (world space); tris: for each, its scene triangle ids
    in face order. `hit(origins, directions)` returns (valid (m,), the scene triangle ids
    (m,) (0 on a miss), u, v (m,) float32 barycentrics).
    """

    def __init__(self, meshes, tris):
        from ..accel import Accel

        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        self.tris = np.concatenate(tris).astype(np.int64)
        self.accel = Accel(np.concatenate([m.vertices for m in meshes]).astype(np.float32),
                           np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]))

    def hit(self, origins: np.ndarray, directions: np.ndarray):
        h = self.accel.intersect(origins, directions)
        return h.valid, np.take(self.tris, np.where(h.valid, h.prim, 0)), h.u, h.v


class EmitterShapes:
    """Per area emitter of a built scene (E of them): `kind` (E,) TRIANGLES, RECTANGLE or
    SPHERE; for rectangles `corner`, `ex`, `ey` and `far` (3, E) float64 (zeros elsewhere); for spheres
    `centre` (3, E) and `radius` (E,) float64, and `spheres` their `SphereTessellations`
    (None without spheres). `tris_of(e)`: the scene triangle ids of emitter e, in face order.
    An untextured sphere emitter is `by_cone` (E,) bool: the default light sampling draws it
    by its cone."""

    def __init__(self, scene, tris_of):
        n = len(scene.area_emitters)
        self.kind = np.zeros(n, np.int8)
        self.corner, self.ex, self.ey, self.far, self.centre = (np.zeros((3, n)) for _ in range(5))
        self.radius = np.zeros(n)
        for i, mesh in enumerate(scene.emitter_meshes):
            rect = _rectangle(mesh)
            if rect is not None:
                self.kind[i] = RECTANGLE
                self.corner[:, i], self.ex[:, i], self.ey[:, i], self.far[:, i] = rect
                continue
            sphere = _sphere(mesh)
            if sphere is not None:
                self.kind[i] = SPHERE
                self.centre[:, i], self.radius[i] = sphere
        self._rectangle_triangles(scene, tris_of)
        self.by_cone = (self.kind == SPHERE) & np.array(
            [getattr(e, "texture", None) is None for e in scene.area_emitters], bool)
        spheres = np.flatnonzero(self.kind == SPHERE)
        self.spheres = SphereTessellations([scene.emitter_meshes[i] for i in spheres],
                                           [tris_of(i) for i in spheres]) if spheres.size else None

    def _rectangle_triangles(self, scene, tris_of):
        """`rect_tris` (2, E): each rectangle's two scene triangles; `rect_bary` (2, 2, 3, E):
        per triangle the affine map from a point's fractions (s, t, 1) along the edges ex, ey
        from the corner to its barycentrics (b1, b2) in that triangle."""
        n = self.kind.size
        self.rect_tris = np.zeros((2, n), np.int64)
        self.rect_bary = np.zeros((2, 2, 3, n))
        rects = np.flatnonzero(self.kind == RECTANGLE)
        if rects.size == 0:
            return
        self.rect_tris[:, rects] = np.stack([tris_of(i)[:2] for i in rects], 1)
        for j in range(2):
            k = self.rect_tris[j, rects]
            p0, e1, e2 = (a[:, k].astype(np.float64).T for a in (scene.tri_p0, scene.tri_e1, scene.tri_e2))
            # (b1, b2) = P·(y − p0) with P the pseudo-inverse of the edge matrix [e1 e2]
            P = np.linalg.pinv(np.stack([e1, e2], 2))
            for col, v in enumerate((self.ex[:, rects].T, self.ey[:, rects].T,
                                     self.corner[:, rects].T - p0)):
                self.rect_bary[j, :, col, rects] = np.einsum("rij,rj->ri", P, v)

    def __getstate__(self):
        # an Embree BVH cannot be pickled: a scene sent to a worker builds its emitter table anew
        return {**self.__dict__, "spheres": None}

    def near_rectangle(self, x: np.ndarray, e, area: np.ndarray) -> np.ndarray:
        """(m,) where the rectangles e ((m,) or an int) of areas `area` are near enough to x (3, m) to
        be sampled by solid angle (A/d² ≥ NEAR, d to the centre)."""
        centre = column(self.corner, e) + 0.5 * (column(self.ex, e) + column(self.ey, e))
        to_c = centre - x.astype(np.float64)
        return area >= NEAR * (to_c * to_c).sum(0)

    def cap(self, x: np.ndarray, e):
        """The cones of the spheres e ((m,) or an int) seen from x (3, m): (axis (3, m) unit, toward the
        centre; d (m,) distance to it; 1 − cos θ_max (m,); usable (m,): x outside and the cap
        at least MIN_CAP_SOLID_ANGLE), all float64."""
        to_c = column(self.centre, e) - x.astype(np.float64)
        d = np.sqrt((to_c * to_c).sum(0))
        r = self.radius[e]
        outside = d > r * (1.0 + OUTSIDE)
        sin2 = np.where(outside, (r / np.maximum(d, r)) ** 2, 1.0)
        # 1 − cos θ_max = sin²/(1 + cos): no cancellation for a small cap
        h = sin2 / (1.0 + np.sqrt(np.maximum(1.0 - sin2, 0.0)))
        usable = outside & (2.0 * np.pi * h >= MIN_CAP_SOLID_ANGLE)
        return to_c / np.maximum(d, 1e-300), d, h, usable

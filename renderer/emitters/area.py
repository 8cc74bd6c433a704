"""Mitsuba's `area` emitter (chapter 4: the L_e term; chapter 9: sampling a point on it).

Radiance is linear RGB `(3,)` float32 in W/(m²·sr).
"""
from __future__ import annotations

import numpy as np

from ..accel import barycentric_error
from ..registry import register
from ..sampling import uniform_triangle_barycentric
from ..scene.export import rgb
from .base import DirectionSample, Emitter, EmitterFlags


class EmitterTriangles:
    """The emitting triangles of a built scene, grouped by area emitter, for sampling by area.

    tris: (T,) triangle ids sorted by emitter; cum: (T,) float64 running sum of their areas;
    start: (E,) the running sum before each emitter's first triangle; area: (E,) its total area;
    first, last: (E,) the range of its triangles in `tris`.
    """

    def __init__(self, scene):
        tri_emitter = scene.tri_emitter
        order = np.flatnonzero(tri_emitter >= 0)
        order = order[np.argsort(tri_emitter[order], kind="stable")]
        n = len(scene.area_emitters)
        self.tris = order
        self.tri_area = scene.tri_area[order].astype(np.float64)
        self.cum = np.cumsum(self.tri_area)
        owner = tri_emitter[order]
        self.area = np.bincount(owner, weights=self.tri_area, minlength=n)
        self.first = np.searchsorted(owner, np.arange(n), side="left")
        self.last = np.searchsorted(owner, np.arange(n), side="right") - 1
        self.start = self.cum[self.first] - self.tri_area[self.first]
        self.scene = scene

    def sample_points(self, e, u: np.ndarray):
        """Points uniform in area on the emitters e (m,) (or one emitter, an int, for every ray):
        (y, shading normal n_y, geometric normal ng_y, float32 error bound of y), each (3, m).

        u (2, m): u₀ chooses the triangle in proportion to its area and is then reused, rescaled
        inside the triangle's bin, with u₁ for the point on it.
        """
        target = self.start[e] + u[0].astype(np.float64) * self.area[e]
        k = np.clip(np.searchsorted(self.cum, target, side="right"), self.first[e], self.last[e])
        below = self.cum[k] - self.tri_area[k]
        u0 = np.clip((target - below) / self.tri_area[k], 0.0, 1.0 - 2.0 ** -24)
        b = uniform_triangle_barycentric(np.stack([u0.astype(np.float32), u[1]]))
        tri = self.tris[k]
        sc = self.scene
        # valid triangle ids: the gathers skip numpy's bounds check
        take = lambda a: np.take(a, tri, axis=1, mode="clip")
        p0, e1, e2 = take(sc.tri_p0), take(sc.tri_e1), take(sc.tri_e2)
        y = p0 + e1 * b[1] + e2 * b[2]
        y_error = barycentric_error(p0, e1, e2, b[1], b[2])
        ng_y = take(sc.tri_ng)
        if sc.has_smooth:
            n_y = take(sc.tri_n0) * b[0] + take(sc.tri_n1) * b[1] + take(sc.tri_n2) * b[2]
            n_y /= np.sqrt((n_y * n_y).sum(0))
        else:
            n_y = ng_y
        return y, n_y, ng_y, y_error


@register("emitter", "area")
class AreaEmitter(Emitter):
    """Mitsuba's `area`: a Lambertian emitter attached to a shape.

    It emits the constant radiance L_e from the front face only (the side the shading normal points
    to), as Mitsuba does. Its power is Φ = π·A·L_e (see `renderer.radiometry`). It must stand
    inside a shape (the loader refuses it at the top level). Sampling picks a triangle in
    proportion to its area, then a point uniformly on it: density 1/A per unit area, i.e.
    r²/(A·|cos θ_light|) per steradian at the shading point.

    Parameters:
    - radiance (color, 1.0): L_e in W/(m²·sr); a constant (textures are not supported yet)
    """

    flags = EmitterFlags.SURFACE
    #: attached to a shape, not a light of its own in the scene's list
    attached_to_shape = True

    def __init__(self, radiance, index=None, table=None):
        rad = np.asarray(radiance, np.float32)
        # L_e as a column (3, 1), or one column per ray (3, m) when several emitters are gathered
        self.rad = rad.reshape(3, 1) if rad.size == 3 else rad.reshape(3, -1)
        self.index, self.table = index, table

    @property
    def radiance(self) -> np.ndarray:
        """L_e of a single emitter, (3,)."""
        return self.rad[:, 0]

    def __repr__(self):
        return f"AreaEmitter(radiance={self.radiance.tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.color("radiance", 1.0, mode="emission"))

    def to_mitsuba(self) -> dict:
        return {"type": "area", "radiance": rgb(self.radiance)}

    def bind(self, scene, index):
        self.index = next(i for i, e in enumerate(scene.area_emitters) if e is self)
        self.table = scene.emitter_triangles

    def batch_key(self):
        return ("area",)

    @staticmethod
    def gather(emitters, which):
        rad = np.concatenate([e.rad for e in emitters], 1)
        index = np.array([e.index for e in emitters])
        return AreaEmitter(np.take(rad, which, axis=1), np.take(index, which), emitters[0].table)

    def emitted(self, cos_theta_o: np.ndarray) -> np.ndarray:
        """L_e toward directions with cosine `cos_theta_o` (n,) to the normal: `(3, n)`."""
        # BEGIN EXERCISE ch04.emission
        # one-sided: only directions on the side the normal points to see the emission
        front = cos_theta_o > 0
        return np.where(front, self.rad, np.float32(0)).astype(np.float32)
        # END EXERCISE

    def eval(self, d, n=None):
        # the ray leaves the emitter toward the viewer along −d
        return self.emitted(-(n * d).sum(0))

    def power(self):
        return np.pi * self.table.area[self.index] * self.radiance

    def sample_direction(self, x, u):
        """A point uniform in area on the emitter(s), seen from x (3, m); u (2, m)."""
        t = self.table
        # one emitter: its index as a scalar, so its start, area and range are not gathered per ray
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        y, n_y, ng_y, y_error = t.sample_points(e, u)
        to_light = y - x
        d2 = (to_light * to_light).sum(0)
        dist = np.sqrt(d2)
        # a light point on the shading point itself (adjacent triangles far from the origin)
        # gets direction 0, hence cos θ_light = 0 and density 0: no contribution, no NaN
        wi = to_light / np.maximum(dist, np.float32(1e-30))
        cos_light = -(n_y * wi).sum(0)
        # area density 1/A converted to solid angle: · r² / |cos θ_light|
        # BEGIN EXERCISE ch09.light-sampling
        pdf_area = 1.0 / t.area[e]
        p = (pdf_area * d2 / np.maximum(np.abs(cos_light), 1e-12)).astype(np.float32)
        # END EXERCISE
        Le = self.emitted(cos_light)
        weight = np.where(p > 0, Le / np.maximum(p, np.float32(1e-30)), np.float32(0))
        return DirectionSample(wi.astype(np.float32), dist.astype(np.float32),
                               weight.astype(np.float32), p, np.zeros(x.shape[1], bool),
                               y.astype(np.float32), ng_y, y_error)

    def pdf_direction(self, wi, distance, n_y):
        """Per steradian: r² / (A·|cos θ_light|) for directions wi that hit the emitter."""
        cos_light = np.abs((n_y * wi).sum(0))
        e = np.broadcast_to(np.asarray(self.index), (wi.shape[1],))
        pdf = distance.astype(np.float64) ** 2 / (self.table.area[e] * np.maximum(cos_light, 1e-12))
        return pdf.astype(np.float32)

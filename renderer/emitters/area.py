"""Mitsuba's `area` emitter (chapter 4: the L_e term; chapter 9: sampling a point on it).

Radiance is linear RGB `(3,)` float32 in W/(m²·sr), or a texture of it over the surface's uv.
"""
from __future__ import annotations

import numpy as np

from ..accel import barycentric_error, gamma
from ..frame import dot
from ..registry import register
from ..sampling import uniform_triangle_barycentric
from ..scene.export import rgb
from ..textures.base import ConstantTexture, Texture, texture_to_mitsuba
from .base import (DirectionSample, Emitter, EmitterFlags, EmitterRay, SurfacePoints,
                   surface_points)
from . import solid_angle
from .emitter_shapes import RECTANGLE, EmitterShapes
from .uv_sampling import UVPointSampler, tiles_unit_square, uv_triangles


#: an emitter with at most this many triangles is sampled by comparisons with each bin edge
FEW_TRIANGLES = 8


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
        #: (E,) the areas in float32, gathered per ray where emitters are chosen per ray
        self.area32 = self.area.astype(np.float32)
        self.first = np.searchsorted(owner, np.arange(n), side="left")
        self.last = np.searchsorted(owner, np.arange(n), side="right") - 1
        self.start = self.cum[self.first] - self.tri_area[self.first]
        self.scene = scene
        #: whether any emitting triangle has vertex normals: if none does, a sampled point's
        #: shading normal is its triangle's n_g, as at a hit on a flat triangle
        self.smooth = bool(scene.tri_smooth[order].any())
        #: the rectangles and spheres among the emitters (solid-angle sampling takes them whole)
        self.shapes = EmitterShapes(scene, lambda e: order[self.first[e]:self.last[e] + 1])
        self._parallelograms(scene)

    def _parallelograms(self, scene):
        """The emitters whose points are drawn on their rectangle directly (`parallelogram_points`):
        `parallelogram` (E,) bool, the untextured rectangles of flat triangles with one n_g
        (bit for bit) for both; `all_parallelograms`, every emitter is one; `plane` (15, E)
        float32, per emitter its corner, edges ex and ey, the per-axis error bound of a point on
        it and n_g; `one_normal` (3, 1) the n_g every emitter shares (lights on one ceiling: a
        per-ray gather of 12 rows, not 15), else None; `plane_tris` (2, E) the scene triangles
        of its two halves."""
        sh, n = self.shapes, self.area.size
        tris = sh.rect_tris
        table = scene.tri_hit_table
        untextured = np.array([getattr(e, "texture", None) is None for e in scene.area_emitters],
                              bool)
        flat = ~(scene.tri_smooth[tris[0]] | scene.tri_smooth[tris[1]])
        one_normal = (table[9:12, tris[0]] == table[9:12, tris[1]]).all(0)
        self.parallelogram = (sh.kind == RECTANGLE) & untextured & flat & one_normal
        self.all_parallelograms = n > 0 and bool(self.parallelogram.all())
        corner, ex, ey = (a.astype(np.float32) for a in (sh.corner, sh.ex, sh.ey))
        # |error| of y = corner + s·ex + t·ey in float32 for s, t in [0, 1]: the roundings of the
        # sum (γ₇ of its terms, as `barycentric_error`), of the stored edges, and the distance of
        # the second half from the mesh's second triangle: y − y_true = (s + t − 1)·(a + c − b − d)
        # there, with corner b, far corner d and a + c = 2b + ex + ey (`EmitterShapes`),
        # s + t − 1 in [0, 1]
        bound = float(gamma(7)) * (np.abs(sh.corner) + np.abs(sh.ex) + np.abs(sh.ey))
        bound += np.abs(ex - sh.ex) + np.abs(ey - sh.ey)
        bound += np.abs(sh.corner + sh.ex + sh.ey - sh.far)
        error = np.nextafter(bound.astype(np.float32), np.float32(np.inf))
        ng = table[9:12, tris[0]]
        self.plane = np.concatenate([corner, ex, ey, error, ng]).astype(np.float32)
        self.plane_tris = tris
        self.one_normal = ng[:, :1].copy() if n and (ng == ng[:, :1]).all() else None

    def parallelogram_points(self, e, u: np.ndarray):
        """Points uniform in area on the rectangles e (m,) (or one, an int, for every ray), as
        `sample_points` returns them: y = corner + u₀·ex + u₁·ey, density 1/A, the same as a
        triangle chosen by area and a point uniform on it; no choice of a triangle, no
        barycentrics and no gather from the scene's triangle table. The point lies on the
        first triangle where u₀ + u₁ ≤ 1, else on the second."""
        m = u.shape[1]
        if np.ndim(e) == 0:
            corner, ex, ey, error, ng = np.split(self.plane[:, e:e + 1], 5)
            tri0, tri1 = self.plane_tris[:, e]
        elif self.one_normal is not None:
            corner, ex, ey, error = np.split(np.take(self.plane[:12], e, axis=1, mode="clip"), 4)
            ng = self.one_normal
            tri0, tri1 = np.take(self.plane_tris, e, axis=1, mode="clip")
        else:
            corner, ex, ey, error, ng = np.split(np.take(self.plane, e, axis=1, mode="clip"), 5)
            tri0, tri1 = np.take(self.plane_tris, e, axis=1, mode="clip")
        y = ex * u[0]
        y += corner
        y += ey * u[1]
        # one column for every ray, made whole (the light sample's rays are gathered later)
        if error.shape[1] != m:
            error = np.repeat(error, m, axis=1)
        if ng.shape[1] != m:
            ng = np.repeat(ng, m, axis=1)
        prim = np.where(u[0] + u[1] > 1, tri1, tri0)
        return y, ng, ng, error, SurfacePoints(prim)

    def sample_points(self, e, u: np.ndarray):
        """Points uniform in area on the emitters e (m,) (or one emitter, an int, for every ray):
        (y, shading normal n_y, geometric normal ng_y, float32 error bound of y), each (3, m),
        and the points' `SurfacePoints` (see `points_on`).

        u (2, m): u₀ chooses the triangle in proportion to its area and is then reused, rescaled
        inside the triangle's bin, with u₁ for the point on it. A rectangle (`parallelogram`)
        takes its point directly, (u₀, u₁) along its edges (`parallelogram_points`), when the
        scene builds no uv.
        """
        if (self.all_parallelograms if np.ndim(e) else self.parallelogram[e]) and \
                not getattr(self.scene, "needs_uv", False):
            return self.parallelogram_points(e, u)
        k, u0 = self.choose_triangles(e, u)
        pair = np.empty((2, u.shape[1]), np.float32)
        pair[0], pair[1] = u0, u[1]
        b = uniform_triangle_barycentric(pair)
        return self.points_on(self.tris[k], b)

    def choose_triangles(self, e, u: np.ndarray):
        """Triangles of the emitters e chosen in proportion to their area with u₀ = u[0] (m,):
        (k (m,) positions into `tris`, u₀ rescaled to [0, 1) inside the chosen triangle's bin,
        float64, free to be used again)."""
        # per-ray gathers skip numpy's bounds check (valid ids)
        at = (lambda a: a[e]) if np.ndim(e) == 0 else (lambda a: np.take(a, e, mode="clip"))
        # the target on the running sum of areas: start + u₀·A, in place
        target = u[0].astype(np.float64)
        target *= at(self.area)
        target += at(self.start)
        if np.ndim(e) == 0 and self.last[e] - self.first[e] < FEW_TRIANGLES:
            # one emitter of a few triangles (a rectangle has two): count the bin edges at or
            # below the target, one comparison per edge, instead of a binary search per ray;
            # the same k as the clipped search (NaN targets included: they go to the last)
            k = np.full(target.shape, self.last[e], np.intp)
            for edge in self.cum[self.first[e]:self.last[e]]:
                k -= target < edge
        elif np.ndim(e) and self.most_edges() < FEW_TRIANGLES:
            # emitters per ray, each of a few triangles (many small lights): the same count of
            # the edges above the target, each edge gathered per ray from a table padded with
            # -inf (no target is below it)
            k = np.take(self.last, e, mode="clip")
            for row in self.edge_rows():
                k -= target < np.take(row, e, mode="clip")
        else:
            k = np.clip(np.searchsorted(self.cum, target, side="right"), self.first[e], self.last[e])
        tri_area = np.take(self.tri_area, k, mode="clip")
        # u₀ rescaled inside the chosen bin, (target − below)/A_k clamped to [0, 1 − 2⁻²⁴], in
        # place
        u0 = np.take(self.cum, k, mode="clip")
        u0 -= tri_area
        np.subtract(target, u0, out=u0)
        u0 /= tri_area
        np.clip(u0, 0.0, 1.0 - 2.0 ** -24, out=u0)
        return k, u0

    def most_edges(self) -> int:
        """The most inner bin edges of any emitter (its triangles less one)."""
        return int((self.last - self.first).max(initial=0))

    def edge_rows(self) -> np.ndarray:
        """(J, E) float64: row j holds each emitter's inner bin edge j, cum[first + j] for
        j < last − first, and -inf past its last (J = `most_edges`). Built on first use."""
        rows = getattr(self, "_edge_rows", None)
        if rows is None:
            j = np.arange(self.most_edges())[:, None]
            inner = j < (self.last - self.first)[None]
            at = np.where(inner, self.first[None] + j, 0)
            rows = self._edge_rows = np.where(inner, self.cum[at], -np.inf)
        return rows

    def points_on(self, tri: np.ndarray, b: np.ndarray):
        """The points of triangles tri (m,) (scene triangle ids) with barycentrics b (3, m)
        float32: (y, shading normal n_y, geometric normal ng_y, float32 error bound of y, and
        `SurfacePoints`: their triangles, and their uv and mesh attributes when the scene
        builds uv)."""
        sc = self.scene
        # valid triangle ids: the gathers skip numpy's bounds check
        take = lambda a: np.take(a, tri, axis=1, mode="clip")
        # the first vertex, edges and geometric normal in one gather from the first twelve rows
        # of the scene's triangle table (`Scene.tri_hit_table`), as a hit gathers them
        p0, e1, e2, ng_y = np.split(take(sc.tri_hit_table[:12]), 4)
        y = p0 + e1 * b[1]
        y += e2 * b[2]
        y_error = barycentric_error(p0, e1, e2, b[1], b[2])
        if self.smooth:
            n_y = take(sc.tri_n0) * b[0] + take(sc.tri_n1) * b[1] + take(sc.tri_n2) * b[2]
            n_y /= np.sqrt((n_y * n_y).sum(0))
        else:
            n_y = ng_y
        return y, n_y, ng_y, y_error, surface_points(sc, tri, b[1], b[2], y)


@register("emitter", "area")
class AreaEmitter(Emitter):
    """Mitsuba's `area`: a Lambertian emitter attached to a shape.

    It emits the radiance L_e from the front face only (the side the shading normal points to),
    as Mitsuba does. Its power is Φ = π·A·L_e (see `renderer.radiometry`). It must stand inside
    a shape (the loader refuses it at the top level). Sampling picks a triangle in proportion to
    its area, then a point uniformly on it: density 1/A per unit area, i.e.
    r²/(A·|cos θ_light|) per steradian at the shading point.

    A textured radiance (bitmap, checkerboard, mesh_attribute, ...) is looked up at the uv of
    the point (the hit's, or the sampled point's). Its points are then drawn as Mitsuba does,
    by the texture (`uv_sampling`: uv from `Texture.sample_position`, a bitmap's in proportion
    to its luminance, mapped onto the surface: density p_uv / |∂p/∂u × ∂p/∂v| per unit area),
    when the shape's uv triangles tile the unit square once (rectangles, meshes with such an
    atlas); on other shapes (sphere, disk, cylinder, cube — whose tessellations' corner uv
    wrap at seams or share the square — and meshes without such uv) uniformly by area, with
    the texture evaluated at the point (Mitsuba samples through the uv map there too, which
    misses or double-counts parts of those surfaces). Its power (for light selection) is
    π·Σ A_k·L_e(uv at the centre of triangle k).

    Parameters:
    - radiance (texture or color, 1.0): L_e in W/(m²·sr)
    """

    flags = EmitterFlags.SURFACE
    #: attached to a shape, not a light of its own in the scene's list
    attached_to_shape = True
    #: the radiance texture (None: the constant `rad`), and its uv-space point sampler (None:
    #: points are drawn by area)
    texture = None
    uv_sampler = None

    def __init__(self, radiance, index=None, table=None):
        if isinstance(radiance, Texture) and not isinstance(radiance, ConstantTexture):
            # L_e = (front side) × texture(uv): `rad` is the unit column the front test keeps
            self.texture = radiance
            self.flags = EmitterFlags.SURFACE | EmitterFlags.SPATIALLY_VARYING
            radiance = 1.0
        elif isinstance(radiance, ConstantTexture):
            radiance = radiance.value
        rad = np.broadcast_to(np.asarray(radiance, np.float32), (3,)) \
            if np.size(radiance) == 1 else np.asarray(radiance, np.float32)
        # L_e as a column (3, 1), or one column per ray (3, m) when several emitters are gathered
        self.rad = rad.reshape(3, 1) if rad.size == 3 else rad.reshape(3, -1)
        self.index, self.table = index, table

    @property
    def radiance(self) -> np.ndarray:
        """L_e of a single emitter, (3,)."""
        return self.rad[:, 0]

    def __repr__(self):
        if self.texture is not None:
            return f"AreaEmitter(radiance={self.texture!r})"
        return f"AreaEmitter(radiance={self.radiance.tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.texture("radiance", 1.0, mode="emission"))

    def to_mitsuba(self) -> dict:
        if self.texture is not None:
            return {"type": "area", "radiance": texture_to_mitsuba(self.texture)}
        return {"type": "area", "radiance": rgb(self.radiance)}

    def bind(self, scene, index):
        # the area emitters come first in `Scene.emitters`: its index is also the one into
        # `scene.area_emitters` and the emitter table
        self.index = index
        self.table = scene.emitter_triangles
        if self.texture is None:
            return
        t = self.table
        tris = t.tris[t.first[self.index]:t.last[self.index] + 1]
        corners, affine = uv_triangles(scene, tris)
        self.uv_sampler = UVPointSampler(scene, tris, self.texture) \
            if affine and tiles_unit_square(corners) else None
        # the power light selection weighs by: each triangle's area × L_e at its centre
        third = np.full(tris.size, 1 / 3, np.float32)
        centre = t.points_on(tris, np.stack([third] * 3))
        Le = self.texture.eval(centre[4]).astype(np.float64)
        self._textured_power = np.pi * (Le * scene.tri_area[tris]).sum(1)

    def radiance_at(self, at: SurfacePoints | None) -> np.ndarray:
        """The texture's L_e (3, m) at the surface points `at` (1 for a constant radiance, which
        `emitted` applies)."""
        if self.texture is None:
            return np.float32(1)
        if at is None or at.uv is None:
            raise ValueError(f"{self!r} varies over the surface: its hits need uv (SurfacePoints)")
        return self.texture.eval(at)

    def batch_key(self):
        # a textured emitter is served alone: its texture is not a per-ray column
        return ("area",) if self.texture is None else ("area", id(self))

    @staticmethod
    def gather(emitters, which):
        if emitters[0].texture is not None:
            return emitters[0]
        # the group's radiances and indices side by side, stacked again only when the list, an
        # emitter's radiance array or its index (`bind`) is not the one stacked
        key = [(e, e.rad, e.index) for e in emitters]
        stacked = getattr(emitters[0], "_stacked", None)
        if stacked is None or len(stacked[0]) != len(key) or not all(
                a is b and r is s and i == j for (a, r, i), (b, s, j) in zip(key, stacked[0])):
            index = np.array([e.index for e in emitters])
            # emitter k of the group has index k (every area emitter in one group, in order):
            # the per-ray positions are the indices, no gather
            stacked = (key, np.concatenate([e.rad for e in emitters], 1), index,
                       np.array_equal(index, np.arange(index.size)))
            emitters[0]._stacked = stacked
        _, rad, index, identity = stacked
        return AreaEmitter(np.take(rad, which, axis=1, mode="clip"),
                           which if identity else np.take(index, which, mode="clip"),
                           emitters[0].table)

    def emitted(self, cos_theta_o: np.ndarray) -> np.ndarray:
        """L_e toward directions with cosine `cos_theta_o` (n,) to the normal: `(3, n)`."""
        # BEGIN EXERCISE ch04.emission
        # one-sided: only directions on the side the normal points to see the emission
        front = cos_theta_o > 0
        # L_e times the indicator of the front side (L_e is finite and non-negative: the product
        # is L_e or 0, as a np.where would give, at a tenth of its cost over (3, n))
        return self.rad * front.astype(np.float32)
        # END EXERCISE

    def eval(self, d, n=None, at=None):
        # the ray leaves the emitter toward the viewer along −d
        Le = self.emitted(-dot(n, d))
        return Le if self.texture is None else (Le * self.radiance_at(at)).astype(np.float32)

    def power(self):
        if self.texture is not None:
            return self._textured_power.astype(np.float32)
        return np.pi * self.table.area[self.index] * self.radiance

    def sample_direction(self, x, u):
        """A point uniform in area on the emitter(s), seen from x (3, m); u (2, m). A textured
        emitter whose uv tiles the square draws it by its texture instead (`uv_sampling`):
        density p_uv·A_uv,k/A_k per unit area, at the point's own uv (the one `pdf_direction`
        sees when a ray hits it)."""
        t = self.table
        # one emitter: its index as a scalar, so its start, area and range are not gathered per ray
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        y, n_y, ng_y, y_error, inv_density, at = self.sample_position(
            u, density=self.uv_sampler is not None)
        to_light = y - x
        d2 = dot(to_light, to_light)
        dist = np.sqrt(d2)
        # a light point on the shading point itself (adjacent triangles far from the origin)
        # gets direction 0, hence cos θ_light = 0 and density 0: no contribution, no NaN
        # the direction in the difference's own array (the same quotients, no new (3, m))
        wi = np.divide(to_light, np.maximum(dist, np.float32(1e-30)), out=to_light)
        cos_light = -dot(n_y, wi)
        # area density 1/A converted to solid angle: · r² / |cos θ_light| (in float32, as the
        # other per-ray values: 1/A is rounded to float32 once)
        # BEGIN EXERCISE ch09.light-sampling
        pdf_area = np.float32(1.0 / t.area[e])
        p = (pdf_area * d2 / np.maximum(np.abs(cos_light), 1e-12)).astype(np.float32)
        # END EXERCISE
        if self.uv_sampler is not None:
            # drawn by the texture: its density per unit area at the point
            pdf_area = np.where(inv_density > 0, 1.0 / np.maximum(inv_density, 1e-30), 0.0)
            p = (pdf_area * d2 / np.maximum(np.abs(cos_light), 1e-12)).astype(np.float32)
        Le = self.emitted(cos_light)
        if self.texture is not None:
            Le = Le * self.radiance_at(at)
        # L_e / p in L_e's own array where it is a new (3, m) one (as `emitted` and the
        # texture's product give it)
        own = Le.shape == (3, x.shape[1]) and Le.flags.writeable and Le.flags.owndata
        weight = np.divide(Le, np.maximum(p, np.float32(1e-30)), out=Le if own else None)
        # no density, no weight: zeroed in place, a few lanes (faster than a (3, m) np.where)
        no_density = ~(p > 0)
        if no_density.any():
            weight[:, no_density] = 0
        f32 = lambda a: a.astype(np.float32, copy=False)
        return DirectionSample(f32(wi), f32(dist), f32(weight), p, np.zeros(x.shape[1], bool),
                               f32(y), ng_y, y_error, at)

    def sample_position(self, u, density: bool = True):
        """Points on the emitter(s) for u (2, m), drawn as `sample_direction` draws them (by
        area, or by the texture): (y, shading normal n_y, geometric normal ng_y, float32 error
        bound of y, each (3, m); A (m,), one over the density per unit area (1/A drawn by
        area; 0 where a texture-drawn uv fell between the uv triangles); the `SurfacePoints`).
        density=False (`sample_direction` by area, which divides by the area itself) gives
        None for A."""
        t = self.table
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        if self.uv_sampler is None:
            y, n_y, ng_y, y_error, at = t.sample_points(e, u)
            if not density:
                area = None
            elif np.ndim(e) == 0:
                area = np.broadcast_to(t.area32[e], (u.shape[1],))
            else:
                area = np.take(t.area32, e, mode="clip")
        else:
            tri, b, drawn = self.uv_sampler.sample(u)
            y, n_y, ng_y, y_error, at = t.points_on(tri, b)
            # the density at the point's own uv, the one `pdf_direction` sees when a ray hits it
            # (0 where the uv fell between the uv triangles: float rounding on an edge)
            pdf = np.where(drawn > 0, self.uv_sampler.pdf_area(at.prim, at.uv), 0.0)
            area = np.where(pdf > 0, 1.0 / np.maximum(pdf, 1e-300), 0.0).astype(np.float32)
        return y.astype(np.float32, copy=False), n_y, ng_y, y_error, area, at

    def sample_ray(self, u_pos, u_dir):
        """A point uniform in area (u_pos; by the texture where `sample_position` draws so), then
        a cosine-weighted direction around its normal (u_dir): density (1/A)·(cos θ/π), so the
        weight L_e·cos θ / density is L_e·π·A (A one over the point's density per unit area)."""
        from ..frame import coordinate_system, to_world
        from ..sampling import cosine_hemisphere

        y, n_y, ng_y, y_error, area, at = self.sample_position(u_pos)
        local, _ = cosine_hemisphere(u_dir)
        s, t = coordinate_system(n_y)
        d = to_world(local, s, t, n_y).astype(np.float32)
        weight = self.rad * (np.float32(np.pi) * area) * self.radiance_at(at)
        return EmitterRay(y, d, weight.astype(np.float32), ng_y, y_error)

    def sample_direction_solid_angle(self, x, u):
        """A direction uniform in the solid angle of the emitter, or of one of its triangles,
        seen from x (3, m); u (2, m) (`solid_angle`): a rectangle by its spherical rectangle
        (density 1/S), a sphere by the cone it subtends (1/(2π(1 − cos θ_max))), any other
        mesh a triangle by area and then its spherical triangle ((A_k/A)/Ω_k); by area where
        the construction would be inaccurate or no better (`emitter_shapes`): those rays go
        to `sample_direction` itself.
        """
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        if self.uv_sampler is not None:
            return self._sample_solid_angle(x, u)
        by_area = solid_angle.drawn_by_area(self.table, e, x)
        if not by_area.any():
            return self._sample_solid_angle(x, u)
        if by_area.all():
            return self.sample_direction(x, u)
        # some rays of each: the few drawn by solid angle replace the area samples of all
        # (when most are far, as in the Cornell box), or each part is drawn its own way
        solid = np.flatnonzero(~by_area)
        if 2 * solid.size <= x.shape[1]:
            parts, out = [(solid, AreaEmitter._sample_solid_angle)], self.sample_direction(x, u)
        else:
            m = x.shape[1]
            parts = [(np.flatnonzero(by_area), AreaEmitter.sample_direction),
                     (solid, AreaEmitter._sample_solid_angle)]
            z3 = lambda: np.zeros((3, m), np.float32)
            out = DirectionSample(z3(), np.zeros(m, np.float32), z3(), np.zeros(m, np.float32),
                                  np.zeros(m, bool), z3(), z3(), z3())
        for rays, method in parts:
            part = method(self._subset(rays), x[:, rays], u[:, rays])
            for k in ("wi", "distance", "weight", "pdf", "point", "ng", "point_error"):
                getattr(out, k)[..., rays] = getattr(part, k)
        out.at = None
        return out

    def _subset(self, rays):
        """This (gathered) emitter for the rays `rays` only."""
        if np.ndim(self.index) == 0:
            return self
        rad = self.rad if self.rad.shape[1] == 1 else self.rad[:, rays]
        return AreaEmitter(rad, self.index[rays], self.table)

    def _sample_solid_angle(self, x, u):
        """`sample_direction_solid_angle` for every ray (its rules' area fallback inside)."""
        t = self.table
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        tri, b, p_solid, carries, entry = solid_angle.sample(t, e, x, u)
        y, n_y, ng_y, y_error, at = t.points_on(tri, b.astype(np.float32))
        if entry is not None:
            # a sphere's direction that met no triangle: its entry point into the true sphere
            y = np.where(np.isnan(entry), y, entry)
            x = x.astype(np.float64)
        to_light = y - x
        d2 = (to_light * to_light).sum(0)
        r = np.sqrt(d2)
        wi = to_light / np.maximum(r, 1e-30)
        cos_light = -(n_y * wi).sum(0)
        pdf_area = d2 / (t.area[e] * np.maximum(np.abs(cos_light), 1e-12))
        p = np.where(p_solid > 0, p_solid, pdf_area).astype(np.float32)
        Le = self.emitted(cos_light) * self.radiance_at(at)
        weight = np.where(carries & (p > 0), Le / np.maximum(p, np.float32(1e-30)), np.float32(0))
        return DirectionSample(wi.astype(np.float32), r.astype(np.float32),
                               weight.astype(np.float32), p, np.zeros(x.shape[1], bool),
                               y.astype(np.float32), ng_y, y_error, at)

    def pdf_direction_solid_angle(self, x, y, n_y, prim):
        """Per steradian, the density of `sample_direction_solid_angle` from points x (3, m) for
        the directions that hit the emitter at y (3, m) (normal n_y) on triangles prim (m,)."""
        e = self.index if np.ndim(self.index) == 0 else np.asarray(self.index)
        return solid_angle.pdf(self.table, e, x, y, n_y, prim).astype(np.float32)

    def pdf_direction(self, wi, distance, n_y, at=None):
        """Per steradian: r² / (A·|cos θ_light|) for directions wi that hit the emitter (the
        texture's density instead of 1/A when points are drawn by it: needs `at`)."""
        cos_light = np.abs((n_y * wi).sum(0))
        if self.uv_sampler is not None:
            if at is None or at.uv is None:
                raise ValueError(f"{self!r} draws its points by its texture: its density needs "
                                 "the hits' uv (SurfacePoints)")
            pdf_area = self.uv_sampler.pdf_area(at.prim, at.uv)
            return (pdf_area * distance.astype(np.float64) ** 2
                    / np.maximum(cos_light, 1e-12)).astype(np.float32)
        e = np.broadcast_to(np.asarray(self.index), (wi.shape[1],))
        pdf = distance.astype(np.float64) ** 2 / (self.table.area[e] * np.maximum(cos_light, 1e-12))
        return pdf.astype(np.float32)

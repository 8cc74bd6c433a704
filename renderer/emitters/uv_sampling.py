"""Points on a textured area emitter drawn through its texture: uv first, then the surface.

Mitsuba samples an area emitter whose radiance varies over the surface by the texture
(`Texture.sample_position`: a bitmap in proportion to its luminance, other textures uniformly
in uv) and maps the uv onto the shape through its parameterisation, so that the density per
unit area is p_uv(uv) / |∂p/∂u × ∂p/∂v|. We do the same on the emitter's triangles: the uv of
a point on triangle k is the interpolation of its corners' uv, so the map uv → point is affine
on each triangle and |∂p/∂u × ∂p/∂v| = A_k / A_uv,k (its area over its area in uv). The
triangle holding a sampled uv is found by a ray cast into the uv triangles laid in the plane
z = 0, and the point on the emitter has the same barycentrics.

This is exact only when the emitter's uv triangles tile the unit square once (every uv ∈ [0, 1)²
belongs to exactly one triangle): `tiles_unit_square` checks it (corners inside the square,
one orientation, areas summing to 1). Mitsuba samples through the uv map on every shape; where
the map does not tile the square (a cube's six faces share it, a mesh without uv has every
triangle on the same corner triangle) that misses or double-counts parts of the surface, and
`AreaEmitter` samples by area instead (see its docstring).
"""
from __future__ import annotations

import numpy as np

#: how far the uv areas' sum may stray from 1, and corners from the square, for a tiling
TILING_TOLERANCE = 1e-4


def uv_triangles(scene, tris: np.ndarray):
    """The corner uv (3, k, 2) float64 of the scene triangles tris (k,): the uv a hit at each
    corner has (the mesh's vertex uv, or the shape's parameterisation there), and whether
    the uv of every point of those triangles is the interpolation of its corners' (True for
    meshes with vertex uv and for the rectangle, not for curved parameterisations)."""
    from ..interaction import texture_coordinates

    k = tris.size
    p0, e1, e2 = (np.take(a, tris, axis=1) for a in (scene.tri_p0, scene.tri_e1, scene.tri_e2))
    zero, one = np.zeros(k, np.float32), np.ones(k, np.float32)
    corners = np.stack([texture_coordinates(scene, tris, zero + b1, zero + b2,
                                            p0 + e1 * b1 + e2 * b2).T.astype(np.float64)
                        for b1, b2 in ((0, 0), (1, 0), (0, 1))])
    # affine check: the uv at the centre of each triangle is the mean of its corners'
    third = one / 3
    mid = texture_coordinates(scene, tris, third, third, p0 + (e1 + e2) * third).T
    affine = bool(np.allclose(mid, corners.mean(0), atol=1e-5))
    return corners, affine


def signed_uv_areas(corners: np.ndarray) -> np.ndarray:
    """Signed areas (k,) in uv of triangles with corners (3, k, 2)."""
    d1, d2 = corners[1] - corners[0], corners[2] - corners[0]
    return 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])


def tiles_unit_square(corners: np.ndarray) -> bool:
    """True when triangles with uv corners (3, k, 2) cover [0, 1]² once.

    The conditions: every corner inside the square; all triangles of one orientation; each
    directed uv edge used once, and an edge without its reverse (a boundary edge) lying on the
    square's border; the areas summing to 1. The uv triangles then form a consistently
    oriented sheet whose border is the square's, of area 1: a single cover of the square.
    """
    k = corners.shape[1]
    if k == 0 or np.any(corners < -TILING_TOLERANCE) or np.any(corners > 1 + TILING_TOLERANCE):
        return False
    a = signed_uv_areas(corners)
    if not (np.all(a > 0) or np.all(a < 0)) or abs(np.abs(a).sum() - 1.0) > TILING_TOLERANCE:
        return False
    # corners welded by their uv (to 2⁻²⁰), edges as (from, to) pairs of welded corners
    q = np.round(corners * 2.0 ** 20).astype(np.int64)
    _, ids = np.unique(q.reshape(-1, 2), axis=0, return_inverse=True)
    ids = ids.reshape(3, k)
    edges = np.concatenate([np.stack([ids[i], ids[(i + 1) % 3]], 1) for i in range(3)])
    if len(np.unique(edges, axis=0)) != len(edges):
        return False
    key = lambda e: e[:, 0] * (3 * k + 1) + e[:, 1]
    boundary = ~np.isin(key(edges), key(edges[:, ::-1]))
    starts = np.concatenate([corners[i] for i in range(3)])
    stops = np.concatenate([corners[(i + 1) % 3] for i in range(3)])
    on_border = lambda p: (np.abs(p) < TILING_TOLERANCE) | (np.abs(p - 1) < TILING_TOLERANCE)
    # a border edge keeps one coordinate at 0 or 1 along its whole length
    same_side = (on_border(starts[:, 0]) & on_border(stops[:, 0])
                 & (np.abs(starts[:, 0] - stops[:, 0]) < TILING_TOLERANCE)) | \
                (on_border(starts[:, 1]) & on_border(stops[:, 1])
                 & (np.abs(starts[:, 1] - stops[:, 1]) < TILING_TOLERANCE))
    return bool(np.all(same_side[boundary]))


class UVPointSampler:
    """Points of one area emitter drawn by its radiance texture through its uv triangles.

    tris: (k,) the emitter's scene triangles, sorted; texture: the emitter's radiance.
    """

    def __init__(self, scene, tris: np.ndarray, texture):
        from ..accel import Accel

        self.scene, self.texture = scene, texture
        self.tris = np.asarray(tris)
        corners, _ = uv_triangles(scene, self.tris)
        area_uv = np.abs(signed_uv_areas(corners))
        area = scene.tri_area[self.tris].astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            # |∂p/∂u × ∂p/∂v|⁻¹ on each triangle: uv area per unit of surface area
            self.uv_per_area = np.where(area > 0, area_uv / area, 0.0)
        vertices = np.zeros((3 * self.tris.size, 3), np.float32)
        vertices[:, :2] = corners.transpose(1, 0, 2).reshape(-1, 2)
        faces = np.arange(3 * self.tris.size, dtype=np.int32).reshape(-1, 3)
        self._uv_accel = Accel(vertices, faces)

    def sample(self, u: np.ndarray):
        """(scene triangles (m,), barycentrics (3, m) float32, density (m,) float64 per unit
        area) for uniform numbers u (2, m); density 0 where the uv fell between triangles."""
        uv, p_uv = self.texture.sample_position(u)
        m = uv.shape[1]
        origins = np.zeros((3, m), np.float32)
        origins[:2], origins[2] = uv, 1.0
        down = np.zeros((3, m), np.float32)
        down[2] = -1.0
        hit = self._uv_accel.intersect(origins, down)
        local = np.where(hit.valid, hit.prim, 0)
        b = np.stack([1 - hit.u - hit.v, hit.u, hit.v]).astype(np.float32)
        pdf = np.where(hit.valid, p_uv.astype(np.float64) * self.uv_per_area[local], 0.0)
        return self.tris[local], b, pdf

    def pdf_area(self, prim: np.ndarray, uv: np.ndarray) -> np.ndarray:
        """The density (m,) float64 per unit area of `sample` at points with uv (2, m) on the
        emitter's triangles prim (m,)."""
        local = np.clip(np.searchsorted(self.tris, prim), 0, self.tris.size - 1)
        return self.texture.pdf_position(uv).astype(np.float64) * self.uv_per_area[local]

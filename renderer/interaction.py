"""What an integrator needs to know about the surface point a ray hit."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .accel import barycentric_error, surface_offset
from .frame import coordinate_system


@dataclass
class SurfaceInteraction:
    """Hit points of m rays (the ones that hit something).

    p: (3, m) position; p_error: (3, m) per-axis absolute float32 error bound of p (what ray
    offsets must clear); ng: (3, m) unit geometric normal (front side of the triangle);
    n, s, t: (3, m) the shading frame (n is the interpolated vertex normal on smooth meshes);
    prim: (m,) triangle index; material: (m,) BSDF index; emitter: (m,) area-emitter index or -1;
    distance: (m,) distance from the ray origin; p_offset: (m,) how far rays leaving p step
    off the surface along ±ng, |ng|·p_error (`accel.spawn_origin`; None: worked out there);
    uv: (2, m) texture coordinates (None when no BSDF of the scene reads a texture); dp_du, dp_dv: (3, m) world-space surface tangents
    ∂p/∂u, ∂p/∂v (None unless a BSDF reads them: bump and normal maps); bary: (2, m) the
    hits' barycentrics and attribute_tables the scene's `mesh_attributes`, when its meshes carry
    attributes (for `mesh_attribute` textures). bsdf_batches caches the material groups of
    these hits: a subset of the hits is a new interaction (volpath's `take_interaction`).
    """

    p: np.ndarray
    p_error: np.ndarray
    ng: np.ndarray
    n: np.ndarray
    s: np.ndarray
    t: np.ndarray
    prim: np.ndarray
    material: np.ndarray
    emitter: np.ndarray
    distance: np.ndarray
    p_offset: np.ndarray | None = None
    uv: np.ndarray | None = None
    dp_du: np.ndarray | None = None
    dp_dv: np.ndarray | None = None
    bary: np.ndarray | None = None
    attribute_tables: dict | None = None
    #: the (rays, bsdf) of each material group among these hits, once worked out
    #: (`integrators.dispatch.bsdf_batches`)
    bsdf_batches: list | None = None


def surface_interaction(scene, prim: np.ndarray, u: np.ndarray, v: np.ndarray,
                        distance: np.ndarray) -> SurfaceInteraction:
    """Reconstruct hit points from triangle ids and barycentrics (more precise than o + t·d)."""
    # Embree's ids are valid triangles: the gathers skip numpy's bounds check (mode "clip"),
    # which with intp indices halves their cost
    prim = prim.astype(np.intp, copy=False)
    take = lambda a: np.take(a, prim, axis=1, mode="clip")
    # the hit triangles' first vertex, edges and flat frame, gathered in one call from the rows
    # of the scene's table (about three times faster than six gathers); views of its rows, as
    # np.split makes them, without its per-call cost
    rows = take(scene.tri_hit_table)
    p0, e1, e2, ng, s, t = rows[0:3], rows[3:6], rows[6:9], rows[9:12], rows[12:15], rows[15:18]
    # BEGIN EXERCISE ch01.first-hit
    # p = p0 + u·(p1 − p0) + v·(p2 − p0): Embree's barycentrics weight the triangle's two edges
    p = p0 + e1 * u
    p += e2 * v
    # END EXERCISE
    p_error = barycentric_error(p0, e1, e2, u, v)
    # the offset of every ray that leaves p: the BSDF's and the shadow ray's share it
    p_offset = surface_offset(ng, p_error)
    # flat triangles: the shading frame is the geometric one, computed once per triangle
    n = ng
    if scene.has_smooth:
        smooth = np.flatnonzero(np.take(scene.tri_smooth, prim))
        if smooth.size:
            ps, us, vs = prim[smooth], u[smooth], v[smooth]
            ns = (np.take(scene.tri_n0, ps, axis=1) * (1 - us - vs)
                  + np.take(scene.tri_n1, ps, axis=1) * us + np.take(scene.tri_n2, ps, axis=1) * vs)
            ns /= np.sqrt((ns * ns).sum(0))
            n = ng.copy()
            n[:, smooth] = ns
            s[:, smooth], t[:, smooth] = coordinate_system(ns)
    uv = texture_coordinates(scene, prim, u, v, p) if getattr(scene, "needs_uv", False) else None
    dp_du = dp_dv = None
    if getattr(scene, "needs_tangents", False):
        dp_du, dp_dv = surface_tangents(scene, prim, p)
    bary = tables = None
    if getattr(scene, "mesh_attributes", None) and uv is not None:
        bary, tables = np.stack([u, v]).astype(np.float32), scene.mesh_attributes
    return SurfaceInteraction(p, p_error, ng, n, s, t, prim,
                              np.take(scene.tri_material, prim, mode="clip"),
                              np.take(scene.tri_emitter, prim, mode="clip"),
                              distance, p_offset, uv, dp_du, dp_dv, bary, tables)


def texture_coordinates(scene, prim: np.ndarray, u: np.ndarray, v: np.ndarray, p: np.ndarray):
    """uv (2, m) float32 of hits on triangles prim with barycentrics (u, v) at points p (3, m):
    the corners' uv interpolated, then, on shapes with an exact parameterisation, that
    parameterisation at the hit point taken back to object space."""
    take = lambda a: np.take(a, prim, axis=1)
    uv = take(scene.tri_uv0) * (1 - u - v) + take(scene.tri_uv1) * u + take(scene.tri_uv2) * v
    for lo, hi, uv_map, to_object, _ in scene.uv_maps:
        on = np.flatnonzero((prim >= lo) & (prim < hi))
        if on.size:
            q = to_object[:3, :3] @ p[:, on].astype(np.float64) + to_object[:3, 3:]
            uv[:, on] = uv_map(q)
    return uv.astype(np.float32)


def surface_tangents(scene, prim: np.ndarray, p: np.ndarray):
    """∂p/∂u, ∂p/∂v (3, m) float32 in world space at hits on triangles prim at points p: the
    triangle's (`Scene.tri_dp_du/dv`), or, on shapes with an exact parameterisation, that
    parameterisation's derivatives at the hit point, carried to world space by to_world."""
    dp_du, dp_dv = np.take(scene.tri_dp_du, prim, axis=1), np.take(scene.tri_dp_dv, prim, axis=1)
    for lo, hi, _, to_object, tangents in scene.uv_maps:
        on = np.flatnonzero((prim >= lo) & (prim < hi))
        if on.size:
            q = to_object[:3, :3] @ p[:, on].astype(np.float64) + to_object[:3, 3:]
            to_world = np.linalg.inv(to_object[:3, :3])
            du, dv = tangents(q)
            dp_du[:, on], dp_dv[:, on] = to_world @ du, to_world @ dv
    return dp_du, dp_dv

"""Shading dispatch: "for each group of same-kind plugins, serve its rays in one call".

A scene's BSDFs and emitters are partitioned into groups (`make_groups`): plugins whose
`batch_key()` agree (the Cornell box's three diffuse walls; every area light) form one group,
shaded in one vectorised call with per-ray parameters (`gather`). `each_group(groups, ids)`
yields, for per-ray plugin ids, the rays of each group (an index array, or `slice(None)` when
every ray is in one group, so that no gathering or scattering is needed) and the object to
call. Every loop over materials or emitters in the integrators goes through here.
"""
from __future__ import annotations

import numpy as np

from ..frame import to_local, to_world

__all__ = ["Group", "make_groups", "each_group", "take_rays", "put_rays", "bsdf_batches", "hit_attributes", "sample_bsdfs", "eval_bsdfs",
           "emitter_hits", "emitter_points", "emitted_radiance"]

ALL = slice(None)


class Group:
    """Plugins served together: their indices into the scene's list and how to call them."""

    def __init__(self, members: list[int], objects: list, n_objects: int):
        self.members = np.asarray(members)
        self.objects = [objects[m] for m in members]
        self.is_delta = bool(self.objects[0].is_delta)
        self.in_group = np.zeros(n_objects, bool)
        self.in_group[self.members] = True
        self.position = np.zeros(n_objects, np.int64)
        self.position[self.members] = np.arange(len(members))
        #: every plugin of the list is in this group, in order (a scene of one material kind):
        #: every ray is in it and a ray's id is its position
        self.holds_all = np.array_equal(self.members, np.arange(n_objects))

    def select(self, ids: np.ndarray):
        """For per-ray ids (m,): (the rays of this group: ALL when it holds every ray, else
        their index array, possibly empty; the object to call)."""
        if self.holds_all:
            return ALL, (self.objects[0] if len(self.members) == 1
                         else type(self.objects[0]).gather(self.objects, ids))
        if len(self.members) == 1:
            rays = np.flatnonzero(ids == self.members[0])
            return (ALL if rays.size == ids.size else rays), self.objects[0]
        rays = np.flatnonzero(self.in_group[ids])
        if rays.size == ids.size:
            # every ray in the group (a scene of one material kind): no gather of the ids
            return ALL, type(self.objects[0]).gather(self.objects, self.position[ids])
        # the group's rays and their ids are in range: gathers without numpy's bounds check
        which = np.take(self.position, np.take(ids, rays, mode="clip"), mode="clip")
        return rays, type(self.objects[0]).gather(self.objects, which)


def make_groups(objects: list, apart=None) -> list[Group]:
    """Partition plugins into groups that can be served in one call each (by `batch_key()`).
    apart (len(objects),) bool, optional: the plugins to serve apart from the others of their
    key (the light sampler's sphere emitters, sampled by their cone)."""
    by_key: dict = {}
    groups = []
    for i, obj in enumerate(objects):
        key = obj.batch_key()
        if key is not None and apart is not None:
            key = (key, bool(apart[i]))
        if key is None:
            groups.append([i])
        elif key in by_key:
            by_key[key].append(i)
        else:
            by_key[key] = [i]
            groups.append(by_key[key])
    return [Group(g, objects, len(objects)) for g in groups]


def each_group(groups: list[Group], ids: np.ndarray, skip_delta: bool = False):
    """Yield (rays, object) per group present among the per-ray `ids` (m,).

    `rays` is `slice(None)` when every ray belongs to the group (then no other group is
    yielded), otherwise the index array of its rays. `skip_delta` leaves out the groups whose
    plugins are pure deltas (nothing to evaluate).
    """
    for group in groups:
        if skip_delta and group.is_delta:
            continue
        rays, obj = group.select(ids)
        if rays is ALL:
            yield ALL, obj
            return
        if rays.size:
            yield rays, obj


def take_rays(a: np.ndarray, rays) -> np.ndarray:
    """a[..., rays]: the per-ray values (last axis) of a group's rays, an index array from
    `each_group` (np.take without the bounds check: about five times faster than numpy's
    fancy indexing a[:, rays] of a (3, m) array) or ALL (a itself)."""
    return a if rays is ALL else np.take(a, rays, axis=-1, mode="clip")


def put_rays(out: np.ndarray, rays, values) -> None:
    """out[..., rays] = values for a group's rays (an index array), one row at a time: a
    one-dimensional scatter into each row of a (k, m) array is about twice as fast as numpy's
    scatter along its last axis."""
    if out.ndim == 1:
        out[rays] = values
        return
    values = np.asarray(values)
    if values.ndim != out.ndim or values.shape[0] != out.shape[0]:
        # a scalar or one row for every row (a row of values (k,) per row needs no broadcast)
        values = np.broadcast_to(values, out.shape[:-1] + (len(rays),))
    for row, value in zip(out, values):
        row[rays] = value


# -- BSDFs ---------------------------------------------------------------------------------
def bsdf_batches(scene, si, skip_delta: bool = False):
    """`each_group` over the hits' materials, worked out once per interaction: sampling and
    evaluating the BSDFs of one vertex (and NEE's evaluation) share the rays of each group and
    the gathered per-ray parameters. Returns a list of (rays, bsdf)."""
    return [(rays, b) for rays, b, _ in _batches(scene, si, skip_delta)]


def _batches(scene, si, skip_delta: bool = False):
    """`bsdf_batches` with a third member per group: a dict in which the calls at one vertex
    keep what they took of the same per-ray array (`_taken`)."""
    batches = getattr(si, "bsdf_batches", None)
    if batches is None:
        # each group's object for this vertex (`BSDF.for_vertex`: it may keep the terms of wo
        # that NEE's evaluation and the sample share)
        batches = [(rays, b.for_vertex(), {}) for rays, b in each_group(scene.bsdf_groups, si.material)]
        if hasattr(si, "bsdf_batches"):
            si.bsdf_batches = batches
    return [batch for batch in batches if not (skip_delta and batch[1].is_delta)]


def _taken(kept: dict, name: str, a: np.ndarray, rays) -> np.ndarray:
    """take_rays(a, rays), remembered in a group's dict under `name` while `a` is the same
    array: NEE's evaluation and the BSDF sample of one vertex both take wo of the group's rays."""
    held = kept.get(name)
    if held is None or held[0] is not a:
        held = kept[name] = (a, take_rays(a, rays))
    return held[1]


def hit_attributes(si, rays=ALL):
    """The `HitAttributes` BSDFs may read, for the hits `rays` (indices, a mask or all): the
    UVs, and the tangents and geometric normal in the local shading frame when the interaction
    carries tangents; None when the scene has no textures (then the interaction has no uv)."""
    uv = getattr(si, "uv", None)
    if uv is None:
        return None
    from ..bsdfs.base import HitAttributes

    attributes = None
    if getattr(si, "bary", None) is not None:
        from ..textures.mesh_attribute import MeshAttributes

        attributes = MeshAttributes(si.attribute_tables, si.prim[rays], si.bary[:, rays])
    dp_du = getattr(si, "dp_du", None)
    if dp_du is None:
        return HitAttributes(uv[:, rays], attributes=attributes)
    s, t, n = si.s[:, rays], si.t[:, rays], si.n[:, rays]
    return HitAttributes(uv[:, rays], to_local(dp_du[:, rays], s, t, n),
                         to_local(si.dp_dv[:, rays], s, t, n), to_local(si.ng[:, rays], s, t, n),
                         attributes)


def sample_bsdfs(scene, si, wo_world: np.ndarray, u: np.ndarray, wo_local=None, eta_squared=None):
    """Sample each hit's BSDF, one group of same-kind materials at a time (`Scene.bsdf_groups`).

    u: (3, m) uniform numbers: u[0] chooses the lobe, u[1:3] the direction. wo_local: wo already
    in the local frame, when the caller has it (it is not computed again). eta_squared: (m,)
    float32 or None; when given, each path's running product of η² (for Russian roulette) is
    multiplied in place by the η² of the sampled crossing (1 for reflections).
    Returns (wi_world (3, m), weight (3, m) = f·|cos|/pdf, pdf (m,) per steradian, is_delta (m,)).
    """
    m = si.prim.size
    wo = to_local(wo_world, si.s, si.t, si.n) if wo_local is None else wo_local
    batches = _batches(scene, si)
    if len(batches) != 1 or batches[0][0] is not ALL:
        # several groups: each fills its rays of the whole batch
        wi = np.zeros((3, m), np.float32)
        weight = np.zeros((3, m), np.float32)
        pdf = np.zeros(m, np.float32)
        is_delta = np.zeros(m, bool)
    for rays, bsdf, kept in batches:
        # u's three rows in one gather
        u_rays = take_rays(u, rays)
        s = bsdf.sample(_taken(kept, "wo", wo, rays), u_rays[1:3], u_rays[0], hit_attributes(si, rays))
        if eta_squared is not None and s.eta is not None:
            eta_squared[rays] *= np.square(s.eta)
        if rays is ALL:
            return to_world(s.wi, si.s, si.t, si.n), s.weight, s.pdf, s.is_delta
        put_rays(wi, rays, s.wi)
        put_rays(weight, rays, s.weight)
        pdf[rays], is_delta[rays] = s.pdf, s.is_delta
    return to_world(wi, si.s, si.t, si.n), weight, pdf, is_delta


def eval_bsdfs(scene, si, wo_local: np.ndarray, wi_local: np.ndarray, with_pdf: bool = True):
    """f (3, m) and (with_pdf) the BSDF's sampling pdf (m,) per steradian, per BSDF group
    (with_pdf: both from one `eval_pdf` call per group).

    Delta BSDFs are skipped: their f and pdf are 0 for every pair of directions.
    """
    m = si.prim.size
    batches = _batches(scene, si, skip_delta=True)
    if batches and batches[0][0] is ALL:
        bsdf, hit = batches[0][1], hit_attributes(si)
        if with_pdf:
            return bsdf.eval_pdf(wo_local, wi_local, hit)
        return bsdf.eval(wo_local, wi_local, hit), None
    f = np.zeros((3, m), np.float32)
    pdf = np.zeros(m, np.float32) if with_pdf else None
    for rays, bsdf, kept in batches:
        wo, wi, hit = _taken(kept, "wo", wo_local, rays), take_rays(wi_local, rays), hit_attributes(si, rays)
        if with_pdf:
            # value and density in one call: the microfacet BSDFs share their terms
            f_rays, pdf[rays] = bsdf.eval_pdf(wo, wi, hit)
        else:
            f_rays = bsdf.eval(wo, wi, hit)
        put_rays(f, rays, f_rays)
    return f, pdf


# -- emitters ------------------------------------------------------------------------------
def emitter_hits(scene, si, wo_world: np.ndarray):
    """The hits that landed on an area emitter, and what they emit toward wo.

    Returns (lit (k,) positions into the m hits, L_e (3, k)); emitters are one-sided.
    """
    lit = np.flatnonzero(si.emitter >= 0)
    Le = np.zeros((3, lit.size), np.float32)
    if lit.size == 0:
        return lit, Le
    d = -np.take(wo_world, lit, axis=1)
    n = np.take(si.n, lit, axis=1)
    at = emitter_points(si, lit)
    for rays, emitter in each_group(scene.area_emitter_groups, si.emitter[lit]):
        if rays is ALL:
            return lit, emitter.eval(d, n, at)
        Le[:, rays] = emitter.eval(d[:, rays], n[:, rays], None if at is None else at.take(rays))
    return lit, Le


def emitter_points(si, which):
    """The `SurfacePoints` of the hits `which` (indices) for textured area emitters: their
    triangles, uv and mesh attributes; None when the scene builds no uv (no texture reads
    them)."""
    uv = getattr(si, "uv", None)
    if uv is None:
        return None
    from ..emitters.base import SurfacePoints

    prim = np.take(si.prim, which)
    attributes = None
    if getattr(si, "bary", None) is not None:
        from ..textures.mesh_attribute import MeshAttributes

        attributes = MeshAttributes(si.attribute_tables, prim, np.take(si.bary, which, axis=1))
    return SurfacePoints(prim, np.take(uv, which, axis=1), attributes)


def emitted_radiance(scene, si, wo_world: np.ndarray) -> np.ndarray:
    """L_e(x, ω_o) at every surface hit toward wo (3, m): 0 where the surface does not emit."""
    Le = np.zeros((3, si.prim.size), np.float32)
    lit, Le_lit = emitter_hits(scene, si, wo_world)
    Le[:, lit] = Le_lit
    return Le

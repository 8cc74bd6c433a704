"""The in-memory scene: world-space triangle meshes, materials, lights, camera and settings.

`Scene.build()` flattens every mesh into one triangle soup with per-triangle material and emitter
ids, computes what the scene contains (`SceneFeatures`) and builds the Embree BVH once.
"""
from __future__ import annotations

import threading

from dataclasses import dataclass, field

import numpy as np

from ..bsdfs import BSDF, BSDFFlags
from ..sensors.perspective import PerspectiveCamera
from ..emitters import AreaEmitter, ConstantEmitter
from ..frame import coordinate_system
from .errors import SceneError


@dataclass
class Mesh:
    """One shape after loading, in world space.

    vertices: (V, 3) float32 positions; faces: (F, 3) int32 vertex indices, counter-clockwise
    around the outward (front) normal; normals: (V, 3) float32 unit vertex normals for smooth
    shading, or None for flat shading with the geometric normal. Texture coordinates: `uv`
    (V, 2) per vertex (mesh files), or `uv_map` = (function of object-space points (3, m) →
    uv (2, m), world-to-object 4×4) for the built-in shapes' exact parameterisations; with
    neither, a triangle's uv are its barycentric coordinates, as in Mitsuba.
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    bsdf: BSDF
    normals: np.ndarray | None = None
    emitter: AreaEmitter | None = None
    uv: np.ndarray | None = None
    uv_map: tuple | None = None
    #: participating media inside (behind the front face) and outside; None is vacuum
    interior: object | None = None
    exterior: object | None = None
    #: mesh attributes for `mesh_attribute` textures: {"vertex_NAME": (V, C), "face_NAME": (F, C)}
    attributes: dict | None = None
    #: one of Mitsuba's exactly intersected shapes (sphere, disk, cylinder), triangulated
    #: here; Mitsuba's other shapes are meshes (obj, ply, serialized, rectangle, cube)
    analytic: bool = False
    #: the instance this mesh is a part of (one token shared by its meshes), or None: Mitsuba
    #: counts an instance as one shape
    instance: object | None = None
    #: (world centre (3,), radius) of a sphere shape: solid-angle light sampling draws its
    #: emitter by the cone of directions the sphere subtends (None for every other shape)
    sphere: tuple | None = None

    def __post_init__(self):
        self.vertices = np.ascontiguousarray(self.vertices, np.float32).reshape(-1, 3)
        self.faces = np.ascontiguousarray(self.faces, np.int32).reshape(-1, 3)
        if self.normals is not None:
            self.normals = np.ascontiguousarray(self.normals, np.float32).reshape(-1, 3)
        if self.uv is not None:
            self.uv = np.ascontiguousarray(self.uv, np.float32).reshape(-1, 2)

    def vertex_uv(self) -> np.ndarray | None:
        """Texture coordinates per vertex (V, 2) float32 — the parameterisation evaluated at
        the vertices for built-in shapes (exact for the flat ones; across a sphere's seam an
        interpolation of them is not) — or None when the mesh has neither."""
        if self.uv is not None:
            return self.uv
        if self.uv_map is None:
            return None
        uv_map, to_object = self.uv_map[:2]
        # each vertex read a hair inside a triangle that uses it: on a cube's edges and
        # corners the parameterisation belongs to the face, not to whichever axis wins a tie
        v = self.vertices.astype(np.float64)
        first = np.zeros(len(v), np.int64)
        flat = self.faces.ravel()
        first[flat[::-1]] = np.arange(flat.size)[::-1] // 3
        centre = v[self.faces[first]].mean(1)
        p = v + 1e-6 * (centre - v)
        q = to_object[:3, :3] @ p.T + to_object[:3, 3:]
        return uv_map(q).T.astype(np.float32)

    def triangle_areas(self) -> np.ndarray:
        v = self.vertices.astype(np.float64)
        e1 = v[self.faces[:, 1]] - v[self.faces[:, 0]]
        e2 = v[self.faces[:, 2]] - v[self.faces[:, 0]]
        return 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)

    def surface_area(self) -> float:
        return float(self.triangle_areas().sum())


_UV_LOCK = threading.Lock()


@dataclass
class IntegratorSpec:
    """The scene file's `<integrator>`: its Mitsuba type and parameters (max_depth, rr_depth...)."""

    type: str = "path"
    params: dict = field(default_factory=dict)


@dataclass
class SceneFeatures:
    """What a scene contains, so that integrators can skip what it does not need."""

    n_triangles: int = 0
    n_area_lights: int = 0
    n_point_lights: int = 0
    has_environment: bool = False
    has_delta_bsdf: bool = False
    has_glossy_bsdf: bool = False
    has_media: bool = False
    has_null_bsdf: bool = False
    emitters_visible: bool = False

    @property
    def n_lights(self) -> int:
        return self.n_area_lights + self.n_point_lights + int(self.has_environment)


class Scene:
    """Everything a render needs.

    After `build()` the triangle soup is available as structure-of-arrays float32 fields:
    `tri_p0`, `tri_e1`, `tri_e2` (3, T) (first vertex and the two edges), `tri_ng` (3, T) unit
    geometric normals with `tri_s`, `tri_t` the tangents of their frame (the six are the rows of
    `tri_hit_table` (18, T)), `tri_material` (T,) int32 index into `bsdfs`, `tri_emitter` (T,) int32 index
    into `area_emitters` or -1, `tri_area` (T,) float32, and, for smooth shading, `tri_n0/1/2`;
    `bsdf_groups` and `area_emitter_groups` list the materials and area emitters that can be
    shaded in one call (`integrators.dispatch.Group`); `emitters` is every emitter (area ones,
    then `lights`, then the environment), each bound to the scene (`Emitter.bind`).
    """

    def __init__(self, meshes, camera: PerspectiveCamera, spp: int = 16,
                 integrator: IntegratorSpec | None = None,
                 environment: ConstantEmitter | None = None, lights=(), source: str = "<dict>",
                 params: dict | None = None):
        self.meshes = list(meshes)
        self.camera = camera
        self.spp = int(spp)
        self.integrator = integrator or IntegratorSpec()
        self.environment = environment
        self.lights = list(lights)
        self.source = source
        self.params = dict(params or {})
        self._accel = None
        self._light_samplers = {}
        self.features = SceneFeatures()

    def __repr__(self):
        return (f"Scene({self.source}: {len(self.meshes)} shapes, "
                f"{sum(len(m.faces) for m in self.meshes)} triangles, {self.camera!r})")

    def __getstate__(self):
        # a scene travels to worker processes unbuilt: the Embree BVH cannot be pickled and is
        # rebuilt there, and the per-triangle arrays are rebuilt with it
        state = {k: v for k, v in self.__dict__.items()
                 if not k.startswith("tri_") and k not in ("all_vertices", "all_faces")}
        state["_accel"] = None
        state["_light_samplers"] = {}
        return state

    # -- flattening ---------------------------------------------------------------------------
    #: triangles whose float64 temporaries are computed at once: bounds the memory of a build
    #: (a few MiB per step) without a Python step per triangle
    BUILD_STEP = 1 << 16

    def build(self) -> "Scene":
        """Flatten meshes into per-triangle arrays and build the ray-query structure (once).

        Every per-triangle array is allocated once at its final size and filled mesh by mesh
        (in steps of `BUILD_STEP` triangles): the edges, normals and areas are computed in
        float64 from the float32 vertices and rounded to float32 once, as they are stored.
        """
        if self._accel is not None:
            return self
        if not self.meshes:
            raise SceneError("the scene has no shapes; add at least one <shape>", self.source)
        if len(self.meshes) == 1:
            self.all_vertices, self.all_faces = self.meshes[0].vertices, self.meshes[0].faces
        else:
            offsets = np.cumsum([0] + [len(mesh.vertices) for mesh in self.meshes[:-1]])
            self.all_vertices = np.concatenate([mesh.vertices for mesh in self.meshes])
            self.all_faces = np.concatenate([mesh.faces + np.int32(offset) for mesh, offset
                                             in zip(self.meshes, offsets)])
        from ..accel import Accel

        # the BVH first: Embree's build memory is freed before the triangle tables exist
        accel = Accel(self.all_vertices, self.all_faces)
        bsdfs, bsdf_index = [], {}
        emitters, emitter_meshes = [], []
        count = sum(len(mesh.faces) for mesh in self.meshes)
        # the rows of one (18, T) table: p0, e1, e2, ng, s, t (each (3, T), views of it), so
        # that a batch of hits gathers what it reads of its triangles in one call
        self.tri_hit_table = np.empty((18, count), np.float32)
        (self.tri_p0, self.tri_e1, self.tri_e2, self.tri_ng,
         self.tri_s, self.tri_t) = np.split(self.tri_hit_table, 6)
        self.tri_n0, self.tri_n1, self.tri_n2 = np.split(np.empty((9, count), np.float32), 3)
        self.tri_area = np.empty(count, np.float32)
        self.tri_smooth = np.empty(count, bool)
        self.tri_material = np.empty(count, np.int32)
        self.tri_emitter = np.empty(count, np.int32)
        start = 0
        for mesh in self.meshes:
            if id(mesh.bsdf) not in bsdf_index:
                bsdf_index[id(mesh.bsdf)] = len(bsdfs)
                bsdfs.append(mesh.bsdf)
            stop = start + len(mesh.faces)
            self.tri_material[start:stop] = bsdf_index[id(mesh.bsdf)]
            self.tri_smooth[start:stop] = mesh.normals is not None
            if mesh.emitter is not None:
                self.tri_emitter[start:stop] = len(emitters)
                emitters.append(mesh.emitter)
                emitter_meshes.append(mesh)
            else:
                self.tri_emitter[start:stop] = -1
            start = stop
        self._fill_meshes()

        from ..integrators.dispatch import make_groups

        self.bsdfs = bsdfs
        self.bsdf_groups = make_groups(bsdfs)
        self.area_emitters = emitters
        self.area_emitter_groups = make_groups(emitters)
        self.emitter_meshes = emitter_meshes
        self.has_smooth = bool(self.tri_smooth.any())
        self._media_arrays()
        lo, hi = self.all_vertices.min(0), self.all_vertices.max(0)
        self.bbox = (lo, hi)
        self._build_uv()
        self.features = self._features()
        from ..emitters.area import EmitterTriangles

        self.emitter_triangles = EmitterTriangles(self)
        self.bind_emitters()
        self._accel = accel
        return self

    def _fill_meshes(self) -> None:
        """Fill the per-triangle arrays in pieces of at most BUILD_STEP triangles: a large
        mesh in steps, and consecutive small meshes of one kind (all flat or all smooth
        shaded) together, so that a thousand small lights cost a few passes, not a thousand."""
        at, run, run_faces = 0, [], 0
        for mesh in self.meshes + [None]:
            joins = (mesh is not None and len(mesh.faces) + run_faces <= self.BUILD_STEP
                     and (not run or (mesh.normals is None) == (run[0].normals is None)))
            if run and not joins:
                self._fill_run(run, at)
                at, run, run_faces = at + run_faces, [], 0
            if mesh is None:
                break
            if len(mesh.faces) > self.BUILD_STEP:
                for first in range(0, len(mesh.faces), self.BUILD_STEP):
                    self._fill_run([mesh], at + first, first)
                at += len(mesh.faces)
            else:
                run.append(mesh)
                run_faces += len(mesh.faces)

    def _fill_run(self, meshes: list, at: int, first: int = 0) -> None:
        """Fill the triangles of `meshes` (consecutive, all flat or all smooth), or of one
        mesh's faces first … first + BUILD_STEP, from triangle `at` on; a degenerate triangle
        is a SceneError naming its shape and its face there."""
        if len(meshes) == 1:
            mesh = meshes[0]
            v, f, n = mesh.vertices, mesh.faces[first:first + self.BUILD_STEP], mesh.normals
        else:
            offsets = np.cumsum([0] + [len(mesh.vertices) for mesh in meshes[:-1]])
            v = np.concatenate([mesh.vertices for mesh in meshes])
            f = np.concatenate([mesh.faces + np.int32(o) for mesh, o in zip(meshes, offsets)])
            n = None if meshes[0].normals is None else np.concatenate([m.normals for m in meshes])
        bad = self._fill_triangles(v, f, n, at)
        if bad >= 0:
            ends = np.cumsum([len(mesh.faces) for mesh in meshes])
            k = int(np.searchsorted(ends, bad, side="right")) if len(meshes) > 1 else 0
            face = first + bad - (int(ends[k]) - len(meshes[k].faces))
            raise SceneError(f"shape '{meshes[k].name}' has a degenerate (zero-area) triangle "
                             f"(face {face})", self.source)

    def _fill_triangles(self, v, f, normals, at: int) -> int:
        """The hit table, vertex normals and areas of the triangles f (F, 3) of vertices v
        (V, 3) float32 with vertex normals (V, 3) or None (flat), stored from triangle `at` on:
        edges e1 = p1 − p0, e2 = p2 − p0, the geometric normal n_g = (e1 × e2)/|e1 × e2| and
        the area |e1 × e2|/2, each computed in float64 and rounded to float32 once. Returns
        the index in f of the first zero-area triangle (nothing stored), or −1."""
        end = at + len(f)
        a = v[f[:, 0]].astype(np.float64)
        e1 = v[f[:, 1]].astype(np.float64)
        e1 -= a
        e2 = v[f[:, 2]].astype(np.float64)
        e2 -= a
        cross = np.cross(e1, e2)
        length = np.linalg.norm(cross, axis=1)
        if np.any(length <= 0):
            return int(np.argmin(length))
        ng = self.tri_ng[:, at:end]
        self.tri_p0[:, at:end] = a.T
        self.tri_e1[:, at:end] = e1.T
        self.tri_e2[:, at:end] = e2.T
        ng[:] = (cross / length[:, None]).T
        self.tri_area[at:end] = 0.5 * length
        s, t = coordinate_system(ng)
        self.tri_s[:, at:end], self.tri_t[:, at:end] = s, t
        for k, n in enumerate((self.tri_n0, self.tri_n1, self.tri_n2)):
            # smooth shading interpolates the vertex normals; flat shading uses n_g at every corner
            n[:, at:end] = ng if normals is None else normals[f[:, k]].T
        return -1

    def require_uv(self):
        """Build the texture coordinates even if no BSDF reads them (the `uv` AOV)."""
        with _UV_LOCK:             # render threads may ask at once
            if not hasattr(self, "tri_uv0"):
                self._build_uv(force=True)

    def require_tangents(self):
        """Build the surface tangents ∂p/∂u, ∂p/∂v (and the uv) even if no BSDF reads them
        (the `dp_du`, `dp_dv`, `duv_dx`, `duv_dy` AOVs)."""
        with _UV_LOCK:
            if not hasattr(self, "tri_dp_du"):
                self._build_uv(force=True, tangents=True)

    def _build_uv(self, force: bool = False, tangents: bool = False):
        """Texture coordinates, only when some BSDF or area emitter reads a texture (`needs_uv`): per-triangle
        corner uv `tri_uv0/1/2` (2, T) (a mesh's vertex uv, else the barycentric corners
        (0, 0), (1, 0), (0, 1)), and `uv_maps` = [(triangle range, function, world-to-object,
        tangent function)] for the shapes whose exact parameterisation replaces the
        interpolation. When a BSDF reads tangents (`needs_tangents`: bump and normal maps) also
        `tri_dp_du`, `tri_dp_dv` (3, T): each triangle's ∂p/∂u, ∂p/∂v from its corners' uv
        (two tangents perpendicular to its normal where the uv triangle is degenerate)."""
        from ..emitters.base import EmitterFlags

        self.needs_tangents = any(b.flags & BSDFFlags.TANGENTS for b in self.bsdfs)
        # textured area emitters look their radiance up at the uv of hits and sampled points
        self.needs_uv = self.needs_tangents or any(b.flags & BSDFFlags.SPATIALLY_VARYING
                                                   for b in self.bsdfs) \
            or any(e.flags & EmitterFlags.SPATIALLY_VARYING for e in self.area_emitters)
        self.uv_maps = []
        self.mesh_attributes = {}
        if not (self.needs_uv or force):
            return
        corners = [[], [], []]
        start = 0
        for mesh in self.meshes:
            count = len(mesh.faces)
            if mesh.uv is not None:
                for k in range(3):
                    corners[k].append(mesh.uv[mesh.faces[:, k]])
            else:
                for k, c in enumerate(((0, 0), (1, 0), (0, 1))):
                    corners[k].append(np.tile(np.array(c, np.float32), (count, 1)))
            if mesh.uv_map is not None:
                self.uv_maps.append((start, start + count) + tuple(mesh.uv_map))
            start += count
        self.tri_uv0, self.tri_uv1, self.tri_uv2 = (
            np.ascontiguousarray(np.concatenate(c).T, np.float32) for c in corners)
        self._build_attributes()
        if self.needs_tangents or tangents:
            from ..uv_maps import triangle_tangents

            dp_du, dp_dv, valid = triangle_tangents(self.tri_e1.T.astype(np.float64),
                                                    self.tri_e2.T.astype(np.float64),
                                                    self.tri_uv0.T, self.tri_uv1.T, self.tri_uv2.T)
            self.tri_dp_du = np.ascontiguousarray(dp_du.T, np.float32)
            self.tri_dp_dv = np.ascontiguousarray(dp_dv.T, np.float32)
            bad = np.flatnonzero(~valid)
            if bad.size:
                self.tri_dp_du[:, bad] = self.tri_s[:, bad]
                self.tri_dp_dv[:, bad] = self.tri_t[:, bad]
    def _build_attributes(self):
        """`mesh_attributes` = {name: (values at corner 0, 1, 2), each (C, T) float32} for every
        attribute some mesh carries (a face attribute has the same value at its three corners);
        the triangles of meshes without it read 0."""
        names = sorted({k for mesh in self.meshes for k in (mesh.attributes or {})})
        self.mesh_attributes = {}
        for name in names:
            width = max(np.shape(mesh.attributes[name])[1] for mesh in self.meshes
                        if name in (mesh.attributes or {}))
            corners = [[], [], []]
            for mesh in self.meshes:
                values = (mesh.attributes or {}).get(name)
                count = len(mesh.faces)
                for k in range(3):
                    if values is None:
                        part = np.zeros((count, width), np.float32)
                    elif name.startswith("face_"):
                        part = np.asarray(values, np.float32)
                    else:
                        part = np.asarray(values, np.float32)[mesh.faces[:, k]]
                    if part.shape[1] < width:
                        part = np.pad(part, ((0, 0), (0, width - part.shape[1])))
                    corners[k].append(part)
            self.mesh_attributes[name] = tuple(np.ascontiguousarray(np.concatenate(c).T) for c in corners)

    def _media_arrays(self):
        """Participating media (chapter 8): `media` lists every medium once; `tri_interior` and
        `tri_exterior` (T,) int32 index into it (−1: vacuum); `camera_medium` is the index of the
        medium the camera sits in; `material_null` (materials,) marks the BSDFs with a null lobe
        (`null`, `thindielectric`), which shadow rays pass."""
        media, index = [], {}

        def medium_id(medium):
            if medium is None:
                return -1
            if id(medium) not in index:
                index[id(medium)] = len(media)
                media.append(medium)
            return index[id(medium)]

        interior, exterior = [], []
        for mesh in self.meshes:
            interior.append(np.full(len(mesh.faces), medium_id(mesh.interior), np.int32))
            exterior.append(np.full(len(mesh.faces), medium_id(mesh.exterior), np.int32))
        self.camera_medium = medium_id(getattr(self.camera, "medium", None))
        self.media = media
        self.tri_interior = np.concatenate(interior)
        self.tri_exterior = np.concatenate(exterior)
        self.tri_transition = (self.tri_interior >= 0) | (self.tri_exterior >= 0)
        self.material_null = np.array([bool(b.flags & BSDFFlags.NULL) for b in self.bsdfs], bool)
        #: materials that are nothing but a null lobe (no sampling needed to cross them)
        self.material_pure_null = np.array([b.flags == BSDFFlags.NULL for b in self.bsdfs], bool)

    def target_medium(self, prim: np.ndarray, direction: np.ndarray, current: np.ndarray) -> np.ndarray:
        """The medium (m,) a ray enters leaving triangles `prim` (m,) along `direction` (3, m):
        the exterior one when it leaves through the front face (dot(d, n_g) > 0), else the
        interior one; `current` (m,) where the triangle's shape bounds no medium."""
        front = (np.take(self.tri_ng, prim, axis=1) * direction).sum(0) > 0
        target = np.where(front, self.tri_exterior[prim], self.tri_interior[prim])
        return np.where(self.tri_transition[prim], target, current).astype(np.int32)

    def _features(self) -> SceneFeatures:
        flags = BSDFFlags.NONE
        for b in self.bsdfs:
            flags |= b.flags
        return SceneFeatures(
            n_triangles=int(self.tri_material.size),
            n_area_lights=len(self.area_emitters),
            n_point_lights=len(self.lights),
            has_environment=self.environment is not None,
            has_delta_bsdf=bool(flags & BSDFFlags.DELTA),
            has_glossy_bsdf=bool(flags & BSDFFlags.GLOSSY),
            has_media=len(self.media) > 0,
            has_null_bsdf=bool(self.material_null.any()),
            emitters_visible=len(self.area_emitters) > 0 or self.environment is not None,
        )

    @property
    def emitters(self) -> list:
        """Every emitter: the area emitters, then `lights` (point, spot), then the environment."""
        return list(self.area_emitters) + list(self.lights) + (
            [self.environment] if self.environment is not None else [])

    def bind_emitters(self) -> None:
        """Tell each emitter what it needs of the built scene (`Emitter.bind`)."""
        for i, emitter in enumerate(self.emitters):
            emitter.bind(self, i)

    def light_sampler(self, selection: str = "uniform", strategy: str = "auto"):
        """The NEE light sampler of this scene for a selection rule and an area-light sampling
        strategy ("auto", "area" or "solid_angle": `integrators/light_sampler.STRATEGIES`),
        built once per pair."""
        from ..integrators.light_sampler import LightSampler

        key = (selection, strategy)
        if key not in self._light_samplers:
            self.build().bind_emitters()
            self._light_samplers[key] = LightSampler(self, selection, strategy)
        return self._light_samplers[key]

    @property
    def accel(self):
        if self._accel is None:
            self.build()
        return self._accel

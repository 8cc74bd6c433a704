"""Chapter 1: arbitrary output variables of the first hit (Mitsuba's `aov`): albedo, normals,
depth, position, uv, and the images of nested integrators beside them."""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction, surface_tangents, texture_coordinates
from ..registry import register
from .base import Integrator, nested_integrators
from .dispatch import each_group

#: Mitsuba's AOV types we write, with the channel suffixes Mitsuba gives them
AOV_TYPES = {"albedo": ("R", "G", "B"), "depth": ("T",), "position": ("X", "Y", "Z"),
             "uv": ("U", "V"), "geo_normal": ("X", "Y", "Z"), "sh_normal": ("X", "Y", "Z"),
             "prim_index": ("I",), "shape_index": ("I",), "dp_du": ("X", "Y", "Z"),
             "dp_dv": ("X", "Y", "Z"), "duv_dx": ("U", "V"), "duv_dy": ("U", "V")}

#: our default when the scene gives no `aovs` (Mitsuba requires the string)
DEFAULT_AOVS = "albedo:albedo,nn:sh_normal,depth:depth"


def parse_aovs(text: str) -> list[tuple[str, str]]:
    """Mitsuba's `aovs` string "name:type,name:type" as [(name, type)]; ValueError if malformed."""
    out = []
    for item in text.split(","):
        name, sep, kind = item.strip().rpartition(":")
        if not sep or not name:
            raise ValueError(f"aov: '{item.strip()}' in aovs is not name:type")
        if kind not in AOV_TYPES:
            raise ValueError(f"aov: unsupported AOV type '{kind}' (supported: "
                             f"{', '.join(AOV_TYPES)})")
        out.append((name, kind))
    return out


def rgb_and_aovs(integrator, values: np.ndarray):
    """Split an integrator's output (len(channels), n) into its colour (3, n) and its AOVs
    (k, n) with their names, as Mitsuba's film and `moment` see them: an integrator whose
    channels start with R, G, B has that colour; one without (a bare `aov`) is black."""
    if tuple(integrator.channels[:3]) == ("R", "G", "B"):
        return values[:3], values[3:], tuple(integrator.channels[3:])
    return np.zeros((3, values.shape[1]), np.float32), values, tuple(integrator.channels)


@register("integrator", "aov")
class AOVIntegrator(Integrator):
    """What the camera ray hits rather than light, one channel group per entry of `aovs`
    (Mitsuba's names and channel suffixes: `name.R/G/B` for albedo, `name.T` for depth,
    `name.X/Y/Z` for position and the normals (world space), `name.U/V` for uv). Misses are 0.
    Nested integrators come first, each as `name.R/G/B/A` (A: the camera ray hit something, or
    escaped to a visible environment) followed by its own AOVs, and the first one's colour is
    the image's R, G, B; without one the image is black (as Mitsuba writes it).

    prim_index (`name.I`) is the triangle's index within its shape (within the group's shape
    inside an instance), 0 on the shapes Mitsuba intersects exactly (sphere, disk, cylinder);
    shape_index (`name.I`) is 1 + the shape's place in Mitsuba's order (`shape_order`: those
    shapes and the instances first, then the meshes), 0 where the ray misses. dp_du, dp_dv
    (`name.X/Y/Z`): the world-space tangents ∂p/∂u, ∂p/∂v (the built-in shapes' exact
    parameterisations, a mesh triangle's from its uv, or from its barycentrics without uv: its
    edges, as Mitsuba). duv_dx, duv_dy (`name.U/V`): how uv changes one pixel to the right and
    down, from the camera's ray differentials scaled by 1/√spp as Mitsuba's (`uv_partials`); the
    perspective and orthographic sensors have them, the thin lens refuses.

    Differences from Mitsuba: `aovs` is optional here (default "albedo:albedo,nn:sh_normal,
    depth:depth", the chapter 1 picture); with two or more meshes Mitsuba's shape_index of
    the meshes changes from one load of the file to the next, ours keeps the file's order;
    on our tessellated spheres and cylinders the hit points are the facets', so duv_dx/dy
    differ from Mitsuba's by about 1e-4 relative (more at grazing angles).

    Parameters:
    - aovs (string, "albedo:albedo,nn:sh_normal,depth:depth"): name:type pairs, types albedo,
      depth, position, uv, geo_normal, sh_normal, prim_index, shape_index, dp_du, dp_dv,
      duv_dx, duv_dy
    - integrator (nested integrator): any number, rendered beside the AOVs
    """

    name = "aov"
    chapter = 1
    defaults = {"aovs": DEFAULT_AOVS}

    def __init__(self, integrators=(), **params):
        super().__init__(**params)
        self.aov_list = parse_aovs(self.aovs)
        self.nested = nested_integrators("aov", integrators)      # [(name, Integrator)]
        channels = []
        for name, child in self.nested:
            channels += [f"{name}.{c}" for c in "RGBA"]
            _, _, child_aovs = rgb_and_aovs(child, np.zeros((len(child.channels), 0)))
            channels += [f"{name}.{c}" for c in child_aovs]
        for name, kind in self.aov_list:
            channels += [f"{name}.{c}" for c in AOV_TYPES[kind]]
        self.channels = (("R", "G", "B") if self.nested else ()) + tuple(channels)

    def __repr__(self):
        return f"AOVIntegrator(aovs={self.aovs!r}, nested={self.nested!r})"

    @classmethod
    def from_props(cls, props):
        aovs = props.string("aovs", DEFAULT_AOVS)
        return cls.built(props, aovs=aovs, integrators=props.named_plugins(("integrator",)))

    def to_mitsuba(self) -> dict:
        out = {"type": "aov", "aovs": self.aovs}
        for name, child in self.nested:
            out[name] = child.to_mitsuba()
        return out

    def with_settings(self, **given):
        copy = type(self)([(n, c.with_settings(**given)) for n, c in self.nested], **self.params)
        copy.type = self.type
        return copy

    def check_render(self, scene, spp: int) -> None:
        """Mitsuba scales the ray differentials by 1/√spp (the footprint of one sample), so the
        uv derivatives need the render's sample count; refuse them where the sensor has none."""
        self.differential_scale = 1.0 / np.sqrt(spp)
        for _, child in self.nested:
            check = getattr(child, "check_render", None)
            if check is not None:
                check(scene, spp)
        if any(kind in ("duv_dx", "duv_dy") for _, kind in self.aov_list):
            scene.camera.ray_differentials(np.zeros((3, 1)), np.array([[0.0], [0.0], [1.0]]))

    def radiance(self, scene, origins, directions, sampler):
        n = origins.shape[1]
        parts = []
        hit = scene.accel.intersect(origins, directions)
        for i, (_, child) in enumerate(self.nested):
            rgb, aovs, _ = rgb_and_aovs(child, child.radiance(scene, origins, directions, sampler))
            if i == 0:
                parts.insert(0, rgb)
            # alpha: the camera ray found a surface, or a sky it may show
            sky = scene.environment is not None and not child.settings.get("hide_emitters")
            alpha = np.where(hit.valid | sky, np.float32(1), np.float32(0))[None]
            parts += [rgb, alpha, aovs]
        parts.append(self._first_hit(scene, hit, origins, directions, n))
        return np.concatenate(parts).astype(np.float32)

    def _first_hit(self, scene, hit, origins, directions, n):
        """The AOV channels (k, n) of the camera rays' first hits (0 where they miss)."""
        out = np.zeros((sum(len(AOV_TYPES[k]) for _, k in self.aov_list), n), np.float32)
        idx = np.flatnonzero(hit.valid)
        if idx.size == 0:
            return out
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        tangents = partials = None
        if any(kind in ("dp_du", "dp_dv", "duv_dx", "duv_dy") for _, kind in self.aov_list):
            scene.require_tangents()
            tangents = surface_tangents(scene, si.prim, si.p)
        if any(kind in ("duv_dx", "duv_dy") for _, kind in self.aov_list):
            scale = getattr(self, "differential_scale", None) or 1.0 / np.sqrt(scene.spp)
            rays = scene.camera.ray_differentials(origins[:, idx], directions[:, idx])
            partials = uv_partials(si.p, si.ng, *tangents, rays, scale)
        row = 0
        for _, kind in self.aov_list:
            if kind == "albedo":
                value = np.zeros((3, idx.size), np.float32)
                for rays, bsdf in each_group(scene.bsdf_groups, si.material):
                    value[:, rays] = np.reshape(bsdf.albedo(), (3, -1))
            elif kind == "depth":
                value = si.distance[None]
            elif kind == "position":
                value = si.p
            elif kind == "uv":
                scene.require_uv()
                value = texture_coordinates(scene, si.prim, hit.u[idx], hit.v[idx], si.p)
            elif kind == "geo_normal":
                value = si.ng
            elif kind in ("prim_index", "shape_index"):
                value = self._indices(scene, hit.prim[idx], kind)
            elif kind in ("dp_du", "dp_dv"):
                value = tangents[kind == "dp_dv"]
            elif kind in ("duv_dx", "duv_dy"):
                value = partials[kind == "duv_dy"]
            else:
                value = si.n
            out[row:row + value.shape[0], idx] = value
            row += value.shape[0]
        return out

    @staticmethod
    def _indices(scene, prim, kind):
        """(1, m) float32: the hit triangle's index within its shape (0 on the exactly
        intersected shapes), or 1 + the shape's place in `shape_order`."""
        counts = np.array([len(mesh.faces) for mesh in scene.meshes])
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        shape = np.searchsorted(first, prim, side="right") - 1
        if kind == "shape_index":
            return (shape_order(scene.meshes)[shape] + 1).astype(np.float32)[None]
        analytic = np.array([mesh.analytic for mesh in scene.meshes])
        return np.where(analytic[shape], 0, prim - first[shape]).astype(np.float32)[None]


def shape_order(meshes) -> np.ndarray:
    """(len(meshes),) int: each mesh's shape's place in Mitsuba's list of the scene's shapes,
    which puts the shapes it intersects exactly (sphere, disk, cylinder) and the instances (one
    shape each, whatever their group holds) first, in the file's order, then the meshes.
    Measured with Mitsuba 3.9.1 (30 loads of one file, serial and parallel): the first part
    never changed, the meshes' order did (four orders for four meshes, most often the reverse
    of the file's), so it is no function of the file; ours keeps the file's order there, and a
    scene with one mesh is numbered exactly as Mitsuba's."""
    units, first_mesh = [], {}          # a shape = an instance's meshes, or one mesh
    of_mesh = np.empty(len(meshes), np.int64)
    for i, mesh in enumerate(meshes):
        key = id(mesh.instance) if mesh.instance is not None else ("mesh", i)
        if key not in first_mesh:
            first_mesh[key] = len(units)
            units.append(mesh.instance is not None or bool(mesh.analytic))
        of_mesh[i] = first_mesh[key]
    exact = np.array(units, bool)
    order = np.concatenate([np.flatnonzero(exact), np.flatnonzero(~exact)])
    place = np.empty(len(units), np.int64)
    place[order] = np.arange(len(units))
    return place[of_mesh]

def uv_partials(p, n, dp_du, dp_dv, rays, scale: float):
    """∂uv/∂x and ∂uv/∂y (2, m) each, float32: how the texture coordinates change from a hit
    to the hits of its ray's neighbours one pixel over, scaled by `scale` (Mitsuba: 1/√spp).

    p, n (3, m): hit points and geometric normals; dp_du, dp_dv (3, m): the surface tangents;
    rays: (o, d, o_x, d_x, o_y, d_y) (3, m) from the camera's `ray_differentials`. Each
    neighbour ray, moved toward the ray by `scale` (o_x ← o + s·(o_x − o), likewise d_x), meets
    the hit's tangent plane at p + ∂p/∂x; ∂uv/∂x solves ∂p/∂u·Δu + ∂p/∂v·Δv ≈ ∂p/∂x in least
    squares (the normal equations of the 2 × 2 system; 0 where the tangents are degenerate or
    a neighbour runs parallel to the plane). The tangent plane is the one the tangents span
    (their cross product: on our tessellated spheres and cylinders the exact shape's, not the
    facet's), n where they are parallel.
    """
    p, n = np.asarray(p, np.float64), np.asarray(n, np.float64)
    du, dv = np.asarray(dp_du, np.float64), np.asarray(dp_dv, np.float64)
    o, d = rays[0], rays[1]
    dot = lambda a, b: (a * b).sum(0)
    spanned = np.cross(du, dv, axis=0)
    length = np.sqrt(dot(spanned, spanned))
    n = np.where(length > 1e-12 * np.sqrt(dot(du, du) * dot(dv, dv)), spanned, n)
    a00, a01, a11 = dot(du, du), dot(du, dv), dot(dv, dv)
    det = a00 * a11 - a01 * a01
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_det = np.where(np.abs(det) > 0, 1.0 / det, 0.0)
        out = []
        for o_k, d_k in ((rays[2], rays[3]), (rays[4], rays[5])):
            o_k = o + (o_k - o) * scale
            d_k = d + (d_k - d) * scale
            t = dot(n, p - o_k) / dot(n, d_k)
            dp = o_k + d_k * t - p
            b0, b1 = dot(du, dp), dot(dv, dp)
            duv = np.stack([a11 * b0 - a01 * b1, a00 * b1 - a01 * b0]) * inv_det
            out.append(np.where(np.isfinite(duv), duv, 0.0).astype(np.float32))
    return out

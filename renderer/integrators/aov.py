"""Chapter 1: arbitrary output variables of the first hit (Mitsuba's `aov`): albedo, normals,
depth, position, uv, and the images of nested integrators beside them."""
from __future__ import annotations

import numpy as np

from ..interaction import surface_interaction, texture_coordinates
from ..registry import register
from .base import Integrator, nested_integrators
from .dispatch import each_group

#: Mitsuba's AOV types we write, with the channel suffixes Mitsuba gives them
AOV_TYPES = {"albedo": ("R", "G", "B"), "depth": ("T",), "position": ("X", "Y", "Z"),
             "uv": ("U", "V"), "geo_normal": ("X", "Y", "Z"), "sh_normal": ("X", "Y", "Z"),
             "prim_index": ("I",), "shape_index": ("I",)}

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

    prim_index (`name.I`) is the triangle's index within its shape, 0 on the shapes Mitsuba
    intersects exactly (sphere, disk, rectangle, cylinder); shape_index (`name.I`) is 1 + the
    shape's place in the scene, 0 where the ray misses.

    Differences from Mitsuba: `aovs` is optional here (default "albedo:albedo,nn:sh_normal,
    depth:depth", the chapter 1 picture); shape_index counts the shapes in the file's order
    (Mitsuba numbers them in the order of its own shape list, which is not the file's);
    dp_du, dp_dv and the uv derivatives duv_dx/duv_dy are not written (refused).

    Parameters:
    - aovs (string, "albedo:albedo,nn:sh_normal,depth:depth"): name:type pairs, types albedo,
      depth, position, uv, geo_normal, sh_normal, prim_index, shape_index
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
        parts.append(self._first_hit(scene, hit, directions, n))
        return np.concatenate(parts).astype(np.float32)

    def _first_hit(self, scene, hit, directions, n):
        """The AOV channels (k, n) of the camera rays' first hits (0 where they miss)."""
        out = np.zeros((sum(len(AOV_TYPES[k]) for _, k in self.aov_list), n), np.float32)
        idx = np.flatnonzero(hit.valid)
        if idx.size == 0:
            return out
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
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
            else:
                value = si.n
            out[row:row + value.shape[0], idx] = value
            row += value.shape[0]
        return out

    @staticmethod
    def _indices(scene, prim, kind):
        """(1, m) float32: the hit triangle's index within its shape, or 1 + the shape's index."""
        counts = np.array([len(mesh.faces) for mesh in scene.meshes])
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        shape = np.searchsorted(first, prim, side="right") - 1
        if kind == "shape_index":
            return (shape + 1).astype(np.float32)[None]
        analytic = np.array([mesh.analytic for mesh in scene.meshes])
        return np.where(analytic[shape], 0, prim - first[shape]).astype(np.float32)[None]

"""Scenes in Mitsuba 3's `load_dict` schema, and the one builder every loader goes through.

A scene dict looks like Mitsuba's::

    {'type': 'scene',
     'sensor': {'type': 'perspective', 'fov': 39.3, 'to_world': look_at(...),
                'film': {'type': 'hdrfilm', 'width': 256, 'height': 256,
                         'rfilter': {'type': 'box'}},
                'sampler': {'type': 'independent', 'sample_count': 64}},
     'white': {'type': 'diffuse', 'reflectance': {'type': 'rgb', 'value': [0.8, 0.8, 0.8]}},
     'floor': {'type': 'rectangle', 'to_world': ..., 'bsdf': {'type': 'ref', 'id': 'white'}},
     'light': {'type': 'rectangle', 'emitter': {'type': 'area', 'radiance': 10.0}}}

The XML loader (`load_xml.py`) parses a file into this same form, with the file and line of every
element attached (`Located`), and calls `build_scene`: both loaders share every rule, default
and error message. Errors name where the problem is: `file.xml:12 <float name="fov">: ...` for
XML, `<dict> scene['floor']['bsdf']['reflectance']: ...` for dicts.

As in Mitsuba, the role of a nested object comes from its plugin type, not from its key (a
shape's `'bsdf'` could be called anything), and a property the plugin does not use is an error.

The supported subset, with Mitsuba's names and defaults:

- shapes `rectangle`, `cube`, `disk`, `sphere` (`center`, `radius`), `obj`, `ply` (`filename`,
  `face_normals`), all with `to_world` and `flip_normals`, an optional bsdf (default: `diffuse`
  with reflectance 0.5) and an optional `area` emitter (`radiance`, default 1). Disks and spheres
  are tessellated (see `shapes.py` for the accuracy and our `segments` property).
- bsdfs `diffuse` (`reflectance`), `twosided` (one nested bsdf), `conductor` (`material` 'none',
  or `eta` and `k`; `specular_reflectance`), `roughconductor` (`distribution` beckmann or ggx,
  `alpha` or `alpha_u`/`alpha_v`, `material` or `eta`/`k`, `specular_reflectance`,
  `sample_visible`) and `dielectric` (`int_ior`, `ext_ior` as numbers or Mitsuba's names,
  `specular_reflectance`, `specular_transmittance`). Colours are constants: a float, 3 numbers, an rgb or
  a constant spectrum; textures are refused.
- emitters `constant` (`radiance`, the environment, at most one), `point` (`position` or
  `to_world`, `intensity`) and `spot` (`to_world`, `intensity`, `cutoff_angle` 20°,
  `beam_width` ¾ of the cutoff) at the top level.
- one `perspective` sensor (`fov` + `fov_axis`, or `focal_length`, default 50mm; `near_clip`,
  `far_clip`, `to_world` without scale) holding an `hdrfilm` (`width` 768, `height` 576) and a
  sampler. The film must have an explicit `box` rfilter: Mitsuba's default is gaussian, which
  blurs across pixels, and our pixels integrate a box, so a film without an rfilter is an error
  rather than a silent change of filter. The `independent` sampler gives `sample_count`
  (default 4); `stratified`, `multijitter`, `ldsampler` and `orthogonal` are rendered with the
  independent sampler at the sample count Mitsuba would round them to, with a warning.
- one integrator of any Mitsuba type, kept as an `IntegratorSpec` (the engine decides what it
  can run); `max_depth`, `rr_depth` and `hide_emitters` are checked, other parameters kept.
- a scene without a sensor is an error (Mitsuba 3 loads it but has nothing to render).
"""
from __future__ import annotations

import math
import re
import warnings
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..bsdf import Conductor, Diffuse, TwoSided
from ..bsdf.dielectric import Dielectric
from ..bsdf.roughconductor import RoughConductor
from ..camera import FOV_AXES, PerspectiveCamera
from ..emitters import AreaEmitter, ConstantEmitter, PointLight, SpotLight
from . import shapes as sh
from . import transform as tf
from .errors import SceneError
from .scene import IntegratorSpec, Mesh, Scene

__all__ = ["load_dict", "build_scene", "Where", "Located", "BSDF_BUILDERS", "INTEGRATOR_TYPES"]

_MISSING = object()


# -- where things are, for error messages ------------------------------------------------------
@dataclass(frozen=True)
class Where:
    """The place a value came from: a file and line with an element, or a dict key path."""

    source: str
    path: str
    line: int | None = None
    base_dir: Path | None = None

    def __str__(self):
        place = f"{self.source}:{self.line}" if self.line else self.source
        return f"{place} {self.path}"

    def error(self, message: str) -> SceneError:
        return SceneError(message, self.source, path=self.path, line=self.line)

    def child(self, key) -> "Where":
        return Where(self.source, f"{self.path}[{key!r}]", self.line, self.base_dir)


class Located(dict):
    """A plugin dict parsed from XML: it knows its element (`where`, `tag`) and each entry's.

    `generated` holds the keys the parser invented for unnamed objects (they are not ids).
    """

    def __init__(self, where: Where, tag: str | None = None):
        super().__init__()
        self.where = where
        self.tag = tag
        self.entry_where: dict[str, Where] = {}
        self.generated: set[str] = set()


def entry_where(d: dict, where: Where, key) -> Where:
    """Where the entry `key` of the dict `d` (itself at `where`) came from."""
    if isinstance(d, Located) and key in d.entry_where:
        return d.entry_where[key]
    return where.child(key)


def object_where(d, parent: dict, parent_where: Where, key) -> Where:
    """Where the nested object `d` stored under `parent[key]` came from."""
    if isinstance(d, Located):
        return d.where
    return entry_where(parent, parent_where, key)


@contextmanager
def located(where: Where):
    """Give a location to the SceneErrors (and helper ValueErrors) raised without one."""
    try:
        yield
    except SceneError as e:
        if e.source is None and e.path is None and e.line is None:
            raise where.error(e.detail) from None
        raise
    except ValueError as e:
        raise where.error(str(e)) from None


# -- plugin types ------------------------------------------------------------------------------
def _diffuse(builder, p):
    return Diffuse(p.color("reflectance", 0.5))


def _twosided(builder, p):
    inner = [builder.bsdf_of(obj, w, via) for obj, w, via, _ in p.objects(("bsdf",))]
    if len(inner) != 1:
        raise p.where.error(f"a twosided bsdf takes exactly one nested bsdf (found {len(inner)}); "
                            "a different bsdf per side is not supported")
    return TwoSided(inner[0])


def _conductor(builder, p):
    material = p.string("material", "none")
    has_eta, has_k = p.has("eta"), p.has("k")
    if has_eta != has_k:
        raise p.where.error("a conductor needs both 'eta' and 'k', or neither")
    if has_eta:
        eta, k = p.color("eta"), p.color("k")
    elif material != "none":
        raise p.at("material").error(
            f"conductor material '{material}' is not supported (it needs spectral data); "
            "give 'eta' and 'k' as rgb values, or use material 'none' (an ideal mirror)")
    else:
        eta = k = None
    return Conductor(eta, k, p.color("specular_reflectance", 1.0))


def _roughconductor(builder, p):
    kwargs = {"distribution": p.string("distribution", "beckmann", choices=("beckmann", "ggx")),
              "material": p.string("material", "none"),
              "specular_reflectance": p.color("specular_reflectance", 1.0),
              "sample_visible": p.bool("sample_visible", True)}
    for key in ("alpha", "alpha_u", "alpha_v"):
        if p.has(key):
            kwargs[key] = p.float(key, nonnegative=True)
    for key in ("eta", "k"):
        if p.has(key):
            kwargs[key] = p.color(key)
    with located(p.where):
        return RoughConductor(**kwargs)


def _ior(p, key, default):
    """An index of refraction: a number, or one of the names Mitsuba knows ('bk7', 'water'...)."""
    if not p.has(key):
        return default
    try:
        return p.float(key, positive=True)
    except SceneError:
        return p.string(key)


def _dielectric(builder, p):
    int_ior, ext_ior = _ior(p, "int_ior", "bk7"), _ior(p, "ext_ior", "air")
    with located(p.where):
        return Dielectric(int_ior, ext_ior, p.color("specular_reflectance", 1.0),
                          p.color("specular_transmittance", 1.0))


#: bsdf type -> function(builder, plugin) -> BSDF; add an entry to support another Mitsuba BSDF
BSDF_BUILDERS = {"diffuse": _diffuse, "twosided": _twosided, "conductor": _conductor,
                 "roughconductor": _roughconductor, "dielectric": _dielectric}

#: Mitsuba's integrator types: the scene keeps the name (the engine says which ones it can run)
INTEGRATOR_TYPES = ("path", "direct", "volpath", "volpathmis", "ptracer", "aov", "depth",
                    "moment", "stokes", "prb", "prb_basic", "prbvolpath", "direct_projective",
                    "prb_projective")

SUPPORTED = {
    "shape": ("rectangle", "cube", "disk", "sphere", "obj", "ply"),
    "bsdf": tuple(BSDF_BUILDERS),
    "emitter": ("area", "constant", "point", "spot"),
    "sensor": ("perspective",),
    "film": ("hdrfilm",),
    "rfilter": ("box",),
    "sampler": ("independent", "stratified", "multijitter", "ldsampler", "orthogonal"),
    "integrator": INTEGRATOR_TYPES,
}

#: Mitsuba plugins we recognise but cannot build (yet)
NOT_SUPPORTED = {
    "shape": ("serialized", "shapegroup", "instance", "cylinder", "sdfgrid", "bsplinecurve",
              "linearcurve", "ellipsoids", "ellipsoidsmesh", "merge"),
    "bsdf": ("roughdielectric", "thindielectric", "plastic",
             "roughplastic", "principled", "principledthin", "measured", "blendbsdf", "mask",
             "bumpmap", "normalmap", "null", "polarizer", "retarder", "hair", "pplastic",
             "circular", "measured_polarized"),
    "emitter": ("directional", "envmap", "projector", "directionalarea", "sunsky"),
    "sensor": ("thinlens", "orthographic", "radiancemeter", "irradiancemeter", "distant",
               "batch"),
    "film": ("specfilm",),
    "rfilter": ("gaussian", "mitchell", "catmullrom", "lanczos", "tent"),
    "texture": ("bitmap", "checkerboard", "mesh_attribute", "volume"),
    "medium": ("homogeneous", "heterogeneous"),
    "phase": ("isotropic", "hg", "rayleigh", "blendphase", "sggx", "tabphase"),
    "volume": ("gridvolume", "constvolume"),
}

#: dict types that are values (colours), not plugins
VALUE_TYPES = ("rgb", "spectrum", "uniform")

_KIND = {t: kind for table in (SUPPORTED, NOT_SUPPORTED) for kind, types in table.items()
         for t in types}


def _a(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def type_problem(t, kinds) -> str | None:
    """Why the plugin type `t` cannot be used where one of `kinds` is expected (None if it can)."""
    expected = " or ".join(kinds)
    if not isinstance(t, str):
        return f"the plugin type must be a string, got {type(t).__name__}"
    kind = _KIND.get(t)
    if kind is not None and kind in kinds and t in SUPPORTED.get(kind, ()):
        return None
    if kind == "rfilter":
        return (f"rfilter '{t}' is not supported: only the box filter is (each pixel integrates "
                "a box; Mitsuba's default gaussian blurs across pixels), use rfilter type 'box'")
    if kind in ("texture", "volume"):
        return (f"textures ('{t}') are not supported; give a constant instead: an rgb, a float "
                "or a constant spectrum")
    if kind in ("medium", "phase"):
        return f"participating media ({kind} '{t}') are not supported yet"
    if kind is not None and kind in kinds:
        return (f"{kind} type '{t}' is not supported yet; supported {kind} types: "
                f"{', '.join(SUPPORTED[kind])}")
    if kind is not None:
        return f"'{t}' is {_a(kind)} type, not {_a(expected)} type"
    supported = "; ".join(f"{k} types: {', '.join(SUPPORTED[k])}" for k in kinds if k in SUPPORTED)
    return f"unknown {expected} type '{t}' (supported {supported})"


def _describe(value) -> str:
    text = repr(value)
    if len(text) > 40:
        text = text[:37] + "..."
    return f"{type(value).__name__} {text}"


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


# -- typed access to one plugin's properties ---------------------------------------------------
class Plugin:
    """One plugin dict being built.

    The getters convert and check one property each and remember that it was used; `finish()`
    then rejects the properties nobody asked for, as Mitsuba does.
    """

    def __init__(self, builder: "Builder", d: dict, where: Where, kind: str):
        self.builder = builder
        self.d, self.where, self.kind = d, where, kind
        self.type = d["type"]
        self.used = {"type", "id"}
        self.known: list[str] = []

    @property
    def name(self) -> str:
        return f"{self.kind} '{self.type}'"

    def at(self, key) -> Where:
        return entry_where(self.d, self.where, key)

    def has(self, key) -> bool:
        return key in self.d

    def _take(self, key):
        if key not in self.known:
            self.known.append(key)
        self.used.add(key)
        return self.d.get(key, _MISSING)

    def _missing(self, key, default):
        if default is _MISSING:
            raise self.where.error(f"the {self.name} needs the property '{key}'")
        return default

    def float(self, key, default=_MISSING, *, positive=False, nonnegative=False):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not _is_number(value):
            raise self.at(key).error(f"'{key}' must be a number, got {_describe(value)}")
        value = float(value)
        if not math.isfinite(value):
            raise self.at(key).error(f"'{key}' must be finite, got {value}")
        if positive and value <= 0:
            raise self.at(key).error(f"'{key}' must be positive, got {value:g}")
        if nonnegative and value < 0:
            raise self.at(key).error(f"'{key}' must not be negative, got {value:g}")
        return value

    def int(self, key, default=_MISSING, *, minimum=None):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not isinstance(value, (int, np.integer)) or isinstance(value, (bool, np.bool_)):
            raise self.at(key).error(f"'{key}' must be an integer, got {_describe(value)}")
        value = int(value)
        if minimum is not None and value < minimum:
            raise self.at(key).error(f"'{key}' must be at least {minimum}, got {value}")
        return value

    def bool(self, key, default=_MISSING):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not isinstance(value, (bool, np.bool_)):
            raise self.at(key).error(f"'{key}' must be a boolean (true/false), got "
                                     f"{_describe(value)}")
        return bool(value)

    def string(self, key, default=_MISSING, choices=None):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not isinstance(value, str):
            raise self.at(key).error(f"'{key}' must be a string, got {_describe(value)}")
        if choices is not None and value not in choices:
            raise self.at(key).error(f"'{value}' is not a valid {key} for the {self.name}; "
                                     f"choose one of {', '.join(choices)}")
        return value

    def point(self, key, default=_MISSING):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        try:
            a = np.array(value, np.float64).reshape(-1)
        except (TypeError, ValueError):
            a = np.zeros(0)
        if a.size != 3 or isinstance(value, (str, dict)):
            raise self.at(key).error(f"'{key}' must be a point or vector of 3 numbers, got "
                                     f"{_describe(value)}")
        if not np.all(np.isfinite(a)):
            raise self.at(key).error(f"'{key}' must be finite, got {a.tolist()}")
        return a

    def matrix(self, key):
        """A checked affine 4×4 transform (identity when absent)."""
        value = self._take(key)
        if value is _MISSING:
            return np.eye(4)
        with located(self.at(key)):
            m = tf.as_matrix(value)
            try:
                tf.check_affine(m)
            except ValueError as e:
                raise SceneError(f"'{key}' of the {self.name}: {e}") from None
        return m

    def color(self, key, default=_MISSING, *, nonnegative=True) -> np.ndarray:
        """An rgb triple from a float, 3 numbers, {'type': 'rgb'} or a constant spectrum."""
        value = self._take(key)
        if value is _MISSING:
            value = self._missing(key, default)
        where = self.at(key)
        if isinstance(value, dict):
            via = object_where(value, self.d, self.where, key)
            target, target_where = self.builder.resolve(value, via)
            where = target_where if target.get("type") in VALUE_TYPES else via
            value = self._color_dict(key, target, where)
        try:
            rgb = np.array(value, np.float64).reshape(-1)
        except (TypeError, ValueError):
            rgb = np.zeros(0)
        if isinstance(value, (str, bool)) or rgb.size not in (1, 3):
            raise where.error(f"'{key}' must be a colour (a float, 3 numbers, an rgb or a "
                              f"constant spectrum), got {_describe(value)}")
        rgb = np.broadcast_to(rgb, (3,)).copy()
        if not np.all(np.isfinite(rgb)):
            raise where.error(f"'{key}' must be finite, got {rgb.tolist()}")
        if nonnegative and np.any(rgb < 0):
            raise where.error(f"'{key}' must not be negative, got {rgb.tolist()}")
        return rgb

    def _color_dict(self, key, d, where):
        t = d.get("type")
        if t not in VALUE_TYPES:
            problem = type_problem(t, ("texture",)) if _KIND.get(t) in ("texture", "volume") \
                else f"'{key}' must be an rgb, a float or a constant spectrum, got type '{t}'"
            raise where.error(problem)
        extra = set(d) - {"type", "value"}
        if t == "spectrum" and "filename" in d:
            raise where.error(f"'{key}': spectra from files are not supported; give a constant "
                              "spectrum value or an rgb")
        if extra:
            raise where.error(f"'{key}': unexpected entries {sorted(extra)} in the {t} value")
        if "value" not in d:
            raise where.error(f"'{key}': the {t} value needs a 'value'")
        value = d["value"]
        if t in ("spectrum", "uniform"):
            if not _is_number(value):
                raise where.error(f"'{key}': only constant spectra are supported (a single "
                                  f"value), got {_describe(value)}")
            return float(value)
        return value

    def objects(self, kinds):
        """The nested plugins of this plugin, refs resolved, as (dict, where, via, kind).

        Each must be one of `kinds`; `via` is where it was named (the ref, or the object itself).
        """
        self.known.append(f"nested {' or '.join(kinds)}")
        found = []
        for key, value in self.d.items():
            if key in self.used or not isinstance(value, dict) or value.get("type") in VALUE_TYPES:
                continue
            self.used.add(key)
            via = object_where(value, self.d, self.where, key)
            obj, where = self.builder.resolve(value, via)
            kind = self.builder.kind_of(obj, where, kinds, via, f"inside the {self.name}")
            found.append((obj, where, via, kind))
        return found

    def finish(self):
        for key in self.d:
            if key not in self.used:
                raise self.at(key).error(
                    f"unknown property '{key}' for the {self.name}; it takes: "
                    f"{', '.join(self.known) or 'nothing'}")


# -- the builder -------------------------------------------------------------------------------
class Builder:
    """Turns one scene dict into a `Scene`; objects referenced twice are built once."""

    def __init__(self, root: dict, where: Where):
        self.root, self.where = root, where
        self.ids: dict[str, tuple[dict, Where]] = {}
        self.built: dict[int, object] = {}
        self._default_bsdf = None

    def plugin(self, d, where, kind) -> Plugin:
        return Plugin(self, d, where, kind)

    # references --------------------------------------------------------------------------
    def collect_ids(self):
        generated = self.root.generated if isinstance(self.root, Located) else set()
        for key, value in self.root.items():
            if key != "type" and isinstance(value, dict) and key not in generated:
                self.ids[key] = (value, object_where(value, self.root, self.where, key))
        for key, value in self.root.items():
            if isinstance(value, dict):
                self._nested_ids(value, object_where(value, self.root, self.where, key), top=True)

    def _nested_ids(self, d: dict, where: Where, top=False):
        ident = d.get("id")
        if ident is not None and not top and d.get("type") != "ref":
            if not isinstance(ident, str):
                raise where.error(f"an id must be a string, got {_describe(ident)}")
            if ident in self.ids:
                raise where.error(f"the id '{ident}' is used twice")
            self.ids[ident] = (d, where)
        for key, value in d.items():
            if isinstance(value, dict):
                self._nested_ids(value, object_where(value, d, where, key))

    def resolve(self, d: dict, where: Where):
        """Follow a {'type': 'ref', 'id': ...} to the object it names."""
        if d.get("type") != "ref":
            return d, where
        extra = set(d) - {"type", "id"}
        if extra:
            raise where.error(f"a ref takes only an 'id', found {sorted(extra)}")
        ident = d.get("id")
        if ident is None:
            raise where.error("a ref needs an 'id'")
        if ident not in self.ids:
            known = ", ".join(sorted(self.ids)) or "none"
            raise where.error(f"reference to an unknown id '{ident}' (ids defined: {known})")
        return self.ids[ident]

    def kind_of(self, d, where, kinds, via=None, context="here") -> str:
        """The kind of the plugin dict `d`, which must be one of `kinds`."""
        via = via or where
        if "type" not in d:
            raise where.error("this plugin has no 'type'")
        t = d["type"]
        declared = d.tag if isinstance(d, Located) else None
        problem = type_problem(t, (declared,) if declared else kinds)
        if problem:
            raise where.error(problem)
        kind = _KIND[t]
        if kind not in kinds:
            raise via.error(f"{_a(kind)} ('{t}') cannot go {context}; expected "
                            f"{' or '.join(_a(k) for k in kinds)}")
        return kind

    # the scene ---------------------------------------------------------------------------
    def build(self, params: dict | None = None) -> Scene:
        root, where = self.root, self.where
        if not isinstance(root, dict):
            raise where.error(f"a scene must be a dict, got {_describe(root)}")
        if root.get("type") != "scene":
            raise where.error(f"the top level must have 'type': 'scene', got {root.get('type')!r}")
        self.collect_ids()
        meshes, lights, environment, camera, spp, integrator = [], [], None, None, None, None
        sensor_where = integrator_where = None
        for key, value in root.items():
            if key == "type":
                continue
            at = entry_where(root, where, key)
            if not isinstance(value, dict):
                raise at.error(f"'{key}' must be a plugin dict with a 'type', got "
                               f"{_describe(value)}")
            ow = object_where(value, root, where, key)
            if value.get("type") == "ref":
                raise ow.error("a ref cannot stand at the top level of a scene")
            kind = self.kind_of(value, ow, ("shape", "bsdf", "emitter", "sensor", "integrator"),
                                context="at the top level of a scene (it belongs inside "
                                        "another plugin)")
            if kind == "shape":
                meshes.append(self.shape(key, value, ow))
            elif kind == "bsdf":
                self.bsdf_of(value, ow)
            elif kind == "emitter":
                t = value["type"]
                if t == "area":
                    raise ow.error("an area emitter must be attached to a shape (put it inside "
                                   "the shape)")
                if t == "constant":
                    if environment is not None:
                        raise ow.error("only one environment emitter can be specified per scene")
                    environment = self.constant(value, ow)
                elif t == "spot":
                    lights.append(self.spot(value, ow))
                else:
                    lights.append(self.point(value, ow))
            elif kind == "sensor":
                if camera is not None:
                    raise ow.error(f"a second sensor (the first: {sensor_where}); this renderer "
                                   "renders one sensor per scene")
                camera, spp = self.sensor(value, ow)
                sensor_where = ow
            else:
                if integrator is not None:
                    raise ow.error(f"a second integrator (the first: {integrator_where})")
                integrator, integrator_where = self.integrator(value, ow), ow
        if camera is None:
            raise where.error("the scene has no sensor; add a 'perspective' sensor with an "
                              "hdrfilm and a box rfilter")
        return Scene(meshes=meshes, camera=camera, spp=spp, integrator=integrator,
                     environment=environment, lights=lights, source=where.source,
                     params=params or {})

    # shapes ------------------------------------------------------------------------------
    def shape(self, name: str, d: dict, where: Where) -> Mesh:
        p = self.plugin(d, where, "shape")
        t = p.type
        to_world = p.matrix("to_world")
        flip = p.bool("flip_normals", False)
        if t == "disk":
            segments = p.int("segments", sh.DISK_SEGMENTS)
        elif t == "sphere":
            center = p.point("center", np.zeros(3))
            radius = p.float("radius", 1.0, positive=True)
            segments = p.int("segments", sh.SPHERE_SEGMENTS)
        elif t in ("obj", "ply"):
            filename = p.string("filename")
            face_normals = p.bool("face_normals", False)
            if t == "obj":
                p.bool("flip_tex_coords", True)      # no texture coordinates here: no effect
        bsdf = emitter = None
        for obj, ow, via, kind in p.objects(("bsdf", "emitter")):
            if kind == "bsdf":
                if bsdf is not None:
                    raise via.error(f"shape '{name}' has a second bsdf; a shape takes one")
                bsdf = self.bsdf_of(obj, ow)
            else:
                if emitter is not None:
                    raise via.error(f"shape '{name}' has a second emitter; a shape takes one")
                if obj["type"] != "area":
                    raise via.error(f"only an area emitter can be attached to a shape, got "
                                    f"'{obj['type']}' (put it at the top level of the scene)")
                emitter = self.area(obj, ow)
        p.finish()
        what = f"shape '{name}' ({t})"
        front_by_normals = True
        with located(where):
            if t == "rectangle":
                v, f, n = sh.rectangle()
            elif t == "cube":
                v, f, n = sh.cube()
            elif t == "disk":
                with located(p.at("segments")):
                    v, f, n = sh.disk(segments)
            elif t == "sphere":
                with located(p.at("segments")):
                    v, f, n = sh.sphere(segments)
                # Mitsuba: to_world · translate(center) · scale(radius)
                to_world = to_world @ tf.translate(center) @ tf.scale(radius)
                if not tf.is_similarity(to_world):
                    raise p.at("to_world").error(
                        f"the to_world of {what} has non-uniform scaling or shear, which a "
                        "sphere does not support (Mitsuba ignores it); use an obj or ply mesh")
            else:
                path = Path(filename).expanduser()
                if not path.is_absolute():
                    path = (where.base_dir or Path.cwd()) / path
                with located(p.at("filename")):
                    v, f, n = sh.read_mesh_file(path, t, filename, face_normals)
                front_by_normals = n is not None
            v, f, n = sh.place(v, f, n, to_world, flip, front_by_normals)
            if t in ("obj", "ply"):
                f, dropped = sh.drop_degenerate(v, f)
                if dropped and len(f):
                    warnings.warn(f"{where}: {what}: dropped {dropped} zero-area triangle(s)",
                                  stacklevel=2)
            sh.check_mesh(v, f, what)
            if t in ("obj", "ply") and n is None and not face_normals:
                # like Mitsuba: smooth normals from the world-space mesh the file lacked
                n = sh.angle_weighted_normals(v, f)
        if bsdf is None:
            bsdf = self.default_bsdf()
        return Mesh(name, v, f, bsdf, n, emitter)

    def default_bsdf(self):
        """Mitsuba's default for a shape without a bsdf: diffuse with reflectance 0.5."""
        if self._default_bsdf is None:
            self._default_bsdf = Diffuse([0.5, 0.5, 0.5])
        return self._default_bsdf

    # bsdfs and emitters ------------------------------------------------------------------
    def bsdf_of(self, d: dict, where: Where, via: Where | None = None):
        d, where = self.resolve(d, where)
        if id(d) in self.built:
            return self.built[id(d)]
        self.kind_of(d, where, ("bsdf",), via)
        p = self.plugin(d, where, "bsdf")
        bsdf = BSDF_BUILDERS[p.type](self, p)
        p.finish()
        self.built[id(d)] = bsdf
        return bsdf

    def area(self, d, where) -> AreaEmitter:
        p = self.plugin(d, where, "emitter")
        radiance = p.color("radiance", 1.0)
        p.finish()
        return AreaEmitter(radiance)

    def constant(self, d, where) -> ConstantEmitter:
        p = self.plugin(d, where, "emitter")
        radiance = p.color("radiance", 1.0)
        p.finish()
        return ConstantEmitter(radiance)

    def point(self, d, where) -> PointLight:
        p = self.plugin(d, where, "emitter")
        if p.has("position") and p.has("to_world"):
            raise where.error("a point light takes 'position' or 'to_world', not both")
        if p.has("to_world"):
            position = p.matrix("to_world")[:3, 3]
        else:
            position = p.point("position", np.zeros(3))
        intensity = p.color("intensity", 1.0)
        p.finish()
        return PointLight(position, intensity)

    def spot(self, d, where) -> SpotLight:
        p = self.plugin(d, where, "emitter")
        to_world = p.matrix("to_world")
        intensity = p.color("intensity", 1.0)
        cutoff = p.float("cutoff_angle", 20.0, positive=True)
        beam = p.float("beam_width", 0.75 * cutoff, nonnegative=True)
        if not (0 < cutoff < 180) or beam > cutoff:
            raise where.error(f"a spot light needs 0 < beam_width ≤ cutoff_angle < 180 degrees, got "
                              f"beam_width {beam}, cutoff_angle {cutoff}")
        p.finish()
        return SpotLight(to_world, intensity, cutoff, beam)

    # sensor ------------------------------------------------------------------------------
    def sensor(self, d, where):
        p = self.plugin(d, where, "sensor")
        to_world = p.matrix("to_world")
        if tf.has_scale(to_world):
            raise p.at("to_world").error("scale factors in the camera-to-world transform are "
                                         "not allowed (as in Mitsuba)")
        if p.has("fov") and p.has("focal_length"):
            raise where.error("give either a field of view ('fov') or a focal length "
                              "('focal_length'), not both")
        if p.has("focal_length") or not p.has("fov"):
            fov, fov_axis = self._focal_length_fov(p), "diagonal"
        else:
            fov = p.float("fov")
            if not 0 < fov < 180:
                raise p.at("fov").error(f"'fov' must be between 0 and 180 degrees, got {fov:g}")
            fov_axis = p.string("fov_axis", "x", FOV_AXES)
        near = p.float("near_clip", 0.01, positive=True)
        far = p.float("far_clip", 10000.0, positive=True)
        if far <= near:
            raise p.at("far_clip").error(f"far_clip ({far:g}) must exceed near_clip ({near:g})")
        p.float("focus_distance", far)              # a pinhole is in focus everywhere
        film = sampler = None
        for obj, ow, via, kind in p.objects(("film", "sampler")):
            if kind == "film":
                if film is not None:
                    raise via.error("the sensor has a second film")
                film = (obj, ow)
            else:
                if sampler is not None:
                    raise via.error("the sensor has a second sampler")
                sampler = (obj, ow)
        p.finish()
        if film is None:
            raise where.error("the sensor has no film: Mitsuba's default film uses a gaussian "
                              "rfilter, which this renderer does not have; add an hdrfilm with "
                              "a box rfilter")
        width, height = self.film(*film)
        spp = self.sampler(*sampler) if sampler is not None else 4
        camera = PerspectiveCamera(to_world, fov, fov_axis, width, height, near, far)
        return camera, spp

    @staticmethod
    def _focal_length_fov(p: Plugin) -> float:
        """Mitsuba's focal_length (35 mm equivalent, default 50mm) as a diagonal fov in degrees."""
        value = p._take("focal_length")
        if value is _MISSING:
            value = "50mm"
        text = str(value) if _is_number(value) else value
        match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*(mm)?\s*", text) \
            if isinstance(text, str) else None
        if match is None or float(match.group(1)) <= 0:
            raise p.at("focal_length").error(f"'focal_length' must be a length such as '50mm', "
                                             f"got {_describe(value)}")
        diagonal = math.hypot(36.0, 24.0)
        return math.degrees(2 * math.atan(diagonal / (2 * float(match.group(1)))))

    def film(self, d, where):
        p = self.plugin(d, where, "film")
        width = p.int("width", 768, minimum=1)
        height = p.int("height", 576, minimum=1)
        p.string("pixel_format", "rgb", ("rgb", "rgba"))
        p.string("component_format", "float16", ("float16", "float32"))
        p.string("file_format", "openexr", ("openexr", "exr"))
        filters = p.objects(("rfilter",))
        p.finish()
        if not filters:
            raise where.error("the film has no rfilter: Mitsuba's default is gaussian, which "
                              "this renderer does not have; add an explicit box rfilter "
                              "(XML: <rfilter type=\"box\"/>)")
        if len(filters) > 1:
            raise filters[1][2].error("the film has a second rfilter")
        obj, ow, _, _ = filters[0]
        f = self.plugin(obj, ow, "rfilter")
        radius = f.float("radius", 0.5)
        if radius != 0.5:
            raise f.at("radius").error(f"only the default box radius 0.5 (one pixel) is "
                                       f"supported, got {radius:g}")
        f.finish()
        return width, height

    def sampler(self, d, where) -> int:
        p = self.plugin(d, where, "sampler")
        n = p.int("sample_count", 4, minimum=1)
        t = p.type
        if t in ("stratified", "multijitter", "orthogonal"):
            p.bool("jitter", True)
        if t == "orthogonal":
            p.int("strength", 2, minimum=2)
        p.finish()
        if t == "independent":
            return n
        rounded = rounded_sample_count(t, n)
        warnings.warn(f"{where}: the '{t}' sampler is rendered with the "
                      f"independent sampler at its {rounded} samples per pixel (same expected "
                      "image, different noise)", stacklevel=2)
        return rounded

    # integrator --------------------------------------------------------------------------
    def integrator(self, d, where) -> IntegratorSpec:
        p = self.plugin(d, where, "integrator")
        params = {}
        if p.has("max_depth"):
            params["max_depth"] = p.int("max_depth", minimum=-1)
        if p.has("rr_depth"):
            params["rr_depth"] = p.int("rr_depth", minimum=1)
        if p.has("hide_emitters"):
            params["hide_emitters"] = p.bool("hide_emitters")
        for key, value in d.items():
            if key in p.used:
                continue
            if isinstance(value, dict) and value.get("type") not in VALUE_TYPES:
                raise p.at(key).error("nested plugins inside an integrator are not supported")
            params[key] = value.get("value") if isinstance(value, dict) else value
        return IntegratorSpec(p.type, params)


def rounded_sample_count(sampler: str, n: int) -> int:
    """The sample count Mitsuba actually takes for each of its samplers (it rounds it up).

    stratified: a square, ⌈√n⌉²; multijitter: ⌊√n⌋ columns of ⌈n / ⌊√n⌋⌉; ldsampler: a
    power of 4, at least 4; orthogonal: p² for the smallest prime p ≥ ⌈√n⌉.
    """
    if sampler == "stratified":
        return math.ceil(math.sqrt(n)) ** 2
    if sampler == "multijitter":
        cols = max(1, math.isqrt(n))
        return cols * math.ceil(n / cols)
    if sampler == "ldsampler":
        k = 4
        while k < n:
            k *= 4
        return k
    if sampler == "orthogonal":
        p = max(2, math.ceil(math.sqrt(n)))
        while any(p % q == 0 for q in range(2, math.isqrt(p) + 1)):
            p += 1
        return p * p
    return n


def build_scene(root: dict, where: Where, params: dict | None = None) -> Scene:
    """Build a Scene from a scene dict (plain, or `Located` from XML) found at `where`."""
    return Builder(root, where).build(params)


def load_dict(d: dict, source: str = "<dict>", base_dir=None) -> Scene:
    """Load a scene from a dict in Mitsuba 3's `load_dict` schema.

    `source` names the dict in error messages; relative mesh file names are resolved against
    `base_dir` (default: the current directory). Transforms may be 4×4 array-likes, the helpers
    of `renderer.scene.transform`, or objects with a `.matrix` (Mitsuba's ScalarTransform4f).
    """
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    return build_scene(d, Where(source, "scene", None, base))

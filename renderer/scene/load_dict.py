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
and error message. This module only resolves references and dispatches: each plugin dict is
built by the class registered for its type (`renderer.registry`), whose `from_props` reads its
properties through a `Properties` reader (`properties.py`); what a type is and why it cannot be
used comes from Mitsuba's catalogue (`catalogue.py`). `renderer plugins` lists what is supported
with the parameters each plugin reads.

As in Mitsuba, the role of a nested object comes from its plugin type, not from its key (a
shape's `'bsdf'` could be called anything), and a property the plugin does not read is an error.
At the top level: shapes, bsdfs and textures (to be referenced), emitters (`constant` is the
environment, at most one; `area` belongs inside a shape, or at the top level with an id that
one shape refs), one sensor and one integrator. A registered integrator is built by its `from_props` (nested
ones inside `moment` and `aov`); any other Mitsuba type is kept as an `IntegratorSpec`
(`max_depth`, `rr_depth` and `hide_emitters` checked, other parameters kept), which renders
only with one of ours chosen instead. A scene without a sensor is
an error (Mitsuba 3 loads it but has nothing to render).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import registry
from ..bsdfs import Diffuse
from .catalogue import a_kind, kind_of_type, type_problem
from .properties import (VALUE_TYPES, Located, Properties, Where, describe, entry_where,
                         object_where)
from .resolver import FileResolver
from .scene import IntegratorSpec, Scene

__all__ = ["load_dict", "build_scene", "Builder", "Where", "Located"]


class Builder:
    """Turns one scene dict into a `Scene`; objects referenced twice are built once."""

    def __init__(self, root: dict, where: Where):
        self.root, self.where = root, where
        self.ids: dict[str, tuple[dict, Where]] = {}
        self.built: dict[int, object] = {}
        self._default_bsdfs: dict = {}
        self._attached: dict[int, str] = {}

    # references --------------------------------------------------------------------------
    def collect_ids(self):
        generated = self.root.generated if isinstance(self.root, Located) else set()
        for key, value in self.root.items():
            if key != "type" and isinstance(value, dict) and key not in generated:
                self.ids[key] = (value, object_where(value, self.root, self.where, key))
        for key, value in self.root.items():
            if isinstance(value, dict):
                self._nested_ids(value, object_where(value, self.root, self.where, key), top=True)
        for target, (source, where) in getattr(self.root, "aliases", {}).items():
            if source not in self.ids:
                raise where.error(f"<alias>: unknown id '{source}'")
            if target in self.ids:
                raise where.error(f"<alias>: the id '{target}' is already used")
            self.ids[target] = self.ids[source]

    def _nested_ids(self, d: dict, where: Where, top=False):
        ident = d.get("id")
        if ident is not None and not top and d.get("type") != "ref":
            if not isinstance(ident, str):
                raise where.error(f"an id must be a string, got {describe(ident)}")
            if ident in self.ids:
                raise where.error(f"the id '{ident}' is used twice")
            self.ids[ident] = (d, where)
        for key, value in d.items():
            if isinstance(value, dict):
                self._nested_ids(value, object_where(value, d, where, key))

    def referenced(self) -> set[int]:
        """The objects (by `id` of their dict) that some `ref` names."""
        found, stack = set(), [self.root]
        while stack:
            d = stack.pop()
            if d.get("type") == "ref" and d.get("id") in self.ids:
                found.add(id(self.ids[d["id"]][0]))
            stack.extend(v for v in d.values() if isinstance(v, dict))
        return found

    def attach(self, emitter, where: Where, shape: str) -> None:
        """Record that the area `emitter` belongs to `shape`; a second shape is refused (an
        emitter has one surface, as in Mitsuba)."""
        first = self._attached.setdefault(id(emitter), shape)
        if first != shape:
            raise where.error(f"this area emitter is already attached to the shape '{first}'; "
                              "an area emitter belongs to one shape (give each its own)")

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
        kind = kind_of_type(t)
        if kind not in kinds:
            raise via.error(f"{a_kind(kind)} ('{t}') cannot go {context}; expected "
                            f"{' or '.join(a_kind(k) for k in kinds)}")
        return kind

    # dispatch ----------------------------------------------------------------------------
    def build_object(self, d: dict, where: Where, kind: str, ident: str | None = None):
        """Build the plugin dict `d` of `kind` with its registered class (once per dict)."""
        if id(d) in self.built:
            return self.built[id(d)]
        if kind == "integrator":
            obj = self.integrator(d, where)
        else:
            props = Properties(self, d, where, kind, ident)
            obj = registry.plugin_class(kind, d["type"]).from_props(props)
            props.finish()
        self.built[id(d)] = obj
        return obj

    def default_bsdf(self, black: bool = False):
        """Mitsuba's default for a shape without a bsdf: diffuse with reflectance 0.5, or 0 on a
        shape that emits (one shared object each)."""
        key = "black" if black else "gray"
        if key not in self._default_bsdfs:
            self._default_bsdfs[key] = Diffuse(np.zeros(3) if black else np.full(3, 0.5))
        return self._default_bsdfs[key]

    # the scene ---------------------------------------------------------------------------
    def build(self, params: dict | None = None) -> Scene:
        root, where = self.root, self.where
        if not isinstance(root, dict):
            raise where.error(f"a scene must be a dict, got {describe(root)}")
        check_plugin_types(root, where)
        if root.get("type") != "scene":
            raise where.error(f"the top level must have 'type': 'scene', got {root.get('type')!r}")
        self.collect_ids()
        referenced = self.referenced()
        meshes, lights, environment, camera, integrator = [], [], None, None, None
        sensor_where = integrator_where = None
        for key, value in root.items():
            if key == "type":
                continue
            at = entry_where(root, where, key)
            if not isinstance(value, dict):
                raise at.error(f"'{key}' must be a plugin dict with a 'type', got "
                               f"{describe(value)}")
            ow = object_where(value, root, where, key)
            if value.get("type") == "ref":
                raise ow.error("a ref cannot stand at the top level of a scene")
            kind = self.kind_of(value, ow, ("shape", "bsdf", "emitter", "sensor", "integrator",
                                            "texture", "medium", "phase", "volume"),
                                context="at the top level of a scene (it belongs inside "
                                        "another plugin)")
            if kind == "emitter" and getattr(registry.plugin_class("emitter", value["type"]),
                                             "attached_to_shape", False):
                if id(value) in referenced:
                    continue            # defined here, attached where a shape refs it
                raise ow.error(f"an {value['type']} emitter must be attached to a shape (put it "
                               "inside the shape, or give it an id and <ref> it from the shape)")
            if kind == "sensor" and camera is not None:
                raise ow.error(f"a second sensor (the first: {sensor_where}); this renderer "
                               "renders one sensor per scene")
            if kind == "integrator" and integrator is not None:
                raise ow.error(f"a second integrator (the first: {integrator_where})")
            obj = self.build_object(value, ow, kind, key)
            if kind == "texture":
                continue                # a definition: used where a plugin refs it
            if kind == "shape":
                # a shapegroup renders nothing by itself, an instance its placed copies
                meshes.extend(getattr(obj, "scene_meshes", [obj]))
            elif kind == "emitter" and getattr(obj, "is_environment", False):
                if environment is not None:
                    raise ow.error("only one environment emitter can be specified per scene")
                environment = obj
            elif kind == "emitter":
                lights.append(obj)
            elif kind == "sensor":
                camera, sensor_where = obj, ow
            elif kind == "integrator":
                integrator, integrator_where = obj, ow
        if camera is None:
            raise where.error("the scene has no sensor; add a 'perspective' sensor (with an "
                              "hdrfilm of the size you want)")
        spp = camera.sampler.sample_count if camera.sampler is not None else 4
        return Scene(meshes=meshes, camera=camera, spp=spp, integrator=integrator,
                     environment=environment, lights=lights, source=where.source,
                     params=params or {})

    # integrator --------------------------------------------------------------------------
    def integrator(self, d, where):
        """A registered integrator type through its `from_props`, like every plugin (nested
        integrators of `moment` and `aov` too); any other Mitsuba type is kept as an
        `IntegratorSpec` (its checked settings and the rest), which loads but renders only with
        an integrator of ours chosen instead (`--integrator`)."""
        cls = registry.plugin_class("integrator", d["type"])
        if cls is not None:
            props = Properties(self, d, where, "integrator")
            obj = cls.from_props(props)
            props.finish()
            return obj
        p = Properties(self, d, where, "integrator")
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
                raise p.at(key).error(f"nested plugins inside an integrator '{p.type}' are not "
                                      f"supported (integrators that take them: moment, aov)")
            params[key] = value.get("value") if isinstance(value, dict) else value
        return IntegratorSpec(p.type, params)


def check_plugin_types(d: dict, where: Where, seen=None) -> None:
    """Every nested dict's 'type' must be a string: checked once, before anything compares it
    (a numpy array there would make every comparison ambiguous). A dict nested in itself is
    refused too."""
    seen = set() if seen is None else seen
    if id(d) in seen:
        raise where.error("this dict contains itself")
    seen = seen | {id(d)}
    if "type" in d and not isinstance(d["type"], str):
        raise where.error(f"'type' must be a plugin name (a string), got {describe(d['type'])}")
    for key, value in d.items():
        if isinstance(value, dict):
            check_plugin_types(value, object_where(value, d, where, key), seen)


def build_scene(root: dict, where: Where, params: dict | None = None) -> Scene:
    """Build a Scene from a scene dict (plain, or `Located` from XML) found at `where`."""
    return Builder(root, where).build(params)


def load_dict(d: dict, source: str = "<dict>", base_dir=None) -> Scene:
    """Load a scene from a dict in Mitsuba 3's `load_dict` schema.

    `source` names the dict in error messages; relative file names are resolved against
    `base_dir` (default: the current directory). Transforms may be 4×4 array-likes, the helpers
    of `renderer.scene.transform`, or objects with a `.matrix` (Mitsuba's ScalarTransform4f).
    """
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    return build_scene(d, Where(source, "scene", None, FileResolver([base])))

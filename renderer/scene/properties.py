"""Where values come from, and typed access to one plugin's properties.

`Where` names a value's place for error messages (`file.xml:12 <float name="fov">` for XML,
`<dict> scene['floor']['bsdf']` for dicts); `Located` is a plugin dict parsed from XML that
remembers its element and the place of each entry. `Properties` is what a plugin's
`from_props(props)` reads its parameters from: `props.float("fov", 39.3)`,
`props.color("reflectance", 0.5)`, `props.plugins(("bsdf",))` ... Each getter checks the type
and range and raises a located `SceneError`; properties nobody read are an error at `finish()`.
"""
from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import spectra
from . import transform as tf
from .catalogue import a_kind, kind_of_type, type_problem
from .errors import SceneError

#: properties that are reflectances (albedos, tints, blend weights): at most 1 per channel.
#: Mitsuba's rgb variants refuse an rgb above 1 for them ("Invalid RGB reflectance value");
#: they accept a float above 1, which makes light from nothing: a closed scene then gains
#: energy at every bounce and long paths overflow float32 to Inf. We refuse both.
REFLECTANCE_KEYS = frozenset({"reflectance", "diffuse_reflectance", "specular_reflectance",
                              "specular_transmittance", "color0", "color1", "opacity", "weight"})
from .resolver import FileResolver

__all__ = ["Where", "Located", "Properties", "entry_where", "object_where", "located",
           "VALUE_TYPES", "MISSING", "describe", "is_number"]

_MISSING = MISSING = object()

#: dict types that are values (colours), not plugins
VALUE_TYPES = ("rgb", "spectrum", "uniform", "blackbody")


# -- where things are, for error messages ------------------------------------------------------
@dataclass(frozen=True)
class Where:
    """The place a value came from: a file and line with an element, or a dict key path."""

    source: str
    path: str
    line: int | None = None
    #: the scene's file resolver (relative file names of plugins); None: the current folder
    files: FileResolver | None = None

    def __str__(self):
        place = f"{self.source}:{self.line}" if self.line else self.source
        return f"{place} {self.path}"

    def error(self, message: str) -> SceneError:
        return SceneError(message, self.source, path=self.path, line=self.line)

    def child(self, key) -> "Where":
        return Where(self.source, f"{self.path}[{key!r}]", self.line, self.files)

    def resolve_file(self, name) -> Path:
        """A plugin's file name resolved as Mitsuba does (see `resolver.py`)."""
        return (self.files or FileResolver([Path.cwd()])).resolve(name)


class Located(dict):
    """A plugin dict parsed from XML: it knows its element (`where`, `tag`) and each entry's.

    `generated` holds the keys the parser invented for unnamed objects (they are not ids);
    `aliases` (a scene's) maps an `<alias as>` id to (the id it names, where).
    """

    def __init__(self, where: Where, tag: str | None = None):
        super().__init__()
        self.where = where
        self.tag = tag
        self.entry_where: dict[str, Where] = {}
        self.generated: set[str] = set()
        self.aliases: dict[str, tuple[str, Where]] = {}
        #: the next number to try for each base of a generated key (`fresh_key`)
        self.next_key: dict[str, int] = {}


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


def describe(value) -> str:
    """A short one-line description of a value for error messages (arrays repr on many lines)."""
    text = " ".join(repr(value).split())
    if len(text) > 40:
        text = text[:37] + "..."
    return f"{type(value).__name__} {text}"


def is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


# -- typed access to one plugin's properties ---------------------------------------------------
class Properties:
    """The properties of one plugin dict, read by the plugin's `from_props`.

    The getters convert and check one property each and remember that it was read; the loader
    calls `finish()` after `from_props`, which rejects the properties nobody read, as Mitsuba
    does. `ident` is the plugin's id or key in its parent (shapes name their mesh with it).
    A getter's `default` is returned as given when the property is absent; without a default
    the property is required.
    """

    def __init__(self, builder, d: dict, where: Where, kind: str, ident: str | None = None):
        self.builder = builder
        self.d, self.where, self.kind = d, where, kind
        self.type = d["type"]
        self.ident = ident if ident is not None else d.get("id")
        self.used = {"type", "id"}
        self.known: list[str] = []

    @property
    def name(self) -> str:
        return f"{self.kind} '{self.type}'"

    def at(self, key) -> Where:
        return entry_where(self.d, self.where, key)

    def has(self, key) -> bool:
        """Whether the property is given (the key counts as one this plugin takes)."""
        if key not in self.known:
            self.known.append(key)
        return key in self.d

    def _take(self, key):
        if key not in self.known:
            self.known.append(key)
        self.used.add(key)
        return self.d.get(key, _MISSING)

    def raw(self, key):
        """The value as given (marked as read), or `MISSING`: for plugins that parse it themselves."""
        return self._take(key)

    def _missing(self, key, default):
        if default is _MISSING:
            raise self.where.error(f"the {self.name} needs the property '{key}'")
        return default

    def float(self, key, default=_MISSING, *, positive=False, nonnegative=False):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not is_number(value):
            raise self.at(key).error(f"'{key}' must be a number, got {describe(value)}")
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
            raise self.at(key).error(f"'{key}' must be an integer, got {describe(value)}")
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
                                     f"{describe(value)}")
        return bool(value)

    def string(self, key, default=_MISSING, choices=None):
        value = self._take(key)
        if value is _MISSING:
            return self._missing(key, default)
        if not isinstance(value, str):
            raise self.at(key).error(f"'{key}' must be a string, got {describe(value)}")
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
                                     f"{describe(value)}")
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

    def color(self, key, default=_MISSING, *, nonnegative=True, mode="reflectance") -> np.ndarray:
        """An rgb triple from a float, 3 numbers, {'type': 'rgb'} or a spectrum.

        mode: what the colour is, which decides how a spectrum becomes rgb (see `spectra.py`):
        "reflectance" (albedos and tints), "emission" (radiance, intensity, irradiance) or
        "unbounded" (eta, k).
        """
        value = self._take(key)
        if value is _MISSING:
            value = self._missing(key, default)
        where = self.at(key)
        if isinstance(value, dict):
            via = object_where(value, self.d, self.where, key)
            target, target_where = self.builder.resolve(value, via)
            where = target_where if target.get("type") in VALUE_TYPES else via
            value = self._color_dict(key, target, where, mode)
        try:
            rgb = np.array(value, np.float64).reshape(-1)
        except (TypeError, ValueError):
            rgb = np.zeros(0)
        if isinstance(value, (str, bool)) or rgb.size not in (1, 3):
            raise where.error(f"'{key}' must be a colour (a float, 3 numbers, an rgb or a "
                              f"spectrum), got {describe(value)}")
        rgb = np.broadcast_to(rgb, (3,)).copy()
        if not np.all(np.isfinite(rgb)):
            raise where.error(f"'{key}' must be finite, got {rgb.tolist()}")
        if nonnegative and np.any(rgb < 0):
            raise where.error(f"'{key}' must not be negative, got {rgb.tolist()}")
        if mode == "reflectance" and key in REFLECTANCE_KEYS and np.any(rgb > 1):
            raise where.error(f"'{key}' is a reflectance and must lie in [0, 1] per channel, got "
                              f"{rgb.tolist()} (Mitsuba refuses an rgb above 1 too; above 1 a "
                              f"closed scene gains energy at every bounce)")
        return rgb

    def texture(self, key, default=_MISSING, mode="reflectance"):
        """A texture (`renderer.textures`): a nested texture plugin (`bitmap`, `checkerboard`),
        built through the registry, or a constant colour or float as a `ConstantTexture`."""
        from ..textures import ConstantTexture

        value = self._take(key)
        if isinstance(value, dict):
            via = object_where(value, self.d, self.where, key)
            target, target_where = self.builder.resolve(value, via)
            if target.get("type") not in VALUE_TYPES:
                self.builder.kind_of(target, target_where, ("texture",), via,
                                     f"as '{key}' of the {self.name}")
                return self.builder.build_object(target, target_where, "texture")
        if value is _MISSING and default is not _MISSING and not is_number(default) \
                and not isinstance(default, (list, tuple, np.ndarray)):
            return default
        return ConstantTexture(self.color(key, default, mode=mode))

    def _color_dict(self, key, d, where, mode):
        t = d.get("type")
        if t not in VALUE_TYPES:
            problem = type_problem(t, ("texture",)) if kind_of_type(t) in ("texture", "volume") \
                else f"'{key}' must be an rgb, a float or a spectrum, got type '{t}'"
            # a texture we have, where this plugin reads only a constant
            raise where.error(problem or f"'{key}' of the {self.name} takes a constant (an rgb, "
                                         f"a float or a spectrum), not a texture ('{t}'); a "
                                         f"textured '{key}' is not supported here yet")
        given = set(d) - {"type"}
        if t == "blackbody":
            return self._blackbody(key, d, where, mode)
        if t == "spectrum" and given == {"filename"}:
            name = d["filename"]
            with located(where):
                wl, values = spectra.read_spd(where.resolve_file(name), name)
            return spectra.spectrum_to_rgb(wl, values, mode)
        if given != {"value"}:
            raise where.error(f"'{key}': the {t} value needs exactly a 'value'"
                              + (" or a 'filename'" if t == "spectrum" else "")
                              + f", found {sorted(given)}")
        value = d["value"]
        if t in ("spectrum", "uniform") and is_number(value):
            return spectra.constant_to_rgb(value, mode)
        if t == "spectrum":
            try:
                pairs = np.asarray(value, np.float64).reshape(-1, 2)
            except (TypeError, ValueError):
                raise where.error(f"'{key}': a spectrum is one value or wavelength:value pairs, "
                                  f"got {describe(value)}") from None
            with located(where):
                wl, values = spectra.check_pairs(pairs)
            return spectra.spectrum_to_rgb(wl, values, mode)
        if t == "uniform":
            raise where.error(f"'{key}': a uniform spectrum takes one number, got "
                              f"{describe(value)}")
        return value

    def _blackbody(self, key, d, where, mode):
        """A black body's emission as rgb: temperature (K), wavelength_min/max (nm)."""
        if mode != "emission":
            raise where.error(f"'{key}': a blackbody spectrum is an emission spectrum (Mitsuba "
                              f"allows it only for emission); give {self.name} a colour here")
        unknown = set(d) - {"type", "temperature", "wavelength_min", "wavelength_max"}
        if unknown:
            raise where.error(f"unknown property '{sorted(unknown)[0]}' for the spectrum "
                              "'blackbody'; it takes: temperature, wavelength_min, wavelength_max")
        if "temperature" not in d:
            raise where.error("the spectrum 'blackbody' needs the property 'temperature' (K)")
        values = {}
        for name, default in (("temperature", None), ("wavelength_min", 360.0),
                              ("wavelength_max", 830.0)):
            v = d.get(name, default)
            if not is_number(v) or not np.isfinite(v) or v <= 0:
                raise where.error(f"'{name}' of the spectrum 'blackbody' must be a positive "
                                  f"number, got {describe(v)}")
            values[name] = float(v)
        if values["wavelength_min"] >= values["wavelength_max"]:
            raise where.error("the spectrum 'blackbody' needs wavelength_min < wavelength_max")
        return spectra.blackbody_to_rgb(values["temperature"], values["wavelength_min"],
                                        values["wavelength_max"])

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

    def plugin(self, key, kinds):
        """The nested plugin named `key` (a nested plugin or a ref), which must be one of
        `kinds`, built through the registry; None when the property is absent. For plugins
        whose role is their key, as a shape's `interior` and `exterior` media."""
        value = self._take(key)
        if value is _MISSING:
            return None
        if not isinstance(value, dict) or value.get("type") in VALUE_TYPES:
            raise self.at(key).error(f"'{key}' must be {' or '.join(a_kind(k) for k in kinds)} "
                                     f"(a nested plugin or a ref to one), got {describe(value)}")
        via = object_where(value, self.d, self.where, key)
        obj, where = self.builder.resolve(value, via)
        kind = self.builder.kind_of(obj, where, kinds, via, f"as '{key}' of the {self.name}")
        return self.builder.build_object(obj, where, kind)

    def plugins(self, kinds) -> list[tuple[str, object, Where]]:
        """The nested plugins of `kinds`, built (through the registry): (kind, object, via).

        A plugin referenced twice (`<ref>`) is built once and shared.
        """
        return [(kind, self.builder.build_object(obj, where, kind), via)
                for obj, where, via, kind in self.objects(kinds)]

    def mitsuba_name(self, key) -> str:
        """The name Mitsuba gives the nested object stored under `key`: its `name` (or dict
        key), or `_arg_N` for the N-th unnamed child object or ref in document order."""
        generated = [k for k in self.d if k in getattr(self.d, "generated", ())]
        return f"_arg_{generated.index(key)}" if key in generated else str(key)

    def named_plugins(self, kinds) -> list[tuple[str, object]]:
        """The nested plugins of `kinds`, built, with the names Mitsuba gives them."""
        before = set(self.used)
        found = self.plugins(kinds)
        keys = [k for k in self.d if k in self.used and k not in before]
        return [(self.mitsuba_name(k), obj) for k, (_, obj, _) in zip(keys, found)]

    def finish(self):
        for key in self.d:
            if key not in self.used:
                raise self.at(key).error(
                    f"unknown property '{key}' for the {self.name}; it takes: "
                    f"{', '.join(self.known) or 'nothing'}")

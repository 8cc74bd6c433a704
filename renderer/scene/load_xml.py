"""Mitsuba 3 XML scene files (`<scene version="3.0.0">`).

The file is parsed with expat (the parser under `xml.etree`), keeping the line of every element,
into the nested-dict form of `load_dict` (`Located` dicts that remember their element and line),
and then built by the same `build_scene` as dicts are. What the XML layer itself handles:

- `<default name="spp" value="64"/>` declares a parameter, `$spp` in any attribute value is
  replaced by it, and `load_file(path, spp=128)` (the command line's `-D spp=128`) overrides it.
  As in Mitsuba, a `$name` with no value is an error, and so is an override the scene never uses.
- Property tags: `integer`, `float`, `boolean`, `string`, `rgb`, `spectrum` (a constant value),
  `point`, `vector` and `transform`, whose children `translate`, `rotate`, `scale`, `matrix` and
  `lookat` are composed in document order, each applied after the previous ones.
- `<ref id="..."/>` (optionally with a `name`), `id` attributes, `<alias id="a" as="b"/>`.
- `<include filename="..."/>`: the including file's folder is tried first, then the search
  paths; the included file's root is a `<scene>` (its children join this scene) or one object.
- `<path value="..."/>` (directly inside the root): a search folder, relative to the file's own
  folder, put in front of the file resolver (`resolver.py`); in an included file only while
  that file is parsed. Mesh file names are resolved after parsing against the main file's
  folder and its search paths, as Mitsuba does.
- `version="x.y.z"` (three parts) on every file's root; any version is read, and below 2.0.0
  Mitsuba's upgrade is applied: camelCase property names become snake_case (`intIOR` →
  `int_ior`, `toWorld` → `to_world`) and diffuse's `diffuse_reflectance` is `reflectance`.
- `<spectrum>`: a constant, wavelength:value pairs, `type="blackbody"` with a `temperature`,
  or `filename` of a .spd file (read here,
  from the including file's folder first, as Mitsuba does); converted to rgb by the plugin
  (`spectra.py`).
"""
from __future__ import annotations

import re
from pathlib import Path
from xml.parsers import expat


from . import spectra
from .errors import SceneError
from .load_dict import build_scene
from .overrides import MITSUBA_OVERRIDES, apply_overrides
from .properties import Located, Where
from .resolver import FileResolver
from .xml_transform import TransformElements

__all__ = ["load_file", "load_string"]

OBJECT_TAGS = ("shape", "bsdf", "emitter", "sensor", "film", "rfilter", "sampler", "integrator",
               "texture", "medium", "phase", "volume")
PROPERTY_TAGS = ("integer", "float", "boolean", "string", "rgb", "spectrum", "point", "vector",
                 "transform")

_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_PARAM = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")
_VERSION = re.compile(r"([0-9]+)\.([0-9]+)\.([0-9]+)")
_CAMEL = re.compile(r"(?<=[a-z0-9])(?=[A-Z])")


class _Element:
    """An XML element with the line it starts on."""

    __slots__ = ("tag", "attrib", "children", "line", "source")

    def __init__(self, tag, attrib, line, source):
        self.tag, self.attrib, self.line, self.source = tag, attrib, line, source
        self.children: list[_Element] = []

    def describe(self) -> str:
        keys = [k for k in ("type", "name", "id") if k in self.attrib]
        return "<" + " ".join([self.tag] + [f'{k}="{self.attrib[k]}"' for k in keys]) + ">"


def _parse(data: bytes, source: str) -> _Element:
    """Parse XML bytes into `_Element`s, or raise a SceneError naming the line."""
    parser = expat.ParserCreate()
    stack: list[_Element] = []
    roots: list[_Element] = []

    def start(tag, attrib):
        el = _Element(tag, attrib, parser.CurrentLineNumber, source)
        (stack[-1].children if stack else roots).append(el)
        stack.append(el)

    def end(tag):
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except expat.ExpatError as e:
        raise SceneError(f"malformed XML: {expat.ErrorString(e.code)} (column {e.offset + 1})",
                         source, line=e.lineno) from None
    return roots[0]


class _Converter(TransformElements):
    """Turns XML elements into `Located` dicts, substituting parameters on the way."""

    def __init__(self, overrides: dict, resolver: FileResolver):
        self.overrides = {str(k): str(v) for k, v in overrides.items()}
        self.values: dict[str, str] = dict(self.overrides)
        self.used: set[str] = set()
        self.files: list[Path] = []
        self.versions: list[tuple[int, int, int]] = []
        self.resolver = resolver

    # -- helpers ---------------------------------------------------------------------------
    def where(self, el: _Element) -> Where:
        return Where(el.source, el.describe(), el.line, self.resolver)

    def fail(self, el: _Element, message: str) -> SceneError:
        return self.where(el).error(message)

    def attr(self, el: _Element, name: str, default=None, required=False) -> str | None:
        """An attribute's value with `$params` substituted."""
        if name not in el.attrib:
            if required:
                raise self.fail(el, f"missing the attribute '{name}'")
            return default
        value = el.attrib[name]

        def substitute(match):
            key = match.group(1)
            if key not in self.values:
                declared = ", ".join(sorted(self.values)) or "none"
                raise self.fail(el, f"undefined parameter ${key} in {name}=\"{value}\" "
                                    f"(declare it with <default name=\"{key}\" value=\"...\"/> or "
                                    f"pass {key}=...; parameters defined: {declared})")
            self.used.add(key)
            return self.values[key]

        return _PARAM.sub(substitute, value)

    def check_attrs(self, el: _Element, allowed):
        for name in el.attrib:
            if name not in allowed:
                raise self.fail(el, f"unexpected attribute '{name}' on <{el.tag}> "
                                    f"(allowed: {', '.join(allowed)})")

    def number(self, el: _Element, text: str, what: str) -> float:
        token = text.strip()
        if token.lower().lstrip("+-") in ("nan", "inf", "infinity"):
            raise self.fail(el, f"{what} '{text}' is not finite: NaN and Inf are not allowed")
        if not _FLOAT.fullmatch(token):
            raise self.fail(el, f"could not parse {what} '{text}' as a number")
        return float(token)

    def numbers(self, el: _Element, text: str, what: str, counts) -> list[float]:
        tokens = [t for t in re.split(r"[\s,]+", text.strip()) if t]
        if len(tokens) not in counts:
            raise self.fail(el, f"{what} needs {' or '.join(map(str, counts))} numbers, got "
                                f"{len(tokens)} in '{text}'")
        return [self.number(el, t, what) for t in tokens]

    # -- files -----------------------------------------------------------------------------
    def read(self, path: Path, shown: str, el: _Element | None = None) -> _Element:
        if not path.is_file():
            message = f"cannot read the scene file '{shown}': file not found"
            raise self.fail(el, message) if el is not None else SceneError(message, shown)
        return self.check_root(_parse(path.read_bytes(), shown), shown)

    def check_root(self, root: _Element, shown: str, scene_only: bool = True) -> _Element:
        """The root is a `<scene>` (an included file's may be one object) with a version
        of three parts; its version is pushed on `versions` (pop it when the file is done)."""
        if root.tag != "scene" and (scene_only or root.tag not in OBJECT_TAGS):
            raise SceneError(f"the root element must be <scene>, found <{root.tag}>", shown,
                             line=root.line)
        version = root.attrib.get("version")
        if version is None:
            raise SceneError(f'<{root.tag}> is missing the version attribute (write <scene '
                             'version="3.0.0">)', shown, line=root.line)
        match = _VERSION.fullmatch(version.strip())
        if match is None:
            raise SceneError(f"<{root.tag} version=\"{version}\">: not a version number of three "
                             "parts like 3.0.0", shown, line=root.line)
        if root.tag == "scene":
            self.check_attrs(root, ("version",))
        self.versions.append(tuple(int(g) for g in match.groups()))
        return root

    def property_name(self, name: str, owner_type: str | None) -> str:
        """Mitsuba's upgrade of files older than 2.0.0: camelCase names become snake_case."""
        if self.versions and self.versions[-1] < (2, 0, 0):
            name = _CAMEL.sub("_", name).lower()
            if owner_type == "diffuse" and name == "diffuse_reflectance":
                name = "reflectance"
        return name

    def convert_file(self, path: Path, shown: str) -> Located:
        self.files.append(path.resolve())
        root = self.read(path, shown)
        scene = Located(Where(shown, "<scene>", root.line, self.resolver), "scene")
        scene["type"] = "scene"
        self.scene_children(root, scene)
        self.files.pop()
        self.versions.pop()
        return scene

    def scene_children(self, root: _Element, scene: Located, included: bool = False):
        """The children of a `<scene>` (or of an included one) into the scene dict."""
        added = []
        for el in root.children:
            if el.tag == "path":
                self.check_attrs(el, ("value",))
                folder = self.files[-1].parent / self.attr(el, "value", required=True)
                self.resolver.prepend(folder)
                added.append(folder)
            elif el.tag == "alias":
                self.check_attrs(el, ("id", "as"))
                source, target = self.attr(el, "id", required=True), self.attr(el, "as", required=True)
                if target in scene or target in scene.aliases:
                    raise self.fail(el, f"<alias>: the id '{target}' is already used")
                scene.aliases[target] = (source, self.where(el))
            elif el.tag == "default":
                self.check_attrs(el, ("name", "value"))
                name = self.attr(el, "name", required=True)
                value = el.attrib.get("value")
                if value is None:
                    raise self.fail(el, "missing the attribute 'value'")
                if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
                    raise self.fail(el, f"'{name}' is not a valid parameter name")
                self.values.setdefault(name, value)
            elif el.tag == "include":
                self.include(el, scene)
            elif el.tag in OBJECT_TAGS:
                self.check_attrs(el, ("type", "id", "name"))
                self.add_object(el, scene)
            elif el.tag in PROPERTY_TAGS or el.tag == "ref":
                raise self.fail(el, f"<{el.tag}> cannot stand directly inside <scene>; put it "
                                    "inside the plugin it belongs to")
            else:
                raise self.fail(el, f"unknown tag <{el.tag}> in <scene> (supported: shape, "
                                    "bsdf, emitter, sensor, integrator, texture, default, "
                                    "include, path, alias)")
        if included:
            for folder in added:
                self.resolver.remove(folder)

    def add_object(self, el: _Element, scene: Located):
        obj = self.object(el)
        ident = self.attr(el, "id")
        if ident is not None:
            if ident in scene:
                raise self.fail(el, f"the id '{ident}' is used twice")
            key = ident
        else:
            key = self.fresh_key(scene, obj["type"])
            scene.generated.add(key)
        scene[key] = obj
        scene.entry_where[key] = obj.where

    @staticmethod
    def fresh_key(d: Located, base: str) -> str:
        # the next free "base_k": counting on from the last one handed out keeps a scene of n
        # unnamed shapes linear in n (the search from 0 was quadratic: 1000 lights, 0.4 s)
        k = d.next_key.get(base, 0)
        while f"{base}_{k}" in d:
            k += 1
        d.next_key[base] = k + 1
        return f"{base}_{k}"

    def include(self, el: _Element, scene: Located):
        self.check_attrs(el, ("filename",))
        filename = self.attr(el, "filename", required=True)
        tried = self.resolver.candidates(filename, first=self.files[-1].parent)
        path = next((p for p in tried if p.is_file()), None)
        if path is None:
            raise self.fail(el, f"cannot read the included file '{filename}': file not found "
                                f"(looked in {', '.join(str(p.parent) for p in tried)})")
        if path.resolve() in self.files:
            raise self.fail(el, f"'{filename}' includes itself")
        if len(self.files) > 15:
            raise self.fail(el, "includes are nested more than 15 deep")
        shown = str(path)
        self.files.append(path.resolve())
        root = self.check_root(_parse(path.read_bytes(), shown), shown, scene_only=False)
        if root.tag == "scene":
            self.scene_children(root, scene, included=True)
        else:
            self.add_object(root, scene)
        self.files.pop()
        self.versions.pop()

    # -- plugins and properties ------------------------------------------------------------
    def object(self, el: _Element) -> Located:
        t = self.attr(el, "type", required=True)
        obj = Located(self.where(el), el.tag)
        obj["type"] = t
        for child in el.children:
            if child.tag in PROPERTY_TAGS:
                key, value = self.property(child)
                key = self.property_name(key, t)
            elif child.tag in OBJECT_TAGS:
                self.check_attrs(child, ("type", "id", "name"))
                value = self.object(child)
                ident = self.attr(child, "id")
                if ident is not None:
                    value["id"] = ident
                key = self.attr(child, "name") or self.fresh_key(obj, f"_{child.tag}")
                if self.attr(child, "name") is None:
                    obj.generated.add(key)
            elif child.tag == "ref":
                self.check_attrs(child, ("id", "name"))
                value = Located(self.where(child), None)
                value["type"] = "ref"
                value["id"] = self.attr(child, "id", required=True)
                key = self.attr(child, "name") or self.fresh_key(obj, "_ref")
                if self.attr(child, "name") is None:
                    obj.generated.add(key)
            elif child.tag in ("default", "include"):
                raise self.fail(child, f"<{child.tag}> must be directly inside <scene>")
            else:
                raise self.fail(child, f"unknown tag <{child.tag}> inside <{el.tag}> (supported: "
                                       f"{', '.join(PROPERTY_TAGS + OBJECT_TAGS[:8] + ('ref',))})")
            if key in obj:
                raise self.fail(child, f"the property '{key}' is given twice in {el.describe()}")
            obj[key] = value
            obj.entry_where[key] = self.where(child)
        return obj

    def property(self, el: _Element):
        tag = el.tag
        if tag == "transform":
            self.check_attrs(el, ("name",))
            return self.attr(el, "name", required=True), self.transform(el)
        if tag == "spectrum" and "type" in el.attrib:
            # a spectrum plugin (`blackbody`): its properties are child elements
            self.check_attrs(el, ("name", "type"))
            spectrum = self.object(el)
            if spectrum["type"] != "blackbody":
                raise self.fail(el, f"spectrum type '{spectrum['type']}' is not supported "
                                    "(supported: blackbody; or give a value or a filename)")
            return self.attr(el, "name", required=True), spectrum
        if tag == "spectrum":
            self.check_attrs(el, ("name", "value", "filename"))
        elif tag in ("point", "vector"):
            self.check_attrs(el, ("name", "value", "x", "y", "z"))
        else:
            self.check_attrs(el, ("name", "value"))
        if el.children:
            raise self.fail(el, f"<{tag}> cannot have child elements")
        name = self.attr(el, "name", required=True)
        if tag in ("point", "vector"):
            return name, self.vector(el, default=None)
        if tag == "spectrum" and "filename" in el.attrib:
            if "value" in el.attrib:
                raise self.fail(el, "give a spectrum either a value or a filename")
            # read now, as Mitsuba does while parsing: from the folder of the file that included
            # this one (this file's own folder for the main file), then the search paths
            filename = self.attr(el, "filename")
            path = self.resolver.resolve(filename, first=self.files[max(len(self.files) - 2, 0)].parent)
            try:
                wl, values = spectra.read_spd(path, filename)
            except SceneError as e:
                raise self.fail(el, e.detail) from None
            return name, {"type": "spectrum", "value": list(zip(wl.tolist(), values.tolist()))}
        text = self.attr(el, "value", required=True)
        if tag == "integer":
            if not _INT.fullmatch(text.strip()):
                raise self.fail(el, f"could not parse '{text}' as an integer")
            return name, int(text)
        if tag == "float":
            return name, self.number(el, text, name)
        if tag == "boolean":
            lowered = text.strip().lower()
            if lowered not in ("true", "false"):
                raise self.fail(el, f"could not parse '{text}' as a boolean: it must be true or "
                                    "false")
            return name, lowered == "true"
        if tag == "string":
            return name, text
        if tag == "rgb":
            return name, {"type": "rgb", "value": self.numbers(el, text, name, (1, 3))}
        # a spectrum: one constant value, or wavelength:value pairs
        tokens = [t for t in re.split(r"[\s,]+", text.strip()) if t]
        if len(tokens) == 1 and ":" not in tokens[0]:
            return name, {"type": "spectrum", "value": self.number(el, tokens[0], name)}
        pairs = []
        for token in tokens:
            parts = token.split(":")
            if len(parts) != 2:
                raise self.fail(el, f"could not parse the spectrum '{text}': expected one value "
                                    "or wavelength:value pairs")
            pairs.append(tuple(self.number(el, x, name) for x in parts))
        try:
            spectra.check_pairs(pairs)
        except SceneError as e:
            raise self.fail(el, e.detail) from None
        return name, {"type": "spectrum", "value": pairs}

    def check_overrides(self, source: str) -> dict:
        """The overrides the file never used that Mitsuba users pass anyway (spp, resx, ...:
        `overrides.MITSUBA_OVERRIDES`), to be applied to the scene; any other is an error."""
        unused = sorted(set(self.overrides) - self.used - set(MITSUBA_OVERRIDES))
        if unused:
            declared = sorted(self.used | (set(self.values) - set(self.overrides)))
            raise SceneError(f"parameter {', '.join(unused)} was given but the scene never uses "
                             f"${unused[0]} (its parameters: {', '.join(declared) or 'none'}; "
                             f"{', '.join(MITSUBA_OVERRIDES)} apply to any scene)", source)
        return {k: v for k, v in self.overrides.items()
                if k in MITSUBA_OVERRIDES and k not in self.used}


def load_file(path, **params):
    """Load a Mitsuba 3 XML scene file into a `Scene`.

    `params` override the file's `<default>` parameters (strings or numbers, like `-D name=value`
    on the command line); spp, resx, resy, integrator and max_depth apply even where the file
    does not use them (`overrides.py`). Relative file names are resolved against the file's
    folder and its `<path>` folders (`resolver.py`).
    """
    shown = str(path)
    conv = _Converter(params, FileResolver([Path(path).resolve().parent]))
    root = conv.convert_file(Path(path), shown)
    apply_overrides(root, conv.check_overrides(shown), shown)
    effective = {k: v for k, v in conv.values.items()}
    return build_scene(root, root.where, params=effective)


def load_string(text: str, base_dir=None, source: str = "<string>", **params):
    """Load a scene from XML text; relative file names are resolved against `base_dir` (default:
    the current folder) and `source` names the text in error messages."""
    base = (Path(base_dir) if base_dir is not None else Path.cwd()).resolve()
    conv = _Converter(params, FileResolver([base]))
    conv.files.append(base / source)
    root = conv.check_root(_parse(text.encode("utf-8"), source), source)
    scene = Located(Where(source, "<scene>", root.line, conv.resolver), "scene")
    scene["type"] = "scene"
    conv.scene_children(root, scene)
    conv.versions.pop()
    apply_overrides(scene, conv.check_overrides(source), source)
    return build_scene(scene, scene.where, params=dict(conv.values))

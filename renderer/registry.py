"""The plugin registry: which class implements each Mitsuba plugin type, by kind.

A plugin is a class registered under its kind and Mitsuba name::

    @register("bsdf", "diffuse")
    class Diffuse(BSDF):
        '''Mitsuba's `diffuse` ... (user documentation)

        Parameters:
        - reflectance (color, 0.5): the albedo ρ
        '''

        @classmethod
        def from_props(cls, props):          # a renderer.scene.properties.Properties
            return cls(props.color("reflectance", 0.5))

        def to_mitsuba(self) -> dict:        # the Mitsuba load_dict fragment
            return {"type": "diffuse", "reflectance": rgb(self.reflectance)}

The loader looks the class up with `plugin_class(kind, name)`, calls `from_props` and then checks
that every property was read. The reference exporter calls `to_mitsuba()`. `renderer plugins`
and the loader's error messages list what is registered here. Each kind's package (`renderer.bsdfs`,
`renderer.emitters`, ...) imports its plugin modules explicitly in its `__init__`, and
`load_plugins()` imports every such package, so that the registry is complete.

This module imports nothing else of the renderer, so any module may import it.
"""
from __future__ import annotations

import importlib
import re

__all__ = ["KINDS", "PLUGIN_PACKAGES", "register", "plugin_class", "registered", "load_plugins",
           "parameters"]

#: the plugin kinds of Mitsuba 3, in the order `renderer plugins` prints them
KINDS = ("shape", "bsdf", "emitter", "sensor", "film", "rfilter", "sampler", "integrator",
         "texture", "medium", "phase", "volume")

#: the packages whose __init__ imports (and so registers) the plugins of one or more kinds;
#: a new kind's package is added here
PLUGIN_PACKAGES = ("renderer.shapes", "renderer.bsdfs", "renderer.emitters", "renderer.sensors",
                   "renderer.films", "renderer.samplers", "renderer.integrators", "renderer.textures",
                   "renderer.media", "renderer.phase", "renderer.volumes")

_REGISTRY: dict[str, dict[str, type]] = {kind: {} for kind in KINDS}
_loaded = False


def register(kind: str, *names: str):
    """Class decorator: register the class as the plugin `kind`/`name` (one or more names).

    The class must have a `from_props(props)` classmethod and (except shapes, which export their
    triangles) a `to_mitsuba()` method. A name registered twice is an error.
    """
    if kind not in _REGISTRY:
        raise ValueError(f"unknown plugin kind '{kind}'; kinds: {', '.join(KINDS)}")
    if not names:
        raise ValueError("register(kind, name): give the Mitsuba plugin name")

    def decorate(cls):
        if not callable(getattr(cls, "from_props", None)):
            raise TypeError(f"plugin {cls.__name__} has no from_props(props) classmethod")
        for name in names:
            known = _REGISTRY[kind].get(name)
            if known is not None and known is not cls:
                raise ValueError(f"{kind} '{name}' is registered twice: {known.__module__}."
                                 f"{known.__name__} and {cls.__module__}.{cls.__name__}")
            _REGISTRY[kind][name] = cls
        cls.plugin_kind = kind
        # the class's own names (a subclass registered under another name does not inherit its
        # parent's)
        own = cls.__dict__.get("plugin_names", ())
        cls.plugin_names = own + tuple(n for n in names if n not in own)
        return cls

    return decorate


def load_plugins() -> None:
    """Import every plugin package so that the registry is complete (once per process)."""
    global _loaded
    if not _loaded:
        for package in PLUGIN_PACKAGES:
            importlib.import_module(package)
        _loaded = True


def plugin_class(kind: str, name: str):
    """The class registered for `kind`/`name`, or None."""
    load_plugins()
    return _REGISTRY.get(kind, {}).get(name)


def registered(kind: str) -> dict[str, type]:
    """Mitsuba name -> class of every registered plugin of `kind` (a copy, sorted by name)."""
    load_plugins()
    return dict(sorted(_REGISTRY.get(kind, {}).items()))


_PARAM = re.compile(r"^\s*[-*]\s+`?([A-Za-z_][A-Za-z0-9_]*)`?\s*(\(([^)]*)\))?\s*:?\s*(.*)$")


def parameters(cls) -> list[tuple[str, str, str]]:
    """The documented parameters of a plugin: (name, "type, default", description) per line.

    They come from the `Parameters:` block of the class docstring, one `- name (type, default):
    text` line each (continuation lines are indented further); the conformance tests check
    that this list and the properties `from_props` reads agree.
    """
    doc = cls.__doc__ or ""
    lines = doc.splitlines()
    out: list[list[str]] = []
    inside = False
    for line in lines:
        if line.strip() == "Parameters:":
            inside = True
            continue
        if not inside:
            continue
        if not line.strip():
            if out:
                break
            continue
        m = _PARAM.match(line)
        if m and line.lstrip().startswith(("-", "*")):
            out.append([m.group(1), (m.group(3) or "").strip(), m.group(4).strip()])
        elif out:
            out[-1][2] = (out[-1][2] + " " + line.strip()).strip()
        else:
            break
    return [tuple(p) for p in out]

"""The scenes shipped with the package (`renderer/scenes/*.xml`), loadable by name.

Each is a plain Mitsuba 3 XML file that Mitsuba itself loads unchanged, with a box pixel filter so
that a Mitsuba render of it is a reference for ours, and `<default>` parameters (`spp`, `res`,
...) that `load_builtin(name, spp=...)` or the command line's `-D spp=...` override.
"""
from __future__ import annotations

from pathlib import Path

from .errors import SceneError
from .load_xml import load_file

SCENES_DIR = Path(__file__).resolve().parent.parent / "scenes"

#: name -> (file in renderer/scenes/, one-line description)
_SCENES = {
    "cornell-box": ("cornell-box.xml",
                    "Mitsuba's mi.cornell_box(): two boxes, red and green walls, one area light "
                    "(box filter)"),
    "furnace-sphere": ("furnace-sphere.xml",
                       "a diffuse sphere (reflectance 0.5) under a uniform white sky: every pixel "
                       "on it is 0.5"),
    "point-light-plane": ("point-light-plane.xml",
                          "a diffuse square lit by one point light: "
                          "L = (rho/pi) I cos(theta) / r^2"),
}

#: name -> path of the scene file
BUILTIN_SCENES = {name: SCENES_DIR / filename for name, (filename, _) in _SCENES.items()}


def list_builtins() -> list[tuple[str, str]]:
    """(name, one-line description) of every built-in scene, sorted by name."""
    return [(name, _SCENES[name][1]) for name in sorted(_SCENES)]


def builtin_path(name: str) -> Path:
    """The file of the built-in scene `name`."""
    if name not in BUILTIN_SCENES:
        raise SceneError(f"no built-in scene '{name}' (built-ins: "
                         f"{', '.join(sorted(BUILTIN_SCENES))})", "<builtin>")
    return BUILTIN_SCENES[name]


def load_builtin(name: str, **params):
    """Load the built-in scene `name`; `params` override its `<default>` parameters."""
    return load_file(builtin_path(name), **params)

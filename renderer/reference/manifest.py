"""The reference folder: what should be built (`references.toml`) and what was (`manifest.json`).

`reference/references.toml` has one table per reference: its scene file (relative to the
folder), the `<default>` parameters to override, the samples per pixel and a description.
`reference/manifest.json` records, for every reference built, the SHA-256 of the scene file and
of every file it references (meshes, includes), the Mitsuba version and variant, spp, chunks,
seeds, resolution, render time and the measured noise. A reference is *stale* when any of
those files changed, when its definition changed, or when its image is missing or altered.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib

DEFINITIONS = "references.toml"
MANIFEST = "manifest.json"


def default_dir() -> Path:
    """The reference folder: $RENDERER_REFERENCE_DIR, else `reference/` at the top of the
    repository this package runs from (an editable install), else `reference/` in the current
    directory.
    """
    env = os.environ.get("RENDERER_REFERENCE_DIR")
    if env:
        return Path(env)
    repo = Path(__file__).resolve().parents[2] / "reference"
    if repo.is_dir():
        return repo
    return Path.cwd() / "reference"


@dataclass
class Definition:
    """One reference to build: name, scene file (as written, relative to the folder), params."""

    name: str
    scene: str
    params: dict = field(default_factory=dict)
    spp: int = 8192
    description: str = ""

    def scene_path(self, folder: Path) -> Path:
        return (Path(folder) / self.scene).resolve()

    def as_dict(self) -> dict:
        return {"scene": self.scene, "params": dict(self.params), "spp": int(self.spp),
                "description": self.description}


def load_definitions(folder: Path) -> dict[str, Definition]:
    """The references listed in `folder/references.toml` (empty if there is no such file)."""
    path = Path(folder) / DEFINITIONS
    if not path.exists():
        return {}
    with open(path, "rb") as fh:
        try:
            data = tomllib.load(fh)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"{path}: {exc}") from None
    out = {}
    for name, table in data.items():
        if not isinstance(table, dict) or "scene" not in table:
            raise ValueError(f"{path}: [{name}] needs a 'scene' file")
        unknown = sorted(set(table) - {"scene", "params", "spp", "description"})
        if unknown:
            raise ValueError(f"{path}: [{name}] has unknown keys {', '.join(unknown)} "
                             "(allowed: scene, params, spp, description)")
        out[name] = Definition(name, str(table["scene"]), dict(table.get("params", {})),
                               int(table.get("spp", 8192)), str(table.get("description", "")))
    return out


def load_manifest(folder: Path) -> dict:
    """{name: entry} from `folder/manifest.json` (empty if there is none yet)."""
    path = Path(folder) / MANIFEST
    if not path.exists():
        return {}
    with open(path, encoding="utf-8") as fh:
        try:
            data = json.load(fh)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not valid JSON ({exc})") from None
    return data.get("references", {})


def save_manifest(folder: Path, entries: dict) -> None:
    """Write the manifest atomically (to a temporary file, then renamed), names sorted."""
    path = Path(folder) / MANIFEST
    data = {"about": "Mitsuba 3 references; rebuild with `renderer reference build`, verify "
                     "with `renderer reference check`",
            "references": {k: entries[k] for k in sorted(entries)}}
    tmp = path.with_suffix(".json.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(data, fh, indent=2, sort_keys=False)
        fh.write("\n")
    os.replace(tmp, path)


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


_PARAM = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")


def referenced_files(scene_file: Path, params: dict | None = None) -> list[Path]:
    """The scene file and every file it references, recursively through `<include>`.

    A reference is a `filename` attribute (`<include filename=...>`, `<spectrum filename=...>`)
    or a `<string name="filename" value=...>` (mesh and texture files); `$name` parameters are
    replaced by `params` or the file's `<default>` values. Files are resolved against the folder
    of the file that names them.
    """
    seen: list[Path] = []

    def visit(path: Path, values: dict):
        path = path.resolve()
        if path in seen:
            return
        seen.append(path)
        if path.suffix.lower() != ".xml" or not path.exists():
            return
        try:
            root = ElementTree.parse(path).getroot()
        except ElementTree.ParseError as exc:
            raise ValueError(f"{path}: not well-formed XML ({exc})") from None
        local = dict(values)
        for el in root.iter("default"):
            local.setdefault(el.get("name"), el.get("value"))

        def resolve(text: str) -> Path:
            text = _PARAM.sub(lambda m: str(local.get(m.group(1), m.group(0))), text)
            p = Path(text)
            return p if p.is_absolute() else path.parent / p

        for el in root.iter():
            if el.tag in ("include", "spectrum") and el.get("filename"):
                visit(resolve(el.get("filename")), local)
            elif el.tag == "string" and el.get("name") == "filename" and el.get("value"):
                visit(resolve(el.get("value")), local)

    visit(Path(scene_file), {k: str(v) for k, v in (params or {}).items()})
    return seen


def _shown(path: Path, folder: Path) -> str:
    """A path relative to the reference folder when that is shorter, for the manifest."""
    try:
        return os.path.relpath(path, Path(folder).resolve())
    except ValueError:
        return str(path)


def scene_hashes(scene_file: Path, folder: Path, params: dict | None = None) -> dict[str, str]:
    """{file (relative to the folder): sha256} of the scene and everything it references.

    A missing referenced file is recorded as "missing", so that it makes the entry stale.
    """
    out = {}
    for path in referenced_files(scene_file, params):
        out[_shown(path, folder)] = sha256_file(path) if path.exists() else "missing"
    return out


def stale_reasons(name: str, entry: dict, folder: Path,
                  definition: Definition | None = None) -> list[str]:
    """Why the entry `name` no longer matches its scene files and definition ([] if fresh)."""
    folder = Path(folder)
    reasons = []
    scene_file = (folder / entry["scene"]).resolve()
    if not scene_file.exists():
        return [f"its scene file {entry['scene']} does not exist"]
    now = scene_hashes(scene_file, folder, entry.get("params"))
    then = entry.get("files", {})
    for f in sorted(set(now) | set(then)):
        if f not in then:
            reasons.append(f"{f} is now referenced by the scene")
        elif f not in now:
            reasons.append(f"{f} is no longer referenced by the scene")
        elif now[f] != then[f]:
            reasons.append(f"{f} changed" if now[f] != "missing" else f"{f} is missing")
    if definition is not None:
        wanted = definition.as_dict()
        chunks = entry.get("chunks") or 1
        built = dict(entry)
        if entry.get("spp") == -(-int(wanted["spp"]) // chunks) * chunks:
            built["spp"] = wanted["spp"]  # the build rounds spp up to whole chunks
        for key in ("scene", "params", "spp"):
            if wanted[key] != built.get(key):
                reasons.append(f"its definition's {key} is {wanted[key]!r}, the build used "
                               f"{built.get(key)!r}")
    image = folder / entry.get("image", f"{name}.exr")
    if not image.exists():
        reasons.append(f"its image {image.name} is missing")
    elif entry.get("image_sha256") and sha256_file(image) != entry["image_sha256"]:
        reasons.append(f"its image {image.name} differs from the one built")
    return reasons

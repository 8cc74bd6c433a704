"""The survey of scene files written by others: how many load and render, and why the rest do not.

`renderer survey FOLDER` copies FOLDER to a scratch folder, and for every scene file in it
(a manifest `MANIFEST.tsv` with a `local` column names them; without one every *.xml not under
an `include/` folder) loads it with our loader and renders one sample per pixel of a 16×16 window
in the middle of its film. A mesh, image or spectrum file the scene names but the folder lacks
is replaced by a tiny placeholder of the same format (a quad at a height from its name, a 2×2
grey image, a flat spectrum),
so that what is measured is the scene language and the plugins, not the assets; the report
lists every placeholder made. With `--mitsuba` each file is also loaded by Mitsuba 3 (its
scalar_rgb variant) with the same placeholders: a refusal both renderers share is the file's.

Outcomes: `rendered`; `plugin` (a plugin type we do not have), `parameter` (a property of a
plugin we do not read), `language` (any other loader refusal: the scene language itself),
`render` (loaded but the render raised: a bug) — each with its one-line reason, and the
reasons counted by frequency.
"""
from __future__ import annotations

import copy
import csv
import re
import shutil
import tempfile
import zlib
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import registry
from .errors import SceneError
from .scene import IntegratorSpec

__all__ = ["survey", "SurveyRow", "make_placeholder"]

_MISSING = (re.compile(r"file not found \(looked for (.+?)\)$"),
            re.compile(r"(?:^|: )(/\S+): no such image file"),
            re.compile(r"cannot read (?:spectrum|\.spd) file .*?\(looked for (.+?)\)"))
_PLUGIN = re.compile(r"unknown (\w+) type '([^']+)'|(\w+) type '([^']+)' is not supported")
_TEXTURED = re.compile(r"'([^']+)' of the (\w+) '([^']+)' takes a constant")
_PARAMETER = re.compile(r"unknown property '([^']+)' for the (\w+) '([^']+)'")
_WHERE = re.compile(r"^\S+?:\d+ (<[^>]*>: )?")

#: a unit quad in z = 0 facing +z, with uvs (the placeholder mesh)
_QUAD_V = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
_QUAD_F = np.array([[0, 1, 2], [0, 2, 3]])


@dataclass
class SurveyRow:
    """One scene file's outcome: `outcome` is rendered/plugin/parameter/language/render."""

    file: str
    outcome: str
    reason: str = ""
    placeholders: tuple = ()
    mitsuba: str = ""

    def key(self) -> str:
        """The refusal reason without the file and line (what the counts group by)."""
        return self.outcome if self.outcome == "rendered" else f"{self.outcome}: {self.reason}"


def make_placeholder(path: Path) -> bool:
    """Write a tiny file of `path`'s format; False for a format we have no placeholder for."""
    from ..imageio import write_exr

    path.parent.mkdir(parents=True, exist_ok=True)
    ext = path.suffix.lower()
    # each placeholder mesh at its own height (from its name), so that two of them in one
    # scene are not coplanar (which surface a ray meets first would be arbitrary)
    lift = 0.05 * (zlib.crc32(path.name.encode()) % 16)
    quad = _QUAD_V + [0.0, 0.0, lift]
    grey = np.full((2, 2, 3), 0.5, np.float32)
    if ext == ".obj":
        lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in quad]
        lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "vn 0 0 1"]
        lines += ["f " + " ".join(f"{i + 1}/{i + 1}/1" for i in tri) for tri in _QUAD_F]
        path.write_text("\n".join(lines) + "\n")
    elif ext == ".ply":
        # with vertex colours (Mitsuba's `vertex_color` attribute, which mesh_attribute reads)
        head = ["ply", "format ascii 1.0", "element vertex 4", "property float x",
                "property float y", "property float z", "property float red",
                "property float green", "property float blue", "element face 2",
                "property list uchar int vertex_indices", "end_header"]
        body = [f"{x:g} {y:g} {z:g} 0.5 0.5 0.5" for x, y, z in quad]
        body += [f"3 {a} {b} {c}" for a, b, c in _QUAD_F]
        path.write_text("\n".join(head + body) + "\n")
    elif ext == ".serialized":
        from ..shapes.serialized import write_serialized

        # several copies, so that any small shape_index finds a mesh
        write_serialized(path, [(quad, _QUAD_F, None)] * 8)
    elif ext == ".exr":
        write_exr(path, grey)
    elif ext in (".hdr", ".rgbe", ".pic"):
        # flat (uncompressed) RGBE scanlines: 0.5 is mantissa 128 with exponent 128
        pixels = bytes([128, 128, 128, 128]) * 4
        path.write_bytes(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n" + pixels)
    elif ext in (".png", ".jpg", ".jpeg", ".bmp", ".tga"):
        from PIL import Image

        Image.fromarray(np.full((2, 2, 3), 128, np.uint8)).save(path)
    elif ext == ".spd":
        path.write_text("400 1\n700 1\n")
    else:
        return False
    return True


def _missing_file(message: str) -> Path | None:
    for pattern in _MISSING:
        m = pattern.search(message)
        if m:
            return Path(m.group(1))
    return None


def _classify(message: str) -> tuple[str, str]:
    m = _PLUGIN.search(message)
    if m:
        kind, name = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), m.group(4))
        return "plugin", f"{kind} '{name}'"
    m = _TEXTURED.search(message)
    if m:
        return "parameter", f"{m.group(2)} '{m.group(3)}': textured '{m.group(1)}'"
    m = _PARAMETER.search(message)
    if m:
        return "parameter", f"{m.group(2)} '{m.group(3)}': '{m.group(1)}'"
    first = message.splitlines()[0]
    return "language", _WHERE.sub("", first).split(";")[0][:160]


def tiny_window(scene, size: int = 16):
    """`scene` with its camera rendering only a size×size window in the middle of its film
    (the film's field of view kept: the crop window of `hdrfilm`)."""
    camera = copy.copy(scene.camera)
    w, h = min(size, camera.full_width), min(size, camera.full_height)
    camera.crop_x, camera.crop_y = (camera.full_width - w) // 2, (camera.full_height - h) // 2
    camera.width, camera.height, camera._grid = w, h, None
    small = copy.copy(scene)
    small.camera = camera
    return small


def _mitsuba_missing(message: str, path: Path) -> Path | None:
    """The file or folder a Mitsuba load error says is missing (as `path`'s folder sees it)."""
    m = re.search(r'<path>: folder "(.+?)" not found', message)
    if m:
        (path.parent / m.group(1)).mkdir(parents=True, exist_ok=True)
        return path.parent / m.group(1)
    m = re.search(r'\[FileStream\] "(.+?)"', message)
    if m:
        return path.parent / m.group(1)
    m = re.search(r'(?:OBJ|PLY|serialized) file "(.+?)"', message)
    if m:
        # Mitsuba names only the file's base name: find the property that names it
        for xml in path.parent.rglob("*.xml"):
            found = re.search(r'value="([^"]*' + re.escape(Path(m.group(1)).name) + '")',
                              xml.read_text(errors="replace"))
            if found:
                return path.parent / found.group(1).rstrip('"')
    return None


def _attempt(path: Path, made: list, load, missing_of=lambda message, path: _missing_file(message)):
    """Load `path` with `load`, making placeholders for missing files; the loaded object or
    the exception that stopped it."""
    for _ in range(64):
        try:
            return load(path)
        except Exception as error:   # noqa: BLE001 - every refusal is a survey outcome
            missing = missing_of(str(error), path)
            if missing is not None and missing.is_dir():
                made.append(str(missing) + "/")
                continue
            if missing is None or missing.exists() or not make_placeholder(missing):
                return error
            made.append(str(missing))
    return RuntimeError("too many missing files")


def _mitsuba_load(path: Path, made: list) -> str:
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    result = _attempt(path, made, lambda p: mi.load_file(str(p)), _mitsuba_missing)
    if isinstance(result, Exception):
        return "refuses: " + re.sub(r"\s+", " ", str(result)).strip()[:200]
    return "loads"


def survey(folder, mitsuba: bool = False, size: int = 16, keep: Path | None = None) -> list[SurveyRow]:
    """Survey the scene files of `folder` (see the module's docstring); `keep`: the scratch
    folder to copy into (default: a fresh temporary one)."""
    import renderer

    folder = Path(folder)
    work = Path(keep or tempfile.mkdtemp(prefix="survey-")) / folder.name
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(folder, work)
    manifest = work / "MANIFEST.tsv"
    if manifest.exists():
        names = [r["local"] for r in csv.DictReader(manifest.open(), delimiter="\t")]
    else:
        names = sorted(str(p.relative_to(work)) for p in work.rglob("*.xml"))
    names = [n for n in names if "include/" not in n and "/fragments/" not in n]
    rows = []
    for name in names:
        path = work / name
        made: list = []
        loaded = _attempt(path, made, renderer.load_file)
        row = SurveyRow(name, "rendered")
        if isinstance(loaded, SceneError):
            row.outcome, row.reason = _classify(str(loaded))
        elif isinstance(loaded, Exception):
            row.outcome, row.reason = "render", f"load raised {type(loaded).__name__}: {loaded}"
        elif isinstance(loaded.integrator, IntegratorSpec) and \
                registry.plugin_class("integrator", loaded.integrator.type) is None:
            row.outcome = "plugin"
            row.reason = (f"integrator '{loaded.integrator.type}' (the scene loads; it renders "
                          "with one of ours, --integrator)")
        else:
            try:
                image = renderer.render(tiny_window(loaded, size), spp=1, seed=0,
                                        progress=False).image
                if not np.all(np.isfinite(image)):
                    row.outcome, row.reason = "render", "the image holds NaN or Inf"
            except Exception as error:   # noqa: BLE001
                row.outcome, row.reason = "render", f"{type(error).__name__}: {error}"[:200]
        if mitsuba:
            row.mitsuba = _mitsuba_load(path, made)
        row.placeholders = tuple(str(Path(m).relative_to(work)) if Path(m).is_relative_to(work)
                                 else m for m in made)
        rows.append(row)
    return rows


def report(rows: list[SurveyRow]) -> str:
    """The survey as text: one line per file, the totals, and the reasons by frequency."""
    lines = []
    for r in rows:
        extra = f"  [Mitsuba {r.mitsuba}]" if r.mitsuba else ""
        lines.append(f"{r.outcome:9s} {r.file}" + (f": {r.reason}" if r.reason else "") + extra)
    counts = Counter(r.outcome for r in rows)
    lines.append("")
    lines.append(f"{counts['rendered']} of {len(rows)} rendered; " + ", ".join(
        f"{n} {k}" for k, n in counts.most_common() if k != "rendered"))
    if any(r.mitsuba for r in rows):
        both = [r for r in rows if r.mitsuba == "loads"]
        lines.append(f"Mitsuba 3 loads {len(both)} of {len(rows)}; of those we render "
                     f"{sum(r.outcome == 'rendered' for r in both)}")
    lines.append("")
    lines.append("refusals by frequency:")
    for key, n in Counter(r.key() for r in rows if r.outcome != "rendered").most_common():
        lines.append(f"  {n:3d}  {key}")
    made = sorted({m for r in rows for m in r.placeholders})
    if made:
        lines.append("")
        lines.append(f"placeholders made for {len(made)} missing asset files: " + ", ".join(made))
    return "\n".join(lines)

"""The student copy as its student meets it: which exercises are still open, what the default
render may use, and the README the export writes.

A copy made by `renderer course export` carries a manifest (`.course-export.json`) listing the
regions it stubbed. An exercise is *open* while its region still raises `ExerciseNotImplemented`
(the student has not replaced the stub), *finished* once it does not. A chapter is finished
when none of its exercises is open.

The default render of a student copy (`renderer render` without `--integrator`) uses only the
chapters the student has finished: when the scene's integrator belongs to a chapter at or after
the first open one, it falls back to the most complete integrator of an earlier chapter
(`FALLBACKS`) and says so. Course chapters build on each other, so an integrator of chapter c
needs the exercises of chapters up to c; one that still reaches a stub is skipped for the next.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .export import read_manifest
from .regions import RegionError, parse_regions, read_source, split_lines

__all__ = ["OpenExercise", "open_exercises", "package_root", "FALLBACKS", "default_integrators",
           "student_readme"]

#: the integrators a student copy's default render falls back to, most complete first
FALLBACKS = ("path", "path_bsdf", "path_recursive", "hemisphere", "emission")

_STUB = "raise ExerciseNotImplemented("


@dataclass(frozen=True)
class OpenExercise:
    item: str
    chapter: int
    file: str        # relative to the copy, e.g. renderer/integrators/russian_roulette.py
    function: str    # e.g. russian_roulette
    line: int        # of the BEGIN marker

    def where(self) -> str:
        return f"{self.file}:{self.function}"


def package_root() -> Path:
    """The checkout the running `renderer` package was imported from."""
    return Path(__file__).resolve().parents[2]


def open_exercises(root: str | os.PathLike | None = None) -> list[OpenExercise] | None:
    """The open exercises of the student copy at `root` (default: the imported checkout), by
    chapter and line; None when `root` is not a student copy (a solution repository)."""
    root = Path(root) if root is not None else package_root()
    manifest = read_manifest(root)
    if manifest is None:
        return None
    files = sorted({entry["file"] for entry in manifest.get("stubbed", [])})
    found = []
    for rel in files:
        path = root / rel
        try:
            text = read_source(path)
            regions = parse_regions(path, text, display=rel)
        except (OSError, RegionError):
            continue  # a file the student broke is reported by the tests, not here
        lines = split_lines(text)
        for region in regions:
            body = lines[region.begin:region.end - 1]
            if any(line.strip().startswith(_STUB) for line in body):
                found.append(OpenExercise(region.item, region.chapter, rel, region.function,
                                          region.begin))
    return sorted(found, key=lambda e: (e.chapter, e.file, e.line))


def default_integrators(wanted: str, chapter_of: dict[str, int],
                        exercises: list[OpenExercise]) -> list[str]:
    """The integrators a student copy's default render may try, in order: `wanted` (the scene's)
    if it belongs to a chapter before the first open one, then the earlier-chapter FALLBACKS."""
    if not exercises:
        return [wanted]
    first_open = min(e.chapter for e in exercises)
    names = [wanted] + [name for name in FALLBACKS if name != wanted]
    return [name for name in names if chapter_of.get(name, 99) < first_open]


def _chapter_folders(root: Path) -> dict[int, Path]:
    folders = {}
    for folder in sorted((root / "chapters").glob("[0-9][0-9]-*")):
        if folder.is_dir():
            folders[int(folder.name[:2])] = folder
    return folders


def student_readme(root: Path, first: int, last: int, stubbed: list, titles: dict[int, str],
                   texts: dict[str, str]) -> str:
    """The README of a student copy of chapters `first`..`last` (Markdown).

    `stubbed`: the regions replaced by stubs; `titles`: chapter number -> title; `texts`: item
    id -> what the item asks for.
    """
    folders = _chapter_folders(root)
    span = f"chapter {first}" if first == last else f"chapters {first} to {last}"
    chapters = list(range(first, last + 1))
    grade = " ".join(f"--chapter {n}" for n in chapters)
    lines = [f"# Your copy of the course: {span}", ""]
    for n in chapters:
        if n in titles:
            lines.append(f"**Chapter {n} — {titles[n]}**  ")
    lines += [
        "",
        f"This is the course's renderer with the exercises of {span} taken out: they are yours "
        "to write. Everything else is complete and working — the earlier chapters' solutions, "
        "the later chapters (they keep theirs unless the copy was exported `--through` them), "
        "the tests and the Mitsuba references — so you are never blocked by code you have not "
        "reached.",
        "",
        "## Set up (once)",
        "",
        "```sh",
        'python3 -m venv .venv && .venv/bin/pip install -e ".[test]"',
        "```",
        "",
        "## The lesson",
        "",
    ]
    for n in chapters:
        folder = folders.get(n)
        if folder is not None:
            rel = folder.relative_to(root).as_posix()
            demo = (f" Its figure: `.venv/bin/python {rel}/demo.py`."
                    if (folder / "demo.py").is_file() else "")
            lines.append(f"- `{rel}/README.md`.{demo}")
    lines += ["", "## Your exercises", "",
              "Each one is a block between `# BEGIN EXERCISE <id>` and `# END EXERCISE` inside a "
              "library function. Today it holds a stub that raises `ExerciseNotImplemented`; "
              "replace the stub with your code and keep the two marker lines.", ""]
    for region in stubbed:
        what = texts.get(region.item, "")
        lines.append(f"- `{region.file.as_posix()}:{region.function}` (line {region.begin}) — "
                     f"`{region.item}`" + (f": {what}" if what else ""))
    lines += [
        "",
        "## Checking your work",
        "",
        "```sh",
        f".venv/bin/renderer grade {grade}",
        "```",
        "",
        "prints the checklist: ✓ the item's tests pass, ✗ a test failed (with the measured reason "
        "and a hint), **TODO** the exercise still raises its stub. **TODO is expected**: it "
        "means you have not written that exercise yet, not that something is broken.",
        "",
        f"- A hint is a nudge first. `renderer grade {grade} --hint 2` (or 3) shows the closer "
        "ones; an item that keeps failing unlocks them by itself.",
        f"- `renderer grade {grade} --html report.html` writes a report with your render beside "
        "the reference.",
        "- `renderer render` renders the Cornell box. While an exercise is open it uses only the "
        "chapters you have finished, and says which; once all are done it renders the scene's "
        "own integrator.",
        "",
        "The renderer's full documentation (rendering Mitsuba scenes, comparing, benchmarks) is "
        "in `docs/USAGE.md`.",
        "",
    ]
    return "\n".join(lines)

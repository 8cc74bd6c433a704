"""The student copy of the course, and putting solutions back into one.

`export(root, dest, chapter=N, through=M)` copies the project (see `repo.project_files`: no
.git, environments, caches, nor the chapters' `mutants/` folders) and, in the copy, replaces the
solution inside every exercise region of chapters N..M with a stub:

    def eval(self, wo, wi):
        # BEGIN EXERCISE ch04.lambertian-brdf
        from renderer.course.exercise import ExerciseNotImplemented
        raise ExerciseNotImplemented('ch04.lambertian-brdf', 'What is f for light ...',
                                     file='renderer/bsdfs/diffuse.py', function='Diffuse.eval')
        # END EXERCISE

The marker lines stay, so a solution can be pasted (or `restore`d) back. Regions of the other
chapters keep their solutions: earlier chapters so that a student is never blocked by them;
later ones too, unless `through` reaches them (export with `through` = the last chapter to hide
every later solution as well).

`restore(dest, source)` copies region bodies from `source` into the matching regions of `dest`
(same file, same item, same position): it puts the solutions back into an export, or carries a
student's finished exercises from one export into the next (`chapters=[N]`).
"""
from __future__ import annotations

import ast
import json
import os
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

from .checklist import all_items, load_checklists
from .regions import Region, find_regions, read_source, split_lines
from .repo import copy_project, project_files

__all__ = ["export", "restore", "read_manifest", "ExportError", "ExportResult", "stub_lines",
           "replace_regions", "MANIFEST"]

MANIFEST = ".course-export.json"  # written into the copy: which chapters are exercises there


class ExportError(ValueError):
    """An export or restore that cannot be done; names the region or file at fault."""


@dataclass
class ExportResult:
    dest: Path
    files: list[Path] = field(default_factory=list)      # copied, relative to dest
    stubbed: list[Region] = field(default_factory=list)  # regions replaced by stubs


def stub_lines(region: Region, hint: str) -> list[str]:
    """The stub that replaces a region's solution (without line endings)."""
    return [f"{region.indent}from renderer.course.exercise import ExerciseNotImplemented",
            f"{region.indent}raise ExerciseNotImplemented({region.item!r}, {hint!r}, "
            f"file={region.file.as_posix()!r}, function={region.function!r})"]


def replace_regions(text: str, regions: Iterable[Region],
                    body: Callable[[Region], list[str]]) -> str:
    """`text` with the lines between each region's markers replaced by `body(region)`."""
    first = text.find("\n")
    newline = "\r\n" if first > 0 and text[first - 1] == "\r" else "\n"
    lines = split_lines(text)
    for region in sorted(regions, key=lambda r: r.begin, reverse=True):
        lines[region.begin:region.end - 1] = body(region)
    return newline.join(lines) + (newline if text.endswith("\n") else "")


def _check_parses(path: Path, text: str, what: str) -> None:
    try:
        ast.parse(text, filename=str(path))
    except SyntaxError as exc:  # the region's placement does not allow this body there
        raise ExportError(f"{path}:{exc.lineno}: {what} does not parse: {exc.msg}") from exc


def export(repo_root: str | os.PathLike, dest: str | os.PathLike, chapter: int,
           through: int | None = None, package: str = "renderer",
           force: bool = False) -> ExportResult:
    """Write the student copy for chapters `chapter`..`through` (default: just `chapter`).

    Every region of those chapters must name an item of a checklist (its first hint goes into
    the stub). `dest` must be outside the source tree and must not exist or be empty, unless
    `force`. The copy's README.md is the student's (`student.student_readme`); the project's
    README moves to docs/USAGE.md. Returns what was copied and stubbed.
    """
    root = Path(repo_root).resolve()
    target = Path(dest).resolve()
    if target == root or target in root.parents:
        raise ExportError(f"{target} is the source repository or contains it: export into a "
                          f"folder of its own")
    if root in target.parents and not force:
        raise ExportError(f"{target} is inside the source repository {root}: export outside it "
                          f"(or pass --force)")
    last = chapter if through is None else through
    if last < chapter:
        raise ExportError(f"--through {last} is before --chapter {chapter}")
    chapters = load_checklists(root)
    known = {c.number for c in chapters}
    if chapter not in known:
        raise ExportError(f"chapter {chapter} has no checklist under {root / 'chapters'} "
                          f"(chapters with one: {sorted(known)})")
    items = all_items(chapters)
    chosen = [r for r in find_regions(root, package) if chapter <= r.chapter <= last]
    unknown = [r for r in chosen if r.item not in items]
    if unknown:
        raise ExportError("exercise regions naming items that no checklist defines: "
                          + ", ".join(f"{r.where()} ({r.item})" for r in unknown))

    project = set(project_files(root))
    outside = [r for r in chosen if r.file not in project]
    if outside:
        raise ExportError("exercise regions in files that are not part of the project copy "
                          "(ignored by git?): " + ", ".join(r.where() for r in outside))
    by_file: dict[Path, list[Region]] = defaultdict(list)
    for region in chosen:
        by_file[region.file].append(region)
    stubbed = {}  # every stubbed file is built and parsed before anything is written
    for rel, regions in by_file.items():
        text = replace_regions(read_source(root / rel), regions,
                               lambda r: stub_lines(r, items[r.item].hint))
        _check_parses(root / rel, text, "the exported file")
        stubbed[rel] = text

    dest = Path(dest)
    try:
        result = ExportResult(dest.resolve(), copy_project(root, dest, overwrite=force), chosen)
    except FileExistsError as exc:
        raise ExportError(str(exc)) from exc
    for rel, text in stubbed.items():
        (dest / rel).write_text(text, encoding="utf-8", newline="")
    readme = dest / "README.md"
    if readme.is_file():
        usage = dest / "docs" / "USAGE.md"
        usage.parent.mkdir(parents=True, exist_ok=True)
        usage.write_text(readme.read_text(encoding="utf-8"), encoding="utf-8")
    from .student import student_readme  # (student.py reads the manifest this module writes)

    titles = {c.number: c.title for c in chapters}
    texts = {item_id: item.text for item_id, item in items.items()}
    readme.write_text(student_readme(root, chapter, last, chosen, titles, texts),
                      encoding="utf-8")
    (dest / MANIFEST).write_text(json.dumps({
        "chapter": chapter, "through": last,
        "stubbed": [{"item": r.item, "file": r.file.as_posix(), "function": r.function}
                    for r in chosen],
    }, indent=2) + "\n", encoding="utf-8")
    return result


def read_manifest(root: str | os.PathLike) -> dict | None:
    """The export manifest of a student copy, or None for a solution repository."""
    path = Path(root) / MANIFEST
    if not path.is_file():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


def _keyed(regions: list[Region]) -> dict[tuple[Path, str, int], Region]:
    """Regions by (file, item, how many regions of that item came before it in the file)."""
    count: dict[tuple[Path, str], int] = defaultdict(int)
    keyed = {}
    for region in regions:
        key = (region.file, region.item)
        keyed[(region.file, region.item, count[key])] = region
        count[key] += 1
    return keyed


def _reindent(lines: list[str], old: str, new: str) -> list[str]:
    return [new + line[len(old):] if line.startswith(old) else line for line in lines]


def restore(student_dest: str | os.PathLike, solution_root: str | os.PathLike,
            chapters: Iterable[int] | None = None, package: str = "renderer") -> list[Region]:
    """Copy region bodies from `solution_root` into the matching regions of `student_dest`.

    Regions match by file, item and position among that item's regions in the file. With
    `chapters`, only regions of those chapters are restored. Every restored region must exist
    in `solution_root`. Returns the regions of `student_dest` whose body changed.
    """
    dest, source = Path(student_dest), Path(solution_root)
    wanted = None if chapters is None else set(chapters)
    targets = [r for r in find_regions(dest, package) if wanted is None or r.chapter in wanted]
    sources = _keyed(find_regions(source, package))
    keyed_targets = _keyed(targets)
    missing = [key for key in keyed_targets if key not in sources]
    if missing:
        raise ExportError(f"{source} has no region for: "
                          + ", ".join(f"{file} {item} (#{n + 1})" for file, item, n in missing))
    changed = []
    by_file: dict[Path, list[tuple[Region, Region]]] = defaultdict(list)
    for key, region in keyed_targets.items():
        by_file[region.file].append((region, sources[key]))
    for rel, pairs in by_file.items():
        source_lines = split_lines(read_source(source / rel))
        text = read_source(dest / rel)
        lines = split_lines(text)
        bodies = {}
        for region, origin in pairs:
            body = _reindent(source_lines[origin.begin:origin.end - 1], origin.indent,
                             region.indent)
            bodies[region] = body
            if body != lines[region.begin:region.end - 1]:
                changed.append(region)
        new = replace_regions(text, bodies, bodies.__getitem__)
        if new != text:
            _check_parses(dest / rel, new, "the restored file")
            (dest / rel).write_text(new, encoding="utf-8", newline="")
    return changed

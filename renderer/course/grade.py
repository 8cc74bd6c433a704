"""Grading: run a chapter's tests in a fresh pytest process and collect its checklist.

    from renderer.course.grade import grade
    result = grade(chapter=5, json_path="results.json", html_path="report.html")
    result.returncode, result.score, result.max_score, result.items["ch05.cosine-sampling"]

The tests run as `python -m pytest tests -m "not slow" --chapter N` in the repository's root
(the checklist prints at the end of pytest's output). Without `chapter`, a student copy made by
`course export` grades the chapters it was exported for; a solution repository grades them all.

Graded hints: each unfinished item shows its first hint; `hint=N` shows hints up to level N, and
an item that failed in earlier runs earns the next level every `FAILS_PER_LEVEL` failing runs
(counted in `PROGRESS`, a small JSON file in the graded copy; a passing run resets the count).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

from .export import read_manifest
from .repo import find_root

__all__ = ["grade", "GradeResult", "run_pytest", "PROGRESS", "FAILS_PER_LEVEL"]

PROGRESS = ".course-progress.json"   # failing runs per item, for the graded hints
FAILS_PER_LEVEL = 2                  # failing runs of an item that unlock its next hint


@dataclass
class GradeResult:
    returncode: int       # 0 every item passed (or did not run), 1 some item failed or is TODO,
                          # else pytest's exit code (interrupted, usage error, ...)
    chapters: list[dict] = field(default_factory=list)   # from the plugin's raw dump
    tests: list[dict] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    seeds: list[dict] | None = None      # the lesson's closing skills, when all their items ran

    @property
    def score(self) -> float:
        return sum(c["score"] for c in self.chapters)

    @property
    def max_score(self) -> float:
        return sum(c["max_score"] for c in self.chapters)

    @property
    def items(self) -> dict[str, dict]:
        """Item id -> {"id", "status", "reason", "tests"}."""
        return {i["id"]: i for c in self.chapters for i in c["items"]}


def run_pytest(root: str | os.PathLike, args: Sequence[str], dump_path: str | os.PathLike,
               capture: bool = False, timeout: float | None = None
               ) -> subprocess.CompletedProcess:
    """`python -m pytest ARGS --checklist-dump DUMP` in `root`, importing the package from `root`.

    The working directory and PYTHONPATH both point at `root`, so that the copy being graded is
    the one imported even when another checkout is installed in the environment.
    """
    root = Path(root).resolve()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(root)] + ([env["PYTHONPATH"]]
                                                       if env.get("PYTHONPATH") else []))
    env["PYTHONDONTWRITEBYTECODE"] = "1"   # a rewritten file must never meet a stale .pyc
    command = [sys.executable, "-m", "pytest", *args, "--checklist-dump", str(dump_path)]
    return subprocess.run(command, cwd=root, env=env, timeout=timeout, text=True,
                          capture_output=capture)


def _chapters(chapter, root: Path) -> list[int]:
    if chapter is None:
        manifest = read_manifest(root)
        if manifest is None:
            return []
        return list(range(manifest["chapter"], manifest["through"] + 1))
    if isinstance(chapter, int):
        return [chapter]
    return list(chapter)


def _read_progress(root: Path) -> dict[str, int]:
    try:
        data = json.loads((root / PROGRESS).read_text(encoding="utf-8"))
        return {str(k): int(v) for k, v in data.get("failed_runs", {}).items()}
    except (OSError, ValueError, AttributeError):
        return {}


def _write_progress(root: Path, failed_runs: dict[str, int]) -> None:
    data = {"about": "failing `renderer grade` runs per checklist item (they unlock hints)",
            "failed_runs": {k: v for k, v in sorted(failed_runs.items()) if v}}
    try:
        (root / PROGRESS).write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    except OSError:
        pass  # a read-only copy (an autograder) simply does not count


def earned_levels(failed_runs: dict[str, int]) -> dict[str, int]:
    """Hint level per item from its earlier failing runs: 1, then +1 per FAILS_PER_LEVEL."""
    return {item: 1 + n // FAILS_PER_LEVEL for item, n in failed_runs.items()}


def grade(chapter: int | Iterable[int] | None = None, json_path: str | os.PathLike | None = None,
          html_path: str | os.PathLike | None = None, root: str | os.PathLike | None = None,
          slow: bool = False, items: Iterable[str] = (), pytest_args: Sequence[str] = (),
          capture: bool = False, hint: int = 1, count_failures: bool = True) -> GradeResult:
    """Run the tests of `chapter` (one number, several, or None: see the module docstring).

    `json_path` / `html_path`: also write Gradescope's results.json / the HTML report.
    `slow`: include the tests marked slow. `items`: only these checklist items.
    `capture`: keep pytest's output out of the terminal (it is discarded).
    `hint`: show each unfinished item's hints up to this level. `count_failures`: keep the
    count of failing runs per item that unlocks further hints (see the module docstring).
    """
    root = find_root(root)
    args = ["tests"] if (root / "tests").is_dir() else []
    # the short summary lists failures, errors and skips: a stub's one TODO line is a skip
    args += ["-p", "no:cacheprovider", "-rfEs"]
    if not slow:
        args += ["-m", "not slow"]
    for number in _chapters(chapter, root):
        args += ["--chapter", str(number)]
    for item in items:
        args += ["--item", item]
    if json_path:
        args += ["--checklist-json", str(Path(json_path).resolve())]
    if html_path:
        args += ["--checklist-html", str(Path(html_path).resolve())]
    args += ["--checklist-hint", str(hint)]
    args += list(pytest_args)
    failed_runs = _read_progress(root) if count_failures else {}
    with tempfile.TemporaryDirectory(prefix="renderer-grade-") as scratch:
        dump_path = Path(scratch) / "dump.json"
        levels = Path(scratch) / "hint-levels.json"
        levels.write_text(json.dumps(earned_levels(failed_runs)), encoding="utf-8")
        args += ["--checklist-hint-levels", str(levels)]
        done = run_pytest(root, args, dump_path, capture=capture)
        if not dump_path.is_file():
            return GradeResult(done.returncode, problems=[
                "pytest ended without a checklist (was the plugin disabled?)"])
        data = json.loads(dump_path.read_text(encoding="utf-8"))
    selected = {t["chapter"] for t in data["tests"]}
    chapters = [c for c in data["chapters"] if c["number"] in selected and c["items"]]
    if count_failures:
        for item in (i for c in chapters for i in c["items"]):
            if item["status"] == "failed":
                failed_runs[item["id"]] = failed_runs.get(item["id"], 0) + 1
            elif item["status"] == "passed":
                failed_runs.pop(item["id"], None)
        _write_progress(root, failed_runs)
    code = done.returncode
    if code in (0, 1) and any(i["status"] in ("failed", "todo") for c in chapters
                              for i in c["items"]):
        code = 1
    return GradeResult(code, chapters, data["tests"], data["problems"], data["seeds"])

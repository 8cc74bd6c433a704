"""Grading: run a chapter's tests in a fresh pytest process and collect its checklist.

    from renderer.course.grade import grade
    result = grade(chapter=5, json_path="results.json", html_path="report.html")
    result.returncode, result.score, result.max_score, result.items["ch05.cosine-sampling"]

The tests run as `python -m pytest tests -m "not slow" --chapter N` in the repository's root
(the checklist prints at the end of pytest's output). Without `chapter`, a student copy made by
`course export` grades the chapters it was exported for; a solution repository grades them all.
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

__all__ = ["grade", "GradeResult", "run_pytest"]


@dataclass
class GradeResult:
    returncode: int                      # pytest's exit code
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


def grade(chapter: int | Iterable[int] | None = None, json_path: str | os.PathLike | None = None,
          html_path: str | os.PathLike | None = None, root: str | os.PathLike | None = None,
          slow: bool = False, items: Iterable[str] = (), pytest_args: Sequence[str] = (),
          capture: bool = False) -> GradeResult:
    """Run the tests of `chapter` (one number, several, or None: see the module docstring).

    `json_path` / `html_path`: also write Gradescope's results.json / the HTML report.
    `slow`: include the tests marked slow. `items`: only these checklist items.
    `capture`: keep pytest's output out of the terminal (it is discarded).
    """
    root = find_root(root)
    args = ["tests"] if (root / "tests").is_dir() else []
    args += ["-p", "no:cacheprovider"]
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
    args += list(pytest_args)
    with tempfile.TemporaryDirectory(prefix="renderer-grade-") as scratch:
        dump_path = Path(scratch) / "dump.json"
        done = run_pytest(root, args, dump_path, capture=capture)
        if not dump_path.is_file():
            return GradeResult(done.returncode, problems=[
                "pytest ended without a checklist (was the plugin disabled?)"])
        data = json.loads(dump_path.read_text(encoding="utf-8"))
    selected = {t["chapter"] for t in data["tests"]}
    chapters = [c for c in data["chapters"] if c["number"] in selected and c["items"]]
    return GradeResult(done.returncode, chapters, data["tests"], data["problems"], data["seeds"])

"""Mutants: deliberately broken solutions that an item's tests must catch.

A test that passes on the solution proves little until it is also seen to fail on a wrong
one. Each chapter keeps its mutants beside its lesson, one TOML file each (or several
`[[mutant]]` tables in one file), in `chapters/NN-name/mutants/`:

    id = "ch05.cosine-sampling.pdf-without-pi"
    item = "ch05.cosine-sampling"
    description = "the pdf forgets the 1/π that normalises cos θ over the hemisphere"
    file = "renderer/sampling.py"
    find = "pdf = cos_theta / np.pi"        # exact text, found exactly once in the item's region
    replace = "pdf = cos_theta"             # the bug
    expect = "caught"                       # optional: "caught" (default) or "survives"

`expect = "survives"` documents a mutant that is harmless on purpose (an equivalent rewrite):
the run reports it SURVIVED and that is not a problem.

`run_mutants()` makes one scratch copy of the repository (the working tree is never touched),
checks that each item's tests pass there unmodified, then applies each mutant in turn, runs
`pytest --chapter N --item ID` on the copy, puts the file back, and reports which tests failed
(caught) or that none did (SURVIVED).
"""
from __future__ import annotations

import ast
import json
import os
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

from .checklist import all_items, load_checklists
from .grade import run_pytest
from .mutant_common import as_expected, check_common_keys, read_tables, verdict, with_file_replaced
from .regions import parse_regions, read_source
from .repo import copy_project, find_root

__all__ = ["Mutant", "MutantError", "MutantResult", "load_mutants", "apply_mutant",
           "run_mutants", "format_table", "format_summary"]

_KEYS = {"id", "item", "description", "file", "find", "replace", "expect"}
_REQUIRED = ("id", "item", "description", "file", "find", "replace")


class MutantError(ValueError):
    """A mutant file that breaks a rule; the message names the file and key."""


@dataclass(frozen=True)
class Mutant:
    id: str
    item: str
    description: str
    file: str          # relative to the repository root, forward slashes
    find: str
    replace: str
    expect: str        # "caught" or "survives"
    source: Path       # the TOML file it came from
    chapter: int


@dataclass
class MutantResult:
    mutant: Mutant
    outcome: str                                   # caught | survived | no-tests | error
    failed: list[str] = field(default_factory=list)  # node ids of the tests that failed
    detail: str = ""

    @property
    def as_expected(self) -> bool:
        return as_expected(self.mutant.expect, self.outcome)


def _located(root: Path, text: str, mutant_file: str, item: str, find: str, where: str) -> int:
    """The offset of `find` in `text`, checked to occur exactly once in `item`'s regions."""
    regions = [r for r in parse_regions(root / mutant_file, text, display=mutant_file)
               if r.item == item]
    if not regions:
        raise MutantError(f"{where}: {mutant_file} has no exercise region {item}")
    starts = [0]  # starts[k]: offset of the first character of line k + 1
    for line in text.split("\n"):
        starts.append(starts[-1] + len(line) + 1)
    hits = []
    for region in regions:
        lo = starts[region.begin]          # the first character after the BEGIN line
        hi = starts[region.end - 1]        # the first character of the END line
        at = text.find(find, lo)
        while at != -1 and at + len(find) <= hi:
            hits.append(at)
            at = text.find(find, at + 1)
    if len(hits) != 1:
        span = ", ".join(f"lines {r.begin}-{r.end}" for r in regions)
        found = "not found" if not hits else f"found {len(hits)} times"
        raise MutantError(f"{where}: 'find' is {found} inside region {item} of {mutant_file} "
                          f"({span}); it must occur exactly once: {find!r}")
    return hits[0]


def apply_mutant(root: str | os.PathLike, mutant: Mutant) -> str:
    """The mutated text of `mutant.file` under `root` (the file itself is not changed)."""
    root = Path(root)
    text = read_source(root / mutant.file)
    at = _located(root, text, mutant.file, mutant.item, mutant.find, str(mutant.source))
    return text[:at] + mutant.replace + text[at + len(mutant.find):]


def load_mutants(root: str | os.PathLike | None = None, chapter: int | None = None,
                 check: bool = True) -> list[Mutant]:
    """The mutants of `root/chapters/*/mutants/*.toml` (of one chapter if given), validated:
    required keys, a known item of the folder's chapter, an existing file, `find` exactly once
    in that item's region, and (with `check`) a mutated file that still parses."""
    root = find_root(root) if root is None else Path(root)
    chapters = load_checklists(root)
    items = all_items(chapters)
    folders = {c.folder.resolve(): c.number for c in chapters}
    mutants: list[Mutant] = []
    seen: dict[str, Path] = {}
    for path in sorted((root / "chapters").glob("*/mutants/*.toml")):
        number = folders.get(path.parent.parent.resolve())
        if number is None:
            raise MutantError(f"{path}: the chapter folder {path.parent.parent.name} has no "
                              f"checklist.toml")
        if chapter is not None and number != chapter:
            continue
        for where, table in read_tables(path, MutantError, one_table_allowed=True):
            expect = check_common_keys(where, table, _KEYS, _REQUIRED, MutantError)
            if table["id"] in seen:
                raise MutantError(f"{where}: 'id' {table['id']!r} is also used in "
                                  f"{seen[table['id']]}")
            seen[table["id"]] = path
            item = items.get(table["item"])
            if item is None:
                raise MutantError(f"{where}: 'item' {table['item']!r} is in no checklist")
            if item.chapter != number:
                raise MutantError(f"{where}: 'item' {item.id} is not of chapter {number}, "
                                  f"where this mutant lives")
            file = Path(table["file"]).as_posix()
            if not (root / file).is_file():
                raise MutantError(f"{where}: 'file' {file} does not exist under {root}")
            mutant = Mutant(table["id"], item.id, table["description"], file, table["find"],
                            table["replace"], expect, path, number)
            text = apply_mutant(root, mutant)
            if check and file.endswith(".py"):
                try:
                    ast.parse(text)
                except SyntaxError as exc:
                    raise MutantError(f"{where}: the mutated {file} does not parse "
                                      f"(line {exc.lineno}: {exc.msg}); a mutant should be a "
                                      f"wrong program, not a broken one") from exc
            mutants.append(mutant)
    return mutants


def _run_item(copy: Path, chapter: int, item: str, slow: bool, scratch: Path,
              timeout: float | None) -> tuple[int | None, dict | None, str]:
    dump_path = scratch / "dump.json"
    dump_path.unlink(missing_ok=True)
    args = ["tests", "-q", "-p", "no:cacheprovider", "--no-checklist",
            "--chapter", str(chapter), "--item", item]
    if not slow:
        args += ["-m", "not slow"]
    try:
        done = run_pytest(copy, args, dump_path, capture=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, None, f"timed out after {timeout:g} s"
    data = json.loads(dump_path.read_text(encoding="utf-8")) if dump_path.is_file() else None
    tail = "\n".join((done.stdout or "").strip().splitlines()[-15:])
    return done.returncode, data, tail


def run_mutants(chapter: int | None = None, root: str | os.PathLike | None = None,
                slow: bool = False, ids: Iterable[str] | None = None,
                timeout: float | None = 600.0, progress=None) -> list[MutantResult]:
    """Apply each mutant in a scratch copy of the repository and run its item's tests.

    `ids` restricts the run to those mutant ids; `progress(result)` is called after each one.
    A baseline run per item comes first: if the unmodified tests do not pass, that item's
    mutants are reported as `error` (a failure would prove nothing).
    """
    root = find_root(root) if root is None else Path(root)
    mutants = load_mutants(root, chapter)
    if ids is not None:
        wanted = set(ids)
        mutants = [m for m in mutants if m.id in wanted]
    results: list[MutantResult] = []
    if not mutants:
        return results
    with tempfile.TemporaryDirectory(prefix="renderer-mutants-") as tmp:
        copy, scratch = Path(tmp) / "repo", Path(tmp) / "scratch"
        scratch.mkdir()
        copy_project(root, copy)
        baseline: dict[str, MutantResult | None] = {}  # item -> why its mutants cannot run
        for mutant in mutants:
            if mutant.item not in baseline:
                baseline[mutant.item] = _baseline(copy, mutant, slow, scratch, timeout)
            problem = baseline[mutant.item]
            if problem is not None:
                result = MutantResult(mutant, problem.outcome, detail=problem.detail)
            else:
                result = _run_mutant(copy, mutant, slow, scratch, timeout)
            results.append(result)
            if progress is not None:
                progress(result)
    return results


def _baseline(copy: Path, mutant: Mutant, slow: bool, scratch: Path,
              timeout: float | None) -> MutantResult | None:
    """None when the item's tests pass on the unmodified copy, else the result to report."""
    code, data, tail = _run_item(copy, mutant.chapter, mutant.item, slow, scratch, timeout)
    if code is None or data is None:
        return MutantResult(mutant, "error", detail=f"the unmodified tests did not run: {tail}")
    tests = data["tests"]
    failing = [t["nodeid"] for t in tests if t["outcome"] not in ("passed", "skipped")]
    if failing:
        return MutantResult(mutant, "error", detail="the unmodified tests do not pass: "
                            + ", ".join(failing))
    if not any(t["outcome"] == "passed" for t in tests):
        return MutantResult(mutant, "no-tests", detail="no test of this item ran")
    return None


def _run_mutant(copy: Path, mutant: Mutant, slow: bool, scratch: Path,
                timeout: float | None) -> MutantResult:
    code, data, tail = with_file_replaced(
        copy, mutant.file, apply_mutant(copy, mutant),
        lambda: _run_item(copy, mutant.chapter, mutant.item, slow, scratch, timeout))
    tests = (data or {}).get("tests", [])
    failed = [t["nodeid"] for t in tests if t["outcome"] in ("failed", "todo")]
    return MutantResult(mutant, *verdict(code, failed, tail))


_NAMES_SHOWN = 3


def format_summary(results: list[MutantResult]) -> list[str]:
    """One line per chapter with its mutants' outcomes, then the total."""
    def counts(rs: list[MutantResult]) -> str:
        parts = []
        for outcome in ("caught", "survived", "no-tests", "error"):
            n = sum(r.outcome == outcome for r in rs)
            if n:
                expected = sum(r.outcome == outcome and r.as_expected for r in rs)
                note = ""
                if outcome == "survived" and expected:
                    note = " (expected)" if expected == n else f" ({expected} expected)"
                parts.append(f"{n} {outcome.upper() if outcome != 'caught' else outcome}{note}")
        return f"{len(rs)} mutant{'s' * (len(rs) != 1)}: " + ", ".join(parts)

    chapters = sorted({r.mutant.chapter for r in results})
    lines = [f"chapter {c}: " + counts([r for r in results if r.mutant.chapter == c])
             for c in chapters]
    lines.append("total: " + counts(results))
    return lines


def format_table(results: list[MutantResult]) -> list[str]:
    """The mutant report as aligned text lines."""
    rows = [("mutant", "item", "result")]
    for r in results:
        if r.outcome == "caught":
            names = [n.rsplit("::", 1)[-1] for n in r.failed]
            if len(names) > _NAMES_SHOWN:  # keep a row readable: the first few, and how many
                text = (f"caught by {len(names)} tests: "
                        + ", ".join(names[:_NAMES_SHOWN]) + ", …")
            else:
                text = "caught by " + ", ".join(names) if names else f"caught ({r.detail})"
        elif r.outcome == "survived":
            text = "SURVIVED" + (" (expected: harmless)" if r.as_expected else "")
        elif r.outcome == "no-tests":
            text = "NO TESTS ran for this item"
        else:
            text = f"ERROR: {r.detail.splitlines()[0] if r.detail else 'unknown'}"
        rows.append((r.mutant.id, r.mutant.item, text))
    widths = [max(len(row[i]) for row in rows) for i in range(2)]
    return [f"{a:<{widths[0]}}  {b:<{widths[1]}}  {c}" for a, b, c in rows]

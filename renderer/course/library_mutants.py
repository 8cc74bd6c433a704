"""Library mutants: realistic bugs planted in the library outside the exercise regions.

The course's mutants (`mutants.py`) prove that each exercise's tests can fail. The rest of the
library — camera, film, samplers, BSDFs, emitters and light sampling, integrators, the
accelerator wrapper, the statistical kit, the image test, the loader — gets the same proof
here. Each mutant is a `[[mutant]]` table in `tests/mutants/*.toml`:

    [[mutant]]
    id = "camera.half-pixel-shift"
    description = "film positions shifted by half a pixel"      # the bug, in words
    file = "renderer/camera.py"
    find = "(np.take(grid[0], pixels) + u[0])"                   # exactly once in the file
    replace = "(np.take(grid[0], pixels) + u[0] + 0.5)"
    tests = ["tests/ch01_first_hit/test_camera.py"]             # pytest paths or node ids
    expect = "caught"                  # or "survives", with a `reason` (unbiased, equivalent)
    reason = "..."
    plugins = ["emitter/point"]        # optional: plugins whose code lives outside their module

Every registered plugin (renderer/registry.py) must be named by a mutant: one whose `file` is
the plugin's module and whose `find` lies inside the plugin's class (anywhere in the file when it
holds one plugin only), or that lists the plugin in `plugins` (`plugins_named`).

`run_library_mutants()` copies the project into a scratch folder (one per worker; the working
tree is never touched), runs the tests of all mutants there once unmodified (a baseline: a
failure on the unmodified copy would prove nothing), then applies each mutant in turn, runs its
tests with `-x` (the first failure is enough), and puts the file back. Outcomes: caught, survived,
missing (the `find` text is not in the file exactly once, or the file is gone: the code moved
and the mutant must be retargeted), error (the baseline failed), no-tests.
"""
from __future__ import annotations

import ast
import os
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable
from xml.etree import ElementTree

from .grade import run_pytest
from .mutant_common import as_expected, check_common_keys, read_tables, verdict, with_file_replaced
from .repo import copy_project, find_root

__all__ = ["LibraryMutant", "LibraryMutantError", "LibraryResult", "MUTANTS_DIR",
           "load_library_mutants", "locate", "run_library_mutants", "format_library_table",
           "format_library_summary", "plugins_named"]

#: where the library mutants live, relative to the repository root
MUTANTS_DIR = "tests/mutants"
_KEYS = {"id", "description", "file", "find", "replace", "tests", "expect", "reason", "plugins"}
_REQUIRED = ("id", "description", "file", "find")
OUTCOMES = ("caught", "survived", "missing", "error", "no-tests")


class LibraryMutantError(ValueError):
    """A mutant file that breaks a rule of the format; the message names the file and key."""


@dataclass(frozen=True)
class LibraryMutant:
    id: str
    description: str
    file: str                 # relative to the repository root, forward slashes
    find: str
    replace: str
    tests: tuple[str, ...]    # pytest arguments: paths or node ids relative to the root
    expect: str               # "caught" or "survives"
    reason: str               # why a survivor is harmless ("" for expect = "caught")
    source: Path              # the TOML file it came from
    plugins: tuple[str, ...] = ()  # "kind/name" of plugins it names besides its file's own


@dataclass
class LibraryResult:
    mutant: LibraryMutant
    outcome: str                                     # one of OUTCOMES
    failed: list[str] = field(default_factory=list)  # node ids of the tests that failed
    detail: str = ""
    seconds: float = 0.0

    @property
    def as_expected(self) -> bool:
        return as_expected(self.mutant.expect, self.outcome)


def _mutant(where: str, table: dict, path: Path) -> LibraryMutant:
    expect = check_common_keys(where, table, _KEYS, _REQUIRED, LibraryMutantError)
    tests = table.get("tests")
    if not (isinstance(tests, list) and tests and all(isinstance(t, str) and t for t in tests)):
        raise LibraryMutantError(f"{where}: 'tests' must be a non-empty list of pytest paths or "
                                 f"node ids")
    reason = table.get("reason", "")
    if expect == "survives" and not (isinstance(reason, str) and reason.strip()):
        raise LibraryMutantError(f"{where}: a mutant expected to survive needs a 'reason' (why "
                                 f"no test can see it: unbiased, equivalent, ...)")
    plugins = table.get("plugins", [])
    if not (isinstance(plugins, list) and all(isinstance(n, str) and n.count("/") == 1
                                              for n in plugins)):
        raise LibraryMutantError(f"{where}: 'plugins' must be a list of \"kind/name\" strings")
    return LibraryMutant(table["id"], table["description"], Path(table["file"]).as_posix(),
                         table["find"], table["replace"], tuple(tests), expect, reason, path,
                         tuple(plugins))


def load_library_mutants(root: str | os.PathLike | None = None) -> list[LibraryMutant]:
    """Every mutant of `root/tests/mutants/*.toml`, checked for the format (keys, unique ids,
    a reason for each expected survivor). Whether `find` still occurs in its file is not
    checked here: a mutant whose code moved is reported as `missing` when it runs."""
    root = find_root(root) if root is None else Path(root)
    mutants: list[LibraryMutant] = []
    seen: dict[str, Path] = {}
    for path in sorted((root / MUTANTS_DIR).glob("*.toml")):
        for where, table in read_tables(path, LibraryMutantError, one_table_allowed=False):
            mutant = _mutant(where, table, path)
            if mutant.id in seen:
                raise LibraryMutantError(f"{where}: 'id' {mutant.id!r} is also used in "
                                         f"{seen[mutant.id]}")
            seen[mutant.id] = path
            mutants.append(mutant)
    return mutants


def locate(root: str | os.PathLike, mutant: LibraryMutant) -> tuple[str | None, str]:
    """(the mutated text of the mutant's file, "") or (None, why it cannot be applied).

    The `find` text must occur exactly once in the file, and a mutated Python file must still
    parse (a mutant is a wrong program, not a broken one)."""
    path = Path(root) / mutant.file
    if not path.is_file():
        return None, f"{mutant.file} does not exist"
    text = path.read_text(encoding="utf-8")
    count = text.count(mutant.find)
    if count != 1:
        found = "not found" if count == 0 else f"found {count} times"
        return None, f"'find' is {found} in {mutant.file}"
    mutated = text.replace(mutant.find, mutant.replace)
    if mutant.file.endswith(".py"):
        try:
            ast.parse(mutated)
        except SyntaxError as exc:
            return None, f"the mutated {mutant.file} does not parse (line {exc.lineno}: {exc.msg})"
    return mutated, ""


def plugins_named(root: str | os.PathLike, mutants: list[LibraryMutant]) -> dict[str, list[str]]:
    """{"kind/name": [ids of the mutants that name it]} for every registered plugin.

    A mutant names a plugin when its `file` is the module that defines the plugin's class and
    its `find` text lies inside that class (or anywhere in the module, when the module defines
    no other plugin class), or when it lists "kind/name" in `plugins`."""
    import inspect

    from ..registry import KINDS, registered

    root = Path(root).resolve()
    classes: dict[str, list[tuple[str, type]]] = {}
    for kind in KINDS:
        for name, cls in registered(kind).items():
            source = Path(inspect.getsourcefile(cls)).resolve()
            rel = source.relative_to(source.parents[len(cls.__module__.split(".")) - 1]).as_posix()
            classes.setdefault(rel, []).append((f"{kind}/{name}", cls))
    named = {key: [] for entries in classes.values() for key, _ in entries}
    for m in mutants:
        for key in m.plugins:
            named.setdefault(key, []).append(m.id)
        entries = classes.get(m.file, [])
        if not entries:
            continue
        if len({cls for _, cls in entries}) == 1:
            for key, _ in entries:
                named[key].append(m.id)
            continue
        path = root / m.file
        text = path.read_text(encoding="utf-8") if path.is_file() else ""
        at = text.find(m.find)
        if at < 0:
            continue
        line = text.count("\n", 0, at) + 1
        for key, cls in entries:
            lines, start = inspect.getsourcelines(cls)
            if start <= line < start + len(lines):
                named[key].append(m.id)
    return named


def _junit_outcomes(path: Path, root: Path) -> dict[str, str] | None:
    """{node id: passed | failed | skipped} from pytest's JUnit XML report (None if absent).

    JUnit names a test by a dotted class name (module path, then any test classes) and its
    name; the module is the longest prefix that is a file under `root`."""
    if not path.is_file():
        return None
    outcomes = {}
    for case in ElementTree.parse(path).getroot().iter("testcase"):
        parts = (case.get("classname") or "").split(".")
        for cut in range(len(parts), 0, -1):
            module = "/".join(parts[:cut]) + ".py"
            if (root / module).is_file():
                nodeid = "::".join([module, *parts[cut:], case.get("name") or ""])
                break
        else:
            nodeid = "::".join(parts + [case.get("name") or ""])
        if case.find("failure") is not None or case.find("error") is not None:
            outcomes[nodeid] = "failed"
        elif case.find("skipped") is not None:
            outcomes[nodeid] = "skipped"
        else:
            outcomes[nodeid] = "passed"
    return outcomes


def _run_tests(copy: Path, tests: tuple[str, ...], slow: bool, scratch: Path,
               timeout: float | None, stop_early: bool):
    """(pytest's exit code or None on timeout, {node id: outcome} or None, the output's tail)."""
    report = scratch / "junit.xml"
    report.unlink(missing_ok=True)
    args = [*tests, "-q", "-p", "no:cacheprovider", "--no-checklist", f"--junitxml={report}"]
    if stop_early:
        args.append("-x")
    if not slow:
        args += ["-m", "not slow"]
    try:
        done = run_pytest(copy, args, scratch / "dump.json", capture=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, None, f"timed out after {timeout:g} s"
    tail = "\n".join((done.stdout or "").strip().splitlines()[-15:])
    return done.returncode, _junit_outcomes(report, copy), tail


def _selects(test: str, nodeid: str) -> bool:
    """Does the pytest argument `test` (a folder, a file or a node id) select `nodeid`?"""
    test = test.rstrip("/")
    return nodeid == test or nodeid.startswith(test + "::") or nodeid.startswith(test + "/") \
        or nodeid.startswith(test + "[")


def _baseline(copy: Path, scratch: Path, mutants: list[LibraryMutant], slow: bool,
              timeout: float | None) -> dict[str, tuple[str, str]]:
    """One run of every mutant's tests on the unmodified copy: {mutant id: (outcome, detail)}
    for the mutants whose tests fail there (a failure would prove nothing) or select none."""
    tests = tuple(dict.fromkeys(t for m in mutants for t in m.tests))
    # the baseline runs every mutant's tests at once: allow it several runs' time
    code, outcomes, tail = _run_tests(copy, tests, slow, scratch,
                                      None if timeout is None else 4 * timeout, stop_early=False)
    if code is None or outcomes is None:
        return {m.id: ("error", f"the unmodified tests did not run: {tail}") for m in mutants}
    problems = {}
    for m in mutants:
        mine = {n: o for n, o in outcomes.items() if any(_selects(t, n) for t in m.tests)}
        failing = [n for n, o in mine.items() if o == "failed"]
        if failing:
            problems[m.id] = ("error", "the unmodified tests do not pass: " + ", ".join(failing))
        elif "passed" not in mine.values():
            problems[m.id] = ("no-tests", "no test passed on the unmodified copy (all skipped or "
                                          "none found)")
    return problems


def run_library_mutants(root: str | os.PathLike | None = None, ids: Iterable[str] | None = None,
                        slow: bool = False, timeout: float | None = 900.0, jobs: int = 1,
                        progress=None) -> list[LibraryResult]:
    """Apply each library mutant in a scratch copy of the repository and run its tests.

    `ids` restricts the run to those mutant ids (unknown ids are an error); `slow` also runs
    the tests marked slow; `jobs` mutants run at once, each worker in its own copy;
    `progress(result)` is called after each mutant. Results come in the mutants' order.
    """
    root = find_root(root) if root is None else Path(root)
    mutants = load_library_mutants(root)
    if ids is not None:
        wanted = list(ids)
        unknown = sorted(set(wanted) - {m.id for m in mutants})
        if unknown:
            raise LibraryMutantError(f"no library mutant with id {', '.join(unknown)}")
        mutants = [m for m in mutants if m.id in set(wanted)]
    if not mutants:
        return []
    jobs = max(1, min(int(jobs), len(mutants)))
    with tempfile.TemporaryDirectory(prefix="renderer-library-mutants-") as tmp:
        workers = []
        for w in range(jobs):
            copy, scratch = Path(tmp) / f"repo{w}", Path(tmp) / f"scratch{w}"
            scratch.mkdir()
            copy_project(root, copy)
            workers.append((copy, scratch))
        done: dict[str, LibraryResult] = {}
        runnable = []
        for mutant in mutants:
            mutated, why = locate(workers[0][0], mutant)
            if mutated is None:
                done[mutant.id] = LibraryResult(mutant, "missing", detail=why)
                if progress is not None:
                    progress(done[mutant.id])
            else:
                runnable.append((mutant, mutated))
        problems = _baseline(*workers[0], [m for m, _ in runnable], slow, timeout) \
            if runnable else {}
        queue = []
        for mutant, mutated in runnable:
            if mutant.id in problems:
                outcome, detail = problems[mutant.id]
                done[mutant.id] = LibraryResult(mutant, outcome, detail=detail)
                if progress is not None:
                    progress(done[mutant.id])
            else:
                queue.append((mutant, mutated))
        lock = threading.Lock()

        def work(copy: Path, scratch: Path):
            while True:
                with lock:
                    if not queue:
                        return
                    mutant, mutated = queue.pop(0)
                start = time.perf_counter()
                result = _run_mutant(copy, mutant, mutated, slow, scratch, timeout)
                result.seconds = time.perf_counter() - start
                with lock:
                    done[mutant.id] = result
                    if progress is not None:
                        progress(result)

        threads = [threading.Thread(target=work, args=wk) for wk in workers]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    return [done[m.id] for m in mutants]


def _run_mutant(copy: Path, mutant: LibraryMutant, mutated: str, slow: bool, scratch: Path,
                timeout: float | None) -> LibraryResult:
    code, outcomes, tail = with_file_replaced(
        copy, mutant.file, mutated,
        lambda: _run_tests(copy, mutant.tests, slow, scratch, timeout, stop_early=True))
    failed = [t for t, o in (outcomes or {}).items() if o == "failed"]
    return LibraryResult(mutant, *verdict(code, failed, tail))


def format_library_table(results: list[LibraryResult]) -> list[str]:
    """One aligned line per mutant: id, file, outcome (and what caught it, or why it survives)."""
    rows = [("mutant", "file", "result")]
    for r in results:
        if r.outcome == "caught":
            names = [n.rsplit("::", 1)[-1] for n in r.failed]
            text = "caught by " + ", ".join(names) if names else f"caught ({r.detail.splitlines()[-1] if r.detail else ''})"
        elif r.outcome == "survived":
            text = (f"survived (expected: {r.mutant.reason})" if r.as_expected
                    else "SURVIVED — a gap: no test sees this bug")
        elif r.outcome == "missing":
            text = f"FIND-STRING MISSING: {r.detail}"
        elif r.outcome == "no-tests":
            text = f"NO TESTS: {r.detail}"
        else:
            text = f"ERROR: {r.detail.splitlines()[0] if r.detail else 'unknown'}"
        rows.append((r.mutant.id, r.mutant.file, text))
    widths = [max(len(row[i]) for row in rows) for i in range(2)]
    return [f"{a:<{widths[0]}}  {b:<{widths[1]}}  {c}" for a, b, c in rows]


def format_library_summary(results: list[LibraryResult], seconds: float | None = None) -> list[str]:
    """The totals: how many mutants, caught, expected survivors, and every kind of failure."""
    n = len(results)
    count = {o: sum(r.outcome == o for r in results) for o in OUTCOMES}
    expected_survivors = sum(r.outcome == "survived" and r.as_expected for r in results)
    parts = [f"{count['caught']} caught", f"{expected_survivors} survived as documented"]
    gaps = count["survived"] - expected_survivors
    if gaps:
        parts.append(f"{gaps} SURVIVED unexpectedly")
    wrongly_caught = sum(r.outcome == "caught" and not r.as_expected for r in results)
    if wrongly_caught:
        parts.append(f"{wrongly_caught} caught although documented to survive")
    for outcome, label in (("missing", "find-string missing"), ("error", "error"),
                           ("no-tests", "without tests")):
        if count[outcome]:
            parts.append(f"{count[outcome]} {label}")
    line = f"library mutants: {n} in all: " + ", ".join(parts)
    if seconds is not None:
        line += f" ({seconds:.0f} s)"
    return [line]

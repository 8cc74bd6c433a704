"""Which library mutants a change may have left unchecked: the standing audit's short run.

Running every library mutant takes about an hour on two cores. After a change, the mutants
whose verdict it can have moved are those
- whose `file` the change touched (the find text may now mean something else, or be gone),
- one of whose `tests` the change touched (a test file, or a file inside a test folder),
- that the change added, or whose table it edited.
`renderer course mutants --library --changed-since REV` runs just those. "The change" is
everything between the commit REV and the working tree: commits since REV, uncommitted edits,
and files git does not track yet (and does not ignore).
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from .library_mutants import MUTANTS_DIR, LibraryMutantError, load_library_mutants
from .repo import tomllib

__all__ = ["changed_paths", "mutants_changed_since"]


def _git(root: Path, *args: str) -> str:
    try:
        done = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True)
    except FileNotFoundError:
        raise LibraryMutantError("--changed-since needs git, which is not installed") from None
    if done.returncode != 0:
        message = done.stderr.strip().splitlines()
        raise LibraryMutantError(f"git {' '.join(args)} in {root}: "
                                 f"{message[-1] if message else 'failed'}")
    return done.stdout


def changed_paths(root: Path, rev: str) -> set[str]:
    """The files (relative to `root`, forward slashes) that differ between commit `rev` and
    the working tree, plus those git does not track and does not ignore."""
    try:
        _git(root, "rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}")
    except LibraryMutantError:
        raise LibraryMutantError(f"--changed-since {rev}: not a commit of the git repository "
                                 f"at {root}") from None
    changed = _git(root, "diff", "--name-only", "--relative", rev, "--").splitlines()
    untracked = _git(root, "ls-files", "--others", "--exclude-standard").splitlines()
    return {Path(p).as_posix() for p in changed + untracked if p}


def _tables_at(root: Path, rev: str) -> dict[str, dict]:
    """Each mutant table of `rev`'s tests/mutants/*.toml, by id."""
    names = _git(root, "ls-tree", "--name-only", f"{rev}:{MUTANTS_DIR}").splitlines()
    tables: dict[str, dict] = {}
    for name in names:
        if not name.endswith(".toml"):
            continue
        try:
            data = tomllib.loads(_git(root, "show", f"{rev}:{MUTANTS_DIR}/{name}"))
        except tomllib.TOMLDecodeError:
            continue  # a file broken at rev: every mutant in it now counts as new
        for table in data.get("mutant", []):
            if isinstance(table, dict) and "id" in table:
                tables[table["id"]] = table
    return tables


def _touches(test: str, changed: set[str]) -> bool:
    """Whether the pytest argument `test` (a path, a folder or a node id) names a changed file."""
    path = test.split("::", 1)[0].rstrip("/")
    return path in changed or any(p.startswith(path + "/") for p in changed)


def mutants_changed_since(root, rev: str) -> list[str]:
    """The ids, in the mutants' order, of the library mutants of `root` that a change since
    commit `rev` may have moved (see the module's docstring)."""
    root = Path(root)
    changed = changed_paths(root, rev)
    before = _tables_at(root, rev)
    now: dict[str, dict] = {}
    for path in sorted((root / MUTANTS_DIR).glob("*.toml")):
        with open(path, "rb") as f:
            now.update({t["id"]: t for t in tomllib.load(f).get("mutant", []) if "id" in t})
    return [m.id for m in load_library_mutants(root)
            if m.file in changed or any(_touches(t, changed) for t in m.tests)
            or before.get(m.id) != now[m.id]]

"""The library mutants (tests/mutants/*.toml): well formed, and, in the slow run, each caught
by its tests or surviving exactly where its file says it is harmless.

The default run checks the format only (it costs nothing). `pytest -m slow` applies every
mutant in a scratch copy and runs its tests (`renderer course mutants --library` does the same
and prints the table): several minutes.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from renderer.course.library_mutants import (LibraryMutant, LibraryMutantError, format_library_summary,
                                             format_library_table, load_library_mutants, locate,
                                             plugins_named, run_library_mutants)

ROOT = Path(__file__).resolve().parents[2]
#: the library parts the audit covers, each with at least one mutant
PARTS = ("renderer/sensors", "renderer/film.py", "renderer/sampling.py", "renderer/bsdfs",
         "renderer/emitters", "renderer/integrators/light_sampler.py", "renderer/integrators",
         "renderer/accel.py", "renderer/verify/stats.py", "renderer/verify/chi2.py",
         "renderer/verify/metrics.py", "renderer/scene", "renderer/shapes", "renderer/films",
         "renderer/samplers", "renderer/engine")


def test_library_mutants_are_well_formed():
    mutants = load_library_mutants(ROOT)     # raises LibraryMutantError naming file and key
    print(f"{len(mutants)} library mutants, {sum(m.expect == 'survives' for m in mutants)} "
          f"documented survivors")
    assert len(mutants) >= 40
    for m in mutants:
        assert m.description.strip()
        for test in m.tests:
            assert (ROOT / test.split("::")[0]).exists(), f"{m.id}: no test file {test}"
    covered = {part for part in PARTS for m in mutants if m.file.startswith(part)}
    assert covered == set(PARTS), f"parts without library mutants: {sorted(set(PARTS) - covered)}"


def test_every_find_string_still_plants_its_bug():
    """Each mutant's `find` text occurs exactly once in today's file and the mutated file parses.

    A refactor that moves the code a mutant targets silently turns the mutant into a no-op
    ("missing" when the set runs, which only the slow run shows): this test makes it visible in
    the default run, naming the mutant and what to do."""
    stale = []
    for m in load_library_mutants(ROOT):
        mutated, why = locate(ROOT, m)
        if mutated is None:
            stale.append(f"  {m.id} ({m.source.relative_to(ROOT).as_posix()}): {why}")
    assert not stale, (
        "library mutants whose code moved (the bug they name is no longer planted):\n"
        + "\n".join(stale)
        + "\nIf your change moved or rewrote this code, retarget the mutant: set `file`/`find` to "
          "today's text of the same logic and `replace` to the same bug written against it, then "
          "check that it is still caught with `renderer course mutants --library --mutant ID`. "
          "If the code is gone, replace the mutant by one for the code that took its place.")


#: registered plugins known to have no library mutant yet ("kind/name": why). The list may only
#: shrink: a plugin listed here that has a mutant, or that is no longer registered, fails below.
WITHOUT_MUTANTS = {
}


def test_every_registered_plugin_has_a_library_mutant():
    """Keep the audit alive: each plugin of renderer/registry.py is named by at least one
    library mutant (its module's `file` with a `find` inside its class, or `plugins`)."""
    from renderer.registry import KINDS, registered

    named = plugins_named(ROOT, load_library_mutants(ROOT))
    plugins = {f"{kind}/{name}" for kind in KINDS for name in registered(kind)}
    missing = sorted(p for p in plugins if not named.get(p) and p not in WITHOUT_MUTANTS)
    assert not missing, (
        "registered plugins without a library mutant: " + ", ".join(missing) + "\nA new plugin "
        "brings its library mutants: add a [[mutant]] to tests/mutants/*.toml whose `file` is the "
        "plugin's module and whose `find`/`replace` plant a realistic bug in the plugin's own "
        "code (a wrong pdf, a missing Jacobian, a swapped convention, a wrong default), with "
        "`tests` the tests that should catch it; then run `renderer course mutants --library "
        "--mutant ID` and keep it only if it is caught (or document it with expect = \"survives\" "
        "and a reason). Code that lives outside the module: list the plugin in `plugins`.")
    stale = sorted(p for p in WITHOUT_MUTANTS if p not in plugins or named.get(p))
    assert not stale, f"remove from WITHOUT_MUTANTS (now named by a mutant, or gone): {stale}"
    for p, ids in named.items():
        assert p in plugins, f"mutants {ids} list `plugins` entry {p!r}, which is not registered"


def test_a_survivor_needs_a_reason(tmp_path):
    folder = tmp_path / "tests" / "mutants"
    folder.mkdir(parents=True)
    (tmp_path / "pyproject.toml").write_text("")
    (folder / "a.toml").write_text(
        '[[mutant]]\nid = "x"\ndescription = "d"\nfile = "f.py"\nfind = "a"\nreplace = "b"\n'
        'tests = ["tests"]\nexpect = "survives"\n', encoding="utf-8")
    with pytest.raises(LibraryMutantError, match="reason"):
        load_library_mutants(tmp_path)


def test_a_find_string_that_moved_is_reported_missing(tmp_path):
    (tmp_path / "f.py").write_text("x = 1\nx = 1\n", encoding="utf-8")
    base = dict(id="m", description="d", file="f.py", replace="y = 2", tests=("t",),
                expect="caught", reason="", source=tmp_path / "a.toml")
    assert locate(tmp_path, LibraryMutant(find="z = 3", **base))[1].startswith("'find' is not found")
    assert "found 2 times" in locate(tmp_path, LibraryMutant(find="x = 1", **base))[1]
    assert "does not exist" in locate(tmp_path, LibraryMutant(**{**base, "file": "g.py"}, find="x"))[1]
    text, why = locate(tmp_path, LibraryMutant(find="x = 1\nx = 1\n", **base))
    assert why == "" and text == "y = 2"
    assert "does not parse" in locate(tmp_path, LibraryMutant(**{**base, "replace": "y ="},
                                                                find="x = 1\nx = 1\n"))[1]


@pytest.mark.slow
def test_every_library_mutant_ends_as_documented(request):
    # tens of minutes: only when the slow tests are asked for (`pytest -m slow`), even where
    # the default run does not deselect them
    expression = request.config.option.markexpr or ""
    if "slow" not in expression or "not slow" in expression:
        pytest.skip("runs the whole library mutant set: ask for it with -m slow")
    results = run_library_mutants(ROOT, timeout=900)
    print("\n".join(format_library_table(results) + format_library_summary(results)))
    wrong = [f"{r.mutant.id}: {r.outcome} {r.detail}" for r in results if not r.as_expected]
    assert not wrong, "library mutants that did not end as documented:\n  " + "\n  ".join(wrong)


def _mutant_table(mid, file, test, find="a = 1"):
    return (f'[[mutant]]\nid = "{mid}"\ndescription = "d"\nfile = "{file}"\nfind = "{find}"\n'
            f'replace = "a = 2"\ntests = ["{test}"]\n')


def test_changed_since_selects_the_mutants_a_change_touches(tmp_path):
    """--changed-since REV: the mutants whose file, test (a file, a folder or a node id) or
    table changed since REV, and the new ones; the others are left out."""
    import subprocess

    from renderer.course.mutants_changed import mutants_changed_since

    def git(*args):
        subprocess.run(["git", "-C", str(tmp_path), *args], check=True, capture_output=True)

    for name in ("lib/code.py", "lib/other.py", "lib/third.py", "tests/t/test_a.py",
                 "tests/u/test_b.py", "tests/v/test_c.py"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("a = 1\n", encoding="utf-8")
    (tmp_path / "pyproject.toml").write_text("")
    (tmp_path / "tests" / "mutants").mkdir()
    toml = tmp_path / "tests" / "mutants" / "m.toml"
    tables = [_mutant_table("code", "lib/code.py", "tests/t/test_a.py"),
              _mutant_table("by-test", "lib/other.py", "tests/u/test_b.py::test_x"),
              _mutant_table("by-folder", "lib/other.py", "tests/v"),
              _mutant_table("edited", "lib/other.py", "tests/t/test_a.py"),
              _mutant_table("untouched", "lib/third.py", "tests/t/test_a.py")]
    toml.write_text("\n".join(tables), encoding="utf-8")
    git("init", "-q")
    git("add", "-A")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "start")
    assert mutants_changed_since(tmp_path, "HEAD") == []
    # a commit changes the code of one mutant, an uncommitted edit the test of another, an
    # untracked file appears in a third's test folder; a table is edited and one is added
    (tmp_path / "lib" / "code.py").write_text("a = 1\nb = 2\n", encoding="utf-8")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qam", "code")
    (tmp_path / "tests" / "u" / "test_b.py").write_text("a = 1\n\n", encoding="utf-8")
    (tmp_path / "tests" / "v" / "test_new.py").write_text("", encoding="utf-8")
    (tmp_path / "tests" / "t" / "test_a.py").touch()
    tables[3] = _mutant_table("edited", "lib/other.py", "tests/t/test_a.py", find="a = 1\\n")
    tables.append(_mutant_table("added", "lib/third.py", "tests/t/test_a.py"))
    toml.write_text("\n".join(tables), encoding="utf-8")
    assert mutants_changed_since(tmp_path, "HEAD~1") == ["code", "by-test", "by-folder",
                                                         "edited", "added"]
    # since the newer commit, the committed code change is no longer part of the change
    assert mutants_changed_since(tmp_path, "HEAD") == ["by-test", "by-folder", "edited", "added"]
    with pytest.raises(LibraryMutantError, match="not a commit"):
        mutants_changed_since(tmp_path, "no-such-rev")

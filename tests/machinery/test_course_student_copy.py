"""Regressions found by using a student copy end to end (export, pytest, restore).

They run on the miniature course of `test_course_machinery`.
"""
from __future__ import annotations

from pathlib import Path

from .test_course_machinery import CALC, course, run_pytest, write  # noqa: F401 (fixture)

from renderer.course import cli
from renderer.course.export import export

UNTAGGED = '''\
from renderer.calc import add


def test_a_machinery_test_without_course_markers():
    # a tool's own test that happens to reach a stub of the student copy
    assert add(2, 2) == 4
'''


def test_course_stub_in_an_untagged_test_prints_one_line_not_a_traceback(course, tmp_path):
    # bug: only tests with course markers had the stub's traceback replaced; the machinery's
    # own tests (no markers) printed tracebacks through the stub in a student copy. Now every
    # test that reaches a stub is skipped with one line, folded into one summary line
    write(course / "tests" / "test_untagged.py", UNTAGGED)
    dest = tmp_path / "student"
    export(course, dest, chapter=1)
    out = run_pytest(dest, "-rs").stdout
    assert ("SKIPPED [3] renderer/calc.py:8: TODO: exercise ch01.add is not written yet: fill "
            "in add in renderer/calc.py, then check it with `renderer grade --chapter 1`") in out
    assert "raise ExerciseNotImplemented" not in out, out   # no traceback through a stub
    assert "assert add(2, 2) == 4" not in out, out
    assert "  TODO Add two numbers\n      hint: the plus operator\n" in out   # once per item
    assert out.count("the plus operator") == 1, out


def test_course_restore_without_from_never_restores_a_copy_from_itself(course, tmp_path,
                                                                      monkeypatch, capsys):
    # bug: `renderer course restore DEST` run inside DEST took DEST (found from the working
    # directory) as the solution repository and reported "restored 0 region(s)"
    dest = tmp_path / "student"
    export(course, dest, chapter=1)
    monkeypatch.chdir(dest)

    # the student's own editable install: no solution anywhere, so an error naming --from
    monkeypatch.setattr(cli, "_INSTALLED", dest, raising=False)
    assert cli.main(["course", "restore", str(dest)]) == 1
    assert "name it with --from" in capsys.readouterr().err
    assert cli.main(["course", "restore", "--from", ".", str(dest)]) == 1
    assert "is the student copy itself" in capsys.readouterr().err
    assert "raise ExerciseNotImplemented" in (dest / "renderer" / "calc.py").read_text()

    # the command installed from the solution repository: that is the default source
    monkeypatch.setattr(cli, "_INSTALLED", course, raising=False)
    assert cli.main(["course", "restore", str(dest)]) == 0
    assert f"restored 2 region(s) in {dest} from {course}" in capsys.readouterr().out
    assert (dest / "renderer" / "calc.py").read_text() == CALC


def _summary_with_a_long_failing_test():
    from renderer.course.checklist import Chapter, Item
    from renderer.course.report import TestRecord, summarize

    item = Item("ch01.add", 1, "beginner", "Add two numbers", "the plus operator")
    chapter = Chapter(1, "Basics", Path("chapters/01-basics/checklist.toml"), [item])
    long_id = "tests/references/test_against_mitsuba.py::" + "test_" + "x" * 150
    records = [TestRecord(f"tests/t.py::test_ok{i}", 1, ("ch01.add",), "passed")
               for i in range(12)]
    records.append(TestRecord(long_id, 1, ("ch01.add",), "failed", "add(1, 2) gave 4"))
    return summarize([chapter], records), long_id


def test_course_html_report_wraps_long_lines_and_folds_passed_tests():
    # bug: long node ids and measured reasons widened the table past a 1400-pixel window (the
    # reasons were cut off on the right), and every passed test of an item was listed in full
    from renderer.course.report import html_report

    summary, long_id = _summary_with_a_long_failing_test()
    page = html_report(summary)
    assert "table-layout: fixed" in page and "overflow-wrap: anywhere" in page
    assert page.count("<colgroup>") == 1                # the chapter's table has fixed columns
    assert f"failed {long_id}: add(1, 2) gave 4" in page   # the failure stays in view
    folded = page.split("<details>")[1].split("</details>")[0]
    assert "<summary>12 passed</summary>" in folded
    assert folded.count("passed tests/t.py::test_ok") == 12
    assert long_id not in folded


def test_course_list_says_which_items_have_exercises_and_mutants(course, tmp_path, capsys):
    # the listing named the regions and the items apart: an item with no exercise region (not
    # stubbed by an export) or with no mutant (its tests never shown to fail) did not stand out
    from .test_course_machinery import MUTANTS, add_mutants

    add_mutants(course, MUTANTS)
    assert cli.main(["course", "list", "--root", str(course)]) == 0
    out = capsys.readouterr().out
    assert "[beginner] ch01.add: Add two numbers (weight 1) — 1 exercise region, 2 mutants" in out
    assert ("[advanced] ch01.untested: Something nobody tests yet (weight 1) — no exercise "
            "region, no mutants") in out
    assert "Total: 2 chapters, 4 checklist items, 3 exercise regions, 2 mutants" in out

    dest = tmp_path / "student"                        # a student copy has no mutants at all
    export(course, dest, chapter=1)
    assert cli.main(["course", "list", "--root", str(dest)]) == 0
    out = capsys.readouterr().out
    assert "ch01.add: Add two numbers (weight 1) — 1 exercise region\n" in out
    assert "mutant" not in out

    add_mutants(course, {"broken.toml": 'id = "x"\n'})  # a mutant file still being written
    assert cli.main(["course", "list", "--root", str(course)]) == 0
    out = capsys.readouterr().out
    assert "mutants not counted:" in out and "broken.toml" in out
    assert "ch01.add: Add two numbers (weight 1) — 1 exercise region\n" in out


def test_course_mutant_table_stays_readable_and_ends_with_counts_per_chapter():
    # rows listed every catching test (lines of 600 characters for the path tracers), and the
    # table gave no counts: which chapters were fully caught had to be read off 80 rows
    from renderer.course.mutants import Mutant, MutantResult, format_summary, format_table

    def mutant(name, chapter, expect="caught"):
        return Mutant(f"ch0{chapter}.x.{name}", f"ch0{chapter}.x", "d", "f.py", "a", "b",
                      expect, Path("m.toml"), chapter)

    many = [f"tests/t.py::test_{k}" for k in range(9)]
    results = [MutantResult(mutant("many", 2), "caught", many),
               MutantResult(mutant("two", 2), "caught", many[:2]),
               MutantResult(mutant("harmless", 7, "survives"), "survived"),
               MutantResult(mutant("missed", 7), "survived"),
               MutantResult(mutant("broken", 9), "error", detail="the unmodified tests fail")]
    table = format_table(results)
    assert table[1].endswith("caught by 9 tests: test_0, test_1, test_2, …")
    assert table[2].endswith("caught by test_0, test_1")
    assert format_summary(results) == [
        "chapter 2: 2 mutants: 2 caught",
        "chapter 7: 2 mutants: 2 SURVIVED (1 expected)",
        "chapter 9: 1 mutant: 1 ERROR",
        "total: 5 mutants: 2 caught, 2 SURVIVED (1 expected), 1 ERROR",
    ]

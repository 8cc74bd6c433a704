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

    item = Item("ch01.add", 1, "beginner", "Add two numbers", ("the plus operator",))
    chapter = Chapter(1, "Basics", Path("chapters/01-basics/checklist.toml"), [item])
    long_id = "tests/references/test_against_mitsuba.py::" + "test_" + "x" * 150
    records = [TestRecord(f"tests/t.py::test_ok{i}", 1, ("ch01.add",), "passed")
               for i in range(12)]
    records.append(TestRecord(long_id, 1, ("ch01.add",), "failed", "add(1, 2) gave 4"))
    return summarize([chapter], records), long_id


def test_course_html_report_wraps_long_lines_and_folds_passed_tests():
    # bug: long node ids and measured reasons widened the table past a 1400-pixel window (the
    # reasons were cut off on the right), and every passed test of an item was listed in full
    from renderer.course.html_report import html_report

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


GRADED = '''\
chapter = 2
title = "More"

[[item]]
id = "ch02.twice"
level = "beginner"
text = "Double a number"
hints = ["what does doubling mean?", "add x to itself", "return 2 * x"]
'''

TWO_TESTS = '''\
import pytest

from renderer.calc import twice

pytestmark = pytest.mark.chapter(2)


@pytest.mark.item("ch02.twice")
def test_twice_four():
    assert twice(4) == 8, f"twice(4) gave {twice(4)}"


@pytest.mark.item("ch02.twice")
def test_twice_one():
    assert twice(1) == 2, f"twice(1) gave {twice(1)}"
'''


def _hints_shown(root, tmp_path, **kw):
    import json

    from renderer.course.grade import grade

    out = tmp_path / "r.json"
    grade(2, json_path=out, root=root, capture=True, **kw)
    return json.loads(out.read_text())["tests"][0]["output"]


def test_course_graded_hints_a_nudge_first_more_on_request_or_after_failing_runs(course,
                                                                               tmp_path):
    write(course / "chapters" / "02-more" / "checklist.toml", GRADED)
    write(course / "tests" / "test_more.py", TWO_TESTS)
    (course / "renderer" / "calc.py").write_text(CALC.replace("return 2 * x", "return x + 1"))
    first = _hints_shown(course, tmp_path)
    # two failing tests, one item: its hint once, the gentlest only, and how to get the next
    assert first.count("hint 1/3: what does doubling mean?") == 1, first
    assert "add x to itself" not in first and "return 2 * x" not in first
    assert "(a closer hint: `renderer grade --chapter 2 --hint 2`)" in first
    asked = _hints_shown(course, tmp_path, hint=3, count_failures=False)
    assert "hint 2/3: add x to itself" in asked and "hint 3/3: return 2 * x" in asked
    assert "a closer hint" not in asked
    # the second failing run in a row earns level 2 on the next run, the fourth level 3
    assert "hint 2/3" not in _hints_shown(course, tmp_path)
    third = _hints_shown(course, tmp_path)
    assert "hint 2/3: add x to itself" in third and "hint 3/3" not in third
    _hints_shown(course, tmp_path)
    assert "hint 3/3: return 2 * x" in _hints_shown(course, tmp_path)
    # a pass resets the count
    (course / "renderer" / "calc.py").write_text(CALC)
    _hints_shown(course, tmp_path)
    (course / "renderer" / "calc.py").write_text(CALC.replace("return 2 * x", "return x + 1"))
    assert "hint 2/3" not in _hints_shown(course, tmp_path)


def test_course_html_report_shows_the_chapters_render_beside_the_reference(monkeypatch):
    # bug: a report without an image test showed no pictures, even for chapters that render
    import renderer
    from renderer.course import html_report, pytest_plugin, report
    from renderer.course.checklist import Chapter, Item
    from renderer.course.exercise import ExerciseNotImplemented

    spec = {"reference": "cornell-box-emission", "integrator": "emission", "spp": 2}
    entry = pytest_plugin._chapter_render(spec)
    assert set(entry["images"]) == {"ours", "reference", "diff"}
    assert all(image["data"] for image in entry["images"].values())
    assert entry["label"].startswith("your render: cornell-box-emission, emission, 2 spp")
    item = Item("ch01.add", 1, "beginner", "Add two numbers", ("the plus operator",))
    chapter = Chapter(1, "Basics", Path("chapters/01-basics/checklist.toml"), [item],
                      render=spec)
    passed = report.TestRecord("t::a", 1, ("ch01.add",), "passed")
    summary = report.summarize([chapter], [passed])
    page = html_report.html_report(summary, renders={1: entry})
    for name in ("ours", "reference", "diff"):
        assert f'<img alt="{name}" src="data:image/png;base64,' in page   # tests passed

    def stub(*args, **kwargs):
        raise ExerciseNotImplemented("ch01.emission-only", "", "renderer/x.py", "f")

    monkeypatch.setattr(renderer, "render", stub)
    note = pytest_plugin._chapter_render(spec)["note"]
    assert note.startswith("TODO: exercise ch01.emission-only is not written yet")
    assert "TODO: exercise ch01.emission-only" in html_report.html_report(summary, renders={1: {"note": note}})

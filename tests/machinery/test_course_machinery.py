"""The course machinery on a miniature course built in a temporary folder.

The toy repository has the layout of the real one: a `renderer` package (with a copy of
`renderer/course`, so that the pytest plugin loaded in a subprocess is the one under test), two
chapters with checklists, and marked tests. pytest runs on it in subprocesses, whose working
directory and PYTHONPATH point at the toy repository.
"""
from __future__ import annotations

import argparse
import base64
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import renderer.course
from renderer.course import cli
from renderer.course.checklist import ChecklistError, load_checklist, load_checklists
from renderer.course.exercise import ExerciseNotImplemented, find_exercise_not_implemented
from renderer.course.export import ExportError, export, read_manifest, restore
from renderer.course.grade import grade
from renderer.course.mutants import MutantError, format_table, load_mutants, run_mutants
from renderer.course.regions import RegionError, find_regions, parse_regions

COURSE_PACKAGE = Path(renderer.course.__file__).parent

CALC = '''\
"""A toy library with three exercises."""


def add(a, b):
    """The sum of two numbers."""
    # BEGIN EXERCISE ch01.add
    total = a + b
    return total
    # END EXERCISE


class Scaler:
    def __init__(self, k):
        self.k = k

    def scale(self, x):
        if x is None:
            raise ValueError("x is None")
        # BEGIN EXERCISE ch01.scale
        return self.k * x
        # END EXERCISE


def twice(x):
    # BEGIN EXERCISE ch02.twice
    return 2 * x
    # END EXERCISE
'''

CHAPTER1 = '''\
chapter = 1
title = "Basics"

[[item]]
id = "ch01.add"
level = "beginner"
text = "Add two numbers"
hint = "the plus operator"

[[item]]
id = "ch01.scale"
level = "intermediate"
text = "Scale a number"
hint = "multiply by self.k"
weight = 2

[[item]]
id = "ch01.untested"
level = "advanced"
text = "Something nobody tests yet"
hint = "write a test"
'''

CHAPTER2 = '''\
chapter = 2
title = "More"

[[item]]
id = "ch02.twice"
level = "beginner"
text = "Double a number"
hint = "two times x"
'''

TESTS1 = '''\
import pytest

from renderer.calc import Scaler, add

pytestmark = pytest.mark.chapter(1)


@pytest.mark.item("ch01.add")
def test_add_small():
    assert add(1, 2) == 3, f"add(1, 2) gave {add(1, 2)}, expected 3"


@pytest.mark.item("ch01.add")
def test_add_negative():
    assert add(-1, -2) == -3, f"add(-1, -2) gave {add(-1, -2)}, expected -3"


@pytest.mark.item("ch01.scale")
def test_scale(checklist_images, tmp_path):
    picture = tmp_path / "ours.png"
    picture.write_bytes(b"\\x89PNG-ours")
    (tmp_path / "ref.png").write_bytes(b"\\x89PNG-reference")
    (tmp_path / "diff.png").write_bytes(b"\\x89PNG-difference")
    checklist_images(ours=picture, reference=tmp_path / "ref.png", diff=tmp_path / "diff.png",
                     label="three times two")
    assert Scaler(3).scale(2) == 6, f"Scaler(3).scale(2) gave {Scaler(3).scale(2)}, expected 6"
'''

TESTS2 = '''\
import pytest

from renderer.calc import twice


@pytest.mark.chapter(2)
@pytest.mark.item("ch02.twice")
def test_twice():
    assert twice(4) == 8, f"twice(4) gave {twice(4)}"
'''


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def make_course(root: Path) -> Path:
    """The toy course repository (all tests pass on it: it is the solution)."""
    shutil.copytree(COURSE_PACKAGE, root / "renderer" / "course",
                    ignore=shutil.ignore_patterns("__pycache__"))
    write(root / "renderer" / "__init__.py", '"""A toy library."""\n')
    write(root / "renderer" / "calc.py", CALC)
    write(root / "pyproject.toml", '[tool.pytest.ini_options]\naddopts = "--strict-markers"\n'
                                   'testpaths = ["tests"]\n')
    write(root / "chapters" / "01-basics" / "checklist.toml", CHAPTER1)
    write(root / "chapters" / "01-basics" / "README.md", "# Basics\n")
    write(root / "chapters" / "02-more" / "checklist.toml", CHAPTER2)
    write(root / "tests" / "test_basics.py", TESTS1)
    write(root / "tests" / "test_more.py", TESTS2)
    return root


@pytest.fixture
def course(tmp_path) -> Path:
    return make_course(tmp_path / "course")


def run_pytest(root: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(root), PYTHONDONTWRITEBYTECODE="1")
    env.pop("PYTEST_ADDOPTS", None)
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *args],
                          cwd=root, env=env, capture_output=True, text=True, timeout=120)


# ---------------------------------------------------------------------------------------------
# the exception


def test_course_exception_names_item_and_hint_and_is_found_in_chains():
    exc = ExerciseNotImplemented("ch05.cosine-sampling", "warp a disk")
    assert isinstance(exc, NotImplementedError)
    assert (exc.item, exc.hint) == ("ch05.cosine-sampling", "warp a disk")
    assert "ch05.cosine-sampling" in str(exc) and "warp a disk" in str(exc)
    import pickle
    again = pickle.loads(pickle.dumps(exc))
    assert (again.item, again.hint) == (exc.item, exc.hint)

    try:
        try:
            raise exc
        except ExerciseNotImplemented as inner:
            raise ValueError("a later step failed") from inner
    except ValueError as outer:
        assert find_exercise_not_implemented(outer) is exc
    try:
        try:
            raise exc
        except ExerciseNotImplemented:
            raise KeyError("while handling")  # implicit context, not cause
    except KeyError as outer:
        assert find_exercise_not_implemented(outer) is exc
    if sys.version_info >= (3, 11):
        group = ExceptionGroup("two", [ValueError("x"), exc])  # noqa: F821 (3.11+)
        assert find_exercise_not_implemented(group) is exc
    assert find_exercise_not_implemented(ValueError("unrelated")) is None


# ---------------------------------------------------------------------------------------------
# regions


def test_course_regions_are_found_with_function_chapter_and_lines(course):
    regions = find_regions(course)
    assert [(r.item, r.chapter, r.function) for r in regions] == [
        ("ch01.add", 1, "add"), ("ch01.scale", 1, "Scaler.scale"), ("ch02.twice", 2, "twice")]
    add = regions[0]
    lines = CALC.splitlines()
    assert add.file == Path("renderer/calc.py")
    assert lines[add.begin - 1].strip() == "# BEGIN EXERCISE ch01.add"
    assert lines[add.end - 1].strip() == "# END EXERCISE"
    assert add.end - add.begin == 3 and add.indent == "    "
    assert regions[1].indent == " " * 8


def test_course_region_markers_inside_strings_are_not_markers(tmp_path):
    path = write(tmp_path / "doc.py", '''\
        def f():
            """Example:
            # BEGIN EXERCISE ch01.example
            # END EXERCISE
            """
            return 1
        ''')
    assert parse_regions(path) == []


@pytest.mark.parametrize("source, line, words", [
    ("""\
     def f():
         # BEGIN EXERCISE ch01.a
         x = 1
         # BEGIN EXERCISE ch01.b
         y = 2
         # END EXERCISE
         # END EXERCISE
     """, 4, "cannot nest"),
    ("""\
     def f():
         # BEGIN EXERCISE ch01.a
         return 1
     """, 2, "no '# END EXERCISE'"),
    ("""\
     def f():
         return 1
         # END EXERCISE
     """, 3, "without a matching BEGIN"),
    ("""\
     def f():
         # BEGIN EXERCISE cosine-sampling
         return 1
         # END EXERCISE
     """, 2, "needs an item id"),
    ("""\
     def f():
         if True:
             # BEGIN EXERCISE ch01.a
             return 1
         # END EXERCISE
     """, 5, "must line up"),
    ("""\
     # BEGIN EXERCISE ch01.a
     X = 1
     # END EXERCISE
     """, 1, "not inside a function"),
    ("""\
     def f(x):
         if x:
             # BEGIN EXERCISE ch01.a
             y = 1
         return 2
             # END EXERCISE
     """, 5, "indented less than its markers"),
    ("""\
     def f():
         # BEGIN EXERCISE ch01.a
         # END EXERCISE
         return 1
     """, 2, "is empty"),
])
def test_course_malformed_regions_are_errors_naming_file_and_line(tmp_path, source, line, words):
    path = write(tmp_path / "bad.py", source)
    with pytest.raises(RegionError) as info:
        parse_regions(path)
    message = str(info.value)
    assert message.startswith(f"{path}:{line}:"), message
    assert words in message


# ---------------------------------------------------------------------------------------------
# checklists


def test_course_checklists_load_sorted_with_defaults(course):
    chapters = load_checklists(course)
    assert [(c.number, c.title) for c in chapters] == [(1, "Basics"), (2, "More")]
    scale = chapters[0].items[1]
    assert (scale.id, scale.level, scale.weight, scale.chapter) == ("ch01.scale", "intermediate",
                                                                    2.0, 1)
    assert chapters[0].items[0].weight == 1.0
    assert load_checklists(course / "nowhere") == []


GOOD_ITEM = 'id = "ch03.x"\nlevel = "beginner"\ntext = "T"\nhint = "H"\n'


@pytest.mark.parametrize("body, words", [
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM + '[[item]]\n' + GOOD_ITEM,
     "duplicate 'id'"),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM.replace("ch03.x", "ch04.x"),
     "'id' must start with ch03."),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM.replace("ch03.x", "ch03.Not_Valid"),
     "'id' must look like"),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM.replace("beginner", "expert"),
     "'level' must be one of beginner | intermediate | advanced"),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM.replace('hint = "H"\n', ""),
     "missing key 'hints'"),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM + 'hnit = "typo"\n',
     "unknown key(s) 'hnit'"),
    ('chapter = 3\ntitle = "T"\n[[item]]\n' + GOOD_ITEM + 'weight = -1\n',
     "'weight' must be a positive number"),
    ('chapter = 4\ntitle = "T"\n[[item]]\n' + GOOD_ITEM.replace("ch03", "ch04"),
     "the folder 03-topic says chapter 3"),
    ('chapter = "three"\ntitle = "T"\n', "'chapter' must be a chapter number"),
    ('chapter = 3\n[[item]]\n' + GOOD_ITEM, "missing key 'title'"),
    ('chapter = 3\ntitle = "T"\n', "at least one item"),
    ('chapter = 3\ntitle = "T"\n[[seed_item]]\ntext = "S"\nlevel = "beginner"\nitems = []\n',
     "'items' must be a non-empty list"),
    ('chapter = 3\ntitle = [oops\n', "not valid TOML"),
])
def test_course_checklist_errors_name_file_and_key(tmp_path, body, words):
    path = write(tmp_path / "chapters" / "03-topic" / "checklist.toml", body)
    with pytest.raises(ChecklistError) as info:
        load_checklist(path)
    assert str(info.value).startswith(str(path)), info.value
    assert words in str(info.value), info.value


def test_course_two_checklists_cannot_share_a_chapter(course):
    write(course / "chapters" / "01-again" / "checklist.toml",
          CHAPTER1.replace("ch01.", "ch01.other-"))
    with pytest.raises(ChecklistError, match="'chapter' 1 is also used by"):
        load_checklists(course)


# ---------------------------------------------------------------------------------------------
# export and restore


def load_module(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_course_export_stubs_the_chapter_and_keeps_other_solutions(course, tmp_path):
    write(course / "chapters" / "01-basics" / "mutants" / "m.toml", 'id = "secret"\n')
    write(course / "renderer" / "__pycache__" / "junk.pyc", "x")
    dest = tmp_path / "student"
    result = export(course, dest, chapter=1)
    assert [r.item for r in result.stubbed] == ["ch01.add", "ch01.scale"]
    assert not (dest / "chapters" / "01-basics" / "mutants").exists()
    assert not (dest / "renderer" / "__pycache__").exists()
    assert (dest / "chapters" / "01-basics" / "README.md").is_file()
    assert read_manifest(dest)["chapter"] == 1 and read_manifest(dest)["through"] == 1

    text = (dest / "renderer" / "calc.py").read_text()
    assert "total = a + b" not in text and "return self.k * x" not in text
    assert "return 2 * x" in text                       # chapter 2 keeps its solution
    assert text.count("# BEGIN EXERCISE") == 3 and text.count("# END EXERCISE") == 3
    assert 'raise ValueError("x is None")' in text      # code outside regions is untouched
    # the regions are still regions, now holding stubs, so the file can be exported again
    assert [r.item for r in find_regions(dest)] == ["ch01.add", "ch01.scale", "ch02.twice"]

    calc = load_module(dest / "renderer" / "calc.py", "exported_calc")
    with pytest.raises(ExerciseNotImplemented) as info:
        calc.add(1, 2)
    assert (info.value.item, info.value.hint) == ("ch01.add", "the plus operator")
    with pytest.raises(ExerciseNotImplemented, match="multiply by self.k"):
        calc.Scaler(2).scale(3)
    assert calc.twice(3) == 6

    again = export(course, tmp_path / "student-2", chapter=1, through=2)
    assert [r.item for r in again.stubbed] == ["ch01.add", "ch01.scale", "ch02.twice"]


def test_course_export_refuses_bad_requests(course, tmp_path):
    with pytest.raises(ExportError, match="chapter 7 has no checklist"):
        export(course, tmp_path / "a", chapter=7)
    with pytest.raises(ExportError, match="before --chapter"):
        export(course, tmp_path / "b", chapter=2, through=1)
    write(tmp_path / "full" / "file.txt", "x")
    with pytest.raises(ExportError, match="not an empty folder"):
        export(course, tmp_path / "full", chapter=1)
    with pytest.raises(ExportError, match="is the source repository or contains it"):
        export(course, course.parent, chapter=1)
    with pytest.raises(ExportError, match="inside the source repository"):
        export(course, course / "student", chapter=1)
    (course / "renderer" / "calc.py").write_text(CALC.replace("ch02.twice", "ch02.missing"))
    with pytest.raises(ExportError, match=r"renderer/calc.py:\d+ \(ch02.missing\)"):
        export(course, tmp_path / "c", chapter=2)


def test_course_export_uses_git_file_list_when_in_a_work_tree(course, tmp_path):
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    subprocess.run(["git", "init", "-q", str(course)], check=True)
    write(course / ".gitignore", "ignored.txt\n")
    write(course / "ignored.txt", "not part of the project")
    export(course, tmp_path / "student", chapter=1)
    assert not (tmp_path / "student" / "ignored.txt").exists()
    assert not (tmp_path / "student" / ".git").exists()
    assert (tmp_path / "student" / "renderer" / "calc.py").is_file()


def test_course_restore_brings_the_solutions_back(course, tmp_path):
    dest = tmp_path / "student"
    export(course, dest, chapter=1, through=2)
    only_two = restore(dest, course, chapters=[2])
    assert [r.item for r in only_two] == ["ch02.twice"]
    assert "total = a + b" not in (dest / "renderer" / "calc.py").read_text()
    restored = restore(dest, course)
    assert [r.item for r in restored] == ["ch01.add", "ch01.scale"]
    assert (dest / "renderer" / "calc.py").read_text() == CALC
    assert restore(dest, course) == []                  # nothing left to change

    (course / "renderer" / "calc.py").write_text(CALC.replace("ch01.scale", "ch01.other"))
    with pytest.raises(ExportError, match="no region for: renderer/calc.py ch01.scale"):
        restore(dest, course)


# ---------------------------------------------------------------------------------------------
# the pytest plugin

FAILING_AND_SKIPPED = '''\
import pytest

from renderer.calc import twice


@pytest.mark.chapter(2)
@pytest.mark.item("ch02.twice")
def test_twice_is_wrong_on_purpose():
    value = twice(2)
    assert value == 5, f"twice(2) gave {value}, expected 5\\nsecond line of the message"


@pytest.mark.chapter(2)
@pytest.mark.item("ch02.twice")
def test_twice_skipped():
    pytest.skip("needs something absent")
'''

GRADESCOPE_TEST_KEYS = {"name", "number", "score", "max_score", "output", "visibility"}


def check_gradescope_schema(data: dict) -> None:
    assert isinstance(data["tests"], list) and isinstance(data["score"], (int, float))
    for entry in data["tests"]:
        assert GRADESCOPE_TEST_KEYS <= set(entry), entry
        assert isinstance(entry["name"], str) and isinstance(entry["number"], str)
        assert isinstance(entry["output"], str)
        assert 0 <= entry["score"] <= entry["max_score"]
        assert entry["visibility"] in ("hidden", "after_due_date", "after_published", "visible")
        assert entry.get("status", "passed") in ("passed", "failed")
    assert data["score"] == pytest.approx(sum(e["score"] for e in data["tests"]))


def test_course_plugin_reports_passed_failed_and_not_run_items(course, tmp_path):
    write(course / "tests" / "test_extra.py", FAILING_AND_SKIPPED)
    results = tmp_path / "results.json"
    done = run_pytest(course, "--checklist-json", str(results))
    out = done.stdout
    assert done.returncode == 1, out
    assert "course checklist" in out
    assert "Chapter 1 — Basics: score 3/4 (75%)" in out
    assert "  ✓ Add two numbers (2/2 tests)" in out
    assert "  ✓ Scale a number (1/1 tests)" in out
    assert "  – Something nobody tests yet (no test of this item ran)" in out
    assert "Chapter 2 — More: score 0/1" in out
    assert ("  ✗ Double a number — twice(2) gave 4, expected 5\n"
            "      hint: two times x\n") in out
    assert "second line of the message" not in out.split("course checklist")[1]

    data = json.loads(results.read_text())
    check_gradescope_schema(data)
    by_name = {e["name"]: e for e in data["tests"]}
    assert list(by_name) == ["ch01.add: Add two numbers", "ch01.scale: Scale a number",
                             "ch01.untested: Something nobody tests yet",
                             "ch02.twice: Double a number"]
    assert [e["number"] for e in data["tests"]] == ["1.1", "1.2", "1.3", "2.1"]
    assert [e["score"] for e in data["tests"]] == [1, 2, 0, 0]
    assert [e["max_score"] for e in data["tests"]] == [1, 2, 1, 1]
    assert data["score"] == 3
    assert "test_twice_skipped" in by_name["ch02.twice: Double a number"]["output"]


def test_course_plugin_reports_stubs_as_todo_in_a_student_copy(course, tmp_path):
    dest = tmp_path / "student"
    export(course, dest, chapter=1)
    done = run_pytest(dest, "--checklist-json", str(tmp_path / "r.json"))
    out = done.stdout
    assert "Chapter 1 — Basics: score 0/4 (0%)" in out, out
    assert "  TODO Add two numbers\n      hint: the plus operator\n" in out
    assert "  TODO Scale a number\n      hint: multiply by self.k\n" in out
    assert "  ✓ Double a number (1/1 tests)" in out
    data = json.loads((tmp_path / "r.json").read_text())
    check_gradescope_schema(data)
    assert [e["status"] for e in data["tests"]] == ["failed", "failed", "failed", "passed"]


def test_course_plugin_selects_by_chapter_and_item(course):
    done = run_pytest(course, "--chapter", "2")
    assert "1 passed, 3 deselected" in done.stdout, done.stdout
    assert "Chapter 2 — More" in done.stdout and "Chapter 1" not in done.stdout
    done = run_pytest(course, "--item", "ch01.add")
    assert "2 passed, 2 deselected" in done.stdout, done.stdout
    checklist = done.stdout.split("course checklist")[1]
    assert "Chapter 1 — Basics: score 1/1" in checklist
    assert "Scale" not in checklist and "Chapter 2" not in checklist


def test_course_plugin_is_quiet_when_asked_or_without_chapters(course, tmp_path):
    done = run_pytest(course, "--no-checklist")
    assert done.returncode == 0 and "course checklist" not in done.stdout, done.stdout
    elsewhere = tmp_path / "elsewhere"
    write(elsewhere / "test_plain.py", '''\
        import pytest

        @pytest.mark.chapter(1)
        @pytest.mark.item("ch01.add")
        def test_marked_but_no_course_here():
            pass
        ''')
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    for extra in ([], ["-p", "no:renderer_checklist"]):
        plain = subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider",
                                *extra, str(elsewhere)], cwd=elsewhere, env=env,
                               capture_output=True, text=True, timeout=120)
        assert plain.returncode == 0, plain.stdout + plain.stderr
        assert "checklist" not in plain.stdout


def test_course_plugin_writes_self_contained_html_with_images(course, tmp_path):
    report = tmp_path / "report.html"
    done = run_pytest(course, "--checklist-html", str(report))
    assert done.returncode == 0, done.stdout
    page = report.read_text()
    for data in (b"\x89PNG-ours", b"\x89PNG-reference", b"\x89PNG-difference"):
        assert f"data:image/png;base64,{base64.b64encode(data).decode()}" in page
    assert page.count("<img ") == 3
    assert "three times two" in page and "Scale a number" in page
    assert 'src="http' not in page and "<link" not in page   # nothing outside the page


def test_course_attach_images_by_node_id(course, tmp_path):
    write(course / "tests" / "test_by_id.py", '''\
        import pytest
        from renderer.course.report import attach_images

        @pytest.mark.item("ch02.twice")
        def test_attached_by_id(request, tmp_path):
            (tmp_path / "z.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
            attach_images(request.node.nodeid, ours=tmp_path / "z.svg", zmap=tmp_path / "z.svg")
            attach_images(request, diff=tmp_path / "missing.png")
        ''')
    report = tmp_path / "report.html"
    done = run_pytest(course, "--item", "ch02.twice", "--checklist-html", str(report))
    assert done.returncode == 0, done.stdout + done.stderr
    page = report.read_text()
    assert page.count("data:image/svg+xml;base64,") == 2
    assert "zmap" in page and "missing:" in page and "missing.png" in page


CLOSING = '''\
chapter = 9
title = "Closing checklist"

[[seed_item]]
level = "beginner"
text = "Can add"
items = ["ch01.add"]

[[seed_item]]
level = "advanced"
text = "Can scale and double"
items = ["ch01.scale", "ch02.twice"]
'''


def test_course_plugin_prints_the_closing_skills_when_all_their_items_ran(course, tmp_path):
    write(course / "chapters" / "09-closing" / "checklist.toml", CLOSING)
    write(course / "tests" / "test_extra.py", FAILING_AND_SKIPPED)
    done = run_pytest(course, "--chapter", "9")
    out = done.stdout.split("course checklist")[1]
    assert "4 passed, 1 failed" in done.stdout or "1 failed, 4 passed" in done.stdout, out
    assert "The lesson's closing checklist: 1/2 skills" in out
    assert "  ✓ [beginner] Can add" in out
    assert "  ✗ [advanced] Can scale and double — not yet: ch02.twice (failed)" in out
    # without every mapped item in the run, the skills are not shown
    done = run_pytest(course, "--chapter", "1")
    assert "closing checklist" not in done.stdout
    result = grade(chapter=9, root=course, capture=True)
    assert [s["passed"] for s in result.seeds] == [True, False]


# ---------------------------------------------------------------------------------------------
# grading, mutants, command line


def test_course_grade_returns_the_checklist_and_writes_reports(course, tmp_path):
    result = grade(chapter=1, json_path=tmp_path / "g.json", html_path=tmp_path / "g.html",
                   root=course, capture=True)
    assert result.returncode == 0
    assert (result.score, result.max_score) == (3, 4)
    assert result.items["ch01.add"]["status"] == "passed"
    assert result.items["ch01.untested"]["status"] == "notrun"
    assert [c["number"] for c in result.chapters] == [1]
    check_gradescope_schema(json.loads((tmp_path / "g.json").read_text()))
    assert (tmp_path / "g.html").read_text().startswith("<!DOCTYPE html>")


MUTANTS = {
    "add-subtracts.toml": '''\
        id = "ch01.add.subtracts"
        item = "ch01.add"
        description = "adds the negated second operand"
        file = "renderer/calc.py"
        find = "total = a + b"
        replace = "total = a - b"
        ''',
    "harmless.toml": '''\
        [[mutant]]
        id = "ch01.add.plus-zero"
        item = "ch01.add"
        description = "adds zero: the same function, which no test can tell apart"
        file = "renderer/calc.py"
        find = "return total"
        replace = "return total + 0"
        expect = "survives"
        ''',
}


def add_mutants(course: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        write(course / "chapters" / "01-basics" / "mutants" / name, text)


def test_course_mutants_are_caught_or_survive_in_a_scratch_copy(course):
    add_mutants(course, MUTANTS)
    before = (course / "renderer" / "calc.py").read_bytes()
    results = run_mutants(chapter=1, root=course)
    assert (course / "renderer" / "calc.py").read_bytes() == before
    outcome = {r.mutant.id: r for r in results}
    caught = outcome["ch01.add.subtracts"]
    assert caught.outcome == "caught" and caught.as_expected
    assert sorted(n.rsplit("::", 1)[-1] for n in caught.failed) == ["test_add_negative",
                                                                   "test_add_small"]
    harmless = outcome["ch01.add.plus-zero"]
    assert harmless.outcome == "survived" and harmless.as_expected
    table = "\n".join(format_table(results))
    assert "caught by test_add_small, test_add_negative" in table or \
           "caught by test_add_negative, test_add_small" in table
    assert "SURVIVED (expected: harmless)" in table
    assert run_mutants(chapter=2, root=course) == []


@pytest.mark.parametrize("find, words", [
    ("def add", "'find' is not found inside region ch01.add"),         # outside the region
    ("total", "'find' is found 2 times inside region ch01.add"),
    ("return self.k * x", "'find' is not found inside region ch01.add"),  # another item's region
])
def test_course_mutant_find_must_occur_once_in_the_items_region(course, find, words):
    add_mutants(course, {"bad.toml": f'''\
        id = "bad"
        item = "ch01.add"
        description = "d"
        file = "renderer/calc.py"
        find = "{find}"
        replace = "oops"
        '''})
    with pytest.raises(MutantError) as info:
        load_mutants(course)
    assert "bad.toml" in str(info.value) and words in str(info.value), info.value


def test_course_mutant_validation_names_the_problem(course):
    base = dict(id="m", item="ch01.add", description="d", file="renderer/calc.py",
                find="total = a + b", replace="total = a - b")

    def check(words, **change):
        table = {**base, **change}
        body = "\n".join(f"{k} = {json.dumps(v)}" for k, v in table.items() if v is not None)
        add_mutants(course, {"m.toml": body + "\n"})
        with pytest.raises(MutantError, match=words):
            load_mutants(course)

    check("'item' 'ch01.nothing' is in no checklist", item="ch01.nothing")
    check("'item' ch02.twice is not of chapter 1", item="ch02.twice", find="return 2 * x")
    check("'file' renderer/nope.py does not exist", file="renderer/nope.py")
    check("'description' must be a non-empty string", description=None)
    check("does not parse", replace="total = a +")
    check("'expect' must be", expect="maybe")
    check(r"unknown key\(s\) 'colour'", colour="red")


def test_course_cli_commands(course, tmp_path, capsys):
    parser = argparse.ArgumentParser(prog="renderer")
    cli.add_subparsers(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["course", "export", "--chapter", "3", "--through", "5", "out"])
    assert (args.chapter, args.through, args.dest) == (3, 5, "out") and callable(args.func)
    args = parser.parse_args(["grade", "--chapter", "2", "--json", "r.json", "--html", "r.html"])
    assert (args.chapter, args.json, args.html) == ([2], "r.json", "r.html")

    assert cli.main(["course", "list", "--root", str(course)]) == 0
    listing = capsys.readouterr().out
    assert "Chapter 1 — Basics" in listing
    assert "renderer/calc.py:Scaler.scale" in listing and "ch01.scale" in listing
    assert "[advanced] ch01.untested: Something nobody tests yet (weight 1)" in listing

    dest = tmp_path / "student"
    assert cli.main(["course", "export", "--chapter", "1", "--root", str(course), str(dest)]) == 0
    assert "raise ExerciseNotImplemented" in (dest / "renderer" / "calc.py").read_text()
    assert cli.main(["course", "export", "--chapter", "1", "--root", str(course),
                     str(dest)]) == 1
    assert "is not an empty folder" in capsys.readouterr().err
    assert cli.main(["course", "restore", "--from", str(course), str(dest)]) == 0
    assert (dest / "renderer" / "calc.py").read_text() == CALC

    assert cli.main(["course", "mutants", "--root", str(course)]) == 0
    assert "no mutants" in capsys.readouterr().out
    assert cli.main(["course"]) == 2

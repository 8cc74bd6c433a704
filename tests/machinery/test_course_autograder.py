"""The autograder bundles, run as the platforms run them: the bundle's own `run_autograder`
(Gradescope) or `tests/run.sh` (PrairieLearn) in a temporary tree laid out like the platform's,
on a submission, and the results JSON validated against the platform's format.

The default run uses the miniature course of `test_course_machinery` (seconds); the slow test
grades the real chapter 6 with the leaderboard.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from .test_course_machinery import CALC, check_gradescope_schema, course  # noqa: F401 (fixture)

from renderer.course import cli
from renderer.course.autograder import bundle
from renderer.course.export import ExportError

REPO = Path(__file__).resolve().parents[2]
GRADESCOPE_TOP = {"score", "output", "tests", "visibility", "stdout_visibility",
                  "execution_time", "leaderboard", "extra_data"}
GRADESCOPE_TEST = {"name", "number", "score", "max_score", "status", "output", "visibility",
                   "tags", "extra_data", "output_format", "name_format"}


def validate_gradescope(data: dict) -> None:
    """Gradescope's results.json: only its keys, numbers where numbers go, valid visibilities."""
    assert set(data) <= GRADESCOPE_TOP, set(data) - GRADESCOPE_TOP
    check_gradescope_schema(data)
    for entry in data["tests"]:
        assert set(entry) <= GRADESCOPE_TEST, set(entry) - GRADESCOPE_TEST
    assert isinstance(data.get("execution_time", 0), (int, float))
    for entry in data.get("leaderboard", []):
        assert set(entry) <= {"name", "value", "order"} and isinstance(entry["name"], str)
        assert isinstance(entry["value"], (int, float, str))
        assert entry.get("order", "desc") in ("asc", "desc")


def validate_prairielearn(data: dict) -> None:
    """PrairieLearn's external-grader results: gradable, score in [0, 1], tests with points."""
    assert isinstance(data["gradable"], bool)
    assert 0.0 <= data["score"] <= 1.0
    assert isinstance(data.get("message", ""), str) and isinstance(data.get("output", ""), str)
    for test in data["tests"]:
        assert {"name", "points", "max_points"} <= set(test)
        assert 0 <= test["points"] <= test["max_points"]
    total = sum(t["max_points"] for t in data["tests"])
    if total:
        assert data["score"] == pytest.approx(sum(t["points"] for t in data["tests"]) / total)


def gradescope_tree(bundle_dir: Path, tmp_path: Path, submitted: dict[str, str]) -> Path:
    """/autograder as Gradescope lays it out: source/ (the unzipped bundle), submission/,
    results/; returns that root."""
    root = tmp_path / "autograder"
    (root / "results").mkdir(parents=True)
    with zipfile.ZipFile(bundle_dir / "autograder.zip") as zf:
        zf.extractall(root / "source")
    for rel, text in submitted.items():
        path = root / "submission" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    for script in ("setup.sh", "run_autograder"):   # zip keeps no modes on extraction
        (root / "source" / script).chmod(0o755)
    return root


def run_script(script: Path, **env) -> subprocess.CompletedProcess:
    environment = dict(os.environ, PYTHON=sys.executable, **env)
    environment.pop("PYTHONPATH", None)
    return subprocess.run(["bash", str(script)], env=environment, capture_output=True,
                          text=True, timeout=900)


def test_course_gradescope_bundle_grades_a_submission_as_gradescope_runs_it(course, tmp_path):
    dest = tmp_path / "bundle"
    files = bundle(course, dest, chapter=1, visibility={"ch01.scale": "after_due_date"})
    assert [f.name for f in files] == ["setup.sh", "run_autograder", "autograder.zip"]
    names = zipfile.ZipFile(dest / "autograder.zip").namelist()
    assert {"setup.sh", "run_autograder", "autograder.json", "course/tests/test_basics.py",
            "course/renderer/calc.py"} <= set(names)
    # a student's edited file, submitted on its own: add is right, scale is wrong; the changed
    # test in the submission is ignored (only the exercise regions are taken)
    broken = CALC.replace("return self.k * x", "return self.k + x")
    root = gradescope_tree(dest, tmp_path, {
        "calc.py": broken, "tests/test_basics.py": "def test_cheat():\n    pass\n"})
    done = run_script(root / "source" / "run_autograder", AUTOGRADER_ROOT=str(root))
    assert done.returncode == 0, done.stdout + done.stderr
    data = json.loads((root / "results" / "results.json").read_text(encoding="utf-8"))
    validate_gradescope(data)
    by_item = {t["name"].split(":")[0]: t for t in data["tests"]}
    assert by_item["ch01.add"]["status"] == "passed" and by_item["ch01.add"]["score"] == 1
    assert by_item["ch01.scale"]["status"] == "failed" and by_item["ch01.scale"]["score"] == 0
    assert by_item["ch01.scale"]["visibility"] == "after_due_date"
    assert by_item["ch01.add"]["visibility"] == "visible"
    assert "Scaler(3).scale(2) gave 5, expected 6" in by_item["ch01.scale"]["output"]
    assert data["score"] == 1
    assert "graded from your renderer/calc.py" in data["output"]


def test_course_gradescope_bundle_says_when_the_markers_are_gone(course, tmp_path):
    dest = tmp_path / "bundle"
    bundle(course, dest, chapter=1)
    no_markers = CALC.replace("    # BEGIN EXERCISE ch01.add\n", "")
    root = gradescope_tree(dest, tmp_path, {"renderer/calc.py": no_markers})
    done = run_script(root / "source" / "run_autograder", AUTOGRADER_ROOT=str(root))
    assert done.returncode == 0, done.stdout + done.stderr
    data = json.loads((root / "results" / "results.json").read_text(encoding="utf-8"))
    validate_gradescope(data)
    assert data["score"] == 0 and "Keep the '# BEGIN EXERCISE'" in data["output"]


def test_course_prairielearn_bundle_writes_the_external_grader_results(course, tmp_path):
    dest = tmp_path / "question"
    bundle(course, dest, chapter=1, fmt="prairielearn")
    assert (dest / "Dockerfile").is_file() and (dest / "info.json.example").is_file()
    info = json.loads((dest / "info.json.example").read_text())
    assert info["externalGradingOptions"]["entrypoint"] == "/grade/tests/run.sh"
    # /grade as PrairieLearn mounts it: tests/ (the question's), student/, results/
    grade_root = tmp_path / "grade"
    shutil.copytree(dest / "tests", grade_root / "tests")
    (grade_root / "results").mkdir()
    student = grade_root / "student" / "calc.py"
    student.parent.mkdir(parents=True)
    student.write_text(CALC, encoding="utf-8")
    done = run_script(grade_root / "tests" / "run.sh", GRADE_ROOT=str(grade_root))
    assert done.returncode == 0, done.stdout + done.stderr
    data = json.loads((grade_root / "results" / "results.json").read_text(encoding="utf-8"))
    validate_prairielearn(data)
    assert data["gradable"] is True
    # ch01.add (1) and ch01.scale (2) pass; ch01.untested (1) has no test: 3 of 4 points
    assert data["score"] == pytest.approx(3 / 4)


def test_course_gradescope_command_refuses_bad_settings(course, tmp_path, capsys):
    with pytest.raises(ExportError, match="no checklist item ch01.nope"):
        bundle(course, tmp_path / "a", chapter=1, visibility={"ch01.nope": "hidden"})
    with pytest.raises(ExportError, match="choose one of visible"):
        bundle(course, tmp_path / "b", chapter=1, visibility={"ch01.add": "later"})
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    assert cli.main(["course", "gradescope", "--chapter", "1", "--root", str(course),
                     str(tmp_path / "full")]) == 1
    assert "not an empty folder (--force" in capsys.readouterr().err


@pytest.mark.slow
def test_course_gradescope_bundle_of_chapter_6_with_the_leaderboard(tmp_path):
    dest = tmp_path / "bundle"
    bundle(REPO, dest, chapter=6, leaderboard={"reference": "cornell-box", "integrator": None,
                                               "spp": 4})
    solution = (REPO / "renderer" / "integrators" / "russian_roulette.py").read_text()
    root = gradescope_tree(dest, tmp_path, {"russian_roulette.py": solution})
    done = run_script(root / "source" / "run_autograder", AUTOGRADER_ROOT=str(root))
    assert done.returncode == 0, done.stdout + done.stderr
    data = json.loads((root / "results" / "results.json").read_text(encoding="utf-8"))
    validate_gradescope(data)
    assert data["score"] == 2 and [t["status"] for t in data["tests"]] == ["passed"]
    board = {e["name"]: e["value"] for e in data["leaderboard"]}
    assert board["efficiency 1/(MSE·s)"] == pytest.approx(
        1 / (board["MSE"] * board["time (s)"]), rel=0.01)

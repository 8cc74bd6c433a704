"""A real student copy (chapter 6 exported) as its student first meets it: the README, the
default render, and an unfinished exercise reached from the command line or from a script --
one line naming the exercise, the file and function, and the check command; exit 2; no
traceback anywhere."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from renderer.course.export import export

REPO = Path(__file__).resolve().parents[2]
TODO = ("TODO: exercise ch06.russian-roulette is not written yet: fill in russian_roulette in "
        "renderer/integrators/russian_roulette.py, then check it with `renderer grade --chapter 6`")


@pytest.fixture(scope="module")
def copy(tmp_path_factory) -> Path:
    dest = tmp_path_factory.mktemp("student") / "copy"
    export(REPO, dest, chapter=6)
    return dest


def run(copy: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    return subprocess.run([sys.executable, *args], cwd=copy, env=env, capture_output=True,
                          text=True, timeout=300)


def test_student_readme_says_what_the_copy_is_and_what_is_open(copy):
    text = (copy / "README.md").read_text(encoding="utf-8")
    assert text.startswith("# Your copy of the course: chapter 6")
    assert "`renderer/integrators/russian_roulette.py:russian_roulette`" in text
    assert ".venv/bin/renderer grade --chapter 6" in text
    assert "**TODO is expected**" in text
    assert "`chapters/06-russian-roulette/README.md`" in text
    assert "--hint 2" in text
    # the project's own README is kept, under docs/
    assert (copy / "docs" / "USAGE.md").read_text().startswith("# renderer")


def test_default_render_uses_only_finished_chapters_and_says_so(copy):
    done = run(copy, "-m", "renderer", "render", "-D", "res=8", "-D", "spp=1", "--quiet")
    assert done.returncode == 0, done.stderr
    assert ("student copy: chapter 6 is not finished yet (ch06.russian-roulette "
            "(renderer/integrators/russian_roulette.py:russian_roulette)); this render uses "
            "path_recursive (chapter 5)") in done.stderr
    assert "Traceback" not in done.stderr
    assert (copy / "cornell-box.exr").is_file()


def test_an_unfinished_exercise_is_one_line_and_exit_2_on_the_command_line(copy):
    done = run(copy, "-m", "renderer", "render", "-D", "res=8", "-D", "spp=1", "--quiet",
               "--integrator", "path")
    assert done.returncode == 2
    assert done.stderr.strip() == TODO


def test_an_unfinished_exercise_is_one_line_and_exit_2_in_a_script(copy):
    script = ("import numpy as np\n"
              "from renderer.integrators.russian_roulette import russian_roulette\n"
              "russian_roulette(np.ones((3, 4), np.float32), 9, np.random.default_rng(0))\n")
    done = run(copy, "-c", script)
    assert done.returncode == 2
    assert done.stderr.strip() == TODO

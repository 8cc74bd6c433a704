"""Every command a message suggests works: each scenario provokes a message, the test takes the
`renderer ...` commands quoted in it and runs them exactly as written, where the user would."""
from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .test_course_machinery import CALC, course, write  # noqa: F401 (fixture)
from .test_course_student_copy import GRADED, TWO_TESTS

from renderer.course.export import export

REPO = Path(__file__).resolve().parents[2]
SUGGESTED = re.compile(r"`(renderer [^`]+)`")
RENDERER = Path(sys.executable).with_name("renderer")


def run(command: str, cwd: Path, **env) -> subprocess.CompletedProcess:
    """A command line as the user types it; `renderer` is this environment's script."""
    argv = shlex.split(command)
    if argv[0] == "renderer":
        argv[0] = str(RENDERER) if RENDERER.exists() else shutil.which("renderer")
    environment = dict(os.environ, **env)
    environment.pop("PYTHONPATH", None)
    return subprocess.run(argv, cwd=cwd, env=environment, capture_output=True, text=True,
                          timeout=600)


def suggestions(text: str) -> list[str]:
    found = SUGGESTED.findall(text)
    assert found, f"no suggested command in: {text}"
    return found


def test_the_stub_line_and_the_hint_line_suggest_commands_that_work(course, tmp_path):
    write(course / "chapters" / "02-more" / "checklist.toml", GRADED)
    write(course / "tests" / "test_more.py", TWO_TESTS)
    dest = tmp_path / "student"
    export(course, dest, chapter=1, through=2)
    first = run("renderer grade", dest)
    assert "TODO: exercise ch01.add is not written yet" in first.stdout, first.stdout
    commands = set(suggestions(first.stdout))
    assert commands == {"renderer grade --chapter 1", "renderer grade --chapter 2",
                        "renderer grade --chapter 2 --hint 2"}, commands
    for command in sorted(commands):
        done = run(command, dest)
        # it runs the chapter's checks and prints the checklist (exit 1: items still open)
        assert done.returncode in (0, 1) and "course checklist" in done.stdout, done.stdout
        assert "Traceback" not in done.stdout + done.stderr
        if "--hint 2" in command:
            assert "hint 2/3: add x to itself" in done.stdout


def test_help_suggests_the_scene_list():
    done = run("renderer render --help", REPO)
    for command in suggestions(done.stdout):
        assert run(command, REPO).returncode == 0


@pytest.mark.mitsuba
@pytest.mark.slow
def test_reference_messages_suggest_builds_that_work(tmp_path):
    pytest.importorskip("mitsuba")
    folder = tmp_path / "refs"
    (folder / "scenes").mkdir(parents=True)
    shutil.copy(REPO / "renderer" / "scenes" / "furnace-sphere.xml", folder / "scenes")
    (folder / "references.toml").write_text(
        '[tiny]\nscene = "scenes/furnace-sphere.xml"\nparams = { res = 8 }\nspp = 16\n'
        'description = "a furnace at 8x8"\n', encoding="utf-8")
    env = {"RENDERER_REFERENCE_DIR": str(folder)}
    # never built: check and bench both say how to build it
    check = run("renderer reference check", tmp_path, **env)
    assert check.returncode == 1
    bench = run("renderer bench tiny --spp-ladder 1 --quiet", tmp_path, **env)
    assert bench.returncode == 2
    commands = suggestions(check.stderr) + suggestions(bench.stderr)
    assert set(commands) == {"renderer reference build tiny"}, commands
    done = run(commands[0], tmp_path, **env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert run("renderer reference check", tmp_path, **env).returncode == 0
    assert run("renderer bench tiny --spp-ladder 1 --quiet", tmp_path, **env).returncode == 0


@pytest.mark.mitsuba
@pytest.mark.slow
def test_bench_and_reference_build_take_a_built_in_scene(tmp_path):
    # bug: `renderer bench furnace-sphere` suggested `renderer reference build furnace-sphere`,
    # which then failed: both take built-in scenes now
    pytest.importorskip("mitsuba")
    env = {"RENDERER_REFERENCE_DIR": str(tmp_path / "refs")}
    bench = run("renderer bench furnace-sphere -D res=8 --spp-ladder 1 --reference-spp 16 "
                "--quiet", tmp_path, **env)
    assert bench.returncode == 0, bench.stdout + bench.stderr
    assert "furnace-sphere: no committed reference; Mitsuba" in bench.stdout
    build = run("renderer reference build furnace-sphere -D res=8 --spp 16 --quiet", tmp_path,
                **env)
    assert build.returncode == 0, build.stdout + build.stderr
    assert (tmp_path / "refs" / "furnace-sphere.exr").is_file()

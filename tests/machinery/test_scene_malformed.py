"""Malformed scene files: each gives one SceneError whose one-line message names the file, the
line, the offending element and what is supported.

Every file in `malformed/` starts with a comment `<!-- expect: a | b | ... -->` listing the
substrings its message must contain.
"""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_file

HERE = Path(__file__).parent / "malformed"
FILES = sorted(HERE.glob("*.xml"))


def expectations(path: Path) -> list[str]:
    first = path.read_text().splitlines()[0]
    match = re.fullmatch(r"<!-- expect: (.*) -->", first)
    assert match, f"{path.name} must start with an expect comment"
    return [part.strip() for part in match.group(1).split(" | ")]


def test_there_are_enough_malformed_scenes():
    assert len(FILES) >= 13


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_malformed_scene_names_file_line_and_element(path):
    with pytest.raises(SceneError) as info:
        load_file(path)
    message = str(info.value)
    assert "\n" not in message
    assert path.name in message
    for needle in expectations(path):
        assert needle in message, f"{needle!r} not in {message!r}"


def test_load_file_of_a_missing_file():
    with pytest.raises(SceneError, match="nothing.xml: cannot read the scene file"):
        load_file(HERE / "nothing.xml")


SCRIPT = """
import sys
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_file
try:
    load_file(sys.argv[1])
except SceneError as e:
    print(f"error: {e}", file=sys.stderr)
    sys.exit(2)
"""

SAMPLE = ["unknown_plugin.xml", "malformed.xml", "unsupported_filter.xml"]


@pytest.mark.parametrize("name", SAMPLE)
def test_a_caller_can_print_the_error_as_one_line(name):
    path = HERE / name
    run = subprocess.run([sys.executable, "-c", SCRIPT, str(path)], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in run.stderr
    assert name in lines[0] and expectations(path)[1] in lines[0]


@pytest.mark.parametrize("name", SAMPLE)
def test_the_cli_prints_one_line_and_exits_2(name):
    path = HERE / name
    run = subprocess.run([sys.executable, "-m", "renderer", "render", str(path), "--quiet"],
                         capture_output=True, text=True, timeout=120)
    assert "Traceback" not in run.stderr, run.stderr
    assert run.returncode == 2, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and expectations(path)[1] in lines[0]

"""The README's set-up commands are the ones CI runs (`.ci/run`), letter for letter."""
from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _commands(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines()
            if line.strip() and not line.strip().startswith("#")]


def test_ci_runs_exactly_the_readme_set_up_commands():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    setup = readme.split("## Set-up", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    wanted = _commands(setup)
    assert len(wanted) == 2, wanted
    ci = _commands((REPO / ".ci" / "run").read_text(encoding="utf-8"))
    venv = [c for c in ci if re.search(r"\bvenv\b|\.venv/", c)]
    assert venv == wanted, (venv, wanted)


def test_the_readme_lists_only_plugins_we_support():
    from renderer import registry
    from renderer.integrators import MITSUBA_TYPES

    readme = (REPO / "README.md").read_text(encoding="utf-8")
    table = readme.split("## Supported Mitsuba plugins", 1)[1].split("\n\n", 2)[2]
    table = table.split("\n\n", 1)[0]
    registry.load_plugins()
    listed = 0
    for row in table.splitlines()[2:]:
        kinds, plugins = [c.strip() for c in row.strip("|").split("|")]
        names = re.findall(r"`([a-z_]+)`", plugins.split("(")[0])
        supported = set(MITSUBA_TYPES) if kinds == "integrator" else {
            n for kind in kinds.split(", ") for n in registry.registered(kind)}
        assert set(names) <= supported, (kinds, set(names) - supported)
        listed += len(names)
    assert listed >= 20

"""The real course agrees with itself: exercise regions, checklists, tests and mutants.

- every exercise region in renderer/ names an item of some chapters/*/checklist.toml;
- every checklist item is verified by at least one test carrying its `item` marker, and tests
  only name items that exist, in their own chapter;
- the lesson's closing checklist (chapter 10) maps its skills to items that exist;
- every mutant file is valid (its `find` text occurs once in its item's region).

The tests are found the way pytest finds them: `pytest tests --collect-only` in a subprocess,
with the checklist plugin's raw dump.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from renderer.course.checklist import all_items, load_checklists
from renderer.course.mutants import load_mutants
from renderer.course.regions import find_regions

ROOT = Path(__file__).resolve().parents[2]

# Checklist items allowed to have no test yet, because the chapter is still being written.
# Every entry is a debt: remove it when the item's tests land (the check below fails on an
# entry that is no longer needed, so the list cannot silently go stale).
ITEMS_WITHOUT_TESTS_YET: set[str] = set()


@pytest.fixture(scope="module")
def chapters():
    return load_checklists(ROOT)


@pytest.fixture(scope="module")
def collected(tmp_path_factory):
    """The plugin's dump of a collect-only run of the whole suite, and pytest's output."""
    dump = tmp_path_factory.mktemp("collect") / "dump.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONDONTWRITEBYTECODE="1")
    env.pop("PYTEST_ADDOPTS", None)
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "tests", "--collect-only", "-q", "-p", "no:cacheprovider",
         "--continue-on-collection-errors", "--no-checklist", "--checklist-dump", str(dump)],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert dump.is_file(), done.stdout + done.stderr
    return json.loads(dump.read_text(encoding="utf-8")), done.stdout


def test_course_every_region_names_a_checklist_item(chapters):
    items = all_items(chapters)
    regions = find_regions(ROOT)           # also fails on any malformed region
    orphans = [f"{r.where()} ({r.function}): {r.item}" for r in regions if r.item not in items]
    print(f"{len(regions)} exercise regions, {len(items)} checklist items")
    assert not orphans, "exercise regions naming items that no checklist defines:\n  " + \
        "\n  ".join(orphans)


def test_course_every_checklist_item_has_a_test(chapters, collected):
    data, output = collected
    tested = {i for t in data["tests"] for i in t["items"]}
    items = all_items(chapters)
    missing = sorted(set(items) - tested)
    print("items without any test:", ", ".join(missing) or "none")
    errors = [line for line in output.splitlines() if line.startswith("ERROR")]
    if errors:
        print("collection errors (their tests are not counted):\n  " + "\n  ".join(errors))
    not_allowed = [i for i in missing if i not in ITEMS_WITHOUT_TESTS_YET]
    assert not not_allowed, "checklist items with no test carrying their item marker:\n  " + \
        "\n  ".join(f"{i} ({items[i].text})" for i in not_allowed)
    stale = sorted(ITEMS_WITHOUT_TESTS_YET - set(missing))
    assert not stale, f"remove from ITEMS_WITHOUT_TESTS_YET (tested now, or no longer an " \
                      f"item): {', '.join(stale)}"


def test_course_tests_name_existing_items_of_their_chapter(collected):
    data, _ = collected
    unknown = [f"{item}: {', '.join(nodeids[:3])}"
               for item, nodeids in sorted(data["unknown_items"].items())]
    assert not unknown, "tests name items that no checklist defines:\n  " + "\n  ".join(unknown)
    assert not data["problems"], "marker problems:\n  " + "\n  ".join(data["problems"])


def test_course_closing_checklist_maps_skills_to_existing_items(chapters):
    items = all_items(chapters)
    seeds = [(c.number, s) for c in chapters for s in c.seed_items]
    assert len(seeds) == 13, f"the lesson's closing checklist has 13 skills, found {len(seeds)}"
    assert {s.level for _, s in seeds} == {"beginner", "intermediate", "advanced"}
    missing = sorted({i for _, s in seeds for i in s.items if i not in items})
    assert not missing, "chapter 10 maps skills to items that no checklist defines: " + \
        ", ".join(missing)


def test_course_mutants_are_valid():
    mutants = load_mutants(ROOT)           # raises MutantError naming the file and key
    print(f"{len(mutants)} mutants")
    for mutant in mutants:
        assert mutant.description.strip()

"""From test outcomes to the course checklist: terminal text, Gradescope JSON, HTML, raw dump.

The pytest plugin (`renderer.course.pytest_plugin`) fills one `TestRecord` per selected test;
`summarize` turns the records and the chapters' checklists into per-item results:

- ✓ passed: every test of the item that ran passed (skipped tests do not count either way);
- ✗ failed: some test failed; the reason shown is the first line of its assertion message;
- TODO: no test failed outright, but some raised `ExerciseNotImplemented` (a stub);
- – not run: no test of the item ran in this session (deselected, skipped, or none written).

An item scores its weight when it passed and 0 otherwise; a chapter's score is the sum over its
items. Only chapters with at least one selected test are reported.

Image tests attach their pictures with `attach_images` (or the `checklist_images` fixture of
the plugin); the HTML report (`renderer.course.html_report`) shows them side by side, embedded
as data URIs.
"""
from __future__ import annotations

import base64
import json
import mimetypes
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .checklist import Chapter, Item, SeedItem, all_items

__all__ = ["TestRecord", "ItemResult", "ChapterResult", "SeedResult", "Summary", "summarize",
           "attach_images", "format_text", "item_line", "hint_lines", "hint_level", "gradescope_json", "dump",
           "USER_PROPERTY"]

USER_PROPERTY = "checklist_images"   # the key attach_images uses in a test's user_properties
_BY_NODEID: dict[str, list[dict]] = {}  # attachments made by node id, collected by the plugin

# how bad an outcome is: a test's outcome is the worst over its setup, call and teardown
OUTCOME_RANK = {"notrun": 0, "passed": 1, "skipped": 2, "todo": 3, "failed": 4}


@dataclass
class TestRecord:
    """What the plugin learned about one selected test."""
    nodeid: str
    chapter: int | None
    items: tuple[str, ...]
    outcome: str = "notrun"        # notrun | passed | skipped | todo | failed
    reason: str = ""               # failure (first line), skip reason, or the stub's item
    hint: str = ""                 # the stub's hint when outcome is todo
    images: list[dict] = field(default_factory=list)  # {"label", "images": {name: {...}}}

    def update(self, outcome: str, reason: str = "", hint: str = "") -> None:
        """Keep the worst outcome seen so far, with its reason."""
        if OUTCOME_RANK[outcome] > OUTCOME_RANK[self.outcome]:
            self.outcome, self.reason, self.hint = outcome, reason, hint

    @property
    def name(self) -> str:
        return self.nodeid.rsplit("::", 1)[-1]


@dataclass
class ItemResult:
    item: Item
    tests: list[TestRecord]
    status: str          # passed | failed | todo | notrun
    reason: str          # why, for failed / todo / notrun

    @property
    def ran(self) -> list[TestRecord]:
        return [t for t in self.tests if t.outcome in ("passed", "failed", "todo")]

    @property
    def passed_count(self) -> int:
        return sum(t.outcome == "passed" for t in self.tests)

    @property
    def skipped_count(self) -> int:
        return sum(t.outcome == "skipped" for t in self.tests)

    @property
    def score(self) -> float:
        return self.item.weight if self.status == "passed" else 0.0


@dataclass
class ChapterResult:
    chapter: Chapter
    items: list[ItemResult]

    @property
    def score(self) -> float:
        return sum(r.score for r in self.items)

    @property
    def max_score(self) -> float:
        return sum(r.item.weight for r in self.items)


@dataclass
class SeedResult:
    seed: SeedItem
    passed: bool
    not_passed: list[tuple[str, str]]   # (item id, its status) for the mapped items not passed


@dataclass
class Summary:
    chapters: list[ChapterResult]
    seeds: list[SeedResult] | None      # None unless every mapped item has a result
    unknown_items: dict[str, list[str]]  # item id used by tests but in no checklist -> node ids
    untagged: list[str]                 # tests with a chapter marker but no item marker
    problems: list[str]                 # checklist loading errors, bad markers
    hint_level: int = 1                 # graded hints shown for every item (`--hint N`)
    hint_levels: dict[str, int] = field(default_factory=dict)  # item id -> level earned by
                                        # earlier failing runs (`renderer grade` keeps count)

    @property
    def score(self) -> float:
        return sum(c.score for c in self.chapters)

    @property
    def max_score(self) -> float:
        return sum(c.max_score for c in self.chapters)

    def item_results(self) -> dict[str, ItemResult]:
        return {r.item.id: r for c in self.chapters for r in c.items}


def _item_result(item: Item, tests: list[TestRecord]) -> ItemResult:
    ran = [t for t in tests if t.outcome in ("passed", "failed", "todo")]
    failed = [t for t in ran if t.outcome == "failed"]
    todo = [t for t in ran if t.outcome == "todo"]
    if failed:
        return ItemResult(item, tests, "failed", failed[0].reason)
    if todo:
        stubs = sorted({t.reason for t in todo if t.reason and t.reason != item.id})
        reason = "needs " + ", ".join(stubs) if stubs else "not implemented yet"
        return ItemResult(item, tests, "todo", reason)
    if ran:
        return ItemResult(item, tests, "passed", "")
    skipped = [t for t in tests if t.outcome == "skipped"]
    if skipped:
        return ItemResult(item, tests, "notrun", f"skipped: {skipped[0].reason}".rstrip(": "))
    return ItemResult(item, tests, "notrun", "no test of this item ran")


def summarize(chapters: list[Chapter], records: list[TestRecord], items: set[str] | None = None,
              every_chapter: bool = False, problems: list[str] | None = None,
              hint_level: int = 1, hint_levels: dict[str, int] | None = None) -> Summary:
    """The checklist results of a session.

    `items` restricts each chapter to those item ids (the plugin's --item selection).
    `every_chapter` reports chapters without any selected test too (for the raw dump).
    """
    known = all_items(chapters)
    by_item: dict[str, list[TestRecord]] = {}
    unknown: dict[str, list[str]] = {}
    for record in records:
        for item_id in record.items:
            by_item.setdefault(item_id, []).append(record)
            if item_id not in known:
                unknown.setdefault(item_id, []).append(record.nodeid)
    with_tests = {r.chapter for r in records}
    results = []
    for chapter in chapters:
        if not every_chapter and chapter.number not in with_tests:
            continue
        chosen = [i for i in chapter.items if items is None or i.id in items]
        if chosen or every_chapter:
            results.append(ChapterResult(chapter, [_item_result(i, by_item.get(i.id, []))
                                                   for i in chosen]))
    status = {r.item.id: r.status for c in results for r in c.items}
    seeds = None
    seed_items = [s for c in chapters for s in c.seed_items]
    mapped = {i for s in seed_items for i in s.items}
    if seed_items and all(status.get(i, "notrun") != "notrun" for i in mapped):
        seeds = []
        for seed in seed_items:
            missing = [(i, status[i]) for i in seed.items if status[i] != "passed"]
            seeds.append(SeedResult(seed, not missing, missing))
    untagged = [r.nodeid for r in records if not r.items]
    return Summary(results, seeds, unknown, untagged, list(problems or []), hint_level,
                   dict(hint_levels or {}))


# ----------------------------------------------------------------------------------------------
# images attached by tests

def attach_images(request_or_nodeid, ours=None, reference=None, diff=None, label: str = "",
                  **more) -> None:
    """Attach image files to the current test for the HTML report.

    `request_or_nodeid` is the test's `request` fixture, its node (`request.node`), or its node
    id string. `ours`, `reference`, `diff` (and any other keyword, e.g. `zmap=`) are paths to
    image files (PNG, JPEG, SVG, ...); they are read when the test finishes, so they may be
    written after this call. Call it several times for several image sets.
    """
    images = {name: os.fspath(path) for name, path in
              {"ours": ours, "reference": reference, "diff": diff, **more}.items()
              if path is not None}
    if not images:
        raise ValueError("attach_images needs at least one image path")
    entry = {"label": str(label), "images": images}
    node = getattr(request_or_nodeid, "node", request_or_nodeid)
    if hasattr(node, "user_properties"):
        node.user_properties.append((USER_PROPERTY, entry))
    elif isinstance(request_or_nodeid, str):
        _BY_NODEID.setdefault(request_or_nodeid, []).append(entry)
    else:
        raise TypeError("attach_images takes the request fixture, a test node or a node id, "
                        f"not {type(request_or_nodeid).__name__}")


def take_attachments(nodeid: str, user_properties) -> list[dict]:
    """The image sets attached to a test, with each file read and base64-encoded."""
    entries = [value for key, value in user_properties if key == USER_PROPERTY]
    entries += _BY_NODEID.pop(nodeid, [])
    loaded = []
    for entry in entries:
        images = {}
        for name, path in entry["images"].items():
            mime = mimetypes.guess_type(path)[0] or "application/octet-stream"
            try:
                data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
                images[name] = {"path": path, "mime": mime, "data": data}
            except OSError as exc:
                images[name] = {"path": path, "mime": mime, "error": str(exc)}
        loaded.append({"label": entry["label"], "images": images})
    return loaded


# ----------------------------------------------------------------------------------------------
# terminal

_SYMBOLS = {"passed": "✓", "failed": "✗", "todo": "TODO", "notrun": "–"}
_ASCII = {"passed": "+", "failed": "x", "todo": "TODO", "notrun": "-"}


def _number(x: float) -> str:
    return f"{x:g}"


def _tests_note(result: ItemResult) -> str:
    note = f"({result.passed_count}/{len(result.ran)} tests"
    if result.skipped_count:
        note += f", {result.skipped_count} skipped"
    return note + ")"


def item_line(result: ItemResult, symbols: dict[str, str] = _SYMBOLS, dash: str = "—") -> str:
    """One checklist line: `✓ text (n/n tests)`, `✗ text — reason`, `TODO text`, ...
    (the hints follow on lines of their own: `hint_lines`)."""
    text, symbol = result.item.text, symbols[result.status]
    if result.status == "passed":
        return f"{symbol} {text} {_tests_note(result)}"
    if result.status == "failed":
        return f"{symbol} {text} {dash} {result.reason}"
    if result.status == "todo":
        extra = f" ({result.reason})" if result.reason.startswith("needs ") else ""
        return f"{symbol} {text}{extra}"
    return f"{symbol} {text} ({result.reason})"


def hint_level(summary: "Summary", item: Item) -> int:
    """How many of an item's graded hints to show: the requested level (`--hint N`), raised by
    the item's earlier failing runs (`Summary.hint_levels`), within 1..len(hints)."""
    level = max(summary.hint_level, summary.hint_levels.get(item.id, 1))
    return max(1, min(level, len(item.hints)))


def hint_lines(result: ItemResult, level: int) -> list[str]:
    """The item's hints up to `level`, once per item, and how to ask for the next one."""
    if result.status not in ("failed", "todo"):
        return []
    hints = result.item.hints
    lines = [f"hint {n}/{len(hints)}: {h}" if len(hints) > 1 else f"hint: {h}"
             for n, h in enumerate(result.item.hints_up_to(level), start=1)]
    if level < len(hints):
        lines.append(f"(a closer hint: `renderer grade --chapter {result.item.chapter} "
                     f"--hint {level + 1}`)")
    return lines


def format_text(summary: Summary, ascii_only: bool = False) -> list[str]:
    """The checklist as lines of text (no trailing newlines)."""
    symbols, dash = (_ASCII, "--") if ascii_only else (_SYMBOLS, "—")
    lines = []
    for problem in summary.problems:
        lines.append(f"checklist problem: {problem}")
    for chapter in summary.chapters:
        percent = (f" ({100 * chapter.score / chapter.max_score:.0f}%)"
                   if chapter.max_score else "")
        lines.append(f"Chapter {chapter.chapter.number} {dash} {chapter.chapter.title}: "
                     f"score {_number(chapter.score)}/{_number(chapter.max_score)}{percent}")
        for r in chapter.items:
            lines.append("  " + item_line(r, symbols, dash))
            lines.extend("      " + h for h in hint_lines(r, hint_level(summary, r.item)))
    if len(summary.chapters) > 1:
        lines.append(f"Total: {_number(summary.score)}/{_number(summary.max_score)}")
    if summary.seeds is not None:
        shown = sum(s.passed for s in summary.seeds)
        lines.append(f"The lesson's closing checklist: {shown}/{len(summary.seeds)} skills "
                     f"demonstrated by their autograded items")
        for seed in summary.seeds:
            symbol = symbols["passed" if seed.passed else "failed"]
            line = f"  {symbol} [{seed.seed.level}] {seed.seed.text}"
            if not seed.passed:
                line += f" {dash} not yet: " + ", ".join(f"{i} ({s})" for i, s in seed.not_passed)
            lines.append(line)
    for item_id, nodeids in sorted(summary.unknown_items.items()):
        lines.append(f"tests name item {item_id!r}, which no checklist defines "
                     f"({len(nodeids)} test{'s' * (len(nodeids) != 1)}, e.g. {nodeids[0]})")
    return lines


# ----------------------------------------------------------------------------------------------
# Gradescope

def _item_output(result: ItemResult, level: int) -> str:
    lines = [item_line(result)] + ["  " + h for h in hint_lines(result, level)]
    for test in result.tests:
        reason = f": {test.reason}" if test.reason and test.outcome != "passed" else ""
        lines.append(f"  {test.outcome:7s} {test.nodeid}{reason}")
    return "\n".join(lines)


def gradescope_json(summary: Summary) -> dict:
    """Gradescope's results.json: one test entry per checklist item, worth its weight."""
    tests = []
    for chapter in summary.chapters:
        for index, result in enumerate(chapter.items, start=1):
            tests.append({
                "name": f"{result.item.id}: {result.item.text}",
                "number": f"{chapter.chapter.number}.{index}",
                "score": result.score,
                "max_score": result.item.weight,
                "status": "passed" if result.status == "passed" else "failed",
                "output": _item_output(result, hint_level(summary, result.item)),
                "visibility": result.item.visibility,
            })
    return {
        "score": summary.score,
        "output": "\n".join(format_text(summary)),
        "visibility": "visible",
        "stdout_visibility": "visible",
        "tests": tests,
    }


# ----------------------------------------------------------------------------------------------
# raw dump (for the mutant runner and the consistency checks)

def dump(summary: Summary, records: list[TestRecord]) -> dict:
    def record(t: TestRecord) -> dict:
        d = asdict(t)
        d["images"] = [{"label": e["label"], "images": sorted(e["images"])} for e in t.images]
        return d

    return {
        "tests": [record(t) for t in records],
        "chapters": [{
            "number": c.chapter.number, "title": c.chapter.title,
            "score": c.score, "max_score": c.max_score,
            "items": [{"id": r.item.id, "status": r.status, "reason": r.reason,
                       "tests": [t.nodeid for t in r.tests]} for r in c.items],
        } for c in summary.chapters],
        "seeds": None if summary.seeds is None else [
            {"text": s.seed.text, "level": s.seed.level, "items": list(s.seed.items),
             "passed": s.passed, "not_passed": [list(p) for p in s.not_passed]}
            for s in summary.seeds],
        "unknown_items": summary.unknown_items,
        "untagged": summary.untagged,
        "problems": summary.problems,
    }


def write_json(path: str | os.PathLike, data: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")


def write_text(path: str | os.PathLike, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")

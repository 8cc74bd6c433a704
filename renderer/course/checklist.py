"""Loading and validating the chapters' checklists (`chapters/NN-name/checklist.toml`).

A checklist names what a student must be able to do at the end of a chapter:

    chapter = 5
    title = "Sampling directions"

    [[item]]
    id = "ch05.cosine-sampling"     # chNN. + a name; NN is this chapter
    level = "beginner"              # beginner | intermediate | advanced
    text = "Sample directions with density cos θ / π"
    hints = [                       # graded: a nudge first, the near-answer last
        "Which density on the unit disk becomes cos θ / π once lifted onto the hemisphere?",
        "Sample the disk uniformly (r = √u₁, φ = 2π u₂), then lift: z = √(1 − r²)",
    ]
    weight = 1                      # optional, default 1: its share of the chapter's score
    visibility = "visible"          # optional: Gradescope's visibility of this item's result

`hint = "..."` (one string) is accepted as a single-level `hints`. `renderer grade` shows the
first hint; `--hint N` (or repeated failing runs of the item) shows hints up to level N.

A chapter whose code renders names its picture for the HTML report, made with the student's
code beside the committed Mitsuba reference (shown whether or not the tests pass):

    render = { reference = "cornell-box", integrator = "path_recursive", spp = 16 }

The closing chapter may also list `[[seed_item]]` tables: a skill of the lesson's final
checklist (`text`, `level`) with the autograded items that demonstrate it (`items = [...]`).

Every problem is a `ChecklistError` whose message starts with the file and names the key.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from .regions import ITEM_ID
from .repo import tomllib

__all__ = ["Item", "SeedItem", "Chapter", "ChecklistError", "LEVELS", "VISIBILITIES",
           "load_checklist",
           "load_checklists", "all_items"]

LEVELS = ("beginner", "intermediate", "advanced")
_FOLDER = re.compile(r"(?P<number>\d{2})-[A-Za-z0-9_-]+")
_CHAPTER_KEYS = {"chapter", "title", "item", "seed_item", "render"}
_RENDER_KEYS = {"reference", "integrator", "spp"}
_ITEM_KEYS = {"id", "level", "text", "hint", "hints", "weight", "visibility"}
#: Gradescope's visibility values, for an item's `visibility`
VISIBILITIES = ("visible", "after_published", "after_due_date", "hidden")
_SEED_KEYS = {"text", "level", "items"}


class ChecklistError(ValueError):
    """A checklist file that cannot be loaded or breaks a rule; names the file and key."""


@dataclass(frozen=True)
class Item:
    id: str
    chapter: int
    level: str
    text: str
    hints: tuple[str, ...]          # graded: hints[0] a nudge, hints[-1] the near-answer
    weight: float = 1.0
    visibility: str = "visible"

    @property
    def hint(self) -> str:
        """The first (gentlest) hint."""
        return self.hints[0]

    def hints_up_to(self, level: int) -> tuple[str, ...]:
        """Hints 1..level (at least the first, at most all of them)."""
        return self.hints[:max(1, min(level, len(self.hints)))]


@dataclass(frozen=True)
class SeedItem:
    """A skill of the lesson's closing checklist, shown by passing all of `items`."""
    text: str
    level: str
    items: tuple[str, ...]


@dataclass
class Chapter:
    number: int
    title: str
    path: Path                      # the checklist.toml file
    items: list[Item] = field(default_factory=list)
    seed_items: list[SeedItem] = field(default_factory=list)
    #: the chapter's render for the HTML report: {"reference", "integrator", "spp"} or None
    render: dict | None = None

    @property
    def folder(self) -> Path:
        return self.path.parent


def _text(data: dict, key: str, where: str, required: bool = True) -> str:
    if key not in data:
        if required:
            raise ChecklistError(f"{where}: missing key '{key}'")
        return ""
    value = data[key]
    if not isinstance(value, str) or (required and not value.strip()):
        raise ChecklistError(f"{where}: '{key}' must be a non-empty string, found {value!r}")
    return value.strip()


def _level(data: dict, where: str) -> str:
    level = _text(data, "level", where)
    if level not in LEVELS:
        raise ChecklistError(f"{where}: 'level' must be one of {' | '.join(LEVELS)}, "
                             f"found {level!r}")
    return level


def _hints(data: dict, where: str) -> tuple[str, ...]:
    """`hints = [...]` (graded, gentlest first) or a single `hint = "..."`; exactly one of them."""
    if "hint" in data and "hints" in data:
        raise ChecklistError(f"{where}: give either 'hints' or 'hint', not both")
    if "hint" not in data and "hints" not in data:
        raise ChecklistError(f"{where}: missing key 'hints' (a list, the gentlest first; or "
                             f"'hint', one string)")
    if "hint" in data:
        return (_text(data, "hint", where),)
    hints = data["hints"]
    if (not isinstance(hints, list) or not hints
            or not all(isinstance(h, str) and h.strip() for h in hints)):
        raise ChecklistError(f"{where}: 'hints' must be a non-empty list of non-empty strings, "
                             f"found {hints!r}")
    return tuple(h.strip() for h in hints)


def _unknown_keys(data: dict, allowed: set[str], where: str) -> None:
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ChecklistError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))} "
                             f"(allowed: {', '.join(sorted(allowed))})")


def load_checklist(path: str | os.PathLike) -> Chapter:
    """Read and check one checklist file (the rules of the module docstring)."""
    path = Path(path)
    where = str(path)
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise ChecklistError(f"{where}: not valid TOML: {exc}") from exc
    except OSError as exc:
        raise ChecklistError(f"{where}: cannot read: {exc}") from exc
    _unknown_keys(data, _CHAPTER_KEYS, where)

    number = data.get("chapter")
    if not isinstance(number, int) or isinstance(number, bool) or number < 0:
        raise ChecklistError(f"{where}: 'chapter' must be a chapter number (an integer), "
                             f"found {number!r}")
    folder = _FOLDER.fullmatch(path.parent.name)
    if folder is not None and int(folder.group("number")) != number:
        raise ChecklistError(f"{where}: 'chapter' is {number} but the folder "
                             f"{path.parent.name} says chapter {int(folder.group('number'))}")
    chapter = Chapter(number, _text(data, "title", where), path)
    if "render" in data:
        render = data["render"]
        if not isinstance(render, dict):
            raise ChecklistError(f"{where}: 'render' must be a table {{reference = ..., "
                                 f"integrator = ..., spp = ...}}")
        _unknown_keys(render, _RENDER_KEYS, f"{where}: render")
        spp = render.get("spp", 16)
        if isinstance(spp, bool) or not isinstance(spp, int) or spp < 1:
            raise ChecklistError(f"{where}: render: 'spp' must be a positive integer, "
                                 f"found {spp!r}")
        chapter.render = {"reference": _text(render, "reference", f"{where}: render"),
                          "integrator": _text(render, "integrator", f"{where}: render",
                                              required=False) or None,
                          "spp": spp}

    tables = data.get("item", [])
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise ChecklistError(f"{where}: 'item' must be a list of [[item]] tables")
    seen: set[str] = set()
    for index, table in enumerate(tables):
        at = f"{where}: item[{index}]"
        _unknown_keys(table, _ITEM_KEYS, at)
        item_id = _text(table, "id", at)
        at = f"{where}: item[{index}] (id {item_id!r})"
        match = ITEM_ID.fullmatch(item_id)
        if match is None:
            raise ChecklistError(f"{at}: 'id' must look like ch{number:02d}.some-name "
                                 f"(lower-case words joined by hyphens)")
        if int(match.group("chapter")) != number:
            raise ChecklistError(f"{at}: 'id' must start with ch{number:02d}. "
                                 f"(this is chapter {number})")
        if item_id in seen:
            raise ChecklistError(f"{at}: duplicate 'id'")
        seen.add(item_id)
        weight = table.get("weight", 1)
        if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not weight > 0:
            raise ChecklistError(f"{at}: 'weight' must be a positive number, found {weight!r}")
        visibility = table.get("visibility", "visible")
        if visibility not in VISIBILITIES:
            raise ChecklistError(f"{at}: 'visibility' must be one of {' | '.join(VISIBILITIES)}, "
                                 f"found {visibility!r}")
        chapter.items.append(Item(item_id, number, _level(table, at), _text(table, "text", at),
                                  _hints(table, at), float(weight), visibility))

    seeds = data.get("seed_item", [])
    if not isinstance(seeds, list) or not all(isinstance(t, dict) for t in seeds):
        raise ChecklistError(f"{where}: 'seed_item' must be a list of [[seed_item]] tables")
    for index, table in enumerate(seeds):
        at = f"{where}: seed_item[{index}]"
        _unknown_keys(table, _SEED_KEYS, at)
        items = table.get("items")
        if (not isinstance(items, list) or not items
                or not all(isinstance(i, str) and ITEM_ID.fullmatch(i) for i in items)):
            raise ChecklistError(f"{at}: 'items' must be a non-empty list of item ids "
                                 f"like \"ch05.cosine-sampling\", found {items!r}")
        chapter.seed_items.append(SeedItem(_text(table, "text", at), _level(table, at),
                                           tuple(items)))
    if not chapter.items and not chapter.seed_items:
        raise ChecklistError(f"{where}: no [[item]] tables: a checklist needs at least one item")
    return chapter


def load_checklists(root: str | os.PathLike) -> list[Chapter]:
    """All `root/chapters/*/checklist.toml`, sorted by chapter number.

    Beyond each file's own rules, chapter numbers are unique across files (and with them the
    item ids, which start with their chapter). A missing `chapters/` folder gives an empty list.
    """
    folder = Path(root) / "chapters"
    if not folder.is_dir():
        return []
    chapters = [load_checklist(p) for p in sorted(folder.glob("*/checklist.toml"))]
    by_number: dict[int, Chapter] = {}
    for chapter in chapters:
        if chapter.number in by_number:
            raise ChecklistError(f"{chapter.path}: 'chapter' {chapter.number} is also used by "
                                 f"{by_number[chapter.number].path}")
        by_number[chapter.number] = chapter
    return sorted(chapters, key=lambda c: c.number)


def all_items(chapters: list[Chapter]) -> dict[str, Item]:
    """Item id -> Item over all chapters."""
    return {item.id: item for chapter in chapters for item in chapter.items}

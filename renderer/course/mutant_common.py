"""What the course's mutants (`mutants.py`) and the library's (`library_mutants.py`) share.

Both kinds are TOML tables with an id, a description, a file and a find/replace pair, and an
`expect`; both are run the same way in a scratch copy of the project: write the mutated file,
run its tests, put the original back, and read a verdict from pytest's exit code and the tests
that failed. The kinds differ in how they find their tests (an exercise item, or a list of
pytest paths) and in how they locate `find` (inside an exercise region, or anywhere in the file).
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Callable, TypeVar

from .repo import tomllib

#: a mutant id: letters, digits, '.', '-', '_' (not starting with punctuation)
ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")
EXPECTS = ("caught", "survives")

T = TypeVar("T")


def read_tables(path: Path, error: type[Exception], one_table_allowed: bool
                ) -> list[tuple[str, dict]]:
    """[(where, table)] of a mutant file: its `[[mutant]]` tables, or (when
    `one_table_allowed`) the file itself as a single mutant. `where` names the file, the
    table's index and its id for error messages."""
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML: {exc}") from exc
    if one_table_allowed and "mutant" not in data:
        return [(str(path), data)]
    tables = data.get("mutant")
    if set(data) != {"mutant"} or not isinstance(tables, list):
        raise error(f"{path}: a mutant file of [[mutant]] tables holds nothing else")
    return [(f"{path}: mutant[{i}] ({t.get('id', '?')})", t) for i, t in enumerate(tables)]


def check_common_keys(where: str, table: dict, keys: set[str], required: tuple[str, ...],
                      error: type[Exception]) -> str:
    """Check what every mutant table must satisfy — only known keys, the required ones
    non-empty strings, a well-formed id, a `replace` string that differs from `find`, `expect`
    "caught" or "survives" — and return its `expect` (default "caught")."""
    unknown = sorted(set(table) - keys)
    if unknown:
        raise error(f"{where}: unknown key(s) {', '.join(map(repr, unknown))} "
                    f"(allowed: {', '.join(sorted(keys))})")
    for key in required:
        if not isinstance(table.get(key), str) or not table[key]:
            raise error(f"{where}: '{key}' must be a non-empty string")
    if not isinstance(table.get("replace"), str):
        raise error(f"{where}: 'replace' must be a string (empty deletes 'find')")
    if not ID.fullmatch(table["id"]):
        raise error(f"{where}: 'id' must be letters, digits, '.', '-', '_'")
    if table["find"] == table["replace"]:
        raise error(f"{where}: 'replace' is the same as 'find'")
    expect = table.get("expect", "caught")
    if expect not in EXPECTS:
        raise error(f"{where}: 'expect' must be \"caught\" or \"survives\", found {expect!r}")
    return expect


def as_expected(expect: str, outcome: str) -> bool:
    """Did a mutant documented with `expect` end as it should?"""
    return outcome == ("caught" if expect == "caught" else "survived")


def with_file_replaced(copy: Path, file: str, text: str, run: Callable[[], T]) -> T:
    """`run()` while `copy/file` holds `text`; the original bytes are put back afterwards."""
    path = copy / file
    original = path.read_bytes()
    try:
        path.write_text(text, encoding="utf-8", newline="")
        return run()
    finally:
        path.write_bytes(original)


def verdict(code: int | None, failed: list[str], tail: str) -> tuple[str, list[str], str]:
    """(outcome, failed tests, detail) of a mutant's test run: caught when a test failed, when
    the run timed out (`code` None: a mutant that loops forever is caught) or when pytest could
    not even collect the tests (the mutant broke the module); survived otherwise."""
    if code is None:
        return "caught", [], tail
    if failed:
        return "caught", failed, ""
    if code not in (0, 5):
        return "caught", [], f"pytest exit code {code}: {tail}"
    return "survived", [], ""

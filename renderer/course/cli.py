"""Command-line interface of the course machinery.

`add_subparsers(subparsers)` adds two commands to the `renderer` command line:

    renderer course export --chapter N [--through M] [--root REPO] DEST
    renderer course list [--root REPO]
    renderer course mutants [--chapter N] [--mutant ID] [--slow] [--timeout S] [--root REPO]
    renderer course restore [--from SOURCE] [--chapter N] DEST
    renderer grade [--chapter N] [--item ID] [--json results.json] [--html report.html]
                   [--slow] [--root REPO]

Each subparser sets `func`, a callable taking the parsed Namespace and returning an exit code.
`python -m renderer.course ...` runs the same commands on their own.
"""
from __future__ import annotations

import argparse
import functools
import sys
from collections import defaultdict
from pathlib import Path

from .checklist import ChecklistError, load_checklists
from .export import ExportError, export, restore
from .regions import RegionError, find_regions
from .repo import find_root

__all__ = ["add_subparsers", "main"]

_ERRORS = (RegionError, ChecklistError, ExportError, FileNotFoundError, FileExistsError,
           ValueError)


def _handled(command):
    """Turn the machinery's expected errors into a message and exit code 1."""
    @functools.wraps(command)
    def run(args) -> int:
        try:
            return command(args)
        except _ERRORS as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
    return run


def _root(args) -> Path:
    return find_root(args.root) if args.root else find_root()


@_handled
def cmd_export(args) -> int:
    result = export(_root(args), args.dest, args.chapter, args.through)
    last = args.chapter if args.through is None else args.through
    chapters = f"chapter {args.chapter}" + (f" to {last}" if last != args.chapter else "")
    print(f"exported {len(result.files)} files to {result.dest} with the exercises of {chapters} "
          f"stubbed:")
    for region in result.stubbed:
        print(f"  {region.file}:{region.begin}  {region.function}  {region.item}")
    if not result.stubbed:
        print("  (no exercise regions in those chapters)")
    return 0


@_handled
def cmd_list(args) -> int:
    root = _root(args)
    chapters = load_checklists(root)
    regions = defaultdict(list)
    for region in find_regions(root):
        regions[region.chapter].append(region)
    titled = {c.number: c for c in chapters}
    for number in sorted(set(titled) | set(regions)):
        chapter = titled.get(number)
        if chapter is None:
            print(f"Chapter {number} (no checklist.toml)")
        else:
            print(f"Chapter {number} — {chapter.title} ({chapter.path.relative_to(root)})")
        if regions[number]:
            print("  exercises:")
            for r in regions[number]:
                print(f"    {r.file.as_posix()}:{r.function}  (line {r.begin})  {r.item}")
        if chapter is not None and chapter.items:
            print("  checklist:")
            for item in chapter.items:
                print(f"    [{item.level}] {item.id}: {item.text} (weight {item.weight:g})")
        if chapter is not None and chapter.seed_items:
            print("  the lesson's skills, and the items that show them:")
            for seed in chapter.seed_items:
                print(f"    [{seed.level}] {seed.text}: {', '.join(seed.items)}")
    return 0


@_handled
def cmd_restore(args) -> int:
    source = Path(args.source) if args.source else _root(args)
    changed = restore(args.dest, source, chapters=args.chapter or None)
    print(f"restored {len(changed)} region(s) in {args.dest} from {source}")
    for region in changed:
        print(f"  {region.file}:{region.begin}  {region.function}  {region.item}")
    return 0


@_handled
def cmd_mutants(args) -> int:
    from .mutants import MutantError, format_table, run_mutants

    def progress(result):
        print(f"  {result.mutant.id}: {result.outcome}", file=sys.stderr, flush=True)

    try:
        results = run_mutants(args.chapter, _root(args), slow=args.slow,
                              ids=args.mutant or None, timeout=args.timeout, progress=progress)
    except MutantError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if not results:
        print("no mutants" + (f" for chapter {args.chapter}" if args.chapter is not None else ""))
        return 0
    for line in format_table(results):
        print(line)
    unexpected = [r for r in results if not r.as_expected]
    if unexpected:
        print(f"{len(unexpected)} of {len(results)} mutants did not end as expected: "
              + ", ".join(r.mutant.id for r in unexpected))
        return 1
    return 0


@_handled
def cmd_grade(args) -> int:
    from .grade import grade

    result = grade(args.chapter, args.json, args.html, root=_root(args), slow=args.slow,
                   items=args.item or ())
    for problem in result.problems:
        print(f"problem: {problem}", file=sys.stderr)
    if result.chapters:
        print(f"score {result.score:g}/{result.max_score:g}")
    for label, path in (("Gradescope results", args.json), ("HTML report", args.html)):
        if path:
            print(f"{label}: {path}")
    return result.returncode


def _root_option(parser) -> None:
    parser.add_argument("--root", default=None, metavar="REPO",
                        help="the course repository (default: found from the working directory)")


def add_subparsers(subparsers) -> None:
    """Add `course` (export, list, mutants, restore) and `grade` to an argparse subparsers."""
    course = subparsers.add_parser("course", help="the course: student export, exercises, "
                                                  "mutants",
                                   description="Course tools: export a student copy, list the "
                                               "exercises, run the mutants.")
    commands = course.add_subparsers(dest="course_command", metavar="COMMAND")
    course.set_defaults(func=lambda args: (course.print_help(), 2)[1])

    p = commands.add_parser("export", help="write a student copy with a chapter's exercises "
                                           "replaced by stubs")
    p.add_argument("--chapter", type=int, required=True, metavar="N",
                   help="the chapter whose exercises become stubs")
    p.add_argument("--through", type=int, default=None, metavar="M",
                   help="stub chapters N..M (use the last chapter to hide every later solution)")
    _root_option(p)
    p.add_argument("dest", metavar="DEST", help="a new (or empty) folder for the copy")
    p.set_defaults(func=cmd_export)

    p = commands.add_parser("list", help="every chapter: its exercises and checklist items")
    _root_option(p)
    p.set_defaults(func=cmd_list)

    p = commands.add_parser("mutants", help="check that each item's tests catch its mutants")
    p.add_argument("--chapter", type=int, default=None, metavar="N",
                   help="only the mutants of chapter N")
    p.add_argument("--mutant", action="append", default=[], metavar="ID",
                   help="only this mutant (repeatable)")
    p.add_argument("--slow", action="store_true", help="include the tests marked slow")
    p.add_argument("--timeout", type=float, default=600.0, metavar="S",
                   help="seconds allowed per pytest run (default 600)")
    _root_option(p)
    p.set_defaults(func=cmd_mutants)

    p = commands.add_parser("restore", help="copy solution regions back into a student copy")
    p.add_argument("--from", dest="source", default=None, metavar="SOURCE",
                   help="where the solutions come from (default: this repository)")
    p.add_argument("--chapter", type=int, action="append", default=[], metavar="N",
                   help="only the regions of chapter N (repeatable)")
    p.add_argument("dest", metavar="DEST", help="the student copy to fill in")
    p.set_defaults(func=cmd_restore, root=None)

    g = subparsers.add_parser("grade", help="run a chapter's tests and print its checklist",
                              description="Run the tests (not the slow ones unless --slow) "
                                          "and print the checklist with ✓ / ✗ / TODO and the "
                                          "score.")
    g.add_argument("--chapter", type=int, action="append", default=None, metavar="N",
                   help="the chapter to grade (repeatable; default: the exported chapters of "
                        "a student copy, or all)")
    g.add_argument("--item", action="append", default=[], metavar="ID",
                   help="only this checklist item (repeatable)")
    g.add_argument("--json", default=None, metavar="PATH", help="write Gradescope results.json")
    g.add_argument("--html", default=None, metavar="PATH", help="write an HTML report")
    g.add_argument("--slow", action="store_true", help="include the tests marked slow")
    _root_option(g)
    g.set_defaults(func=cmd_grade)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m renderer.course",
                                     description="The course machinery of the renderer.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    add_subparsers(subparsers)
    args = parser.parse_args(argv)
    if not hasattr(args, "func"):
        parser.print_help()
        return 2
    return args.func(args)

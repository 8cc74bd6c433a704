"""Command-line interface of the course machinery.

`add_subparsers(subparsers)` adds two commands to the `renderer` command line:

    renderer course export --chapter N [--through M] [--force] [--root REPO] DEST
    renderer course gradescope --chapter N [--format gradescope|prairielearn] [--leaderboard]
                               [--visibility ITEM=WHEN ...] [--force] [--root REPO] DEST
    renderer course list [--root REPO]
    renderer course mutants [--chapter N] [--mutant ID] [--slow] [--timeout S] [--root REPO]
    renderer course mutants --library [--mutant ID | --changed-since REV] [--jobs J] [--slow]
                                      [--timeout S] [--root REPO]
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
from collections import Counter, defaultdict
from pathlib import Path

from .checklist import ChecklistError, load_checklists
from .export import ExportError, export, read_manifest, restore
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
    result = export(_root(args), args.dest, args.chapter, args.through, force=args.force)
    last = args.chapter if args.through is None else args.through
    chapters = f"chapter {args.chapter}" + (f" to {last}" if last != args.chapter else "")
    print(f"exported {len(result.files)} files to {result.dest} with the exercises of {chapters} "
          f"stubbed:")
    for region in result.stubbed:
        print(f"  {region.file}:{region.begin}  {region.function}  {region.item}")
    if not result.stubbed:
        print("  (no exercise regions in those chapters)")
    print(f"the student's instructions: {result.dest / 'README.md'}")
    return 0


@_handled
def cmd_gradescope(args) -> int:
    from .autograder import bundle

    visibility = {}
    for pair in args.visibility:
        item, sep, when = pair.partition("=")
        if not sep:
            raise ExportError(f"--visibility expects ITEM=WHEN, got '{pair}'")
        visibility[item.strip()] = when.strip()
    leaderboard = None
    if args.leaderboard:
        leaderboard = {"reference": args.leaderboard_reference,
                       "integrator": args.leaderboard_integrator, "spp": args.leaderboard_spp}
    files = bundle(_root(args), args.dest, args.chapter, args.through, fmt=args.format,
                   leaderboard=leaderboard, visibility=visibility, force=args.force)
    print(f"wrote the {args.format} autograder for chapter {args.chapter} to {args.dest}:")
    for path in files:
        print(f"  {path}")
    if args.format == "gradescope":
        print("upload autograder.zip to Gradescope; to try it locally, lay out a folder like "
              "/autograder (source/ = the bundle, submission/, results/) and run "
              "source/run_autograder with AUTOGRADER_ROOT set to it")
    else:
        print("copy tests/ into the question's folder, build the image from Dockerfile and add "
              "info.json.example's externalGradingOptions to the question's info.json")
    return 0


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'s' * (n != 1)}"


def _mutant_counts(root: Path) -> tuple[Counter | None, str]:
    """Mutants per item (None in a student copy, which has none), and a problem if any."""
    from .mutants import MutantError, load_mutants

    if read_manifest(root) is not None:
        return None, ""
    try:
        return Counter(m.item for m in load_mutants(root, check=False)), ""
    except MutantError as exc:
        return None, str(exc)


@_handled
def cmd_list(args) -> int:
    root = _root(args)
    chapters = load_checklists(root)
    regions = defaultdict(list)
    for region in find_regions(root):
        regions[region.chapter].append(region)
    per_item = Counter(r.item for rs in regions.values() for r in rs)
    mutants, mutant_problem = _mutant_counts(root)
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
                notes = [_plural(per_item[item.id], "exercise region") if per_item[item.id]
                         else "no exercise region"]
                if mutants is not None:
                    notes.append(_plural(mutants[item.id], "mutant") if mutants[item.id]
                                 else "no mutants")
                print(f"    [{item.level}] {item.id}: {item.text} (weight {item.weight:g}) "
                      f"— {', '.join(notes)}")
        if chapter is not None and chapter.seed_items:
            print("  the lesson's skills, and the items that show them:")
            for seed in chapter.seed_items:
                print(f"    [{seed.level}] {seed.text}: {', '.join(seed.items)}")
    items = [i for c in chapters for i in c.items]
    total = (f"{_plural(len(titled), 'chapter')}, {_plural(len(items), 'checklist item')}, "
             f"{_plural(sum(per_item.values()), 'exercise region')}")
    if mutants is not None:
        total += f", {_plural(sum(mutants.values()), 'mutant')}"
    print(f"Total: {total}")
    if mutant_problem:
        print(f"mutants not counted: {mutant_problem}")
    return 0


_INSTALLED = Path(__file__).resolve().parents[2]  # the checkout this package is imported from


def _solution_source(dest: Path) -> Path:
    """The default `--from` of restore: a solution repository that is not `dest`.

    The repository around the working directory, unless that is `dest` itself or another
    student copy (restoring from it would copy stubs, or nothing): then the checkout this
    package was imported from, if it is a solution repository.
    """
    dest = dest.resolve()
    candidates = []
    try:
        candidates.append(find_root())
    except FileNotFoundError:
        pass
    here = _INSTALLED
    if (here / "chapters").is_dir() and (here / "pyproject.toml").is_file():
        candidates.append(here)
    for candidate in candidates:
        if candidate.resolve() != dest and read_manifest(candidate) is None:
            return candidate
    raise ExportError(f"no solution repository to restore {dest} from (the working directory "
                      f"and this installation are student copies): name it with --from")


@_handled
def cmd_restore(args) -> int:
    dest = Path(args.dest)
    source = Path(args.source) if args.source else _solution_source(dest)
    if source.resolve() == dest.resolve():
        raise ExportError(f"--from {source} is the student copy itself: name the solution "
                          f"repository (or an earlier export with the finished exercises)")
    changed = restore(args.dest, source, chapters=args.chapter or None)
    print(f"restored {len(changed)} region(s) in {args.dest} from {source}")
    for region in changed:
        print(f"  {region.file}:{region.begin}  {region.function}  {region.item}")
    return 0


def cmd_library_mutants(args) -> int:
    """The library mutants (tests/mutants/*.toml): table, totals, run time."""
    import time

    from .library_mutants import (LibraryMutantError, format_library_summary,
                                  format_library_table, run_library_mutants)

    def progress(result):
        print(f"  {result.mutant.id}: {result.outcome} ({result.seconds:.0f} s)", file=sys.stderr,
              flush=True)

    start = time.perf_counter()
    try:
        ids = args.mutant or None
        if args.changed_since is not None:
            from .mutants_changed import mutants_changed_since

            if ids:
                print("error: --mutant and --changed-since exclude each other", file=sys.stderr)
                return 2
            ids = mutants_changed_since(_root(args), args.changed_since)
            print(f"{len(ids)} library mutants whose code, tests or table changed since "
                  f"{args.changed_since}", file=sys.stderr)
            if not ids:
                print("no library mutant is touched by the change")
                return 0
        results = run_library_mutants(_root(args), ids=ids, slow=args.slow,
                                      timeout=args.timeout, jobs=args.jobs, progress=progress)
    except LibraryMutantError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if not results:
        print("no library mutants")
        return 0
    for line in format_library_table(results) + format_library_summary(
            results, time.perf_counter() - start):
        print(line)
    unexpected = [r for r in results if not r.as_expected]
    if unexpected:
        print(f"{len(unexpected)} of {len(results)} library mutants did not end as expected: "
              + ", ".join(f"{r.mutant.id} ({r.outcome})" for r in unexpected))
        return 1
    return 0


@_handled
def cmd_mutants(args) -> int:
    from .mutants import MutantError, format_summary, format_table, run_mutants

    if args.library:
        if args.chapter is not None:
            print("error: --library and --chapter exclude each other (library mutants belong "
                  "to no chapter)", file=sys.stderr)
            return 2
        return cmd_library_mutants(args)
    if args.changed_since is not None:
        print("error: --changed-since selects library mutants: add --library", file=sys.stderr)
        return 2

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
    for line in format_table(results) + format_summary(results):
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
                   items=args.item or (), hint=args.hint)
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
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty folder, or one inside the source tree")
    _root_option(p)
    p.add_argument("dest", metavar="DEST", help="a new (or empty) folder outside the source tree")
    p.set_defaults(func=cmd_export)

    p = commands.add_parser("gradescope", help="an autograder bundle for Gradescope (or "
                                               "PrairieLearn) grading one chapter")
    p.add_argument("--chapter", type=int, required=True, metavar="N",
                   help="the chapter whose exercises are graded")
    p.add_argument("--through", type=int, default=None, metavar="M",
                   help="grade chapters N..M (their exercises are stubbed in the bundle)")
    p.add_argument("--format", choices=("gradescope", "prairielearn"), default="gradescope",
                   help="the platform (default gradescope)")
    p.add_argument("--leaderboard", action="store_true",
                   help="report the efficiency 1/(MSE·time) of the student's renderer")
    p.add_argument("--leaderboard-reference", default="cornell-box", metavar="NAME",
                   help="the committed reference the leaderboard renders (default cornell-box)")
    p.add_argument("--leaderboard-integrator", default=None, metavar="NAME",
                   help="the integrator it renders with (default: the scene's)")
    p.add_argument("--leaderboard-spp", type=int, default=16, metavar="N",
                   help="samples per pixel of the leaderboard render (default 16)")
    p.add_argument("--visibility", action="append", default=[], metavar="ITEM=WHEN",
                   help="when students see an item's result: visible, after_published, "
                        "after_due_date, hidden (repeatable; default: the checklist's)")
    p.add_argument("--force", action="store_true", help="write into a non-empty folder")
    _root_option(p)
    p.add_argument("dest", metavar="DEST", help="a new (or empty) folder for the bundle")
    p.set_defaults(func=cmd_gradescope)

    p = commands.add_parser("list", help="every chapter: its exercises and checklist items")
    _root_option(p)
    p.set_defaults(func=cmd_list)

    p = commands.add_parser("mutants", help="check that each item's tests catch its mutants")
    p.add_argument("--chapter", type=int, default=None, metavar="N",
                   help="only the mutants of chapter N")
    p.add_argument("--library", action="store_true",
                   help="the library's mutants (tests/mutants/*.toml) instead of the course's")
    p.add_argument("--mutant", action="append", default=[], metavar="ID",
                   help="only this mutant (repeatable)")
    p.add_argument("--changed-since", default=None, metavar="REV",
                   help="with --library: only the mutants whose file, tests or table changed "
                        "since the commit REV (working-tree edits included)")
    p.add_argument("--slow", action="store_true", help="include the tests marked slow")
    p.add_argument("--timeout", type=float, default=600.0, metavar="S",
                   help="seconds allowed per pytest run (default 600)")
    p.add_argument("--jobs", type=int, default=1, metavar="J",
                   help="with --library: run J mutants at once, each in its own copy (default 1)")
    _root_option(p)
    p.set_defaults(func=cmd_mutants)

    p = commands.add_parser("restore", help="copy solution regions back into a student copy")
    p.add_argument("--from", dest="source", default=None, metavar="SOURCE",
                   help="where the solutions come from (default: the solution repository "
                        "around the working directory, or the one this command is "
                        "installed from; never DEST itself)")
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
    g.add_argument("--hint", type=int, default=1, metavar="N",
                   help="show the graded hints of unfinished items up to level N (1: a nudge; "
                        "the last level nearly gives the answer)")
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

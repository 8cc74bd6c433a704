"""Finding the exercise regions in the library's source.

An exercise is a block of lines inside a library function, between two comment lines:

    def eval(self, wo, wi):
        # BEGIN EXERCISE ch04.lambertian-brdf
        ...the solution...
        # END EXERCISE

The item id (`ch04.lambertian-brdf`) names a checklist item of `chapters/04-*/checklist.toml`;
the two digits after `ch` are the chapter. Both markers are real comments (found with the
tokenizer, so the same text inside a string or docstring is not a marker), alone on their
line, at the same indentation, inside one function. Regions do not nest. Any violation is a
`RegionError` naming the file and line.
"""
from __future__ import annotations

import ast
import io
import os
import re
import tokenize
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Region", "RegionError", "parse_regions", "find_regions", "split_lines",
           "read_source", "ITEM_ID"]

# an item id: chNN. followed by lower-case words joined by hyphens
ITEM_ID = re.compile(r"ch(?P<chapter>\d{2})\.[a-z0-9]+(?:-[a-z0-9]+)*")
_BEGIN = re.compile(r"#\s*BEGIN\s+EXERCISE\b\s*(?P<rest>.*)$")
_END = re.compile(r"#\s*END\s+EXERCISE\b\s*(?P<rest>.*)$")


class RegionError(ValueError):
    """A malformed exercise region; the message starts with `file:line:`."""


@dataclass(frozen=True)
class Region:
    """One exercise region.

    `begin` and `end` are the 1-based line numbers of the BEGIN and END marker lines; the
    solution is the lines strictly between them. `indent` is the markers' indentation, where a
    stub goes. `function` is the qualified name of the enclosing function (`Diffuse.eval`).
    """

    file: Path          # as given to parse_regions (relative to the repository by find_regions)
    begin: int
    end: int
    indent: str
    item: str
    chapter: int
    function: str

    @property
    def body(self) -> tuple[int, int]:
        """First and last line of the solution (last < first when the region is empty)."""
        return self.begin + 1, self.end - 1

    def where(self) -> str:
        return f"{self.file}:{self.begin}"


def read_source(path: str | os.PathLike) -> str:
    """A source file's text with its line endings as they are (no newline translation)."""
    with open(path, encoding="utf-8", newline="") as f:
        return f.read()


def split_lines(text: str) -> list[str]:
    """The lines of `text` numbered as the tokenizer numbers them (split at "\\n" only; a
    trailing "\\r" is dropped, a final newline does not start an extra line)."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [line[:-1] if line.endswith("\r") else line for line in lines]


def _comment_lines(text: str, filename: str) -> list[tuple[int, int, str]]:
    """(line, column, text) of every comment that stands alone on its line."""
    lines = split_lines(text)
    found = []
    try:
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type == tokenize.COMMENT:
                line, col = tok.start
                if lines[line - 1][:col].strip() == "":
                    found.append((line, col, tok.string))
    except (tokenize.TokenError, IndentationError, SyntaxError) as exc:
        raise RegionError(f"{filename}: cannot tokenize: {exc}") from exc
    return found


def _functions(tree: ast.AST) -> list[tuple[int, int, str]]:
    """(first line, last line, column, qualified name) of every function (methods are named
    `Class.method`, nested functions `outer.<locals>.inner`)."""
    found = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = prefix + child.name
                first = min([child.lineno] + [d.lineno for d in child.decorator_list])
                found.append((first, child.end_lineno, child.col_offset, name))
                visit(child, name + ".<locals>.")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
            else:
                visit(child, prefix)

    visit(tree, "")
    return found


def parse_regions(path: str | os.PathLike, text: str | None = None,
                  display: str | os.PathLike | None = None) -> list[Region]:
    """The exercise regions of one Python file, in order.

    `text` is the file's content (read from `path` when omitted); `display` is the name used in
    `Region.file` and in error messages (default: `path`).
    """
    path = Path(path)
    name = Path(display) if display is not None else path
    if text is None:
        text = read_source(path)
    if "EXERCISE" not in text:
        return []
    lines = split_lines(text)
    markers = []
    for line, col, comment in _comment_lines(text, str(name)):
        begin, end = _BEGIN.match(comment), _END.match(comment)
        if begin:
            markers.append(("begin", line, col, begin.group("rest").strip()))
        elif end:
            if end.group("rest").strip():
                raise RegionError(f"{name}:{line}: nothing may follow '# END EXERCISE', "
                                  f"found {end.group('rest').strip()!r}")
            markers.append(("end", line, col, ""))
    if not markers:
        return []
    try:
        functions = _functions(ast.parse(text, filename=str(name)))
    except SyntaxError as exc:
        raise RegionError(f"{name}:{exc.lineno}: not valid Python: {exc.msg}") from exc

    regions = []
    open_marker = None
    for kind, line, col, rest in markers:
        if kind == "begin":
            if open_marker is not None:
                raise RegionError(f"{name}:{line}: exercise regions cannot nest: the region "
                                  f"{open_marker[3]} opened at line {open_marker[1]} is still open")
            item = ITEM_ID.fullmatch(rest)
            if item is None:
                raise RegionError(f"{name}:{line}: '# BEGIN EXERCISE' needs an item id like "
                                  f"ch05.cosine-sampling (chNN. then lower-case words joined by "
                                  f"hyphens), found {rest!r}")
            open_marker = (kind, line, col, rest)
            continue
        if open_marker is None:
            raise RegionError(f"{name}:{line}: '# END EXERCISE' without a matching BEGIN")
        _, begin_line, begin_col, item_id = open_marker
        open_marker = None
        if col != begin_col:
            raise RegionError(f"{name}:{line}: '# END EXERCISE' is indented by {col} columns, its "
                              f"BEGIN at line {begin_line} by {begin_col}: they must line up")
        indent = lines[begin_line - 1][:begin_col]
        for number in range(begin_line + 1, line):
            body = lines[number - 1]
            if body.strip() and len(body) - len(body.lstrip()) < begin_col:
                raise RegionError(f"{name}:{number}: this line of region {item_id} (line "
                                  f"{begin_line}) is indented less than its markers")
        code = [n for n in range(begin_line + 1, line)
                if lines[n - 1].strip() and not lines[n - 1].strip().startswith("#")]
        if not code:
            raise RegionError(f"{name}:{begin_line}: region {item_id} is empty: the solution "
                              f"goes between the markers")
        # the function holding the region's first line of code, whose def is left of the markers
        enclosing = [f for f in functions if f[0] < code[0] <= f[1] and f[2] < begin_col]
        if not enclosing:
            raise RegionError(f"{name}:{begin_line}: region {item_id} is not inside a function "
                              f"(a stub must be able to raise from a function body)")
        function = max(enclosing, key=lambda f: f[0])[3]  # the innermost
        chapter = int(ITEM_ID.fullmatch(item_id).group("chapter"))
        regions.append(Region(name, begin_line, line, indent, item_id, chapter, function))
    if open_marker is not None:
        raise RegionError(f"{name}:{open_marker[1]}: region {open_marker[3]} has no "
                          f"'# END EXERCISE'")
    return regions


def find_regions(root: str | os.PathLike, package: str = "renderer") -> list[Region]:
    """Every exercise region in the `.py` files under `root/package`, sorted by file and line.

    `Region.file` is relative to `root` (for example `renderer/sampling.py`).
    """
    root = Path(root)
    base = root / package
    if not base.is_dir():
        raise FileNotFoundError(f"no package folder {base}")
    regions = []
    for folder, dirs, files in os.walk(base):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__" and not d.startswith("."))
        for filename in sorted(files):
            if filename.endswith(".py"):
                path = Path(folder) / filename
                regions.extend(parse_regions(path, display=path.relative_to(root)))
    return regions

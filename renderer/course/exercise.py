"""The exception a student's unfinished exercise raises, and the one line a student sees for it.

The student export (`renderer.course.export`) replaces the body of every exercise region of the
exported chapters with

    raise ExerciseNotImplemented("chNN.item", "hint", file="renderer/x.py", function="f")

The checklist plugin recognises this exception anywhere in a test failure's exception chain and
reports the test as TODO rather than as a failure: the student has not started that step yet,
nothing is broken. Everywhere else (the command line, a chapter's demo script) it becomes one
line naming the exercise, the file and function to edit, and the command that checks it
(`todo_line`), never a traceback.
"""
from __future__ import annotations

import os
import sys
import traceback

__all__ = ["ExerciseNotImplemented", "find_exercise_not_implemented", "todo_line",
           "grade_command"]


class ExerciseNotImplemented(NotImplementedError):
    """Raised by an exercise stub: names the checklist item to fill in, a hint for it, and the
    file and function that hold the stub (relative to the student copy)."""

    def __init__(self, item: str, hint: str = "", file: str = "", function: str = ""):
        self.item = str(item)
        self.hint = str(hint)
        self.file = str(file)
        self.function = str(function)
        message = f"exercise {self.item} is not implemented yet"
        if self.hint:
            message += f" (hint: {self.hint})"
        super().__init__(message)
        _install_excepthook()

    def __reduce__(self):
        # the default reduction would call cls(message); rebuild from the fields instead
        return (type(self), (self.item, self.hint, self.file, self.function))


def _is_exercise_exception(exc: BaseException) -> bool:
    # match by class name as well as identity: a test run can import the course package twice
    # (for example from a student copy and from an installed tree), giving two distinct classes
    return any(cls.__name__ == "ExerciseNotImplemented" for cls in type(exc).__mro__)


def find_exercise_not_implemented(exc: BaseException | None) -> BaseException | None:
    """The first ExerciseNotImplemented in `exc`, its causes, contexts and exception groups."""
    seen: set[int] = set()
    stack = [exc]
    while stack:
        current = stack.pop()
        if current is None or id(current) in seen:
            continue
        seen.add(id(current))
        if _is_exercise_exception(current):
            return current
        stack.append(current.__cause__)
        stack.append(current.__context__)
        group = getattr(current, "exceptions", None)  # an ExceptionGroup's members
        if isinstance(group, (list, tuple)):
            stack.extend(e for e in group if isinstance(e, BaseException))
    return None


def grade_command(item: str) -> str:
    """The command that checks an item's chapter, e.g. `renderer grade --chapter 6`."""
    chapter = item[2:4]
    return f"renderer grade --chapter {int(chapter)}" if chapter.isdigit() else "renderer grade"


def _where(exc: BaseException) -> tuple[str, str]:
    """(file, function) of a stub: from its fields, else from the frame that raised it."""
    file, function = getattr(exc, "file", ""), getattr(exc, "function", "")
    if file and function:
        return file, function
    frames = traceback.extract_tb(exc.__traceback__) if exc.__traceback__ else []
    if frames:
        return file or frames[-1].filename, function or frames[-1].name
    return file or "?", function or "?"


def todo_line(exc: BaseException) -> str:
    """One line for a student: which exercise is open, where to write it, how to check it."""
    item = getattr(exc, "item", "") or "?"
    file, function = _where(exc)
    return (f"TODO: exercise {item} is not written yet: fill in {function} in {file}, then "
            f"check it with `{grade_command(item)}`")


_hook_installed = False


def _install_excepthook() -> None:
    """Make an uncaught stub one line in any script (a chapter's demo, a student's own code):
    installed the first time a stub raises, so nothing changes in a copy without stubs."""
    global _hook_installed
    if _hook_installed:
        return
    _hook_installed = True
    previous = sys.excepthook

    def hook(kind, value, tb):
        stub = find_exercise_not_implemented(value)
        if stub is None:
            return previous(kind, value, tb)
        print(todo_line(stub), file=sys.stderr)
        # exit status 2, as the command line gives: the script stops here either way
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(2)

    sys.excepthook = hook

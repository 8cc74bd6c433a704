"""The exception a student's unfinished exercise raises.

The student export (`renderer.course.export`) replaces the body of every exercise region of the
exported chapters with `raise ExerciseNotImplemented("chNN.item", "hint")`. The checklist plugin
recognises this exception anywhere in a test failure's exception chain and reports the test as
TODO rather than as a failure: the student has not started that step yet, nothing is broken.
"""
from __future__ import annotations

__all__ = ["ExerciseNotImplemented", "find_exercise_not_implemented"]


class ExerciseNotImplemented(NotImplementedError):
    """Raised by an exercise stub: names the checklist item to fill in and a hint for it."""

    def __init__(self, item: str, hint: str = ""):
        self.item = str(item)
        self.hint = str(hint)
        message = f"exercise {self.item} is not implemented yet"
        if self.hint:
            message += f" (hint: {self.hint})"
        super().__init__(message)

    def __reduce__(self):
        # the default reduction would call cls(message); rebuild from the two fields instead
        return (type(self), (self.item, self.hint))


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

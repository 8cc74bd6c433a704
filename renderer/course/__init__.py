"""The course machinery: exercise regions, the student export, the checklist pytest plugin,
grading and mutants.

- `exercise`   ExerciseNotImplemented, raised by the stubs of a student copy
- `regions`    finding `# BEGIN EXERCISE chNN.item` ... `# END EXERCISE` regions in the library
- `checklist`  loading and validating `chapters/*/checklist.toml`
- `export`     the student copy of a chapter, and copying solutions back (`restore`)
- `report`     from test outcomes to the checklist: text, Gradescope JSON, HTML; `attach_images`
- `pytest_plugin`  the pytest plugin (entry point `renderer_checklist`)
- `grade`      run the tests of a chapter and return its checklist
- `mutants`    deliberately broken solutions, to show that each item's tests catch them
- `cli`        `renderer course ...` and `renderer grade`

Only the exception is imported here: the plugin loads this package in every pytest run.
"""
from .exercise import ExerciseNotImplemented

__all__ = ["ExerciseNotImplemented"]

"""The stress tests: `pytest -m stress` runs them all; the default run keeps the fast subset.

Tests marked `slow` are left out of a run whose -m expression does not mention `slow` (the rule
of tests/conftest.py, for every folder); `-m slow` or `-m "stress or slow"` brings them in.
"""
from __future__ import annotations


def pytest_terminal_summary(terminalreporter):
    """The fuzzing counts by loader and outcome, when fuzz tests ran."""
    from stress.fuzzing import OUTCOMES

    if not OUTCOMES:
        return
    families = sorted({f for f, _ in OUTCOMES})
    outcomes = ["SceneError", "integrator refused", "rendered", "loaded (too large to render here)",
                "traceback", "non-finite", "hang"]
    tr = terminalreporter
    tr.write_sep("-", "loader fuzzing")
    tr.write_line(f"{'loader':10s} {'cases':>6s} " + " ".join(f"{o:>12s}" for o in outcomes))
    for f in families:
        counts = [OUTCOMES.get((f, o), 0) for o in outcomes]
        tr.write_line(f"{f:10s} {sum(counts):6d} " + " ".join(f"{c:12d}" for c in counts))

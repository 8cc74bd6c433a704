"""The stress tests: `pytest -m stress` runs them all; the default run keeps the fast subset.

Tests here marked `slow` are left out of a run whose -m expression does not mention `slow`
(the default run, and `-m stress`); `-m slow` or `-m "stress or slow"` brings them in.
"""
from __future__ import annotations


def pytest_collection_modifyitems(config, items):
    if "slow" in (config.getoption("markexpr") or ""):
        return
    keep, drop = [], []
    for item in items:
        here = "tests/stress/" in item.nodeid.replace("\\", "/")
        (drop if here and item.get_closest_marker("slow") else keep).append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep

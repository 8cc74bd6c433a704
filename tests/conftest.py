"""The default run leaves out the tests marked `slow`, as the marker's description promises.

A run whose -m expression mentions `slow` (`pytest -m slow`, `-m "stress or slow"`) keeps them;
`-m "not slow"` (the grader, the mutant runners) leaves them out as before.
"""
from __future__ import annotations


def pytest_collection_modifyitems(config, items):
    if "slow" in (config.getoption("markexpr") or ""):
        return
    keep, drop = [], []
    for item in items:
        (drop if item.get_closest_marker("slow") else keep).append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep

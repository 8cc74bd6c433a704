"""Modules imported on first use.

`renderer --help` and a small render should not wait for libraries they never call: importing
scipy.stats alone takes seconds on a loaded machine. `lazy_module("scipy.stats")` returns a
stand-in that imports the module the first time one of its attributes is read and then behaves
as the module itself.
"""
from __future__ import annotations

import importlib
import types


class LazyModule(types.ModuleType):
    """A module object whose real module is imported on the first attribute access."""

    def __init__(self, name: str):
        super().__init__(name)
        self._module = None

    def __getattr__(self, attr):
        # only reached for attributes the stand-in does not have itself
        if self._module is None:
            self._module = importlib.import_module(self.__name__)
        return getattr(self._module, attr)


def lazy_module(name: str) -> LazyModule:
    """The module `name` (dotted), imported when first used."""
    return LazyModule(name)

"""The one error type for bad scene input."""
from __future__ import annotations


class SceneError(ValueError):
    """A scene that cannot be loaded.

    The message says where (file and line, or the key path in a dict), what was found and what
    is supported, in one line, so the command line can print it without a traceback.
    """

    def __init__(self, message: str, source: str | None = None, path: str | None = None,
                 line: int | None = None):
        self.source, self.path, self.line, self.detail = source, path, line, message
        where = []
        if source:
            where.append(f"{source}:{line}" if line else str(source))
        if path:
            where.append(path)
        super().__init__(f"{' '.join(where)}: {message}" if where else message)

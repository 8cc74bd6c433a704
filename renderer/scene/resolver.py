"""File names in a scene, resolved the way Mitsuba 3's file resolver does it.

An ordered list of folders: a relative name is looked up in each in turn and the first folder
where the file exists wins; absolute names are taken as given. Loading a file puts the main
scene file's folder first; each `<path value="...">` of the main file is put in front of the
list (one in an included file only while that file is parsed). Plugin file names (meshes) are
resolved with the list as it stands after parsing: against the main file's folder and its
search paths, not the folder of the file that named them. `<include>` and spectrum files try
the including file's folder first.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["FileResolver"]


class FileResolver:
    """Folders to look for relative file names in, first match wins."""

    def __init__(self, folders=()):
        self.folders: list[Path] = [Path(f) for f in folders]

    def __repr__(self):
        return f"FileResolver({[str(f) for f in self.folders]})"

    def prepend(self, folder) -> None:
        self.folders.insert(0, Path(folder))

    def remove(self, folder) -> None:
        self.folders.remove(Path(folder))

    def candidates(self, name, first=None) -> list[Path]:
        """Where `name` would be looked for, in order (`first`: a folder tried before the list)."""
        path = Path(name).expanduser()
        if path.is_absolute():
            return [path]
        folders = ([Path(first)] if first is not None else []) + self.folders
        found = list(dict.fromkeys(f / path for f in folders))
        return found or [Path.cwd() / path]

    def resolve(self, name, first=None) -> Path:
        """The first candidate that exists, or the first candidate (for the error message)."""
        found = self.candidates(name, first)
        return next((p for p in found if p.exists()), found[0])

"""Where the course repository is and which of its files make up the project.

Shared by the export (a student copy), the mutant runner (a scratch copy) and the CLI.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # Python 3.10: the same parser, packaged separately
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["tomllib", "find_root", "project_files", "copy_project", "is_excluded"]

# Folders that are never part of a copy, at any depth: version control, environments, caches.
EXCLUDED_DIRS = {
    ".git", ".hg", ".svn", ".venv", "venv", ".tox", ".nox", "__pycache__", ".pytest_cache",
    ".mypy_cache", ".ruff_cache", ".ipynb_checkpoints",
}
# ... and build output, at the top level only
EXCLUDED_TOP_DIRS = {"build", "dist", "out"}
EXCLUDED_FILE_SUFFIXES = (".pyc", ".pyo")
# ... and a student's own state: the failing-run counts that unlock graded hints
EXCLUDED_FILES = {".course-progress.json"}


def find_root(start: str | os.PathLike | None = None) -> Path:
    """The course repository containing `start` (default: the working directory).

    A course repository is a folder holding both `chapters/` and `pyproject.toml`. Searched
    upward from `start`; if nothing is found there, the checkout this package was imported from
    is used (an editable install). Raises FileNotFoundError when neither is a course repository.
    """
    here = Path(start if start is not None else os.getcwd()).resolve()
    candidates = [here, *here.parents, Path(__file__).resolve().parents[2]]
    for folder in candidates:
        if (folder / "chapters").is_dir() and (folder / "pyproject.toml").is_file():
            return folder
    raise FileNotFoundError(
        f"no course repository (a folder with chapters/ and pyproject.toml) at or above {here}")


def is_excluded(relpath: str | os.PathLike, is_dir: bool = False) -> bool:
    """True for paths a copy leaves out: caches, environments, build output, and the chapters'
    `mutants/` folders (their deliberately broken variants would give the solutions away)."""
    parts = Path(relpath).parts
    folders = parts if is_dir else parts[:-1]
    if any(p in EXCLUDED_DIRS or p.endswith(".egg-info") for p in folders):
        return True
    if folders and folders[0] in EXCLUDED_TOP_DIRS:
        return True
    if not is_dir and parts and (parts[-1].endswith(EXCLUDED_FILE_SUFFIXES)
                                 or parts[-1] in EXCLUDED_FILES):
        return True
    return len(folders) >= 3 and folders[0] == "chapters" and folders[2] == "mutants"


def _git_files(root: Path) -> list[str] | None:
    """Tracked plus untracked-but-not-ignored files, or None when `root` is not a git work tree."""
    try:
        top = subprocess.run(["git", "-C", str(root), "rev-parse", "--show-toplevel"],
                             capture_output=True, text=True, check=True).stdout.strip()
        if Path(top).resolve() != root.resolve():
            return None  # root is a folder inside someone else's repository: walk it instead
        out = subprocess.run(
            ["git", "-C", str(root), "ls-files", "-z", "--cached", "--others",
             "--exclude-standard"],
            capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return sorted({name for name in out.decode("utf-8", "surrogateescape").split("\0") if name})


def project_files(root: str | os.PathLike) -> list[Path]:
    """The files of the project under `root`, as paths relative to it, sorted.

    In a git work tree: the tracked files and the untracked ones git does not ignore (so work
    not yet committed is included). Elsewhere: every file. Either way `is_excluded` paths and
    files that no longer exist on disk are dropped.
    """
    root = Path(root)
    names = _git_files(root)
    if names is None:
        names = []
        for folder, dirs, files in os.walk(root):
            rel = Path(folder).relative_to(root)
            dirs[:] = sorted(d for d in dirs if not is_excluded(rel / d, is_dir=True))
            names.extend(str(rel / f) for f in files)
    result = []
    for name in names:
        rel = Path(name)
        if not is_excluded(rel) and (root / rel).is_file():
            result.append(rel)
    return sorted(result)


def copy_project(root: str | os.PathLike, dest: str | os.PathLike,
                 overwrite: bool = False) -> list[Path]:
    """Copy the project's files (see `project_files`) from `root` into `dest`; returns them.

    `dest` must not be `root` or contain it, and must not exist yet or be an empty folder
    unless `overwrite` (then the copied files replace those of the same name; others stay).
    """
    root, dest = Path(root).resolve(), Path(dest).resolve()
    if dest == root or dest in root.parents:
        raise ValueError(f"cannot copy {root} into {dest}: the destination contains the source")
    if dest.exists() and not dest.is_dir():
        raise FileExistsError(f"{dest} exists and is not a folder")
    if not overwrite and dest.exists() and any(dest.iterdir()):
        raise FileExistsError(f"{dest} exists and is not an empty folder (--force writes "
                              f"into it anyway)")
    files = [f for f in project_files(root) if not _inside(root / f, dest)]
    for rel in files:
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / rel, target)
    return files


def _inside(path: Path, folder: Path) -> bool:
    return folder == path or folder in path.parents

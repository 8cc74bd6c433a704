"""A Wavefront OBJ reader that keeps texture coordinates the way Mitsuba does.

Face-varying data: every distinct (v, vt, vn) corner of a face becomes a vertex of its own, so
a position shared by faces with different UVs (a seam) is split, as in Mitsuba; polygons are
triangulated as fans from their first corner; negative indices count from the end;
`flip_tex_coords` (Mitsuba's default true) turns v into 1 − v. Groups, objects and materials
are ignored (one mesh per file), as Mitsuba's obj shape does.
"""
from __future__ import annotations

import numpy as np

from .scene.errors import SceneError


def _index(token: str, count: int, what: str, path, line: int) -> int:
    i = int(token)
    i = i - 1 if i > 0 else count + i
    if not 0 <= i < count:
        raise SceneError(f"{path}:{line}: {what} index {token} is out of range (1..{count})")
    return i


def read_obj(path, flip_tex_coords: bool = True):
    """(vertices (V, 3) float64, faces (F, 3) int64, normals (V, 3) or None, uv (V, 2) or None).

    A regular file is read by `obj_bulk` (numpy, no Python step per line), any other line by
    line (`read_obj_lines`); both give the same arrays."""
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise SceneError(f"{path}: cannot read the OBJ file ({exc.strerror})") from None
    from .obj_bulk import read_regular_obj

    bulk = read_regular_obj(data, flip_tex_coords)
    if bulk is not None:
        return bulk
    return read_obj_lines(path, flip_tex_coords, data.decode("utf-8", errors="replace"))


def read_obj_lines(path, flip_tex_coords: bool = True, text: str | None = None):
    """`read_obj` line by line, for every file (and the errors, with their line numbers).
    text: the file's contents, when already read."""
    positions, texcoords, normals = [], [], []
    corners: dict[tuple, int] = {}
    order: list[tuple] = []
    faces = []
    if text is None:
        try:
            text = open(path, encoding="utf-8", errors="replace").read()
        except OSError as exc:
            raise SceneError(f"{path}: cannot read the OBJ file ({exc.strerror})") from None
    for line_no, line in enumerate(text.splitlines(), 1):
        parts = line.split()
        if not parts or parts[0].startswith("#"):
            continue
        key = parts[0]
        try:
            if key == "v":
                positions.append([float(x) for x in parts[1:4]])
            elif key == "vt":
                texcoords.append([float(x) for x in (parts[1:3] + ["0"])[:2]])
            elif key == "vn":
                normals.append([float(x) for x in parts[1:4]])
            elif key == "f":
                ids = []
                for corner in parts[1:]:
                    fields = (corner.split("/") + ["", ""])[:3]
                    c = (_index(fields[0], len(positions), "vertex", path, line_no),
                         _index(fields[1], len(texcoords), "texture", path, line_no) if fields[1] else -1,
                         _index(fields[2], len(normals), "normal", path, line_no) if fields[2] else -1)
                    if c not in corners:
                        corners[c] = len(order)
                        order.append(c)
                    ids.append(corners[c])
                if len(ids) < 3:
                    raise SceneError(f"{path}:{line_no}: a face needs at least 3 vertices")
                faces += [(ids[0], ids[k], ids[k + 1]) for k in range(1, len(ids) - 1)]
        except ValueError:
            raise SceneError(f"{path}:{line_no}: cannot read {line.strip()!r}") from None
    if not faces:
        raise SceneError(f"{path}: the OBJ file has no faces")
    c = np.array(order, np.int64)
    v = np.asarray(positions, np.float64)[c[:, 0]]
    uv = n = None
    if np.all(c[:, 1] >= 0):
        uv = np.asarray(texcoords, np.float64)[c[:, 1]]
        if flip_tex_coords:
            uv[:, 1] = 1 - uv[:, 1]
    if np.all(c[:, 2] >= 0):
        n = np.asarray(normals, np.float64)[c[:, 2]]
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    return v, np.asarray(faces, np.int64), n, uv

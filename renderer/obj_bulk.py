"""A Wavefront OBJ file read with numpy alone, when it is a regular one.

The bytes are cut into whitespace-separated tokens by array operations, with no Python step
per line: the first token of each line says what the line is (`v`, `vt`, `vn`, `f`, or
something `obj_reader` ignores), every number of the vertex lines is parsed in one call and
every face index in another, and each face's indices are checked against the vertices defined
before its line, as the line-by-line reader does. The result is `obj_reader.read_obj`'s, float
for float: the same face-varying vertices (one per distinct (v, vt, vn) corner, in order of
first use), fans, `flip_tex_coords` and normalised normals.

Anything this reader does not take returns None, and `read_obj` reads the file line by line
(which also words the errors): relative (negative) or zero indices, faces whose corners mix the
forms v, v/vt, v//vn and v/vt/vn, vertex lines of one kind with different numbers of values,
numbers other than plain decimals (inf, nan, 1_0), a line that starts with whitespace, any
non-ASCII byte or rare line separator outside a comment, polygons of fewer than 3 corners, a
file without faces, and anything that does not parse.
"""
from __future__ import annotations

import warnings

import numpy as np

_SPACE, _NEWLINE, _SLASH = ord(" "), ord("\n"), ord("/")


def _table(chars) -> np.ndarray:
    table = np.zeros(256, bool)
    table[list(chars)] = True
    return table


#: the whitespace that separates tokens and lines (a CR before a LF is removed first)
_WHITESPACE = _table(b" \t\n")
#: what str.splitlines breaks lines at besides LF (a CR left after removing CR LF pairs, and
#: the UTF-8 of U+0085, U+2028, U+2029): the file is left to the line reader
_LINE_BREAKS = _table(b"\r\x0b\x0c\x1c\x1d\x1e")
_UNICODE_BREAKS = (b"\xc2\x85", b"\xe2\x80\xa8", b"\xe2\x80\xa9")
#: bytes that str.split treats as whitespace, or that decode to something other than
#: themselves: only comments may hold them
_UNUSUAL = _table(b"\x1f" + bytes(range(128, 256)))
_DECIMAL = _table(b" 0123456789+-.eE")
_INDEX = _table(b" 0123456789")
#: line kinds
_OTHER, _V, _VT, _VN, _F, _COMMENT = range(6)


def read_regular_obj(data: bytes, flip_tex_coords: bool = True):
    """(vertices (V, 3) float64, faces (F, 3) int64, normals (V, 3) or None, uv (V, 2) or None)
    of an OBJ file's bytes, or None when the file is not one this reader takes (see the
    module's docstring)."""
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n")
    if len(data) >= 2 ** 31 - 2:
        return None
    # a last newline, and a space after it so that the two bytes after every key can be read
    data += b" " if data.endswith(b"\n") else b"\n "
    arr = np.frombuffer(data, np.uint8)
    if np.any(_LINE_BREAKS[arr]) or any(b in data for b in _UNICODE_BREAKS):
        return None
    space = _WHITESPACE[arr]
    flag = ~space
    flag[1:] &= space[:-1]
    starts = np.flatnonzero(flag).astype(np.int32)          # each token's first byte
    newlines = np.flatnonzero(arr == _NEWLINE).astype(np.int32)
    line_start = np.concatenate([np.zeros(1, np.int32), newlines[:-1] + 1])
    flag = ~space
    flag[:-1] &= space[1:]
    ends = np.flatnonzero(flag).astype(np.int32) + 1        # one past each token's last byte
    del flag, space
    # tokens per line: the lines' first tokens are where their starts fall among the tokens'
    tokens = np.diff(np.searchsorted(starts, line_start), append=len(starts)).astype(np.int32)
    line = np.repeat(np.arange(len(newlines), dtype=np.int32), tokens)  # each token's line
    has_key = tokens > 0
    key = (np.cumsum(tokens) - tokens)[has_key]             # each line's first token
    if np.any(starts[key] != line_start[has_key]):
        return None                                         # a line starts with whitespace
    line_kind = np.zeros(len(newlines), np.int8)
    line_kind[has_key] = _line_kinds(arr, starts[key], ends[key] - starts[key])
    unusual = np.flatnonzero(_UNUSUAL[arr])
    if unusual.size and np.any(line_kind[np.searchsorted(newlines, unusual)] != _COMMENT):
        return None
    token_kind = line_kind[line]
    del line
    is_value = np.ones(len(starts), bool)
    is_value[key] = False
    lines_of = {k: np.flatnonzero(line_kind == k) for k in (_V, _VT, _VN, _F)}
    if lines_of[_F].size == 0:
        return None

    # the numbers of the v, vt and vn lines, in file order, parsed in one call
    numbers = is_value & (token_kind >= _V) & (token_kind <= _VN)
    values = _parse(arr, starts[numbers], ends[numbers], _DECIMAL, np.float64)
    if values is None:
        return None
    value_kind = token_kind[numbers]
    tables = {}
    for k, least, keep in ((_V, 3, 3), (_VT, 1, 2), (_VN, 3, 3)):
        count = lines_of[k].size
        if count == 0:
            tables[k] = np.zeros((0, keep))
            continue
        # the same number of values on every line of this kind
        width = int(tokens[lines_of[k][0]]) - 1
        if width < least or np.any(tokens[lines_of[k]] != width + 1):
            return None
        mine = values[value_kind == k].reshape(count, width)[:, :keep]
        if mine.shape[1] < keep:                            # vt u: v is 0
            mine = np.concatenate([mine, np.zeros((count, keep - mine.shape[1]))], 1)
        tables[k] = mine
    # how many lines of each kind come before each face's line
    defined = {k: np.cumsum(line_kind == k, dtype=np.int64)[lines_of[_F]]
               for k in (_V, _VT, _VN)}

    corner = is_value & (token_kind == _F)
    first, last = starts[corner], ends[corner]
    del starts, ends, corner, is_value, token_kind, numbers, values, value_kind
    corners = _face_corners(arr, first, last, tokens[lines_of[_F]] - 1, defined)
    if corners is None:
        return None
    c, per_face = corners, tokens[lines_of[_F]] - 1
    # one vertex per distinct (v, vt, vn) corner, numbered in order of first use
    used = [(i, len(tables[k])) for i, k in zip(c, (_V, _VT, _VN)) if i is not None]
    key = used[0][0]
    for i, size in used[1:]:
        key = key * size + i if float(key.max() + 1) * size < 2 ** 62 else None
        if key is None:
            break
    if key is None:
        _, first_use, which = np.unique(np.stack([i for i, _ in used], 1), axis=0,
                                        return_index=True, return_inverse=True)
    else:
        _, first_use, which = np.unique(key, return_index=True, return_inverse=True)
    del key
    rank = np.empty(len(first_use), np.int64)
    rank[np.argsort(first_use, kind="stable")] = np.arange(len(first_use))
    faces = _fans(rank[which.reshape(-1)], per_face)
    del which, rank
    first_use.sort()
    v = tables[_V][c[0][first_use]]
    uv = n = None
    if c[1] is not None:
        uv = tables[_VT][c[1][first_use]]
        if flip_tex_coords:
            uv[:, 1] = 1 - uv[:, 1]
    if c[2] is not None:
        n = tables[_VN][c[2][first_use]]
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
    return v, faces, n, uv


def _line_kinds(arr, key_start, key_length) -> np.ndarray:
    """What each line with a token is, from its first token (its key)."""
    c0, c1 = arr[key_start], arr[key_start + 1]
    kind = np.full(len(key_start), _OTHER, np.int8)
    one, two = key_length == 1, key_length == 2
    kind[one & (c0 == ord("v"))] = _V
    kind[two & (c0 == ord("v")) & (c1 == ord("t"))] = _VT
    kind[two & (c0 == ord("v")) & (c1 == ord("n"))] = _VN
    kind[one & (c0 == ord("f"))] = _F
    kind[c0 == ord("#")] = _COMMENT
    return kind


def _parse(arr, starts, ends, allowed, dtype, per_token: int = 1):
    """The tokens arr[starts:ends] parsed as numbers (in order; `per_token` in each, split at
    '/' for the int64 face corners), or None when one holds a character outside `allowed` or
    does not parse as a whole."""
    if starts.size == 0:
        return np.zeros(0, dtype)
    # every byte outside the tokens becomes a space: the text numpy parses holds them alone
    inside = np.zeros(len(arr) + 1, np.int8)
    inside[starts] += 1
    inside[ends] -= 1
    keep = np.cumsum(inside[:-1], dtype=np.int8).view(bool)
    del inside
    text = np.where(keep, arr, np.uint8(_SPACE))
    del keep
    if dtype == np.int64:
        text[text == _SLASH] = _SPACE
    if not np.all(allowed[text]):
        return None
    raw = text.tobytes()
    del text
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            values = np.fromstring(raw, dtype=dtype, sep=" ")
        except (ValueError, DeprecationWarning):
            return None
    # each token holds `per_token` numbers: "1-2" read as 1 and -2 is refused by the count
    return values if values.size == starts.size * per_token else None


def _face_corners(arr, first, last, per_face, defined):
    """Every face corner's 0-based v, vt and vn indices, three (N,) int64 arrays (None where
    the form has none), or None (see the module's docstring). first, last: the bounds of the
    corner tokens; per_face: each face's number of corners; defined: {kind: (faces,)} how
    many lines of that kind come before each face's line."""
    if np.any(per_face < 3):
        return None
    # the slashes and the '//' pairs inside each corner token: sums over [first, last), the
    # even entries of a reduceat over the interleaved bounds
    bounds = np.stack([first, last], 1).reshape(-1)
    slash = (arr == _SLASH).view(np.uint8)
    # (uint8 sums, no wider copy of the file: a corner of 256 slashes wraps to another form,
    # whose count of indices then cannot match)
    slashes = np.add.reduceat(slash, bounds, dtype=np.uint8)[::2]
    slash[:-1] &= slash[1:]                                 # the first of each '//' pair
    doubles = np.add.reduceat(slash, bounds, dtype=np.uint8)[::2]
    del slash, bounds
    s, d = int(slashes[0]), int(doubles[0])
    if np.any(slashes != s) or np.any(doubles != d) or s > 2 or d > 1 or (d and s != 2):
        return None
    columns = {0: (0,), 1: (0, 1)}.get(s, (0, 2) if d else (0, 1, 2))
    indices = _parse(arr, first, last, _INDEX, np.int64, len(columns))
    if indices is None:
        return None
    indices = indices.reshape(-1, len(columns))
    c = [None, None, None]
    face_start = np.cumsum(per_face) - per_face
    for j, column in enumerate(columns):
        i = indices[:, j] - 1
        # a face may use only the vertices defined on the lines before its own
        if np.any(i < 0) or np.any(np.maximum.reduceat(i, face_start)
                                   >= defined[(_V, _VT, _VN)[column]]):
            return None
        c[column] = i
    return c


def _fans(ids: np.ndarray, per_face: np.ndarray) -> np.ndarray:
    """Triangles (T, 3) of polygons given by their corners' vertex ids, each a fan from its
    first corner: (0, 1, 2), (0, 2, 3), ..."""
    if np.all(per_face == 3):
        return ids.reshape(-1, 3)
    triangles = per_face - 2
    polygon = np.repeat(np.arange(per_face.size), triangles)
    start = (np.cumsum(per_face) - per_face)[polygon]
    j = np.arange(polygon.size) - (np.cumsum(triangles) - triangles)[polygon] + 1
    return np.stack([ids[start], ids[start + j], ids[start + j + 1]], 1)

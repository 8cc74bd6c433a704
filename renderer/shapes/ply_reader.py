"""A binary PLY file read with numpy alone, when its layout is the common one.

A binary PLY is a header followed by each element's records back to back. When every record
of an element has the same size — scalar properties only, or a face element whose one list
property always holds 3 indices — the whole element is one structured numpy array read in a
single `np.frombuffer`, with no Python loop and without importing trimesh (about a second of
imports, and its Trimesh object, for nothing). Anything else (ASCII files, quads, several list
properties, a header this reader does not know) returns None, and the caller reads the file
with trimesh as before.
"""
from __future__ import annotations

import numpy as np

#: PLY scalar types and their numpy codes (without byte order)
_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
          "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4",
          "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
_FLOATS = {"float", "float32", "double", "float64"}
_INDEX_NAMES = ("vertex_indices", "vertex_index")
#: texture coordinates, in the order trimesh looks for them
_UV_NAMES = (("texture_u", "texture_v"), ("u", "v"), ("s", "t"))


def _header(data: bytes):
    """(byte order, [(element, count, [(name, type or (count type, item type))])], body
    offset), or None for a header this reader does not take."""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        return None
    stop = data.find(b"\n", end)
    if stop < 0:
        return None
    order, elements = None, []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            order = {"binary_little_endian": "<", "binary_big_endian": ">"}.get(words[1])
            if order is None or len(words) != 3:
                return None
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements:
            if len(words) == 3 and words[1] in _TYPES:
                elements[-1][2].append((words[2], _TYPES[words[1]]))
            elif (len(words) == 5 and words[1] == "list" and words[2] in _TYPES
                  and words[3] in _TYPES and not {words[2], words[3]} & _FLOATS):
                # counts and indices are integers (anything else is trimesh's to refuse)
                elements[-1][2].append((words[4], (_TYPES[words[2]], _TYPES[words[3]])))
            else:
                return None
        else:
            return None
    if order is None:
        return None
    return order, elements, stop + 1


def _record_dtype(order: str, properties) -> np.dtype | None:
    """The fixed-size record of an element: a list property is read as 3 items."""
    fields = []
    for name, kind in properties:
        if isinstance(kind, tuple):
            fields += [(f"{name}#count", order + kind[0]), (name, order + kind[1], (3,))]
        else:
            fields.append((name, order + kind))
    try:
        return np.dtype(fields)
    except (TypeError, ValueError):
        return None


def read_binary_ply(data: bytes) -> dict | None:
    """The vertices (V, 3) float64, faces (F, 3) int64, vertex normals (V, 3) or None, uv
    (V, 2) or None, and each element's other properties ({"vertex": {name: array}, "face":
    {...}}, for `ply_attributes.element_attributes`) of a binary PLY file's bytes; None when
    the file is not one this reader takes (see the module's docstring)."""
    header = _header(data)
    if header is None:
        return None
    order, elements, offset = header
    arrays = {}
    for name, count, properties in elements:
        lists = [p for p, kind in properties if isinstance(kind, tuple)]
        if len(lists) > 1 or (lists and (name != "face" or lists[0] not in _INDEX_NAMES)):
            return None
        dtype = _record_dtype(order, properties)
        if dtype is None or offset + count * dtype.itemsize > len(data):
            return None
        records = np.frombuffer(data, dtype, count, offset)
        if lists and not np.all(records[f"{lists[0]}#count"] == 3):
            return None                            # polygons other than triangles
        arrays[name] = records
        offset += count * dtype.itemsize
    vertex, face = arrays.get("vertex"), arrays.get("face")
    if vertex is None or face is None or not all(c in vertex.dtype.names for c in "xyz"):
        return None
    index = next((n for n in _INDEX_NAMES if n in face.dtype.names), None)
    if index is None:
        return None
    names = set(vertex.dtype.names)
    columns = lambda keys: np.stack([vertex[k].astype(np.float64) for k in keys], 1)
    normals = columns(("nx", "ny", "nz")) if {"nx", "ny", "nz"} <= names else None
    uv_keys = next((keys for keys in _UV_NAMES if set(keys) <= names), None)
    extra = {element: {k: records[k] for k in records.dtype.names
                       if not k.endswith("#count") and k != index}
             for element, records in arrays.items() if element in ("vertex", "face")}
    return {"vertices": columns("xyz"), "faces": face[index].astype(np.int64),
            "vertex_normals": normals, "uv": None if uv_keys is None else columns(uv_keys),
            "properties": extra}

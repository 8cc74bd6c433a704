"""Mesh attributes from a PLY file's extra properties, grouped and named as Mitsuba does.

Mitsuba turns the properties of a PLY element beyond positions, normals and texture
coordinates into attributes a `mesh_attribute` texture can read:
- the colour properties red, green, blue (or r, g, b) of the vertices: `vertex_color`, of the
  faces: `face_color` (integer colours are *not* divided by 255, as in Mitsuba);
- groups <name>_x, <name>_y, <name>_z[, <name>_w]: `vertex_<name>` / `face_<name>`;
- groups <name>_r, <name>_g, <name>_b[, <name>_a]: `vertex_<name>_color` / `face_<name>_color`.
A group must start with its first postfix (x or r); other properties are ignored (Mitsuba
warns). Values are float32 arrays (count, channels).
"""
from __future__ import annotations

import numpy as np

GEOMETRY = {"x", "y", "z", "nx", "ny", "nz", "u", "v", "s", "t", "texture_u", "texture_v",
            "vertex_indices", "vertex_index"}
POSTFIXES = (("x", "y", "z", "w"), ("r", "g", "b", "a"))
COLOR_NAMES = (("red", "green", "blue"), ("r", "g", "b"))


def element_attributes(properties: dict, prefix: str) -> dict:
    """{name: (count, channels) float32} of one PLY element's raw `properties` ({name: array})."""
    out = {}
    names = [k for k in properties if k not in GEOMETRY]
    for colour in COLOR_NAMES:
        if all(c in names for c in colour):
            out[f"{prefix}_color"] = np.concatenate(
                [np.asarray(properties[c], np.float32).reshape(-1, 1) for c in colour], axis=1)
            names = [k for k in names if k not in colour]
            break
    groups: dict = {}
    for name in names:
        stem, _, post = name.rpartition("_")
        if stem:
            groups.setdefault(stem, []).append(post)
    for stem, posts in groups.items():
        for series in POSTFIXES:
            if posts and posts == list(series[:len(posts)]):
                label = f"{prefix}_{stem}" + ("_color" if series[0] == "r" else "")
                out[label] = np.concatenate(
                    [np.asarray(properties[f"{stem}_{p}"], np.float32).reshape(-1, 1) for p in posts], axis=1)
    return out


def ply_attributes(raw: dict) -> dict:
    """The vertex_* and face_* attributes of a PLY file read by trimesh (its `_ply_raw`)."""
    out = {}
    for element, prefix in (("vertex", "vertex"), ("face", "face")):
        data = (raw.get(element) or {}).get("data")
        if isinstance(data, np.ndarray):
            # a binary file's element arrives as one structured array: its fields by name
            data = {name: data[name] for name in data.dtype.names or ()}
        if data:
            out.update(element_attributes(data, prefix))
    return out

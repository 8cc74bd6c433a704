"""Scene-dict pieces for the stress cases: Mitsuba `load_dict` values, and OBJ files for meshes
that the built-in shapes cannot make (slivers, degenerate triangles, normals of our choosing).

Every stress scene is a dict handed to `renderer.load_dict`, so the same scene could be given to
Mitsuba; meshes go through a real OBJ file so that the file loader is part of what is stressed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..scene import transform as tf


def rgb(value: float) -> dict:
    return {"type": "rgb", "value": [float(value)] * 3}


def diffuse(albedo: float) -> dict:
    return {"type": "diffuse", "reflectance": rgb(albedo)}


def area(radiance: float) -> dict:
    return {"type": "area", "radiance": rgb(radiance)}


def sensor(origin, target, up, fov: float, res: int, spp: int, length: float = 1.0) -> dict:
    """A perspective sensor with a box filter; `length` is the scene's size, which sets the clip
    planes (Mitsuba's defaults, 0.01 and 10⁴, assume a scene of size about 1)."""
    return {"type": "perspective", "fov": float(fov), "fov_axis": "x",
            "near_clip": 1e-2 * length, "far_clip": 1e4 * length,
            "to_world": tf.look_at(origin, target, up),
            "film": {"type": "hdrfilm", "width": int(res), "height": int(res),
                     "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": int(spp)}}


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray,
              normals: np.ndarray | None = None) -> Path:
    """Write a triangle mesh as OBJ: vertices (V, 3), faces (F, 3) 0-based, normals (V, 3) or
    None. Numbers are written with 17 significant digits, so float64 values survive exactly."""
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in np.asarray(vertices, float)]
    if normals is not None:
        lines += [f"vn {x:.17g} {y:.17g} {z:.17g}" for x, y, z in np.asarray(normals, float)]
        lines += [f"f {a}//{a} {b}//{b} {c}//{c}" for a, b, c in np.asarray(faces) + 1]
    else:
        lines += [f"f {a} {b} {c}" for a, b, c in np.asarray(faces) + 1]
    path.write_text("\n".join(lines) + "\n")
    return path


def inward_cube_faces():
    """The six faces of [-1, 1]³ as (center, inward normal, tangent u, tangent v), with u × v
    along the inward normal (so a face wound u-then-v faces the inside)."""
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = -sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(n, u)
            faces.append((-n, n, u, v))
    return faces


def sliver_cube(slivers: int, degenerate: bool):
    """[-1, 1]³ with inward normals, each face cut into `slivers` long thin triangles fanning
    from one edge (aspect ratio about 2·slivers), plus, with `degenerate`, zero-area triangles
    (a repeated vertex and three collinear vertices) per face. Returns (vertices, faces)."""
    vertices, faces = [], []
    for center, _, u, v in inward_cube_faces():
        base = len(vertices)
        # the apex edge v = +1 fans to `slivers` points along v = −1
        xs = np.linspace(-1.0, 1.0, slivers + 1)
        apex0, apex1 = center - u + v, center + u + v
        bottom = [center + x * u - v for x in xs]
        vertices += [apex0, apex1] + bottom
        for i in range(slivers):
            faces.append([base + 2 + i, base + 2 + i + 1, base + 0])       # thin, to apex0
        faces.append([base + 2 + slivers, base + 1, base + 0])             # the top half
        if degenerate:
            faces.append([base + 0, base + 0, base + 1])                   # repeated vertex
            faces.append([base + 2, base + 3, base + 4])                   # collinear
    return np.array(vertices), np.array(faces)


def tilted_plane(tilt_deg: float, flip: bool, half: float = 50.0):
    """The square [-half, half]² in z = 0 (front +z) as two triangles, with vertex normals
    tilted by `tilt_deg` about x (each vertex differently), or pointing down with `flip`.
    Returns (vertices, faces, normals)."""
    v = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]], float)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    angles = np.radians(tilt_deg) * np.array([1.0, -1.0, 0.5, -0.5])
    n = np.stack([np.zeros(4), np.sin(angles), np.cos(angles)], 1)
    if flip:
        n = -n
    return v, f, n

"""Mitsuba's shapes as triangle meshes.

Each builder returns object-space arrays `(vertices (V, 3), faces (F, 3), normals (V, 3) or
None)` with faces counter-clockwise around the outward (front) normal; `place()` then applies
`to_world` and `flip_normals` and checks the result.

Object spaces, as in Mitsuba:
- `rectangle`: the square [-1, 1]² in the plane z = 0, front normal +z (area 4).
- `cube`: [-1, 1]³, outward normals, 6 faces of 2 triangles (area 24).
- `disk`: the unit disk in z = 0, front normal +z (area π).
- `sphere`: the unit sphere, outward normals (area 4π).

Mitsuba intersects disks and spheres analytically; here they are tessellated, so their area and
the solid angle they subtend are slightly smaller than the exact ones (the polygon is inscribed).

Disk: a fan of `segments` triangles (default 256). Its area is (N/2)·sin(2π/N), so the relative
area error is 1 − sin(2π/N)/(2π/N) ≈ (2π/N)²/6: 1.0e-4 for N = 256, 4.0e-4 for N = 128.

Sphere: a latitude–longitude grid with `segments` = N longitudes (default 128) and N/2
latitude bands, vertices exactly on the sphere (the poles and the six axis points are vertices,
so the bounding box is exact), smooth vertex normals. Measured relative errors (the test suite
checks every entry on a subset of the directions):

| N   | triangles | area    | Ω far away | Ω from 2r | Ω from 1.2r |
|-----|-----------|---------|------------|-----------|-------------|
| 64  | 3 968     | 2.0e-3  | 2.9e-3     | 2.6e-3    | 3.4e-3      |
| 128 | 16 128    | 5.0e-4  | 7.2e-4     | 6.5e-4    | 8.4e-4      |
| 256 | 65 024    | 1.3e-4  | 1.8e-4     | 1.6e-4    | 2.0e-4      |

"Ω far away" is the error of the projected area (the solid angle times distance² for a distant
viewer) and "Ω from d" that of the solid angle seen from distance d to the centre, each the
worst found over about a thousand viewing directions (the tessellation repeats every 2π/N in
longitude, so the directions cover one such wedge, densely near the poles where the error of
the far view peaks). The exact area and solid angle are always larger than the tessellated ones.
All scale as 1/N². The `segments` property (ours, not Mitsuba's) raises the tessellation of a
disk or a sphere.

File meshes: `obj` by `renderer.obj_reader`, binary `ply` of triangles by `ply_reader` (numpy),
other `ply` files by trimesh. With `face_normals` the mesh is flat shaded;
otherwise the file's vertex normals are used, and when the file has none they are computed as
Mitsuba does, on the world-space mesh: the average of the adjacent face normals weighted by the
angle of each face at the vertex.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..scene import transform as tf
from ..scene.errors import SceneError

DISK_SEGMENTS = 256
SPHERE_SEGMENTS = 128


# -- object-space builders ---------------------------------------------------------------------
def rectangle():
    """[-1, 1]² in z = 0 with front normal +z: 4 vertices, 2 triangles (Mitsuba's layout)."""
    v = np.array([[-1, -1, 0], [1, -1, 0], [-1, 1, 0], [1, 1, 0]], np.float64)
    f = np.array([[1, 2, 0], [1, 3, 2]], np.int64)
    return v, f, None


#: Mitsuba's cube, face by face in its order (−y, +y, +x, +z, −x, −z): the outward normal and
#: the face's first in-plane axis (measured from Mitsuba 3.9.1's cube mesh)
CUBE_FACES = (((0, -1, 0), (1, 0, 0)), ((0, 1, 0), (0, 0, -1)), ((1, 0, 0), (0, 0, -1)),
              ((0, 0, 1), (1, 0, 0)), ((-1, 0, 0), (0, 0, 1)), ((0, 0, -1), (1, 0, 0)))


def cube():
    """[-1, 1]³ with outward normals: 4 vertices per face (flat shading), 12 triangles, in
    Mitsuba's layout (its face order, each face cut along the same diagonal), so that a hit's
    triangle index (the aov prim_index) is Mitsuba's."""
    vertices, faces = [], []
    for n, u in CUBE_FACES:
        n, u = np.array(n, np.float64), np.array(u, np.float64)
        w = np.cross(n, u)                      # (u, w) spans the face, cross(u, w) = n
        base = len(vertices)
        vertices += [n + u - w, n + u + w, n - u + w, n - u - w]
        faces += [[base, base + 1, base + 2], [base + 3, base, base + 2]]
    return np.array(vertices), np.array(faces, np.int64), None


def _check_segments(segments, multiple: int, minimum: int) -> int:
    if isinstance(segments, bool) or int(segments) != segments or segments < minimum \
            or segments % multiple:
        raise SceneError(f"segments must be an integer multiple of {multiple}, at least {minimum}; "
                         f"got {segments}")
    return int(segments)


def _circle(n: int) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin of n equally spaced angles from 0, exact at multiples of 90°."""
    k = np.arange(n)
    phi = 2 * np.pi * k / n
    c, s = np.cos(phi), np.sin(phi)
    quarter = (4 * k) % n == 0
    q = (4 * k[quarter]) // n
    c[quarter] = np.array([1.0, 0.0, -1.0, 0.0])[q]
    s[quarter] = np.array([0.0, 1.0, 0.0, -1.0])[q]
    return c, s


def disk(segments: int = DISK_SEGMENTS):
    """The unit disk in z = 0, front normal +z, as a fan of `segments` triangles."""
    n = _check_segments(segments, 4, 8)
    c, s = _circle(n)
    v = np.concatenate([[[0.0, 0.0, 0.0]], np.stack([c, s, np.zeros(n)], 1)])
    k = np.arange(n)
    f = np.stack([np.zeros(n, np.int64), 1 + k, 1 + (k + 1) % n], 1)
    return v, f, None


def sphere(segments: int = SPHERE_SEGMENTS):
    """The unit sphere as a latitude–longitude grid; normals are the (exact) positions."""
    n = _check_segments(segments, 4, 8)
    rings = n // 2
    c, s = _circle(n)
    ct, st = _circle(2 * rings)                     # polar angles θ = π·i / rings
    ct, st = ct[1:rings], st[1:rings]               # the rings strictly between the poles
    ring_v = np.stack([st[:, None] * c, st[:, None] * s, np.repeat(ct[:, None], n, 1)], -1)
    v = np.concatenate([[[0.0, 0.0, 1.0]], ring_v.reshape(-1, 3), [[0.0, 0.0, -1.0]]])
    south = len(v) - 1
    j = np.arange(n)
    jn = (j + 1) % n

    def idx(i, jj):
        return 1 + i * n + jj

    faces = [np.stack([np.zeros(n, np.int64), idx(0, j), idx(0, jn)], 1)]
    for i in range(rings - 2):
        a, b, c2, d = idx(i, j), idx(i + 1, j), idx(i + 1, jn), idx(i, jn)
        faces += [np.stack([a, b, c2], 1), np.stack([a, c2, d], 1)]
    faces.append(np.stack([np.full(n, south), idx(rings - 2, jn), idx(rings - 2, j)], 1))
    return v, np.concatenate(faces).astype(np.int64), v.copy()


# -- meshes from files -------------------------------------------------------------------------
#: faces whose float64 temporaries are computed at once in the per-face passes below (a few
#: MiB each), so that a file of millions of triangles needs no (F, 3, 3) float64 copies
FACE_STEP = 1 << 16


def angle_weighted_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Vertex normals: adjacent unit face normals weighted by the corner angle (Mitsuba's rule).

    v: (V, 3) float64; f: (F, 3). The unit face normals (F, 3) and the corner angles (3, F)
    are computed FACE_STEP faces at a time; each vertex then sums its faces' weighted normals
    in face order (one `np.bincount` per corner and axis)."""
    face_n = np.empty((len(f), 3))
    angles = np.empty((3, len(f)))
    for first in range(0, len(f), FACE_STEP):
        _face_normals_and_angles(v, f[first:first + FACE_STEP], face_n[first:first + FACE_STEP],
                                 angles[:, first:first + FACE_STEP])
    out = np.zeros((len(v), 3))
    for corner in range(3):
        index = f[:, corner]
        for k in range(3):
            out[:, k] += np.bincount(index, face_n[:, k] * angles[corner], minlength=len(v))
    length = np.linalg.norm(out, axis=1, keepdims=True)
    unused = length[:, 0] == 0
    out[unused] = [0.0, 0.0, 1.0]                   # vertices no face uses: any unit vector
    length[unused] = 1.0
    out /= length
    return out


def _face_normals_and_angles(v, f, face_n, angles) -> None:
    """Unit normals (F, 3) (zero for a degenerate face) and the angle at each corner (3, F) of
    faces f, written into face_n and angles."""
    p = v[f]                                        # (F, 3 corners, 3)
    # edge c runs from corner c to corner c + 1; corner c's angle lies between edge c and
    # the reversed edge c + 2 (a − b is exactly −(b − a), so each edge is computed once)
    edge = [p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]]
    edge_length = [np.linalg.norm(e, axis=1) for e in edge]
    n = np.cross(edge[0], -edge[2])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    face_n[:] = 0.0
    np.divide(n, length, out=face_n, where=length > 0)
    for corner in range(3):
        d0, d1 = edge[corner], edge[(corner + 2) % 3]
        l0, l1 = edge_length[corner], edge_length[(corner + 2) % 3]
        ok = (l0 > 0) & (l1 > 0)
        cos = np.divide(-(d0 * d1).sum(1), l0 * l1, out=np.zeros(len(f)), where=ok)
        angles[corner] = np.where(ok, np.arccos(np.clip(cos, -1, 1)), 0.0)


def read_mesh_file(path: Path, fmt: str, shown: str, face_normals: bool,
                   flip_tex_coords: bool = True, attributes: dict | None = None):
    """Read an `obj` or `ply` file: (vertices, faces, normals, uv) in object space.

    normals are the file's vertex normals, or None when the file has none or `face_normals` asks
    for flat shading; uv (V, 2) the texture coordinates, or None. OBJ files are read by
    `renderer.obj_reader` (Mitsuba's face-varying vertices, fans, `flip_tex_coords`); a binary
    PLY of triangles by `ply_reader` (numpy alone), any other PLY by trimesh (u/v, s/t or
    texture_u/texture_v, not flipped, as Mitsuba). `shown` is the file name
    as the scene wrote it, used in error messages. `attributes`, when given, receives a PLY's
    mesh attributes ({"vertex_color": (V, 3), ...}, see `ply_attributes`).
    """
    if not path.is_file():
        raise SceneError(f"cannot read {fmt} file '{shown}': file not found "
                         f"(looked for {path})")
    if fmt == "obj":
        from ..obj_reader import read_obj

        v, f, n, uv = read_obj(path, flip_tex_coords)
        return v, f, (None if face_normals else n), uv
    from .ply_reader import read_binary_ply

    fast = read_binary_ply(path.read_bytes())
    if fast is not None:
        vertices, faces = [fast["vertices"]], [fast["faces"]]
        normals, uvs = [fast["vertex_normals"]], [fast["uv"]]
        if attributes is not None:
            from .ply_attributes import ply_attributes

            attributes.update(ply_attributes({element: {"data": data} for element, data
                                              in fast["properties"].items()}))
    else:
        vertices, faces, normals, uvs = _read_ply_with_trimesh(path, fmt, shown, attributes)
    if not faces or sum(len(x) for x in faces) == 0:
        raise SceneError(f"{fmt} file '{shown}' has no faces")
    v = np.concatenate(vertices)
    f = np.concatenate(faces)
    if f.min() < 0 or f.max() >= len(v):
        raise SceneError(f"{fmt} file '{shown}' has a face index outside its {len(v)} vertices")
    uv = np.concatenate(uvs) if uvs and all(t is not None for t in uvs) else None
    if face_normals:
        return v, f, None, uv
    if all(n is not None and len(n) == len(x) for n, x in zip(normals, vertices)):
        n = np.concatenate(normals)
        length = np.linalg.norm(n, axis=1)
        if np.all(np.isfinite(n)) and np.all(length > 0):
            return v, f, n / length[:, None], uv
    return v, f, None, uv


def _read_ply_with_trimesh(path: Path, fmt: str, shown: str, attributes: dict | None):
    """(vertices, faces, normals, uvs), lists over the file's parts, of a PLY read by trimesh."""
    import trimesh

    uvs = []
    try:
        with open(path, "rb") as fh:
            parts = [trimesh.exchange.ply.load_ply(fh)]
        vertices, faces, normals, offset = [], [], [], 0
        for part in parts:
            if len(part.get("faces", ())) == 0:
                continue
            mesh = trimesh.Trimesh(vertices=part["vertices"], faces=part["faces"], process=False)
            vertices.append(np.asarray(mesh.vertices, np.float64))
            faces.append(np.asarray(mesh.faces, np.int64) + offset)
            vn = part.get("vertex_normals")
            normals.append(None if vn is None else np.asarray(vn, np.float64).reshape(-1, 3))
            tex = getattr(part.get("visual"), "uv", None)
            uvs.append(None if tex is None or len(tex) != len(mesh.vertices)
                       else np.asarray(tex, np.float64).reshape(-1, 2))
            offset += len(mesh.vertices)
            if attributes is not None and len(parts) == 1:
                from .ply_attributes import ply_attributes

                attributes.update(ply_attributes(part.get("metadata", {}).get("_ply_raw", {})))
    except SceneError:
        raise
    except Exception as e:
        # trimesh's PLY reader meets hostile headers with whatever Python raises (a list count
        # of type double reaches numpy's dtype parser as a SyntaxError, an empty property type
        # an UnboundLocalError): any failure while parsing is the file's fault
        reason = " ".join(str(e).split()) or type(e).__name__
        raise SceneError(f"cannot parse {fmt} file '{shown}': {reason}") from None
    return vertices, faces, normals, uvs


# -- placing a shape in the world --------------------------------------------------------------
def place(v, f, n, to_world, flip_normals: bool, normals_define_front: bool = True):
    """Apply `to_world` and `flip_normals`; returns world-space (vertices, faces, normals).

    Positions go through M, normals through (M⁻¹)ᵀ. A mirroring M (negative determinant)
    reverses the winding relative to (M⁻¹)ᵀ n; Mitsuba's shading follows the transformed
    normals, so the faces are re-wound to keep them counter-clockwise around the front normal.
    Flat meshes loaded from files (`normals_define_front=False`) have no normals to follow: their
    front stays on the side their transformed winding gives, as in Mitsuba.
    `flip_normals` reverses the winding and negates the normals: the back becomes the front.
    """
    m = tf.as_matrix(to_world)
    tf.check_affine(m)
    v = tf.apply_points(m, np.asarray(v, np.float64))
    f = np.asarray(f, np.int64)
    mirrored = tf.determinant3(m[:3, :3]) < 0
    if n is not None:
        n = tf.apply_normals(m, np.asarray(n, np.float64))
    if (mirrored and (n is not None or normals_define_front)) != bool(flip_normals):
        f = f[:, [0, 2, 1]]
    if flip_normals and n is not None:
        n = -n
    return v, f, n


def check_mesh(v: np.ndarray, f: np.ndarray, what: str, areas: np.ndarray | None = None) -> None:
    """Reject non-finite vertices and zero-area triangles (in the float32 the renderer uses).

    areas: the triangles' `triangle_areas` of the float32 vertices, when the caller has them."""
    v32 = np.asarray(v, np.float32)
    if not np.isfinite(v32).all():
        raise SceneError(f"{what} has non-finite vertex positions (NaN or Inf, or beyond float32)")
    if areas is None:
        areas = triangle_areas(v32, f)
    if areas.sum() <= 0:
        raise SceneError(f"{what} has zero area")
    if np.any(areas <= 0):
        bad = np.flatnonzero(areas <= 0)
        raise SceneError(f"{what} has {bad.size} zero-area triangle(s) (first: face {int(bad[0])})")


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b for rows of 3-vectors (n, 3): `np.cross`'s floats (the same products and
    differences), without its general-shape overhead on the few triangles of a small shape."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def triangle_areas(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """|(p1 − p0) × (p2 − p0)|/2 of each face (F,) in float64, FACE_STEP faces at a time."""
    v = np.asarray(v, np.float64)
    out = np.empty(len(f))
    for first in range(0, len(f), FACE_STEP):
        g = f[first:first + FACE_STEP]
        p0 = v[g[:, 0]]
        c = cross_rows(v[g[:, 1]] - p0, v[g[:, 2]] - p0)
        c *= c
        out[first:first + FACE_STEP] = 0.5 * np.sqrt(c[:, 0] + c[:, 1] + c[:, 2])
    return out

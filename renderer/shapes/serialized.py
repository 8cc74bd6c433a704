"""Mitsuba's `serialized` meshes: its own compressed binary format (Mitsuba 0.x scenes use it)."""
from __future__ import annotations

import struct
import zlib

import numpy as np

from ..registry import register
from ..scene.errors import SceneError
from .meshfile import MeshFile

MAGIC = 0x041C
HAS_NORMALS, HAS_UVS, HAS_COLORS, SINGLE, DOUBLE = 0x0001, 0x0002, 0x0008, 0x1000, 0x2000


def write_serialized(path, meshes, version: int = 4) -> None:
    """Write meshes [(vertices (V, 3), faces (F, 3), normals (V, 3) or None)] as a Mitsuba
    .serialized file (the layout `read_serialized` reads; float32 positions, uint32 indices)."""
    blobs, offsets, offset = [], [], 0
    for i, (v, f, n) in enumerate(meshes):
        body = struct.pack("<I", SINGLE | (HAS_NORMALS if n is not None else 0))
        if version == 4:
            body += f"mesh{i}".encode() + b"\0"
        body += struct.pack("<QQ", len(v), len(f)) + np.asarray(v, "<f4").tobytes()
        if n is not None:
            body += np.asarray(n, "<f4").tobytes()
        body += np.asarray(f, "<u4").tobytes()
        blob = struct.pack("<HH", MAGIC, version) + zlib.compress(body)
        offsets.append(offset)
        offset += len(blob)
        blobs.append(blob)
    footer = b"".join(struct.pack("<Q" if version == 4 else "<I", o) for o in offsets)
    with open(path, "wb") as out:
        out.write(b"".join(blobs) + footer + struct.pack("<I", len(meshes)))


def read_serialized(path, shown: str, shape_index: int = 0):
    """(vertices (V, 3), faces (F, 3), normals (V, 3) or None) of mesh `shape_index` in the file.

    Layout: per mesh, a little-endian uint16 0x041C and a uint16 version (3 or 4), then a zlib
    stream: uint32 flags, (version 4) a NUL-terminated name, uint64 vertex and face counts,
    positions, optional normals, uvs and colours (float32 or float64 per the flags) and uint32
    (or, above 2³² vertices, uint64) triangle indices. A footer lists every mesh's byte offset
    (uint64 in version 4, uint32 in version 3) and ends with a uint32 count.
    """
    try:
        data = open(path, "rb").read()
    except FileNotFoundError:
        raise SceneError(f"cannot read serialized file '{shown}': file not found (looked for "
                         f"{path})") from None
    if len(data) < 8:
        raise SceneError(f"serialized file '{shown}' is too short")
    count = struct.unpack_from("<I", data, len(data) - 4)[0]
    if not 0 <= shape_index < count:
        raise SceneError(f"serialized file '{shown}' holds {count} mesh(es); shape_index "
                         f"{shape_index} is out of range")
    magic, version = struct.unpack_from("<HH", data, 0)
    if magic != MAGIC or version not in (3, 4):
        raise SceneError(f"'{shown}' is not a Mitsuba serialized mesh (magic {magic:#06x}, "
                         f"version {version})")
    if version == 4:
        offset = struct.unpack_from("<Q", data, len(data) - 4 - 8 * (count - shape_index))[0]
    else:
        offset = struct.unpack_from("<I", data, len(data) - 4 - 4 * (count - shape_index))[0]
    magic, version = struct.unpack_from("<HH", data, offset)
    if magic != MAGIC:
        raise SceneError(f"serialized file '{shown}': mesh {shape_index} has a bad header")
    try:
        raw = zlib.decompressobj().decompress(data[offset + 4:])
    except zlib.error as e:
        raise SceneError(f"serialized file '{shown}': cannot decompress mesh {shape_index}: "
                         f"{e}") from None
    try:
        flags = struct.unpack_from("<I", raw, 0)[0]
        pos = 4
        if version == 4:
            end = raw.index(b"\0", pos)
            pos = end + 1
        n_vertices, n_faces = struct.unpack_from("<QQ", raw, pos)
        pos += 16
        real = np.float64 if flags & DOUBLE else np.float32
        size = np.dtype(real).itemsize

        def take(n, dtype, columns):
            nonlocal pos
            a = np.frombuffer(raw, dtype, n * columns, pos).reshape(n, columns)
            pos += a.nbytes
            return a.astype(np.float64) if dtype is real else a

        v = take(n_vertices, real, 3)
        n = take(n_vertices, real, 3) if flags & HAS_NORMALS else None
        if flags & HAS_UVS:
            pos += n_vertices * 2 * size
        if flags & HAS_COLORS:
            pos += n_vertices * 3 * size
        index = np.uint64 if n_vertices > 0xFFFFFFFF else np.uint32
        f = take(n_faces, index, 3).astype(np.int64)
    except (struct.error, ValueError) as e:
        raise SceneError(f"serialized file '{shown}': mesh {shape_index} is truncated or "
                         f"corrupt ({e})") from None
    if f.size and f.max() >= n_vertices:
        raise SceneError(f"serialized file '{shown}': a face index is outside the "
                         f"{n_vertices} vertices")
    return v, f, n


@register("shape", "serialized")
class SerializedMesh(MeshFile):
    """One mesh of a Mitsuba `.serialized` file, resolved like obj and ply file names.

    With face_normals the mesh is flat shaded; otherwise the file's normals are used, or smooth
    normals computed on the world-space mesh when it has none. Difference from Mitsuba:
    `max_smooth_angle` is not supported; texture coordinates and colours are skipped.

    Parameters:
    - filename (string): the .serialized file
    - shape_index (integer, 0): which mesh of the file
    - face_normals (boolean, false): flat shading
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the back becomes the front
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    def __init__(self, filename: str, shape_index: int = 0, face_normals: bool = False):
        self.filename, self.shape_index, self.face_normals = filename, shape_index, face_normals
        self.vertex_uv, self.mesh_attributes = None, {}

    @classmethod
    def read(cls, props):
        return cls(props.string("filename"), props.int("shape_index", 0, minimum=0),
                   props.bool("face_normals", False))

    def load(self, path, props):
        v, f, n = read_serialized(path, self.filename, self.shape_index)
        self.vertex_uv = None
        if self.face_normals:
            return v, f, None
        if n is not None:
            length = np.linalg.norm(n, axis=1, keepdims=True)
            n = n / np.where(length > 0, length, 1)
        return v, f, n

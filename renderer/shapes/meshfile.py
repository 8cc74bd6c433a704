"""Mitsuba's `obj` and `ply` meshes, read from files (by trimesh)."""
from __future__ import annotations

import warnings

import numpy as np
from ..registry import register
from ..scene.properties import located
from . import geometry as geo
from .base import Shape


class MeshFile(Shape):
    """A triangle mesh from a file; shared by `obj` and `ply`.

    The file name is resolved as Mitsuba does: against the main scene file's folder and its
    `<path>` folders (a dict: the loader's base_dir), see `renderer/scene/resolver.py`.
    With face_normals the mesh is flat shaded; otherwise the file's vertex normals are used, or,
    when it has none, smooth normals computed as Mitsuba does on the world-space mesh.
    Zero-area triangles are dropped with a warning.
    """

    def __init__(self, filename: str, face_normals: bool = False, flip_tex_coords: bool = True):
        self.filename, self.face_normals = filename, face_normals
        self.flip_tex_coords = flip_tex_coords
        #: the file's texture coordinates (V, 2), once read (None without)
        self.vertex_uv = None
        #: the file's mesh attributes ({"vertex_color": (V, 3), "face_x": (F, C), ...})
        self.mesh_attributes = {}

    @classmethod
    def read(cls, props):
        return cls(props.string("filename"), props.bool("face_normals", False))

    def load(self, path, props):
        """Object-space (vertices, faces, normals or None) from the resolved file `path`."""
        v, f, n, self.vertex_uv = geo.read_mesh_file(path, props.type, self.filename,
                                                     self.face_normals, self.flip_tex_coords,
                                                     self.mesh_attributes)
        return v, f, n

    def triangles(self, props, to_world, flip, what):
        path = props.where.resolve_file(self.filename)
        with located(props.at("filename")):
            v, f, n = self.load(path, props)
        v, f, n = geo.place(v, f, n, to_world, flip, normals_define_front=n is not None)
        areas = geo.triangle_areas(np.asarray(v, np.float32), f)
        kept = areas > 0
        dropped = int((~kept).sum())
        if dropped:
            f, areas = f[kept], areas[kept]
        #: the kept triangles' areas, which `check` reuses
        self.areas = areas
        for name in [k for k in self.mesh_attributes if k.startswith("face_") and dropped]:
            self.mesh_attributes[name] = self.mesh_attributes[name][kept]
        if dropped and len(f):
            warnings.warn(f"{props.where}: {what}: dropped {dropped} zero-area triangle(s)",
                          stacklevel=2)
        if n is None and not self.face_normals and len(f):
            # like Mitsuba: smooth normals from the world-space mesh the file lacked
            n = geo.angle_weighted_normals(v, f)
        return v, f, n

    def check(self, v, f, what):
        geo.check_mesh(v, f, what, self.areas)


@register("shape", "obj")
class ObjMesh(MeshFile):
    """A Wavefront OBJ mesh (see `MeshFile`), with its texture coordinates (face-varying
    vertices split as Mitsuba does; v flipped unless flip_tex_coords is false).

    Parameters:
    - filename (string): the .obj file
    - face_normals (boolean, false): flat shading
    - flip_tex_coords (boolean, true): v ← 1 − v for the texture coordinates
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the back becomes the front
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    @classmethod
    def read(cls, props):
        return cls(props.string("filename"), props.bool("face_normals", False),
                   props.bool("flip_tex_coords", True))


@register("shape", "ply")
class PlyMesh(MeshFile):
    """A PLY mesh, ASCII or binary (see `MeshFile`), with texture coordinates from vertex
    properties u/v, s/t or texture_u/texture_v (not flipped, as in Mitsuba).

    Parameters:
    - filename (string): the .ply file
    - face_normals (boolean, false): flat shading
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the back becomes the front
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

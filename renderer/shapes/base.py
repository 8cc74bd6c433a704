"""What every shape plugin shares: to_world, flip_normals, its bsdf and area emitter.

A shape plugin's `from_props(props)` returns a `Mesh` (world-space triangles, see
`renderer.scene.scene.Mesh`): subclasses of `Shape` implement `read(props)` (their own
properties, returning the instance) and `triangles(props, to_world)` (object-space triangles
placed in the world). Shapes export themselves to Mitsuba as the triangles we built
(`reference.mitsuba.scene_to_mitsuba` writes PLY files), so a reference tests our tessellation
and file reading too.
"""
from __future__ import annotations

import numpy as np

from ..scene.properties import located
from ..uv_maps import UV_MAPS, UV_TANGENTS
from ..scene.scene import Mesh
from . import geometry as geo


class Shape:
    """Base of the shape plugins (see the module docstring)."""

    @classmethod
    def from_props(cls, props) -> Mesh:
        name = props.ident
        to_world = props.matrix("to_world")
        flip = props.bool("flip_normals", False)
        shape = cls.read(props)
        # participating media on either side (chapter 8): a nested medium or a ref, None = vacuum
        interior = props.plugin("interior", ("medium",))
        exterior = props.plugin("exterior", ("medium",))
        bsdf = emitter = None
        for kind, obj, via in props.plugins(("bsdf", "emitter")):
            if kind == "bsdf":
                if bsdf is not None:
                    raise via.error(f"shape '{name}' has a second bsdf; a shape takes one")
                bsdf = obj
            else:
                if emitter is not None:
                    raise via.error(f"shape '{name}' has a second emitter; a shape takes one")
                if not getattr(obj, "attached_to_shape", False):
                    raise via.error(f"only an area emitter can be attached to a shape, got "
                                    f"'{obj.plugin_names[0]}' "
                                    "(put it at the top level of the scene)")
                props.builder.attach(obj, via, name or str(props.where))
                emitter = obj
        props.finish()                      # refuse unknown properties before any heavy work
        what = f"shape '{name}' ({props.type})"
        with located(props.where):
            v, f, n = shape.triangles(props, to_world, flip, what)
            shape.check(v, f, what)
        if bsdf is None:
            # Mitsuba's default: diffuse 0.5, black on an emitter (a lamp does not reflect)
            bsdf = props.builder.default_bsdf(black=emitter is not None)
        # texture coordinates: Mitsuba's parameterisation of a built-in shape, evaluated at the
        # object-space hit point, or the file's per-vertex uv
        uv_map = None
        if shape.uv_name is not None:
            to_object = np.linalg.inv(shape.object_to_world(to_world))
            uv_map = (UV_MAPS[shape.uv_name], to_object, UV_TANGENTS[shape.uv_name])
        return Mesh(name, v, f, bsdf, n, emitter, uv=getattr(shape, "vertex_uv", None), uv_map=uv_map,
                    interior=interior, exterior=exterior,
                    attributes=dict(getattr(shape, "mesh_attributes", None) or {}),
                    analytic=cls.analytic, sphere=shape.world_sphere(to_world))

    @classmethod
    def read(cls, props) -> "Shape":
        return cls()

    #: True for the shapes Mitsuba intersects exactly (we triangulate them)
    analytic = False
    #: for shapes with fixed object-space triangles: a function returning (v, f, n)
    object_triangles = None
    #: the name of the shape's parameterisation in `renderer.uv_maps` (None: per-vertex uv)
    uv_name = None

    def world_sphere(self, to_world):
        """(centre (3,), radius) in world space for a sphere shape, else None."""
        return None

    def object_to_world(self, to_world):
        """The matrix that places the shape's object space (where `uv_maps` apply)."""
        return to_world

    def triangles(self, props, to_world, flip: bool, what: str):
        """World-space (vertices (V, 3), faces (F, 3), normals (V, 3) or None)."""
        return geo.place(*type(self).object_triangles(), to_world, flip)

    def check(self, v, f, what: str) -> None:
        """Refuse the placed triangles unless finite and of positive area (`check_mesh`)."""
        geo.check_mesh(v, f, what)

"""Mitsuba's `rectangle`."""
from __future__ import annotations

from ..registry import register
from . import geometry as geo
from .base import Shape


@register("shape", "rectangle")
class Rectangle(Shape):
    """The square [-1, 1]² in the plane z = 0, front normal +z (area 4), placed by to_world.

    Parameters:
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the back becomes the front
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    object_triangles = staticmethod(geo.rectangle)
    uv_name = "rectangle"
    #: not `analytic`: Mitsuba 3.9 makes it a mesh of these two triangles (measured:
    #: `is_mesh()`, prim_index 0 and 1)

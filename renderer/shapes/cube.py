"""Mitsuba's `cube`."""
from __future__ import annotations

from ..registry import register
from . import geometry as geo
from .base import Shape


@register("shape", "cube")
class Cube(Shape):
    """The cube [-1, 1]³ with outward normals (6 faces of 2 triangles, area 24).

    Parameters:
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the inside becomes the front
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    object_triangles = staticmethod(geo.cube)
    uv_name = "cube"

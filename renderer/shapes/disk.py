"""Mitsuba's `disk`, tessellated (see `geometry.py` for the accuracy)."""
from __future__ import annotations

from ..registry import register
from ..scene.properties import located
from . import geometry as geo
from .base import Shape


@register("shape", "disk")
class Disk(Shape):
    """The unit disk in z = 0, front normal +z (area π), as a fan of triangles.

    Difference from Mitsuba: tessellated, so its area is smaller by ≈ (2π/N)²/6 (1e-4 at the
    default 256 segments); `segments` is ours.

    Parameters:
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the back becomes the front
    - segments (integer, 256): triangles in the fan
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    uv_name = "disk"
    #: Mitsuba intersects it exactly (one primitive: its AOV prim_index is 0)
    analytic = True

    def __init__(self, segments: int = geo.DISK_SEGMENTS):
        self.segments = segments

    @classmethod
    def read(cls, props):
        return cls(props.int("segments", geo.DISK_SEGMENTS))

    def triangles(self, props, to_world, flip, what):
        with located(props.at("segments")):
            mesh = geo.disk(self.segments)
        return geo.place(*mesh, to_world, flip)

"""Mitsuba's `sphere`, tessellated (see `geometry.py` for the accuracy)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene import transform as tf
from ..scene.properties import located
from . import geometry as geo
from .base import Shape


@register("shape", "sphere")
class Sphere(Shape):
    """A sphere of `radius` around `center`, outward normals, smooth shading.

    Placed as Mitsuba does: to_world · translate(center) · scale(radius). Differences from
    Mitsuba: tessellated (a latitude–longitude grid; relative area error 5e-4 at the default
    128 segments) and `segments` is ours; a to_world with non-uniform scale or shear is an
    error (Mitsuba silently ignores it).

    Parameters:
    - center (point, [0, 0, 0]): the centre in object space
    - radius (float, 1.0): the radius
    - to_world (transform, identity): object to world (a similarity)
    - flip_normals (boolean, false): the inside becomes the front
    - segments (integer, 128): longitudes (and half as many latitude bands)
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    uv_name = "sphere"
    #: Mitsuba intersects it exactly (one primitive: its AOV prim_index is 0)
    analytic = True

    def object_to_world(self, to_world):
        return to_world @ tf.translate(self.center) @ tf.scale(self.radius)

    def world_sphere(self, to_world):
        # a similarity: every column of the linear part has the length of the world radius
        m = self.object_to_world(to_world)
        return m[:3, 3].astype(np.float64), float(np.linalg.norm(m[:3, 0]))

    def __init__(self, center=(0.0, 0.0, 0.0), radius: float = 1.0,
                 segments: int = geo.SPHERE_SEGMENTS):
        self.center = np.asarray(center, np.float64)
        self.radius, self.segments = float(radius), segments

    @classmethod
    def read(cls, props):
        return cls(props.point("center", np.zeros(3)), props.float("radius", 1.0, positive=True),
                   props.int("segments", geo.SPHERE_SEGMENTS))

    def triangles(self, props, to_world, flip, what):
        with located(props.at("segments")):
            mesh = geo.sphere(self.segments)
        to_world = self.object_to_world(to_world)
        if not tf.is_similarity(to_world):
            raise props.at("to_world").error(
                f"the to_world of {what} has non-uniform scaling or shear, which a sphere does "
                "not support (Mitsuba ignores it); use an obj or ply mesh")
        return geo.place(*mesh, to_world, flip)

"""Mitsuba's `cylinder`, tessellated: an open tube (no caps) between two points."""
from __future__ import annotations

import numpy as np

from ..frame import coordinate_system
from ..registry import register
from ..scene import transform as tf
from ..scene.properties import located
from . import geometry as geo
from .base import Shape

CYLINDER_SEGMENTS = 256


def tube(segments: int = CYLINDER_SEGMENTS):
    """The unit tube x² + y² = 1, 0 ≤ z ≤ 1, outward normals: `segments` quads of 2 triangles.

    The polygon is inscribed, so the lateral area is smaller by sin(π/N)/(π/N), a relative
    error of ≈ (π/N)²/6: 2.5e-5 for N = 256.
    """
    n = geo._check_segments(segments, 4, 8)
    c, s = geo._circle(n)
    ring = np.stack([c, s, np.zeros(n)], 1)
    v = np.concatenate([ring, ring + [0.0, 0.0, 1.0]])
    k = np.arange(n)
    kn = (k + 1) % n
    # counter-clockwise seen from outside: bottom k, bottom k+1, top k+1 and bottom k, top k+1, top k
    f = np.concatenate([np.stack([k, kn, n + kn], 1), np.stack([k, n + kn, n + k], 1)])
    normals = np.concatenate([ring, ring])
    return v, f.astype(np.int64), normals


@register("shape", "cylinder")
class Cylinder(Shape):
    """A cylinder of `radius` around the segment p0 → p1, open at both ends, smooth shading.

    Placed as Mitsuba places it: to_world · translate(p0) · frame(p1 − p0) · scale(r, r, |p1 − p0|).
    Differences from Mitsuba: tessellated (relative area error 2.5e-5 at the default 256
    segments; `segments` is ours); Mitsuba intersects it analytically.

    Parameters:
    - p0 (point, [0, 0, 0]): centre of the bottom rim
    - p1 (point, [0, 0, 1]): centre of the top rim
    - radius (float, 1.0): the radius
    - to_world (transform, identity): object to world
    - flip_normals (boolean, false): the inside becomes the front
    - segments (integer, 256): quads around the tube
    - bsdf (nested bsdf, diffuse 0.5): its material
    - emitter (nested emitter): an area emitter
    - interior (nested medium, vacuum): the participating medium behind the front faces
    - exterior (nested medium, vacuum): the participating medium in front of them
    """

    def __init__(self, p0=(0.0, 0.0, 0.0), p1=(0.0, 0.0, 1.0), radius: float = 1.0,
                 segments: int = CYLINDER_SEGMENTS):
        self.p0, self.p1 = np.asarray(p0, np.float64), np.asarray(p1, np.float64)
        self.radius, self.segments = float(radius), segments

    @classmethod
    def read(cls, props):
        shape = cls(props.point("p0", np.zeros(3)), props.point("p1", np.array([0.0, 0.0, 1.0])),
                    props.float("radius", 1.0, positive=True),
                    props.int("segments", CYLINDER_SEGMENTS))
        if not np.linalg.norm(shape.p1 - shape.p0) > 0:
            raise props.where.error("a cylinder needs p0 and p1 apart")
        return shape

    uv_name = "cylinder"
    #: Mitsuba intersects it exactly (one primitive: its AOV prim_index is 0)
    analytic = True

    def object_to_world(self, to_world):
        """to_world · translate(p0) · frame(p1 − p0) · scale(r, r, |p1 − p0|): the unit tube's
        object space, where Mitsuba's u = φ/2π, v = z apply."""
        axis = self.p1 - self.p0
        length = float(np.linalg.norm(axis))
        z = axis / length
        x, y = (np.asarray(a, np.float64).reshape(3)
                for a in coordinate_system(z.reshape(3, 1)))
        frame = np.eye(4)
        frame[:3, 0], frame[:3, 1], frame[:3, 2] = x, y, z
        return to_world @ tf.translate(self.p0) @ frame @ tf.scale([self.radius, self.radius, length])

    def triangles(self, props, to_world, flip, what):
        with located(props.at("segments")):
            mesh = tube(self.segments)
        return geo.place(*mesh, self.object_to_world(to_world), flip)

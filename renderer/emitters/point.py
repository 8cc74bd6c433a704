"""Mitsuba's `point` light (chapter 9: a light NEE can sample, never hit)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb
from .base import Emitter, EmitterFlags, EmitterRay, delta_position_sample


@register("emitter", "point")
class PointLight(Emitter):
    """Mitsuba's `point`: intensity I (W/sr) at a position; irradiance I·cos θ / r².

    Parameters:
    - position (point, [0, 0, 0]): where the light is (or give to_world, not both)
    - to_world (transform): its translation places the light
    - intensity (color, 1.0): I in W/sr
    """

    flags = EmitterFlags.DELTA_POSITION

    def __init__(self, position, intensity):
        self.position = np.asarray(position, np.float64).reshape(3)
        self.intensity = np.asarray(intensity, np.float32).reshape(3)

    def __repr__(self):
        return f"PointLight(position={self.position.tolist()}, intensity={self.intensity.tolist()})"

    @classmethod
    def from_props(cls, props):
        if props.has("position") and props.has("to_world"):
            raise props.where.error("a point light takes 'position' or 'to_world', not both")
        if props.has("to_world"):
            position = props.matrix("to_world")[:3, 3]
        else:
            position = props.point("position", np.zeros(3))
        return cls(position, props.color("intensity", 1.0, mode="emission"))

    def sample_direction(self, x, u):
        """The direction to the light: weight I / r², no density (a delta in position)."""
        return delta_position_sample(x, self.position, self.intensity)

    def power(self):
        return 4 * np.pi * self.intensity

    def sample_ray(self, u_pos, u_dir):
        """From the light's position, a direction uniform on the sphere: weight I / (1/4π)."""
        from ..sampling import uniform_sphere

        d, pdf = uniform_sphere(u_dir)
        m = d.shape[1]
        origin = np.broadcast_to(self.position.astype(np.float32)[:, None], (3, m)).copy()
        return EmitterRay(origin, d, (self.intensity[:, None] / pdf).astype(np.float32))

    def to_mitsuba(self) -> dict:
        return {"type": "point", "position": [float(x) for x in self.position],
                "intensity": rgb(self.intensity)}

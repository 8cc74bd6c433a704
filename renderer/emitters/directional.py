"""Mitsuba's `directional` emitter: light from infinitely far away, all along one direction."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb
from .base import DirectionSample, Emitter, EmitterFlags, EmitterRay, rays_from_outside


@register("emitter", "directional")
class DirectionalEmitter(Emitter):
    """Parallel light travelling along `direction`, delivering irradiance E (W/m²) to a surface
    facing it: a delta in direction, found only by sampling it (next-event estimation).

    A diffuse surface of albedo ρ with normal n lit by it has L = ρ/π · E · max(0, n·(−direction)).
    Its power is taken as E over the disk of the scene's bounding sphere, π r² E.

    Parameters:
    - direction (vector): where the light travels (not with to_world)
    - to_world (transform): the light travels along its +z (default: direction (0, 0, 1))
    - irradiance (color, 1.0): E in W/m², measured on a plane facing the light
    """

    flags = EmitterFlags.DELTA_DIRECTION
    scene_radius = 1.0
    scene_center = np.zeros(3)

    def __init__(self, direction, irradiance=1.0):
        d = np.asarray(direction, np.float64).reshape(3)
        self.direction = d / np.linalg.norm(d)
        self.irradiance = np.broadcast_to(np.asarray(irradiance, np.float32), (3,)).copy()

    def __repr__(self):
        return (f"DirectionalEmitter(direction={self.direction.tolist()}, "
                f"irradiance={self.irradiance.tolist()})")

    @classmethod
    def from_props(cls, props):
        if props.has("direction") and props.has("to_world"):
            raise props.where.error("a directional emitter takes 'direction' or 'to_world', "
                                    "not both")
        if props.has("to_world"):
            direction = props.matrix("to_world")[:3, 2]
        else:
            direction = props.point("direction", np.array([0.0, 0.0, 1.0]))
        if not np.linalg.norm(direction) > 0:
            raise props.where.error("the direction of a directional emitter must not be zero")
        return cls(direction, props.color("irradiance", 1.0, mode="emission"))

    def to_mitsuba(self) -> dict:
        return {"type": "directional", "direction": [float(x) for x in self.direction],
                "irradiance": rgb(self.irradiance)}

    def bind(self, scene, index):
        self.scene_radius = max(0.5 * float(np.linalg.norm(scene.bbox[1] - scene.bbox[0])), 1e-3)
        self.scene_center = 0.5 * (np.asarray(scene.bbox[0]) + np.asarray(scene.bbox[1]))

    def sample_direction(self, x, u):
        """Toward the light, −direction, at infinite distance: weight E, no density."""
        m = x.shape[1]
        wi = np.broadcast_to((-self.direction).astype(np.float32)[:, None], (3, m)).copy()
        weight = np.broadcast_to(self.irradiance[:, None], (3, m)).astype(np.float32)
        return DirectionSample(wi, np.full(m, np.inf, np.float32), weight,
                               np.zeros(m, np.float32), np.ones(m, bool))

    def power(self):
        return np.pi * self.scene_radius ** 2 * self.irradiance

    def sample_ray(self, u_pos, u_dir):
        """Along the light's direction, from a point uniform on the disk that covers the scene's
        bounding sphere: weight E / (1/(π r²))."""
        m = u_pos.shape[1]
        d = np.broadcast_to(self.direction.astype(np.float32)[:, None], (3, m)).copy()
        origin, p_area = rays_from_outside(self.scene_center, self.scene_radius, d, u_pos)
        return EmitterRay(origin, d, (self.irradiance[:, None] / p_area).astype(np.float32))

"""Mitsuba's `spot` light (chapter 9)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb, transform
from .base import Emitter, EmitterFlags, EmitterRay, delta_position_sample


@register("emitter", "spot")
class SpotLight(Emitter):
    """Mitsuba's `spot`: a point light whose intensity falls off with the angle to its axis.

    to_world: (4, 4), the light shines along its local +z. Intensity is full inside
    `beam_width` (degrees) and falls linearly in angle to 0 at `cutoff_angle` (default 20°,
    beam_width default ¾ of it), as Mitsuba's spot does. Difference from Mitsuba: no texture.

    Parameters:
    - to_world (transform): position and orientation; the light shines along its local +z
    - intensity (color, 1.0): I on the axis, in W/sr
    - cutoff_angle (float, 20): the angle in degrees where the intensity reaches 0
    - beam_width (float, ¾ cutoff_angle): the angle in degrees of full intensity
    """

    flags = EmitterFlags.DELTA_POSITION

    def __init__(self, to_world, intensity, cutoff_angle=20.0, beam_width=None):
        m = np.asarray(to_world, np.float64).reshape(4, 4)
        self.position = m[:3, 3].copy()
        axis = m[:3, 2]
        self.axis = axis / np.linalg.norm(axis)
        self.intensity = np.broadcast_to(np.asarray(intensity, np.float32), (3,)).copy()
        self.cutoff = np.radians(cutoff_angle)
        self.beam = np.radians(0.75 * cutoff_angle if beam_width is None else beam_width)

    def __repr__(self):
        return (f"SpotLight(position={self.position.tolist()}, intensity={self.intensity.tolist()}, "
                f"cutoff={np.degrees(self.cutoff):.4g}°)")

    @classmethod
    def from_props(cls, props):
        to_world = props.matrix("to_world")
        intensity = props.color("intensity", 1.0, mode="emission")
        cutoff = props.float("cutoff_angle", 20.0, positive=True)
        beam = props.float("beam_width", 0.75 * cutoff, nonnegative=True)
        if not (0 < cutoff < 180) or beam > cutoff:
            raise props.where.error(f"a spot light needs 0 < beam_width ≤ cutoff_angle < 180 "
                                    f"degrees, got beam_width {beam}, cutoff_angle {cutoff}")
        return cls(to_world, intensity, cutoff, beam)

    def to_mitsuba(self) -> dict:
        # the spot is symmetric about its axis: any frame with +z along the axis will do
        axis = np.asarray(self.axis, np.float64)
        helper = np.array([0.0, 0.0, 1.0]) if abs(axis[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        x = np.cross(helper, axis)
        x /= np.linalg.norm(x)
        y = np.cross(axis, x)
        m = np.eye(4)
        m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, axis, self.position
        return {"type": "spot", "intensity": rgb(self.intensity),
                "cutoff_angle": float(np.degrees(self.cutoff)),
                "beam_width": float(np.degrees(self.beam)), "to_world": transform(m)}

    def sample_direction(self, x, u):
        """The direction to the light: weight I·falloff / r², no density (a delta in position)."""
        return delta_position_sample(x, self.position, self.intensity, self.falloff)

    def power(self):
        # full intensity inside the beam, a ramp to the cutoff: about the cone of their mean angle
        return 2 * np.pi * (1 - np.cos(0.5 * (self.cutoff + self.beam))) * self.intensity

    def sample_ray(self, u_pos, u_dir):
        """From the light's position, a direction uniform in the cone of the cutoff angle
        (density 1/(2π(1 − cos θ_cutoff)) per steradian): weight I·falloff / that density."""
        from ..frame import coordinate_system, to_world
        from ..sampling import uniform_cone

        local, pdf = uniform_cone(u_dir, np.cos(self.cutoff))
        m = local.shape[1]
        axis = np.broadcast_to(self.axis.astype(np.float32)[:, None], (3, m))
        s, t = coordinate_system(axis)
        d = to_world(local, s, t, axis).astype(np.float32)
        origin = np.broadcast_to(self.position.astype(np.float32)[:, None], (3, m)).copy()
        weight = self.intensity[:, None] * (self.falloff(d) / pdf)
        return EmitterRay(origin, d, weight.astype(np.float32))

    def falloff(self, directions: np.ndarray) -> np.ndarray:
        """Angular factor in [0, 1] toward world directions (3, n) leaving the light: (n,)."""
        cos = np.clip((self.axis[:, None] * directions).sum(0), -1, 1)
        angle = np.arccos(cos)
        ramp = (self.cutoff - angle) / max(self.cutoff - self.beam, 1e-12)
        return np.clip(np.where(angle <= self.beam, 1.0, ramp), 0, 1).astype(np.float32)

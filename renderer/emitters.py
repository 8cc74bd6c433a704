"""Light sources (chapter 4: the L_e term; chapter 9: lights that NEE can sample).

Radiance and intensity are linear RGB `(3,)` float32 in W/(m²·sr) and W/sr.
"""
from __future__ import annotations

import numpy as np


class AreaEmitter:
    """Mitsuba's `area`: a Lambertian emitter attached to a shape.

    It emits the constant radiance L_e from the front face only (the side the shading normal points
    to), as Mitsuba does. Its power is Φ = π·A·L_e (see `renderer.radiometry`).
    """

    def __init__(self, radiance):
        self.radiance = np.asarray(radiance, np.float32).reshape(3)

    def __repr__(self):
        return f"AreaEmitter(radiance={self.radiance.tolist()})"

    def eval(self, cos_theta_o: np.ndarray) -> np.ndarray:
        """L_e toward directions with cosine `cos_theta_o` (n,) to the normal: `(3, n)`."""
        # BEGIN EXERCISE ch04.emission
        # one-sided: only directions on the side the normal points to see the emission
        front = cos_theta_o > 0
        return np.where(front, self.radiance[:, None], np.float32(0)).astype(np.float32)
        # END EXERCISE


class ConstantEmitter:
    """Mitsuba's `constant`: an environment of uniform radiance surrounding the scene."""

    def __init__(self, radiance=1.0):
        self.radiance = np.broadcast_to(np.asarray(radiance, np.float32), (3,)).copy()

    def __repr__(self):
        return f"ConstantEmitter(radiance={self.radiance.tolist()})"

    def eval(self, directions: np.ndarray) -> np.ndarray:
        """L_i from the sky along escaping rays `directions` (3, n): `(3, n)`."""
        return np.broadcast_to(self.radiance[:, None], (3, directions.shape[1])).astype(np.float32)


class PointLight:
    """Mitsuba's `point`: intensity I (W/sr) at a position; irradiance I·cos θ / r²."""

    def __init__(self, position, intensity):
        self.position = np.asarray(position, np.float64).reshape(3)
        self.intensity = np.asarray(intensity, np.float32).reshape(3)

    def __repr__(self):
        return f"PointLight(position={self.position.tolist()}, intensity={self.intensity.tolist()})"


class SpotLight:
    """Mitsuba's `spot`: a point light whose intensity falls off with the angle to its axis.

    to_world: (4, 4), the light shines along its local +z. Intensity is full inside
    `beam_width` (degrees) and falls linearly in angle to 0 at `cutoff_angle` (default 20°,
    beam_width default ¾ of it), as Mitsuba's spot does.
    """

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

    def falloff(self, directions: np.ndarray) -> np.ndarray:
        """Angular factor in [0, 1] toward world directions (3, n) leaving the light: (n,)."""
        cos = np.clip((self.axis[:, None] * directions).sum(0), -1, 1)
        angle = np.arccos(cos)
        ramp = (self.cutoff - angle) / max(self.cutoff - self.beam, 1e-12)
        return np.clip(np.where(angle <= self.beam, 1.0, ramp), 0, 1).astype(np.float32)

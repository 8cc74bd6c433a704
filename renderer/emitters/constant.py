"""Mitsuba's `constant` emitter: a uniform environment (chapter 4)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..sampling import uniform_sphere
from ..scene.export import rgb
from .base import DirectionSample, Emitter, EmitterFlags, environment_ray


@register("emitter", "constant")
class ConstantEmitter(Emitter):
    """Mitsuba's `constant`: an environment of uniform radiance surrounding the scene.

    At most one environment emitter per scene, as in Mitsuba. Sampled uniformly on the sphere
    (density 1/(4π) per steradian); its power is taken as what it delivers to the scene's
    bounding sphere of radius r: π·L over the area 4π r².

    Parameters:
    - radiance (color, 1.0): L in W/(m²·sr) arriving from every direction
    """

    flags = EmitterFlags.INFINITE
    #: the scene keeps it as its `environment` (at most one)
    is_environment = True
    #: radius of the scene's bounding sphere (set by `bind`)
    scene_radius = 1.0
    scene_center = np.zeros(3)

    def __init__(self, radiance=1.0):
        self.radiance = np.broadcast_to(np.asarray(radiance, np.float32), (3,)).copy()

    def __repr__(self):
        return f"ConstantEmitter(radiance={self.radiance.tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.color("radiance", 1.0, mode="emission"))

    def to_mitsuba(self) -> dict:
        return {"type": "constant", "radiance": rgb(self.radiance)}

    def bind(self, scene, index):
        self.scene_radius = max(0.5 * float(np.linalg.norm(scene.bbox[1] - scene.bbox[0])), 1e-3)
        self.scene_center = 0.5 * (np.asarray(scene.bbox[0]) + np.asarray(scene.bbox[1]))

    def eval(self, directions: np.ndarray, n=None, at=None) -> np.ndarray:
        """L_i from the sky along escaping rays `directions` (3, n): `(3, n)`."""
        return np.broadcast_to(self.radiance[:, None], (3, directions.shape[1])).astype(np.float32)

    def sample_direction(self, x, u):
        w, pdf = uniform_sphere(u)
        m = x.shape[1]
        return DirectionSample(w, np.full(m, np.inf, np.float32), self.eval(w) / pdf, pdf,
                               np.zeros(m, bool))

    def pdf_direction(self, wi, distance=None, n_y=None, at=None):
        return np.full(wi.shape[1], 1 / (4 * np.pi), np.float32)

    def sample_ray(self, u_pos, u_dir):
        return environment_ray(self, u_pos, u_dir)

    def power(self):
        r = self.scene_radius
        return np.pi * self.radiance * 4 * np.pi * r * r

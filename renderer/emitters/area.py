"""Mitsuba's `area` emitter (chapter 4: the L_e term).

Radiance is linear RGB `(3,)` float32 in W/(m²·sr).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb


@register("emitter", "area")
class AreaEmitter:
    """Mitsuba's `area`: a Lambertian emitter attached to a shape.

    It emits the constant radiance L_e from the front face only (the side the shading normal points
    to), as Mitsuba does. Its power is Φ = π·A·L_e (see `renderer.radiometry`). It must stand
    inside a shape (the loader refuses it at the top level).

    Parameters:
    - radiance (color, 1.0): L_e in W/(m²·sr); a constant (textures are not supported yet)
    """

    #: attached to a shape, not a light of its own in the scene's list
    attached_to_shape = True

    def __init__(self, radiance):
        self.radiance = np.asarray(radiance, np.float32).reshape(3)

    def __repr__(self):
        return f"AreaEmitter(radiance={self.radiance.tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.color("radiance", 1.0))

    def to_mitsuba(self) -> dict:
        return {"type": "area", "radiance": rgb(self.radiance)}

    def eval(self, cos_theta_o: np.ndarray) -> np.ndarray:
        """L_e toward directions with cosine `cos_theta_o` (n,) to the normal: `(3, n)`."""
        # BEGIN EXERCISE ch04.emission
        # one-sided: only directions on the side the normal points to see the emission
        front = cos_theta_o > 0
        return np.where(front, self.radiance[:, None], np.float32(0)).astype(np.float32)
        # END EXERCISE

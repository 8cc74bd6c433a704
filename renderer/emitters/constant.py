"""Mitsuba's `constant` emitter: a uniform environment (chapter 4)."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb


@register("emitter", "constant")
class ConstantEmitter:
    """Mitsuba's `constant`: an environment of uniform radiance surrounding the scene.

    At most one environment emitter per scene, as in Mitsuba.

    Parameters:
    - radiance (color, 1.0): L in W/(m²·sr) arriving from every direction
    """

    #: the scene keeps it as its `environment` (at most one)
    is_environment = True

    def __init__(self, radiance=1.0):
        self.radiance = np.broadcast_to(np.asarray(radiance, np.float32), (3,)).copy()

    def __repr__(self):
        return f"ConstantEmitter(radiance={self.radiance.tolist()})"

    @classmethod
    def from_props(cls, props):
        return cls(props.color("radiance", 1.0))

    def to_mitsuba(self) -> dict:
        return {"type": "constant", "radiance": rgb(self.radiance)}

    def eval(self, directions: np.ndarray) -> np.ndarray:
        """L_i from the sky along escaping rays `directions` (3, n): `(3, n)`."""
        return np.broadcast_to(self.radiance[:, None], (3, directions.shape[1])).astype(np.float32)

"""Mitsuba's `constvolume`: the same value everywhere."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import Volume


@register("volume", "constvolume")
class ConstVolume(Volume):
    """Mitsuba's `constvolume`: one value everywhere in space.

    Parameters:
    - value (color, 1): the value, a float or an rgb
    """

    @classmethod
    def from_props(cls, props):
        value = props.raw("value")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return cls(float(value))
        return cls(props.color("value", 1.0))

    def __init__(self, value=1.0):
        v = np.asarray(value, np.float32).reshape(-1)
        if v.size not in (1, 3) or not np.all(np.isfinite(v)):
            raise ValueError(f"a constvolume value must be a finite float or rgb, got {value!r}")
        self.value = v
        self.channels = v.size

    def __repr__(self):
        return f"ConstVolume({self.value.tolist()})"

    def eval(self, p):
        return np.broadcast_to(self.value[:, None], (self.channels, np.asarray(p).shape[1])).astype(np.float32)

    def max(self):
        return float(self.value.max())

    def to_mitsuba(self) -> dict:
        v = self.value
        return {"type": "constvolume", "value": float(v[0]) if v.size == 1 else {"type": "rgb", "value": v.tolist()}}

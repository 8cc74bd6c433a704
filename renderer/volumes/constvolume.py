"""Mitsuba's `constvolume`: the same value everywhere in its unit cube."""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import Volume


@register("volume", "constvolume")
class ConstVolume(Volume):
    """Mitsuba's `constvolume`: one value, read anywhere, in a unit cube placed by to_world.

    `eval` gives the value at every point, but a heterogeneous medium exists only inside its
    σ_t volume's cube, as in Mitsuba 3: a constant σ_t (a float or rgb, which the medium wraps
    in a constvolume) fills [0, 1]³ unless to_world moves it. (For a constant medium filling
    its whole shape, use `homogeneous`.)

    Parameters:
    - value (color, 1): the value, a float or an rgb
    - to_world (transform, identity): where the unit cube goes
    """

    @classmethod
    def from_props(cls, props):
        value = props.raw("value")
        to_world = props.matrix("to_world")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return cls(float(value), to_world)
        return cls(props.color("value", 1.0), to_world)

    def __init__(self, value=1.0, to_world=None):
        v = np.asarray(value, np.float32).reshape(-1)
        if v.size not in (1, 3) or not np.all(np.isfinite(v)):
            raise ValueError(f"a constvolume value must be a finite float or rgb, got {value!r}")
        self.value = v
        self.channels = v.size
        self.place(to_world)

    def __repr__(self):
        return f"ConstVolume({self.value.tolist()})"

    def eval(self, p):
        return np.broadcast_to(self.value[:, None], (self.channels, np.asarray(p).shape[1])).astype(np.float32)

    def max(self):
        return float(self.value.max())

    def to_mitsuba(self) -> dict:
        from ..scene.export import transform
        v = self.value
        return {"type": "constvolume", "value": float(v[0]) if v.size == 1 else {"type": "rgb", "value": v.tolist()},
                "to_world": transform(self.to_world)}

"""Values in the form Mitsuba's `load_dict` takes them, for the plugins' `to_mitsuba()`.

`rgb` needs nothing; `transform` imports Mitsuba (only reference builds call it, after the
variant is chosen).
"""
from __future__ import annotations

import numpy as np

__all__ = ["rgb", "transform"]


def rgb(value) -> dict:
    """An rgb triple (or one number) as {'type': 'rgb', 'value': [r, g, b]}."""
    v = np.broadcast_to(np.asarray(value, np.float64).reshape(-1), (3,))
    return {"type": "rgb", "value": [float(x) for x in v]}


def transform(matrix):
    """A 4×4 matrix as Mitsuba's ScalarTransform4f."""
    import mitsuba as mi

    return mi.ScalarTransform4f(np.asarray(matrix, np.float64).reshape(4, 4).tolist())

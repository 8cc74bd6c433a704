"""The position of a point inside its stratum: uniform from a hash, or the centre."""
from __future__ import annotations

import numpy as np

from .hashing import U32, mix32_inplace, to_unit_float


def jitter(on: bool, key: np.ndarray, j: np.ndarray, axis: int) -> np.ndarray:
    """(m,) float32 in [0, 1): a hash of (key, point j, axis) when `on`, else 0.5."""
    if not on:
        return np.full(np.shape(j), np.float32(0.5))
    h = j * U32(0x9E3779B1)
    h += U32(0x68E31DA4 * (axis + 1) & 0xFFFFFFFF)
    h ^= key
    return to_unit_float(mix32_inplace(h))

"""The interface of a volume: values at world points, their maximum, and where they live."""
from __future__ import annotations

import numpy as np


class Volume:
    """Base class. `channels` is 1 or 3; `eval(p)` returns (channels, n) float32 at points p (3, n)."""

    channels = 1

    def eval(self, p: np.ndarray) -> np.ndarray:
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def max(self) -> float:
        """The largest value over the whole volume (all channels): a majorant for tracking."""
        raise NotImplementedError(f"{type(self).__name__}.max")

    def ray_interval(self, o: np.ndarray, d: np.ndarray):
        """(t_enter (n,), t_exit (n,)) of the rays (3, n) through the region where the volume
        is defined (its bounding box); t_enter > t_exit where a ray misses it."""
        n = o.shape[1]
        return np.zeros(n, np.float32), np.full(n, np.inf, np.float32)

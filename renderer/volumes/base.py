"""The interface of a volume: values at world points, their maximum, and where they live.

Every volume of Mitsuba's lives in the unit cube [0, 1]³ of its local space, placed in the world
by `to_world`; a heterogeneous medium exists only inside its σ_t volume's cube (Mitsuba 3 clips
its rays to that bounding box, even for a `constvolume`).
"""
from __future__ import annotations

import numpy as np


class Volume:
    """Base class. `channels` is 1 or 3; `eval(p)` returns (channels, n) float32 at points p (3, n)."""

    channels = 1
    to_world = np.eye(4)
    to_local = np.eye(4)

    def eval(self, p: np.ndarray) -> np.ndarray:
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def max(self) -> float:
        """The largest value over the whole volume (all channels): a majorant for tracking."""
        raise NotImplementedError(f"{type(self).__name__}.max")

    def place(self, to_world) -> None:
        """Put the unit cube where `to_world` (4, 4) or None (the identity) says."""
        self.to_world = np.eye(4) if to_world is None else np.asarray(to_world, np.float64).reshape(4, 4)
        self.to_local = np.linalg.inv(self.to_world)

    def local(self, p: np.ndarray) -> np.ndarray:
        """World points (3, n) in the unit cube's coordinates (3, n) float64."""
        p = np.asarray(p, np.float64)
        return self.to_local[:3, :3] @ p + self.to_local[:3, 3:4]

    def ray_interval(self, o: np.ndarray, d: np.ndarray):
        """(t_enter (n,), t_exit (n,)) of the rays (3, n) through the volume's unit cube, by the
        slab test in local space (t in world units: the local direction is not normalised, so t
        is shared); t_enter > t_exit where a ray misses it."""
        ol = self.local(o)
        dl = self.to_local[:3, :3] @ np.asarray(d, np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / dl
            t0 = (0.0 - ol) * inv
            t1 = (1.0 - ol) * inv
        near = np.nanmax(np.minimum(t0, t1), axis=0)
        far = np.nanmin(np.maximum(t0, t1), axis=0)
        return np.maximum(near, 0).astype(np.float32), far.astype(np.float32)

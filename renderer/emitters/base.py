"""The interface every emitter implements, in world space on `(3, m)` batches.

- `eval(d, n)`: the radiance L_e (3, m) arriving along rays with directions `d` (3, m), unit,
  from the viewer toward the emitter, that found the emitter: on a surface with shading
  normal `n` (area emitters), or escaping the scene (`n` is None: environment emitters).
- `sample_direction(x, u) -> DirectionSample`: a direction from reference points `x` (3, m)
  toward the emitter for uniform numbers `u` (2, m), with the distance to the sampled point,
  the arriving L_e divided by the density, and the density **per steradian** at x (0 for
  delta emitters, whose `is_delta` is set: their weight is I/r², with no density to divide);
  for the shadow ray also the sampled point, its geometric normal and its float32 error bound
  (zeros where the point is exact or at infinity).
- `pdf_direction(wi, distance, n_y)`: the density per steradian with which `sample_direction`
  would choose the direction `wi` (3, m) hitting the emitter at `distance` (m,) where its normal
  is `n_y` (3, m) (None for infinite emitters); 0 for delta emitters.
- `power()`: the emitted power Φ as rgb (3,) in W (what "power" light selection uses).
- `flags`: `EmitterFlags` (delta position or direction, surface, infinite).
- `batch_key()` / `gather(emitters, which)`: emitters of one kind are served in one call with
  per-ray parameters, as BSDFs are (see `renderer.integrators.dispatch`).

Emitters that depend on the scene (an area emitter needs its triangles, an environment the
scene's size) are bound to it by `bind(scene, index)` when the scene is built.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np


class EmitterFlags(enum.Flag):
    NONE = 0
    DELTA_POSITION = enum.auto()      # a point light: found only by sampling it
    DELTA_DIRECTION = enum.auto()     # a directional light
    SURFACE = enum.auto()             # attached to a shape: found by rays hitting it
    INFINITE = enum.auto()            # surrounds the scene: found by rays escaping it
    DELTA = DELTA_POSITION | DELTA_DIRECTION


@dataclass
class DirectionSample:
    """Directions toward an emitter from m reference points.

    wi: (3, m) unit, world space; distance: (m,) to the sampled point (inf for infinite
    emitters); weight: (3, m) the arriving L_e divided by pdf (for delta emitters the arriving
    intensity I/r²); pdf: (m,) per steradian (0 for delta emitters); is_delta: (m,) bool.
    point, ng, point_error: (3, m) the sampled position, the geometric normal there and the
    per-axis float32 error bound of the position (see `accel.shadow_rays`); zeros for exact
    positions (point lights) and for emitters at infinity.
    """

    wi: np.ndarray
    distance: np.ndarray
    weight: np.ndarray
    pdf: np.ndarray
    is_delta: np.ndarray
    point: np.ndarray | None = None
    ng: np.ndarray | None = None
    point_error: np.ndarray | None = None

    def __post_init__(self):
        m = self.wi.shape[1]
        for name in ("point", "ng", "point_error"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((3, m), np.float32))


class Emitter:
    """Base class of the emitters (see the module docstring for the interface)."""

    flags = EmitterFlags.NONE

    def bind(self, scene, index: int) -> None:
        """Learn what the emitter needs from the built scene (its index among scene.emitters)."""

    def eval(self, d: np.ndarray, n: np.ndarray | None = None) -> np.ndarray:
        return np.zeros((3, d.shape[1]), np.float32)

    def sample_direction(self, x: np.ndarray, u: np.ndarray) -> DirectionSample:
        raise NotImplementedError(f"{type(self).__name__}.sample_direction")

    def pdf_direction(self, wi, distance, n_y) -> np.ndarray:
        return np.zeros(wi.shape[1], np.float32)

    def power(self) -> np.ndarray:
        raise NotImplementedError(f"{type(self).__name__}.power")

    @property
    def is_delta(self) -> bool:
        return bool(self.flags & EmitterFlags.DELTA)

    def batch_key(self):
        """Emitters with the same non-None key can be served in one call (see `gather`)."""
        return None

    @staticmethod
    def gather(emitters, which: np.ndarray) -> "Emitter":
        raise NotImplementedError(f"{type(emitters[0]).__name__} cannot be gathered")


def delta_position_sample(x: np.ndarray, position: np.ndarray, intensity: np.ndarray,
                          falloff=None) -> DirectionSample:
    """The one direction from x (3, m) toward a point light: weight I·falloff / r², pdf 0."""
    to_light = position.reshape(3, -1) - x
    d2 = (to_light * to_light).sum(0)
    dist = np.sqrt(d2)
    wi = to_light / np.maximum(dist, 1e-30)
    I = intensity.reshape(3, -1)
    if falloff is not None:
        I = I * falloff(-wi)
    m = x.shape[1]
    weight = np.where(d2 > 0, I / np.maximum(d2, 1e-30), 0)
    point = np.broadcast_to(np.asarray(position, np.float32).reshape(3, 1), (3, m))
    return DirectionSample(wi.astype(np.float32), dist.astype(np.float32),
                           weight.astype(np.float32), np.zeros(m, np.float32), np.ones(m, bool),
                           point=point.copy())


def luminance(rgb) -> float:
    """The luminance (Rec. 709 weights) of a linear rgb triple."""
    return float(np.dot([0.2126, 0.7152, 0.0722], np.asarray(rgb, np.float64).reshape(3)))

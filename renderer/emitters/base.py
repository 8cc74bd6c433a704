"""The interface every emitter implements, in world space on `(3, m)` batches.

- `eval(d, n, at=None)`: the radiance L_e (3, m) arriving along rays with directions `d` (3, m),
  unit, from the viewer toward the emitter, that found the emitter: on a surface with shading
  normal `n` (area emitters), or escaping the scene (`n` is None: environment emitters). `at`
  (`SurfacePoints`): where on the surface the rays landed (triangle, uv, mesh attributes), for
  emitters whose radiance is a texture (flag SPATIALLY_VARYING); None otherwise.
- `sample_direction(x, u) -> DirectionSample`: a direction from reference points `x` (3, m)
  toward the emitter for uniform numbers `u` (2, m), with the distance to the sampled point,
  the arriving L_e divided by the density, and the density **per steradian** at x (0 for
  delta emitters, whose `is_delta` is set: their weight is I/r², with no density to divide);
  for the shadow ray also the sampled point, its geometric normal and its float32 error bound
  (zeros where the point is exact or at infinity), and for surface emitters the sampled point's
  `SurfacePoints` (`at`).
- `pdf_direction(wi, distance, n_y, at=None)`: the density per steradian with which
  `sample_direction` would choose the direction `wi` (3, m) hitting the emitter at `distance`
  (m,) where its normal is `n_y` (3, m) (None for infinite emitters) at the surface points `at`
  (what a textured area emitter's density depends on); 0 for delta emitters.
- `power()`: the emitted power Φ as rgb (3,) in W (what "power" light selection uses).
- `sample_ray(u_pos, u_dir) -> EmitterRay`: a ray leaving the emitter (a start point and a
  direction, each drawn from its own 2D numbers), weighted by L_e·|cos θ| over the density
  of the pair: where the particle tracer's light paths start. Emitters that cannot (none
  today) raise NotImplementedError, which the particle tracer turns into a one-line refusal.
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
    SPATIALLY_VARYING = enum.auto()   # L_e is a texture: eval needs the hit's uv (`SurfacePoints`)
    DELTA = DELTA_POSITION | DELTA_DIRECTION


@dataclass
class SurfacePoints:
    """Where m points lie on the scene's surfaces, as much as a texture lookup needs.

    prim: (m,) triangle ids; uv: (2, m) float32 texture coordinates (None when the scene builds
    none); attributes: the points' `MeshAttributes` (None when no mesh carries any). Textures
    read `uv` and `attributes` from it as from a BSDF's `HitAttributes`.
    """

    prim: np.ndarray
    uv: np.ndarray | None = None
    attributes: object | None = None

    def take(self, which) -> "SurfacePoints":
        """The points `which` (indices or a boolean mask)."""
        idx = np.flatnonzero(which) if np.asarray(which).dtype == bool else which
        return SurfacePoints(np.take(self.prim, idx),
                             None if self.uv is None else np.take(self.uv, idx, axis=1),
                             None if self.attributes is None else self.attributes.take(idx))


def surface_points(scene, prim: np.ndarray, b1: np.ndarray, b2: np.ndarray,
                   p: np.ndarray) -> SurfacePoints:
    """The `SurfacePoints` of points p (3, m) on triangles prim (m,) with barycentrics b1, b2
    (m,) (p = (1 − b1 − b2)·p0 + b1·p1 + b2·p2): their uv and mesh attributes, as a hit there
    would have them (see `interaction.surface_interaction`)."""
    if not getattr(scene, "needs_uv", False):
        return SurfacePoints(prim)
    from ..interaction import texture_coordinates
    from ..textures.mesh_attribute import MeshAttributes

    uv = texture_coordinates(scene, prim, b1, b2, p)
    attributes = None
    if getattr(scene, "mesh_attributes", None):
        attributes = MeshAttributes(scene.mesh_attributes, prim,
                                    np.stack([b1, b2]).astype(np.float32))
    return SurfacePoints(prim, uv, attributes)


@dataclass
class DirectionSample:
    """Directions toward an emitter from m reference points.

    wi: (3, m) unit, world space; distance: (m,) to the sampled point (inf for infinite
    emitters); weight: (3, m) the arriving L_e divided by pdf (for delta emitters the arriving
    intensity I/r²); pdf: (m,) per steradian (0 for delta emitters); is_delta: (m,) bool.
    point, ng, point_error: (3, m) the sampled position, the geometric normal there and the
    per-axis float32 error bound of the position (see `accel.shadow_rays`); zeros for exact
    positions (point lights) and for emitters at infinity. at: the sampled points'
    `SurfacePoints` (surface emitters only, else None).
    """

    wi: np.ndarray
    distance: np.ndarray
    weight: np.ndarray
    pdf: np.ndarray
    is_delta: np.ndarray
    point: np.ndarray | None = None
    ng: np.ndarray | None = None
    point_error: np.ndarray | None = None
    at: SurfacePoints | None = None

    def __post_init__(self):
        m = self.wi.shape[1]
        for name in ("point", "ng", "point_error"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((3, m), np.float32))


@dataclass
class EmitterRay:
    """Rays leaving m emitter points, where light paths start (the particle tracer).

    origin: (3, m) float32 the start; direction: (3, m) unit; weight: (3, m) the emitted
    radiance times |cos θ| at the start over the density of the (start, direction) pair, per
    unit area and per steradian (for a point light I/p_ω; for light from infinity L/p_ω over
    the density of the start on a disk facing the scene). ng, error: (3, m) the start's
    geometric normal and float32 error bound, for `accel.spawn_origin` (zeros for exact starts).
    """

    origin: np.ndarray
    direction: np.ndarray
    weight: np.ndarray
    ng: np.ndarray | None = None
    error: np.ndarray | None = None

    def __post_init__(self):
        m = self.origin.shape[1]
        for name in ("ng", "error"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((3, m), np.float32))


def rays_from_outside(center: np.ndarray, radius: float, direction: np.ndarray,
                      u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Starts (3, m) float32 of parallel rays along `direction` (3, m, unit) that cover the
    scene's bounding sphere (center (3,), radius): a point uniform on the disk of that radius
    facing the direction, moved back out of the sphere. Returns (starts, the disk's density
    per unit area (m,), 1/(π r²)): light arriving from infinity crosses the disk uniformly."""
    from ..frame import coordinate_system
    from ..sampling import uniform_disk

    s, t = coordinate_system(direction.astype(np.float32))
    p, _ = uniform_disk(u)
    r = np.float32(radius)
    c = np.asarray(center, np.float32).reshape(3, 1)
    starts = c - direction * r + (s * p[0] + t * p[1]) * r
    m = direction.shape[1]
    return starts.astype(np.float32), np.full(m, 1 / (np.pi * radius * radius), np.float32)


def environment_ray(emitter, u_pos: np.ndarray, u_dir: np.ndarray) -> EmitterRay:
    """A ray of light arriving from an environment emitter (constant, envmap): the direction
    from its own `sample_direction` (toward the sky, weight L/p_ω), travelling the other way,
    from a point uniform on the disk facing it that covers the scene's bounding sphere."""
    s = emitter.sample_direction(np.zeros((3, u_dir.shape[1]), np.float32), u_dir)
    d = (-s.wi).astype(np.float32)
    origin, p_area = rays_from_outside(emitter.scene_center, emitter.scene_radius, d, u_pos)
    return EmitterRay(origin, d, (s.weight / p_area).astype(np.float32))


class Emitter:
    """Base class of the emitters (see the module docstring for the interface)."""

    flags = EmitterFlags.NONE

    def bind(self, scene, index: int) -> None:
        """Learn what the emitter needs from the built scene (its index among scene.emitters)."""

    def eval(self, d: np.ndarray, n: np.ndarray | None = None, at=None) -> np.ndarray:
        return np.zeros((3, d.shape[1]), np.float32)

    def sample_direction(self, x: np.ndarray, u: np.ndarray) -> DirectionSample:
        raise NotImplementedError(f"{type(self).__name__}.sample_direction")

    def pdf_direction(self, wi, distance, n_y, at=None) -> np.ndarray:
        return np.zeros(wi.shape[1], np.float32)

    def power(self) -> np.ndarray:
        raise NotImplementedError(f"{type(self).__name__}.power")

    def sample_ray(self, u_pos: np.ndarray, u_dir: np.ndarray) -> EmitterRay:
        raise NotImplementedError(f"{type(self).__name__}.sample_ray")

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

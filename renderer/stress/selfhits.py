"""How often a ray leaving a surface hits that surface again, against the scene's size and
distance from the origin, for three ways of offsetting its origin.

Rays start on the inside walls of a closed furnace cube, cosine-distributed about the inward
normal. A ray leaving a flat wall of a cube seen from inside can only hit another wall, so a hit
on a triangle parallel to and facing the same way as the start (the same wall) is a
self-intersection, and a miss is a leak through the closed box. Rules compared:

- `error bound`: `spawn_origin` with the hit point's float32 error bound (what the renderer does);
- `scene epsilon`: one offset for the whole scene, 10⁻⁵ × the scene's extent including its
  distance from the origin (the rule the renderer used before);
- `none`: the origin left on the surface.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import load_dict
from ..accel import barycentric_error, spawn_origin
from ..sampling import cosine_hemisphere
from ..frame import to_world
from .cases import furnace_dict

RULES = ("error bound", "scene epsilon", "none")
#: the former relative offset, times the scene's extent
SCENE_EPSILON = 1e-5


@dataclass
class SelfHitRow:
    size: float
    center: tuple
    tilted: bool
    rule: str
    rays: int
    self_hits: int
    leaks: int
    offset_over_size: float

    def line(self) -> str:
        c = "origin" if not any(self.center) else f"({', '.join(f'{x:g}' for x in self.center)})"
        c += " tilted" * self.tilted
        return (f"{self.size:9.3g} {c:29s} {self.rule:14s} {self.rays:8d} {self.self_hits:9d} "
                f"{self.self_hits / self.rays:10.2e} {self.leaks:7d} {self.offset_over_size:12.3g}")


HEADER = (f"{'size':>9s} {'center':29s} {'rule':14s} {'rays':>8s} {'self-hits':>9s} "
          f"{'rate':>10s} {'leaks':>7s} {'offset/size':>12s}")


def measure(size: float, center=(0.0, 0.0, 0.0), rays: int = 20_000, seed: int = 3,
            rotation=None) -> list[SelfHitRow]:
    """One row per rule for the furnace of half-size `size` at `center`, rotated by
    `rotation` = (axis, degrees) when given."""
    scene = load_dict(furnace_dict(size, center, rotation)).build()
    rng = np.random.default_rng(seed)
    tri = rng.integers(0, scene.tri_p0.shape[1], rays)
    u = rng.random((2, rays))
    flip = u.sum(0) > 1                                   # uniform on the triangle
    u[:, flip] = 1 - u[:, flip]
    b1, b2 = u.astype(np.float32)
    take = lambda a: np.take(a, tri, axis=1)
    p0, e1, e2, ng = take(scene.tri_p0), take(scene.tri_e1), take(scene.tri_e2), take(scene.tri_ng)
    p = (p0 + e1 * b1 + e2 * b2).astype(np.float32)
    local, _ = cosine_hemisphere(rng.random((2, rays), np.float32))
    d = to_world(local, take(scene.tri_s), take(scene.tri_t), ng).astype(np.float32)
    lo, hi = scene.bbox
    extent = float(max(np.abs(np.concatenate([lo, hi])).max(), np.linalg.norm(hi - lo)))
    origins = {
        "error bound": spawn_origin(p, ng, d, barycentric_error(p0, e1, e2, b1, b2)),
        "scene epsilon": (p + ng * np.float32(SCENE_EPSILON * extent)).astype(np.float32),
        "none": p,
    }
    out = []
    for rule in RULES:
        o = origins[rule]
        hit = scene.accel.intersect(o, d)
        same_wall = np.zeros(rays, bool)
        on = np.flatnonzero(hit.valid)
        same_wall[on] = (np.take(scene.tri_ng, hit.prim[on], axis=1) * ng[:, on]).sum(0) > 0.9999
        offset = float(np.median(np.linalg.norm((o - p).astype(np.float64), axis=0)))
        out.append(SelfHitRow(size, tuple(center), rotation is not None, rule, rays, int(same_wall.sum()),
                              int((~hit.valid).sum()), offset / size))
    return out


#: the sizes, places and rotations of the table
TILT = ([1.0, 2.0, 3.0], 37.0)
PLACES = [(s, (0.0, 0.0, 0.0), None) for s in (1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6)] + \
         [(1e-4, (0.0, 0.0, 0.0), TILT), (1e4, (0.0, 0.0, 0.0), TILT),
          (1.0, (1e3, 0.0, 0.0), None), (1.0, (1e5, 0.0, 0.0), None),
          (1.0, (1e5, 1e5, 1e5), None), (1.0, (1e5, 1e5, 1e5), TILT)]


def table(rays: int = 20_000) -> list[SelfHitRow]:
    return [row for size, center, rotation in PLACES
            for row in measure(size, center, rays, rotation=rotation)]

"""Mitsuba's texture parameterisations of the built-in shapes, from object-space hit points.

Our built-in shapes are tessellated, but their UVs are computed from the hit point mapped back
to the shape's object space, so they are exact (no seam where the tessellation wraps around):

- sphere (unit, centred): u = atan2(y, x)/2π in [0, 1), v = θ/π with θ from +z;
- rectangle ([-1, 1]² in z = 0): u = (x + 1)/2, v = (y + 1)/2;
- disk (unit, z = 0): u = r, v = φ/2π in [0, 1);
- cylinder (unit radius, z from 0 to 1): u = φ/2π, v = z;
- cube ([-1, 1]³): per face, (u, v) of its two in-face coordinates as Mitsuba orders them:
  +Z ((y+1)/2, (x+1)/2), −Z ((1−y)/2, (x+1)/2), +X ((y+1)/2, (1−z)/2), −X ((y+1)/2, (z+1)/2),
  +Y ((1−x)/2, (1−z)/2), −Y ((z+1)/2, (x+1)/2).

Each function takes object-space points p (3, m) float64 and returns uv (2, m) float32.
"""
from __future__ import annotations

import numpy as np


def _frac_angle(y, x):
    return np.mod(np.arctan2(y, x) / (2 * np.pi), 1.0)


def sphere_uv(p: np.ndarray) -> np.ndarray:
    r = np.sqrt((p * p).sum(0))
    z = np.clip(p[2] / np.where(r > 0, r, 1.0), -1.0, 1.0)
    return np.stack([_frac_angle(p[1], p[0]), np.arccos(z) / np.pi]).astype(np.float32)


def rectangle_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([(p[0] + 1) / 2, (p[1] + 1) / 2]).astype(np.float32)


def disk_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([np.hypot(p[0], p[1]), _frac_angle(p[1], p[0])]).astype(np.float32)


def cylinder_uv(p: np.ndarray) -> np.ndarray:
    return np.stack([_frac_angle(p[1], p[0]), p[2]]).astype(np.float32)


def cube_uv(p: np.ndarray) -> np.ndarray:
    x, y, z = p
    # the face is the axis the point is farthest along
    axis = np.argmax(np.abs(p), axis=0)
    positive = np.take_along_axis(p, axis[None, :], 0)[0] > 0
    face_uv = {
        (2, True): ((y + 1) / 2, (x + 1) / 2), (2, False): ((1 - y) / 2, (x + 1) / 2),
        (0, True): ((y + 1) / 2, (1 - z) / 2), (0, False): ((y + 1) / 2, (z + 1) / 2),
        (1, True): ((1 - x) / 2, (1 - z) / 2), (1, False): ((z + 1) / 2, (x + 1) / 2),
    }
    uv = np.zeros((2, p.shape[1]))
    for (a, pos), (u, v) in face_uv.items():
        on = (axis == a) & (positive == pos)
        uv[0, on], uv[1, on] = u[on], v[on]
    return uv.astype(np.float32)


UV_MAPS = {"sphere": sphere_uv, "rectangle": rectangle_uv, "disk": disk_uv,
           "cylinder": cylinder_uv, "cube": cube_uv}

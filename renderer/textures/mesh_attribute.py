"""Mitsuba's `mesh_attribute` texture: a value stored on the mesh, per vertex or per face.

`name` is `vertex_NAME` (the three corners' values interpolated with the hit's barycentrics) or
`face_NAME` (the triangle's value), as the PLY reader names them (`shapes/ply_attributes.py`:
`vertex_color` from red/green/blue, ...); `scale` multiplies it. A one-channel attribute reads
as grey, three channels as rgb. Differences from Mitsuba: the scalar lookup of a three-channel
attribute is its luminance (Mitsuba refuses it); a mesh without the attribute reads 0 (Mitsuba
stops the render); no `mean` (Mitsuba has none either).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import LUMINANCE, Texture


class MeshAttributes:
    """The mesh attributes at n hits: the scene's corner tables, the triangles, the barycentrics."""

    def __init__(self, tables: dict, prim: np.ndarray, bary: np.ndarray):
        self.tables, self.prim, self.bary = tables, prim, bary

    def take(self, which) -> "MeshAttributes":
        return MeshAttributes(self.tables, self.prim[which], self.bary[:, which])

    def value(self, name: str) -> np.ndarray:
        """(C, n) float32: the attribute `name` at the hits."""
        if name not in self.tables:
            raise ValueError(f"mesh_attribute: no mesh of the scene has an attribute '{name}' "
                             f"(it has: {', '.join(sorted(self.tables)) or 'none'})")
        a0, a1, a2 = (np.take(t, self.prim, axis=1) for t in self.tables[name])
        u, v = self.bary
        return (a0 * (1 - u - v) + a1 * u + a2 * v).astype(np.float32)


@register("texture", "mesh_attribute")
class MeshAttribute(Texture):
    """A vertex or face attribute of the mesh that was hit.

    Parameters:
    - name (string): vertex_NAME or face_NAME
    - scale (float, 1.0): multiplies the value
    """

    def __init__(self, name: str, scale: float = 1.0):
        if not name.startswith(("vertex_", "face_")):
            raise ValueError(f"a mesh attribute's name starts with 'vertex_' or 'face_', got '{name}'")
        self.name, self.scale = name, float(scale)

    def __repr__(self):
        return f"MeshAttribute({self.name}, scale={self.scale})"

    @classmethod
    def from_props(cls, props):
        name = props.string("name")
        scale = props.float("scale", 1.0)
        if not name.startswith(("vertex_", "face_")):
            raise props.at("name").error(f"a mesh attribute's name starts with 'vertex_' or "
                                         f"'face_', got '{name}'")
        return cls(name, scale)

    def to_mitsuba(self) -> dict:
        return {"type": "mesh_attribute", "name": self.name, "scale": self.scale}

    def _values(self, at):
        attributes = getattr(at, "attributes", None)
        if attributes is None:
            raise ValueError(f"{self!r} needs the hit's mesh attributes (the scene's meshes carry none)")
        return attributes.value(self.name) * np.float32(self.scale)

    def eval(self, at):
        v = self._values(at)
        return np.repeat(v[:1], 3, axis=0) if v.shape[0] == 1 else v[:3]

    def eval_1(self, at):
        v = self._values(at)
        return v[0] if v.shape[0] == 1 else (LUMINANCE[:, None] * v[:3]).sum(0).astype(np.float32)

    def mean(self):
        raise ValueError("mesh_attribute has no mean value (a BSDF that needs one, as plastic's "
                         "lobe weights, cannot take it)")

    def max(self):
        return float("inf")

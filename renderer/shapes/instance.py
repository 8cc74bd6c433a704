"""Mitsuba's `instance`: a copy of a `shapegroup`'s shapes placed by its own to_world."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.scene import Mesh
from . import geometry as geo


@register("shape", "instance")
class Instance:
    """The shapes of one shapegroup, transformed by `to_world` on top of their own (positions
    by M, normals by (M⁻¹)ᵀ, a mirroring M re-winds the faces so that the front stays where
    the transformed normals point, as Mitsuba shades it). Each copy keeps the group's BSDFs
    and media. Difference from Mitsuba: the copies are flattened into our one triangle soup
    (memory grows with the instances; Mitsuba shares one BVH per group).

    Parameters:
    - shapegroup (nested shape): exactly one, usually a ref to a shapegroup
    - to_world (transform, identity): where this copy goes
    """

    def __init__(self, name: str, scene_meshes: list):
        self.name, self.scene_meshes = name, scene_meshes

    def __repr__(self):
        return f"Instance({self.name!r}, {len(self.scene_meshes)} shapes)"

    @classmethod
    def from_props(cls, props):
        from .shapegroup import ShapeGroup

        to_world = props.matrix("to_world")
        found = props.plugins(("shape",))
        groups = [(obj, via) for _, obj, via in found if isinstance(obj, ShapeGroup)]
        if len(found) != 1 or len(groups) != 1:
            where = found[1][2] if len(found) > 1 else props.where
            raise where.error("an instance takes exactly one shapegroup (a <ref> to one)")
        group = groups[0][0]
        name = props.ident or "instance"
        meshes = []
        token = object()                # what marks this copy's meshes as one shape
        for i, mesh in enumerate(group.meshes):
            v, f, n = geo.place(mesh.vertices, mesh.faces, mesh.normals, to_world, False)
            uv_map = None
            if mesh.uv_map is not None:
                # the parameterisation is evaluated in object space: undo this placement first
                fn, world_to_object, *rest = mesh.uv_map
                uv_map = (fn, world_to_object @ np.linalg.inv(to_world), *rest)
            meshes.append(Mesh(f"{name}.{mesh.name or i}", v, f, mesh.bsdf, n, None, uv=mesh.uv,
                               uv_map=uv_map, interior=mesh.interior, exterior=mesh.exterior,
                               attributes=mesh.attributes, analytic=mesh.analytic,
                               instance=token))
        return cls(name, meshes)

"""Mitsuba's `shapegroup`: shapes defined once, rendered only where an `instance` places them."""
from __future__ import annotations

from ..registry import register


@register("shape", "shapegroup")
class ShapeGroup:
    """A group of shapes that is not rendered by itself: each `instance` that references it
    (`<ref id=...>`) adds a copy of its shapes placed by the instance's to_world. As in Mitsuba
    3, a group holds plain shapes only: no emitters (area lights inside a group are refused),
    no nested groups or instances, no sensors.

    Parameters:
    - shape (nested shape): one or more, each with its own to_world, bsdf and media
    """

    #: what the scene renders of it: nothing (instances render copies)
    scene_meshes: list = []

    def __init__(self, name: str, meshes: list):
        self.name, self.meshes = name, list(meshes)

    def __repr__(self):
        return f"ShapeGroup({self.name!r}, {len(self.meshes)} shapes)"

    @classmethod
    def from_props(cls, props):
        meshes = []
        for obj, where, via, _ in props.objects(("shape",)):
            if obj["type"] in ("shapegroup", "instance"):
                raise via.error(f"a shapegroup cannot hold a {obj['type']} (Mitsuba refuses "
                                "nested groups and instances)")
            mesh = props.builder.build_object(obj, where, "shape")
            if mesh.emitter is not None:
                raise via.error("a shapegroup cannot hold emitters (Mitsuba refuses them); put "
                                "the emitting shape at the top level of the scene")
            meshes.append(mesh)
        if not meshes:
            raise props.where.error("the shapegroup holds no shapes")
        return cls(props.ident or "shapegroup", meshes)

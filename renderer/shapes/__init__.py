"""Shapes (kind "shape"), imported here to register them: rectangle, cube, disk, sphere,
cylinder, obj, ply, serialized, shapegroup and instance. Each builds a world-space triangle `Mesh`; `geometry.py` holds the
tessellations, the mesh file reader and the placing of a mesh in the world; `base.py` what
every shape reads.
"""
from .cube import Cube
from .cylinder import Cylinder
from .disk import Disk
from .instance import Instance
from .meshfile import ObjMesh, PlyMesh
from .rectangle import Rectangle
from .serialized import SerializedMesh
from .shapegroup import ShapeGroup
from .sphere import Sphere

__all__ = ["Cube", "Cylinder", "Disk", "Instance", "ObjMesh", "PlyMesh", "Rectangle",
           "SerializedMesh", "ShapeGroup", "Sphere"]

"""Shapes (kind "shape"), imported here to register them: rectangle, cube, disk, sphere, obj,
ply. Each builds a world-space triangle `Mesh`; `geometry.py` holds the tessellations, the mesh
file reader and the placing of a mesh in the world; `base.py` what every shape reads.
"""
from .cube import Cube
from .disk import Disk
from .meshfile import ObjMesh, PlyMesh
from .rectangle import Rectangle
from .sphere import Sphere

__all__ = ["Cube", "Disk", "ObjMesh", "PlyMesh", "Rectangle", "Sphere"]

"""Textures: values that vary over a surface, looked up at the hit's UV coordinates.

Every parameter Mitsuba accepts as a texture (a diffuse `reflectance`, a roughness `alpha`, a
`specular_reflectance`, an area emitter's `radiance`, ...) is a `Texture` here; a plain number
or rgb triple becomes a `ConstantTexture`, so BSDFs treat both the same way.

The registered plugins (kind "texture"), imported here: bitmap, checkerboard, mesh_attribute.
"""
from .base import ConstantTexture, Texture, as_texture, texture_to_mitsuba, LUMINANCE
from .bitmap import Bitmap
from .checkerboard import Checkerboard
from .mesh_attribute import MeshAttribute

__all__ = ["Texture", "ConstantTexture", "as_texture", "texture_to_mitsuba", "Bitmap",
           "Checkerboard", "MeshAttribute", "LUMINANCE"]

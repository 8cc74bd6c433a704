"""Scenes: the in-memory `Scene`, and loaders for Mitsuba 3 XML files and `load_dict` dicts."""
from .scene import IntegratorSpec, Mesh, Scene, SceneFeatures
from .errors import SceneError

__all__ = ["IntegratorSpec", "Mesh", "Scene", "SceneFeatures", "SceneError"]

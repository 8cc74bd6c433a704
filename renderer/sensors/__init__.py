"""Sensors (kind "sensor"), imported here to register them: perspective, orthographic."""
from .orthographic import OrthographicCamera
from .perspective import FOV_AXES, PerspectiveCamera, horizontal_fov

__all__ = ["FOV_AXES", "OrthographicCamera", "PerspectiveCamera", "horizontal_fov"]

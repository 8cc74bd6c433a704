"""Sensors (kind "sensor"), imported here to register them: perspective."""
from .perspective import FOV_AXES, PerspectiveCamera, horizontal_fov

__all__ = ["FOV_AXES", "PerspectiveCamera", "horizontal_fov"]

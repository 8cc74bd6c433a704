"""Sensors (kind "sensor"), imported here to register them: perspective, orthographic, thinlens."""
from .orthographic import OrthographicCamera
from .perspective import FOV_AXES, PerspectiveCamera, horizontal_fov
from .thinlens import ThinLensCamera

__all__ = ["FOV_AXES", "OrthographicCamera", "PerspectiveCamera", "ThinLensCamera", "horizontal_fov"]

<<<<<<< HEAD
"""Sensors (kind "sensor"), imported here to register them: perspective, orthographic."""
from .orthographic import OrthographicCamera
=======
"""Sensors (kind "sensor"), imported here to register them: perspective, thinlens."""
>>>>>>> 8f776ad (Chapter 8: the thinlens sensor (aperture disk, plane of focus), chi-square of lens sampling and the half-plane blur in closed form per pixel column, mutants (square aperture, focus sphere, no lens offset) caught; perspective film_positions shared with it; architecture notes for media, phases, null lobes)
from .perspective import FOV_AXES, PerspectiveCamera, horizontal_fov
from .thinlens import ThinLensCamera

<<<<<<< HEAD
__all__ = ["FOV_AXES", "OrthographicCamera", "PerspectiveCamera", "horizontal_fov"]
=======
__all__ = ["FOV_AXES", "PerspectiveCamera", "ThinLensCamera", "horizontal_fov"]
>>>>>>> 8f776ad (Chapter 8: the thinlens sensor (aperture disk, plane of focus), chi-square of lens sampling and the half-plane blur in closed form per pixel column, mutants (square aperture, focus sphere, no lens offset) caught; perspective film_positions shared with it; architecture notes for media, phases, null lobes)

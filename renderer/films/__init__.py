"""Films and reconstruction filters (kinds "film" and "rfilter"), imported here to register
them: hdrfilm, box, tent, gaussian (the last two sampled, not splatted: separable.py). The
per-pixel accumulation is `renderer.film.Film`.
"""
from .box import BoxFilter
from .gaussian import GaussianFilter
from .hdrfilm import HDRFilm
from .tent import TentFilter

__all__ = ["BoxFilter", "GaussianFilter", "HDRFilm", "TentFilter"]

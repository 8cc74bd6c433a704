"""Films and reconstruction filters (kinds "film" and "rfilter"), imported here to register
them: hdrfilm, box. The per-pixel accumulation is `renderer.film.Film`.
"""
from .box import BoxFilter
from .hdrfilm import HDRFilm

__all__ = ["BoxFilter", "HDRFilm"]

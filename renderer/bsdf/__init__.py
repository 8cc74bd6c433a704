"""BSDFs: one file per material model, all sharing the interface in `base.py`."""
from .base import BSDF, BSDFSample, BSDFFlags
from .conductor import Conductor
from .diffuse import Diffuse
from .twosided import TwoSided

__all__ = ["BSDF", "BSDFSample", "BSDFFlags", "Conductor", "Diffuse", "TwoSided"]

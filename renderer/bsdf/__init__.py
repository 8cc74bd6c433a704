"""BSDFs: one file per material model, all sharing the interface in `base.py`."""
from .base import BSDF, BSDFSample, BSDFFlags
from .conductor import Conductor
from .dielectric import Dielectric
from .diffuse import Diffuse
from .microfacet import MicrofacetDistribution
from .roughconductor import RoughConductor
from .twosided import TwoSided

__all__ = ["BSDF", "BSDFSample", "BSDFFlags", "Conductor", "Diffuse", "TwoSided"]
__all__ += ["Dielectric", "MicrofacetDistribution", "RoughConductor"]

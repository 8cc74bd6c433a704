"""BSDFs: one file per Mitsuba bsdf type, all sharing the interface in `base.py`.

The registered plugins (kind "bsdf"), imported here so the registry reads in one place:
diffuse, twosided, conductor, roughconductor, dielectric. Helpers: base (interface, groups),
fresnel, microfacet.
"""
from .base import BSDF, BSDFSample, BSDFFlags
from .conductor import Conductor
from .dielectric import Dielectric
from .diffuse import Diffuse
from .microfacet import MicrofacetDistribution
from .roughconductor import RoughConductor
from .twosided import TwoSided

__all__ = ["BSDF", "BSDFSample", "BSDFFlags", "Conductor", "Diffuse", "TwoSided"]
__all__ += ["Dielectric", "MicrofacetDistribution", "RoughConductor"]

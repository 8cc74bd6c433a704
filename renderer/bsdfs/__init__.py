"""BSDFs: one file per Mitsuba bsdf type, all sharing the interface in `base.py`.

The registered plugins (kind "bsdf"), imported here so the registry reads in one place:
diffuse, twosided, conductor, roughconductor, dielectric, plastic, roughplastic,
roughdielectric, blendbsdf (blend.py), mask, bumpmap, normalmap (on perturbed.py), principled, principledthin.
Helpers: base (interface, groups), fresnel, microfacet, principled_lobes (the Disney lobes).
"""
from .base import BSDF, BSDFSample, BSDFFlags
from .conductor import Conductor
from .dielectric import Dielectric
from .diffuse import Diffuse
from .microfacet import MicrofacetDistribution
from .null import Null
from .roughconductor import RoughConductor
from .thindielectric import ThinDielectric
from .twosided import TwoSided
from .plastic import Plastic
from .roughplastic import RoughPlastic
from .roughdielectric import RoughDielectric
from .blend import BlendBSDF
from .mask import Mask
from .bumpmap import BumpMap
from .normalmap import NormalMap
from .principled import Principled
from .principledthin import PrincipledThin

__all__ = ["BSDF", "BSDFSample", "BSDFFlags", "Conductor", "Diffuse", "TwoSided"]
__all__ += ["Dielectric", "MicrofacetDistribution", "RoughConductor", "Plastic", "RoughPlastic",
            "RoughDielectric", "BlendBSDF", "Mask", "Null", "ThinDielectric", "BumpMap", "NormalMap",
            "Principled", "PrincipledThin"]

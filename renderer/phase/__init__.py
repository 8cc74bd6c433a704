"""Phase functions (chapter 8): how a medium redirects the light it scatters."""
from .base import PhaseFunction, PhaseSample
from .hg import HenyeyGreenstein
from .isotropic import Isotropic
from .rayleigh import Rayleigh

__all__ = ["PhaseFunction", "PhaseSample", "Isotropic", "HenyeyGreenstein", "Rayleigh"]

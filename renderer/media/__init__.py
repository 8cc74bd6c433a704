"""Participating media (chapter 8): what fills the space between surfaces."""
from .base import Medium, DistanceSample
from .heterogeneous import Heterogeneous
from .homogeneous import Homogeneous

__all__ = ["Medium", "DistanceSample", "Homogeneous", "Heterogeneous"]

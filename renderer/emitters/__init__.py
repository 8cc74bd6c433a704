"""Emitters: one file per Mitsuba emitter type (kind "emitter"), imported here to register them:
area (attached to shapes), constant (the environment), point, spot.
"""
from .area import AreaEmitter
from .constant import ConstantEmitter
from .point import PointLight
from .spot import SpotLight

__all__ = ["AreaEmitter", "ConstantEmitter", "PointLight", "SpotLight"]

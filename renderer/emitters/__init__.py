"""Emitters: one file per Mitsuba emitter type (kind "emitter"), imported here to register them:
area (attached to shapes), constant (the environment), envmap (an environment image), point, spot,
directional, projector. `base.py` holds the
interface they all implement (eval, sample_direction, pdf_direction, power, flags).
"""
from .base import DirectionSample, Emitter, EmitterFlags
from .area import AreaEmitter
from .constant import ConstantEmitter
from .directional import DirectionalEmitter
from .envmap import EnvironmentMap
from .point import PointLight
from .projector import Projector
from .spot import SpotLight

__all__ = ["DirectionSample", "Emitter", "EmitterFlags", "AreaEmitter", "ConstantEmitter",
           "DirectionalEmitter", "EnvironmentMap", "PointLight", "Projector", "SpotLight"]

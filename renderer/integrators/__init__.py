"""Integrators by name. Each file is one integrator and names its chapter."""
from __future__ import annotations

import warnings

from .aov import AOVIntegrator
from .base import Integrator
from .depth import DepthIntegrator
from .direct import DirectIntegrator
from .emission import EmissionIntegrator
from .hemisphere import HemisphereIntegrator
from .path import PathIntegrator
from .path_nee import MISPathIntegrator, NEEPathIntegrator
from .path_recursive import RecursivePathIntegrator
from .volpath import VolPathIntegrator, VolPathMISIntegrator

INTEGRATORS = {cls.name: cls for cls in (EmissionIntegrator, AOVIntegrator, DepthIntegrator,
                                         HemisphereIntegrator, DirectIntegrator,
                                         RecursivePathIntegrator, PathIntegrator,
                                         NEEPathIntegrator, MISPathIntegrator,
                                         VolPathIntegrator, VolPathMISIntegrator)}

#: how Mitsuba's integrator types map onto ours: the same names (`path` is Mitsuba's path
#: tracer, NEE with MIS, in both); the chapter 7 tracer without NEE is `path_bsdf`
MITSUBA_TYPES = {"path": "path", "aov": "aov", "depth": "depth", "direct": "direct", "volpath": "volpath", "volpathmis": "volpathmis"}

#: older names still accepted: `path_mis` was Mitsuba's `path` before it took that name
ALIASES = {"path_mis": "path"}


def integrator_names():
    return sorted(INTEGRATORS)


def canonical(name: str) -> str:
    """Our name for `name` (an integrator name or one of ALIASES); ValueError if unknown."""
    name = ALIASES.get(name, name)
    if name not in INTEGRATORS:
        raise ValueError(f"unknown integrator '{name}'; choose one of {', '.join(integrator_names())}")
    return name


def make_integrator(name: str, **params) -> Integrator:
    """An integrator by our name (see `integrator_names()`), with Mitsuba-named parameters."""
    return INTEGRATORS[canonical(name)](**params)


def from_scene(spec, name: str | None = None, **overrides) -> Integrator:
    """The integrator a scene asks for (its <integrator>), or `name`, with CLI overrides applied.

    A Mitsuba `path` with max_depth = 1 is our `emission` integrator in all but name; we keep the
    path tracer so that its semantics (and its tests) stay Mitsuba's.
    """
    chosen = name or MITSUBA_TYPES.get(spec.type)
    if chosen is None:
        raise ValueError(f"the scene's integrator type '{spec.type}' is not supported; "
                         f"supported: {', '.join(sorted(MITSUBA_TYPES))}, or pick one of "
                         f"{', '.join(integrator_names())} with --integrator")
    chosen = canonical(chosen)
    cls = INTEGRATORS[chosen]
    params = {k: v for k, v in spec.params.items() if k in cls.defaults}
    given = {k: v for k, v in overrides.items() if v is not None}
    ignored = sorted(set(given) - set(cls.defaults))
    if ignored:
        warnings.warn(f"integrator '{chosen}' has no parameter {', '.join(ignored)}; ignored "
                      f"(it takes {', '.join(sorted(cls.defaults)) or 'none'})", stacklevel=2)
    params.update({k: v for k, v in given.items() if k in cls.defaults})
    return cls(**params)

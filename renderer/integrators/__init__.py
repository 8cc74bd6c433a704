"""Integrators by name. Each file is one integrator and names its chapter."""
from __future__ import annotations

import warnings

from .aov import AOVIntegrator
from .base import Integrator
from .emission import EmissionIntegrator
from .hemisphere import HemisphereIntegrator
from .path import PathIntegrator
from .path_nee import MISPathIntegrator, NEEPathIntegrator
from .path_recursive import RecursivePathIntegrator

INTEGRATORS = {cls.name: cls for cls in (EmissionIntegrator, AOVIntegrator, HemisphereIntegrator,
                                         RecursivePathIntegrator, PathIntegrator,
                                         NEEPathIntegrator, MISPathIntegrator)}

#: how Mitsuba's integrator types map onto ours: Mitsuba's `path` does NEE with MIS (power
#: heuristic), which is our `path_mis`; `--integrator path` picks the BSDF-sampling-only tracer
MITSUBA_TYPES = {"path": "path_mis", "aov": "aov"}


def integrator_names():
    return sorted(INTEGRATORS)


def make_integrator(name: str, **params) -> Integrator:
    """An integrator by our name (see `integrator_names()`), with Mitsuba-named parameters."""
    if name not in INTEGRATORS:
        raise ValueError(f"unknown integrator '{name}'; choose one of {', '.join(integrator_names())}")
    return INTEGRATORS[name](**params)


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
    cls = INTEGRATORS.get(chosen)
    if cls is None:
        raise ValueError(f"unknown integrator '{chosen}'; choose one of {', '.join(integrator_names())}")
    params = {k: v for k, v in spec.params.items() if k in cls.defaults}
    given = {k: v for k, v in overrides.items() if v is not None}
    ignored = sorted(set(given) - set(cls.defaults))
    if ignored:
        warnings.warn(f"integrator '{chosen}' has no parameter {', '.join(ignored)}; ignored "
                      f"(it takes {', '.join(sorted(cls.defaults)) or 'none'})", stacklevel=2)
    params.update({k: v for k, v in given.items() if k in cls.defaults})
    return cls(**params)

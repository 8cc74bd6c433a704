"""Integrators by name. Each file is one integrator and names its chapter."""
from __future__ import annotations

import warnings

from ..registry import register, registered
from .alpha import WithAlpha
from .aov import AOVIntegrator
from .base import Integrator
from .depth import DepthIntegrator
from .direct import DirectIntegrator
from .emission import EmissionIntegrator
from .hemisphere import HemisphereIntegrator
from .moment import MomentIntegrator
from .path import PathIntegrator
from .path_nee import MISPathIntegrator, NEEPathIntegrator
from .path_recursive import RecursivePathIntegrator
from .ptracer import ParticleTracer
from .volpath import VolPathIntegrator, VolPathMISIntegrator

# Mitsuba's types implemented by the chapters' classes (the others register in their modules)
register("integrator", "path")(MISPathIntegrator)
register("integrator", "volpath")(VolPathIntegrator)
register("integrator", "volpathmis")(VolPathMISIntegrator)
register("integrator", "ptracer")(ParticleTracer)

#: our integrators by our names (`renderer render --integrator NAME`); `moment` only wraps
#: others, so it is a scene type, not one of these
INTEGRATORS = {cls.name: cls for cls in (EmissionIntegrator, AOVIntegrator, DepthIntegrator,
                                         HemisphereIntegrator, DirectIntegrator,
                                         RecursivePathIntegrator, PathIntegrator,
                                         NEEPathIntegrator, MISPathIntegrator,
                                         VolPathIntegrator, VolPathMISIntegrator,
                                         ParticleTracer)}

#: how Mitsuba's integrator types map onto ours (the registry's: the same names; `path` is
#: Mitsuba's path tracer, NEE with MIS, in both); the chapter 7 tracer without NEE is `path_bsdf`
MITSUBA_TYPES = {name: cls.name for name, cls in registered("integrator").items()}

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


def settings_taken(integrator) -> set:
    """The setting names an integrator (and the ones nested in it) takes."""
    taken = set(integrator.defaults)
    for _, child in getattr(integrator, "nested", ()):
        taken |= settings_taken(child)
    return taken


def from_scene(spec, name: str | None = None, **overrides) -> Integrator:
    """The integrator a scene asks for (its <integrator>, built by the loader; an
    `IntegratorSpec` for a Mitsuba type we do not run), or our integrator `name` with the
    scene's settings it takes, with CLI overrides applied.

    A Mitsuba `path` with max_depth = 1 is our `emission` integrator in all but name; we keep the
    path tracer so that its semantics (and its tests) stay Mitsuba's.
    """
    given = {k: v for k, v in overrides.items() if v is not None}
    if name is None and isinstance(spec, Integrator):
        chosen, taken = spec.type, settings_taken(spec)
    else:
        chosen = name or MITSUBA_TYPES.get(spec.type)
        if chosen is None:
            raise ValueError(f"the scene's integrator type '{spec.type}' is not supported; "
                             f"supported: {', '.join(sorted(MITSUBA_TYPES))}, or pick one of "
                             f"{', '.join(integrator_names())} with --integrator")
        chosen = canonical(chosen)
        taken = set(INTEGRATORS[chosen].defaults)
    ignored = sorted(set(given) - taken)
    if ignored:
        warnings.warn(f"integrator '{chosen}' has no parameter {', '.join(ignored)}; ignored "
                      f"(it takes {', '.join(sorted(taken)) or 'none'})", stacklevel=2)
    if name is None and isinstance(spec, Integrator):
        return spec.with_settings(**given) if given else spec
    cls = INTEGRATORS[chosen]
    params = {k: v for k, v in spec.params.items() if k in cls.defaults}
    params.update({k: v for k, v in given.items() if k in cls.defaults})
    return cls(**params)


def with_film_channels(scene, integrator: Integrator) -> Integrator:
    """The integrator with the channels the scene's film format needs (alpha for rgba, ...)."""
    from ..films.pixel_formats import has_alpha

    fmt = getattr(scene.camera.film, "pixel_format", "rgb")
    if getattr(integrator, "splats", False):
        if has_alpha(fmt):
            raise ValueError(f"the film's pixel_format '{fmt}' has an alpha channel, which "
                             f"ptracer does not write; use rgb")
        return integrator
    if has_alpha(fmt) and tuple(integrator.channels[:3]) == ("R", "G", "B") \
            and not isinstance(integrator, WithAlpha):
        return WithAlpha(integrator)
    return integrator

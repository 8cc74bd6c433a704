"""The overrides Mitsuba users pass to `load_file` without the scene declaring them.

`mi.load_file("scene.xml", spp=64)` only works in Mitsuba when the file uses `$spp` (Mitsuba
reports "unused parameters" otherwise), so scripts written for it pass `spp`, `resx`, `resy`,
`integrator` and `max_depth` to scenes that declare them. Ours accepts those five names for any
scene: a file that uses `$name` gets the value there, as in Mitsuba; a file that does not gets it
applied where the name means it (below). Any other unused parameter is still an error.

    spp          the sensor's sampler `sample_count` (an independent sampler if it has none,
                 marked `implied`: the scene still names no sampler, so the command line's
                 default applies)
    resx, resy   the sensor's film `width`, `height`
    max_depth    the integrator's `max_depth` (a `path` integrator if the file has none)
    integrator   the integrator's Mitsuba type (e.g. "path", "aov"), keeping its parameters
"""
from __future__ import annotations

__all__ = ["MITSUBA_OVERRIDES", "apply_overrides"]

MITSUBA_OVERRIDES = ("spp", "resx", "resy", "integrator", "max_depth")


def _children(scene: dict, tag: str) -> list[dict]:
    """The scene's objects written as `<tag ...>` (XML) or of that plugin kind (dict form)."""
    return [v for k, v in scene.items()
            if isinstance(v, dict) and k != "type" and getattr(v, "tag", None) == tag]


def _integer(name: str, value) -> int:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r}: not an integer") from None
    if number != int(number):
        raise ValueError(f"{name}={value!r}: not an integer")
    return int(number)


def apply_overrides(scene: dict, overrides: dict, source: str) -> None:
    """Apply `overrides` (names of MITSUBA_OVERRIDES) to the parsed scene dict in place."""
    from .errors import SceneError

    if not overrides:
        return
    sensors = _children(scene, "sensor")
    integrators = _children(scene, "integrator")
    try:
        for name in ("spp", "resx", "resy"):
            if name not in overrides:
                continue
            value = _integer(name, overrides[name])
            if value < 1:
                raise ValueError(f"{name}={value} must be at least 1")
            if not sensors:
                raise ValueError(f"{name}=... sets the sensor's "
                                 f"{'sample_count' if name == 'spp' else 'film size'}, "
                                 f"but the scene has no <sensor>")
            for sensor in sensors:
                if name == "spp":
                    samplers = _children(sensor, "sampler")
                    if not samplers:
                        samplers = [_ImpliedSampler(type="independent")]
                        sensor["sampler"] = samplers[0]
                    for sampler in samplers:
                        sampler["sample_count"] = value
                else:
                    films = _children(sensor, "film")
                    if not films:
                        raise ValueError(f"{name}=... sets the film's size, but the sensor has "
                                         f"no <film>")
                    for film in films:
                        film["width" if name == "resx" else "height"] = value
        if "integrator" in overrides or "max_depth" in overrides:
            if not integrators:
                key = "integrator"
                while key in scene:
                    key += "_"
                scene[key] = integrators_entry = _IntegratorEntry(type="path")
                integrators = [integrators_entry]
            for integrator in integrators:
                if "integrator" in overrides:
                    integrator["type"] = str(overrides["integrator"])
                if "max_depth" in overrides:
                    integrator["max_depth"] = _integer("max_depth", overrides["max_depth"])
    except ValueError as exc:
        raise SceneError(f"load_file override {exc}", source) from None


class _IntegratorEntry(dict):
    """An `<integrator>` the file did not have, made for a `max_depth` or `integrator` override."""
    tag = "integrator"


class _ImpliedSampler(dict):
    """A `<sampler>` the file did not have, made for an `spp` override (`Sampler.implied`)."""
    tag = "sampler"
    implied = True

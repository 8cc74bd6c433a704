"""Samplers: the numbers in [0, 1) that the camera, the integrators and Russian roulette use.

One module per Mitsuba sampler (`independent`, `stratified`, `multijitter`, `orthogonal`,
`ldsampler`; registered as plugins of kind "sampler", so scene files name them) and our default
(`sobol`, Owen-scrambled and padded: not a Mitsuba plugin, chosen on the command line or by
`render(sampler=...)`). `make_sampler(name, ...)` builds one; `base.py` explains sample indices,
dimensions and randomisations.
"""
from __future__ import annotations

from .base import IndependentStream, SampleStream, Sampler, as_stream, draw_1d, draw_1d_2d, draw_2d
from .independent import IndependentSampler
from .ldsampler import LowDiscrepancySampler
from .multijitter import MultijitterSampler
from .orthogonal import OrthogonalSampler
from .sobol import SobolSampler
from .stratified import StratifiedSampler

SAMPLERS = {cls.name: cls for cls in (IndependentSampler, StratifiedSampler, MultijitterSampler,
                                      OrthogonalSampler, LowDiscrepancySampler, SobolSampler)}
#: what a scene that names no sampler gets on the command line
BEST = "sobol"
#: what Mitsuba renders a scene that names no sampler with
MITSUBA_DEFAULT = "independent"

__all__ = ["SAMPLERS", "BEST", "MITSUBA_DEFAULT", "Sampler", "SampleStream", "IndependentStream",
           "as_stream", "draw_1d", "draw_1d_2d", "draw_2d", "make_sampler", "sampler_names", "scene_sampler",
           "rounded_sample_count", "IndependentSampler"]


def sampler_names():
    return sorted(SAMPLERS)


def rounded_sample_count(sampler: str, n: int) -> int:
    """The sample count Mitsuba renders when a scene asks `sampler` for n samples per pixel."""
    return SAMPLERS[sampler].round_count(n)


def make_sampler(name: str, sample_count: int = 4, **props) -> Sampler:
    """A sampler by name with Mitsuba's properties (sample_count, seed, jitter, strength) and
    ours (randomizations)."""
    if name not in SAMPLERS:
        raise ValueError(f"unknown sampler '{name}'; choose one of {', '.join(sampler_names())}")
    return SAMPLERS[name](sample_count, **props)


def scene_sampler(scene, sampler=None, spp: int | None = None, default: str = MITSUBA_DEFAULT) -> Sampler:
    """The sampler a render of `scene` uses.

    sampler: a name or a `Sampler` (wins), else the scene's own (`scene.camera.sampler`, from
    its `<sampler>`), else `default` (Mitsuba's `independent` for the library, our best on the
    command line). spp overrides the sample count (default: the scene's `spp`).
    """
    count = spp or scene.spp
    if isinstance(sampler, Sampler):
        return sampler if spp is None or spp == sampler.sample_count else sampler.with_sample_count(spp)
    named = getattr(scene.camera, "sampler", None)
    if sampler is None and isinstance(named, Sampler):
        chosen = named
        return chosen if spp is None or spp == chosen.sample_count else chosen.with_sample_count(spp)
    return make_sampler(sampler or default, count)

"""Mitsuba's `moment` integrator: the nested integrators' images with their second moments, for
estimating the variance from one render (chapter 3: Var[X] = E[X²] − E[X]²)."""
from __future__ import annotations

import numpy as np

from ..films.pixel_formats import SRGB_TO_XYZ
from ..registry import register
from .aov import rgb_and_aovs
from .base import Integrator, nested_integrators

@register("integrator", "moment")
class MomentIntegrator(Integrator):
    """Runs each nested integrator on the same camera rays and writes, as Mitsuba does, per
    nested integrator `name` its AOVs (`name.<aov channel>`) then its colour as `name.X/Y/Z`
    (CIE XYZ of the linear sRGB value), and after all of them an `m2_` copy of every channel
    holding the per-sample square, whose pixel mean is E[x²]. The image's R, G, B is the first
    nested integrator's colour. Unnamed nested integrators are `_arg_0`, `_arg_1`, ... (Mitsuba's
    names). Our own variance layer (`variance.R/G/B`) is written beside them, for the image.

    Parameters:
    - integrator (nested integrator): one or more, each rendered with the same camera samples
    """

    name = "moment"
    chapter = 3
    defaults: dict = {}

    def __init__(self, integrators=(), **params):
        super().__init__(**params)
        self.nested = nested_integrators("moment", integrators)     # [(name, Integrator)]
        if not self.nested:
            raise ValueError("moment: needs at least one nested integrator")
        names = []
        for name, child in self.nested:
            _, _, aovs = rgb_and_aovs(child, np.zeros((len(child.channels), 0), np.float32))
            names += [f"{name}.{c}" for c in aovs] + [f"{name}.{c}" for c in "XYZ"]
        self.channels = ("R", "G", "B") + tuple(names) + tuple(f"m2_{c}" for c in names)

    def __repr__(self):
        return f"MomentIntegrator(nested={self.nested!r})"

    @classmethod
    def from_props(cls, props):
        return cls.built(props, integrators=props.named_plugins(("integrator",)))

    def to_mitsuba(self) -> dict:
        out = {"type": "moment"}
        for name, child in self.nested:
            out[name] = child.to_mitsuba()
        return out

    def with_settings(self, **given):
        copy = type(self)([(n, c.with_settings(**given)) for n, c in self.nested])
        copy.type = self.type
        return copy

    def check_render(self, scene, spp: int) -> None:
        """What the nested integrators check before a render (and the sample count they need)."""
        for _, child in self.nested:
            check = getattr(child, "check_render", None)
            if check is not None:
                check(scene, spp)

    def radiance(self, scene, origins, directions, sampler):
        moments, image = [], None
        for _, child in self.nested:
            rgb, aovs, _ = rgb_and_aovs(child, child.radiance(scene, origins, directions, sampler))
            image = rgb if image is None else image
            moments += [aovs, SRGB_TO_XYZ @ rgb]
        first = np.concatenate(moments).astype(np.float32)
        return np.concatenate([image, first, first * first]).astype(np.float32)

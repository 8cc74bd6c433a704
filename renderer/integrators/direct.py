"""Mitsuba's `direct` integrator (chapter 9): emission plus direct light at the first hit only."""
from __future__ import annotations

from .path_nee import MISPathIntegrator


class DirectIntegrator(MISPathIntegrator):
    """L_e at the first hit plus one light sample and one BSDF sample there, combined with the
    power heuristic: the path tracer with NEE and MIS stopped after two path vertices, which is
    what Mitsuba's `direct` computes with its default one sample of each.

    Difference from Mitsuba: `shading_samples`, `emitter_samples` and `bsdf_samples` other than 1
    are refused (Mitsuba's several samples per strategy are not implemented).
    """

    name = "direct"
    defaults = {"hide_emitters": False, "light_selection": "uniform", "heuristic": "power",
                "shading_samples": 1, "emitter_samples": 1, "bsdf_samples": 1}

    def __init__(self, **params):
        super().__init__(**params)
        for key in ("shading_samples", "emitter_samples", "bsdf_samples"):
            if getattr(self, key) != 1:
                raise ValueError(f"direct: {key} = {getattr(self, key)} is not supported (only 1 "
                                 "sample per strategy); use path_mis with max_depth 2 and more spp")
        self.max_depth, self.rr_depth, self.rr = 2, 5, "mitsuba"

"""Russian roulette rules side by side: the same scene, seed and samples, one row per rule.

Prints, per scene and rule, the pixel average with its standard error (and the closed form
where there is one), the variance of one sample (averaged over pixels), the time, the rays per
camera sample and the efficiency 1/(variance · time) relative to the first rule. A rule whose
variance is unbounded shows it as an estimate far from the closed form with a standard error
that does not cover the difference (the sample variance of a heavy tail underestimates); its
efficiency is left out (nan).
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np

from .. import load_builtin, load_dict
from ..integrators import make_integrator
from .cases import deep_furnace_radiance, furnace_dict

RULES = ("bounded", "mitsuba", "seed")
#: a mean this many standard errors from the closed form means the error is not from noise the
#: sample variance describes: the variance is unbounded (or the estimator biased), and no
#: efficiency is reported
HEAVY_TAIL_Z = 5.0


@dataclass
class RouletteRow:
    scene: str
    rule: str
    expected: float | None
    mean: float
    std_error: float
    sample_variance: float
    seconds: float
    rays_per_sample: float
    efficiency: float = float("nan")

    def line(self) -> str:
        expected = "" if self.expected is None else f"{self.expected:10.4g}"
        return (f"{self.scene:30s} {self.rule:8s} {expected:>10s} {self.mean:10.4g} "
                f"{self.std_error:9.3g} {self.sample_variance:12.4g} {self.seconds:8.2f} "
                f"{self.rays_per_sample:8.1f} {self.efficiency:10.3g}")


HEADER = (f"{'scene':30s} {'rule':8s} {'closed':>10s} {'mean':>10s} {'std err':>9s} "
          f"{'var/sample':>12s} {'time s':>8s} {'rays/spl':>8s} {'efficiency':>10s}")


def _scenes():
    """(label, scene, integrator name, parameters, closed form or None)."""
    furnace = lambda a, res: load_dict(furnace_dict(res=res, spp=64, albedo=a))
    box = load_builtin("cornell-box", res=32, spp=16, max_depth=-1)
    return [("furnace a=0.999, max_depth 1000", furnace(0.999, 4), "path_bsdf", {"max_depth": 1000},
             deep_furnace_radiance(0.999, 1000)),
            ("furnace a=0.97, no depth limit", furnace(0.97, 8), "path_bsdf", {"max_depth": -1},
             1.0 / 0.03),
            ("furnace a=0.7, no depth limit", furnace(0.7, 8), "path_bsdf", {"max_depth": -1}, 1.0 / 0.3),
            ("Cornell box 32², no depth limit", box, "path", {"max_depth": -1}, None)]


def compare_rules(rules=RULES, spp: int = 64, seed: int = 1) -> list[RouletteRow]:
    from .. import render

    rows = []
    for label, scene, name, params, expected in _scenes():
        first = None
        for rule in rules:
            integrator = make_integrator(name, **params, rr=rule)
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = render(scene, spp=spp, seed=seed, integrator=integrator, threads=1)
            seconds = time.perf_counter() - start
            image = np.asarray(result.image[..., 0], float)
            var = np.asarray(result.variance[..., 0], float)
            p = image.size
            row = RouletteRow(label, rule, expected, float(image.mean()),
                              float(np.sqrt(var.sum()) / p), float(var.mean() * spp), seconds,
                              result.stats["rays"] / result.stats["samples"])
            eff = 1.0 / (row.sample_variance * seconds) if row.sample_variance > 0 else float("inf")
            if expected is not None and abs(row.mean - expected) > HEAVY_TAIL_Z * row.std_error:
                # the sample variance of a heavy tail says nothing about the true variance
                eff = float("nan")
            first = eff if first is None else first
            row.efficiency = eff / first
            rows.append(row)
    return rows

"""Render the stress cases and judge each row against its closed form.

A row is one case rendered with one integrator. It passes when no sample was NaN or infinite
and the red channel's pixel average agrees with the closed form: by a two-sided z-test at
α = 0.01 Šidák-corrected over the judged rows, or, for a row without noise (variance of the mean
0), to float32 resolution. A closed form known only to within a model error (a limit) gets that
much more room: z = sign(d)·max(|d| − model_error, 0)/σ for the difference d.
"""
from __future__ import annotations

import math
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..integrators import make_integrator
from ..verify import sidak
from .cases import CASES, Case

#: relative agreement required of a noiseless row: a few float32 roundings
EXACT_TOLERANCE = 8 * float(np.finfo(np.float32).eps)


@dataclass
class Row:
    """One case × integrator: what was rendered and how it compares with the closed form."""

    case: str
    integrator: str
    non_finite: int
    expected: float
    measured: float
    std_error: float
    z: float
    seconds: float
    judged: bool
    passed: bool
    note: str = ""

    def line(self) -> str:
        z = "exact" if self.std_error == 0 and math.isfinite(self.measured) else f"{self.z:+.2f}"
        verdict = ("ok" if self.passed else "FAIL") if self.judged else "shown"
        return (f"{self.case:26s} {self.integrator:28s} {self.non_finite:7d} {self.expected:12.6g} "
                f"{self.measured:12.6g} {self.std_error:10.3g} {z:>7s} {self.seconds:7.2f}  "
                f"{verdict}{'  ' + self.note if self.note else ''}")


HEADER = (f"{'case':26s} {'integrator':28s} {'NaN/Inf':>7s} {'closed form':>12s} "
          f"{'measured':>12s} {'std error':>10s} {'z':>7s} {'time s':>7s}  verdict")


def integrator_label(name: str, params: dict) -> str:
    extra = ",".join(f"{k}={v}" for k, v in params.items())
    return f"{name}({extra})" if extra else name


def select(fast_only: bool = False, names=None, families=None) -> list[Case]:
    """The cases to run: all, the fast subset, or those whose name contains one of `names` or
    whose family is one of `families`."""
    out = [c for c in CASES if c.fast or not fast_only]
    if names:
        out = [c for c in out if any(n in c.name for n in names)]
    if families:
        out = [c for c in out if c.family in families]
    return out


def judged_rows(cases) -> int:
    return sum(bool(c.judged(n, p)) for c in cases for n, p in c.integrators)


def run_case(case: Case, scratch: Path, alpha: float, m: int, seed: int = 1,
             spp_factor: float = 1.0) -> list[Row]:
    """Render one case with each of its integrators; m is the number of judged rows in the table."""
    from .. import render

    with warnings.catch_warnings():
        # what a case's scene provokes on purpose (dropped zero-area triangles) is its point
        warnings.simplefilter("ignore")
        scene = case.build(scratch)
    mask = None if case.mask is None else case.mask(scene)
    rows = []
    spp = max(1, int(round(case.spp * spp_factor)))
    for name, params in case.integrators:
        integrator = make_integrator(name, **params)
        start = time.perf_counter()
        with warnings.catch_warnings():
            # the NaN/Inf count is reported in the table instead
            warnings.simplefilter("ignore")
            result = render(scene, spp=spp, seed=seed, integrator=integrator, threads=1)
        seconds = time.perf_counter() - start
        image = np.asarray(result.image[..., 0], float)
        variance = np.asarray(result.variance[..., 0], float)
        if mask is not None:
            image, variance = image[mask], variance[mask]
        p = image.size
        mean, var = float(image.mean()), float(variance.sum() / p ** 2)
        non_finite = int(result.stats["non_finite_samples"])
        judged = bool(case.judged(name, params))
        se = math.sqrt(var) if var >= 0 else math.nan
        diff = mean - case.expected
        excess = max(abs(diff) - case.model_error, 0.0)
        if var == 0 and math.isfinite(mean):
            z = 0.0
            agree = excess <= EXACT_TOLERANCE * abs(case.expected)
        else:
            z = math.copysign(excess / se, diff) if se > 0 else math.nan
            agree = math.isfinite(z) and abs(z) <= z_limit(alpha, m)
        rows.append(Row(case.name, integrator_label(name, params), non_finite, case.expected, mean,
                        se, z, seconds, judged, agree and non_finite == 0))
    return rows


def run_cases(cases, alpha: float = 0.01, seed: int = 1, spp_factor: float = 1.0, echo=None):
    """All rows of `cases`; `echo(row)` is called as each row is done (for a live table)."""
    m = max(judged_rows(cases), 1)
    rows = []
    with tempfile.TemporaryDirectory(prefix="renderer-stress-") as tmp:
        for case in cases:
            for row in run_case(case, Path(tmp), alpha, m, seed, spp_factor):
                rows.append(row)
                if echo is not None:
                    echo(row)
    return rows


def z_limit(alpha: float, m: int) -> float:
    """|z| beyond which a judged row fails: the two-sided normal quantile at α Šidák-corrected
    over m rows."""
    from scipy.stats import norm

    return float(norm.isf(sidak(alpha, m) / 2))


def threshold(cases, alpha: float = 0.01) -> float:
    return z_limit(alpha, max(judged_rows(cases), 1))

"""A family of χ² tests of BSDF samplers, shared by the BSDF test files.

A case is a tuple (bsdf name, θ_o in degrees — above 90 seen from below —, in the default
run?). The family's Šidák correction counts every case, run or not; the selected cases run
two at a time once per module (`run_selected`), and a slow case asked for on its own runs on
demand (`result_of`).
"""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from renderer.verify import chi2_sphere


def sampler_chi2(b, wo, *, seed, m, n=400_000, **options):
    """χ² of b's sampler from the direction wo (3, 1) against its own pdf (per steradian); the
    lobe is chosen with the first of the three uniform numbers. A delta lobe's sample reports
    density 0, as a rejection. `options` go to `chi2_sphere` (e.g. quad)."""
    def sample(u):
        k = u.shape[1]
        s = b.sample(np.repeat(wo, k, axis=1), u[1:].astype(np.float32), u[0].astype(np.float32))
        return s.wi, np.where(s.is_delta, 0, s.pdf)

    def pdf(w):
        return b.pdf(np.repeat(wo, w.shape[1], axis=1), w)

    return chi2_sphere(sample, pdf, n=n, res=(32, 64), seed=seed, alpha=0.01, m=m, u_dim=3,
                       pdf_rtol=1e-3, integral_tol=1e-6, **options)


def case_params(cases):
    """pytest parameters for the cases: those not in the default run are marked slow."""
    return [pytest.param(c, marks=() if c[2] else pytest.mark.slow) for c in cases]


def case_id(case):
    return f"{case[0]}-t{case[1]}"


def run_selected(cases, run, request):
    """{case: run(case)} for the cases this session selected, two at a time."""
    wanted = [c for c in cases if c[2] or request.config.getoption("-m") == "slow"]
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {c: pool.submit(run, c) for c in wanted}
        return {c: f.result() for c, f in futures.items()}


def result_of(case, results, run, request):
    """The case's result from `results`, running a slow case on demand under `-m slow`."""
    if case not in results:
        if "slow" not in (request.config.getoption("-m") or ""):
            pytest.skip("a slow case: run with -m slow")
        results[case] = run(case)
    return results[case]

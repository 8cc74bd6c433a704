"""Every registered BSDF's `sample` fills BSDFSample's fields with what they mean.

The integrators read more than the direction and weight: `eta` (η of the crossing, 1 for a
reflection) feeds Russian roulette's β·η² and `is_null` tells volpath a pass-through from a
real vertex. A field filled with the wrong thing (a boolean mask passed where η goes, an η of 0)
is invisible to the χ² and Mitsuba comparisons of eval and pdf, and biases only long paths.
For every registered BSDF type, from above and below, at several angles:
- weight and pdf finite and ≥ 0, wi unit length;
- eta None or float, finite and > 0; 1 where the sample reflects (wi on wo's side);
- is_null None or bool; where true, wi = −wo and eta = 1.
"""
from __future__ import annotations

import numpy as np
import pytest

from renderer.registry import registered

from ch09_variance_reduction.test_bsdf_pdf_matches_sampler import CATALOGUE, NEED_A_HIT, bsdf_from_dict

#: BSDFs of the registry that the pdf-versus-sampler catalogue leaves out (delta only)
DELTA = {
    "conductor": {"type": "conductor"},
    "dielectric": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0},
    "null": {"type": "null"},
    "thindielectric": {"type": "thindielectric"},
}
CASES = {**CATALOGUE, **DELTA}


def test_every_registered_bsdf_is_checked():
    # bumpmap and normalmap sample only on hits with tangents: tests/materials/test_perturbed.py
    missing = sorted(set(registered("bsdf")) - {d["type"] for d in CASES.values()} - NEED_A_HIT)
    assert not missing, (f"BSDF types without a case here: {missing}; add the new BSDF to "
                         f"CATALOGUE in test_bsdf_pdf_matches_sampler.py (or DELTA here)")


@pytest.mark.parametrize("name", sorted(CASES))
def test_sample_fields_mean_what_they_say(name):
    bsdf = bsdf_from_dict(CASES[name])
    rng = np.random.default_rng(5)
    n = 4000
    cos = np.concatenate([rng.uniform(0.02, 1, n // 2), -rng.uniform(0.02, 1, n // 2)])
    phi = rng.uniform(0, 2 * np.pi, n)
    sin = np.sqrt(1 - cos * cos)
    wo = np.stack([sin * np.cos(phi), sin * np.sin(phi), cos]).astype(np.float32)
    s = bsdf.sample(wo, rng.random((2, n), dtype=np.float32), rng.random(n, dtype=np.float32))
    drawn = (s.weight > 0).any(0)
    assert np.isfinite(s.weight).all() and (s.weight >= 0).all(), f"{name}: weight"
    assert np.isfinite(s.pdf).all() and (s.pdf >= 0).all(), f"{name}: pdf"
    np.testing.assert_allclose(np.linalg.norm(s.wi[:, drawn], axis=0), 1, atol=1e-4,
                               err_msg=f"{name}: wi not unit length")
    reflected = drawn & (s.wi[2] * wo[2] > 0)
    if s.eta is not None:
        eta = np.asarray(s.eta)
        assert eta.shape == (n,) and eta.dtype.kind == "f", \
            f"{name}: eta must be float η per sample, got {eta.dtype} {eta.shape}"
        assert np.isfinite(eta[drawn]).all() and (eta[drawn] > 0).all(), \
            f"{name}: eta must be > 0 (Russian roulette multiplies β by η²), got {np.unique(eta[drawn])[:5]}"
        np.testing.assert_array_equal(eta[reflected], 1, err_msg=f"{name}: a reflection has η = 1")
    if s.is_null is not None:
        null = np.asarray(s.is_null)
        assert null.shape == (n,) and null.dtype == bool, f"{name}: is_null must be a bool mask"
        np.testing.assert_allclose(s.wi[:, null], -wo[:, null], atol=1e-6,
                                   err_msg=f"{name}: a null sample goes straight through")
        if s.eta is not None:
            np.testing.assert_array_equal(np.asarray(s.eta)[null], 1)

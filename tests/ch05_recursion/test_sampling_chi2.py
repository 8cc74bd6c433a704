"""Chapter 5: the two hemisphere samplers a path tracer starts from.

`uniform_hemisphere` (pdf 1/(2π) per steradian) and `cosine_hemisphere` (pdf cos θ/π, Malley's
method) are each checked for
- the shape of their output and the domain: unit vectors strictly above the horizon (z > 0);
- the pdf they return, against the density computed here;
- χ² goodness of fit on the *whole* sphere (1e6 samples, 32 × 64 cells equal in solid angle),
  so a sample below the horizon lands in a cell where the pdf is 0 and fails the test;
- the Monte Carlo estimate they were made for: ∫ cos θ dω = π over the hemisphere with the
  uniform sampler, and ∫ cos² θ dω = 2π/3 with the cosine sampler (estimator cos²/pdf = π cos θ),
  z-tested against those closed forms.
α = 0.01, Šidák-corrected over the four statistical tests of this file.
"""

import numpy as np
import pytest

from renderer import sampling
from renderer.verify import chi2_sphere, sidak, z_test_mean

pytestmark = pytest.mark.chapter(5)

ALPHA = sidak(0.01, 4)
N = 1_000_000


def uniform(n, seed):
    return np.random.default_rng(seed).random((2, n))


def check_directions(w, pdf, n):
    """Shapes, dtypes, unit length and the open upper hemisphere."""
    assert w.shape == (3, n) and w.dtype == np.float32, f"directions: shape {w.shape}, dtype {w.dtype}"
    assert pdf.shape == (n,) and pdf.dtype == np.float32, f"pdf: shape {pdf.shape}, dtype {pdf.dtype}"
    length = np.linalg.norm(w, axis=0)
    assert np.abs(length - 1).max() < 1e-5, f"not unit vectors: |w| ranges over [{length.min()}, {length.max()}]"
    assert (w[2] > 0).all(), f"{np.count_nonzero(w[2] <= 0)} of {n} directions are not above the horizon"


@pytest.mark.item("ch05.uniform-hemisphere")
def test_uniform_hemisphere_directions_and_pdf():
    n = 100_000
    w, pdf = sampling.uniform_hemisphere(uniform(n, 1))
    check_directions(w, pdf, n)
    np.testing.assert_allclose(pdf, 1 / (2 * np.pi), rtol=1e-6,
                               err_msg="the uniform hemisphere pdf is 1/(2π) per steradian")
    # the whole hemisphere is reached, from the pole down to the horizon
    assert w[2].max() > 0.999 and w[2].min() < 0.001


@pytest.mark.item("ch05.uniform-hemisphere")
def test_uniform_hemisphere_chi2():
    r = chi2_sphere(sampling.uniform_hemisphere, sampling.uniform_hemisphere_pdf, n=N,
                    res=(32, 64), seed=2, alpha=ALPHA)
    assert r.passed, r.message


@pytest.mark.item("ch05.uniform-hemisphere")
def test_uniform_hemisphere_estimates_the_cosine_integral():
    # ∫_Ω cos θ dω = 2π ∫₀¹ z dz = π: the estimator cos θ / pdf must average to it
    w, pdf = sampling.uniform_hemisphere(uniform(200_000, 3))
    r = z_test_mean(w[2].astype(np.float64) / pdf, np.pi, alpha=ALPHA)
    assert r.passed, r.message


@pytest.mark.item("ch05.cosine-sampling")
def test_cosine_hemisphere_directions_and_pdf():
    n = 100_000
    w, pdf = sampling.cosine_hemisphere(uniform(n, 4))
    check_directions(w, pdf, n)
    np.testing.assert_allclose(pdf, w[2] / np.pi, rtol=1e-5, atol=1e-7,
                               err_msg="the cosine-weighted pdf is cos θ/π per steradian")
    np.testing.assert_allclose(sampling.cosine_hemisphere_pdf(w), pdf, rtol=1e-5, atol=1e-7)
    # the pdf cancels Lambert's cosine: cos θ / pdf is π for every sample
    np.testing.assert_allclose(w[2] / pdf, np.pi, rtol=1e-4)


@pytest.mark.item("ch05.cosine-sampling")
def test_cosine_hemisphere_chi2():
    r = chi2_sphere(sampling.cosine_hemisphere, sampling.cosine_hemisphere_pdf, n=N,
                    res=(32, 64), seed=5, alpha=ALPHA)
    assert r.passed, r.message


@pytest.mark.item("ch05.cosine-sampling")
def test_cosine_hemisphere_estimates_the_cosine_squared_integral():
    # ∫_Ω cos² θ dω = 2π ∫₀¹ z² dz = 2π/3, estimated by cos² θ / pdf
    w, pdf = sampling.cosine_hemisphere(uniform(200_000, 6))
    z = w[2].astype(np.float64)
    r = z_test_mean(z * z / pdf, 2 * np.pi / 3, alpha=ALPHA)
    assert r.passed, r.message

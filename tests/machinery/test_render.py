"""The wavefront engine and the film: determinism, threads, and the variance of the pixel mean."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

import renderer
from renderer.bsdfs import Diffuse
from renderer.sensors.perspective import PerspectiveCamera
from renderer.emitters import AreaEmitter, ConstantEmitter
from renderer.film import Film
from renderer.integrators.base import Integrator
from renderer.engine import render_samples
from renderer.scene import Mesh, Scene
from renderer.verify import z_test_mean


def _scene(res=16):
    """A diffuse square lit by a sky and a small emitter: every pixel is noisy."""
    v = np.array([[-1, -1, -2], [1, -1, -2], [1, 1, -2], [-1, 1, -2]], float)
    light = np.array([[-0.2, -0.2, -1], [0.2, -0.2, -1], [0.2, 0.2, -1], [-0.2, 0.2, -1]], float)
    meshes = [Mesh("floor", v, [[0, 1, 2], [0, 2, 3]], Diffuse([0.7, 0.5, 0.3])),
              Mesh("light", light, [[0, 2, 1], [0, 3, 2]], Diffuse([0, 0, 0]), emitter=AreaEmitter([5, 5, 5]))]
    cam = PerspectiveCamera(np.diag([-1.0, 1, -1, 1]), 60, "x", res, res)
    return Scene(meshes, cam, environment=ConstantEmitter(0.5))


def test_same_seed_same_image_and_seeds_differ():
    scene = _scene()
    a = renderer.render(scene, spp=8, seed=5, integrator="path_bsdf", threads=2)
    b = renderer.render(scene, spp=8, seed=5, integrator="path_bsdf", threads=2)
    c = renderer.render(scene, spp=8, seed=6, integrator="path_bsdf", threads=2)
    np.testing.assert_array_equal(a.image, b.image)
    np.testing.assert_array_equal(a.variance, b.variance)
    assert not np.array_equal(a.image, c.image)


def test_thread_count_does_not_change_the_image():
    """Chunks are seeded by where they start and merged in chunk order: 1, 2 and 3 threads give
    the same image bit for bit."""
    from renderer.engine import ThreadBackend

    scene = _scene(32)
    integrator = renderer.integrators.make_integrator("path_bsdf")
    # chunks of 1000 samples: several per pass over the 1024 pixels, some wrapping the image
    one, two, three = (render_samples(scene, integrator, spp=4, seed=2, chunk=1000,
                                      backend=ThreadBackend(n)) for n in (1, 2, 3))
    assert (one.stats["threads"], two.stats["threads"], one.stats["chunks"]) == (1, 2, 5)
    for other in (two, three):
        np.testing.assert_array_equal(one.image, other.image)
        np.testing.assert_array_equal(one.variance, other.variance)


def test_film_mean_and_variance_of_the_mean():
    rng = np.random.default_rng(0)
    film = Film(2, 1, channels=1)
    a, b = rng.exponential(2.0, 1000), rng.normal(3.0, 0.5, 400)
    film.add(np.r_[np.zeros(a.size, int), np.ones(b.size, int)], np.r_[a, b][None, :])
    np.testing.assert_allclose(film.mean()[0, :, 0], [a.mean(), b.mean()], rtol=1e-6)
    np.testing.assert_allclose(film.variance_of_mean()[0, :, 0],
                               [a.var(ddof=1) / a.size, b.var(ddof=1) / b.size], rtol=1e-5)


def test_film_sums_match_a_direct_count_for_every_kind_of_batch():
    """Whatever the batch (a consecutive run, a shuffled subset smaller than the film, repeated
    pixels, one pixel), each pixel's mean and variance are those of the samples sent to it, and
    flat pixel index row·width + column lands at image[row, column] on a non-square film."""
    rng = np.random.default_rng(4)
    width, height = 5, 3
    n = width * height
    film = Film(width, height, channels=2)
    batches = [np.arange(n), np.arange(4, 11), rng.permutation(n)[:9], rng.permutation(n)[:n - 2],
               np.r_[7, 3, 8, 9], np.full(6, 12), np.array([0, 2, 1]), np.arange(n)[::-1],
               rng.integers(0, n, 40)]
    sent = [[] for _ in range(n)]
    for pixels in batches:
        values = rng.exponential(1.0, (2, pixels.size)).astype(np.float32)
        values[1] += pixels      # the second channel says which pixel the sample belongs to
        film.add(pixels, values)
        for i, p in enumerate(pixels):
            sent[p].append(values[:, i].astype(np.float64))
    mean, var = film.mean(), film.variance_of_mean()
    assert mean.shape == var.shape == (height, width, 2)
    for p in range(n):
        row, col = divmod(p, width)
        s = np.array(sent[p])
        np.testing.assert_allclose(mean[row, col], s.mean(0), rtol=1e-5, err_msg=f"pixel {p}")
        np.testing.assert_allclose(var[row, col], s.var(0, ddof=1) / len(s), rtol=1e-4, atol=1e-9,
                                   err_msg=f"pixel {p}")


def test_render_variance_predicts_the_spread_between_seeds():
    """Var[pixel mean] from one render matches the spread of pixel means across renders.

    For two independent renders, E[(m₁ − m₂)²] = Var[m₁] + Var[m₂]; the per-pixel differences
    d = (m₁ − m₂)² − (v₁ + v₂) are independent across pixels with mean 0, so their average is
    z-tested against 0. A variance not divided by N, or with the wrong ddof, is rejected.
    """
    scene = _scene(32)
    r1 = renderer.render(scene, spp=64, seed=10, integrator="path_bsdf")
    r2 = renderer.render(scene, spp=64, seed=11, integrator="path_bsdf")
    d = ((r1.image - r2.image) ** 2 - (r1.variance + r2.variance)).astype(np.float64)
    # the three channels of a pixel are correlated: test the per-pixel channel sum
    per_pixel = d.sum(-1).ravel()
    result = z_test_mean(per_pixel, 0.0, alpha=0.01)
    assert result.passed, result.message
    # and it has the power to see a variance that is off by the sample count
    wrong = ((r1.image - r2.image) ** 2 - (r1.variance + r2.variance) * 64).sum(-1).ravel()
    assert not z_test_mean(wrong, 0.0, alpha=0.01).passed


class _NaNIntegrator(Integrator):
    name = "nan-test"
    defaults = {}

    def radiance(self, scene, origins, directions, rng):
        L = np.ones((3, origins.shape[1]), np.float32)
        L[:, ::7] = np.nan
        return L


def test_non_finite_samples_are_reported_not_written():
    scene = _scene(8)
    with pytest.warns(RuntimeWarning, match="NaN or infinite"):
        result = render_samples(scene, _NaNIntegrator(), spp=7)
    assert np.isfinite(result.image).all()
    assert result.stats["non_finite_samples"] > 0


def test_stats_count_rays_and_time():
    result = renderer.render(_scene(8), spp=2, integrator="emission", threads=1)
    s = result.stats
    assert s["samples"] == 8 * 8 * 2 and s["rays"] == s["samples"]
    assert s["time_s"] > 0 and s["rays_per_s"] > 0


def test_bad_arguments():
    scene = _scene(4)
    with pytest.raises(ValueError, match="spp"):
        renderer.render(scene, spp=-1, integrator="path_bsdf")
    with pytest.raises(ValueError, match="unknown integrator"):
        renderer.render(scene, spp=1, integrator="nope")
    with pytest.raises(ValueError, match="no parameter"):
        renderer.render(scene, spp=1, integrator="emission", max_depth=3) if False else \
            renderer.integrators.make_integrator("emission", max_depth=3)


class _UniformIntegrator(Integrator):
    """Returns one of the integrator's own uniform numbers per sample, and counts the samples."""

    name = "uniform-test"
    defaults = {}

    def __init__(self):
        super().__init__()
        self.calls = []

    def radiance(self, scene, origins, directions, rng):
        n = origins.shape[1]
        self.calls.append(n)            # list.append is atomic: safe from the worker threads
        return np.repeat(rng.random((1, n), dtype=np.float32), 3, axis=0)


def test_every_sample_is_taken_once_with_fresh_random_numbers():
    """Many chunks of samples (1024 spp of a 16 × 16 film: more than one chunk holds): the
    engine must hand the integrator every one of the W·H·spp samples exactly once, and the
    random numbers of different chunks must be independent. With values uniform in [0, 1) the
    pixel means are close to normal with mean 1/2 and variance 1/(12·spp), so
    Σ (m − 1/2)² · 12·spp over the P pixels is χ² with P degrees of freedom (two-sided test).
    Chunks that repeat one stream repeat the samples of a pixel and multiply it by the number
    of copies; the film's variance must be 1/(12·spp) as well."""
    spp, res = 1024, 16
    scene = _scene(res)
    integrator = _UniformIntegrator()
    result = render_samples(scene, integrator, spp=spp, seed=5, threads=2)
    assert sum(integrator.calls) == res * res * spp, f"{sum(integrator.calls)} samples taken"
    assert len(integrator.calls) > 1, "the test needs several chunks"
    m = result.image[..., 0].astype(np.float64).ravel()
    statistic = float(((m - 0.5) ** 2 * (12 * spp)).sum())
    p = 2 * min(sps.chi2.sf(statistic, m.size), sps.chi2.cdf(statistic, m.size))
    assert p >= 0.01, (f"spread of the pixel means: χ² = {statistic:.1f} with {m.size} degrees "
                       f"of freedom, p = {p:.3g} < 0.01")
    np.testing.assert_allclose(result.variance[..., 0].mean(), 1 / (12 * spp), rtol=0.05)

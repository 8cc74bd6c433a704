"""Samplers inside a render: what the engine hands the camera and the integrators.

- `independent` draws exactly what the chunk's Generator gave before samplers existed (the
  camera's 2D draw, then each integrator's draws in order): images are unchanged bit for bit;
- with a stateless sampler a sample's numbers follow its global index: cutting the image into
  other chunks (so lanes are compacted and reordered differently) gives the same image;
- a render reports which sampler and which variance estimate it used; spp is rounded by the
  sampler's rule;
- sobol's default (one randomisation) keeps its four blocks apart through the engine: the
  variance layer is the spread of the block means it returns, and a render resumes, also to
  more samples per pixel (its old blocks are added into the new ones that hold them).
"""
from __future__ import annotations

import warnings

import numpy as np
import pytest

import renderer
from renderer.engine.chunks import CHUNK, chunk_rng, split_ranges
from renderer.film import Film
from renderer.integrators import make_integrator
from renderer.samplers import make_sampler

from .test_render import _scene


@pytest.mark.parametrize("integrator", ["path_mis", "path", "path_recursive", "hemisphere"])
def test_independent_sampler_draws_what_the_chunk_generator_gives(integrator):
    scene = _scene(16)
    spp, seed = 3, 4
    result = renderer.render(scene, spp=spp, seed=seed, integrator=integrator, threads=1,
                             sampler="independent")
    # the render as the engine did it before samplers: one Generator per chunk, used directly
    cam = scene.camera
    n_pixels = cam.width * cam.height
    total = n_pixels * spp
    film = Film(cam.width, cam.height, 3)
    integ = make_integrator(integrator)
    for a, b in split_ranges(total, [], CHUNK):
        rng = chunk_rng(seed, a)
        pixels, o, d = cam.pixel_rays(rng, np.arange(a, b) % n_pixels)
        film.add(pixels, integ.radiance(scene, o, d, rng))
    np.testing.assert_array_equal(result.image, film.mean())
    np.testing.assert_array_equal(result.variance, film.variance_of_mean())


@pytest.mark.parametrize("name", ["sobol", "stratified", "orthogonal"])
def test_chunking_does_not_change_a_stateless_samplers_image(name):
    scene = _scene(16)
    sampler = make_sampler(name, 16 if name != "orthogonal" else 25, randomizations=1)
    whole = renderer.render(scene, seed=3, integrator="path_mis", threads=1, sampler=sampler)
    # chunks (and so wavefronts) that straddle pixels and samples
    cut = renderer.render(scene, seed=3, integrator="path_mis", threads=2, sampler=sampler,
                          chunk=333)
    # only the order of the float64 sums differs
    np.testing.assert_allclose(cut.image, whole.image, rtol=1e-6, atol=1e-7)


def test_independent_sampler_depends_on_the_chunks():
    """The contrast: independent numbers follow the chunk's Generator, so chunks matter."""
    scene = _scene(16)
    whole = renderer.render(scene, spp=4, seed=3, integrator="path_mis", threads=1)
    cut = renderer.render(scene, spp=4, seed=3, integrator="path_mis", threads=1, chunk=333)
    assert not np.allclose(cut.image, whole.image, rtol=1e-6, atol=1e-7)


def test_render_reports_its_sampler_and_rounds_spp():
    scene = _scene(8)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = renderer.render(scene, spp=20, integrator="path_mis", sampler="stratified")
    assert r.stats["spp"] == 25 and r.stats["sampler"] == "stratified"
    assert any("25 samples per pixel instead of 20" in str(w.message) for w in caught)
    assert r.stats["variance"] == "per-sample" and not r.stats["honest_variance"]
    s = renderer.render(scene, spp=16, integrator="path_mis", sampler="sobol")
    assert s.stats["variance"] == "from 4 blocks of 4 samples of the sequence (conservative)"
    assert s.stats["honest_variance"] and s.stats["randomizations"] == 1
    s4 = renderer.render(scene, spp=16, integrator="path_mis",
                         sampler=make_sampler("sobol", 16, randomizations=4))
    assert s4.stats["variance"] == "from 4 randomisations" and s4.stats["honest_variance"]
    i = renderer.render(scene, spp=4, integrator="path_mis")
    assert i.stats["sampler"] == "independent" and i.stats["honest_variance"]


class _StopAfter:
    """A thread backend that delivers the first `n` chunks and then acts as if Ctrl-C came."""

    def __init__(self, n):
        from renderer.engine import ThreadBackend

        self.inner, self.n = ThreadBackend(1), n
        self.workers = self.inner.workers

    def describe(self):
        return self.inner.describe()

    def run(self, job, ranges):
        delivered = 0
        for item in self.inner.run(job, ranges):
            if item is not None:
                if delivered == self.n:
                    raise KeyboardInterrupt
                delivered += 1
            yield item

    def close(self):
        self.inner.close()


def test_sobols_variance_is_the_spread_of_its_block_means():
    """The engine hands the film each sample's block (chunks cut across blocks and pixels):
    the variance layer is 4/3 · Σ_g (m_g − m̄)² / 16 from the four block means it returns."""
    scene = _scene(16)
    r = renderer.render(scene, spp=16, seed=9, integrator="path_mis", threads=2, chunk=700,
                        sampler="sobol")
    m = r.randomisations.astype(np.float64)                       # (4, H, W, C)
    assert m.shape[0] == 4 and r.history["group_block"] == 4
    np.testing.assert_allclose(m.mean(0), r.image, rtol=1e-5, atol=1e-7)
    expected = 4 / 3 * ((m - m.mean(0)) ** 2).sum(0) / 16
    np.testing.assert_allclose(r.variance, expected, rtol=1e-4, atol=1e-9)
    assert (r.variance > 0).mean() > 0.5


@pytest.mark.parametrize("K", [4, 1])
def test_a_render_with_randomisations_resumes_from_its_image(tmp_path, K):
    from renderer.engine import RenderInterrupted
    from renderer.engine.history import load_partial
    from renderer.engine.save import save_render

    scene = _scene(16)
    sampler = make_sampler("sobol", 16, randomizations=K)
    whole = renderer.render(scene, seed=5, integrator="path_mis", sampler=sampler, chunk=1024)
    with pytest.raises(RenderInterrupted) as stop:
        renderer.render(scene, seed=5, integrator="path_mis", sampler=sampler, chunk=1024,
                        backend=_StopAfter(1))
    assert stop.value.result.history["samples"] == 1024
    exr, _ = save_render(stop.value.result, tmp_path / "part.exr")
    resumed = renderer.render(scene, integrator="path_mis", sampler=sampler, chunk=1024,
                              resume=load_partial(exr))
    assert resumed.complete
    np.testing.assert_allclose(resumed.image, whole.image, rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(resumed.variance, whole.variance, rtol=1e-4, atol=1e-9)


def test_sobols_blocks_regroup_when_resumed_to_more_samples():
    """Blocks of 2 samples (8 spp) resumed at 16 spp (blocks of 4): old blocks 0, 1 → new 0 and
    2, 3 → new 1, sums and counts exactly."""
    from renderer.engine.history import match_variance_groups

    film = Film(2, 1, 1, replicates=4)
    film.add(np.repeat([0, 1], 8), np.arange(16.0)[None], np.tile(np.repeat(np.arange(4), 2), 2))
    old_sum, old_count = film.rep_sum.copy(), film.rep_count.copy()
    match_variance_groups(film, {"variance_groups": 4, "group_block": 2}, make_sampler("sobol", 16))
    assert film.replicates == 4
    np.testing.assert_array_equal(film.rep_sum[:2], [old_sum[0] + old_sum[1], old_sum[2] + old_sum[3]])
    np.testing.assert_array_equal(film.rep_count[:2], [old_count[0] + old_count[1],
                                                       old_count[2] + old_count[3]])
    assert not film.rep_sum[2:].any() and not film.rep_count[2:].any()
    with pytest.raises(ValueError, match="variance groups"):
        match_variance_groups(film, {"variance_groups": 4, "group_block": 4}, make_sampler("sobol", 8))


def test_an_independent_stream_draws_a_1d_and_a_2d_number_in_one_call_as_in_two():
    """`draw_1d_2d` on a stream of independent numbers draws the (3, k) rows in one call: the
    same numbers as `next_1d` then `next_2d` stacked, for odd and even k (the Generator keeps
    half of a 64-bit draw between calls), and the draws after it continue alike."""
    from renderer.samplers import IndependentStream, draw_1d_2d

    for k in (1, 6, 7, 1001):
        one, two = (IndependentStream(np.random.default_rng([9, k]), k) for _ in range(2))
        one.next_1d(), two.next_1d()
        lanes = np.arange(k)
        got = draw_1d_2d(one, lanes, k)
        expected = np.concatenate([two.next_1d(lanes)[None], two.next_2d(lanes)])
        assert np.array_equal(got, expected) and got.dtype == np.float32
        assert one.dimension == two.dimension
        assert np.array_equal(one.next_2d(), two.next_2d())


@pytest.mark.parametrize("name", ["sobol", "stratified", "multijitter", "ldsampler", "orthogonal"])
def test_a_samplers_stream_draws_a_1d_and_a_2d_number_into_one_block_as_in_two(name):
    """`draw_1d_2d` on a sampler's stream (`SampleStream.next_1d_2d`, which sobol writes row by
    row in place) gives the numbers of `next_1d` then `next_2d` stacked, bit for bit, on all
    lanes and on a subset, and the dimensions after it are the same."""
    from renderer.samplers import draw_1d_2d

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sampler = make_sampler(name, 16)
    index = np.arange(5000, 5000 + 3000)
    one, two = (sampler.stream(index, 700, 3) for _ in range(2))
    for lanes in (None, np.arange(3000)[::3]):
        one.next_2d(lanes), two.next_2d(lanes)
        k = 3000 if lanes is None else lanes.size
        got = draw_1d_2d(one, lanes, k)
        expected = np.concatenate([two.next_1d(lanes)[None], two.next_2d(lanes)])
        assert np.array_equal(got, expected) and got.dtype == np.float32 and got.shape == (3, k)
        assert one.dimension == two.dimension
        assert np.array_equal(one.next_1d(lanes), two.next_1d(lanes))

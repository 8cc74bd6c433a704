"""The engine's pieces: the chunk split, the chunk step, the ordered merge and the backends.

The same seed must give the same image bit for bit on threads, worker processes and (see
test_cluster.py) Dask, for any number of workers: chunks are seeded by their first sample and
their sums are folded into the film in chunk order.
"""
from __future__ import annotations

import pickle
import sys
import time

import numpy as np
import pytest

import renderer
from renderer.engine import ProcessBackend, RenderJob, ThreadBackend, render_chunk, render_samples
from renderer.engine.chunks import (group_chunks, merge_ranges, reduce_chunks, samples_per_pixel,
                                   split_ranges, travel_bytes)
from renderer.film import Film
from renderer.integrators import make_integrator
from renderer.integrators.base import Integrator


def _box(res=32):
    return renderer.load_builtin("cornell-box", res=res)


def test_split_ranges_cuts_the_gaps_at_chunk_multiples():
    assert split_ranges(10, chunk=4) == [(0, 4), (4, 8), (8, 10)]
    # what is done is skipped; a gap starting inside a chunk ends at the next multiple
    assert split_ranges(12, done=[(0, 3), (5, 9)], chunk=4) == [(3, 4), (4, 5), (9, 12)]
    assert split_ranges(8, done=[(0, 8)], chunk=4) == []
    # a longer target after a complete render: only new samples
    assert split_ranges(20, done=[(0, 10)], chunk=8) == [(10, 16), (16, 20)]
    assert merge_ranges([(4, 8), (0, 4), (10, 12)]) == [[0, 8], [10, 12]]


def test_samples_per_pixel_of_ranges():
    # 5 pixels; samples 3..13 cover pixels 3,4,0,1,2,3,4,0,1,2 and 13 % 5 = 3 is excluded
    np.testing.assert_array_equal(samples_per_pixel([(3, 13)], 5), [2, 2, 2, 2, 2])
    np.testing.assert_array_equal(samples_per_pixel([(0, 2), (4, 6)], 5), [2, 1, 0, 0, 1])


def test_chunk_sums_wrap_around_the_image_and_add_up():
    """A chunk that starts near the end of the image wraps to its start; its sums land on the
    right pixels (a direct accumulation of the same samples is the judge)."""
    scene = _box(8)
    integrator = make_integrator("path_bsdf")
    job = RenderJob(scene, integrator, seed=4)
    n = 64
    sums = render_chunk(job, 60, 60 + 100)  # pixels 60..63, then 0..63, then 0..31
    assert (sums.first_pixel, sums.count.size, sums.count.sum()) == (60, 64, 100)
    film = Film(8, 8)
    film.add_sums(sums.first_pixel, sums.sum, sums.sum_sq, sums.count)
    rng = np.random.default_rng(np.random.SeedSequence([4, 60]))
    pixels, o, d = scene.camera.pixel_rays(rng, np.arange(60, 160) % n)
    direct = Film(8, 8)
    direct.add(pixels, integrator.radiance(scene, o, d, rng))
    np.testing.assert_allclose(film.sum, direct.sum, rtol=1e-12)
    np.testing.assert_array_equal(film.count, direct.count)


def test_a_long_chunk_draws_the_samples_of_its_wavefronts():
    """A chunk of three wavefronts draws exactly what three one-wavefront chunks draw."""
    job = RenderJob(_box(8), make_integrator("path_bsdf"), seed=6)
    long = render_chunk(job, 50, 350, wavefront=100)   # wavefronts 50-100, 100-200, 200-300, 300-350
    film = Film(8, 8)
    for a, b in ((50, 100), (100, 200), (200, 300), (300, 350)):
        s = render_chunk(job, a, b, wavefront=100)
        film.add_sums(s.first_pixel, s.sum, s.sum_sq, s.count)
    whole = Film(8, 8)
    whole.add_sums(long.first_pixel, long.sum, long.sum_sq, long.count)
    np.testing.assert_allclose(whole.sum, film.sum, rtol=1e-12)
    np.testing.assert_array_equal(whole.count, film.count)


def test_chunk_sums_travel_compactly_and_come_back_exactly():
    job = RenderJob(_box(16), make_integrator("path"), seed=8)
    for start, stop in ((10, 200), (0, 256), (5, 600)):   # one sample per pixel, and wrapping
        sums = render_chunk(job, start, stop)
        wire = pickle.dumps(sums)
        back = pickle.loads(wire)
        for name in ("sum", "sum_sq", "count"):
            np.testing.assert_array_equal(getattr(back, name), getattr(sums, name))
        if stop - start <= 256:
            assert len(wire) < 16 * (stop - start) + 1000   # float32 values, not three float64 sums


def test_film_from_mean_inverts_mean_and_variance():
    rng = np.random.default_rng(1)
    film = Film(3, 2)
    pixels = rng.integers(0, 6, 500)
    film.add(pixels, rng.exponential(1.0, (3, 500)).astype(np.float32))
    back = Film.from_mean(3, 2, film.mean(), film.variance_of_mean(), film.count)
    np.testing.assert_allclose(back.sum, film.sum, rtol=1e-6)
    np.testing.assert_allclose(back.sum_sq, film.sum_sq, rtol=1e-5)


def test_a_scene_pickles_without_its_bvh_and_rebuilds():
    scene = _box(8).build()
    copy = pickle.loads(pickle.dumps(scene))
    assert copy._accel is None and not hasattr(copy, "tri_p0")
    copy.build()
    np.testing.assert_array_equal(copy.tri_p0, scene.tri_p0)


class _WideRangeSlowly(Integrator):
    """Values ±1e17 beside 1 and 3, so that float64 sums depend on the order of the terms even
    after the mean is rounded to float32, and chunks that take a random time, so that they come
    back out of order."""

    name = "wide-range-test"
    defaults = {}

    def radiance(self, scene, origins, directions, rng):
        time.sleep(float(rng.random()) * 0.03)
        values = np.array([1e17, -1e17, 1.0, 3.0], np.float32)
        return values[rng.integers(0, 4, (3, origins.shape[1]))]


def test_chunks_that_come_back_out_of_order_are_merged_in_order(monkeypatch):
    """With order-sensitive sums and shuffled completion, 1 and 4 threads still agree bit for
    bit (merging in the order chunks come back does not), and every group is reduced in chunk
    order (its float64 sums would otherwise be associated differently)."""
    from renderer.engine import render as render_module

    orders = []

    def recording(chunks, n_pixels):
        orders.append([c.start for c in chunks])
        return reduce_chunks(chunks, n_pixels)

    monkeypatch.setattr(render_module, "reduce_chunks", recording)
    scene = _box(8)
    for group in (1, 3):    # chunks merged one by one, and in groups of three chunks
        one, four = (render_samples(scene, _WideRangeSlowly(), spp=64, seed=2, chunk=97,
                                    group=group, backend=ThreadBackend(n)) for n in (1, 4))
        np.testing.assert_array_equal(one.image, four.image)
        np.testing.assert_array_equal(one.variance, four.variance)
    assert len(orders) == 2 * (43 + 15) and all(o == sorted(o) for o in orders)


def test_processes_give_the_image_of_threads_bit_for_bit():
    scene = _box(32)
    integrator = make_integrator("path")
    threads = render_samples(scene, integrator, spp=4, seed=9, chunk=1500,
                             backend=ThreadBackend(2))
    procs = render_samples(scene, integrator, spp=4, seed=9, chunk=1500,
                           backend=ProcessBackend(2))
    assert procs.stats["backend"] == "2 processes" and procs.stats["chunks"] == 3
    np.testing.assert_array_equal(threads.image, procs.image)
    np.testing.assert_array_equal(threads.variance, procs.variance)
    # the workers count their own rays: the same number as the threads sharing one scene, when
    # these trace one chunk at a time too (chunks traced together may trace a few rays of ended
    # paths, `BouncePlan.carry`)
    integrator.stacks_wavefronts = False
    threads = render_samples(scene, integrator, spp=4, seed=9, chunk=1500,
                             backend=ThreadBackend(2))
    assert procs.stats["rays"] == threads.stats["rays"]


def test_backend_arguments():
    with pytest.raises(ValueError, match="threads"):
        ThreadBackend(0)
    with pytest.raises(ValueError, match="processes"):
        ProcessBackend(0)
    with pytest.raises(ValueError, match="chunk"):
        split_ranges(10, chunk=0)


def test_a_group_of_chunks_reduces_to_the_sums_of_its_samples():
    """A contiguous group is the chunk of its whole range (and travels as compactly); a group
    with gaps covers the whole image and keeps its ranges."""
    job = RenderJob(_box(8), _WideRangeSlowly(), seed=4)
    P = 64
    parts = [render_chunk(job, a, b) for a, b in ((10, 40), (40, 60), (60, 130))]
    group = reduce_chunks(parts, P)
    direct = Film(P, 1)
    for c in parts:
        direct.add_sums(c.first_pixel, c.sum, c.sum_sq, c.count)
    assert (group.start, group.stop, group.first_pixel, group.parts) == (10, 130, 10, None)
    assert group.count.size == P and group.samples == 120
    for name in ("sum", "sum_sq", "count"):
        rolled = np.roll(getattr(direct, name), -10, axis=-1)
        np.testing.assert_array_equal(getattr(group, name), rolled)
    small = reduce_chunks(parts[:2], P)
    assert small.count.size == 50 and len(pickle.dumps(small)) < 16 * 50 + 1000
    back = pickle.loads(pickle.dumps(small))
    np.testing.assert_array_equal(back.sum_sq, small.sum_sq)
    gaps = reduce_chunks([parts[0], parts[2]], P)
    assert gaps.ranges == [(10, 40), (60, 130)] and gaps.samples == 100
    assert gaps.first_pixel == 0 and gaps.count.sum() == 100
    assert group_chunks(13, 4) == [range(0, 4), range(4, 8), range(8, 12), range(12, 13)]
    for sums in parts + [group, small, gaps]:   # what the Dask backend weighs groups by
        estimate = travel_bytes(sums.ranges, P, 3)
        assert estimate <= len(pickle.dumps(sums)) < estimate + 1000


def test_each_chunk_counts_its_own_rays_while_other_threads_trace():
    """Three threads trace chunks of one scene at once: the chunks' own ray counts add up to
    the scene's total, none counts another's rays."""
    scene = _box(16)
    # one chunk at a time (chunks traced together may trace a few rays of ended paths)
    integrator = make_integrator("path")
    integrator.stacks_wavefronts = False
    result = render_samples(scene, integrator, spp=16, seed=3, chunk=256,
                            backend=ThreadBackend(3))
    scene.build()
    job = RenderJob(scene, integrator, seed=3)
    alone = sum(render_chunk(job, a, b).rays for a, b in split_ranges(16 * 256, chunk=256))
    assert result.stats["rays"] == alone


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_the_allocator_thresholds_are_set_through_the_processs_own_c_library():
    from renderer.engine import heap

    assert heap.keep_freed_memory() is True


def test_film_places_are_the_pixels_modulo_the_image_from_the_chunks_first_pixel():
    """`film_places` is (pixel − first) mod P for every pixel and every first pixel of a chunk,
    the ends included (first 0 and P − 1, the pixel equal to first, the last pixel)."""
    from renderer.engine.chunks import film_places

    P = 97
    pixels = np.arange(P, dtype=np.int64)
    for first in (0, 1, 40, P - 1):
        places = film_places(pixels, first, P)
        assert places.dtype == np.int64
        assert np.array_equal(places, (pixels - first) % P)

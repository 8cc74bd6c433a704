"""Wavefronts traced as one batch (engine/stacked.py) give the samples and sums of tracing them
one by one, bit for bit: the batch's stream hands each draw to the wavefronts' own streams.
(Not the same ray count: a batch may trace the rays of a few ended paths along with the others
where lone wavefronts compact them away, `BouncePlan.carry`.)"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.engine import RenderJob, ThreadBackend, render_samples
from renderer.engine.chunks import chunk_rng, render_chunks
from renderer.engine.stacked import StackedStream
from renderer.integrators import make_integrator
from renderer.samplers import IndependentSampler, StratifiedSampler, draw_1d_2d


def _streams(kind, sizes, seed=4):
    sampler = IndependentSampler(4) if kind == "independent" else StratifiedSampler(16)
    starts = np.cumsum([0] + list(sizes))
    return [sampler.stream(np.arange(a, a + n), 64, seed, chunk_rng(seed, int(a)))
            for a, n in zip(starts, sizes)]


@pytest.mark.parametrize("kind", ["independent", "stratified"])
def test_a_batch_draws_what_each_wavefront_draws_for_its_lanes(kind):
    sizes = [7, 5, 9]
    alone, together = _streams(kind, sizes), _streams(kind, sizes)
    batch = StackedStream(together, sizes)
    # draws for every lane, then for fewer lanes (the second wavefront's paths all ended),
    # the way a bounce makes them: a 1D + 2D pair and a 1D draw
    lane_sets = [None, np.array([0, 2, 3, 6, 7, 9, 11, 12, 15, 20]), np.array([1, 3, 12, 14, 20])]
    for lanes in lane_sets:
        got = [draw_1d_2d(batch, lanes, 21), batch.next_1d(lanes), batch.next_2d(lanes)]
        parts = []
        for k, (s, n) in enumerate(zip(alone, sizes)):
            a = int(np.sum(sizes[:k]))
            own = None if lanes is None else lanes[(lanes >= a) & (lanes < a + n)] - a
            if own is not None and own.size == 0:
                continue
            parts.append([draw_1d_2d(s, own, n), s.next_1d(own), s.next_2d(own)])
        for i, g in enumerate(got):
            np.testing.assert_array_equal(g, np.concatenate([p[i] for p in parts], axis=-1))
    assert batch.dimension == 4 * len(lane_sets)


@pytest.mark.parametrize("integrator, sampler", [("path", None), ("path", StratifiedSampler(16)),
                                                 ("path_bsdf", None), ("path_nee", StratifiedSampler(16))])
def test_chunks_traced_as_one_batch_have_the_sums_of_chunks_traced_alone(integrator, sampler):
    scene = renderer.load_builtin("cornell-box", res=16)
    job = RenderJob(scene, make_integrator(integrator), seed=5, sampler=sampler)
    # chunks of two and of one wavefront, the last one short
    ranges = [(0, 600), (600, 900), (900, 1100)]
    alone = render_chunks(job, ranges, wavefront=300, stack=1)
    for stack in (2, 3):
        together = render_chunks(job, ranges, wavefront=300, stack=stack)
        for a, b in zip(alone, together):
            assert (a.start, a.stop, a.first_pixel) == (b.start, b.stop, b.first_pixel)
            np.testing.assert_array_equal(a.sum, b.sum)
            np.testing.assert_array_equal(a.sum_sq, b.sum_sq)
            np.testing.assert_array_equal(a.count, b.count)


def test_threads_taking_chunks_together_render_the_image_of_one_chunk_at_a_time():
    scene = renderer.load_builtin("cornell-box", res=16)
    together = make_integrator("path")
    alone = make_integrator("path")
    alone.stacks_wavefronts = False
    kw = dict(spp=8, seed=2, chunk=256, backend=ThreadBackend(2))
    a, b = render_samples(scene, together, **kw), render_samples(scene, alone, **kw)
    np.testing.assert_array_equal(a.image, b.image)
    np.testing.assert_array_equal(a.variance, b.variance)

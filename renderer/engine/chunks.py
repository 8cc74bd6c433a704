"""The pure step of the engine: one chunk of camera samples in, its film sums out.

A render of `spp` samples per pixel over P pixels draws the camera samples s = 0, 1, …, spp·P − 1;
sample s belongs to pixel s mod P, so any run of consecutive samples covers the image evenly.
A chunk is a half-open range [start, stop) of sample indices, one task for a backend. It is
traced in wavefronts of at most `CHUNK` samples, cut at multiples of `CHUNK`; a wavefront's random
numbers come from the sampler's stream for its sample indices (renderer/samplers/): the
independent sampler draws from the wavefront's own generator,
`default_rng(SeedSequence([seed, first sample]))`, the others hash (seed, pixel, sample,
dimension). The samples depend only on the seed and where the wavefronts start, never on which
thread, process or machine renders them, and no two wavefronts of one image share random
numbers because no two start at the same sample.

A particle tracer (an integrator with `splats = True`, integrators/ptracer.py) numbers its
light paths the same way — sample s is one light path, drawn with the stream of sample s — but
each path may land anywhere on the film: its chunk's sums cover the whole image, every pixel
counting every path of the chunk (`render_chunk` gives it a film of the whole image). They reduce by summation like any
other chunk's, in the same fixed order.

`render_chunk` reads nothing but its arguments and returns plain arrays, so that the same
function runs in a thread, in a worker process or on a Dask worker.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np

from ..accel import thread_counts as embree_counts
from ..film import Film
from .heap import keep_freed_memory
from .stacked import StackedStream

#: camera samples per chunk (and per wavefront, the batch one numpy call shades): large enough
#: that numpy's per-call overhead is small, small enough that a wavefront's arrays stay in memory
CHUNK = 1 << 16
#: wavefronts traced as one batch (`render_chunks`, engine/stacked.py) by an integrator that allows
#: it: the same samples and sums, with the fixed cost of each bounce shared by twice the lanes
STACK = 2
#: chunks per group of the reduction: a Dask worker adds a group's chunk sums before they travel
#: to the client, which then receives one film per group instead of one per chunk
GROUP = 8


@dataclass
class RenderJob:
    """What every worker needs, sent to it once: the scene (unbuilt: the BVH is rebuilt on the
    worker, never pickled), the integrator, the seed and the sampler (None: independent)."""

    scene: object
    integrator: object
    seed: int
    sampler: object = None


@dataclass
class ChunkSums:
    """The film sums of the samples [start, stop).

    The chunk touches the m = min(stop − start, P) pixels first_pixel, first_pixel + 1, … (mod P);
    sum, sum_sq: (channels, m) float64 sums of the values and of their squares; count: (m,)
    samples per pixel. rays / embree_s: rays traced and seconds inside Embree while rendering
    the chunk (exact when a process renders one chunk at a time); seconds: wall time of the
    chunk on its worker; cpu_s: CPU time of the thread that rendered it.
    rep_sum (K, channels, m), rep_count (K, m): the same sums per randomisation, when the sampler
    has K ≥ 2 of them (else None).
    parts: the sample ranges summed, when they are not the one range [start, stop) (the sum of
    a group of chunks with gaps between them, `reduce_chunks`); None otherwise.
    splatted: the sums of light paths (a particle tracer): they cover every pixel (first_pixel
    0, m = P) and every pixel counts every path; image_sum_sq (channels,) then holds Σ over the
    paths of their squared image sums (`Film.image_sum_variance`).
    """

    start: int
    stop: int
    first_pixel: int
    sum: np.ndarray
    sum_sq: np.ndarray
    count: np.ndarray
    non_finite: int = 0
    rays: int = 0
    embree_s: float = 0.0
    seconds: float = 0.0
    cpu_s: float = 0.0
    rep_sum: np.ndarray | None = None
    rep_count: np.ndarray | None = None
    parts: list | None = None
    splatted: bool = False
    image_sum_sq: np.ndarray | None = None

    @property
    def ranges(self) -> list[tuple[int, int]]:
        """The sample ranges these sums hold."""
        return list(self.parts) if self.parts is not None else [(self.start, self.stop)]

    @property
    def samples(self) -> int:
        return sum(b - a for a, b in self.ranges)

    def __getstate__(self):
        # what travels back from a worker: a chunk with at most one sample per pixel (the usual
        # case) sends only its float32 values, 12 bytes a sample instead of 56; the sums are
        # rebuilt exactly (the sum is 0 + float64(v), the sum of squares float64(v)²)
        state = dict(self.__dict__)
        if self.parts is None and not self.splatted and self.samples <= self.count.size:
            state["sum"] = self.sum.astype(np.float32)
            del state["sum_sq"], state["count"]
        return state

    def __setstate__(self, state):
        if "count" not in state:
            state["sum"] = state["sum"].astype(np.float64)
            state["sum_sq"] = np.square(state["sum"])
            state["count"] = np.ones(state["sum"].shape[1])
        self.__dict__.update(state)


def chunk_rng(seed: int, start: int) -> np.random.Generator:
    """The generator of the chunk that starts at sample `start`."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(start)]))


_build_lock = threading.Lock()


def job_sampler(job: RenderJob):
    """The job's sampler (None: the independent one)."""
    if job.sampler is None:
        from ..samplers import IndependentSampler
        return IndependentSampler(1)
    return job.sampler


def wavefront_streams(job: RenderJob, sampler, start: int, stop: int, wavefront: int,
                      n_pixels: int):
    """(a, b, the sample stream of [a, b)) for the wavefronts of the samples [start, stop),
    cut at multiples of `wavefront`."""
    for a, b in split_ranges(stop, [(0, start)], wavefront):
        yield a, b, sampler.stream(np.arange(a, b), n_pixels, job.seed, chunk_rng(job.seed, a))


def film_places(pixels: np.ndarray, first: int, n_pixels: int) -> np.ndarray:
    """(pixels − first) mod n_pixels: the places (n,) int64 in a chunk's film of the pixels
    (n,) in [0, n_pixels) of its samples, the film starting at pixel `first` (0 ≤ first <
    n_pixels). The difference lies in (−n_pixels, n_pixels): the negative ones wrap by one
    n_pixels (numpy's % on int64 costs about as much as the camera's rays)."""
    places = pixels - first
    places += n_pixels * (places < 0)
    return places


def render_chunk(job: RenderJob, start: int, stop: int, wavefront: int = CHUNK,
                 stack: int = STACK) -> ChunkSums:
    """Render the camera samples [start, stop) of `job` and return their film sums.

    A chunk longer than `wavefront` is traced as consecutive wavefronts cut at multiples of
    `wavefront`, each seeded by its own first sample and added to the chunk's film in order: the
    samples drawn do not depend on the chunk size, only the grouping of the float64 sums does.
    Up to `stack` of them are traced as one batch (`render_chunks`). A particle tracer's chunk
    is the light paths [start, stop), splatted into a film of the whole image (see the module
    docstring), with the same wavefronts and streams.
    """
    return render_chunks(job, [(start, stop)], wavefront, stack)[0]


def stacks(integrator) -> bool:
    """Whether the integrator's radiance of a batch of wavefronts is that of each wavefront
    alone (engine/stacked.py): it says so, and writes the camera's film (no splats)."""
    return bool(getattr(integrator, "stacks_wavefronts", False)) and not getattr(integrator, "splats", False)


def render_chunks(job: RenderJob, ranges: list[tuple[int, int]], wavefront: int = CHUNK,
                  stack: int = STACK) -> list[ChunkSums]:
    """`render_chunk` of each range (start, stop) of `ranges`, in order, with up to `stack`
    consecutive wavefronts (of one chunk or of several) traced as one batch when the integrator
    `stacks`: every sample, every chunk's film and the order of its adds are those of tracing
    the wavefronts one by one, so the sums are the same bit for bit; only the fixed cost of a
    bounce is shared. The chunks' seconds, CPU seconds, rays and Embree seconds, measured over
    the whole call, are shared out in proportion to their samples.
    """
    # once per process: the bounces' temporaries reuse freed memory (heap.py), same numbers
    keep_freed_memory()
    t0, cpu0 = time.perf_counter(), time.thread_time()
    scene, integrator = job.scene, job.integrator
    with _build_lock:
        # a worker builds its BVH on the first chunk it renders, once
        scene.build()
    cam = scene.camera
    n_pixels = cam.width * cam.height
    # this thread's own counts: other chunks may be traced by other threads of the process;
    # over every BVH, the emitters' own (a sphere light's cone cast) with the scene's
    rays0, embree0 = embree_counts()
    sampler = job_sampler(job)
    # the film keeps the sampler's variance groups apart (randomisations, or sobol's blocks)
    K = sampler.variance_groups
    splats = getattr(integrator, "splats", False)
    films, firsts = [], []
    for start, stop in ranges:
        if splats:
            # a light path may land on any pixel: the film of the whole image
            firsts.append(0)
            films.append(Film(cam.width, cam.height, len(integrator.channels), K))
        else:
            # the chunk's own film over its m pixels, indexed from first_pixel
            firsts.append(start % n_pixels)
            films.append(Film(min(stop - start, n_pixels), 1, len(integrator.channels), K))
    waves = [(k, a, b, stream) for k, (start, stop) in enumerate(ranges)
             for a, b, stream in wavefront_streams(job, sampler, start, stop, wavefront, n_pixels)]
    per_batch = max(1, int(stack)) if stacks(integrator) else 1
    for w in range(0, len(waves), per_batch):
        batch = waves[w:w + per_batch]
        if splats:
            (k, a, b, stream), = batch
            path, pixels, values = integrator.splat(scene, stream, b - a)
            films[k].add_splats(b - a, path, pixels, values, stream.group)
            continue
        rays = [cam.pixel_rays(stream, stream.pixel) for _, _, _, stream in batch]
        if len(batch) == 1:
            (_, o, d), = rays
            stream = batch[0][3]
        else:
            o = np.concatenate([r[1] for r in rays], axis=1)
            d = np.concatenate([r[2] for r in rays], axis=1)
            stream = StackedStream([wave[3] for wave in batch], [wave[2] - wave[1] for wave in batch])
        values = integrator.radiance(scene, o, d, stream)
        at = 0
        for (k, a, b, part), (pixels, _, _) in zip(batch, rays):
            films[k].add(film_places(pixels, firsts[k], n_pixels), values[:, at:at + b - a], part.group)
            at += b - a
    rays1, embree1 = embree_counts()
    seconds, cpu_s = time.perf_counter() - t0, time.thread_time() - cpu0
    total = sum(stop - start for start, stop in ranges)
    shares = [(stop - start) / total for start, stop in ranges]
    # the rays as whole numbers that add up to the call's count
    ray_ends = [round((rays1 - rays0) * x) for x in np.cumsum(shares)]
    ray_counts = np.diff([0] + ray_ends)
    return [ChunkSums(start, stop, first, film.sum, film.sum_sq, film.count, film.non_finite,
                      int(n_rays), (embree1 - embree0) * share, seconds * share, cpu_s * share,
                      film.rep_sum if K > 1 else None, film.rep_count if K > 1 else None,
                      splatted=splats, image_sum_sq=film.image_sum_sq if splats else None)
            for (start, stop), first, film, share, n_rays in zip(ranges, firsts, films, shares, ray_counts)]


def group_chunks(n_chunks: int, fan_in: int = GROUP) -> list[range]:
    """The chunk indices 0 … n_chunks − 1 in consecutive groups of `fan_in`: the fixed shape of
    the reduction (`reduce_chunks` within a group, then the groups in order)."""
    if fan_in < 1:
        raise ValueError(f"the group size must be at least 1 chunk, got {fan_in}")
    return [range(g, min(g + fan_in, n_chunks)) for g in range(0, n_chunks, fan_in)]


def reduce_chunks(chunks: list[ChunkSums], n_pixels: int) -> ChunkSums:
    """The film sums of a group of chunks, added in the order given (chunk order).

    The float64 sums are associated as ((c0 + c1) + c2) + …, whatever adds them: a worker
    next to the chunks or the render loop, so that the image is the same bit for bit. The
    result covers the pixels the chunks touch: the window of one run of consecutive samples
    [start, stop), or the whole image when the group has gaps (after a resume).
    """
    if len(chunks) == 1:
        return chunks[0]
    ranges = [r for c in chunks for r in c.ranges]
    contiguous = all(ranges[k][1] == ranges[k + 1][0] for k in range(len(ranges) - 1))
    start, stop = ranges[0][0], ranges[-1][1]
    c0 = chunks[0]
    # splatted sums cover the whole image whatever their samples
    whole = not contiguous or c0.splatted
    m = n_pixels if whole else min(stop - start, n_pixels)
    first = 0 if whole else start % n_pixels
    K = 1 if c0.rep_sum is None else c0.rep_sum.shape[0]
    film = Film(m, 1, c0.sum.shape[0], K)
    for c in chunks:
        film.add_sums((c.first_pixel - first) % n_pixels, c.sum, c.sum_sq, c.count, c.non_finite,
                      c.rep_sum, c.rep_count, c.image_sum_sq)
    return ChunkSums(start, stop, first, film.sum, film.sum_sq, film.count, film.non_finite,
                     sum(c.rays for c in chunks), sum(c.embree_s for c in chunks),
                     sum(c.seconds for c in chunks), sum(c.cpu_s for c in chunks),
                     film.rep_sum if K > 1 else None, film.rep_count if K > 1 else None,
                     None if contiguous else ranges, c0.splatted, film.image_sum_sq)


def travel_bytes(ranges: list[tuple[int, int]], n_pixels: int, channels: int) -> int:
    """About how many bytes the sums of these sample ranges take on the wire, as one
    `ChunkSums` (one chunk, or the group `reduce_chunks` makes of them): float32 values when a
    single run of at most one sample per pixel, else float64 sums and sums of squares and a
    count per pixel touched."""
    samples = sum(b - a for a, b in ranges)
    contiguous = all(ranges[k][1] == ranges[k + 1][0] for k in range(len(ranges) - 1))
    pixels = min(samples, n_pixels) if contiguous else n_pixels
    if contiguous and samples <= n_pixels:
        return 4 * channels * samples
    return (16 * channels + 8) * pixels


def split_ranges(total: int, done=(), chunk: int = CHUNK) -> list[tuple[int, int]]:
    """The sample ranges of [0, total) not in `done` (sorted disjoint [a, b) ranges), cut into
    chunks at multiples of `chunk`, in order."""
    if chunk < 1:
        raise ValueError(f"chunk must be at least 1 sample, got {chunk}")
    gaps, at = [], 0
    for a, b in sorted(done):
        if a > at:
            gaps.append((at, min(a, total)))
        at = max(at, b)
        if at >= total:
            break
    if at < total:
        gaps.append((at, total))
    out = []
    for a, b in gaps:
        cut = a
        while cut < b:
            nxt = min((cut // chunk + 1) * chunk, b)
            out.append((cut, nxt))
            cut = nxt
    return out


def merge_ranges(ranges) -> list[list[int]]:
    """Sorted, disjoint [a, b) ranges, adjacent ones joined (the compact form of what is done)."""
    out = []
    for a, b in sorted(ranges):
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([int(a), int(b)])
    return out


def samples_per_pixel(ranges, n_pixels: int) -> np.ndarray:
    """(P,) how many samples of the ranges fall on each pixel (sample s is pixel s mod P)."""
    count = np.zeros(n_pixels, np.int64)
    for a, b in ranges:
        full, rest = divmod(b - a, n_pixels)
        count += full
        first = a % n_pixels
        end = first + rest
        count[first:min(end, n_pixels)] += 1
        if end > n_pixels:
            count[:end - n_pixels] += 1
    return count

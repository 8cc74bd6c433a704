"""The render loop: the chunks of an image handed to a backend, their sums merged in chunk order.

The samples of a render are cut into chunks of `CHUNK` samples (see `chunks.py`); a backend —
threads (the default), worker processes or a Dask cluster — renders them in any order, and the
loop folds each chunk's sums into the film strictly in chunk order (holding early arrivals back).
The float64 sums are therefore added in the same order whatever renders them: the same seed
gives the same image bit for bit on every backend and for every number of workers.

A render stops early, keeping every chunk that came back, on Ctrl-C (`RenderInterrupted`, a
KeyboardInterrupt carrying the partial result), at `time_limit` seconds (a normal result whose
history says so) or when a Dask scheduler is lost (`RenderLost`). The history (`history.py`)
records which sample ranges are done, so that `resume` renders only the missing ones.
"""
from __future__ import annotations

import datetime
import time
from dataclasses import dataclass, field

import numpy as np

from ..film import Film
from .chunks import CHUNK, GROUP, RenderJob, group_chunks, merge_ranges, reduce_chunks, split_ranges
from .cluster import SchedulerLost
from .interrupt import CtrlCBetweenChunks
from .threads import ThreadBackend


@dataclass
class RenderResult:
    """image: (H, W, C) float32 per-pixel mean; variance: (H, W, C) float32 variance of that mean;
    channels: the names of the C channels; stats: timing and throughput figures; history: what
    the image holds (seed, sample ranges done, one entry per run), stored in its EXR header;
    randomisations: (G, H, W, C) float32 the pixel mean of each of a sampler's G ≥ 2 variance
    groups (its randomisations, or sobol's blocks; None for one), stored as layers so that such
    a render can be resumed.
    """

    image: np.ndarray
    variance: np.ndarray
    channels: tuple
    stats: dict = field(default_factory=dict)
    history: dict = field(default_factory=dict)
    randomisations: np.ndarray | None = None

    def __iter__(self):
        # so that `image, variance = render(...)` works
        return iter((self.image, self.variance))

    def __len__(self):
        return 2

    def __getitem__(self, index):
        """`result[0]` is the image, `result[1]` the variance (as when unpacked)."""
        return (self.image, self.variance)[index]

    def layer(self, prefix: str) -> np.ndarray:
        """The channels `prefix.C` (an AOV: `nn` gives nn.X, nn.Y, nn.Z; `dd.y` gives dd.y.T),
        as (H, W, k)."""
        idx = [i for i, c in enumerate(self.channels) if c.rsplit(".", 1)[0] == prefix]
        if not idx:
            raise KeyError(f"no layer '{prefix}' in {self.channels}")
        return self.image[..., idx]

    @property
    def complete(self) -> bool:
        return self.history.get("samples") == self.history.get("target_samples")


class RenderInterrupted(KeyboardInterrupt):
    """Ctrl-C during a render; `result` holds the chunks that were done."""

    def __init__(self, result: RenderResult):
        super().__init__("render interrupted")
        self.result = result


class RenderLost(RuntimeError):
    """The backend broke (a lost Dask scheduler); `result` holds the chunks that were done."""

    def __init__(self, message: str, result: RenderResult):
        super().__init__(message)
        self.result = result


@dataclass
class Partial:
    """An earlier render to continue: its film sums and its history (see `history.py`)."""

    film: Film
    history: dict


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _items(backend, job, ranges, groups):
    """("chunk", i, ChunkSums or None) and ("group", g, ChunkSums) as a backend finishes them,
    None while nothing finishes: a backend that reduces groups on its workers (`run_grouped`)
    reports its chunks without their sums, and then each group's sums."""
    grouped = getattr(backend, "run_grouped", None)
    if grouped is not None:
        yield from grouped(job, ranges, groups)
        return
    for item in backend.run(job, ranges):
        yield None if item is None else ("chunk", item[0], item[1])


def render_samples(scene, integrator, spp: int | None = None, seed: int = 0, threads: int = 2,
                   progress: bool = False, backend=None, time_limit: float | None = None,
                   resume: Partial | None = None, chunk: int = CHUNK,
                   sampler=None, group: int = GROUP) -> RenderResult:
    """Render `scene` with `integrator` (see `renderer.render`).

    sampler: a `renderer.samplers.Sampler` (default: independent); spp: samples per pixel,
    overriding the sampler's count (rounded by the sampler's rule); one of the two is needed.
    backend: a `ThreadBackend` (default, `threads` threads), `ProcessBackend` or `DaskBackend`.
    time_limit: seconds after which no further chunk is waited for. resume: a `Partial` whose
    samples are kept (its seed is used); spp is then the total to reach. chunk: samples per chunk
    (one task of a backend; traced in wavefronts of at most `CHUNK`): the same seed and chunk
    give the same image on every backend. group: chunks per group of the reduction (the sums of
    a group are added first, on a Dask worker, then the groups in order); the same seed, chunk
    and group give the same image on every backend.
    """
    from ..samplers import IndependentSampler

    if sampler is None:
        if spp is None:
            raise ValueError("render_samples needs spp or a sampler")
        if spp < 1:
            raise ValueError(f"spp must be at least 1, got {spp}")
        sampler = IndependentSampler(spp)
    elif spp is not None and spp != sampler.sample_count:
        sampler = sampler.with_sample_count(spp)
    spp = sampler.sample_count
    if time_limit is not None and time_limit <= 0:
        raise ValueError(f"the time limit must be positive, got {time_limit}")
    backend = backend or ThreadBackend(threads)
    scene.build()
    check = getattr(integrator, "check_render", None)
    if check is not None:
        # what an integrator refuses to render is said before any chunk starts
        check(scene, spp)
    cam = scene.camera
    n_pixels = cam.width * cam.height
    total = n_pixels * spp
    channels = len(integrator.channels)
    if resume is not None:
        from .history import check_resumable, match_variance_groups

        check_resumable(resume.history, scene, integrator, sampler)
        seed, film = int(resume.history["seed"]), resume.film
        match_variance_groups(film, resume.history, sampler)
        done = [tuple(r) for r in resume.history["done"]]
        runs = list(resume.history.get("runs", []))
    else:
        film, done, runs = Film(cam.width, cam.height, channels, sampler.variance_groups), [], []
    before = sum(b - a for a, b in done)
    ranges = split_ranges(total, done, chunk)
    job = RenderJob(scene, integrator, int(seed), sampler)
    bar = None
    if progress and ranges:
        from tqdm import tqdm
        bar = tqdm(total=sum(b - a for a, b in ranges), unit="spl", unit_scale=True,
                   desc=f"{integrator.name}", leave=False)
    groups = group_chunks(len(ranges), group)
    group_of = {i: g for g, members in enumerate(groups) for i in members}
    # chunk sums waiting for the rest of their group, and group sums waiting for their turn
    waiting, reduced, merged, stopped, lost = {}, {}, 0, "complete", None
    rays = embree_s = busy_s = cpu_s = 0.0
    t0 = time.perf_counter()
    deadline = None if time_limit is None else t0 + time_limit

    def fold(s):
        film.add_sums(s.first_pixel, s.sum, s.sum_sq, s.count, s.non_finite, s.rep_sum,
                      s.rep_count, s.image_sum_sq)
        done.extend(s.ranges)

    def account(s):
        nonlocal rays, embree_s, busy_s, cpu_s
        rays += s.rays
        embree_s += s.embree_s
        busy_s += s.seconds
        cpu_s += s.cpu_s

    def take(kind, k, sums):
        """Book one item of the backend: a chunk (with its sums, or without when its group is
        reduced on the workers) or a reduced group; then merge whatever is next in group order."""
        nonlocal merged
        if kind == "chunk":
            if bar is not None:
                bar.update(ranges[k][1] - ranges[k][0])
            if sums is not None:
                # a chunk that came back whole: its group is reduced here, in chunk order
                account(sums)
                g = group_of[k]
                waiting.setdefault(g, {})[k] = sums
                if len(waiting[g]) == len(groups[g]):
                    parts = waiting.pop(g)
                    reduced[g] = reduce_chunks([parts[i] for i in groups[g]], n_pixels)
        else:
            # a group reduced on the workers
            account(sums)
            reduced[k] = sums
        # merge in group order: the sums are added in the same order on every backend
        while merged in reduced:
            fold(reduced.pop(merged))
            merged += 1

    stream = _items(backend, job, ranges, groups) if ranges else iter(())
    ctrl_c = CtrlCBetweenChunks()
    try:
        with ctrl_c:
            for item in stream:
                if item is not None:
                    take(*item)
                if merged == len(groups):
                    continue
                if ctrl_c.requested:
                    # Ctrl-C, recorded by the handler: stop between two items, every chunk taken
                    # so far booked (interrupt.py says why not in the middle of one)
                    stopped = "interrupted"
                    break
                if deadline is not None and time.perf_counter() >= deadline:
                    stopped = "time limit"
                    break
    except KeyboardInterrupt:
        stopped = "interrupted"
    except SchedulerLost as exc:
        stopped, lost = "scheduler lost", str(exc)
    finally:
        if hasattr(stream, "close"):
            stream.close()
        if bar is not None:
            bar.close()
    # what came back before a stop is done too: groups out of turn, then the chunks of groups
    # that did not finish (and those a backend still holds for them)
    for g in sorted(reduced):
        fold(reduced[g])
    if stopped != "complete" and lost is None and hasattr(backend, "salvage"):
        for i, sums in backend.salvage():
            account(sums)
            waiting.setdefault(group_of[i], {})[i] = sums
    for g in sorted(waiting):
        for i in sorted(waiting[g]):
            fold(waiting[g][i])
    elapsed = time.perf_counter() - t0
    film.warn_non_finite(f"render of {scene.source} with {integrator.name}")
    done = merge_ranges(done)
    samples = sum(b - a for a, b in done)
    new = samples - before
    runs.append({"samples": int(new), "time_s": round(elapsed, 3), "backend": backend.describe(),
                 "stopped": stopped, "finished": _now()})
    history = {"seed": int(seed),
               "wavefront_seed": f"SeedSequence([seed, first sample]), wavefronts cut at "
                                 f"multiples of {CHUNK} samples",
               "target_samples": int(total), "target_spp": int(spp), "samples": int(samples),
               "spp": samples / n_pixels, "done": done, "scene": str(scene.source),
               "integrator": repr(integrator), "sampler": sampler.identity(),
               "resolution": [cam.width, cam.height],
               "runs": runs}
    workers = backend.workers
    stats = {"time_s": elapsed, "spp": samples / n_pixels, "samples": int(new), "rays": int(rays),
             "threads": workers, "workers": workers, "backend": backend.describe(),
             "samples_per_s": new / elapsed if elapsed > 0 else 0.0,
             "rays_per_s": rays / elapsed if elapsed > 0 else 0.0,
             # share of the workers' wall time spent inside Embree
             "embree_share": embree_s / (workers * elapsed) if elapsed > 0 else 0.0,
             "non_finite_samples": film.non_finite, "integrator": repr(integrator),
             "stopped": stopped, "chunks": len(ranges),
             # worker time inside render_chunk, and the rest of the workers' wall time per
             # chunk: scheduling, sending, merging, waiting (the backend's per-task overhead)
             "busy_s": busy_s, "cpu_s": cpu_s,
             "overhead_per_chunk_s": (workers * elapsed - busy_s) / len(ranges) if ranges else 0.0,
             "sampler": sampler.name, "randomizations": sampler.randomizations,
             "variance": sampler.variance_method(),
             "honest_variance": sampler.honest_variance}
    history["randomizations"] = sampler.randomizations
    # the film's variance groups: sample k of a pixel is in group (k div L) mod G
    history["variance_groups"] = sampler.variance_groups
    history["group_block"] = sampler.group_block
    if getattr(integrator, "splats", False):
        # light paths: every pixel counts every sample (history.load_partial)
        history["splatted"] = True
        sum_var = film.image_sum_variance()
        if sum_var is not None:
            stats["image_sum_variance"] = [float(v) for v in sum_var]
    result = RenderResult(film.mean(), film.variance_of_mean(), tuple(integrator.channels), stats,
                          history, film.randomisation_means())
    if stopped == "interrupted":
        raise RenderInterrupted(result)
    if lost is not None:
        raise RenderLost(lost, result)
    return result

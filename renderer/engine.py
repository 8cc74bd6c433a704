"""The wavefront engine: camera samples in fixed-size chunks, traced by a small thread pool.

Every chunk of `CHUNK` camera samples draws its random numbers from its own generator,
`default_rng(SeedSequence([seed, chunk]))`, so an image depends on the seed and not on timing.
Chunks are dealt to threads round-robin and each thread accumulates into its own film; the films
are merged in thread order, so the same seed and thread count give the same image bit for bit.
Embree releases the GIL while it traverses, so two threads keep both cores busy.
"""
from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .film import Film

#: camera samples per chunk: large enough that numpy's per-call overhead is small
CHUNK = 1 << 16


@dataclass
class RenderResult:
    """image: (H, W, C) float32 per-pixel mean; variance: (H, W, C) float32 variance of that mean;
    channels: the names of the C channels; stats: timing and throughput figures.
    """

    image: np.ndarray
    variance: np.ndarray
    channels: tuple
    stats: dict = field(default_factory=dict)

    def __iter__(self):
        # so that `image, variance = render(...)` works
        return iter((self.image, self.variance))

    def layer(self, prefix: str) -> np.ndarray:
        """The channels whose names start with `prefix.` (AOVs), as (H, W, k)."""
        idx = [i for i, c in enumerate(self.channels) if c.split(".")[0] == prefix]
        if not idx:
            raise KeyError(f"no layer '{prefix}' in {self.channels}")
        return self.image[..., idx]


def render_samples(scene, integrator, spp: int, seed: int = 0, threads: int = 2,
                   progress: bool = False) -> RenderResult:
    """Render `spp` samples per pixel of `scene` with `integrator` (see `renderer.render`)."""
    if spp < 1:
        raise ValueError(f"spp must be at least 1, got {spp}")
    if threads < 1:
        raise ValueError(f"threads must be at least 1, got {threads}")
    scene.build()
    cam = scene.camera
    n_pixels = cam.width * cam.height
    total = n_pixels * spp
    n_chunks = -(-total // CHUNK)
    threads = min(threads, n_chunks)
    films = [Film(cam.width, cam.height, len(integrator.channels)) for _ in range(threads)]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="spl", unit_scale=True, desc=f"{integrator.name}", leave=False)
    bar_lock = threading.Lock()
    rays_before, embree_before = scene.accel.rays_traced, scene.accel.seconds

    def work(worker: int):
        film = films[worker]
        for chunk in range(worker, n_chunks, threads):
            start, stop = chunk * CHUNK, min((chunk + 1) * CHUNK, total)
            rng = np.random.default_rng(np.random.SeedSequence([seed, chunk]))
            # sample index s belongs to pixel s mod P: every chunk covers the image evenly
            pixels = np.arange(start, stop) % n_pixels
            pixels, o, d = cam.pixel_rays(rng, pixels)
            film.add(pixels, integrator.radiance(scene, o, d, rng))
            if bar is not None:
                with bar_lock:
                    bar.update(stop - start)

    t0 = time.perf_counter()
    if threads == 1:
        work(0)
    else:
        with ThreadPoolExecutor(threads) as pool:
            for f in [pool.submit(work, w) for w in range(threads)]:
                f.result()
    elapsed = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    film = films[0]
    for other in films[1:]:
        film.merge(other)
    film.warn_non_finite(f"render of {scene.source} with {integrator.name}")
    rays = scene.accel.rays_traced - rays_before
    embree_s = scene.accel.seconds - embree_before
    stats = {"time_s": elapsed, "spp": spp, "samples": total, "rays": rays, "threads": threads,
             "samples_per_s": total / elapsed, "rays_per_s": rays / elapsed,
             # share of the threads' wall time spent inside Embree
             "embree_share": embree_s / (threads * elapsed),
             "non_finite_samples": film.non_finite, "integrator": repr(integrator)}
    return RenderResult(film.mean(), film.variance_of_mean(), tuple(integrator.channels), stats)

"""Mitsuba chunks of a reference build on the engine's backends (threads, processes, Dask).

A reference is K renders of s spp with the seeds seed, seed + 1, … (`mitsuba.render_chunks`).
To render them elsewhere, the exported scene travels as a `MitsubaJob`: the Mitsuba scene dict
with every file it names (our PLY meshes, textures, environment maps) carried as bytes. A
backend sends the job to each worker once (Dask scatters it to every worker, a process pool
hands it to its initializer); a worker writes the files into a folder of its own, loads the
Mitsuba scene once and keeps it for the job's later chunks. A task is then just
(job, seed, spp) and returns the chunk's (H, W, 3) float32 image, which depends only on the
scene, seed, spp and variant: the caller stacks the images in seed order, so the reference is
the one a local build writes, bit for bit.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import mitsuba as mt


@dataclass
class MitsubaJob:
    """What a worker needs to render Mitsuba chunks of one scene, sent to it once.

    scene_dict: the Mitsuba scene dict, every "filename" replaced by a key of `files` and
    every transform by {"@transform": its 4×4 matrix} (Mitsuba's objects do not pickle);
    files: {key: (file name, bytes)}; variant: the Mitsuba variant; libllvm: the libLLVM path
    chosen here (used where the worker has no DRJIT_LIBLLVM_PATH of its own); threads:
    Mitsuba's render threads per worker (None: all cores; {host: threads} for the machines
    of a cluster); key: a hash of all of it.
    """

    scene_dict: dict
    files: dict
    variant: str
    libllvm: str | None = None
    threads: int | dict | None = None
    key: str = field(default="")


_FILE = "@file:"
_TRANSFORM = "@transform"


def make_job(scene, spp: int, variant: str, libllvm: str | None = None,
             threads: int | None = None, integrator: dict | None = None) -> MitsubaJob:
    """Export our loaded `Scene` (see `mitsuba.scene_to_mitsuba`) into a self-contained job."""
    files = {}

    def carry(node):
        # every existing file the dict names travels inside the job, under a key
        if isinstance(node, dict):
            out = {}
            for k, v in node.items():
                if k == "filename" and isinstance(v, str) and os.path.isfile(v):
                    data = Path(v).read_bytes()
                    key = f"{len(files):03d}-{hashlib.sha256(data).hexdigest()[:12]}"
                    files[key] = (Path(v).name, data)
                    out[k] = _FILE + key
                else:
                    out[k] = carry(v)
            return out
        if isinstance(node, list):
            return [carry(v) for v in node]
        if type(node).__name__.endswith("Transform4f"):
            return {_TRANSFORM: np.array(node.matrix, np.float64).tolist()}
        return node

    with tempfile.TemporaryDirectory(prefix="renderer-ref-") as tmp:
        scene_dict = carry(mt.scene_to_mitsuba(scene, tmp, spp=spp, integrator=integrator))
    digest = hashlib.sha256(repr((scene_dict, variant, sorted((threads or {}).items())
                                  if isinstance(threads, dict) else threads)).encode())
    for key in sorted(files):
        digest.update(files[key][1])
    return MitsubaJob(scene_dict, files, variant, libllvm, threads, digest.hexdigest()[:16])


# the Mitsuba scene of the last job this process rendered, and the folder of its files
_loaded: dict = {}
_load_lock = threading.Lock()


def _restore(mi, node, folder: Path, files: dict):
    if isinstance(node, dict):
        if set(node) == {_TRANSFORM}:
            return mi.ScalarTransform4f(node[_TRANSFORM])
        return {k: _restore(mi, v, folder, files) for k, v in node.items()}
    if isinstance(node, list):
        return [_restore(mi, v, folder, files) for v in node]
    if isinstance(node, str) and node.startswith(_FILE):
        key = node[len(_FILE):]
        return str(folder / f"{key}-{files[key][0]}")
    return node


def _threads_here(threads):
    """The thread count of this worker from an int, None or {host: threads}."""
    if not isinstance(threads, dict):
        return threads
    try:
        from distributed import get_worker
        from distributed.comm import get_address_host

        return threads.get(get_address_host(get_worker().address))
    except (ImportError, ValueError):   # not on a Dask worker
        return None


def _scene_for(job: MitsubaJob):
    """(mitsuba module, Mitsuba scene) of `job`, loaded once per process."""
    with _load_lock:
        if _loaded.get("key") != job.key:
            if job.libllvm and job.variant == "llvm_ad_rgb":
                os.environ.setdefault("DRJIT_LIBLLVM_PATH", job.libllvm)
            mi = mt.import_mitsuba(job.variant, threads=_threads_here(job.threads))
            old = _loaded.pop("folder", None)
            _loaded.clear()
            if old is not None:
                old.cleanup()
            folder = tempfile.TemporaryDirectory(prefix="renderer-ref-worker-")
            for key, (name, data) in job.files.items():
                (Path(folder.name) / f"{key}-{name}").write_bytes(data)
            scene_dict = _restore(mi, job.scene_dict, Path(folder.name), job.files)
            _loaded.update(key=job.key, folder=folder, mi=mi, scene=mi.load_dict(scene_dict))
        return _loaded["mi"], _loaded["scene"]


def render_mitsuba_chunk(job: MitsubaJob, seed: int, spp: int) -> np.ndarray:
    """The (H, W, 3) float32 image of one Mitsuba render of `spp` samples with `seed`."""
    mi, scene = _scene_for(job)
    mi.set_variant(job.variant)
    return np.array(mi.render(scene, spp=int(spp), seed=int(seed)), dtype=np.float32)[..., :3]


def mitsuba_threads(backend) -> int | None:
    """Mitsuba's threads per worker for `backend`: its own pool on threads (one render at a
    time, all cores); the cores shared out among the worker processes of this machine, or of
    each machine of a remote cluster ({host: threads})."""
    if backend is None or backend.name == "threads":
        return None
    if backend.name == "dask" and getattr(backend, "cluster", None) is None:
        return backend.cores_per_worker()   # {host: threads}, machines of their own
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, (cores or 1) // max(1, backend.workers))


def render_chunks_on(backend, job: MitsubaJob, spp: int, chunks: int = 32, seed: int = 0,
                     progress: bool = True, desc: str = "mitsuba",
                     store=None) -> mt.ChunkedRender:
    """`mitsuba.render_chunks` with the chunks rendered by `backend` (a `renderer.engine`
    backend: threads, processes or Dask): the chunks the store holds are not rendered again, and
    each new one is saved to it as soon as it comes back, whatever its order. The images are
    stacked in seed order, so the result is that of a local build, bit for bit.
    """
    if chunks < 16 or chunks % 2:
        raise ValueError(f"chunks must be an even number ≥ 16, got {chunks}")
    per = max(1, -(-int(spp) // chunks))
    seeds = [int(seed) + k for k in range(chunks)]
    images = {s: store.load(s) for s in seeds} if store is not None else {}
    todo = [(s, per) for s in seeds if images.get(s) is None]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=chunks, initial=chunks - len(todo), unit="chunk", desc=desc, leave=False)
    t0 = time.perf_counter()
    stream = backend.run(job, todo, task=render_mitsuba_chunk) if todo else iter(())
    try:
        for item in stream:
            if item is None:
                continue
            i, image = item
            images[todo[i][0]] = image
            if store is not None:
                store.save(todo[i][0], image)
            if bar is not None:
                bar.update(1)
    finally:
        if hasattr(stream, "close"):
            stream.close()
        if bar is not None:
            bar.close()
    return mt.assemble_chunks([images[s] for s in seeds], seeds, per, time.perf_counter() - t0,
                              job.variant)

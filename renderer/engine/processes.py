"""Backend: chunks rendered by worker processes of this machine.

For machines with more cores than two threads can use (numpy holds the GIL between Embree
calls). Processes are spawned, not forked (Embree's threads do not survive a fork); each one
receives the job once, through the pool initializer, and builds its own BVH on its first chunk.
Workers ignore SIGINT: Ctrl-C reaches the parent, which cancels the chunks not yet started.
"""
from __future__ import annotations

import multiprocessing
import pickle
import signal
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from .chunks import render_chunk

_job = None


def _init_worker(job_bytes: bytes) -> None:
    global _job
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _job = pickle.loads(job_bytes)


def _render(task, start: int, stop: int):
    return task(_job, start, stop)


def _stop_workers(pool) -> None:
    """End the workers of a render that stopped early, instead of waiting for the chunks they
    are rendering (whose results would be dropped): Python 3.14 has a method for it; before,
    the executor's process table is the only handle."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()


class ProcessBackend:
    """`processes` spawned worker processes, one chunk at a time each."""

    name = "processes"

    def __init__(self, processes: int = 2):
        if processes < 1:
            raise ValueError(f"processes must be at least 1, got {processes}")
        self.workers = processes

    def describe(self) -> str:
        return f"{self.workers} process{'es' * (self.workers != 1)}"

    def run(self, job, ranges, tick: float = 0.25, task=render_chunk):
        """Yield (index into ranges, task(job, a, b)) — by default a chunk's `ChunkSums` — as
        tasks finish, or None every `tick` seconds."""
        pool = ProcessPoolExecutor(min(self.workers, len(ranges)) or 1,
                                   mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_init_worker, initargs=(pickle.dumps(job),))
        futures = {pool.submit(_render, task, a, b): i for i, (a, b) in enumerate(ranges)}
        pending = set(futures)
        try:
            while pending:
                done, pending = wait(pending, timeout=tick, return_when=FIRST_COMPLETED)
                if not done:
                    yield None
                for f in sorted(done, key=futures.get):
                    yield futures[f], f.result()
        finally:
            if pending:
                _stop_workers(pool)
            pool.shutdown(wait=False, cancel_futures=True)

    def close(self) -> None:
        pass

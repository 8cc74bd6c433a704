"""Backend: chunks rendered by threads of this process (the default).

Embree releases the GIL while it traverses, so two threads keep two cores busy. The threads are
daemons that take the next chunk from a queue; the caller waits on the results queue with a
timeout, so Ctrl-C and a time limit act between chunks instead of after the whole render.
"""
from __future__ import annotations

import queue
import threading

from .chunks import render_chunk


class ThreadBackend:
    """`threads` daemon threads sharing the caller's scene (one BVH in memory)."""

    name = "threads"

    def __init__(self, threads: int = 2):
        if threads < 1:
            raise ValueError(f"threads must be at least 1, got {threads}")
        self.workers = threads

    def describe(self) -> str:
        return f"{self.workers} thread{'s' * (self.workers != 1)}"

    def run(self, job, ranges, tick: float = 0.25, task=render_chunk):
        """Yield (index into ranges, task(job, a, b)) — by default a chunk's `ChunkSums` — as
        tasks finish, or None every `tick` seconds while none does. Closing the generator stops
        the threads after their current task."""
        todo = queue.SimpleQueue()
        for i in range(len(ranges)):
            todo.put(i)
        results = queue.SimpleQueue()
        stop = threading.Event()

        def work():
            while not stop.is_set():
                try:
                    i = todo.get_nowait()
                except queue.Empty:
                    return
                try:
                    results.put((i, task(job, *ranges[i]), None))
                except BaseException as exc:  # handed to the caller, who raises it
                    results.put((i, None, exc))
                    return

        for _ in range(min(self.workers, len(ranges))):
            threading.Thread(target=work, daemon=True, name="renderer-chunk").start()
        try:
            for _ in range(len(ranges)):
                while True:
                    try:
                        i, sums, exc = results.get(timeout=tick)
                        break
                    except queue.Empty:
                        yield None
                if exc is not None:
                    raise exc
                yield i, sums
        finally:
            stop.set()

    def close(self) -> None:
        pass

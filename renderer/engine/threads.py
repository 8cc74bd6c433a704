"""Backend: chunks rendered by threads of this process (the default).

Embree releases the GIL while it traverses, so two threads keep two cores busy. The threads are
daemons that take the next chunk from a queue; the caller waits on the results queue with a
timeout, so Ctrl-C and a time limit act between chunks instead of after the whole render.
"""
from __future__ import annotations

import queue
import threading

from .chunks import STACK, render_chunk, render_chunks, stacks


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

        # chunks of a stacking integrator are taken up to STACK at a time and their wavefronts
        # traced as one batch (`render_chunks`: the same sums as one by one), while the queue
        # keeps as many for each other thread (the last chunks go one by one)
        together = STACK if task is render_chunk and stacks(job.integrator) else 1

        def take():
            first = [todo.get_nowait()]
            while len(first) < together and todo.qsize() >= (self.workers - 1) * (len(first) + 1):
                try:
                    first.append(todo.get_nowait())
                except queue.Empty:
                    break
            return first

        def work():
            while not stop.is_set():
                try:
                    taken = take()
                except queue.Empty:
                    return
                try:
                    if len(taken) == 1:
                        done = [task(job, *ranges[taken[0]])]
                    else:
                        done = render_chunks(job, [ranges[i] for i in taken])
                    for i, sums in zip(taken, done):
                        results.put((i, sums, None))
                except BaseException as exc:  # handed to the caller, who raises it
                    results.put((taken[0], None, exc))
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

"""Ctrl-C taken between chunks, never in the middle of merging one.

Python raises KeyboardInterrupt wherever the main thread happens to be when SIGINT arrives. In
the render loop that can be between taking a chunk's sums out of the queue of finished chunks
and adding them to the film, or half-way through adding them: the chunk is then lost, or the
film holds samples that its history does not list (a resumed render would count them twice).
While the loop runs, `CtrlCBetweenChunks` replaces the default handler by one that only records
the request; the loop looks at `requested` after each item the backend hands it (at least every
backend tick, a quarter of a second), and stops there as it would at a time limit.

The handler is installed only in the main thread and only over Python's default one: a program
that set its own SIGINT handler (or ignores SIGINT) keeps it.
"""
from __future__ import annotations

import signal
import threading


class CtrlCBetweenChunks:
    """Context manager; `requested` is True once Ctrl-C was pressed inside the block."""

    def __init__(self):
        self.requested = False
        self._previous = None

    def _record(self, signum, frame) -> None:
        self.requested = True

    def __enter__(self) -> "CtrlCBetweenChunks":
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self._previous = signal.signal(signal.SIGINT, self._record)
        return self

    def __exit__(self, *exc) -> bool:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None
        return False

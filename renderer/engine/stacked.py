"""Several wavefronts traced as one batch, each drawing from its own sample stream.

A bounce costs a fixed overhead per numpy and Embree call (about 2 ms on the Cornell box) on top
of its cost per lane, and after the roulette starts a 65 536-sample wavefront keeps only a few
thousand lanes, for which that overhead dominates. Tracing two wavefronts as one batch of twice
the lanes halves the overhead per sample. The samples must stay those of the separate
wavefronts (each is seeded by its own first sample), so the batch's stream hands every draw to
the wavefronts' own streams, each for its own lanes, and stacks what they return.

That gives the same numbers as tracing the wavefronts one after the other when the integrator
treats every lane on its own (numpy's element-wise arithmetic and Embree's per-ray queries do)
and draws for increasing lanes, as the path tracers do (their `alive` comes from np.flatnonzero):
the lanes of wavefront k are then one run of the batch's lanes, cut by a binary search, and each
stream sees the draws, in the order and for the lanes, that it would see alone. An integrator
says it does both with `stacks_wavefronts = True`.
"""
from __future__ import annotations

import numpy as np

from ..samplers import draw_1d_2d


class StackedStream:
    """The sample stream of wavefronts traced as one batch: lanes [offset_k, offset_k + n_k) of
    the batch are the lanes 0 … n_k − 1 of streams[k] (n_k = sizes[k]).

    Every draw takes increasing batch lanes (k,) (or None: all n lanes) and returns the streams'
    numbers for their parts, stacked along the last axis in lane order: (k,) for a 1D draw,
    (2, k) for a 2D one, (3, k) for `next_1d_2d`.
    """

    def __init__(self, streams, sizes):
        self.streams = list(streams)
        self.sizes = [int(s) for s in sizes]
        #: where each wavefront's lanes start in the batch, and the end of the last
        self.offsets = np.cumsum([0] + self.sizes)
        self.n = int(self.offsets[-1])
        self.dimension = 0

    def _parts(self, lanes):
        """(stream, its lanes (or None: all of its lanes), its lane count) per wavefront with
        lanes in this draw; lanes: increasing batch lanes or None."""
        if lanes is None:
            return [(s, None, n) for s, n in zip(self.streams, self.sizes)]
        lanes = np.asarray(lanes)
        cuts = np.searchsorted(lanes, self.offsets)
        parts = []
        for k, s in enumerate(self.streams):
            a, b = cuts[k], cuts[k + 1]
            if b > a:
                # a wavefront whose paths have all ended draws nothing, as it would alone
                parts.append((s, lanes[a:b] - self.offsets[k], b - a))
        return parts

    def _stack(self, draws, rows):
        if len(draws) == 1:
            return draws[0]
        if not draws:
            return np.empty((rows, 0) if rows else 0, np.float32)
        return np.concatenate(draws, axis=-1)

    def next_1d(self, lanes=None) -> np.ndarray:
        self.dimension += 1
        return self._stack([s.next_1d(part) for s, part, _ in self._parts(lanes)], 0)

    def next_2d(self, lanes=None) -> np.ndarray:
        self.dimension += 1
        return self._stack([s.next_2d(part) for s, part, _ in self._parts(lanes)], 2)

    def next_1d_2d(self, lanes=None) -> np.ndarray:
        """A 1D and a 2D draw stacked (3, k), each stream's by `draw_1d_2d` (one call where its
        stream allows it)."""
        self.dimension += 2
        return self._stack([draw_1d_2d(s, part, m) for s, part, m in self._parts(lanes)], 3)

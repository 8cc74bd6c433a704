"""The wavefront engine: a pure chunk step (`chunks.py`), backends that schedule chunks —
threads (`threads.py`), worker processes (`processes.py`), Dask (`cluster.py`) — the render loop
that merges chunk sums in chunk order (`render.py`) and the history of a stored image that
lets a render stop and resume (`history.py`)."""
from __future__ import annotations

from .chunks import CHUNK, GROUP, ChunkSums, RenderJob, render_chunk
from .cluster import ClusterUnavailable, DaskBackend, SchedulerLost
from .processes import ProcessBackend
from .render import Partial, RenderInterrupted, RenderLost, RenderResult, render_samples
from .threads import ThreadBackend

__all__ = ["CHUNK", "GROUP", "ChunkSums", "RenderJob", "render_chunk", "render_samples", "RenderResult",
           "RenderInterrupted", "RenderLost", "Partial", "ThreadBackend", "ProcessBackend",
           "DaskBackend", "ClusterUnavailable", "SchedulerLost", "make_backend"]


def make_backend(threads: int = 2, processes: int | None = None, cluster: str | None = None):
    """The backend a command line asks for: a Dask cluster, worker processes, or threads."""
    if cluster:
        return DaskBackend(cluster)
    if processes:
        return ProcessBackend(processes)
    return ThreadBackend(threads)

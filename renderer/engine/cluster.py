"""Backend: chunks rendered on a Dask distributed cluster.

`--cluster tcp://HOST:8786` connects to a running scheduler (`dask scheduler` on one machine,
`dask worker tcp://HOST:8786` on each of the others, with this package installed on every one);
`--cluster local:N` starts a local cluster of N worker processes (one thread each) for the
length of the render. The job (scene, integrator, seed) is scattered to every worker once —
meshes included — and each worker rebuilds the BVH from it on its first chunk; a task is then
just (job, start, stop) and returns the chunk's film sums. When a worker dies, the scheduler
runs its chunks again on another worker; chunks are seeded by where they start, so the image
is the same. When the scheduler is lost, `SchedulerLost` is raised and the caller keeps the
chunks that came back.
"""
from __future__ import annotations

import contextlib
import logging
import signal
import threading
import uuid

from .chunks import render_chunk

INSTALL_HINT = ("--cluster needs Dask distributed, an optional extra: "
                "pip install -e \".[cluster]\" (or pip install \"dask[distributed]\")")


class ClusterUnavailable(RuntimeError):
    """Dask is not installed, or the scheduler cannot be reached."""


class SchedulerLost(RuntimeError):
    """The connection to the Dask scheduler broke during a render."""


def _render_on_worker(job, start: int, stop: int):
    return render_chunk(job, start, stop)


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ClusterUnavailable(INSTALL_HINT) from None
    return distributed


@contextlib.contextmanager
def _sigint_ignored_by_children():
    """Processes started inside the block ignore SIGINT: Ctrl-C in a terminal reaches the whole
    process group, and local workers should leave it to the render, which stops them itself
    (an ignored signal stays ignored across exec, and Python then installs no handler)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def parse_cluster(address: str) -> tuple[str, int | None]:
    """('local', N) for 'local:N', ('remote', None) for a scheduler address; ValueError else."""
    if address.startswith("local:"):
        n = address[len("local:"):]
        if not n.isdigit() or int(n) < 1:
            raise ValueError(f"--cluster local:N needs a number of workers N >= 1, got '{address}'")
        return "local", int(n)
    if "://" not in address and ":" not in address:
        raise ValueError(f"--cluster expects tcp://HOST:PORT or local:N, got '{address}'")
    return "remote", None


class DaskBackend:
    """A Dask client: on a scheduler at `address`, or on a local cluster ('local:N')."""

    name = "dask"
    shares_scene = False

    def __init__(self, address: str, connect_timeout: float = 10.0):
        kind, n = parse_cluster(address)
        distributed = _distributed()
        self.address, self.cluster = address, None
        try:
            if kind == "local":
                with _sigint_ignored_by_children():
                    self.cluster = distributed.LocalCluster(
                        n_workers=n, threads_per_worker=1, processes=True,
                        dashboard_address=None, silence_logs=logging.ERROR)
                self.client = distributed.Client(self.cluster)
            else:
                self.client = distributed.Client(address, timeout=connect_timeout)
        except OSError as exc:
            self.close()
            raise ClusterUnavailable(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        # the client retries a lost scheduler on its own and logs each failure: the render
        # reports the loss itself, once
        logging.getLogger("distributed.client").setLevel(logging.CRITICAL)

        self._workers = 1
        self._count_workers()

    def _count_workers(self) -> None:
        # asked while the scheduler is there; a lost one would make the client wait for it
        if self.client.status == "running":
            self._workers = max(1, len(self.client.scheduler_info().get("workers", {})))

    @property
    def workers(self) -> int:
        """Workers the scheduler had when last asked (at connection and at each render)."""
        return self._workers

    def describe(self) -> str:
        where = "a local cluster" if self.cluster is not None else self.address
        return f"Dask, {self.workers} worker{'s' * (self.workers != 1)} on {where}"

    def run(self, job, ranges, tick: float = 0.25):
        """Yield (index into ranges, ChunkSums) as chunks finish, or None every `tick` seconds
        while none does. Closing the generator cancels the chunks still queued."""
        distributed = _distributed()
        client = self.client
        token = uuid.uuid4().hex[:12]
        futures = {}
        self._count_workers()
        try:
            try:
                job_future = client.scatter(job, broadcast=True, hash=False)
                for i, (a, b) in enumerate(ranges):
                    f = client.submit(_render_on_worker, job_future, a, b, pure=False,
                                      key=f"renderer-chunk-{token}-{a}")
                    futures[f] = i
            except (OSError, distributed.TimeoutError, distributed.CancelledError) as exc:
                raise SchedulerLost(f"lost the Dask scheduler at {self.address}: {exc}") from None
            pending = set(futures)
            while pending:
                try:
                    done = distributed.wait(pending, timeout=tick, return_when="FIRST_COMPLETED").done
                    sums = {f: f.result() for f in done}
                except distributed.TimeoutError:
                    yield None
                    continue
                except (OSError, distributed.CancelledError) as exc:
                    # the client cancels every future when it loses the scheduler
                    raise SchedulerLost(f"lost the Dask scheduler at {self.address} "
                                        f"({type(exc).__name__})") from None
                pending -= done
                for f in sorted(done, key=futures.get):
                    f.release()
                    yield futures[f], sums[f]
        finally:
            if futures and client.status == "running":
                try:
                    client.cancel(list(futures))
                except Exception:  # the scheduler went away meanwhile; nothing left to cancel
                    pass

    def close(self) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            client.close()
        if self.cluster is not None:
            self.cluster.close()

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
import os
import signal
import threading
import uuid

from .chunks import reduce_chunks, render_chunk, travel_bytes

INSTALL_HINT = ("--cluster needs Dask distributed, an optional extra: "
                "pip install -e \".[cluster]\" (or pip install \"dask[distributed]\")")


class ClusterUnavailable(RuntimeError):
    """Dask is not installed, or the scheduler cannot be reached."""


class SchedulerLost(RuntimeError):
    """The connection to the Dask scheduler broke during a render."""


_prepared = False


def _prepare_worker() -> None:
    """Undo, once per worker process, the allocator setting a Dask nanny starts workers with.

    The nanny sets MALLOC_TRIM_THRESHOLD_ (65536) so that freed memory goes back to the system
    at once; setting it also turns off glibc's adaptive mmap threshold, and every array above
    128 KiB — each wavefront allocates hundreds of them — is then mapped and unmapped afresh,
    page faults and all: about twice the CPU time per sample. Arrays up to 32 MiB come from
    the heap again, and freed memory is returned above 128 MiB of slack.
    """
    global _prepared
    if _prepared:
        return
    _prepared = True
    import ctypes
    import ctypes.util
    import sys

    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):  # not glibc: its allocator has no such setting
        return
    m_trim_threshold, m_mmap_threshold = -1, -3
    mallopt(m_mmap_threshold, 32 << 20)
    mallopt(m_trim_threshold, 128 << 20)


def _cores_here() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _on_worker(task, job, *args):
    """`task(job, *args)` on a Dask worker (a chunk of ours, or a Mitsuba chunk)."""
    _prepare_worker()
    return task(job, *args)


def _reduce_on_worker(n_pixels: int, *chunks):
    """The sums of a group of chunks, added on the worker that holds most of them."""
    return reduce_chunks(list(chunks), n_pixels)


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

    def __init__(self, address: str, connect_timeout: float = 10.0):
        kind, n = parse_cluster(address)
        distributed = _distributed()
        self.address, self.cluster = address, None
        try:
            if kind == "local":
                import dask

                # the workers' statistical profiler samples every thread 100 times a second:
                # about a tenth of the whole render's CPU time on a two-core machine, for a
                # dashboard a local render does not show (the setting stays for this process,
                # so that a restarted worker gets it too)
                dask.config.set({"distributed.worker.profile.enabled": False})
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

    def cores_per_worker(self) -> dict:
        """{host: cores of that machine // worker processes on it}, to share a machine's cores
        among its workers' own thread pools (Mitsuba's)."""
        from distributed.comm import get_address_host

        cores = self.client.run(_cores_here)
        hosts = {}
        for address, n in cores.items():
            hosts.setdefault(get_address_host(address), []).append(n)
        return {host: max(1, max(ns) // len(ns)) for host, ns in hosts.items()}

    def describe(self) -> str:
        where = "a local cluster" if self.cluster is not None else self.address
        return f"Dask, {self.workers} worker{'s' * (self.workers != 1)} on {where}"

    def _submit_all(self, job, ranges, task, groups=None, n_pixels=None):
        """Scatter the job to every worker once, submit a task per range (and a reduction per
        group): ({chunk future: index}, {group future: index})."""
        distributed = _distributed()
        client = self.client
        token = uuid.uuid4().hex[:12]
        self._count_workers()
        try:
            job_future = client.scatter(job, broadcast=True, hash=False)
            chunks = {client.submit(_on_worker, task, job_future, a, b, pure=False,
                                    key=f"renderer-chunk-{token}-{a}"): i
                      for i, (a, b) in enumerate(ranges)}
            order = sorted(chunks, key=chunks.get)
            reductions = {}
            for g, members in enumerate(groups or ()):
                if members:
                    f = client.submit(_reduce_on_worker, n_pixels, *[order[i] for i in members],
                                      pure=False, key=f"renderer-group-{token}-{g}")
                    reductions[f] = g
        except (OSError, distributed.TimeoutError, distributed.CancelledError) as exc:
            raise SchedulerLost(f"lost the Dask scheduler at {self.address}: {exc}") from None
        return chunks, reductions

    def _finished(self, pending, tick):
        """The futures of `pending` done within `tick` seconds (an empty set if none)."""
        distributed = _distributed()
        try:
            return distributed.wait(pending, timeout=tick, return_when="FIRST_COMPLETED").done
        except distributed.TimeoutError:
            return set()
        except (OSError, distributed.CancelledError) as exc:
            # the client cancels every future when it loses the scheduler
            raise SchedulerLost(f"lost the Dask scheduler at {self.address} "
                                f"({type(exc).__name__})") from None

    def _results(self, futures):
        distributed = _distributed()
        try:
            return self.client.gather(list(futures))
        except (OSError, distributed.CancelledError) as exc:
            raise SchedulerLost(f"lost the Dask scheduler at {self.address} "
                                f"({type(exc).__name__})") from None

    def _cancel(self, futures) -> None:
        if futures and self.client.status == "running":
            try:
                self.client.cancel(list(futures))
            except Exception:  # the scheduler went away meanwhile; nothing left to cancel
                pass

    def run(self, job, ranges, tick: float = 0.25, task=render_chunk):
        """Yield (index into ranges, task(job, a, b)) as tasks finish, or None every `tick`
        seconds while none does. Closing the generator cancels the tasks still queued."""
        futures, _ = self._submit_all(job, ranges, task)
        pending = set(futures)
        try:
            while pending:
                done = self._finished(pending, tick)
                if not done:
                    yield None
                    continue
                ordered = sorted(done, key=futures.get)
                values = self._results(ordered)
                pending -= done
                for f, value in zip(ordered, values):
                    f.release()
                    yield futures[f], value
        finally:
            self._cancel(futures)

    def run_grouped(self, job, ranges, groups, tick: float = 0.25):
        """Render the chunks and reduce each group of them on the workers (`reduce_chunks`).

        Yields ("chunk", i, None) when chunk i is done on a worker (its sums stay there),
        ("group", g, ChunkSums) when group g's sums are in (a group of one chunk comes back as
        ("chunk", i, sums)), and None every `tick` seconds while nothing finishes. The client
        thus receives one film per group: its ingress falls by up to the group size. A group
        whose film would take more bytes than its chunks (chunks of less than one pass over the
        image, a group of a few passes: float64 films against float32 samples) comes back as
        its chunks, which the render loop reduces in the same order: the same bits either way.
        """
        n_pixels = job.scene.camera.width * job.scene.camera.height
        channels = len(job.integrator.channels)

        def worth_reducing(members):
            parts = [ranges[i] for i in members]
            return len(members) > 1 and (travel_bytes(parts, n_pixels, channels) <
                                         sum(travel_bytes([r], n_pixels, channels) for r in parts))

        reduce = [members if worth_reducing(members) else range(0) for members in groups]
        chunks, reductions = self._submit_all(job, ranges, render_chunk, reduce, n_pixels)
        single = {i for members, r in zip(groups, reduce) if not r for i in members}
        order = sorted(chunks, key=chunks.get)
        # chunk futures whose sums wait on the workers for the rest of their group
        self._held = {f: i for f, i in chunks.items() if i not in single}
        pending = set(chunks) | set(reductions)
        try:
            while pending:
                done = self._finished(pending, tick)
                if not done:
                    yield None
                    continue
                pending -= done
                for f in sorted((f for f in done if f in chunks), key=chunks.get):
                    if chunks[f] in single:
                        value = self._results([f])[0]
                        f.release()
                        yield "chunk", chunks[f], value
                    else:
                        yield "chunk", chunks[f], None
                finished = sorted((f for f in done if f in reductions), key=reductions.get)
                for f, value in zip(finished, self._results(finished) if finished else ()):
                    g = reductions[f]
                    for i in groups[g]:
                        self._held.pop(order[i], None)
                    f.release()
                    yield "group", g, value
        finally:
            # a render that stops early keeps the chunks finished on the workers (`salvage`)
            self._held = {f: i for f, i in self._held.items() if f.status == "finished"}
            self._cancel([f for f in list(chunks) + list(reductions) if f not in self._held])

    def salvage(self):
        """After a render stopped early: (i, ChunkSums) of the chunks that finished on the
        workers but whose group did not, fetched from them."""
        held, self._held = getattr(self, "_held", {}), {}
        done = sorted(held, key=held.get)
        if not done or self.client.status != "running":
            return []
        try:
            values = self.client.gather(done)
        except Exception:  # a worker went away with them meanwhile: those chunks are lost
            return []
        finally:
            self._cancel(done)
        return list(zip((held[f] for f in done), values))

    def close(self) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            client.close()
        if self.cluster is not None:
            self.cluster.close()

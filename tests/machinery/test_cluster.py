"""Rendering on a real Dask cluster of worker processes (no mocks): the same image as threads,
bit for bit; a worker killed mid-render changes nothing; a lost scheduler is a clear error that
keeps the chunks done, and the render resumes from them.

The local cluster is started once for the module (a few seconds); the lost-scheduler test runs
its own `dask scheduler` and `dask worker` processes on 127.0.0.1.
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.engine import RenderLost, ThreadBackend, render_samples
from renderer.engine.history import load_partial
from renderer.engine.save import save_render
from renderer.integrators import make_integrator

distributed = pytest.importorskip("distributed", reason="the `cluster` extra (Dask) is not installed")
from renderer.engine import DaskBackend  # noqa: E402

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def local_cluster():
    backend = DaskBackend("local:2")
    yield backend
    backend.close()


def _box():
    return renderer.load_builtin("cornell-box", res=32)


class _Interrupting:
    """A backend that does `act()` once, when the first chunk comes back, then carries on."""

    def __init__(self, inner, act):
        self.inner, self.act = inner, act
        self.name, self.shares_scene, self.acted = inner.name, inner.shares_scene, False

    @property
    def workers(self):
        return self.inner.workers

    def describe(self):
        return self.inner.describe()

    def run(self, job, ranges, tick=0.25):
        for item in self.inner.run(job, ranges, tick):
            if item is not None and not self.acted:
                self.acted = True
                self.act()
            yield item


def test_dask_gives_the_image_of_threads_bit_for_bit(local_cluster):
    scene, integrator = _box(), make_integrator("path")
    local = render_samples(scene, integrator, spp=4, seed=3, chunk=1000, backend=ThreadBackend(2))
    dask = render_samples(scene, integrator, spp=4, seed=3, chunk=1000, backend=local_cluster)
    assert dask.stats["backend"].startswith("Dask, 2 workers") and dask.stats["chunks"] == 5
    np.testing.assert_array_equal(local.image, dask.image)
    np.testing.assert_array_equal(local.variance, dask.variance)
    assert dask.stats["rays"] == local.stats["rays"]


def test_a_worker_killed_mid_render_changes_nothing(local_cluster):
    client = local_cluster.client
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]

    def kill():
        os.kill(victim, signal.SIGKILL)

    scene, integrator = _box(), make_integrator("path_bsdf")
    backend = _Interrupting(local_cluster, kill)
    dask = render_samples(scene, integrator, spp=16, seed=5, chunk=1024, backend=backend)
    assert backend.acted and dask.complete
    local = render_samples(scene, integrator, spp=16, seed=5, chunk=1024, backend=ThreadBackend(2))
    np.testing.assert_array_equal(local.image, dask.image)
    # the nanny replaced the killed worker
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_lost_scheduler_keeps_the_chunks_done_and_the_render_resumes(tmp_path):
    bin_dir = Path(sys.executable).parent
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen([bin_dir / "dask", "scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--no-dashboard"], **quiet)
    worker = None
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the scheduler did not start"
                time.sleep(0.2)
        worker = subprocess.Popen([bin_dir / "dask", "worker", address, "--nthreads", "1",
                                   "--no-dashboard", "--no-nanny"], **quiet)
        remote = DaskBackend(address)
        remote.client.wait_for_workers(1, timeout=60)
        scene, integrator = _box(), make_integrator("path_bsdf")
        backend = _Interrupting(remote, scheduler.kill)
        with pytest.raises(RenderLost, match="lost the Dask scheduler") as lost:
            render_samples(scene, integrator, spp=16, seed=7, chunk=1024, backend=backend)
        remote.close()
    finally:
        for p in (scheduler, worker):
            if p is not None:
                p.kill()
                p.wait()
    partial = lost.value.result
    done = partial.history["samples"]
    assert 0 < done < partial.history["target_samples"]
    assert partial.history["runs"][-1]["stopped"] == "scheduler lost"
    path = tmp_path / "partial.exr"
    save_render(partial, path)
    resumed = render_samples(scene, integrator, spp=16, chunk=1024, backend=ThreadBackend(2),
                             resume=load_partial(path))
    assert resumed.complete and resumed.history["done"] == [[0, 32 * 32 * 16]]
    assert [r["stopped"] for r in resumed.history["runs"]] == ["scheduler lost", "complete"]
    # the resumed run drew exactly the samples that were missing, with their own seeds: the
    # image is that of one uninterrupted render up to the float32 rounding of the stored part
    whole = render_samples(scene, integrator, spp=16, seed=7, chunk=1024, backend=ThreadBackend(2))
    np.testing.assert_allclose(resumed.image, whole.image, rtol=1e-5, atol=1e-7)

"""Rendering and reference builds on a real Dask cluster of worker processes (no mocks): the
same image as threads, bit for bit, with the chunk sums reduced on the workers; a reference
build gives the local build's reference and resumes from its chunks; a worker killed
mid-render changes nothing; a lost scheduler is a clear error that keeps the chunks done, and
the render resumes from them.

The local cluster of two workers is started once for the module (a few seconds); the quick
tests run by default, the others are marked slow. The lost-scheduler test runs its own
`dask scheduler` and `dask worker` processes on 127.0.0.1.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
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
from renderer.integrators.base import Integrator

distributed = pytest.importorskip("distributed", reason="the `cluster` extra (Dask) is not installed")
from renderer.engine import DaskBackend  # noqa: E402

HAVE_MITSUBA = importlib.util.find_spec("mitsuba") is not None
FOLDER = Path(__file__).resolve().parents[2] / "reference"


@pytest.fixture(scope="module")
def local_cluster():
    backend = DaskBackend("local:2")
    yield backend
    backend.close()


def _box():
    return renderer.load_builtin("cornell-box", res=32)


class _Interrupting:
    """A backend that does `act()` once, when the first chunk is done (or, with
    `on_group`, when the first group's sums come back), then carries on."""

    def __init__(self, inner, act, on_group=False):
        self.inner, self.act, self.on_group = inner, act, on_group
        self.name, self.acted = inner.name, False

    @property
    def workers(self):
        return self.inner.workers

    def describe(self):
        return self.inner.describe()

    def run_grouped(self, job, ranges, groups, tick=0.25):
        for item in self.inner.run_grouped(job, ranges, groups, tick):
            if item is not None and not self.acted and (item[0] == "group" or not self.on_group):
                self.acted = True
                self.act()
            yield item

    def salvage(self):
        return self.inner.salvage()


class _WideRange(Integrator):
    """Values ±1e17 beside 1 and 3: float64 sums that depend on the order of their terms even
    after the mean is rounded to float32."""

    name = "wide-range-test"
    defaults = {}

    def radiance(self, scene, origins, directions, rng):
        values = np.array([1e17, -1e17, 1.0, 3.0], np.float32)
        return values[rng.integers(0, 4, (3, origins.shape[1]))]


def test_dask_gives_the_image_of_threads_bit_for_bit(local_cluster):
    scene, integrator = _box(), make_integrator("path")
    # threads trace one chunk at a time, as the Dask workers do, so that the ray counts agree
    # (chunks traced together may trace a few rays of ended paths; the image is the same)
    integrator.stacks_wavefronts = False
    local = render_samples(scene, integrator, spp=4, seed=3, chunk=1000, backend=ThreadBackend(2))
    dask = render_samples(scene, integrator, spp=4, seed=3, chunk=1000, backend=local_cluster)
    assert dask.stats["backend"].startswith("Dask, 2 workers") and dask.stats["chunks"] == 5
    np.testing.assert_array_equal(local.image, dask.image)
    np.testing.assert_array_equal(local.variance, dask.variance)
    assert dask.stats["rays"] == local.stats["rays"]


def test_dask_gives_the_particle_tracers_image_of_threads_bit_for_bit(local_cluster):
    """Light paths splat anywhere: each chunk's sums cover the whole image, reduced by
    summation on the workers in the same fixed order as in the render loop."""
    scene, integrator = _box(), make_integrator("ptracer")
    local = render_samples(scene, integrator, spp=2, seed=4, chunk=700, group=2,
                           backend=ThreadBackend(2))
    dask = render_samples(scene, integrator, spp=2, seed=4, chunk=700, group=2,
                          backend=local_cluster)
    np.testing.assert_array_equal(local.image, dask.image)
    np.testing.assert_array_equal(local.variance, dask.variance)
    assert dask.stats["image_sum_variance"] == local.stats["image_sum_variance"]


def test_the_workers_reduce_groups_in_chunk_order(local_cluster):
    """Order-sensitive sums in groups of chunks, reduced on the workers or in the render loop:
    the image of threads, which reduce the same groups in the render loop."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    scene = renderer.load_builtin("cornell-box", res=8)
    # groups of 4 chunks of 317 samples (about 5 passes over the 64 pixels) are reduced on the
    # workers; groups of 1, and groups of 4 chunks of 20 samples (float32 samples are fewer
    # bytes than a film) come back as chunks, reduced in the render loop
    for group, chunk, spp, n in ((4, 317, 64, 13), (1, 317, 64, 13), (4, 20, 8, 26)):
        local = render_samples(scene, _WideRange(), spp=spp, seed=2, chunk=chunk, group=group,
                               backend=ThreadBackend(3))
        dask = render_samples(scene, _WideRange(), spp=spp, seed=2, chunk=chunk, group=group,
                              backend=local_cluster)
        assert dask.stats["chunks"] == n and dask.complete
        np.testing.assert_array_equal(local.image, dask.image)
        np.testing.assert_array_equal(local.variance, dask.variance)


def test_an_interrupted_dask_render_keeps_the_chunks_of_unfinished_groups(local_cluster):
    """Ctrl-C before any group of 8 is reduced: the chunks finished on the workers still come
    back, and the partial image holds them."""
    from renderer.engine import RenderInterrupted

    def ctrl_c():
        raise KeyboardInterrupt

    scene, integrator = _box(), make_integrator("path")
    with pytest.raises(RenderInterrupted) as stop:
        render_samples(scene, integrator, spp=16, seed=4, chunk=1024, group=8,
                       backend=_Interrupting(local_cluster, ctrl_c))
    history = stop.value.result.history
    assert 1024 <= history["samples"] < history["target_samples"]
    assert history["runs"][-1]["stopped"] == "interrupted"


def _reference_folder(path: Path) -> Path:
    (path / "scenes").mkdir(parents=True)
    shutil.copy(FOLDER / "scenes" / "furnace-box.xml", path / "scenes" / "furnace-box.xml")
    (path / "references.toml").write_text(
        '[mini-furnace]\nscene = "scenes/furnace-box.xml"\nparams = { res = 8 }\nspp = 32\n')
    return path


@pytest.mark.mitsuba
@pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed (the `reference` extra)")
def test_a_reference_built_on_dask_is_the_local_one_and_resumes(tmp_path, local_cluster):
    """The reference built on two Dask workers (the export sent to each once) is the local
    build's, bit for bit; interrupted after 5 of 16 chunks it keeps them, and the next build on
    the cluster renders only the other 11."""
    from renderer.reference import build_reference
    from renderer.reference import manifest as mf
    from renderer.reference.partial import ChunkStore

    from renderer.imageio import read_exr

    whole, broken = (_reference_folder(tmp_path / name) for name in ("whole", "broken"))

    def build(folder, backend):
        definition = mf.load_definitions(folder)["mini-furnace"]
        return build_reference(definition, folder, variant="scalar_rgb", chunks=16,
                               progress=False, log=lambda *a: None, backend=backend)

    build(whole, ThreadBackend(1))
    # Mitsuba's threads: the machine's cores shared by the workers on it
    from renderer.engine.cluster import _cores_here
    from renderer.reference.chunk_job import _threads_here

    shares = local_cluster.cores_per_worker()
    assert shares == {"127.0.0.1": max(1, _cores_here() // 2)}
    on_worker = local_cluster.client.submit(_threads_here, shares, pure=False)
    assert on_worker.result() == shares["127.0.0.1"]
    saved = []
    real_save = ChunkStore.save

    def save_then_ctrl_c(self, seed, image):
        real_save(self, seed, image)
        saved.append(seed)
        if len(saved) == 5:
            raise KeyboardInterrupt

    ChunkStore.save = save_then_ctrl_c
    try:
        with pytest.raises(KeyboardInterrupt):
            build(broken, local_cluster)
    finally:
        ChunkStore.save = real_save
    partial = broken / ".partial-mini-furnace"
    assert len(list(partial.glob("seed-*.npy"))) == 5
    saved.clear()
    ChunkStore.save = lambda self, seed, image: (saved.append(seed), real_save(self, seed, image))
    try:
        build(broken, local_cluster)
    finally:
        ChunkStore.save = real_save
    assert len(saved) == 11 and not partial.exists()
    a, va = read_exr(whole / "mini-furnace.exr")
    b, vb = read_exr(broken / "mini-furnace.exr")
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(va, vb)


@pytest.mark.slow
def test_a_multithreaded_worker_counts_its_rays_exactly():
    """Two chunks at a time in one worker process share its scene: each counts its own rays."""
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                       dashboard_address=None)
    backend = DaskBackend(cluster.scheduler_address)
    try:
        scene, integrator = _box(), make_integrator("path")
        # one chunk at a time on the threads too, so that the ray counts agree
        integrator.stacks_wavefronts = False
        dask = render_samples(scene, integrator, spp=8, seed=6, chunk=1024, backend=backend)
        local = render_samples(scene, integrator, spp=8, seed=6, chunk=1024,
                               backend=ThreadBackend(1))
        np.testing.assert_array_equal(local.image, dask.image)
        assert dask.stats["rays"] == local.stats["rays"]
    finally:
        backend.close()
        cluster.close()


@pytest.mark.slow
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


@pytest.mark.slow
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
        # the sums of a group that is still being reduced are on the workers, out of reach
        # once the scheduler is gone: the groups that came back are what is kept (groups of 8
        # passes over the image: their films are fewer bytes than their chunks, so they are
        # reduced on the worker)
        def kill():
            scheduler.kill()
            scheduler.wait()

        backend = _Interrupting(remote, kill, on_group=True)
        with pytest.raises(RenderLost, match="lost the Dask scheduler") as lost:
            render_samples(scene, integrator, spp=64, seed=7, chunk=1024, group=8,
                           backend=backend)
        assert backend.acted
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
    resumed = render_samples(scene, integrator, spp=64, chunk=1024, backend=ThreadBackend(2),
                             resume=load_partial(path))
    assert resumed.complete and resumed.history["done"] == [[0, 32 * 32 * 64]]
    assert [r["stopped"] for r in resumed.history["runs"]] == ["scheduler lost", "complete"]
    # the resumed run drew exactly the samples that were missing, with their own seeds: the
    # image is that of one uninterrupted render up to the float32 rounding of the stored part
    whole = render_samples(scene, integrator, spp=64, seed=7, chunk=1024, backend=ThreadBackend(2))
    np.testing.assert_allclose(resumed.image, whole.image, rtol=1e-5, atol=1e-7)

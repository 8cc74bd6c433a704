"""Long work that loses nothing: Ctrl-C and a time limit keep the chunks done, a resumed render
is statistically one long render, the EXR records its true sample count and history, files are
never half-written, and a failed write keeps what was rendered."""
from __future__ import annotations

import json
import os
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.cli import main
from renderer.engine import RenderInterrupted, ThreadBackend, render_samples
from renderer.engine.history import HEADER_KEY, load_partial
from renderer.engine.save import save_render
from renderer.imageio import ImageError, read_exr, read_exr_header
from renderer.integrators import make_integrator
from renderer.verify import image_z_test

RES = 32


def _box():
    return renderer.load_builtin("cornell-box", res=RES)


class _CtrlCAfter(ThreadBackend):
    """Threads that 'receive Ctrl-C' once `chunks` chunks have come back."""

    def __init__(self, chunks, threads=2):
        super().__init__(threads)
        self.chunks = chunks

    def run(self, job, ranges, tick=0.25):
        seen = 0
        for item in super().run(job, ranges, tick):
            if item is not None:
                seen += 1
            yield item
            if seen >= self.chunks:
                raise KeyboardInterrupt


def test_ctrl_c_keeps_the_chunks_done_and_the_history_says_so():
    scene, integrator = _box(), make_integrator("path")
    with pytest.raises(RenderInterrupted) as stop:
        render_samples(scene, integrator, spp=32, seed=1, chunk=2048, backend=_CtrlCAfter(3))
    partial = stop.value.result
    h = partial.history
    assert not partial.complete and h["runs"][-1]["stopped"] == "interrupted"
    assert 3 * 2048 <= h["samples"] < h["target_samples"] == RES * RES * 32
    assert h["samples"] == sum(b - a for a, b in h["done"])
    assert partial.stats["stopped"] == "interrupted" and np.isfinite(partial.image).all()


def test_ctrl_c_while_a_chunk_is_being_merged_keeps_that_chunk(monkeypatch):
    """A real SIGINT that arrives while the loop books the first chunk (here: while its group is
    reduced) is taken after the booking: the chunk is in the film and in the history. Raised
    where it arrived, it would drop the chunk taken off the queue (0 samples kept)."""
    from renderer.engine import render as render_loop
    reduce = render_loop.reduce_chunks

    def reduce_after_ctrl_c(parts, n_pixels):
        os.kill(os.getpid(), signal.SIGINT)
        return reduce(parts, n_pixels)

    monkeypatch.setattr(render_loop, "reduce_chunks", reduce_after_ctrl_c)
    scene, integrator = _box(), make_integrator("path")
    # Python's own handler, as in a terminal: a process started in the background by a shell
    # without job control inherits SIGINT ignored
    outside = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(RenderInterrupted) as stop:
            render_samples(scene, integrator, spp=32, seed=1, chunk=2048, group=1)
        # the default handler is back once the render returned
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, outside)
    h = stop.value.result.history
    assert 2048 <= h["samples"] < h["target_samples"] and h["runs"][-1]["stopped"] == "interrupted"
    assert h["samples"] == sum(b - a for a, b in h["done"])


def test_time_limit_stops_between_chunks():
    scene, integrator = _box(), make_integrator("path")
    t0 = time.perf_counter()
    result = render_samples(scene, integrator, spp=4096, seed=1, chunk=2048, time_limit=0.5)
    assert time.perf_counter() - t0 < 30  # the whole render would take minutes
    assert result.stats["stopped"] == "time limit" and not result.complete
    assert result.history["runs"][-1]["stopped"] == "time limit"


def test_a_resumed_render_is_statistically_one_long_render(tmp_path):
    """Interrupted after 5 of 32 chunks, written, read back and resumed: the image has the
    expectation and the variance of an independent uninterrupted render (image z-test at
    α = 0.01), and it is the uninterrupted render of the same seed up to float32 rounding of the
    stored part — the resumed chunks are exactly the missing ones, each with its own seed."""
    scene, integrator = _box(), make_integrator("path")
    spp, chunk = 32, 1024
    with pytest.raises(RenderInterrupted) as stop:
        render_samples(scene, integrator, spp=spp, seed=21, chunk=chunk, backend=_CtrlCAfter(5))
    path = tmp_path / "partial.exr"
    save_render(stop.value.result, path)
    partial = load_partial(path)
    resumed = render_samples(scene, integrator, spp=spp, chunk=chunk, resume=partial)
    h = resumed.history
    assert resumed.complete and h["done"] == [[0, RES * RES * spp]] and h["seed"] == 21
    assert [r["stopped"] for r in h["runs"]] == ["interrupted", "complete"]
    assert sum(r["samples"] for r in h["runs"]) == RES * RES * spp
    same_seed = render_samples(scene, integrator, spp=spp, seed=21, chunk=chunk)
    np.testing.assert_allclose(resumed.image, same_seed.image, rtol=2e-5, atol=1e-7)
    np.testing.assert_allclose(resumed.variance, same_seed.variance, rtol=1e-3, atol=1e-9)
    other = render_samples(scene, integrator, spp=spp, seed=22, chunk=chunk)
    test = image_z_test(resumed.image, resumed.variance, other.image, other.variance, alpha=0.01)
    assert test.passed, test.message


def test_the_exr_records_its_sample_count_and_history(tmp_path):
    scene, integrator = _box(), make_integrator("path_bsdf")
    result = render_samples(scene, integrator, spp=3, seed=4)
    path = tmp_path / "r.exr"
    save_render(result, path)
    header = read_exr_header(path)
    assert header["renderer.samples"] == str(RES * RES * 3) and header["renderer.spp"] == "3"
    history = json.loads(header[HEADER_KEY])
    assert history["done"] == [[0, RES * RES * 3]] and history["seed"] == 4
    assert history["runs"][0]["backend"] == "2 threads"
    # the stored sums come back: image and variance of the partial film are the file's
    partial = load_partial(path)
    np.testing.assert_allclose(partial.film.mean(), read_exr(path)[0], rtol=1e-6)


def test_resume_refuses_another_scene_or_integrator(tmp_path):
    result = render_samples(_box(), make_integrator("path_bsdf"), spp=1)
    path = tmp_path / "r.exr"
    save_render(result, path)
    with pytest.raises(ValueError, match="integrator"):
        render_samples(_box(), make_integrator("path"), spp=2, resume=load_partial(path))
    with pytest.raises(ValueError, match="resolution"):
        render_samples(renderer.load_builtin("cornell-box", res=16), make_integrator("path_bsdf"),
                       spp=2, resume=load_partial(path))
    renderer.write_exr(tmp_path / "plain.exr", result.image, result.variance)
    with pytest.raises(ImageError, match="no render history"):
        load_partial(tmp_path / "plain.exr")


def test_a_write_is_whole_or_absent(tmp_path, monkeypatch):
    """A write that fails half-way leaves the old file as it was and no temporary file."""
    import OpenEXR

    path = tmp_path / "a.exr"
    old = np.ones((4, 4, 3), np.float32)
    renderer.write_exr(path, old)

    class Broken:
        def __init__(self, *args):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def write(self, name):
            Path(name).write_bytes(b"half an EXR")
            raise RuntimeError(f'Cannot open image file "{name}". Disk full.')

    monkeypatch.setattr(OpenEXR, "File", Broken)
    with pytest.raises(ImageError, match="a.exr: cannot write .Disk full"):
        renderer.write_exr(path, np.zeros((4, 4, 3), np.float32))
    monkeypatch.undo()
    np.testing.assert_array_equal(read_exr(path)[0], old)
    assert os.listdir(tmp_path) == ["a.exr"]


def test_a_failed_write_keeps_what_was_rendered(tmp_path, monkeypatch):
    result = render_samples(_box(), make_integrator("path_bsdf"), spp=2, seed=3)
    real_replace = os.replace

    def refuse(src, dst):
        if str(dst).startswith(str(tmp_path)):
            raise PermissionError(13, "Permission denied")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(ImageError, match="Permission denied.*saved in") as failed:
        save_render(result, tmp_path / "out.exr")
    monkeypatch.undo()
    rescue = re.search(r"saved in (\S+\.exr)", str(failed.value)).group(1)
    try:
        np.testing.assert_array_equal(read_exr(rescue)[0], result.image)
        assert load_partial(rescue).history["samples"] == RES * RES * 2
    finally:
        os.unlink(rescue)
    assert not list(tmp_path.iterdir())


def test_the_cli_checks_the_destination_before_rendering(tmp_path, monkeypatch, capsys):
    (tmp_path / "file").write_text("")
    monkeypatch.setattr(renderer, "render", lambda *a, **k: pytest.fail("rendered anyway"))
    assert main(["render", "--spp", "1", "--out", str(tmp_path / "file" / "x.exr")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "is a file, not a folder" in err
    (tmp_path / "taken.exr").mkdir()
    assert main(["render", "--spp", "1", "--out", str(tmp_path / "taken.exr")]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_cluster_without_dask_says_how_to_install(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed → ImportError
    assert main(["render", "--spp", "1", "--cluster", "local:2", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "pip install" in err and "cluster" in err and "Traceback" not in err


def _read_until(stream, pattern, timeout):
    """Bytes from `stream` until `pattern` matches them (or the timeout passes)."""
    seen, deadline = b"", time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([stream], [], [], 0.2)
        if ready:
            chunk = os.read(stream.fileno(), 4096)
            if not chunk:
                break
            seen += chunk
            if re.search(pattern, seen):
                return seen, True
    return seen, False


def test_ctrl_c_on_the_command_line_writes_the_partial_image_and_exits_130(tmp_path):
    out = tmp_path / "cb.exr"
    cmd = [str(Path(sys.executable).parent / "renderer"), "render", "cornell-box", "-D",
           f"res={RES}", "--spp", "100000", "--out", str(out)]
    # the command as started from a terminal: SIGINT at its default disposition (a test run
    # started in the background by a shell without job control has it ignored, and an ignored
    # signal stays ignored across exec)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        # the progress bar shows a first chunk done (a count such as "65.5k/")
        seen, ok = _read_until(proc.stderr, rb"\| *[1-9][0-9.]*k?/", timeout=120)
        assert ok, seen.decode(errors="replace")
        proc.send_signal(signal.SIGINT)
        rest, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    err = (seen + err).decode(errors="replace")
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err and "--resume" in err
    h = load_partial(out).history
    assert 0 < h["samples"] < h["target_samples"] and h["runs"][0]["stopped"] == "interrupted"


def test_reference_build_on_a_cluster_without_dask_says_how_to_install(monkeypatch, capsys,
                                                                       tmp_path):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed → ImportError
    assert main(["reference", "build", "cornell-box", "--cluster", "local:2", "--quiet",
                 "--dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "pip install" in err and "cluster" in err and "Traceback" not in err

"""The scaling curves (`renderer bench --scaling`): the scenes they write and one tiny point
of each curve in its own process. Nothing here asserts a speed."""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer import bench_scaling
from renderer.cli import main


def test_the_grid_ply_is_read_back_with_its_triangles(tmp_path):
    n = bench_scaling.write_grid_ply(tmp_path / "g.ply", 800)
    assert n == 800                                   # 2 · 20²
    path, written = bench_scaling.mesh_scene(tmp_path, 800, 8)
    scene = renderer.load_file(str(path))
    scene.build()
    # the grid and the light's two triangles
    assert scene.accel.n_triangles == written + 2
    image = renderer.render(scene, spp=1, seed=0).image
    assert np.isfinite(image).all() and image.max() > 0


def test_the_lights_scene_has_one_emitter_per_light(tmp_path):
    scene = renderer.load_file(str(bench_scaling.lights_scene(tmp_path, 7, 8)))
    scene.build()
    assert len(scene.emitters) == 7


def test_a_point_measures_load_build_and_render(tmp_path):
    path, _ = bench_scaling.mesh_scene(tmp_path, 50, 8)
    r = bench_scaling.measure(str(path), 8, 1, "path", 1)
    assert r["triangles"] == 52 and r["lights"] == 1
    assert min(r["read_s"], r["build_s"], r["render_s"], r["peak_mib"]) > 0
    assert r["samples_per_s"] == pytest.approx(64 / r["render_s"])


def test_an_unknown_curve_is_a_clear_error(capsys):
    with pytest.raises(ValueError, match="unknown scaling curve"):
        bench_scaling.scaling("nope")
    assert main(["bench", "--scaling", "nope"]) == 2
    assert "unknown scaling curve" in capsys.readouterr().err


@pytest.mark.slow
def test_one_point_per_curve_runs_in_a_fresh_process():
    for curve, sizes in (("triangles", [50]), ("lights", [3]), ("pixels", [(8, 1)])):
        table = bench_scaling.scaling(curve, sizes=sizes, log=None).splitlines()
        assert len(table) == 2

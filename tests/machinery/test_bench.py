"""The time-against-error benchmark (`renderer.bench`): its table, CSV, plot and interpolation.

A tiny bench (Cornell box at 32 × 32, 1 and 4 spp, against a reference rendered here by our
own path tracer) checks the columns and that the numbers are consistent with each other. The
crossing-time interpolation is checked on curves error = c · time^(-k), where log-log
interpolation is exact. Nothing here asserts a speed.
"""
from __future__ import annotations

import csv
import importlib.util
import math
import os

import numpy as np
import pytest

import renderer
from renderer import bench, bench_curves
from renderer.cli import main

HAVE_MITSUBA = importlib.util.find_spec("mitsuba") is not None


@pytest.fixture(scope="module")
def tiny():
    scene = renderer.load_builtin("cornell-box", res=32)
    reference = renderer.render(scene, spp=256, seed=99, integrator="path_bsdf").image
    return scene, reference


@pytest.fixture(scope="module")
def rows(tiny):
    scene, reference = tiny
    return bench.run_bench(scene, reference, ["path_bsdf", "emission"], [1, 4])


def test_rows_have_every_column_and_consistent_values(rows):
    assert len(rows) == 4
    assert [(r["curve"], r["spp"]) for r in rows] == [
        ("ours path_bsdf", 1), ("ours emission", 1), ("ours path_bsdf", 4), ("ours emission", 4)]
    for r in rows:
        assert set(bench_curves.COLUMNS) <= set(r)
        assert r["time_s"] > 0 and r["rays_per_s"] > 0
        assert r["samples_per_s"] == pytest.approx(32 * 32 * r["spp"] / r["time_s"])
        assert r["efficiency"] == pytest.approx(1 / (r["rmse"] ** 2 * r["time_s"]))
        assert r["rmse_masked"] <= r["rmse"] + 1e-12
        assert -1 <= r["ssim"] <= 1 and r["relmse"] > 0
        # Embree's share of our wall time: ray queries are part of every render, never all of it
        assert 0 < r["embree_share"] < 1
        # CPU seconds over wall seconds of a render on this process's threads: some, at most
        # every core of the machine
        assert 0 < r["cores_used"] <= os.cpu_count() * 1.05


def test_a_rung_that_ran_on_fewer_cores_than_its_curve_is_flagged():
    rows = [{"curve": "ours path", "spp": 16, "cores_used": 1.90, "time_s": 2.6},
            {"curve": "ours path", "spp": 64, "cores_used": 1.10, "time_s": 21.0},
            {"curve": "ours path", "spp": 256, "cores_used": 1.86, "time_s": 46.0},
            # one chunk at 1 spp runs on one core: parallelism that grows with spp is no load
            {"curve": "chunks", "spp": 1, "cores_used": 1.00, "time_s": 0.2},
            {"curve": "chunks", "spp": 4, "cores_used": 1.80, "time_s": 0.5},
            # a renderer that uses one core at every rung is not contended
            {"curve": "serial", "spp": 16, "cores_used": 0.97, "time_s": 5.0},
            {"curve": "serial", "spp": 64, "cores_used": 0.93, "time_s": 20.0},
            # no figure (worker processes): never flagged
            {"curve": "workers", "spp": 16, "cores_used": math.nan, "time_s": 1.0},
            {"curve": "workers", "spp": 64, "cores_used": math.nan, "time_s": 4.0}]
    flagged = bench_curves.contended_rungs(rows)
    assert [(r["curve"], r["spp"], best) for r, best in flagged] == [("ours path", 64, 1.90)]
    report = bench_curves.contended_report(rows)
    assert len(report) == 2 and "ours path 64 spp: 1.10 cores of 1.90" in report[1]
    assert bench_curves.contended_report(rows[2:]) == []


def test_table_and_csv_list_the_columns(rows, tmp_path):
    table = bench_curves.format_table(rows).splitlines()
    assert table[0].split() == list(bench_curves.COLUMNS)
    assert len(table) == 1 + len(rows)
    path = tmp_path / "bench.csv"
    bench_curves.write_csv(rows, path)
    with open(path, newline="") as fh:
        read = list(csv.DictReader(fh))
    assert list(read[0]) == list(bench_curves.COLUMNS)
    assert [int(r["spp"]) for r in read] == [1, 1, 4, 4]
    assert float(read[2]["rmse"]) == pytest.approx(rows[2]["rmse"])


def test_plot_is_written(rows, tmp_path):
    pytest.importorskip("matplotlib")
    bench_curves.plot_bench(rows, tmp_path / "bench.png", "tiny", reference_sigma=0.01)
    assert (tmp_path / "bench.png").stat().st_size > 0


def test_time_to_reach_is_exact_on_power_laws():
    for c, k in ((0.5, 0.5), (2.0, 0.25), (0.03, 1.0)):
        times = np.array([0.1, 0.4, 1.6, 6.4, 25.6])
        errors = c * times ** -k
        for target in (c * 0.2 ** -k, c * 3.0 ** -k, c * 20.0 ** -k):
            expected = (c / target) ** (1 / k)
            assert bench_curves.time_to_reach(times, errors, target) == pytest.approx(expected, rel=1e-12)
        # out of range: never reached, or already below at the first point
        assert bench_curves.time_to_reach(times, errors, errors.min() / 2) is None
        assert bench_curves.time_to_reach(times, errors, errors.max() * 2) is None
    # the points may come in any order
    assert bench_curves.time_to_reach([4.0, 1.0], [0.5, 1.0], 0.5 ** 0.5) == pytest.approx(2.0)


def test_crossing_report_compares_at_the_lowest_common_error():
    t = np.array([1.0, 4.0, 16.0, 64.0])
    rows = [{"curve": "ours path", "time_s": x, "rmse": 0.2 / math.sqrt(x), "spp": 1} for x in t]
    rows += [{"curve": "mitsuba llvm_ad_rgb", "time_s": x / 10, "rmse": 0.1 / math.sqrt(x),
              "spp": 1} for x in t]
    lines = bench_curves.crossing_report(rows, fixed=(0.05,))
    # lowest error both reach: max(0.2/8, 0.1/8) = 0.025; ours needs (0.2/0.025)² = 64 s and
    # Mitsuba (0.1/0.025)² / 10 = 1.6 s; at 0.05: 16 s and 0.4 s
    assert lines == ["time to reach RMSE 0.025: ours path 64 s / mitsuba llvm_ad_rgb 1.6 s = 40x",
                     "time to reach RMSE 0.05: ours path 16 s / mitsuba llvm_ad_rgb 0.4 s = 40x"]


def test_raw_embree_reports_rates_for_the_same_rays(tiny):
    scene, _ = tiny
    info = bench.raw_embree(scene, spp=2, threads=2)
    assert info["rays"] == 32 * 32 * 2
    assert info["render_rays_per_s"] > 0 and info["intersect_1_thread"] > 0
    assert info["ratio"] == pytest.approx(info["render_rays_per_s"] / info["intersect_2_threads"])


def test_command_line_bench_writes_table_and_csv(tmp_path, capsys):
    out = tmp_path / "b.csv"
    assert main(["bench", "cornell-box", "--spp-ladder", "1", "--csv", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "ours path" in text and "rmse" in text
    assert out.exists()
    assert main(["bench", "cornell-box", "--integrators", "nope"]) == 2
    with pytest.raises(SystemExit):
        main(["bench", "--spp-ladder"])


def test_bad_ladder_is_a_clear_error(capsys):
    assert main(["bench", "cornell-box", "--spp-ladder", "1,x"]) == 2
    assert "--spp-ladder" in capsys.readouterr().err


@pytest.mark.mitsuba
@pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")
def test_bench_runs_mitsuba_in_the_same_run(tiny):
    scene, reference = tiny
    rows = bench.run_bench(scene, reference, ["path_bsdf"], [1, 2], mitsuba_variants=["scalar_rgb"])
    assert [r["curve"] for r in rows] == ["ours path_bsdf", "mitsuba scalar_rgb"] * 2
    assert all(r["renderer"] == "mitsuba" and math.isnan(r["rays_per_s"])
               for r in rows if r["curve"].startswith("mitsuba"))


@pytest.mark.mitsuba
@pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed (the `reference` extra)")
def test_a_scene_without_a_committed_reference_gets_one_rendered_now(capsys):
    """A built-in scene that is no committed reference: Mitsuba renders its reference first
    (its chunks through the engine's backend, as `reference build` does), then the ladder."""
    assert main(["bench", "furnace-sphere", "-D", "res=8", "--reference-spp", "32",
                 "--spp-ladder", "1", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "no committed reference" in out and "(just now)" in out and "ours path" in out


def test_a_rung_slowed_by_load_keeps_its_place_by_sample_count():
    """A bench's rungs are in sample-count order even when a load spike makes a cheap rung take
    longer than the next (measured: orthogonal's 25-spp rung 66.4 s, its 121-spp one 40.1 s).
    Ordered by time, the curve's points would bracket the target between the wrong rungs."""
    times, errors, spp = [66.4, 40.1, 150.0], [0.012, 0.0082, 0.004], [25, 121, 529]
    # log-log between the 25- and 121-spp rungs, where the error crosses 0.01
    s = math.log(0.01 / 0.012) / math.log(0.0082 / 0.012)
    expected = math.exp(math.log(66.4) + s * math.log(40.1 / 66.4))
    assert bench_curves.time_to_reach(times, errors, 0.01, samples=spp) == pytest.approx(expected)
    assert bench_curves.time_to_reach(times, errors, 0.01) > 66.4   # by time: the wrong pair
    rows = [{"curve": "ours path orthogonal", "renderer": "ours", "variant": "numpy+embree",
             "sampler": "orthogonal", "integrator": "path", "time_s": t, "rmse": e, "spp": n}
            for t, e, n in zip(times, errors, spp)]
    rows += [dict(r, curve="mitsuba scalar_rgb orthogonal", renderer="mitsuba",
                  variant="scalar_rgb") for r in rows]
    line = bench_curves.target_table(rows, 0.01).splitlines()[2].split()
    assert line[:2] == ["path", "orthogonal"] and float(line[2]) == pytest.approx(expected, rel=0.01)


def test_time_to_reach_extrapolates_only_when_asked():
    times, errors = [1.0, 4.0], [0.2, 0.1]          # error = 0.2 / sqrt(t)
    assert bench_curves.time_to_reach(times, errors, 0.05) is None
    assert bench_curves.time_to_reach(times, errors, 0.05, extrapolate=True) == pytest.approx(16.0)
    # a curve that does not fall cannot be continued
    assert bench_curves.time_to_reach([1.0, 4.0], [0.1, 0.1], 0.05, extrapolate=True) is None


def _curve(curve, renderer_, variant, sampler, c, times):
    return [{"curve": curve, "renderer": renderer_, "variant": variant, "sampler": sampler,
             "integrator": "path", "time_s": t, "rmse": c / math.sqrt(t)} for t in times]


def test_target_table_pairs_each_sampler_with_mitsubas_and_marks_extrapolation():
    rows = (_curve("ours path stratified", "ours", "numpy+embree", "stratified", 0.2, [1, 4, 16])
            + _curve("mitsuba scalar_rgb stratified", "mitsuba", "scalar_rgb", "stratified", 0.1,
                     [1, 4, 16])
            + _curve("ours path sobol", "ours", "numpy+embree", "sobol", 0.1, [1, 4])
            + _curve("mitsuba scalar_rgb independent", "mitsuba", "scalar_rgb", "independent",
                     0.2, [1, 4, 16]))
    lines = bench_curves.target_table(rows, 0.05).splitlines()
    assert lines[1].split() == ["integrator", "sampler", "ours", "s", "scalar_rgb", "s",
                                "ours/scalar_rgb"]
    # stratified: ours (0.2/0.05)² = 16 s, Mitsuba (0.1/0.05)² = 4 s, both bracketed
    assert lines[2].split() == ["path", "stratified", "16", "4", "4.00"]
    # sobol against Mitsuba's independent (16 s): ours reaches 0.05 at exactly 4 s
    assert lines[3].split() == ["path", "sobol", "vs", "their", "independent", "4", "16", "0.25"]
    rows = _curve("ours path stratified", "ours", "numpy+embree", "stratified", 0.2, [1, 4]) + \
        _curve("mitsuba scalar_rgb stratified", "mitsuba", "scalar_rgb", "stratified", 0.1, [1, 4])
    # ours ends at 0.1 > 0.05: its 16 s is extrapolated, and so marked
    assert bench_curves.target_table(rows, 0.05).splitlines()[2].split() == [
        "path", "stratified", "~16", "4", "~4.00"]


def test_target_rmse_stops_each_curve_once_it_is_reached(tiny):
    scene, reference = tiny
    rows = bench.run_bench(scene, reference, ["path_bsdf", "emission"], [1, 2, 4], target=1e9)
    # every curve is below any error after its first rung
    assert [(r["curve"], r["spp"]) for r in rows] == [("ours path_bsdf", 1), ("ours emission", 1)]


def test_integrator_settings_reach_the_render(tiny):
    """`NAME:key=value` is parsed (numbers and booleans converted) and handed to the render:
    the solid-angle curve draws other light samples than the area one, with the same seed."""
    assert bench.integrator_spec("path") == ("path", {})
    assert bench.integrator_spec("path_nee:light_sampling=solid_angle:max_depth=3:hide_emitters=true") == (
        "path_nee", {"light_sampling": "solid_angle", "max_depth": 3, "hide_emitters": True})
    with pytest.raises(ValueError, match="key=value"):
        bench.integrator_spec("path:solid_angle")
    scene, reference = tiny
    rows = bench.run_bench(scene, reference, ["path_nee", "path_nee:light_sampling=solid_angle"], [2])
    assert [r["curve"] for r in rows] == ["ours path_nee", "ours path_nee:light_sampling=solid_angle"]
    assert rows[0]["rmse"] != rows[1]["rmse"]
    assert main(["bench", "cornell-box", "--integrators", "path:nope", "--spp-ladder", "1"]) == 2
    assert main(["bench", "cornell-box", "--integrators", "path:light_sampling=cone",
                 "--plans"]) == 2


def test_plans_takes_a_committed_reference_name_as_the_ladder_does(capsys):
    """`renderer bench NAME --plans` times the reference's scene (it used to want a file)."""
    assert main(["bench", "bump-plates", "--plans", "--integrators", "path", "--spp-ladder", "1",
                 "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "bench bump-plates --plans: 96x48, 1 spp" in out and "same image: yes" in out


def test_the_plan_table_reports_the_engines_embree_share(monkeypatch):
    """The share is Embree's seconds over workers x wall, as the engine reports it: not the
    seconds summed over threads over the wall time, which reads 2x with two threads."""
    import renderer.bench_plans as bp

    class Result:
        image = np.zeros((2, 2, 3), np.float32)
        stats = {"embree_share": 0.25}

    def fake_render(scene, **kw):
        scene.accel.seconds += 10.0       # thread-summed seconds that must not be read
        return Result()

    monkeypatch.setattr(renderer, "render", fake_render)
    rows = bp.plan_table(renderer.load_builtin("cornell-box", res=4), ["path"], spp=1, repeats=1,
                         log=None)
    assert rows[0]["embree_general"] == rows[0]["embree_plan"] == 0.25

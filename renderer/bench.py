"""Time against error: `renderer bench [SCENE]`.

For each of our integrators and each rung of a samples-per-pixel ladder, render the scene (two
threads by default), time it by the wall clock, and measure the error against the scene's
Mitsuba reference from `reference/`: RMSE, relMSE, SSIM, the edge-masked RMSE, and the
efficiency 1 / (MSE · time) — the quantity a better estimator improves (halving the variance at
the same cost doubles it). With `--mitsuba` the same scene — exported from our loaded Scene, as
for the references — is rendered by Mitsuba's scalar_rgb and (when a libLLVM ≥ 16 works)
llvm_ad_rgb at the same ladder in the same run, alternating with ours at every rung so that a
change in the machine's speed hits all of them. Every renderer renders once, untimed, before the
ladder: that builds our BVH and JIT-compiles Mitsuba's LLVM kernels. Each render also records
the cores it used (process CPU seconds over wall seconds), and the bench names the rungs that
used fewer than their curve did at a cheaper rung: on a shared machine, another process took CPU
from them, and their times are not a measure of the renderer.

The reference has noise of its own (its rms σ is printed); RMSEs near it measure the reference.

`--raw-embree` adds a second measurement: the primary-ray rate of our first-hit render (the
`emission` integrator: one ray per sample) against `Accel.intersect` alone on the same rays,
generated beforehand, with one and two threads — how much of Embree's speed the numpy around it
leaves.
"""
from __future__ import annotations

import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from .bench_curves import (contended_report, crossing_report, format_table, plot_bench,
                           target_table, write_csv)
from .verify import metrics

__all__ = ["run_bench", "raw_embree", "add_subparsers"]

DEFAULT_LADDER = (1, 4, 16, 64, 256)
#: the samplers Mitsuba has (ours also has `sobol`, compared with Mitsuba's `independent`)
MITSUBA_SAMPLERS = ("independent", "stratified", "multijitter", "orthogonal", "ldsampler")


def _errors(image, reference, mask) -> dict:
    mse = metrics.mse(image, reference)
    return {"rmse": math.sqrt(mse), "relmse": metrics.relmse(image, reference),
            "ssim": metrics.ssim(image, reference),
            "rmse_masked": metrics.rmse_masked(image, reference, mask), "_mse": mse}


def integrator_spec(text: str) -> tuple[str, dict]:
    """`NAME` or `NAME:key=value:key=value` (e.g. `path:light_sampling=solid_angle`): the
    integrator's name and its settings (integers, floats and true/false are converted)."""
    name, *settings = text.split(":")
    params = {}
    for item in settings:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"integrator setting '{item}' in '{text}' is not key=value")
        for convert in (int, float):
            try:
                params[key] = convert(value)
                break
            except ValueError:
                pass
        else:
            params[key] = {"true": True, "false": False}.get(value.lower(), value)
    return name, params


class _Ours:
    def __init__(self, scene, integrator: str, threads: int, seed: int, backend=None,
                 sampler: str | None = None):
        self.scene, self.integrator, self.threads, self.seed = scene, integrator, threads, seed
        self.name, self.params = integrator_spec(integrator)
        self.backend, self.sampler = backend, sampler
        self.curve = f"ours {integrator}" + (f" {sampler}" if sampler else "")

    def run(self, spp: int):
        import warnings

        import renderer
        from .samplers import make_sampler

        sampler = None
        if self.sampler:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")            # Mitsuba's rounding, said in the table
                # one randomisation: the same estimator as Mitsuba's (the bench needs no variance)
                sampler = make_sampler(self.sampler, spp, randomizations=1)
        t0, c0 = time.perf_counter(), time.process_time()
        result = renderer.render(self.scene, spp=None if sampler else spp, seed=self.seed + spp,
                                 integrator=self.name, threads=self.threads,
                                 backend=self.backend, sampler=sampler, **self.params)
        wall = time.perf_counter() - t0
        # this process's CPU seconds count the render only when it runs on this process's
        # threads (worker processes and a cluster keep theirs)
        in_process = self.backend is None or self.backend.name == "threads"
        self.cores_used = (time.process_time() - c0) / wall if in_process else float("nan")
        self.spp = int(result.stats["spp"])
        # Embree's seconds over the workers' wall seconds: how much of the render is ray queries
        self.embree_share = float(result.stats.get("embree_share", float("nan")))
        return result.image, wall, result.stats.get("rays", float("nan"))

    def row(self):
        return {"renderer": "ours", "integrator": self.integrator, "variant": "numpy+embree",
                "sampler": self.sampler or "scene's"}


class _Mitsuba:
    def __init__(self, scene, variant: str, threads: int, seed: int, workdir: str,
                 sampler: str | None = None):
        from .reference import mitsuba as mt

        self.variant, self.seed, self.sampler = variant, seed, sampler
        self.mi = mt.import_mitsuba(variant, threads=threads)
        self.integrator = mt.integrator_to_mitsuba(scene.integrator)
        d = mt.scene_to_mitsuba(scene, workdir)
        if sampler:
            d["sensor"]["sampler"] = {"type": sampler, "sample_count": 4}
        self.mi_scene = self.mi.load_dict(d)
        self.curve = f"mitsuba {variant}" + (f" {sampler}" if sampler else "")

    def run(self, spp: int):
        self.mi.set_variant(self.variant)
        t0, c0 = time.perf_counter(), time.process_time()
        image = np.array(self.mi.render(self.mi_scene, spp=spp, seed=self.seed + spp),
                         dtype=np.float32)[..., :3]
        wall = time.perf_counter() - t0
        self.cores_used = (time.process_time() - c0) / wall    # its threads are this process's
        # Mitsuba rounds the count for its stratified samplers, as ours does
        self.spp = int(self.mi_scene.sensors()[0].sampler().sample_count())
        self.embree_share = float("nan")      # Mitsuba does not report it
        return image, wall, float("nan")

    def row(self):
        return {"renderer": "mitsuba", "integrator": self.integrator["type"],
                "variant": self.variant, "sampler": self.sampler or "independent"}


def run_bench(scene, reference: np.ndarray, integrators=("path",), ladder=DEFAULT_LADDER,
              mitsuba_variants=(), threads: int = 2, seed: int = 0, log=None,
              backend=None, samplers=(), target: float | None = None) -> list[dict]:
    """Render `scene` at every spp of `ladder` with each runner and measure it against `reference`.

    integrators: our integrator names; mitsuba_variants: Mitsuba variants to run as well.
    backend: where our renders run (`renderer.engine`; default `threads` threads).
    samplers: sampler names; each integrator and each Mitsuba variant then runs once per
    sampler (Mitsuba with the same sampler type; ours only for `sobol`, which Mitsuba lacks).
    The spp column is what was rendered after the sampler's rounding.
    Runners alternate at every rung (per sampler: ours, then each Mitsuba variant with that
    sampler). target: an RMSE; a runner stops after its first rung at or below it (the rungs
    above it would only cost time: `bench_curves.time_to_reach` needs the two points around the
    target).
    Returns one dict per render with the keys of `bench_curves.COLUMNS`.
    """
    import tempfile

    scene.build()
    reference = np.asarray(reference, np.float32)[..., :3]
    cam = scene.camera
    if reference.shape[:2] != (cam.height, cam.width):
        raise ValueError(f"the reference is {reference.shape[1]}x{reference.shape[0]}, the scene "
                         f"renders {cam.width}x{cam.height}")
    mask = metrics.edge_mask(reference)
    rows = []
    with tempfile.TemporaryDirectory(prefix="renderer-bench-") as tmp:
        runners = []
        for s in list(samplers) or [None]:
            runners += [_Ours(scene, name, threads, seed, backend, s) for name in integrators]
            runners += [_Mitsuba(scene, v, threads, seed, f"{tmp}/{v}-{s}", s)
                        for v in mitsuba_variants if s is None or s in MITSUBA_SAMPLERS]
        for runner in runners:
            runner.run(1)                     # warm-up: BVH build, JIT compilation
        done = set()                          # runners that reached the target
        for spp in ladder:
            for runner in runners:
                if runner.curve in done:
                    continue
                image, wall, rays = runner.run(int(spp))
                samples = cam.width * cam.height * runner.spp
                err = _errors(image, reference, mask)
                row = {"curve": runner.curve, **runner.row(), "spp": runner.spp, "time_s": wall,
                       "samples_per_s": samples / wall, "rays_per_s": rays / wall,
                       "embree_share": runner.embree_share, "cores_used": runner.cores_used,
                       **{k: v for k, v in err.items() if not k.startswith("_")},
                       "efficiency": 1.0 / (err["_mse"] * wall) if err["_mse"] > 0 else math.inf}
                rows.append(row)
                if target is not None and row["rmse"] <= target:
                    done.add(runner.curve)
                if log:
                    log(f"  {runner.curve:24s} {spp:>6d} spp  {wall:8.3f} s  "
                        f"RMSE {row['rmse']:.4g}")
    return rows


# ---------------------------------------------------------------------------------------------
# our first-hit render against Embree alone
# ---------------------------------------------------------------------------------------------

def raw_embree(scene, spp: int = 8, threads: int = 2, seed: int = 0) -> dict:
    """Primary rays per second: our first-hit render, and `Accel.intersect` alone on its rays.

    The render is the `emission` integrator (one camera ray per sample). The same number of
    camera rays is generated beforehand, in the engine's chunk size, and only the intersection
    calls are timed, on one thread and split over `threads` threads.
    """
    import renderer
    from .engine import CHUNK

    scene.build()
    cam = scene.camera
    renderer.render(scene, spp=1, seed=seed, integrator="emission", threads=threads)
    result = renderer.render(scene, spp=spp, seed=seed, integrator="emission", threads=threads)
    render_rate = result.stats["rays"] / result.stats["time_s"]

    total = cam.width * cam.height * spp
    rng = np.random.default_rng(seed)
    batches = []
    for start in range(0, total, CHUNK):
        pixels = np.arange(start, min(start + CHUNK, total)) % (cam.width * cam.height)
        _, o, d = cam.pixel_rays(rng, pixels)
        batches.append((o, d))
    accel = scene.accel
    accel.intersect(*batches[0])

    def trace(part):
        for o, d in part:
            accel.intersect(o, d)

    t0 = time.perf_counter()
    trace(batches)
    one = total / (time.perf_counter() - t0)
    parts = [batches[i::threads] for i in range(threads)]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(threads) as pool:
        list(pool.map(trace, parts))
    many = total / (time.perf_counter() - t0)
    return {"rays": total, "render_rays_per_s": render_rate, "intersect_1_thread": one,
            f"intersect_{threads}_threads": many, "threads": threads,
            "ratio": render_rate / many}


def _plot_embree(info: dict, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = info["threads"]
    labels = ["first-hit render", "intersect, 1 thread", f"intersect, {n} threads"]
    values = [info["render_rays_per_s"], info["intersect_1_thread"], info[f"intersect_{n}_threads"]]
    fig, ax = plt.subplots(figsize=(5.6, 3.2), dpi=120)
    ax.barh(labels, [v / 1e6 for v in values], color=["#b40426", "#8db0fe", "#3b4cc0"])
    ax.set_xlabel("million primary rays per second")
    ax.set_title(f"our render reaches {100 * info['ratio']:.0f} % of Embree's rate")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------

def _ladder(text: str) -> list[int]:
    try:
        values = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ValueError(f"--spp-ladder expects comma-separated integers, got '{text}'") from None
    if not values or min(values) < 1:
        raise ValueError(f"--spp-ladder needs positive integers, got '{text}'")
    return values


def _names_reference(name: str) -> bool:
    """Whether `renderer bench NAME` means a committed (or defined) reference, not a file."""
    from .reference import reference_names
    from .reference import manifest as mf

    return name in reference_names() or name in mf.load_definitions(mf.default_dir())


def _bench_scene(args):
    """The scene `renderer bench SCENE --plans` times: a reference's scene, a built-in or a file."""
    from .cli import _parse_defines, load_scene
    from .reference import load_reference

    params = _parse_defines(args.define)
    if _names_reference(args.scene):
        return load_reference(args.scene).scene(**params)
    return load_scene(args.scene, params)


def _bench_reference(args, backend=None):
    """(scene, reference image, its variance, a note) for `renderer bench SCENE`.

    SCENE is a committed reference (its scene file and parameters, its image), or a built-in
    scene or a Mitsuba XML file: then the reference is rendered now by Mitsuba from the very
    scene we loaded (`--reference-spp` samples per pixel in 16 chunks, as `reference build`
    does, on `backend` when it is processes or Dask), since no committed image exists for it.
    """
    from .cli import _parse_defines, load_scene
    from .reference import load_reference, reference_names
    from .reference import mitsuba as mt

    params = _parse_defines(args.define)
    if _names_reference(args.scene):
        # a committed reference (or one defined but never built: the error says how to build it)
        ref = load_reference(args.scene)
        return (ref.scene(**params), ref.image, ref.variance,
                f"{ref.entry['spp']} spp {ref.entry['mitsuba']['variant']} (committed)")
    scene = load_scene(args.scene, params)
    try:
        variant, libllvm, note = mt.choose_variant("auto")
    except mt.MitsubaUnavailable as exc:
        raise ValueError(f"{args.scene} has no committed reference (committed: "
                         f"{', '.join(reference_names()) or 'none'}) and Mitsuba cannot render "
                         f"one now: {exc}") from None
    from .engine import ThreadBackend
    from .reference.chunk_job import make_job, mitsuba_threads, render_chunks_on

    print(f"{args.scene}: no committed reference; Mitsuba {variant} renders one now from the "
          f"same scene ({args.reference_spp} spp, {note})")
    mt.import_mitsuba(variant)
    chunks = 16
    if backend is None or backend.name == "threads":
        backend = ThreadBackend(1)     # one Mitsuba render at a time, on its own threads
    job = make_job(scene, max(1, -(-args.reference_spp // chunks)), variant, libllvm,
                   mitsuba_threads(backend))
    result = render_chunks_on(backend, job, args.reference_spp, chunks, seed=10_000,
                              progress=not args.quiet, desc=f"reference {args.scene}")
    return scene, result.mean, result.variance, f"{result.spp} spp {result.variant} (just now)"


def _cmd_plans(args, integrators) -> int:
    """`renderer bench SCENE --plans`: the general against the specialised bounce."""
    from .bench_plans import plan_table

    scene = _bench_scene(args)
    spp = _ladder(args.spp_ladder)[-1]
    cam = scene.camera
    print(f"bench {args.scene} --plans: {cam.width}x{cam.height}, {spp} spp, "
          f"{args.threads} thread(s), general and specialised bounce alternating")
    rows = plan_table(scene, integrators, spp, repeats=args.repeats, seed=args.seed,
                      threads=args.threads)
    return 0 if all(r["same"] for r in rows) else 1


def _cmd_scaling(args, integrators) -> int:
    """`renderer bench --scaling CURVES`: how time and memory grow (`bench_scaling`)."""
    from .bench_scaling import CURVES, scaling

    curves = [c.strip() for c in args.scaling.split(",") if c.strip()]
    unknown = sorted(set(curves) - set(CURVES))
    if unknown:
        print(f"error: unknown scaling curve {', '.join(unknown)}; choose from "
              f"{', '.join(CURVES)}", file=sys.stderr)
        return 2
    load_before = os.getloadavg()
    for curve in curves:
        print(f"scaling: {curve} ({integrators[0]}, {args.threads} thread(s), each point in a "
              f"fresh process)")
        print(scaling(curve, integrators[0], args.threads, log=None if args.quiet else print))
    print(f"load average (1, 5, 15 min) before {', '.join(f'{x:.2f}' for x in load_before)}; "
          f"after {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


def cmd_bench(args) -> int:
    from .integrators import ALIASES, integrator_names
    from .reference import mitsuba as mt

    integrators = []
    for x in (x.strip() for x in args.integrators.split(",")):
        if x:
            name, _, settings = x.partition(":")
            integrators.append(ALIASES.get(name, name) + (":" + settings if settings else ""))
    try:
        names = {integrator_spec(x)[0] for x in integrators}
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if (args.plans or args.scaling) and any(":" in x for x in integrators):
        print("error: integrator settings (NAME:key=value) are for the ladder, not --plans or "
              "--scaling", file=sys.stderr)
        return 2
    unknown = sorted(names - set(integrator_names()))
    if unknown:
        print(f"error: unknown integrator {', '.join(unknown)}; choose from "
              f"{', '.join(integrator_names())}", file=sys.stderr)
        return 2
    if args.plans:
        return _cmd_plans(args, integrators)
    if args.scaling:
        return _cmd_scaling(args, integrators)
    ladder = _ladder(args.spp_ladder)
    from .samplers import sampler_names

    samplers = [x.strip() for x in (args.samplers or "").split(",") if x.strip()]
    unknown = sorted(set(samplers) - set(sampler_names()))
    if unknown:
        print(f"error: unknown sampler {', '.join(unknown)}; choose from "
              f"{', '.join(sampler_names())}", file=sys.stderr)
        return 2
    from .engine import make_backend

    backend = make_backend(args.threads, args.processes, args.cluster)
    try:
        scene, ref_image, ref_variance, ref_note = _bench_reference(args, backend)
    except BaseException:
        backend.close()
        raise
    variants = []
    if args.mitsuba:
        try:
            best, _, note = mt.choose_variant("auto")
        except mt.MitsubaUnavailable as exc:
            backend.close()
            print(f"error: --mitsuba: {exc}", file=sys.stderr)
            return 2
        variants = ["scalar_rgb"] + (["llvm_ad_rgb"] if best == "llvm_ad_rgb" else [])
        print(f"Mitsuba {mt.mitsuba_version()}: {', '.join(variants)} ({note})")
    cam = scene.camera
    sigma = float(np.sqrt(np.mean(ref_variance)))
    print(f"bench {args.scene}: {cam.width}x{cam.height}, ladder {ladder} spp, "
          f"{backend.describe()}; reference {ref_note}, rms σ {sigma:.3g}")
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    try:
        rows = run_bench(scene, ref_image, integrators, ladder, variants, threads=args.threads,
                         seed=args.seed, log=None if args.quiet else print, backend=backend,
                         samplers=samplers, target=args.target_rmse)
    finally:
        backend.close()
    print(format_table(rows))
    for line in crossing_report(rows, fixed=(args.target_rmse or 0.01,)):
        print(line)
    if args.target_rmse:
        print(target_table(rows, args.target_rmse))
    for line in contended_report(rows):
        print(line)
    load_after = os.getloadavg()
    print(f"load average (1, 5, 15 min) before {', '.join(f'{x:.2f}' for x in load_before)}; "
          f"after {', '.join(f'{x:.2f}' for x in load_after)}; the bench took "
          f"{time.perf_counter() - t0:.0f} s on {os.cpu_count()} cores")
    if args.csv:
        write_csv(rows, args.csv)
        print(f"wrote {args.csv}")
    if args.plot:
        try:
            plot_bench(rows, args.plot, f"{args.scene} {cam.width}x{cam.height}", sigma)
            print(f"wrote {args.plot}")
        except ImportError:
            print("note: matplotlib is not installed; no plot (pip install matplotlib)",
                  file=sys.stderr)
    if args.raw_embree:
        info = raw_embree(scene, spp=args.embree_spp, threads=args.threads, seed=args.seed)
        n = info["threads"]
        print(f"primary rays: our first-hit render {info['render_rays_per_s'] / 1e6:.3g} M rays/s; "
              f"Accel.intersect alone on the same {info['rays']} rays "
              f"{info['intersect_1_thread'] / 1e6:.3g} M rays/s (1 thread), "
              f"{info[f'intersect_{n}_threads'] / 1e6:.3g} M rays/s ({n} threads); "
              f"ratio render / intersect = {info['ratio']:.3f}")
        if args.plot:
            path = Path(args.plot)
            out = path.with_name(path.stem + "-embree" + path.suffix)
            try:
                _plot_embree(info, out)
                print(f"wrote {out}")
            except ImportError:
                pass
    return 0


def add_subparsers(sub) -> None:
    """Register `renderer bench`."""
    p = sub.add_parser("bench", help="time against error for our integrators (and Mitsuba)")
    p.add_argument("scene", nargs="?", default="cornell-box-256",
                   help="a committed reference (`renderer reference list`; default "
                        "cornell-box-256), a built-in scene (`renderer scenes`) or a Mitsuba "
                        "XML file: without a committed reference Mitsuba renders one first")
    p.add_argument("-D", dest="define", action="append", metavar="NAME=VALUE",
                   help="override a <default> parameter of the scene")
    p.add_argument("--reference-spp", type=int, default=1024, metavar="N",
                   help="samples per pixel of a reference rendered now (default 1024)")
    p.add_argument("--integrators", default="path",
                   help="comma-separated integrator names (default path, Mitsuba's path tracer), "
                        "each optionally with settings NAME:key=value:... (e.g. "
                        "path:light_sampling=solid_angle)")
    p.add_argument("--spp-ladder", default=",".join(map(str, DEFAULT_LADDER)),
                   help="comma-separated samples per pixel (default 1,4,16,64,256)")
    p.add_argument("--mitsuba", action="store_true",
                   help="also render with Mitsuba scalar_rgb and llvm_ad_rgb, alternating")
    p.add_argument("--samplers", metavar="NAMES",
                   help="comma-separated samplers (e.g. independent,stratified,sobol): every "
                        "renderer runs once per sampler, Mitsuba with the same type (default: "
                        "the scene's)")
    p.add_argument("--target-rmse", type=float, metavar="X",
                   help="print the time each curve needs to reach RMSE X beside Mitsuba's, and "
                        "stop each curve after its first rung at or below X")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--processes", type=int, metavar="N",
                   help="run our renders on N worker processes instead of threads")
    p.add_argument("--cluster", metavar="ADDRESS",
                   help="run our renders on a Dask cluster (tcp://HOST:8786 or local:N)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--csv", help="write the table as CSV")
    p.add_argument("--plot", help="write the log-log plot (PNG)")
    p.add_argument("--raw-embree", action="store_true",
                   help="compare our first-hit ray rate with Accel.intersect alone")
    p.add_argument("--embree-spp", type=int, default=8, help="samples per pixel for --raw-embree")
    p.add_argument("--quiet", action="store_true", help="no per-render lines")
    p.add_argument("--plans", action="store_true",
                   help="time the general bounce against the one specialised to the scene's "
                        "features (path, path_nee, path_bsdf), at the ladder's last spp")
    p.add_argument("--scaling", metavar="CURVES",
                   help="comma-separated scaling curves instead of the ladder: pixels (film size "
                        "x spp), triangles (10^2 ... 10^6: read, BVH, render time, peak memory), "
                        "lights (1 ... 1000 area lights)")
    p.add_argument("--repeats", type=int, default=3,
                   help="with --plans: pairs of renders, alternating (default 3)")
    p.set_defaults(func=cmd_bench)

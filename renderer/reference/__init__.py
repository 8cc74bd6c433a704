"""Mitsuba 3 references: `renderer reference build | check | list`, and loading them in tests.

A reference is a Mitsuba render of *our loaded scene* (see `renderer.reference.mitsuba`) with
many samples, stored in `reference/` as NAME.exr (float32 mean, and the variance of that mean as
the `variance` layer), NAME.png (a preview) and an entry in `reference/manifest.json`.

The variance is measured, not assumed: the reference is K ≥ 16 renders ("chunks") of s samples
each with distinct seeds, and var(mean) = (sample variance of the K chunk means) / K. The first
and the second half of the chunks are two independent references; the RMSE between them, halved,
is the measured noise of the full reference (each half has twice the variance of the mean, their
difference four times), and the image z-test between the halves checks the variance estimate.

    from renderer.reference import load_reference
    ref = load_reference("cornell-box")          # ref.image, ref.variance, ref.entry
    scene = ref.scene()                          # our Scene, loaded as the reference was
"""
from __future__ import annotations

import datetime
import hashlib
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import manifest as mf
from .mitsuba import MitsubaUnavailable
from .partial import ChunkStore

__all__ = ["Reference", "load_reference", "reference_names", "build_reference", "check_references",
           "add_subparsers", "MitsubaUnavailable"]

DEFAULT_CHUNKS = 32


@dataclass
class Reference:
    """A committed reference: image and variance (H, W, 3) float32 and its manifest entry."""

    name: str
    image: np.ndarray
    variance: np.ndarray
    entry: dict
    folder: Path

    @property
    def scene_path(self) -> Path:
        return (self.folder / self.entry["scene"]).resolve()

    @property
    def params(self) -> dict:
        return dict(self.entry.get("params", {}))

    def scene(self, **overrides):
        """Our `Scene` from the reference's scene file and parameters (plus `overrides`)."""
        import renderer

        return renderer.load_file(self.scene_path, **{**self.params, **overrides})


def reference_names(folder=None) -> list[str]:
    """The references that have been built (in the manifest)."""
    return sorted(mf.load_manifest(Path(folder) if folder else mf.default_dir()))


def load_reference(name: str, folder=None) -> Reference:
    """Read the committed reference `name` (FileNotFoundError if it was never built)."""
    from ..imageio import read_exr

    folder = Path(folder) if folder else mf.default_dir()
    entries = mf.load_manifest(folder)
    if name not in entries:
        from ..scene.builtin import BUILTIN_SCENES

        buildable = name in mf.load_definitions(folder) or name in BUILTIN_SCENES
        how = (f"; build it with `renderer reference build {name}`" if buildable else
               "; reference build takes an entry of references.toml, a built-in scene or an "
               ".xml file")
        raise FileNotFoundError(f"no reference '{name}' in {folder / mf.MANIFEST} (built: "
                                f"{', '.join(sorted(entries)) or 'none'}{how})")
    entry = entries[name]
    image, variance = read_exr(folder / entry["image"])
    if variance is None:
        raise ValueError(f"{folder / entry['image']}: has no variance layer")
    return Reference(name, image, variance, entry, folder)


def _seed_for(name: str) -> int:
    """A fixed base seed per reference name, so that different references use different seeds."""
    return int(hashlib.sha256(name.encode()).hexdigest()[:5], 16) * 1000


def build_reference(definition: mf.Definition, folder=None, spp: int | None = None,
                    variant: str = "auto", chunks: int = DEFAULT_CHUNKS, seed: int | None = None,
                    progress: bool = True, log=print, backend=None) -> dict:
    """Render `definition` with Mitsuba, write NAME.exr / NAME.png, and return its manifest entry.

    backend: where the Mitsuba chunks render (a `renderer.engine` backend; default: here, one
    chunk at a time on Mitsuba's own threads); the reference is the same bit for bit. The
    caller stores the entry (`build` on the command line updates manifest.json).
    """
    from ..engine import ThreadBackend
    from .chunk_job import make_job, mitsuba_threads, render_chunks_on

    import renderer
    from ..imageio import write_exr, write_png
    from ..verify.metrics import image_z_test, rmse
    from . import mitsuba as mt

    folder = Path(folder) if folder else mf.default_dir()
    spp = int(spp or definition.spp)
    scene_file = definition.scene_path(folder)
    if not scene_file.exists():
        raise FileNotFoundError(f"{definition.name}: scene file {scene_file} does not exist")
    scene = renderer.load_file(scene_file, **definition.params)
    chosen, libllvm, note = mt.choose_variant(variant)
    log(f"{definition.name}: {scene_file.name} {definition.params or ''} -> Mitsuba "
        f"{mt.mitsuba_version()} {chosen} ({note})")
    mt.import_mitsuba(chosen)
    backend = backend or ThreadBackend(1)
    per_chunk = max(1, -(-spp // chunks))
    base_seed = _seed_for(definition.name) if seed is None else int(seed)
    # finished chunks are kept on disk until the reference is written: an interrupted build
    # started again with the same plan renders only the chunks that are missing
    plan = {"definition": definition.as_dict(),
            "files": mf.scene_hashes(scene_file, folder, definition.params),
            "spp_per_chunk": per_chunk, "chunks": chunks, "seed": base_seed, "variant": chosen,
            "mitsuba": mt.mitsuba_version()}
    store = ChunkStore(folder, definition.name, plan)
    kept = len(store.done())
    if kept:
        log(f"{definition.name}: resuming, {kept} of {chunks} chunks already done "
            f"(in {store.path})")
    # the export (scene dict and meshes) goes to each worker once, which loads it once
    job = make_job(scene, per_chunk, chosen, libllvm, mitsuba_threads(backend))
    if backend.name != "threads":
        log(f"{definition.name}: chunks on {backend.describe()}")
    result = render_chunks_on(backend, job, per_chunk * chunks, chunks, base_seed,
                              progress=progress, desc=definition.name, store=store)
    halves = image_z_test(result.half_mean[0], result.half_variance[0], result.half_mean[1],
                          result.half_variance[1])
    noise = {
        "rms_sigma": float(np.sqrt(np.mean(result.variance))),
        "rmse_between_halves_over_2": rmse(result.half_mean[0], result.half_mean[1]) / 2,
        "mean_relative_sigma": float(np.mean(np.sqrt(result.variance) /
                                             np.maximum(np.abs(result.mean), 1e-3))),
        "halves_z_test_p": halves.p_value,
        # the image sum's variance from the chunks (honest for splatted, correlated pixels)
        "image_sum_variance": [float(v) for v in result.sum_variance],
    }
    if not halves.passed:
        log(f"warning: {definition.name}: the two halves disagree more than their variance "
            f"allows ({halves.message})")
    image_path = folder / f"{definition.name}.exr"
    write_exr(image_path, result.mean, result.variance)
    write_png(folder / f"{definition.name}.png", result.mean)
    store.remove()
    cam = scene.camera
    entry = {
        **definition.as_dict(),
        "files": mf.scene_hashes(scene_file, folder, definition.params),
        "image": image_path.name,
        "preview": f"{definition.name}.png",
        "image_sha256": mf.sha256_file(image_path),
        "resolution": [cam.width, cam.height],
        "spp": result.spp,
        "chunks": result.chunks,
        "spp_per_chunk": result.spp_per_chunk,
        "seeds": {"first": result.seeds[0], "last": result.seeds[-1], "step": 1},
        "halves": [[result.seeds[0], result.seeds[chunks // 2 - 1]],
                   [result.seeds[chunks // 2], result.seeds[-1]]],
        "integrator": job.scene_dict["integrator"],
        "mitsuba": {"version": mt.mitsuba_version(), "variant": result.variant,
                    "libllvm": os.path.basename(libllvm) if libllvm else None},
        "render_time_s": round(result.time_s, 2),
        "noise": noise,
        "built": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    if result.spp != spp:
        log(f"note: {definition.name}: {spp} spp rounded up to {result.spp} "
            f"({chunks} chunks of {per_chunk})")
    log(f"{definition.name}: {cam.width}x{cam.height}, {result.spp} spp in {result.time_s:.1f} s; "
        f"noise: rms sigma {noise['rms_sigma']:.3g}, halves/2 "
        f"{noise['rmse_between_halves_over_2']:.3g}, halves test p = {halves.p_value:.2g}")
    return entry


def check_references(folder=None) -> dict[str, list[str]]:
    """{name: reasons} for every stale, missing or undefined reference ({} when all are fresh)."""
    folder = Path(folder) if folder else mf.default_dir()
    definitions = mf.load_definitions(folder)
    entries = mf.load_manifest(folder)
    problems = {}
    for name in sorted(set(definitions) | set(entries)):
        if name not in entries:
            problems[name] = ["defined in references.toml but never built"]
            continue
        reasons = mf.stale_reasons(name, entries[name], folder, definitions.get(name))
        if reasons:
            problems[name] = reasons
    return problems


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------

def _definitions_for(args, folder: Path) -> list[mf.Definition]:
    from ..scene.builtin import BUILTIN_SCENES

    definitions = mf.load_definitions(folder)
    params = {}
    for pair in args.define or []:
        if "=" not in pair:
            raise ValueError(f"-D expects name=value, got '{pair}'")
        key, value = pair.split("=", 1)
        params[key.strip()] = value.strip()
    if not args.scenes:
        if params:
            raise ValueError("-D applies to a scene file given on the command line")
        return list(definitions.values())
    chosen = []
    for item in args.scenes:
        if item in definitions and not item.endswith(".xml"):
            d = definitions[item]
            chosen.append(mf.Definition(d.name, d.scene, {**d.params, **params}, d.spp,
                                        d.description))
        elif item.endswith(".xml") or item in BUILTIN_SCENES:
            # a scene file, or a built-in scene by name (its file in the package)
            path = Path(BUILTIN_SCENES.get(item, item)).resolve()
            if not path.exists():
                raise FileNotFoundError(f"{item}: no such scene file")
            name = args.name or (item if item in BUILTIN_SCENES else path.stem)
            chosen.append(mf.Definition(name, os.path.relpath(path, folder.resolve()), params,
                                        args.spp or 8192, f"built from {item}"))
        else:
            raise ValueError(f"'{item}' is neither a reference in {folder / mf.DEFINITIONS} "
                             f"({', '.join(sorted(definitions)) or 'none'}), a built-in scene "
                             f"({', '.join(sorted(BUILTIN_SCENES))}) nor an .xml file")
    return chosen


def cmd_build(args) -> int:
    from ..engine import ClusterUnavailable, SchedulerLost, make_backend

    folder = Path(args.dir) if args.dir else mf.default_dir()
    folder.mkdir(parents=True, exist_ok=True)
    backend = None
    try:
        todo = _definitions_for(args, folder)
        if not todo:
            print(f"error: nothing to build: {folder / mf.DEFINITIONS} lists no references",
                  file=sys.stderr)
            return 2
        # Mitsuba renders one chunk at a time here on all cores: one thread drives it
        backend = make_backend(1, args.processes, args.cluster)
        for definition in todo:
            entry = build_reference(definition, folder, spp=args.spp, variant=args.variant,
                                    chunks=args.chunks, seed=args.seed, progress=not args.quiet,
                                    backend=backend)
            entries = mf.load_manifest(folder)
            entries[definition.name] = entry
            mf.save_manifest(folder, entries)
    except (MitsubaUnavailable, ClusterUnavailable) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: the chunks finished so far are kept; run the same command again "
              "to continue from them", file=sys.stderr)
        return 130
    except SchedulerLost as exc:
        print(f"error: {exc}; the chunks finished so far are kept: run the same command again "
              "to continue from them", file=sys.stderr)
        return 1
    finally:
        if backend is not None:
            backend.close()
    total = sum(f.stat().st_size for f in folder.glob("*") if f.is_file())
    print(f"{folder}: {total / 1e6:.1f} MB in all")
    return 0


def cmd_check(args) -> int:
    folder = Path(args.dir) if args.dir else mf.default_dir()
    problems = check_references(folder)
    entries = mf.load_manifest(folder)
    if not problems:
        print(f"all {len(entries)} references in {folder} match their scene files")
        return 0
    print(f"error: {len(problems)} reference(s) are stale; rebuild them with "
          f"`renderer reference build {' '.join(sorted(problems))}`:", file=sys.stderr)
    for name, reasons in sorted(problems.items()):
        print(f"  {name}: {'; '.join(reasons)}", file=sys.stderr)
    return 1


def cmd_list(args) -> int:
    folder = Path(args.dir) if args.dir else mf.default_dir()
    entries = mf.load_manifest(folder)
    definitions = mf.load_definitions(folder)
    problems = check_references(folder)
    if not entries and not definitions:
        print(f"no references in {folder}")
        return 0
    print(f"{'name':22s} {'size':>8s} {'spp':>6s} {'variant':12s} {'time':>8s} {'rms sigma':>10s}"
          f"  status")
    for name in sorted(set(entries) | set(definitions)):
        e = entries.get(name)
        status = "ok" if name not in problems else "stale"
        if e is None:
            print(f"{name:22s} {'-':>8s} {'-':>6s} {'-':12s} {'-':>8s} {'-':>10s}  not built")
            continue
        w, h = e["resolution"]
        print(f"{name:22s} {f'{w}x{h}':>8s} {e['spp']:>6d} {e['mitsuba']['variant']:12s} "
              f"{e['render_time_s']:>7.1f}s {e['noise']['rms_sigma']:>10.2e}  {status}")
    return 0


def add_subparsers(sub) -> None:
    """Register `renderer reference build | check | list`."""
    p = sub.add_parser("reference", help="build and verify the Mitsuba 3 references")
    rsub = p.add_subparsers(dest="reference_command", required=True)

    b = rsub.add_parser("build", help="render references with Mitsuba 3 (all, or the ones named)")
    b.add_argument("scenes", nargs="*", metavar="SCENE",
                   help="reference names from references.toml, or Mitsuba XML files")
    b.add_argument("--spp", type=int, help="samples per pixel (default: the definition's)")
    b.add_argument("--variant", default="auto", choices=("auto", "scalar_rgb", "llvm_ad_rgb"),
                   help="Mitsuba variant; auto prefers llvm_ad_rgb when a libLLVM >= 16 works")
    b.add_argument("--chunks", type=int, default=DEFAULT_CHUNKS,
                   help="renders with distinct seeds whose spread gives the variance (even, >= 16)")
    b.add_argument("--seed", type=int, help="seed of the first chunk (default: from the name)")
    b.add_argument("--name", help="name of the reference built from an XML file")
    b.add_argument("-D", dest="define", action="append", metavar="NAME=VALUE",
                   help="override a <default> parameter of the scene file")
    b.add_argument("--dir", help="the reference folder (default: reference/ in the repository)")
    b.add_argument("--processes", type=int, metavar="N",
                   help="render the chunks on N worker processes of this machine")
    b.add_argument("--cluster", metavar="ADDRESS",
                   help="render the chunks on a Dask cluster: tcp://HOST:8786 (a running "
                        "scheduler) or local:N (N local worker processes); needs the `cluster` "
                        "extra, and Mitsuba on every worker")
    b.add_argument("--quiet", action="store_true", help="no progress bar")
    b.set_defaults(func=cmd_build)

    c = rsub.add_parser("check", help="verify that every reference matches its scene files")
    c.add_argument("--dir", help="the reference folder")
    c.set_defaults(func=cmd_check)

    ls = rsub.add_parser("list", help="list the references")
    ls.add_argument("--dir", help="the reference folder")
    ls.set_defaults(func=cmd_list)

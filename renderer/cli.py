"""The command line: `renderer render | scenes | plugins | compare | reference | bench | grade | course | stress`.

Every command returns an exit status: 0 success, 1 a check that did not pass, 2 bad input.
Bad input is one line on stderr naming the file or key, never a traceback.
"""
from __future__ import annotations

import argparse
import os
import sys
import warnings
from pathlib import Path


def _parse_defines(pairs):
    params = {}
    for pair in pairs or []:
        if "=" not in pair:
            raise ValueError(f"-D expects name=value, got '{pair}'")
        name, value = pair.split("=", 1)
        params[name.strip()] = value.strip()
    return params


def load_scene(name_or_path: str, params: dict):
    """A built-in scene by name, or a Mitsuba XML file by path."""
    import renderer
    from renderer.scene.builtin import BUILTIN_SCENES

    if name_or_path in BUILTIN_SCENES:
        return renderer.load_builtin(name_or_path, **params)
    if not os.path.exists(name_or_path):
        raise renderer.SceneError(
            f"no such file, and not a built-in scene (built-ins: {', '.join(sorted(BUILTIN_SCENES))})",
            name_or_path)
    return renderer.load_file(name_or_path, **params)


#: image suffixes `--out` cannot write (it writes an EXR and its PNG preview)
_OTHER_IMAGE_SUFFIXES = (".jpg", ".jpeg", ".hdr", ".tif", ".tiff", ".bmp", ".pfm", ".ppm")


def output_paths(out: str | None, scene: str) -> tuple[Path, Path]:
    """(NAME.exr, NAME.png) for `--out`: NAME, NAME.exr and NAME.png all name the pair; without
    `--out`, the scene's name in the working directory."""
    if out is None:
        base = Path(Path(scene).stem)
    else:
        path = Path(out)
        suffix = path.suffix.lower()
        if suffix in (".exr", ".png"):
            base = path.with_suffix("")
        elif suffix in _OTHER_IMAGE_SUFFIXES:
            raise ValueError(f"--out {out}: this command writes an EXR and a PNG preview; give "
                             f"NAME, NAME.exr or NAME.png")
        else:
            base = path
    if not base.name or base.name in (".", ".."):
        raise ValueError(f"--out {out}: needs a file name, not a folder")
    return base.parent / (base.name + ".exr"), base.parent / (base.name + ".png")


def _student_render(scene, args, render):
    """A student copy's default render: the scene's integrator if every chapter it needs is
    finished, else the most complete one of the finished chapters (see course.student)."""
    from renderer.course.exercise import find_exercise_not_implemented, grade_command
    from renderer.course.student import default_integrators, open_exercises
    from renderer.integrators import INTEGRATORS, MITSUBA_TYPES, from_scene

    exercises = open_exercises() if args.integrator is None else None
    if not exercises:
        return render(from_scene(scene.integrator, args.integrator, max_depth=args.max_depth,
                                 rr_depth=args.rr_depth))
    wanted = MITSUBA_TYPES.get(scene.integrator.type, scene.integrator.type)
    chapter_of = {name: cls.chapter for name, cls in INTEGRATORS.items()}
    first = exercises[0]
    open_items = ", ".join(f"{e.item} ({e.where()})" for e in exercises
                           if e.chapter == first.chapter)
    for name in default_integrators(wanted, chapter_of, exercises):
        integrator = from_scene(scene.integrator, name, max_depth=args.max_depth,
                                rr_depth=args.rr_depth)
        try:
            result = render(integrator)
        except Exception as exc:  # an exercise of a finished-looking chapter still stubbed
            if find_exercise_not_implemented(exc) is None:
                raise
            continue
        if name != wanted:
            print(f"student copy: chapter {first.chapter} is not finished yet ({open_items}); "
                  f"this render uses {name} (chapter {chapter_of[name]}) instead of the scene's "
                  f"{wanted} (chapter {chapter_of.get(wanted, '?')}). Check your work with "
                  f"`{grade_command(first.item)}`", file=sys.stderr)
        return result
    from renderer.course.exercise import ExerciseNotImplemented

    # nothing renders without the open exercise: main prints its one line
    raise ExerciseNotImplemented(first.item, file=first.file, function=first.function)


def cmd_render(args) -> int:
    import signal

    import renderer
    from renderer.engine import RenderInterrupted, RenderLost, make_backend
    from renderer.engine.history import load_partial
    from renderer.engine.save import check_destination, save_render
    from renderer.tonemap import tonemap

    if args.spp is not None and args.spp < 1:
        raise ValueError(f"--spp must be at least 1, got {args.spp}")
    exr, _ = output_paths(args.out or args.resume, args.scene)
    check_destination(exr)
    scene = load_scene(args.scene, _parse_defines(args.define))
    partial = load_partial(args.resume) if args.resume else None
    spp = args.spp or (partial.history["target_spp"] if partial else scene.spp)
    sampler, said = choose_sampler(scene, args.sampler, spp, args.randomizations)
    if partial and partial.history["samples"] >= spp * scene.camera.width * scene.camera.height \
            and exr == Path(args.resume):
        print(f"{exr} already holds {partial.history['spp']:.4g} spp; nothing to render "
              f"(ask for more with --spp)")
        return 0
    backend = make_backend(args.threads, args.processes, args.cluster)
    status, note = 0, ""

    tried = []   # the integrators rendered with, the last one is the image's

    def render(integrator):
        tried.append(integrator)
        return renderer.render(scene, spp=spp, seed=args.seed, integrator=integrator,
                               progress=not args.quiet, backend=backend,
                               time_limit=args.time_limit, resume=partial, chunk=args.chunk,
                               sampler=sampler, group=args.group)

    try:
        result = _student_render(scene, args, render)
    except RenderInterrupted as stop:
        # a second Ctrl-C must not cut the write short
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        result, status, note = stop.result, 130, "interrupted"
    except RenderLost as lost:
        result, status, note = lost.result, 1, str(lost)
    finally:
        backend.close()
    h = result.history
    if result.stats["stopped"] == "time limit":
        note = f"stopped at the time limit of {args.time_limit:g} s"
    exr, png = save_render(result, exr, preview=lambda image: tonemap(image, args.exposure,
                                                                       args.tonemap),
                           film=scene.camera.film)
    s = result.stats
    print(f"{exr} and {png}: {scene.camera.width}x{scene.camera.height}, {h['spp']:.4g} spp, "
          f"{tried[-1].name}, {s['time_s']:.2f} s, {s['samples_per_s'] / 1e6:.2f} M samples/s, "
          f"{s['rays_per_s'] / 1e6:.2f} M rays/s ({s['backend']})")
    print(f"sampler: {said}; variance of the pixel mean: {s['variance']}"
          + ("" if s["honest_variance"] else " (the samples are correlated: this overstates or "
             "misstates the error; --randomizations 4 gives an honest one)"))
    if not result.complete:
        print(f"{note}: {h['samples']} of {h['target_samples']} samples are in {exr} "
              f"({h['spp']:.4g} of {h['target_spp']} spp); continue with "
              f"`renderer render {args.scene} --resume {exr}`", file=sys.stderr)
    return status


def choose_sampler(scene, name, spp, randomizations):
    """The sampler of a command-line render and how to say which: --sampler, else the scene's
    `<sampler>`, else our best (a scene that names none gets it, and the CLI says so)."""
    from renderer.samplers import BEST, make_sampler

    named = scene.camera.sampler
    if named is not None and named.implied:
        named = None            # made for -D spp=N: the scene itself names no sampler
    if name:
        why = "from --sampler"
    elif named is not None:
        name, why = named.name, "the scene's <sampler>"
    else:
        name, why = BEST, "the scene names none, so ours by default; --sampler NAME to choose"
    props = dict(named.props, seed=named.seed) if named is not None and named.name == name else {}
    sampler = make_sampler(name, spp, randomizations=randomizations, **props)
    K = sampler.randomizations
    count = f"{sampler.sample_count} spp" + (f" in {K} randomisations" if K > 1 else "")
    return sampler, f"{name}, {count} ({why})"


def cmd_scenes(args) -> int:
    from renderer.scene.builtin import list_builtins

    for name, description in list_builtins():
        print(f"{name:24s} {description}")
    return 0


def cmd_survey(args) -> int:
    from renderer.scene.survey import report, survey

    print(report(survey(args.folder, mitsuba=args.mitsuba, size=args.size)))
    return 0


#: the commands this module defines: their parsers need none of the other parts' modules
OWN_COMMANDS = ("render", "scenes", "survey")


class _Version(argparse.Action):
    """--version: the installed version, looked up only when asked for."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help="show the version and exit"):
        super().__init__(option_strings, dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        import renderer

        print(f"renderer {renderer.__version__}")
        parser.exit()


def build_parser(argv=None) -> argparse.ArgumentParser:
    """The command line's parser. With `argv` naming one of OWN_COMMANDS first, the other
    parts' commands are left out (their modules are not imported): they cannot be asked for
    on that command line."""
    from renderer.engine import CHUNK, GROUP
    from renderer.integrators import ALIASES, integrator_names
    from renderer.tonemap import TONEMAPS
    from renderer.samplers import sampler_names

    parser = argparse.ArgumentParser(prog="renderer", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("render", help="render a built-in scene or a Mitsuba 3 XML file")
    p.add_argument("scene", nargs="?", default="cornell-box",
                   help="a built-in scene name (see `renderer scenes`) or an XML file")
    p.add_argument("--integrator", choices=integrator_names() + sorted(ALIASES),
                   metavar="{" + ",".join(integrator_names()) + "}",
                   help="our integrator (default: the one the scene asks for; `path` is "
                        "Mitsuba's path tracer)")
    p.add_argument("--spp", type=int, help="samples per pixel (default: the scene's sample_count)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--sampler", choices=sampler_names(),
                   help="which numbers each sample gets (default: the scene's <sampler>, or "
                        "sobol, ours, when it names none)")
    p.add_argument("--randomizations", type=int, metavar="K",
                   help="K independent randomisations per pixel, from whose spread the variance "
                        "of a correlated sampler's pixel mean is estimated (default 1: Mitsuba's "
                        "samplers as Mitsuba renders them, with a per-sample variance that "
                        "misstates their error; sobol, whose one randomisation gives a "
                        "conservative variance from four blocks of its sequence)")
    p.add_argument("--max-depth", type=int, help="Mitsuba's max_depth (-1: unlimited)")
    p.add_argument("--rr-depth", type=int, help="depth at which Russian roulette starts")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--processes", type=int, metavar="N",
                   help="render on N worker processes instead of threads")
    p.add_argument("--cluster", metavar="ADDRESS",
                   help="render on a Dask cluster: tcp://HOST:8786 (a running scheduler) or "
                        "local:N (N local worker processes); needs the `cluster` extra")
    p.add_argument("--chunk", type=int, default=CHUNK, metavar="SAMPLES",
                   help=f"camera samples per task (default {CHUNK}; larger tasks cost a cluster "
                        "less scheduling); the same seed and chunk give the same image anywhere")
    p.add_argument("--group", type=int, default=GROUP, metavar="CHUNKS",
                   help=f"chunks whose film sums a Dask worker adds up before they travel "
                        f"(default {GROUP}): the client receives one film per group")
    p.add_argument("--time-limit", type=float, metavar="SECONDS",
                   help="stop after SECONDS and write the samples done (resumable)")
    p.add_argument("--resume", metavar="PARTIAL.exr",
                   help="continue an interrupted render (to --spp, default its target) with "
                        "fresh samples and its own seed; writes back to it unless --out is given")
    p.add_argument("--out", metavar="NAME[.exr|.png]",
                   help="writes NAME.exr (linear, with variance) and NAME.png (preview); "
                        "default: the scene's name in the working directory")
    p.add_argument("--exposure", type=float, default=0.0, metavar="STOPS",
                   help="brighten (or darken, negative) the PNG preview by 2^STOPS")
    p.add_argument("--tonemap", choices=TONEMAPS, default="clip",
                   help="the PNG preview's curve: clip (as Mitsuba), reinhard, aces "
                        "(the EXR stays linear)")
    p.add_argument("-D", dest="define", action="append", metavar="NAME=VALUE",
                   help="override a <default> parameter of the scene file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("scenes", help="list the built-in scenes")
    p.set_defaults(func=cmd_scenes)

    p = sub.add_parser("survey", help="load and render every scene file of a folder (scenes "
                       "written by others) and count why the rest are refused")
    p.add_argument("folder", help="a folder of Mitsuba XML files (MANIFEST.tsv names them)")
    p.add_argument("--mitsuba", action="store_true",
                   help="load each file with Mitsuba 3 too (scalar_rgb), with the same placeholders")
    p.add_argument("--size", type=int, default=16, help="the rendered window's side in pixels")
    p.set_defaults(func=cmd_survey)

    if argv and argv[0] in OWN_COMMANDS:
        return parser
    for module in ("renderer.plugin_list", "renderer.compare", "renderer.reference", "renderer.bench",
                   "renderer.course.cli", "renderer.stress.cli"):
        try:
            mod = __import__(module, fromlist=["add_subparsers"])
        except ImportError as exc:
            if exc.name and exc.name.startswith("renderer"):
                continue  # that part of the tool is not installed in this copy
            raise
        mod.add_subparsers(sub)
    return parser


def main(argv=None) -> int:
    # warnings are for the user of the command line: one line each, without source locations
    warnings.formatwarning = lambda message, category, *rest, **kw: f"warning: {message}\n"
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(argv).parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        from renderer.engine import ClusterUnavailable
        from renderer.course.exercise import find_exercise_not_implemented, todo_line
        from renderer.imageio import ImageError
        from renderer.scene.errors import SceneError

        # a student's unfinished exercise: one line naming it and how to check it, exit 2
        stub = find_exercise_not_implemented(exc)
        if stub is not None:
            print(todo_line(stub), file=sys.stderr)
            return 2
        if isinstance(exc, (SceneError, ImageError, ValueError, FileNotFoundError,
                            ClusterUnavailable)):
            print(f"error: {exc}", file=sys.stderr)
            return 2
        raise


if __name__ == "__main__":
    sys.exit(main())

"""An educational path tracer: numpy for shading, Embree for ray queries.

The public API is shaped like Mitsuba 3's so that its users feel at home::

    import renderer
    scene = renderer.load_file("scene.xml", spp=64)      # or renderer.load_dict({...})
    image, variance = renderer.render(scene, spp=64, seed=1, integrator="path")
    renderer.write_exr("out.exr", image, variance)
"""
from .imageio import read_exr, write_exr, write_png
from .engine import RenderResult
from .scene.errors import SceneError
from .scene.transform import look_at, rotate, scale, translate

__all__ = ["__version__", "load_file", "load_dict", "load_builtin", "render", "read_exr", "write_exr",
           "write_png", "RenderResult", "SceneError", "look_at", "rotate", "scale", "translate"]


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("renderer")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "0+unknown"


def __getattr__(name):
    # the installed version is looked up when asked for: importlib.metadata costs start-up time
    if name == "__version__":
        return _version()
    raise AttributeError(f"module 'renderer' has no attribute '{name}'")


def load_file(path, **params):
    """Load a Mitsuba 3 XML scene; `params` override its `<default>` parameters (like -D)."""
    from .scene.load_xml import load_file as _load_file
    return _load_file(path, **params)


def load_dict(d, **kwargs):
    """Load a scene from a dict in Mitsuba's `load_dict` schema."""
    from .scene.load_dict import load_dict as _load_dict
    return _load_dict(d, **kwargs)


def load_builtin(name, **params):
    """Load one of the scenes shipped with the package (`renderer scenes` lists them)."""
    from .scene.builtin import load_builtin as _load_builtin
    return _load_builtin(name, **params)


def render(scene, spp: int | None = None, seed: int = 0, integrator=None, threads: int = 2,
           progress: bool = False, backend=None, time_limit: float | None = None, resume=None,
           chunk: int | None = None, sampler=None, group: int | None = None,
           **params) -> RenderResult:
    """Render `scene` and return a `RenderResult` (unpacks as `image, variance`).

    spp: samples per pixel (default: the scene's sampler `sample_count`), rounded as the
    sampler requires. sampler: a name (see `renderer.samplers.sampler_names()`), a `Sampler`,
    or None for the scene's `<sampler>` (Mitsuba's `independent` when the scene names none).
    integrator: a name (see `renderer.integrators.integrator_names()`), an `Integrator` object,
    or None for the one the scene file asks for. params: integrator settings with Mitsuba's names
    (max_depth, rr_depth, hide_emitters) overriding the scene's.
    image and variance are (height, width, 3) float32 arrays; variance is that of the pixel mean
    (per-sample for independent samples, from the randomisations for correlated samplers; see
    `stats["variance"]`).
    backend: where the chunks run (`renderer.engine.ThreadBackend` with `threads` threads by
    default, `ProcessBackend`, `DaskBackend`); the image is the same on all of them, bit for bit.
    time_limit: stop after this many seconds, keeping the chunks done. resume: an earlier
    partial render (`renderer.engine.history.load_partial(path)`) to continue up to `spp`.
    chunk: camera samples per task (default `renderer.engine.CHUNK`). group: chunks whose sums
    are added together before they are merged (on a Dask worker; default
    `renderer.engine.GROUP`).
    """
    from .integrators import Integrator, from_scene, with_film_channels
    from .engine import CHUNK, GROUP, render_samples
    from .samplers import scene_sampler

    if not isinstance(integrator, Integrator):
        integrator = from_scene(scene.integrator, integrator, **params)
    integrator = with_film_channels(scene, integrator)
    return render_samples(scene, integrator, spp, seed=seed, threads=threads,
                          progress=progress, backend=backend, time_limit=time_limit,
                          resume=resume, chunk=chunk or CHUNK, group=group or GROUP,
                          sampler=scene_sampler(scene, sampler, spp))

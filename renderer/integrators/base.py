"""What every integrator shares: settings with Mitsuba's names, continuing rays, hemisphere
sampling. The per-group shading steps (BSDF sampling and evaluation, emission) are in
`dispatch.py`."""
from __future__ import annotations

import numpy as np

from ..accel import spawn_origin
from ..frame import to_local, to_world
from .dispatch import each_group, hit_attributes
from .russian_roulette import RR_MODES


class Integrator:
    """Base class. An integrator turns camera rays into radiance samples.

    Settings follow Mitsuba: `max_depth` counts path vertices (1: only emitters seen directly,
    2: direct lighting, -1: no limit), `rr_depth` is the depth at which Russian roulette starts,
    `hide_emitters` hides emitters seen directly by the camera.
    """

    name = "base"
    chapter = 0
    channels = ("R", "G", "B")
    #: the parameters this integrator reads, with their defaults
    defaults: dict = {}

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        # the `Parameters:` block `renderer plugins` prints, from the settings the class reads
        doc = cls.__doc__ or ""
        if "Parameters:" not in doc:
            lines = [f"    - {key} ({_TYPE_NAMES[type(value)]}, {_default_text(value)}): "
                     f"{SETTING_TEXT.get(key, 'see the class documentation')}"
                     for key, value in cls.defaults.items()]
            block = ("Parameters:\n" + "\n".join(lines)) if lines else "Parameters: none"
            cls.__doc__ = doc.rstrip() + "\n\n    " + block

    def __init__(self, **params):
        unknown = sorted(set(params) - set(self.defaults))
        if unknown:
            raise ValueError(f"integrator '{self.name}' has no parameter {', '.join(unknown)}; "
                             f"it takes {', '.join(sorted(self.defaults)) or 'none'}")
        settings = {**self.defaults, **params}
        if "rr" in settings and settings["rr"] not in RR_MODES:
            # checked here, not halfway through a render
            raise ValueError(f"integrator '{self.name}': unknown Russian roulette rule "
                             f"{settings['rr']!r}; choose one of {', '.join(RR_MODES)}")
        for key, value in settings.items():
            setattr(self, key, value)
        self.settings = settings
        #: the settings given (the rest are defaults), and the Mitsuba type the scene named
        self.params = dict(params)
        self.type = (type(self).__dict__.get("plugin_names") or (self.name,))[0]

    #: the bounce's optional steps (`plan.BouncePlan`); None: chosen from the scene's features
    plan = None

    def bounce_plan(self, scene):
        """The steps of a bounce this render runs: `self.plan`, or the leanest one for `scene`."""
        from .plan import BouncePlan

        return self.plan if self.plan is not None else BouncePlan.for_scene(scene)

    def __repr__(self):
        args = ", ".join(f"{k}={v}" for k, v in self.settings.items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other):
        return (type(self) is type(other) and self.type == other.type
                and repr(self) == repr(other))

    __hash__ = object.__hash__

    @classmethod
    def from_props(cls, props):
        """Read the settings of `defaults` with the types of their defaults (the registry's
        contract); a value the constructor refuses is a SceneError at the integrator."""
        params = {}
        for key, default in cls.defaults.items():
            if props.has(key):
                params[key] = read_setting(props, key, default)
        return cls.built(props, **params)

    @classmethod
    def built(cls, props, **params):
        """`cls(**params)` loaded as the scene's type, its ValueErrors located at the plugin."""
        try:
            integrator = cls(**params)
        except ValueError as exc:
            raise props.where.error(str(exc)) from None
        integrator.type = props.type
        return integrator

    def to_mitsuba(self) -> dict:
        """Mitsuba's integrator of the same type, with the settings Mitsuba shares with us."""
        out = {"type": self.type}
        for key in MITSUBA_SETTINGS.get(self.type, ("max_depth", "rr_depth", "hide_emitters")):
            if key in self.params:
                value = self.params[key]
                out[key] = value if isinstance(value, (bool, str)) else int(value)
        return out

    def with_settings(self, **given) -> "Integrator":
        """A copy with `given` settings changed (the command line's overrides); the ones this
        integrator does not take are left out (the caller warns)."""
        params = {**self.params, **{k: v for k, v in given.items() if k in self.defaults}}
        copy = type(self)(**params)
        copy.type = self.type
        return copy

    def radiance(self, scene, origins: np.ndarray, directions: np.ndarray, sampler) -> np.ndarray:
        """Estimates of L along each camera ray: (len(channels), n) float32.

        sampler: the chunk's sample stream (renderer/samplers/), whose lanes are the n camera
        samples, or a numpy Generator (independent numbers). Draws name the lanes they are for.
        """
        raise NotImplementedError


_TYPE_NAMES = {bool: "boolean", int: "integer", float: "float", str: "string"}

#: what the settings shared by several integrators mean (their `Parameters:` lines)
SETTING_TEXT = {
    "max_depth": "the most path vertices (1: emitters seen directly, 2: direct light, -1: no "
                 "limit), as Mitsuba counts them",
    "rr_depth": "the depth at which Russian roulette starts",
    "rr": "the survival rule (ours, not Mitsuba's): mitsuba, seed, bounded or none",
    "hide_emitters": "emitters seen directly by the camera are black",
    "light_selection": "how NEE picks a light: uniform (as Mitsuba) or power (ours)",
    "heuristic": "the MIS weights: power (as Mitsuba) or balance (ours)",
    "sampling": "where directions come from (ours)",
    "samples_per_pass": "Mitsuba divides the work into passes of this many samples per pixel "
                        "(-1: one pass); the sample count must be a multiple of it",
}

#: the settings each Mitsuba integrator type reads (what `to_mitsuba` passes on)
MITSUBA_SETTINGS = {
    "path": ("max_depth", "rr_depth", "hide_emitters"),
    "volpath": ("max_depth", "rr_depth", "hide_emitters"),
    "volpathmis": ("max_depth", "rr_depth", "hide_emitters"),
    "ptracer": ("max_depth", "rr_depth", "hide_emitters", "samples_per_pass"),
    "direct": ("shading_samples", "emitter_samples", "bsdf_samples", "hide_emitters"),
    "depth": (), "aov": (), "moment": (),
}


def nested_integrators(owner: str, integrators) -> list:
    """The [(name, Integrator)] a wrapping integrator (`owner`: aov, moment) runs per camera ray,
    checked: each must be one we run, and none may splat light paths (a particle tracer has no
    radiance per camera ray to wrap)."""
    nested = list(integrators)
    for name, child in nested:
        if not isinstance(child, Integrator):
            raise ValueError(f"{owner}: the nested integrator '{name}' has the type "
                             f"'{child.type}', which does not run here")
        if getattr(child, "splats", False):
            raise ValueError(f"{owner}: the nested integrator '{name}' is a particle tracer "
                             f"('{child.type}'): it splats light paths and has no radiance "
                             f"per camera ray to nest")
    return nested


def _default_text(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    return f'"{value}"' if isinstance(value, str) else str(value)


def read_setting(props, key: str, default):
    """One setting, read with the type of its default (max_depth may be -1: no limit)."""
    if isinstance(default, bool):
        return props.bool(key)
    if isinstance(default, int):
        return props.int(key, minimum=-1 if key == "max_depth" else 0 if key.endswith(
            "_samples") else 1 if key == "rr_depth" else None)
    if isinstance(default, float):
        return props.float(key)
    return props.string(key)


def depth_limit(max_depth: int) -> float:
    """Mitsuba's max_depth = -1 means no limit."""
    return float("inf") if max_depth < 0 else max_depth


def accumulate(L: np.ndarray, paths: np.ndarray, values: np.ndarray) -> None:
    """L[:, paths] += values for distinct camera-sample indices paths (k,) and values (3, k).

    The current sums are gathered in one call (np.take without the bounds check), added to,
    and written back one row at a time: a one-dimensional scatter into each row is about twice
    as fast as numpy's scatter along the last axis of a (3, n) array, and `row[paths] +=`
    would gather each row again through fancy indexing (about 1.5 times the cost of the
    whole). The sums are the same floats.
    """
    total = np.take(L, paths, axis=1, mode="clip")
    total += values
    for row, value in zip(L, total):
        row[paths] = value


def continue_rays(scene, si, wi_world: np.ndarray):
    """Origins for rays leaving the hit points along wi, offset off the surface."""
    return spawn_origin(si.p, si.ng, wi_world, si.p_error, getattr(si, "p_offset", None))


#: directions an integrator can draw from the hemisphere, instead of asking the BSDF
HEMISPHERE_STRATEGIES = ("uniform", "cosine")


def sample_hemisphere(scene, si, wo_world: np.ndarray, u: np.ndarray, strategy: str):
    """Draw ω_i from the hemisphere on the side of wo, and weight it by f·|cos θ_i| / p(ω_i).

    The BSDF is only evaluated here, never sampled, so delta lobes (mirrors) contribute nothing:
    hemisphere sampling cannot find a direction of zero measure.
    Returns (wi_world (3, m), weight (3, m), pdf (m,) per steradian).
    """
    from ..sampling import cosine_hemisphere, uniform_hemisphere

    if strategy == "uniform":
        wi, pdf = uniform_hemisphere(u)
    elif strategy == "cosine":
        wi, pdf = cosine_hemisphere(u)
    else:
        raise ValueError(f"unknown hemisphere strategy '{strategy}'; choose one of "
                         f"{', '.join(HEMISPHERE_STRATEGIES)}")
    wo = to_local(wo_world, si.s, si.t, si.n)
    # BEGIN EXERCISE ch05.hemisphere-estimator
    # the hemisphere the viewer is in: flip the samples below the surface when wo is
    wi = wi.copy()
    wi[2] = np.where(wo[2] < 0, -wi[2], wi[2])
    # END EXERCISE
    f = np.zeros((3, wi.shape[1]), np.float32)
    for rays, bsdf in each_group(scene.bsdf_groups, si.material, skip_delta=True):
        f[:, rays] = bsdf.eval(wo[:, rays], wi[:, rays], hit_attributes(si, rays))
    # BEGIN EXERCISE ch05.hemisphere-estimator
    # one sample of ∫ f L_i cos dω: f·cos/p times the L_i the caller finds along wi
    weight = f * np.abs(wi[2]) / np.maximum(pdf, np.float32(1e-20))
    # END EXERCISE
    return to_world(wi, si.s, si.t, si.n), weight.astype(np.float32), pdf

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

    #: the bounce's optional steps (`plan.BouncePlan`); None: chosen from the scene's features
    plan = None

    def bounce_plan(self, scene):
        """The steps of a bounce this render runs: `self.plan`, or the leanest one for `scene`."""
        from .plan import BouncePlan

        return self.plan if self.plan is not None else BouncePlan.for_scene(scene)

    def __repr__(self):
        args = ", ".join(f"{k}={v}" for k, v in self.settings.items())
        return f"{type(self).__name__}({args})"

    def radiance(self, scene, origins: np.ndarray, directions: np.ndarray, sampler) -> np.ndarray:
        """Estimates of L along each camera ray: (len(channels), n) float32.

        sampler: the chunk's sample stream (renderer/samplers/), whose lanes are the n camera
        samples, or a numpy Generator (independent numbers). Draws name the lanes they are for.
        """
        raise NotImplementedError


def depth_limit(max_depth: int) -> float:
    """Mitsuba's max_depth = -1 means no limit."""
    return float("inf") if max_depth < 0 else max_depth


def continue_rays(scene, si, wi_world: np.ndarray):
    """Origins for rays leaving the hit points along wi, offset off the surface."""
    return spawn_origin(si.p, si.ng, wi_world, si.p_error)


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

"""Mitsuba's `direct` integrator (chapter 9): emission plus direct light at the first hit only,
with several light and BSDF samples combined by multiple importance sampling."""
from __future__ import annotations

import numpy as np

from ..accel import shadow_rays
from ..frame import to_local
from ..interaction import surface_interaction
from ..registry import register
from ..samplers import as_stream, draw_1d_2d
from ..sampling import power_heuristic
from .base import Integrator, continue_rays
from .dispatch import emitted_radiance, emitter_hits, emitter_points, eval_bsdfs, sample_bsdfs


@register("integrator", "direct")
class DirectIntegrator(Integrator):
    """L = L_e(x₁) + the direct light at the camera ray's first hit x₁, estimated with
    N_e = `emitter_samples` light samples and N_b = `bsdf_samples` BSDF samples:

        L_d ≈ Σ_j w_e(ω_j)/N_e · f·|cos|·L_e/p_e  +  Σ_k w_b(ω_k)/N_b · f·|cos|·L_e/p_b

    with the power heuristic on the sample-count-weighted densities (per steradian):
    w_e = (N_e p_e)² / ((N_e p_e)² + (N_b p_b)²), w_b likewise, so the weights of one direction
    sum to one over the N_e + N_b samples. A delta light (point, spot, directional) cannot be
    found by a BSDF sample: its light samples keep the whole weight, w_e = 1. With one sample
    of each (the default) this is our `path` stopped after two path vertices.

    Difference from Mitsuba: Mitsuba gives a delta light's samples the weight 1 without dividing
    by N_e, so with emitter_samples = N it shows point lights N times too bright (checked with
    Mitsuba 3.9); we divide (the estimator stays unbiased). With emitter_samples = 1 the two agree.

    Parameters:
    - shading_samples (integer, 1): the default of both counts below
    - emitter_samples (integer, shading_samples): light samples per camera ray (0: none)
    - bsdf_samples (integer, shading_samples): BSDF samples per camera ray (0: none)
    - hide_emitters (boolean, false): emitters seen directly by the camera are black
    - light_selection (string, "uniform"): how a light is picked: uniform (as Mitsuba) or power
    """

    name = "direct"
    chapter = 9
    defaults = {"hide_emitters": False, "light_selection": "uniform", "shading_samples": 1,
                "emitter_samples": -1, "bsdf_samples": -1}

    def __init__(self, **params):
        super().__init__(**params)
        for key in ("shading_samples", "emitter_samples", "bsdf_samples"):
            value = getattr(self, key)
            if value < (0 if key == "shading_samples" else -1) or value != int(value):
                raise ValueError(f"direct: {key} must be a count of samples, got {value}")
        # -1: not given, so shading_samples decides (Mitsuba's rule)
        self.n_emitter = self.shading_samples if self.emitter_samples < 0 else self.emitter_samples
        self.n_bsdf = self.shading_samples if self.bsdf_samples < 0 else self.bsdf_samples

    def to_mitsuba(self) -> dict:
        out = {"type": "direct", "emitter_samples": int(self.n_emitter),
               "bsdf_samples": int(self.n_bsdf)}
        if "hide_emitters" in self.params:
            out["hide_emitters"] = bool(self.hide_emitters)
        return out

    @classmethod
    def from_props(cls, props):
        params = {}
        for key in ("shading_samples", "emitter_samples", "bsdf_samples"):
            if props.has(key):
                params[key] = props.int(key, minimum=0)
        if props.has("hide_emitters"):
            params["hide_emitters"] = props.bool("hide_emitters")
        if props.has("light_selection"):
            params["light_selection"] = props.string("light_selection")
        return cls.built(props, **params)

    def radiance(self, scene, origins, directions, sampler):
        n = origins.shape[1]
        sampler = as_stream(sampler, n)
        lights = scene.light_sampler(self.light_selection)
        L = np.zeros((3, n), np.float32)
        hit = scene.accel.intersect(origins, directions)
        miss = np.flatnonzero(~hit.valid)
        if scene.environment is not None and miss.size and not self.hide_emitters:
            L[:, miss] = scene.environment.eval(directions[:, miss])
        alive = np.flatnonzero(hit.valid)
        if alive.size == 0:
            return L
        si = surface_interaction(scene, hit.prim[alive], hit.u[alive], hit.v[alive], hit.t[alive])
        wo = -directions[:, alive]
        if not self.hide_emitters:
            L[:, alive] += emitted_radiance(scene, si, wo)
        wo_local = to_local(wo, si.s, si.t, si.n)
        ne, nb = np.float32(self.n_emitter), np.float32(self.n_bsdf)
        for _ in range(self.n_emitter if not lights.empty else 0):
            self._light_sample(scene, lights, si, wo_local, alive, L, sampler, ne, nb)
        for _ in range(self.n_bsdf):
            self._bsdf_sample(scene, lights, si, wo, wo_local, alive, L, sampler, ne, nb)
        return L

    def _light_sample(self, scene, lights, si, wo_local, alive, L, sampler, ne, nb):
        """One light sample per hit: w_e/N_e · f·|cos|·L_e/p_e where the light is visible."""
        u = np.concatenate([sampler.next_1d(alive)[None], sampler.next_2d(alive)])
        ls = lights.sample(si.p, u)
        wi_local = to_local(ls.wi, si.s, si.t, si.n)
        f, bsdf_pdf = eval_bsdfs(scene, si, wo_local, wi_local)
        w = np.where(ls.is_delta, np.float32(1), power_heuristic(ne * ls.pdf, nb * bsdf_pdf))
        contrib = f * np.abs(wi_local[2]) * ls.radiance_over_pdf * (w / ne)
        useful = np.flatnonzero(contrib.max(0) > 0)
        if useful.size == 0:
            return
        take = lambda a: np.take(a, useful, axis=1)
        origin, direction, t_max = shadow_rays(
            take(si.p), take(si.ng), take(si.p_error), take(ls.wi), ls.distance[useful],
            take(ls.point), take(ls.ng), take(ls.point_error))
        visible = useful[~scene.accel.occluded(origin, direction, t_max)]
        L[:, alive[visible]] += contrib[:, visible]

    def _bsdf_sample(self, scene, lights, si, wo, wo_local, alive, L, sampler, ne, nb):
        """One BSDF sample per hit: w_b/N_b · (f·|cos|/p_b) · L_e of what the ray finds."""
        wi, weight, pdf, is_delta = sample_bsdfs(scene, si, wo, draw_1d_2d(sampler, alive,
                                                                            alive.size),
                                                 wo_local=wo_local)
        go = np.flatnonzero(weight.max(0) > 0)
        if go.size == 0:
            return
        take = lambda a: np.take(a, go, axis=1)
        d = take(wi)
        hit = scene.accel.intersect(take(continue_rays(scene, si, wi)), d)
        if ne > 0 and not lights.empty:
            p_e = np.zeros(go.size, np.float32)
        else:
            p_e = None
        Le = np.zeros((3, go.size), np.float32)
        escaped = np.flatnonzero(~hit.valid)
        if scene.environment is not None and escaped.size:
            Le[:, escaped] = scene.environment.eval(d[:, escaped])
            if p_e is not None:
                p_e[escaped] = lights.pdf_environment(d[:, escaped])
        landed = np.flatnonzero(hit.valid)
        if scene.area_emitters and landed.size:
            hit_si = surface_interaction(scene, hit.prim[landed], hit.u[landed], hit.v[landed],
                                         hit.t[landed])
            lit, Le_lit = emitter_hits(scene, hit_si, -d[:, landed])
            Le[:, landed[lit]] = Le_lit
            if p_e is not None and lit.size:
                p_e[landed[lit]] = lights.pdf_area_hit(
                    take(si.p)[:, landed[lit]], hit_si.p[:, lit], hit_si.n[:, lit],
                    hit_si.emitter[lit], hit_si.prim[lit], emitter_points(hit_si, lit))
        if p_e is None:
            w = np.ones(go.size, np.float32)
        else:
            w = np.where(is_delta[go], np.float32(1), power_heuristic(nb * pdf[go], ne * p_e))
        L[:, alive[go]] += weight[:, go] * Le * (w / nb)

"""Chapter 9: the particle tracer (Mitsuba's `ptracer`), light tracing as the adjoint estimator.

A pixel is the measurement I_j = ∫∫ W_j(x, ω) L(x, ω) |cos θ| dA dω: the camera's importance
W_j (sensors/importance.py) against the radiance L. The path tracer expands L by the rendering
equation and samples paths from the camera. The same integral, expanded the other way, runs
over paths that start on the emitters: emission L_e, then the BSDFs in the direction light
flows, and at the end the importance. A light path is drawn from the emitters (a point and a
direction, `Emitter.sample_ray`) and continued by BSDF sampling; at each of its vertices x a
shadow ray toward the camera tests whether x is seen, and then

    β · f(x, ω_camera ← ω_light) · |cos θ_light| / |cos_g θ_light| · |cos_g θ_camera| · W

is added to the pixels around the film position x projects to (films/splatting.py): β is
the path's weight from the emitter to x, the cosines are Veach's correction for shading
normals (|cos| of the shading normal where the path tracer would have one, geometric where
the density came from). Every path is a sample of every pixel, so the film divides each
pixel's sum by the number of light paths (the engine's `render_chunk`). Emitters seen
directly are a separate connection: a point on an emitter (or a direction of the sky, from the
camera) joined to the camera (depth 0; `hide_emitters` turns it off).

Light paths carry flux, not radiance: at a refraction the BSDF sampled in the direction light
flows has no 1/η² (our BSDFs sample the radiance direction, so the weight is multiplied back by
the η² of the crossing), and the BSDF at a connection is f(ω_camera, ω_light) — viewer at the
camera side. Russian roulette uses β·η² with the path's η², as Mitsuba's ptracer does.

What it cannot do: a vertex on a delta BSDF (mirror, glass) has f = 0 toward the camera, so
surfaces seen through glass or in a mirror, and the emitters seen there, are black; a pinhole
cannot be hit. What it does well: caustics — light focused by glass onto a diffuse surface the
camera sees, which a path tracer finds only by luck (and never from a point light).
"""
from __future__ import annotations

import numpy as np

from ..accel import shadow_rays, spawn_origin
from ..emitters.base import Emitter, EmitterFlags
from ..films.splatting import Splatter
from ..frame import to_local
from ..interaction import surface_interaction
from ..samplers import draw_1d_2d
from .base import Integrator, continue_rays, depth_limit
from .dispatch import each_group, eval_bsdfs, sample_bsdfs
from .russian_roulette import russian_roulette


class _Splats:
    """The film positions and values a wavefront's connections found, gathered per call."""

    def __init__(self):
        self.path, self.fx, self.fy, self.value = [], [], [], []

    def add(self, path, fx, fy, value):
        if path.size:
            self.path.append(path)
            self.fx.append(fx)
            self.fy.append(fy)
            self.value.append(value)

    def to_pixels(self, splatter: Splatter):
        """(path (k,), pixels (k,), values (3, k)) after the pixel filter's weights."""
        if not self.path:
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((3, 0), np.float32)
        path = np.concatenate(self.path)
        value = np.concatenate(self.value, axis=1)
        which, pixels, weight = splatter.weights(np.concatenate(self.fx), np.concatenate(self.fy))
        return path[which], pixels, value[:, which] * weight


class ParticleTracer(Integrator):
    """Light tracing from the emitters, each vertex connected to the camera and splatted into
    the film: Mitsuba's `ptracer`. Surfaces, point/spot/directional lights, environments and
    the pinhole, thin-lens and orthographic cameras; no media (as Mitsuba). Surfaces seen
    through a delta BSDF are black (see the module docstring). The image of a non-box rfilter
    is our path tracer's (each pixel's filter normalised over the film), not Mitsuba's
    ptracer's, which normalises each splat over the pixels it touches.

    `samples_per_pass` only divides the work in Mitsuba; our engine cuts it into chunks
    anyway, so it is checked (the sample count must be a multiple of it) and passed on.
    """

    name = "ptracer"
    chapter = 9
    defaults = {"max_depth": -1, "rr_depth": 5, "rr": "mitsuba", "hide_emitters": False,
                "samples_per_pass": -1}
    #: the engine renders its chunks with `splat`, into films of the whole image
    splats = True

    def __init__(self, **params):
        super().__init__(**params)
        if self.max_depth < -1:
            raise ValueError(f"max_depth must be -1 (no limit) or at least 0, got {self.max_depth}")
        if self.samples_per_pass == 0 or self.samples_per_pass < -1:
            raise ValueError(f"samples_per_pass must be positive (or -1: all in one pass), got "
                             f"{self.samples_per_pass}")

    def radiance(self, scene, origins, directions, sampler):
        raise ValueError("the particle tracer 'ptracer' traces light from the emitters and "
                         "splats it into the film: it has no radiance per camera ray (it cannot "
                         "be nested in aov or moment, nor give an alpha channel)")

    def check_render(self, scene, spp: int) -> None:
        """ValueError (one line) for what it cannot render: media, emitters without ray
        sampling, a sample count Mitsuba would refuse."""
        if self.samples_per_pass > 0 and spp % self.samples_per_pass:
            raise ValueError(f"ptracer: the sample count ({spp}) must be a multiple of "
                             f"samples_per_pass ({self.samples_per_pass}), as in Mitsuba")
        if scene.media or getattr(scene.camera, "medium", None) is not None:
            raise ValueError("ptracer does not render participating media (as Mitsuba's); "
                             "use volpath")
        for e in scene.emitters:
            if type(e).sample_ray is Emitter.sample_ray:
                raise ValueError(f"ptracer cannot start light paths on a {type(e).__name__}: "
                                 "supported emitters are area, point, spot, directional, "
                                 "constant and envmap")
        if not hasattr(scene.camera, "connect"):
            raise ValueError(f"ptracer cannot connect to a {type(scene.camera).__name__}: "
                             "supported sensors are perspective, thinlens and orthographic")

    def splat(self, scene, sampler, n: int):
        """Trace the n light paths of a stream: (path (k,), pixels (k,), values (3, k)), the
        splats of every connection after the pixel filter (see `Film.add_splats`)."""
        cam = scene.camera
        splatter = Splatter(cam.full_width, cam.full_height,
                            (cam.crop_x, cam.crop_y, cam.width, cam.height),
                            getattr(cam.film, "rfilter", None))
        out = _Splats()
        max_depth = depth_limit(self.max_depth)
        lights = scene.light_sampler("uniform", "area")
        if max_depth == 0 or lights.empty:
            return out.to_pixels(splatter)
        if not self.hide_emitters:
            self._emitters_seen(scene, lights, sampler, n, out)
        self._light_paths(scene, lights, sampler, n, max_depth, out)
        return out.to_pixels(splatter)

    # --- depth 0: the emitters the camera sees -------------------------------------------
    def _emitters_seen(self, scene, lights, sampler, n, out):
        """A point on an emitter (by area), or a direction of the sky from the camera, joined
        to the camera: L_e·max(0, cos θ_e)·W over the density of the point. Delta emitters
        cannot be seen."""
        cam = scene.camera
        all_lanes = np.arange(n)
        u_light = sampler.next_1d(all_lanes)
        u_point = sampler.next_2d(all_lanes)
        u_lens = sampler.next_2d(all_lanes)
        chosen = lights.choose(u_light)
        for rays, emitter in each_group(lights.groups, chosen):
            lanes = all_lanes[rays]
            p_select = lights.select[chosen[rays]].astype(np.float32)
            if emitter.flags & EmitterFlags.DELTA:
                continue
            if emitter.flags & EmitterFlags.INFINITE:
                # a direction of the sky as NEE would draw it from the camera: L/p_ω, per sr
                ds = emitter.sample_direction(np.zeros((3, lanes.size), np.float32),
                                              u_point[:, rays])
                conn = cam.connect(ds.wi, u_lens[:, rays], infinite=True)
                value = ds.weight / p_select * conn.importance
                useful = np.flatnonzero(value.max(0) > 0)
                if useful.size:
                    d = np.take(ds.wi, useful, axis=1)
                    blocked = scene.accel.occluded(np.take(conn.target, useful, axis=1), d,
                                                   np.full(useful.size, 3.0e38, np.float32))
                    seen = useful[~blocked]
                    out.add(lanes[seen], conn.film_x[seen], conn.film_y[seen],
                            value[:, seen].astype(np.float32))
                continue
            y, n_y, ng_y, y_error, area, at = emitter.sample_position(u_point[:, rays])
            conn = cam.connect(y, u_lens[:, rays])
            to_cam = conn.to_camera
            Le = emitter.eval(-to_cam, n_y, at)    # one-sided: 0 behind the emitter
            cos_e = np.maximum((n_y * to_cam).sum(0), 0)
            value = Le * (area / p_select * cos_e * conn.importance)
            self._connect(scene, lanes, y, ng_y, y_error, conn, value, out)

    # --- depth ≥ 1: light paths ----------------------------------------------------------
    def _light_paths(self, scene, lights, sampler, n, max_depth, out):
        cam = scene.camera
        alive = np.arange(n)
        u_light = sampler.next_1d(alive)
        u_pos = sampler.next_2d(alive)
        u_dir = sampler.next_2d(alive)
        chosen = lights.choose(u_light)
        o = np.zeros((3, n), np.float32)
        d = np.zeros((3, n), np.float32)
        beta = np.zeros((3, n), np.float32)
        for rays, emitter in each_group(lights.groups, chosen):
            ray = emitter.sample_ray(u_pos[:, rays], u_dir[:, rays])
            # BEGIN EXERCISE ch09.particle-tracer
            # the emitted L_e·cos over the density of the start and direction, and of the choice
            beta[:, rays] = ray.weight / lights.select[chosen[rays]].astype(np.float32)
            # END EXERCISE
            o[:, rays] = spawn_origin(ray.origin, ray.ng, ray.direction, ray.error)
            d[:, rays] = ray.direction
        eta_squared = np.ones(n, np.float32)
        depth = 1
        keep = np.flatnonzero(beta.max(0) > 0)
        alive, o, d, beta, eta_squared = (np.take(a, keep, axis=-1) for a in
                                          (alive, o, d, beta, eta_squared))
        while alive.size and depth < max_depth:
            hit = scene.accel.intersect(o, d)
            keep = np.flatnonzero(hit.valid)
            alive, d, beta, eta_squared = (np.take(a, keep, axis=-1) for a in
                                           (alive, d, beta, eta_squared))
            si = surface_interaction(scene, hit.prim[keep], hit.u[keep], hit.v[keep], hit.t[keep])
            w_light = -d                                   # toward where the light came from
            wl_local = to_local(w_light, si.s, si.t, si.n)
            cos_g_light = (si.ng * w_light).sum(0)
            # light leaking through shading normals: the two normals must agree on the side
            same_side = cos_g_light * wl_local[2] > 0
            # --- connect this vertex to the camera ---
            conn = cam.connect(si.p, sampler.next_2d(alive))
            wc_local = to_local(conn.to_camera, si.s, si.t, si.n)
            cos_g_cam = (si.ng * conn.to_camera).sum(0)
            f, _ = eval_bsdfs(scene, si, wc_local, wl_local, with_pdf=False)
            ok = same_side & (cos_g_cam * wc_local[2] > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                # BEGIN EXERCISE ch09.particle-tracer
                # f toward the camera, the shading-normal correction and the camera's importance
                shading = np.abs(wl_local[2]) * np.abs(cos_g_cam) / np.abs(cos_g_light)
                value = beta * f * np.where(ok, shading * conn.importance, 0)
                # END EXERCISE
            self._connect(scene, alive, si.p, si.ng, si.p_error, conn,
                          np.nan_to_num(value, nan=0, posinf=0), out)
            depth += 1
            if depth >= max_depth:
                break
            # --- continue the light path: sample the BSDF in the direction light flows ---
            crossing = np.ones(alive.size, np.float32)    # η² of this vertex's crossing
            wn, weight, pdf, is_delta = sample_bsdfs(scene, si, w_light,
                                                     draw_1d_2d(sampler, alive, alive.size),
                                                     wo_local=wl_local, eta_squared=crossing)
            cos_s_next = (si.n * wn).sum(0)
            cos_g_next = (si.ng * wn).sum(0)
            with np.errstate(divide="ignore", invalid="ignore"):
                correction = np.abs(wl_local[2] * cos_g_next) / np.abs(cos_s_next * cos_g_light)
            ok = same_side & (cos_g_next * cos_s_next > 0)
            # our BSDFs sample radiance's direction: light's own carries no 1/η² (× η² back)
            beta = beta * weight * np.where(ok, crossing * correction, 0)
            beta = np.nan_to_num(beta, nan=0, posinf=0).astype(np.float32)
            eta_squared = eta_squared * crossing
            survive, beta = russian_roulette(beta, depth - 1, sampler, self.rr, self.rr_depth,
                                             lanes=alive, eta_squared=eta_squared)
            keep = np.flatnonzero(survive & (beta.max(0) > 0))
            o = continue_rays(scene, si, wn)
            alive, o, d, beta, eta_squared = (np.take(a, keep, axis=-1) for a in
                                              (alive, o, wn, beta, eta_squared))

    @staticmethod
    def _connect(scene, lanes, p, ng, p_error, conn, value, out):
        """Shadow rays from the points p (3, m) to the camera; the seen ones are splatted."""
        useful = np.flatnonzero(value.max(0) > 0)
        if useful.size == 0:
            return
        take = lambda a: np.take(a, useful, axis=-1)
        zeros = np.zeros((3, useful.size), np.float32)
        origin, direction, t_max = shadow_rays(take(p), take(ng), take(p_error),
                                               take(conn.to_camera), take(conn.distance),
                                               take(conn.target), zeros, zeros)
        blocked = scene.accel.occluded(origin, direction, t_max)
        seen = useful[~blocked]
        out.add(lanes[seen], conn.film_x[seen], conn.film_y[seen],
                value[:, seen].astype(np.float32))


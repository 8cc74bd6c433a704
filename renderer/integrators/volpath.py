"""Chapter 8: the volumetric path tracer (Mitsuba's `volpath`).

The radiative transfer equation is the rendering equation with the empty space between surfaces
filled in: along a ray from x in direction ω with the next surface at distance d,

    L(x, −ω) = ∫₀ᵈ T(t) [σ_s ∫ p(ω, ω') L(x_t, ω') dω'] dt + T(d) L_surface(x_d, −ω),

T(t) = exp(−∫₀ᵗ σ_t) the transmittance. One sample of it picks a free-flight distance t (the
medium's `sample_distance`): a collision before the surface is a scattering vertex, where the
phase function plays the BSDF's part (NEE toward a light, then a new direction from the phase
function); otherwise the path reaches the surface and continues as in the surface path tracer.

Media are attached to shapes (`interior`, `exterior`); a ray crossing a shape that bounds a medium
enters the exterior medium when it leaves through the front face and the interior one otherwise.
Boundaries with a `null` BSDF are not path vertices: the ray goes on unchanged, the depth, the MIS
state and the NEE are untouched, and shadow rays pass through them (multiplying the transmittance
of every medium they cross). Every real medium collision and every non-null surface counts one
vertex toward `max_depth`, as in Mitsuba. Emission found by a phase- or BSDF-sampled ray is
weighted against NEE with the power heuristic, densities per steradian.

A scene without media or null surfaces is exactly a surface scene: `volpath` then runs the surface
path tracer (`path_mis`) and none of the medium code.
"""
from __future__ import annotations

import numpy as np

from dataclasses import fields

from ..accel import barycentric_error, shadow_rays, spawn_origin
from ..frame import to_local, to_world
from ..interaction import SurfaceInteraction, surface_interaction
from ..samplers import as_stream
from ..sampling import power_heuristic
from .base import depth_limit
from .dispatch import emitter_hits, emitter_points, eval_bsdfs, hit_attributes, sample_bsdfs
from .path_nee import MISPathIntegrator
from .russian_roulette import russian_roulette

#: shadow rays stop after this many null crossings (a light behind more boundaries is not seen)
MAX_NULL_CROSSINGS = 64


def take_interaction(si: SurfaceInteraction, idx: np.ndarray) -> SurfaceInteraction:
    """The hits idx (k,) of a SurfaceInteraction (with its uv, when it carries one)."""
    m = si.prim.size

    def pick(a):
        # per-hit arrays are cut; anything else (None, shared tables) is kept as it is
        return np.take(a, idx, axis=-1) if isinstance(a, np.ndarray) and a.ndim and a.shape[-1] == m else a
    # the material groups are worked out again for the subset
    out = SurfaceInteraction(**{f.name: pick(getattr(si, f.name)) for f in fields(si)
                                if f.name != "bsdf_batches"})
    uv = getattr(si, "uv", None)
    if uv is not None:
        out.uv = np.take(uv, idx, axis=-1)
    return out


class _StepStream:
    """The sample stream as one step of the volumetric loop draws from it.

    Every step has a block of BLOCK dimensions, each with one use: the free flight (FLIGHT), the
    choice between a BSDF's null and other lobes (LOBE: 1D + 2D), the light sample (LIGHT: 1D
    + 2D), the new direction (DIRECTION: the BSDF's 1D + 2D or the phase function's 2D) and
    Russian roulette (ROULETTE). Paths in different media, at medium points and on surfaces are
    disjoint lanes, so they share the block: the dimension a number comes from says what it is
    for and does not depend on what the other paths of the wavefront did (a stateless sampler
    gives the same image for any chunking). Draws whose count is random (delta tracking and
    ratio tracking in heterogeneous media) go after the block, each after everything drawn so
    far in the step, so that no lane ever reuses a dimension.
    """

    FLIGHT, LOBE, LIGHT, DIRECTION, ROULETTE, BLOCK = 0, 1, 3, 5, 7, 8

    def __init__(self, stream):
        self.stream = stream
        self.base = stream.dimension
        self.top = self.base + self.BLOCK

    def at(self, offset: int) -> "_StepStream":
        """Draw next from the block's dimension `offset`."""
        self.stream.dimension = self.base + offset
        return self

    def variable(self) -> "_StepStream":
        """Draw next after everything drawn so far in this step (a random number of draws)."""
        self.stream.dimension = self.top
        return self

    def next_1d(self, lanes=None):
        u = self.stream.next_1d(lanes)
        self.top = max(self.top, self.stream.dimension)
        return u

    def next_2d(self, lanes=None):
        u = self.stream.next_2d(lanes)
        self.top = max(self.top, self.stream.dimension)
        return u

    def finish(self) -> None:
        """The next step starts after this one's block and its variable draws."""
        self.stream.dimension = self.top


class VolPathIntegrator(MISPathIntegrator):
    """Volumetric path tracer with NEE and MIS through media and null boundaries (Mitsuba's volpath).

    Settings as Mitsuba's: max_depth, rr_depth, hide_emitters (and our path tracer's rr and
    light_selection). In RGB, each camera path picks one colour channel uniformly for its
    free-flight distances (spectral tracking); a grey medium is unaffected by the choice.
    """

    name = "volpath"
    chapter = 8
    #: its steps set the stream's dimension (`_StepStream`): one stream per batch
    stacks_wavefronts = False
    #: spectral MIS over the colour channels' free-flight densities (volpathmis)
    spectral_mis = False

    def radiance(self, scene, origins, directions, sampler):
        features = scene.build().features
        if not (features.has_media or features.has_null_bsdf):
            # nothing but surfaces: the RTE is the rendering equation, volpath is path_mis
            return super().radiance(scene, origins, directions, sampler)
        return self.volumetric_radiance(scene, origins, directions, sampler)

    # -------------------------------------------------------------------------------------------
    def volumetric_radiance(self, scene, origins, directions, sampler):
        """The volumetric loop, (3, n) radiance estimates along camera rays (3, n).

        sampler: the sample stream of the n camera samples (or a numpy Generator). Every number
        is drawn from it for the lanes of the paths that use it (`_Paths.alive`), in a fixed
        order per step: the flight's distance (1D, 2D per tentative collision in a
        heterogeneous medium); at a medium vertex the light (1D + 2D), the phase direction
        (2D); at a surface the lobe where a BSDF has a null one (1D + 2D), the light (1D + 2D),
        the BSDF (1D + 2D); ratio tracking on shadow rays (1D per step); roulette (1D)."""
        scene.build()
        lights = scene.light_sampler(self.light_selection, self.light_sampling)
        n = origins.shape[1]
        stream = as_stream(sampler, n)
        L = np.zeros((3, n), np.float32)
        # the colour channel of each camera path's free-flight distances, drawn once
        channel = np.minimum((stream.next_1d(np.arange(n)) * 3).astype(np.int64), 2)
        state = _Paths(alive=np.arange(n), o=origins, d=directions, beta=np.ones((3, n), np.float32),
                       medium=np.full(n, scene.camera_medium, np.int32), depth=np.zeros(n, np.int64),
                       prev_p=origins.copy(), prev_pdf=np.zeros(n, np.float32),
                       prev_delta=np.ones(n, bool), eta2=np.ones(n, np.float32))
        max_depth = depth_limit(self.max_depth)
        while state.alive.size:
            step = _StepStream(stream)
            hit = scene.accel.intersect(state.o, state.d)
            t_surface = np.where(hit.valid, hit.t, np.float32(np.inf)).astype(np.float32)
            scattered, t = self._free_flight(scene, state, t_surface, channel, step)
            in_medium = np.flatnonzero(scattered)
            at_surface = np.flatnonzero(~scattered)
            parts = []
            if in_medium.size:
                parts.append(self._medium_vertices(scene, lights, state.subset(in_medium),
                                                   t[in_medium], channel, max_depth, L, step))
            if at_surface.size:
                parts.append(self._surface_events(scene, lights, state.subset(at_surface), hit,
                                                  at_surface, channel, max_depth, L, step))
            step.finish()
            state = _Paths.concatenate([p for p in parts if p is not None])
        return L

    # -------------------------------------------------------------------------------------------
    def _free_flight(self, scene, state, t_surface, channel, stream):
        """Sample a distance in each path's medium: (scattered (k,), t (k,)); β takes the weights."""
        k = state.alive.size
        scattered = np.zeros(k, bool)
        t = t_surface.copy()
        for index, medium in enumerate(scene.media):
            on = np.flatnonzero(state.medium == index)
            if on.size == 0:
                continue
            # a homogeneous flight is one draw; delta tracking draws until it stops
            stream.at(stream.FLIGHT) if medium.is_homogeneous else stream.variable()
            if self.spectral_mis and hasattr(medium, "sample_distance_mis"):
                ds = medium.sample_distance_mis(state.o[:, on], state.d[:, on], t_surface[on], stream,
                                                state.alive[on])
            else:
                ds = medium.sample_distance(state.o[:, on], state.d[:, on], t_surface[on],
                                            channel[state.alive[on]], stream, state.alive[on])
            state.beta[:, on] *= ds.weight
            scattered[on], t[on] = ds.scattered, ds.t
        return scattered, t

    def _medium_vertices(self, scene, lights, s, t, channel, max_depth, L, stream):
        """Real collisions at distance t (k,): a vertex with NEE through the phase function, then
        a new direction sampled from it. Returns the surviving paths."""
        depth = s.depth + 1
        keep = np.flatnonzero(depth < max_depth)
        s, t = s.subset(keep), t[keep]
        s.depth = depth[keep]
        if s.alive.size == 0:
            return None
        p = (s.o + s.d * t).astype(np.float32)
        wo = -s.d
        new_d = np.empty_like(s.d)
        for index in np.unique(s.medium):
            medium = scene.media[index]
            on = np.flatnonzero(s.medium == index)
            phase = medium.phase
            # --- NEE from the medium point: phase value times the attenuated light sample ---
            if medium.sample_emitters and not lights.empty:
                self._direct_light(scene, lights, p[:, on], None, s.medium[on],
                                   lambda wi, on=on: (phase.eval(wo[:, on], wi),) * 2,
                                   s.beta[:, on], s.alive[on], channel, L, stream)
            # --- a new direction from the phase function: β *= p/pdf ---
            ps = phase.sample(wo[:, on], stream.at(stream.DIRECTION).next_2d(s.alive[on]))
            s.beta[:, on] *= ps.weight
            new_d[:, on] = ps.wi
            s.prev_pdf[on] = ps.pdf
            # emission found after a vertex without NEE keeps its full weight
            s.prev_delta[on] = not medium.sample_emitters
        s.o, s.d, s.prev_p = p, new_d, p.copy()
        return self._roulette(s, stream)

    def _surface_events(self, scene, lights, s, hit, idx, channel, max_depth, L, stream):
        """Paths that reached the surface (or escaped): emission, then a null crossing or a
        surface vertex. Returns the surviving paths."""
        show = ~(self.hide_emitters & (s.depth == 0))
        # --- escaped: the environment, weighted against NEE's environment samples ---
        valid = hit.valid[idx]
        miss = np.flatnonzero(~valid & show)
        if scene.environment is not None and miss.size:
            w = self._emission_weight(s.prev_delta[miss], s.prev_pdf[miss], lights.pdf_environment(s.d[:, miss]))
            L[:, s.alive[miss]] += w * s.beta[:, miss] * scene.environment.eval(s.d[:, miss])
        on_surface = np.flatnonzero(valid)
        s, idx = s.subset(on_surface), idx[on_surface]
        if s.alive.size == 0:
            return None
        si = surface_interaction(scene, hit.prim[idx], hit.u[idx], hit.v[idx], hit.t[idx])
        wo = -s.d
        # --- L_e at the hit, weighted against NEE's density for the same point ---
        if scene.area_emitters:
            lit, Le = emitter_hits(scene, si, wo)
            lit_shown = lit[show[on_surface][lit]]
            if lit_shown.size:
                Le = Le[:, show[on_surface][lit]]
                p_light = lights.pdf_area_hit(np.take(s.prev_p, lit_shown, axis=1),
                                              np.take(si.p, lit_shown, axis=1),
                                              np.take(si.n, lit_shown, axis=1), si.emitter[lit_shown],
                                              si.prim[lit_shown], emitter_points(si, lit_shown))
                w = self._emission_weight(s.prev_delta[lit_shown], s.prev_pdf[lit_shown], p_light)
                L[:, s.alive[lit_shown]] += w * s.beta[:, lit_shown] * Le
        is_null = scene.material_pure_null[si.material]
        presampled = None
        partly_null = np.flatnonzero(scene.material_null[si.material] & ~is_null)
        if partly_null.size:
            # a BSDF with a null lobe among others (thindielectric): its sample decides whether
            # this is a crossing (the null lobe, β takes its weight) or a real vertex
            is_null, presampled = self._choose_null_lobes(scene, s, si, partly_null, is_null, stream)
        parts = []
        # --- null boundaries: cross without a vertex, into the medium on the other side ---
        crossing = np.flatnonzero(is_null)
        if crossing.size:
            c = s.subset(crossing)
            prim = si.prim[crossing]
            # BEGIN EXERCISE ch08.null-boundary
            # the ray goes on unchanged from the far side; depth and the MIS state stay as they were
            c.o = spawn_origin(si.p[:, crossing], si.ng[:, crossing], c.d, si.p_error[:, crossing])
            c.medium = scene.target_medium(prim, c.d, c.medium)
            # END EXERCISE
            parts.append(c)
        # --- real surfaces: a path vertex, as in the surface path tracer ---
        real = np.flatnonzero(~is_null)
        if real.size:
            pre = None if presampled is None else tuple(np.take(a, real, axis=-1) for a in presampled)
            v = self._surface_vertices(scene, lights, s.subset(real), take_interaction(si, real),
                                       channel, max_depth, L, stream, pre)
            if v is not None:
                parts.append(v)
        return _Paths.concatenate(parts) if parts else None

    def _choose_null_lobes(self, scene, s, si, partly_null, is_null, stream):
        """Sample the BSDFs of the hits `partly_null` (k,): where the null lobe is chosen the
        hit becomes a crossing (β *= its weight); elsewhere the sample is kept for the vertex.
        Returns (is_null (m,), the samples (wi_world, weight, pdf, is_delta) for every hit,
        meaningful at the partly-null ones)."""
        m = si.prim.size
        wi = np.zeros((3, m), np.float32)
        weight = np.zeros((3, m), np.float32)
        pdf = np.zeros(m, np.float32)
        delta = np.zeros(m, bool)
        eta2 = np.ones(m, np.float32)
        chosen_null = is_null.copy()
        wo = -s.d
        sub = take_interaction(si, partly_null)
        lanes = s.alive[partly_null]
        stream.at(stream.LOBE)
        u = np.concatenate([stream.next_1d(lanes)[None], stream.next_2d(lanes)])
        wo_local = to_local(wo[:, partly_null], sub.s, sub.t, sub.n)
        for index in np.unique(sub.material):
            on = np.flatnonzero(sub.material == index)
            smp = scene.bsdfs[index].sample(wo_local[:, on], u[1:3, on], u[0, on], hit_attributes(sub, on))
            at = partly_null[on]
            wi[:, at] = to_world(smp.wi, sub.s[:, on], sub.t[:, on], sub.n[:, on])
            weight[:, at], pdf[at], delta[at] = smp.weight, smp.pdf, smp.is_delta
            if smp.eta is not None:
                eta2[at] = np.square(smp.eta)
            # a BSDF that does not say which lobe it chose passed through where wi = −wo exactly
            chosen_null[at] = smp.is_null if smp.is_null is not None else \
                np.all(smp.wi == -wo_local[:, on], axis=0)
        crossing = partly_null[chosen_null[partly_null]]
        s.beta[:, crossing] *= weight[:, crossing]
        return chosen_null, (wi, weight, pdf, delta, eta2)

    def _surface_vertices(self, scene, lights, s, si, channel, max_depth, L, stream, presampled=None):
        depth = s.depth + 1
        keep = np.flatnonzero(depth < max_depth)
        if keep.size == 0:
            return None
        s, si = s.subset(keep), take_interaction(si, keep)
        s.depth = depth[keep]
        if presampled is not None:
            presampled = tuple(np.take(a, keep, axis=-1) for a in presampled)
        wo = -s.d
        wo_local = to_local(wo, si.s, si.t, si.n)
        if not lights.empty:
            def bsdf_term(wi):
                wi_local = to_local(wi, si.s, si.t, si.n)
                f, pdf = eval_bsdfs(scene, si, wo_local, wi_local)
                return f * np.abs(wi_local[2]), pdf
            self._direct_light(scene, lights, si.p, si, s.medium, bsdf_term, s.beta, s.alive,
                               channel, L, stream)
        stream.at(stream.DIRECTION)
        u = np.concatenate([stream.next_1d(s.alive)[None], stream.next_2d(s.alive)])
        # η² of this vertex's crossing, for the roulette on β·η² (as Mitsuba's volpath)
        eta2 = np.ones(s.alive.size, np.float32)
        wi, weight, pdf, is_delta = sample_bsdfs(scene, si, wo, u, eta_squared=eta2)
        if presampled is not None:
            # the hits whose BSDF was sampled already, to choose between its null and other lobes
            done = scene.material_null[si.material]
            for a, b in zip((wi, weight, pdf, is_delta, eta2), presampled):
                a[..., done] = b[..., done]
        s.beta = s.beta * weight
        s.eta2 = s.eta2 * eta2
        s.o = spawn_origin(si.p, si.ng, wi, si.p_error)
        s.d = wi
        s.medium = scene.target_medium(si.prim, wi, s.medium)
        s.prev_p, s.prev_pdf, s.prev_delta = si.p.copy(), pdf, is_delta
        return self._roulette(s, stream)

    def _roulette(self, s, stream):
        """Russian roulette from rr_depth on (per path: null crossings do not advance depth)."""
        late = np.flatnonzero(s.depth >= self.rr_depth)
        survive = np.ones(s.alive.size, bool)
        if late.size:
            survive[late], s.beta[:, late] = russian_roulette(s.beta[:, late], self.rr_depth,
                                                              stream.at(stream.ROULETTE),
                                                              self.rr, self.rr_depth,
                                                              lanes=s.alive[late],
                                                              eta_squared=s.eta2[late])
        return s.subset(np.flatnonzero(survive & (s.beta.max(0) > 0)))

    # -------------------------------------------------------------------------------------------
    def _direct_light(self, scene, lights, x, si, medium, scatter_term, beta, alive, channel, L, stream):
        """NEE at points x (3, m): one light sample, weighted by `scatter_term(wi)` = (f·|cos| or
        the phase value (3|1, m), the density of sampling wi the other way (m,)), by MIS and by
        the transmittance along the shadow ray through media and null boundaries.
        si: the surface interaction, or None at medium points (no offset, no normal)."""
        # the light (1D: which light and triangle), then the point on it (2D)
        stream.at(stream.LIGHT)
        ls = lights.sample(x, np.concatenate([stream.next_1d(alive)[None], stream.next_2d(alive)]))
        value, other_pdf = scatter_term(ls.wi)
        w = np.where(ls.is_delta, np.float32(1), power_heuristic(ls.pdf, other_pdf))
        contrib = beta * value * ls.radiance_over_pdf * w
        useful = np.flatnonzero(contrib.max(0) > 0)
        if useful.size == 0:
            return
        take = lambda a: np.take(a, useful, axis=1)
        wi, dist = take(ls.wi), ls.distance[useful]
        if si is None:
            # a medium point is on no surface: no offset at its end (normal and error 0)
            zero = np.zeros_like(wi)
            origin, direction, t_max = shadow_rays(take(x), zero, zero, wi, dist, take(ls.point),
                                                   take(ls.ng), take(ls.point_error))
            start = medium[useful]
        else:
            origin, direction, t_max = shadow_rays(take(si.p), take(si.ng), take(si.p_error), wi, dist,
                                                   take(ls.point), take(ls.ng), take(ls.point_error))
            # a shadow ray leaving a medium boundary starts in the medium on the side it leaves to
            start = scene.target_medium(si.prim[useful], direction, medium[useful])
        # BEGIN EXERCISE ch08.nee-medium
        # the light arrives attenuated by every medium the shadow ray crosses
        T = self.shadow_transmittance(scene, origin, direction, t_max, start, channel[alive[useful]],
                                      stream.variable(), alive[useful])
        L[:, alive[useful]] += contrib[:, useful] * T
        # END EXERCISE

    @staticmethod
    def shadow_transmittance(scene, origin, direction, t_max, medium, channel, sampler, lanes=None):
        """T (3, m) along shadow rays from origin (3, m) along direction up to t_max (m,) starting
        in `medium` (m,): 0 where a surface that is not null blocks the ray, else the product of
        the media's transmittances over the segments between null boundaries. sampler, lanes
        (m,): the stream and the camera samples of the rays, for ratio tracking."""
        m = origin.shape[1]
        T = np.ones((3, m), np.float32)
        active = np.arange(m)
        lanes = active if lanes is None else np.asarray(lanes)
        o, d, t_max, medium = origin, direction, t_max.astype(np.float32), medium.copy()
        for _ in range(MAX_NULL_CROSSINGS):
            hit = scene.accel.intersect(o, d)
            stops = hit.valid & (hit.t < t_max)
            segment = np.where(stops, hit.t, t_max)
            for index in np.unique(medium[medium >= 0]):
                on = np.flatnonzero(medium == index)
                T[:, active[on]] *= scene.media[index].transmittance(o[:, on], d[:, on], segment[on],
                                                                    channel[on], sampler,
                                                                    lanes[active[on]])
            at = np.flatnonzero(stops)
            if at.size == 0:
                return T
            prim = hit.prim[at]
            material = scene.tri_material[prim]
            null = scene.material_null[material]
            T[:, active[at[~null]]] = 0
            cross = at[null]
            if cross.size == 0:
                return T
            prim, dc, material = prim[null], d[:, cross], material[null]
            partly = np.flatnonzero(~scene.material_pure_null[material])
            if partly.size:
                # what the null lobe lets through (thindielectric: 1 − R' at this angle)
                take = lambda a: np.take(a, prim[partly], axis=1)
                wo_local = to_local(-dc[:, partly], take(scene.tri_s), take(scene.tri_t), take(scene.tri_ng))
                # a textured BSDF (a mask's opacity map) reads the crossing's uv
                at_partly = cross[partly]
                hit_si = surface_interaction(scene, hit.prim[at_partly], hit.u[at_partly],
                                             hit.v[at_partly], hit.t[at_partly]) if scene.needs_uv else None
                for index in np.unique(material[partly]):
                    on = np.flatnonzero(material[partly] == index)
                    through = getattr(scene.bsdfs[index], "null_transmission", None)
                    attributes = None if hit_si is None else hit_attributes(hit_si, on)
                    # a BSDF that cannot say what its null lobe lets through blocks the ray
                    T[:, active[at_partly[on]]] *= 0 if through is None else \
                        through(wo_local[:, on], attributes)
            # the crossing point from its barycentrics, with its error bound for the offset
            tri = lambda a: np.take(a, prim, axis=1)
            u, v = hit.u[cross], hit.v[cross]
            p = tri(scene.tri_p0) + tri(scene.tri_e1) * u + tri(scene.tri_e2) * v
            p_error = barycentric_error(tri(scene.tri_p0), tri(scene.tri_e1), tri(scene.tri_e2), u, v)
            o = spawn_origin(p, tri(scene.tri_ng), dc, p_error)
            d = dc
            t_max = np.maximum(t_max[cross] - hit.t[cross], 0)
            medium = scene.target_medium(prim, dc, medium[cross])
            active = active[cross]
            channel = channel[cross]
        T[:, active] = 0
        return T


class _Paths:
    """The state of k live paths: camera-sample index, ray, throughput β, the medium the ray is in,
    path vertices so far, the previous scattering vertex with the density of the direction
    sampled there (for MIS) and whether it was a delta event (or the camera), and the product
    η² of the relative indices of refraction crossed (for the roulette)."""

    FIELDS = ("alive", "o", "d", "beta", "medium", "depth", "prev_p", "prev_pdf", "prev_delta", "eta2")

    def __init__(self, **fields):
        for name in self.FIELDS:
            setattr(self, name, fields[name])

    def subset(self, idx: np.ndarray) -> "_Paths":
        return _Paths(**{name: np.take(getattr(self, name), idx, axis=-1) for name in self.FIELDS})

    @staticmethod
    def concatenate(parts) -> "_Paths":
        parts = [p for p in parts if p is not None]
        if not parts:
            return _Paths(alive=np.zeros(0, np.int64), o=np.zeros((3, 0), np.float32),
                          d=np.zeros((3, 0), np.float32), beta=np.zeros((3, 0), np.float32),
                          medium=np.zeros(0, np.int32), depth=np.zeros(0, np.int64),
                          prev_p=np.zeros((3, 0), np.float32), prev_pdf=np.zeros(0, np.float32),
                          prev_delta=np.zeros(0, bool), eta2=np.zeros(0, np.float32))
        if len(parts) == 1:
            return parts[0]
        return _Paths(**{name: np.concatenate([getattr(p, name) for p in parts], axis=-1)
                         for name in _Paths.FIELDS})


class VolPathMISIntegrator(VolPathIntegrator):
    """Mitsuba's `volpathmis`: volpath with spectral MIS for media whose σ_t differs per channel.

    Each free flight in a homogeneous medium picks its channel anew and divides by the mixture of
    the three channels' densities (`Homogeneous.sample_distance_mis`), so a channel with a much
    smaller or larger σ_t than the one that drew the distance no longer gets an exploding or
    vanishing weight. (Mitsuba combines the channels over the whole path; both are unbiased, and
    so they agree in expectation.) Heterogeneous media decide their collisions by the channels'
    mean σ_t, for both integrators (`Heterogeneous.sample_distance`).
    """

    name = "volpathmis"
    spectral_mis = True

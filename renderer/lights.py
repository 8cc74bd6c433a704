"""Chapter 9: sampling the lights for next-event estimation.

A light is chosen from one discrete distribution over every emitting triangle, every point or
spot light and the environment. Selection is uniform over lights (as Mitsuba does) or
proportional to their power; within an area light a triangle is chosen in proportion to its
area, then a point uniformly on it. Densities are reported per steradian as seen from the
shading point, converting from area with the Jacobian r² / |cos θ_light|.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .accel import barycentric_error
from .emitters import SpotLight
from .sampling import uniform_sphere, uniform_triangle_barycentric

SELECTION = ("uniform", "power")


@dataclass
class LightSample:
    """One light sample per shading point.

    wi: (3, m) unit direction toward the light; distance: (m,) to the sampled point (inf for the
    environment); radiance_over_pdf: (3, m) L_e toward the point divided by the solid-angle pdf
    (intensity / (r²·p_select) for point lights); pdf: (m,) per steradian (0 for delta lights,
    which MIS must not weight); is_delta: (m,). For the shadow ray: point (3, m) the sampled
    position, ng (3, m) the light's geometric normal there and point_error (3, m) the float32
    error bound of the position (all zero for point lights, exact, and for the environment).
    """

    wi: np.ndarray
    distance: np.ndarray
    radiance_over_pdf: np.ndarray
    pdf: np.ndarray
    is_delta: np.ndarray
    point: np.ndarray
    ng: np.ndarray
    point_error: np.ndarray


def _luminance(rgb):
    return float(np.dot([0.2126, 0.7152, 0.0722], rgb))


class LightSampler:
    """Chooses lights and points on them for a built scene."""

    def __init__(self, scene, selection: str = "uniform"):
        if selection not in SELECTION:
            raise ValueError(f"light selection '{selection}' is not one of {', '.join(SELECTION)}")
        self.scene = scene
        emitter_tris = np.flatnonzero(scene.tri_emitter >= 0)
        tri_emitter = scene.tri_emitter[emitter_tris]
        n_area = len(scene.area_emitters)
        self.emitter_area = np.bincount(tri_emitter, weights=scene.tri_area[emitter_tris],
                                        minlength=n_area)
        lights = [(("area", e), np.pi * self.emitter_area[e] * _luminance(em.radiance))
                  for e, em in enumerate(scene.area_emitters)]
        lights += [(("point", i), 4 * np.pi * _luminance(l.intensity)) for i, l in enumerate(scene.lights)]
        if scene.environment is not None:
            # an environment's power depends on the scene's size: take the power it delivers to
            # the scene's bounding sphere, irradiance πL over the area 4πr²
            r = 0.5 * float(np.linalg.norm(scene.bbox[1] - scene.bbox[0]))
            lights.append((("env", 0), np.pi * np.pi * r * r * 4 * _luminance(scene.environment.radiance)))
        self.n_lights = len(lights)
        if self.n_lights == 0:
            self.select = np.zeros(0)
        elif selection == "uniform":
            self.select = np.full(self.n_lights, 1.0 / self.n_lights)
        else:
            power = np.array([max(p, 0.0) for _, p in lights])
            self.select = power / power.sum() if power.sum() > 0 else np.full(self.n_lights, 1 / self.n_lights)
        kinds = [k for k, _ in lights]
        # probability of choosing each area emitter / point light / the environment
        self.p_area = np.array([self.select[j] for j, (k, _) in enumerate(kinds) if k == "area"])
        self.p_point = np.array([self.select[j] for j, (k, _) in enumerate(kinds) if k == "point"])
        self.p_env = float(self.select[-1]) if scene.environment is not None else 0.0
        # one discrete distribution: emitting triangles (∝ area within their light), then the
        # point/spot lights, then the environment
        tri_p = self.p_area[tri_emitter] * scene.tri_area[emitter_tris] / self.emitter_area[tri_emitter] \
            if n_area else np.zeros(0)
        self.entries = np.concatenate([tri_p, self.p_point, [self.p_env] if scene.environment is not None else []])
        self.emitter_tris = emitter_tris
        self.cdf = np.cumsum(self.entries)
        if self.cdf.size:
            self.cdf /= self.cdf[-1]

    @property
    def empty(self) -> bool:
        return self.n_lights == 0

    # ------------------------------------------------------------------------------------------
    def sample(self, x: np.ndarray, u: np.ndarray) -> LightSample:
        """Sample a light for shading points x (3, m) with uniform numbers u (3, m)."""
        scene = self.scene
        m = x.shape[1]
        wi = np.zeros((3, m), np.float32)
        wi[2] = 1
        dist = np.zeros(m, np.float32)
        value = np.zeros((3, m), np.float32)
        pdf = np.zeros(m, np.float32)
        delta = np.zeros(m, bool)
        point = np.zeros((3, m), np.float32)
        point_ng = np.zeros((3, m), np.float32)
        point_error = np.zeros((3, m), np.float32)
        entry = np.minimum(np.searchsorted(self.cdf, u[0], side="right"), self.cdf.size - 1)
        n_tri = self.emitter_tris.size
        n_point = len(scene.lights)

        # --- area lights: a point uniform on the chosen triangle ---
        sel = np.flatnonzero(entry < n_tri)
        if sel.size:
            # only area lights in the scene: every sample is one, and nothing needs gathering
            every = sel.size == m
            tri = self.emitter_tris[entry] if every else self.emitter_tris[entry[sel]]
            b = uniform_triangle_barycentric(u[1:] if every else u[1:, sel])
            take = lambda a: np.take(a, tri, axis=1)
            p0 = take(scene.tri_p0)
            e1, e2 = take(scene.tri_e1), take(scene.tri_e2)
            y = p0 + e1 * b[1] + e2 * b[2]
            y_error = barycentric_error(p0, e1, e2, b[1], b[2])
            ng_y = take(scene.tri_ng)
            if scene.has_smooth:
                n_y = take(scene.tri_n0) * b[0] + take(scene.tri_n1) * b[1] + take(scene.tri_n2) * b[2]
                n_y /= np.sqrt((n_y * n_y).sum(0))
            else:
                n_y = ng_y
            to_light = y - (x if every else np.take(x, sel, axis=1))
            d2 = (to_light * to_light).sum(0)
            d = np.sqrt(d2)
            # a light point on the shading point itself (adjacent triangles far from the origin)
            # gets direction 0, hence cos θ_light = 0 and density 0: no contribution, no NaN
            w = to_light / np.maximum(d, np.float32(1e-30))
            cos_light = -(n_y * w).sum(0)
            e = scene.tri_emitter[tri]
            # area density p_select/A converted to solid angle: · r² / |cos θ_light|
            # BEGIN EXERCISE ch09.light-sampling
            pdf_area = self.p_area[e] / self.emitter_area[e]
            p = (pdf_area * d2 / np.maximum(np.abs(cos_light), 1e-12)).astype(np.float32)
            # END EXERCISE
            if len(scene.area_emitters) == 1:
                Le = scene.area_emitters[0].eval(cos_light)
            else:
                Le = np.zeros((3, sel.size), np.float32)
                for k, emitter in enumerate(scene.area_emitters):
                    on = e == k
                    if on.any():
                        Le[:, on] = emitter.eval(cos_light[on])
            radiance_over_pdf = np.where(p > 0, Le / np.maximum(p, np.float32(1e-30)), np.float32(0))
            if every:
                return LightSample(w.astype(np.float32), d.astype(np.float32),
                                   radiance_over_pdf.astype(np.float32), p, delta,
                                   y.astype(np.float32), ng_y, y_error)
            wi[:, sel], dist[sel], pdf[sel] = w, d, p
            point[:, sel], point_ng[:, sel], point_error[:, sel] = y, ng_y, y_error
            value[:, sel] = radiance_over_pdf

        # --- point and spot lights: a delta in position, weight I / (r² p_select) ---
        sel = np.flatnonzero((entry >= n_tri) & (entry < n_tri + n_point))
        for k, light in enumerate(scene.lights):
            on = sel[entry[sel] - n_tri == k]
            if on.size == 0:
                continue
            to_light = light.position[:, None] - x[:, on]
            d2 = (to_light * to_light).sum(0)
            d = np.sqrt(d2)
            w = to_light / d
            intensity = light.intensity[:, None]
            if isinstance(light, SpotLight):
                intensity = intensity * light.falloff(-w)
            wi[:, on], dist[on], delta[on] = w, d, True
            point[:, on] = light.position[:, None]
            value[:, on] = intensity / (d2 * self.p_point[k])

        # --- the environment: a direction uniform on the sphere ---
        if scene.environment is not None:
            on = np.flatnonzero(entry == self.cdf.size - 1)
            if on.size:
                w, p_dir = uniform_sphere(u[1:, on])
                p = p_dir * self.p_env
                wi[:, on], dist[on], pdf[on] = w, np.inf, p
                value[:, on] = scene.environment.eval(w) / p
        return LightSample(wi, dist, value, pdf, delta, point, point_ng, point_error)

    # ------------------------------------------------------------------------------------------
    def pdf_area_hit(self, x_prev: np.ndarray, y: np.ndarray, n_y: np.ndarray,
                     emitter: np.ndarray) -> np.ndarray:
        """Solid-angle density with which `sample` would have chosen the emitter points y (3, m)
        (normals n_y, emitter ids (m,), all ≥ 0) as seen from x_prev (3, m): what MIS needs when
        a BSDF sample hits an emitter. Returns (m,) per steradian."""
        to_y = y - x_prev
        d2 = (to_y * to_y).sum(0)
        # at distance 0 (y on the previous vertex, to float precision) the density is 0
        cos_light = np.abs((n_y * to_y).sum(0)) / np.maximum(np.sqrt(d2), 1e-30)
        # area density p_select/A times the Jacobian r²/|cos θ_light|
        pdf = self.p_area[emitter] / self.emitter_area[emitter] * d2 / np.maximum(cos_light, 1e-12)
        return pdf.astype(np.float32)

    def pdf_environment(self, n: int) -> np.ndarray:
        """Solid-angle density of choosing any escaping direction by sampling the environment."""
        return np.full(n, self.p_env / (4 * np.pi), np.float32)

"""Chapter 9: choosing a light for next-event estimation.

The light sampler only *chooses*: one emitter among all of the scene's (`Scene.emitters`: area
emitters, then point and spot lights, then the environment), uniformly (as Mitsuba does) or in
proportion to power. The chosen emitter samples a direction toward itself with its own density
per steradian (`Emitter.sample_direction`, `renderer/emitters/`); the density of the whole
strategy is p_select · p_emitter.

Chapter 9's lesson is area sampling: a point uniform by area on the light, its density 1/A
converted to solid angle by r²/|cos θ_y| (`AreaEmitter.sample_direction`, the "area"
strategy). The library's default ("auto") refines it for one shape, as Mitsuba does: a sphere
is drawn by the cone of directions it subtends (density 1/(2π(1 − cos θ_max)), every direction
toward its visible side; area sampling wastes the half of its points on the far side). Every
other emitter stays by area.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..emitters.base import luminance
from .dispatch import ALL, each_group, make_groups, put_rays, take_rays

SELECTION = ("uniform", "power")
#: how a direction toward an area emitter is drawn:
#: - "auto" (the default): by the emitter's shape, as Mitsuba's shapes do: a sphere (untextured)
#:   by the cone it subtends (`emitters/solid_angle.py`), every other emitter by area;
#: - "area": every emitter by area (`AreaEmitter.sample_direction`: chapter 9's lesson);
#: - "solid_angle": every emitter by the solid angle it subtends where that is accurate (a
#:   rectangle by its spherical rectangle near it, a sphere by its cone, a mesh a triangle by
#:   area and then its spherical triangle; `emitters/solid_angle.py`).
STRATEGIES = ("auto", "area", "solid_angle")
#: up to this many lights chosen uniformly, u₀·n in float32 is within one bin of the bin u₀
#: falls in (its rounding error is far below one bin), so one comparison with each of the
#: guessed bin's edges finds it
GUESSED = 1 << 16
#: a choice in proportion to power starts from a guide table of G cells (G a power of two, at
#: most this many) and steps up through the bin edges of its cell: at most GUIDE_STEPS steps,
#: else the binary search
GUIDE_CELLS = 1 << 16
GUIDE_STEPS = 4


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


def guessed_bin(u0: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The bins (m,) intp, lower[i] ≤ u₀ < upper[i], of numbers u₀ (m,) in [0, 1) among n
    bins (lower, upper (n,) float64) that are each within one bin of i/n … (i + 1)/n: the
    guess ⌊u₀·n⌋, one bin up where u₀ is at or past the guessed bin's upper edge, then one
    down where it is below the lower edge."""
    n = lower.size
    chosen = (u0 * np.float32(n)).astype(np.intp)
    np.clip(chosen, 0, n - 1, out=chosen)
    chosen += np.take(upper, chosen, mode="clip") <= u0
    chosen -= u0 < np.take(lower, chosen, mode="clip")
    return chosen


def guide_table(upper: np.ndarray) -> tuple[np.ndarray, int] | None:
    """A guide table for bins with upper edges `upper` (n,) float64 (nondecreasing, the last
    +inf): (first (G,) intp, steps). first[c] is the bin of c/G, the lowest bin a number of the
    cell [c/G, (c + 1)/G) can fall in, and steps the most bin edges inside any cell. G is the
    smallest power of two ≥ 2n (at most GUIDE_CELLS) with steps ≤ GUIDE_STEPS; None if there
    is none (many lights of nearly no power packed into one cell)."""
    n = upper.size
    cells = 1 << max(1, (2 * n - 1).bit_length())
    while cells <= GUIDE_CELLS:
        # c/G is exact in float64; the bin of a number is the count of upper edges at or below it
        first = np.minimum(np.searchsorted(upper, np.arange(cells + 1) / cells, side="right"),
                           n - 1)
        steps = int(np.diff(first).max())
        if steps <= GUIDE_STEPS:
            return first[:-1], steps
        cells *= 2
    return None


def guided_bin(u0: np.ndarray, upper: np.ndarray, first: np.ndarray, steps: int) -> np.ndarray:
    """The bins (m,) intp, upper[i − 1] ≤ u₀ < upper[i], of numbers u₀ (m,) float32 in [0, 1)
    by a guide table (`guide_table`): the cell c = ⌊u₀·G⌋ (exact: G is a power of two) gives
    the lowest bin of its numbers, then each of `steps` steps moves up one bin where u₀ is at
    or past the bin's upper edge (the last bin's edge is +inf: no step leaves it)."""
    chosen = np.take(first, (u0 * np.float32(first.size)).astype(np.intp), mode="clip")
    for _ in range(steps):
        chosen += u0 >= np.take(upper, chosen, mode="clip")
    return chosen


def _empty_sample(m: int) -> LightSample:
    """m light samples that carry nothing (zero radiance, density 0, direction +z)."""
    wi = np.zeros((3, m), np.float32)
    wi[2] = 1
    return LightSample(wi, np.zeros(m, np.float32), np.zeros((3, m), np.float32),
                       np.zeros(m, np.float32), np.zeros(m, bool),
                       *(np.zeros((3, m), np.float32) for _ in range(3)))


class LightSampler:
    """Chooses emitters for a built scene, and asks the chosen one for a direction."""

    def __init__(self, scene, selection: str = "uniform", strategy: str = "auto"):
        if selection not in SELECTION:
            raise ValueError(f"light selection '{selection}' is not one of {', '.join(SELECTION)}")
        if strategy not in STRATEGIES:
            raise ValueError(f"light sampling '{strategy}' is not one of {', '.join(STRATEGIES)}")
        self.scene = scene
        self.strategy = strategy
        self.emitters = list(scene.emitters)
        self.n_lights = len(self.emitters)
        if self.n_lights == 0:
            self.select = np.zeros(0)
        elif selection == "uniform":
            self.select = np.full(self.n_lights, 1 / self.n_lights)
        else:
            power = np.array([luminance(e.power()) for e in self.emitters])
            self.select = power / power.sum() if power.sum() > 0 else \
                np.full(self.n_lights, 1 / self.n_lights)
        self.cdf = np.cumsum(self.select)
        if self.cdf.size:
            self.cdf /= self.cdf[-1]
        #: uniform selection of at most GUESSED lights: the choice is guessed from u·n and
        #: corrected by one step (`choose`); the bins' lower and upper edges, the last bin open
        self.uniform = selection == "uniform"
        self.guessed = self.uniform and 0 < self.n_lights <= GUESSED
        if self.n_lights:
            self._upper = np.concatenate([self.cdf[:-1], [np.inf]])
            self._lower = np.concatenate([[-np.inf], self.cdf[:-1]])
        #: any other choice (in proportion to power): its guide table, None for the search
        self.guide = None if self.guessed or not self.n_lights else guide_table(self._upper)
        n_area = len(scene.area_emitters)
        #: (E,) the area emitters drawn by solid angle (`sample_direction_solid_angle`)
        if strategy == "auto" and n_area:
            self.by_solid_angle = scene.emitter_triangles.shapes.by_cone
        else:
            self.by_solid_angle = np.full(n_area, strategy == "solid_angle")
        # emitters drawn by solid angle among others drawn by area are served apart
        mixed = self.by_solid_angle.any() and not self.by_solid_angle.all()
        self.groups = make_groups(self.emitters, np.concatenate(
            [self.by_solid_angle, np.zeros(self.n_lights - n_area, bool)]) if mixed else None)
        self.area_groups = make_groups(scene.area_emitters, self.by_solid_angle) if mixed \
            else scene.area_emitter_groups
        self.p_area = self.select[:n_area]
        self.p_env = float(self.select[-1]) if scene.environment is not None else 0.0

    def _drawn_by_solid_angle(self, emitter) -> bool:
        """Whether an emitter (one, or a gathered group of the same strategy) is drawn by solid
        angle."""
        if not hasattr(emitter, "sample_direction_solid_angle"):
            return False
        index = np.ravel(emitter.index)
        return index.size > 0 and bool(self.by_solid_angle[index[0]])

    @property
    def empty(self) -> bool:
        return self.n_lights == 0

    def choose(self, u0: np.ndarray) -> np.ndarray:
        """The emitters (m,) intp chosen by u₀ (m,) float32 in [0, 1): the bin of the CDF it
        falls in, cdf[i − 1] ≤ u₀ < cdf[i] (the last bin open above), as a binary search of
        the CDF finds it. A uniform choice guesses the bin as ⌊u₀·n⌋ and moves it by one
        where u₀ lies past the guessed bin's upper or below its lower edge: about a fifth of
        the search's cost per ray. A choice in proportion to power starts from its guide
        table's cell and steps up through the cell's few bin edges (`guided_bin`)."""
        if self.guessed:
            return guessed_bin(u0, self._lower, self._upper)
        if self.guide is not None:
            return guided_bin(u0, self._upper, *self.guide)
        return np.minimum(np.searchsorted(self.cdf, u0, side="right"), self.n_lights - 1)

    def sample(self, x: np.ndarray, u: np.ndarray, choose: bool = True) -> LightSample:
        """Sample a light for shading points x (3, m) with uniform numbers u (3, m).

        u₀ chooses the emitter; u₁, u₂ go to the emitter's own direction sampling. choose=False
        (a scene with one emitter, `BouncePlan.light_choice`) skips the choice: u₀ is still
        drawn, so the numbers of every later dimension are the same.
        """
        m = x.shape[1]
        if choose or self.n_lights > 1:
            chosen = self.choose(u[0])
            batches = each_group(self.groups, chosen)
        else:
            # the one emitter serves every ray, with one selection probability for all
            chosen = None
            batches = [(ALL, self.emitters[0])]
        out = None
        for rays, emitter in batches:
            if self._drawn_by_solid_angle(emitter):
                s = emitter.sample_direction_solid_angle(take_rays(x, rays), take_rays(u[1:], rays))
            else:
                s = emitter.sample_direction(take_rays(x, rays), take_rays(u[1:], rays))
            # a uniform choice has one selection probability for every ray
            p_select = (self.select[:1] if chosen is None or self.uniform
                        else self.select[chosen[rays]]).astype(np.float32)
            # the strategy's density: choose this light, then this direction on it
            # BEGIN EXERCISE ch09.light-sampling
            p = p_select * s.pdf
            over_pdf = s.weight / p_select
            # END EXERCISE
            if rays is ALL:
                return LightSample(s.wi, s.distance, over_pdf.astype(np.float32, copy=False),
                                   p.astype(np.float32, copy=False), s.is_delta, s.point, s.ng,
                                   s.point_error)
            if out is None:
                # several groups: each fills its rays of the whole batch
                out = _empty_sample(m)
            for field, value in ((out.wi, s.wi), (out.distance, s.distance),
                                 (out.radiance_over_pdf, over_pdf), (out.pdf, p),
                                 (out.is_delta, s.is_delta), (out.point, s.point), (out.ng, s.ng),
                                 (out.point_error, s.point_error)):
                put_rays(field, rays, value)
        return _empty_sample(m) if out is None else out

    def pdf_area_hit(self, x_prev: np.ndarray, y: np.ndarray, n_y: np.ndarray,
                     emitter: np.ndarray, prim: np.ndarray | None = None,
                     at=None) -> np.ndarray:
        """Solid-angle density with which `sample` would have chosen the emitter points y (3, m)
        (normals n_y, area-emitter ids (m,), all ≥ 0) as seen from x_prev (3, m): what MIS needs
        when a BSDF sample hits an emitter. prim (m,): the triangles hit, which the solid-angle
        strategy needs (its density depends on the triangle); at: the hits' `SurfacePoints`
        (`dispatch.emitter_points`), which emitters drawing points by their texture need.
        Returns (m,) per steradian."""
        if self.strategy == "solid_angle" and prim is None:
            raise ValueError("pdf_area_hit needs the triangles hit (prim) for solid-angle sampling")
        wi = distance = None
        pdf = np.zeros(y.shape[1], np.float32)
        for rays, area in each_group(self.area_groups, emitter):
            if self._drawn_by_solid_angle(area):
                sub = (lambda a: a) if rays is ALL else (lambda a: a[..., rays])
                p = area.pdf_direction_solid_angle(sub(x_prev), sub(y), sub(n_y),
                                                   None if prim is None else sub(prim))
            else:
                if wi is None:
                    to_y = y - x_prev
                    distance = np.sqrt((to_y * to_y).sum(0))
                    # at distance 0 (y on the previous vertex, to float precision) the density is 0
                    wi = to_y / np.maximum(distance, 1e-30)
                p = area.pdf_direction(
                    wi[:, rays], distance[rays], n_y[:, rays],
                    None if at is None else (at if rays is ALL else at.take(rays)))
            p = self.p_area[emitter[rays]] * p
            if rays is ALL:
                return p.astype(np.float32)
            pdf[rays] = p
        return pdf

    def pdf_environment(self, d: np.ndarray) -> np.ndarray:
        """Solid-angle density of choosing the escaping directions d (3, m) by sampling the
        environment."""
        env = self.scene.environment
        return (self.p_env * env.pdf_direction(d)).astype(np.float32)

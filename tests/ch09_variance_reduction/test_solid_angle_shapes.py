"""Chapter 9: rectangles and spheres sampled whole by solid angle (`light_sampling = "solid_angle"`).

Checked here:
- the spherical rectangle (Ureña et al. 2013) draws points uniform in the solid angle the
  rectangle subtends: exact χ² over 8 × 8 sub-rectangles, each expected to receive the fraction
  Ω_sub/S of the samples (Ω by Van Oosterom–Strackee over two triangles, no quadrature), for a
  large near rectangle, one seen at a grazing angle, a thin one and one seen from behind; its
  S equals the two triangles' solid angles (so ∫ 1/S dω over it is 1) and the closed form of a
  square seen on its axis, and is 0 from a point in its plane;
- the whole light sampler on a rectangle and a sphere (one group of gathered emitters, so the
  kinds are told apart per ray), near and far, under "solid_angle" and under the default
  ("auto": the sphere by its cone, the rectangle by area, served as two groups): its
  directions binned on the sphere against the density MIS uses for a direction
  (`pdf_area_hit` at the first emitter the direction meets), its per-sample pdf equal to that
  density (MIS weights sum to one), the sphere's samples at the cone density
  1/(2π(1 − cos θ_max)) of the closed form (`radiometry.sphere_solid_angle`);
- the default's densities exactly: the sphere's samples at p_select/Ω_cap, the rectangle's at
  p_select·r²/(A·|cos θ_y|), `pdf_area_hit` equal to both at the recast hits; "area" draws the
  sphere by area too (the lesson's density); an occluder between the shading point and the
  sphere (a null shell hugging it) does not change the cone's samples (the shadow ray, not the
  light sample, finds it: what the volumetric loop's medium boundaries need); and in the
  volumetric loop, a sphere light inside such a shell of fog over a floor gives the same image
  average by cone and by area (two-sample test);
- degenerate shading points (in the rectangle's plane, grazing, 10⁴ away, inside and on the
  sphere, 10⁵ radii away): finite, non-negative pdfs and weights, the same density from the
  sampler and from `pdf_area_hit`;
- under a sphere light over a diffuse plane, solid-angle and area sampling agree (two-sample
  test of the image averages of independent renders) and the cone varies less (F-test).
Images against Mitsuba: tests/references/test_variance_reduction.py (Cornell box, Veach).
Family: α = 0.01, Šidák over the M tests of this file; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.emitters.spherical_rectangle import SphericalRectangles
from renderer.emitters.spherical_triangle import solid_angle
from renderer.interaction import surface_interaction
from renderer.radiometry import sphere_solid_angle
from renderer.verify import chi2_from_counts, chi2_sphere
from renderer.verify.stats import two_sample_test

from ch09_variance_reduction.test_lights import FAN_HEIGHT, area, fan_obj, light_scene
from ch09_variance_reduction.test_nee import replicate, variance_ratio_test
from scenes_for_tests import diffuse, facing, rgb, sensor

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.light-sampling")]

ALPHA = 0.01
RECTANGLES = {
    # corner, edge x, edge y (perpendicular), seen from the origin
    "large and near": ([-0.8, -0.6, 0.5], [1.6, 0.0, 0.3], [0.0, 1.4, 0.0]),
    "grazing": ([0.5, -1.0, 0.1], [2.5, 0.0, 0.0], [0.0, 2.0, 0.0]),
    "thin": ([0.3, -0.9, 0.8], [0.05, 0.0, 0.0], [0.0, 1.8, 0.0]),
    "seen from behind": ([-0.3, -0.4, -0.6], [0.9, 0.0, 0.0], [0.0, 0.6, 0.5]),
}
BALL = ([0.3, 0.9, 0.1], 0.35)
POINTS = {"near": (0.2, -0.1, 0.3), "far": (-2.5, 0.4, -1.5)}
# (the pdf comparisons are exact, not statistical: they do not count)
# χ² per rectangle, χ² per point and strategy, degenerate cases, the two-sample test and the
# F-test, the volumetric two-sample test
STRATEGIES = ("solid_angle", "auto")
M = len(RECTANGLES) + len(STRATEGIES) * len(POINTS) + 1 + 1 + 1 + 1
PARTS = 8


def _corners(case):
    c, ex, ey = (np.asarray(v, np.float64).reshape(3, 1) for v in RECTANGLES[case])
    return c, ex, ey


def _rect_solid_angle(o, c, ex, ey):
    return (solid_angle(o, c, c + ex, c + ex + ey) + solid_angle(o, c, c + ex + ey, c + ey))[0]


@pytest.mark.parametrize("case", RECTANGLES)
def test_spherical_rectangle_points_are_uniform_in_solid_angle(case):
    c, ex, ey = _corners(case)
    n = 200_000
    o = np.zeros((3, 1))
    q = SphericalRectangles(np.zeros((3, n)), *(np.repeat(v, n, axis=1) for v in (c, ex, ey)))
    S = _rect_solid_angle(o, c, ex, ey)
    # the density 1/S integrates to one over the rectangle's solid angle
    np.testing.assert_allclose(q.solid_angle, S, rtol=1e-9)
    y = q.sample(np.random.default_rng([31, len(case)]).random((2, n)))
    # the point's coordinates along the two edges, in [0, 1] on the rectangle, 0 off its plane
    s = ((y - c) * ex).sum(0) / (ex * ex).sum()
    t = ((y - c) * ey).sum(0) / (ey * ey).sum()
    off = np.abs(((y - c) * np.cross(ex, ey, axis=0)).sum(0))
    assert off.max() < 1e-9 and (s >= -1e-12).all() and (s <= 1 + 1e-12).all() \
        and (t >= -1e-12).all() and (t <= 1 + 1e-12).all(), "a point is off the rectangle"
    cell = np.minimum((s * PARTS).astype(int), PARTS - 1) * PARTS + np.minimum((t * PARTS).astype(int), PARTS - 1)
    observed = np.bincount(cell, minlength=PARTS * PARTS)
    expected = np.array([_rect_solid_angle(o, c + ex * (i / PARTS) + ey * (j / PARTS), ex / PARTS, ey / PARTS)
                         for i in range(PARTS) for j in range(PARTS)]) / S * n
    assert expected.sum() == pytest.approx(n, rel=1e-9)
    r = chi2_from_counts(observed, expected, alpha=ALPHA, m=M)
    print(f"{case}: S = {S:.4g} sr, {r.message}")
    assert r.passed, f"{case}: {r.message}"


def test_spherical_rectangle_solid_angle_closed_forms():
    a, d = 0.5, 0.3
    q = SphericalRectangles(np.zeros((3, 1)), np.array([[-a], [-a], [d]]), np.array([[2 * a], [0], [0]]),
                            np.array([[0], [2 * a], [0]]))
    assert q.solid_angle[0] == pytest.approx(4 * np.arcsin(a * a / (a * a + d * d)), rel=1e-12)
    in_plane = SphericalRectangles(np.array([[3.0], [0.2], [0.0]]), np.array([[-a], [-a], [0.0]]),
                                   np.array([[2 * a], [0], [0]]), np.array([[0], [2 * a], [0]]))
    assert in_plane.solid_angle[0] == 0 and not in_plane.usable()[0]


def _lights():
    black = diffuse(0.0)
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, -3, 0.5], [0, 0, 0.5], [0, 0, 1], 40, 8),
        "panel": {"type": "rectangle", "to_world": facing([0.2, -0.1, 1.0], [0, 0, -1], (0.6, 0.4), up=(0, 1, 0)),
                  "bsdf": black, "emitter": {"type": "area", "radiance": rgb(3.0)}},
        "ball": {"type": "sphere", "center": BALL[0], "radius": BALL[1], "bsdf": black,
                 "emitter": {"type": "area", "radiance": rgb(5.0)}},
    }, source="<rectangle and sphere lights>")


@pytest.fixture(scope="module")
def lights():
    return _lights().build()


def _density(scene, sampler, x, w):
    """The density (k,) of the light sampler's directions w (3, k) from x (3,): `pdf_area_hit`
    where the ray meets the rectangle (the lights do not overlap as seen from the test points),
    plus p_select/Ω inside the sphere's cone (the whole cap, whether or not the direction meets
    the tessellation inside it)."""
    k = w.shape[1]
    origin = np.repeat(np.asarray(x, np.float32).reshape(3, 1), k, axis=1)
    hit = scene.accel.intersect(origin, np.ascontiguousarray(w, np.float32))
    out = np.zeros(k)
    on = np.flatnonzero(hit.valid)
    si = surface_interaction(scene, hit.prim[on], hit.u[on], hit.v[on], hit.t[on])
    panel = si.emitter == 0
    rows = on[panel]
    out[rows] = sampler.pdf_area_hit(origin[:, rows], si.p[:, panel], si.n[:, panel],
                                     si.emitter[panel], si.prim[panel])
    to_c = np.asarray(BALL[0], np.float64) - x
    d = np.linalg.norm(to_c)
    in_cap = (w.astype(np.float64) * (to_c / d)[:, None]).sum(0) >= np.sqrt(1 - (BALL[1] / d) ** 2)
    return out + np.where(in_cap, 0.5 / float(sphere_solid_angle(BALL[1], d)), 0.0)


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("where", POINTS)
def test_light_directions_follow_the_density_mis_uses(lights, where, strategy):
    sampler = lights.light_sampler("uniform", strategy)
    x = np.asarray(POINTS[where], np.float64)
    cone = 0.5 / float(sphere_solid_angle(BALL[1], np.linalg.norm(x - BALL[0])))   # p_select/Ω

    def sample(u):
        k = u.shape[1]
        ls = sampler.sample(np.repeat(x.reshape(3, 1), k, axis=1).astype(np.float32), u.astype(np.float32))
        on_ball = np.linalg.norm(ls.point.astype(np.float64) - np.reshape(BALL[0], (3, 1)), axis=0) < 0.36
        np.testing.assert_allclose(ls.pdf[on_ball], cone, rtol=2e-5)
        return ls.wi, ls.pdf

    r = chi2_sphere(sample, lambda w: _density(lights, sampler, x, w), n=200_000,
                    res=(24, 48), seed=[12, len(where), len(strategy)], u_dim=3,
                    # the cap's rim cuts the cells: 24 pieces per axis keep the expected counts
                    # of its cells accurate (at 8 the far cap's χ² was 45 against 27 converged)
                    quad=(24, 3), alpha=ALPHA, m=M)
    print(f"{strategy}, {where}: cap 1/Ω = {2 * cone:.4g}, {r.message}")
    assert r.passed, f"{where}: {r.message}"


def _on_ball(ls):
    return np.linalg.norm(ls.point.astype(np.float64) - np.reshape(BALL[0], (3, 1)), axis=0) < 0.36


def _area_density(ls, x, area):
    """p_select · r²/(A·|cos θ_y|) of light samples ls from x (3,) on a light of area A whose
    normal is −z (the panel)."""
    to_y = ls.point.astype(np.float64) - np.reshape(x, (3, 1))
    d2 = (to_y * to_y).sum(0)
    return 0.5 * d2 / (area * np.abs(to_y[2]) / np.sqrt(d2))


def test_by_default_the_sphere_is_drawn_by_its_cone_and_the_rectangle_by_area(lights):
    """Exact densities (no statistics): under "auto" the sphere's samples have p_select/Ω_cap
    and the rectangle's the area density; `pdf_area_hit` at the recast hits equals them; under
    "area" the sphere's samples have the area density too (chapter 9's lesson)."""
    x = np.asarray(POINTS["near"], np.float64)
    k = 20_000
    xs = np.repeat(x.reshape(3, 1), k, axis=1).astype(np.float32)
    u = np.random.default_rng(16).random((3, k)).astype(np.float32)
    cone = 0.5 / float(sphere_solid_angle(BALL[1], np.linalg.norm(x - BALL[0])))
    auto = lights.light_sampler("uniform", "auto")
    ls = auto.sample(xs, u)
    ball = _on_ball(ls)
    assert 0.3 < ball.mean() < 0.7
    np.testing.assert_allclose(ls.pdf[ball], cone, rtol=2e-5)
    np.testing.assert_allclose(ls.pdf[~ball], _area_density(ls, x, float(lights.emitter_triangles.area[0]))[~ball], rtol=1e-4)
    _recast_matches(lights, auto, xs, ls, "auto")
    by_area = lights.light_sampler("uniform", "area").sample(xs, u)
    ball = _on_ball(by_area)
    to_y = by_area.point.astype(np.float64)[:, ball] - x[:, None]
    normal = by_area.point.astype(np.float64)[:, ball] - np.reshape(BALL[0], (3, 1))
    d2 = (to_y * to_y).sum(0)
    cos_y = np.abs((to_y * normal).sum(0)) / np.sqrt(d2) / np.linalg.norm(normal, axis=0)
    sphere_area = float(lights.emitter_triangles.area[1])
    np.testing.assert_allclose(by_area.pdf[ball], 0.5 * d2 / (sphere_area * cos_y), rtol=2e-3)


def test_an_occluder_does_not_change_the_cones_samples():
    """A null shell hugging the sphere light (radius 1.001 r: a medium's boundary, inside the
    stretch just before the true sphere from which the cone's direction is cast): the default's
    light samples are the same as without it (the same points, pdfs and L_e/p), every
    direction of the cone that meets the tessellation carries light, and the shadow ray is
    what meets the shell."""
    def scene(shell):
        extra = {"shell": {"type": "sphere", "center": BALL[0], "radius": 1.001 * BALL[1],
                           "bsdf": {"type": "null"}}} if shell else {}
        return renderer.load_dict({
            "type": "scene", "sensor": sensor([0, -3, 0.5], [0, 0, 0.5], [0, 0, 1], 40, 8),
            "ball": {"type": "sphere", "center": BALL[0], "radius": BALL[1], "bsdf": diffuse(0.0),
                     "emitter": {"type": "area", "radiance": rgb(5.0)}}, **extra},
            source="<sphere light in a null shell>").build()

    k = 20_000
    x = np.repeat(np.asarray(POINTS["near"], np.float32).reshape(3, 1), k, axis=1)
    u = np.random.default_rng(17).random((3, k)).astype(np.float32)
    open_, hidden = scene(False), scene(True)
    a, b = (s.light_sampler("uniform").sample(x, u) for s in (open_, hidden))
    carries = b.radiance_over_pdf[0] > 0
    assert carries.mean() > 0.99, f"only {carries.mean():.4f} of the cone's samples carry light"
    for name in ("point", "pdf", "radiance_over_pdf"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    hit = hidden.accel.intersect(x, b.wi)
    assert (hidden.tri_emitter[hit.prim] < 0).mean() > 0.99, "the shell does not enclose the sphere"


def test_degenerate_shading_points_give_finite_matching_densities(lights):
    """In the rectangle's plane, grazing it, 10⁴ away; inside the sphere, on it, 10⁵ radii away:
    every pdf and weight is finite and ≥ 0; from the two points near the rectangle the
    sampler's pdf is `pdf_area_hit`'s where the sample carries light; inside the sphere none
    of its samples carries light (it emits outward)."""
    sampler = lights.light_sampler("uniform", "solid_angle")
    points = {"rectangle plane": (3.0, 0.0, 1.0), "grazing": (3.0, -0.1, 0.999),
              "far from both": (1e4, -2e3, 5e3), "inside the sphere": (0.3, 0.9, 0.2),
              "on the sphere": (0.3, 0.9, 0.45), "far below": (0.3, 0.9, -3.5e4)}
    k = 20_000
    u = np.random.default_rng(13).random((3, k)).astype(np.float32)
    for name, p in points.items():
        x = np.repeat(np.asarray(p, np.float32).reshape(3, 1), k, axis=1)
        ls = sampler.sample(x, u)
        assert np.isfinite(ls.pdf).all() and (ls.pdf >= 0).all(), name
        assert np.isfinite(ls.radiance_over_pdf).all() and (ls.radiance_over_pdf >= 0).all(), name
        carries = ls.radiance_over_pdf[0] > 0
        # from a point on the sphere, rays toward its own nearby points meet other triangles;
        # from 10⁴ away a float32 direction toward the sampled point lands up to ~10⁻³ off it,
        # where a smooth-shaded triangle's normal (and so the density) differs: no recast there
        if name == "inside the sphere":
            # the sphere emits outward only: from inside, only the rectangle's samples carry
            on_ball = np.linalg.norm(ls.point.astype(np.float64) - np.reshape(BALL[0], (3, 1)), axis=0) < 0.36
            assert not (carries & on_ball).any()
        if name in ("rectangle plane", "grazing"):
            _recast_matches(lights, sampler, x, ls, name)


def _sphere_over_plane(res=8):
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0.0, -2.0, 1.2], [0.0, 0.0, 0.0], [0, 0, 1], 35, res, spp=16),
        "plane": {"type": "rectangle", "to_world": np.diag([10.0, 10.0, 1.0, 1.0]), "bsdf": diffuse(0.8)},
        "ball": {"type": "sphere", "center": [0.0, 0.0, 0.9], "radius": 0.6, "bsdf": diffuse(0.0),
                 "emitter": {"type": "area", "radiance": rgb(2.0)}},
    }, source="<sphere light over a plane>")


def test_cone_and_area_sampling_agree_and_the_cone_varies_less():
    """A large sphere light (radius 0.6) just above a diffuse plane, seen from a camera
    beside it: the two strategies' image averages over independent renders agree (two-sample
    test), and the cone's vary less (one-sided F-test)."""
    scene = _sphere_over_plane()
    k = 48
    by_area, t_area = replicate(scene, "path_nee", k, 4, 3100, max_depth=2, light_sampling="area",
                                threads=1)
    by_cone, t_cone = replicate(scene, "path_nee", k, 4, 3300, max_depth=2,
                                light_sampling="solid_angle", threads=1)
    same = two_sample_test(by_area[:, 0], by_cone[:, 0], ALPHA, M)
    ratio, p, passed = variance_ratio_test(by_area[:, 0], by_cone[:, 0], ALPHA, M)
    print(f"sphere light: {same.message}; Var[area]/Var[cone] = {ratio:.3g} (F-test p = {p:.3g}); "
          f"time area {t_area:.2f} s, cone {t_cone:.2f} s")
    assert same.passed, same.message
    assert passed, f"the cone is not less noisy: ratio {ratio:.3g}, p = {p:.3g}"


def _recast_matches(scene, sampler, x, ls, name):
    """Where a sample carries light and the ray toward it meets its point first, the sample's
    pdf equals `pdf_area_hit` there (MIS weights of the two strategies sum to one)."""
    carries = ls.radiance_over_pdf[0] > 0
    hit = scene.accel.intersect(x[:, carries], ls.wi[:, carries])
    si = surface_interaction(scene, hit.prim, hit.u, hit.v, hit.t)
    back = np.linalg.norm(si.p - ls.point[:, carries], axis=0) <= 1e-5
    seen = hit.valid & (si.emitter >= 0) & back
    assert seen.mean() > 0.2, name
    mis = sampler.pdf_area_hit(x[:, carries][:, seen], ls.point[:, carries][:, seen],
                               si.n[:, seen], si.emitter[seen], si.prim[seen])
    np.testing.assert_allclose(ls.pdf[carries][seen], mis, rtol=1e-3, err_msg=name)


def test_a_mesh_light_sample_has_the_density_of_its_hit(tmp_path):
    """A fan of six triangles (no rectangle, no sphere: a triangle by area, then its spherical
    triangle), seen from below near and far: the sample's pdf is `pdf_area_hit`'s."""
    scene = light_scene(fan=area(fan_obj(tmp_path), 3.0)).build()
    sampler = scene.light_sampler("uniform", "solid_angle")
    u = np.random.default_rng(14).random((3, 20_000)).astype(np.float32)
    for name, p in {"near": (0.1, 0.2, FAN_HEIGHT - 0.3), "far": (2.0, -1.0, FAN_HEIGHT - 40.0)}.items():
        x = np.repeat(np.asarray(p, np.float32).reshape(3, 1), u.shape[1], axis=1)
        _recast_matches(scene, sampler, x, sampler.sample(x, u), name)


def test_the_volumetric_loop_draws_a_sphere_in_fog_by_its_cone_without_bias():
    """A sphere light inside a shell of fog hugging it (a null boundary of radius 1.001 r)
    over a diffuse floor: volpath's default (the sphere by its cone, cast against the sphere's
    own triangles, so the boundary does not hide it) and area sampling give the same image
    average over independent renders (two-sample test)."""
    fog = {"type": "homogeneous", "sigma_t": 0.6, "albedo": 0.8}
    scene = renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0.0, -3.0, 2.0], [0.0, 0.0, 0.3], [0, 0, 1], 45, 8, spp=4),
        "floor": {"type": "rectangle", "to_world": np.diag([4.0, 4.0, 1.0, 1.0]), "bsdf": diffuse(0.8)},
        "shell": {"type": "sphere", "center": [0.0, 0.0, 1.0], "radius": 1.001 * 0.3,
                  "bsdf": {"type": "null"}, "interior": fog},
        "ball": {"type": "sphere", "center": [0.0, 0.0, 1.0], "radius": 0.3, "bsdf": diffuse(0.0),
                 "emitter": {"type": "area", "radiance": rgb(4.0)}},
    }, source="<sphere light in a shell of fog>")
    k = 24
    by_area, _ = replicate(scene, "volpath", k, 4, 3500, max_depth=3, light_sampling="area", threads=1)
    by_cone, _ = replicate(scene, "volpath", k, 4, 3700, max_depth=3, threads=1)
    same = two_sample_test(by_area[:, 0], by_cone[:, 0], ALPHA, M)
    print(f"sphere light in fog: {same.message}; Var[area]/Var[cone] = "
          f"{by_area[:, 0].var(ddof=1) / by_cone[:, 0].var(ddof=1):.3g}")
    assert same.passed, same.message

"""Chapter 9: area lights sampled by solid angle (`light_sampling = "solid_angle"`).

Checked here:
- the spherical-triangle sampler (Arvo 1995) draws directions uniform over the triangle's solid
  angle: χ² on the sphere against the density 1/Ω inside the triangle (0 outside), for a large
  nearby triangle, a thin sliver and one seen at a grazing angle, and Ω against the closed form
  of a square's solid angle;
- under a large light close to a diffuse plane, path_nee and path with solid-angle sampling
  agree with Lambert's polygon formula per quadrant (z-tests), and their images vary less than
  with area sampling (one-sided F-test over independent renders);
- the whole light sampler with this strategy (directions against the summed densities that MIS
  uses) in test_light_pdf_matches_sampler.py.
Family: α = 0.01, Šidák over the M tests of this file; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.emitters.spherical_triangle import sample_spherical_triangle, solid_angle
from renderer.verify import chi2_from_counts, chi2_sphere

from ch09_variance_reduction.test_nee import replicate, variance_ratio_test
from scenes_for_tests import (agree_with_closed_form, failures, plane_expected_image, quadrants,
                              square_light_over_plane, summary)

pytestmark = [pytest.mark.chapter(9), pytest.mark.item("ch09.light-sampling")]

ALPHA = 0.01
TRIANGLES = {
    "large and near": ([0.9, -0.6, 0.4], [-0.7, 0.8, 0.5], [-0.5, -0.9, 0.9]),
    "thin sliver": ([1.0, -0.8, 0.1], [1.0, 0.9, 0.02], [1.0, 0.9, 0.18]),
    "grazing": ([2.0, -1.0, 0.15], [2.0, 1.0, 0.15], [0.5, 0.0, 0.1]),
}
# χ² per triangle and on the sphere, 2 integrators × 4 quadrants against Lambert, 1 F-test
M = len(TRIANGLES) + 1 + 2 * 4 + 1


def _inside(w, tri):
    """(k,) whether the directions w (3, k) from the origin cross the triangle."""
    p0, p1, p2 = (np.asarray(p, np.float64).reshape(3, 1) for p in tri)
    e1, e2 = p1 - p0, p2 - p0
    h = np.cross(w, e2, axis=0)
    inv = 1.0 / (e1 * h).sum(0)
    u = (-p0 * h).sum(0) * inv
    q = np.cross(-p0, e1, axis=0)
    v = (w * q).sum(0) * inv
    t = (e2 * q).sum(0) * inv
    return (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)


def _barycentrics_along(w, tri):
    """Barycentrics (b1, b2) (k,) where the directions w (3, k) from the origin meet the
    triangle's plane."""
    p0, p1, p2 = (np.asarray(p, np.float64).reshape(3, 1) for p in tri)
    e1, e2 = p1 - p0, p2 - p0
    n = np.cross(e1, e2, axis=0)
    q = w * ((n * p0).sum(0) / (n * w).sum(0)) - p0
    d11, d12, d22 = (e1 * e1).sum(), (e1 * e2).sum(), (e2 * e2).sum()
    q1, q2 = (q * e1).sum(0), (q * e2).sum(0)
    det = d11 * d22 - d12 * d12
    return (d22 * q1 - d12 * q2) / det, (d11 * q2 - d12 * q1) / det


def _sub_triangles(tri, parts):
    """The parts² sub-triangles of a regular subdivision (corners (3, 1) each), in the order
    of `_sub_triangle_index`."""
    p0, p1, p2 = (np.asarray(p, np.float64).reshape(3, 1) for p in tri)
    at = lambda i, j: p0 + (i / parts) * (p1 - p0) + (j / parts) * (p2 - p0)
    subs = []
    for i in range(parts):
        for j in range(parts):
            subs.append((at(i, j), at(i + 1, j), at(i, j + 1)) if i + j < parts else None)
            subs.append((at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)) if i + j < parts - 1 else None)
    return subs


def _sub_triangle_index(b1, b2, parts):
    i = np.minimum((b1 * parts).astype(int), parts - 1)
    j = np.minimum((b2 * parts).astype(int), parts - 1)
    upper = (b1 * parts - i) + (b2 * parts - j) >= 1
    return 2 * (i * parts + j) + upper


@pytest.mark.parametrize("name", TRIANGLES)
def test_spherical_triangle_directions_are_uniform_in_solid_angle(name):
    """Exact expected counts: the triangle cut into 8² sub-triangles, each of which must receive
    the fraction Ω_sub/Ω of the samples (Ω by Van Oosterom–Strackee, no quadrature)."""
    tri, parts, n = TRIANGLES[name], 8, 200_000
    origin = np.zeros((3, 1))
    omega = float(solid_angle(origin, *(np.reshape(p, (3, 1)) for p in tri))[0])
    u = np.random.default_rng([5, len(name)]).random((2, n))
    corners = [np.repeat(np.reshape(p, (3, 1)), n, axis=1) for p in tri]
    w, om = sample_spherical_triangle(np.zeros((3, n)), *corners, u)
    np.testing.assert_allclose(om, omega, rtol=1e-9)
    assert _inside(w, tri).all(), "a direction misses the triangle"
    cell = _sub_triangle_index(*_barycentrics_along(w, tri), parts)
    observed = np.bincount(cell, minlength=2 * parts * parts)
    expected = np.array([0.0 if t is None else float(solid_angle(origin, *t)[0]) / omega * n
                         for t in _sub_triangles(tri, parts)])
    assert expected.sum() == pytest.approx(n, rel=1e-9)
    r = chi2_from_counts(observed, expected, alpha=ALPHA, m=M)
    print(f"{name}: Ω = {omega:.4g} sr, {r.message}")
    assert r.passed, f"{name}: {r.message}"


def test_directions_follow_the_density_on_the_sphere():
    """The large triangle binned on the sphere against the density 1/Ω inside it (quadrature
    of the indicator; the exact sub-triangle test above is the sharper one)."""
    tri = TRIANGLES["large and near"]
    omega = float(solid_angle(np.zeros((3, 1)), *(np.reshape(p, (3, 1)) for p in tri))[0])

    def sample(u):
        k = u.shape[1]
        corners = [np.repeat(np.reshape(p, (3, 1)), k, axis=1) for p in tri]
        w, om = sample_spherical_triangle(np.zeros((3, k)), *corners, u)
        return w.astype(np.float32), 1.0 / om

    r = chi2_sphere(sample, lambda w: np.where(_inside(w.astype(np.float64), tri), 1.0 / omega, 0.0),
                    n=200_000, res=(48, 96), quad=(6, 3), seed=[6], alpha=ALPHA, m=M)
    print(f"on the sphere: {r.message}")
    assert r.passed, r.message


def test_solid_angle_of_a_square_matches_the_closed_form():
    # a square of side 2a at distance d on the axis: Ω = 4 arcsin(a² / (a² + d²))
    a, d = 0.5, 0.3
    corners = np.array([[-a, -a, d], [a, -a, d], [a, a, d], [-a, a, d]]).T
    x = np.zeros((3, 1))
    omega = (solid_angle(x, corners[:, [0]], corners[:, [1]], corners[:, [2]])
             + solid_angle(x, corners[:, [0]], corners[:, [2]], corners[:, [3]]))[0]
    assert omega == pytest.approx(4 * np.arcsin(a * a / (a * a + d * d)), rel=1e-12)


@pytest.mark.parametrize("integrator", ["path_nee", "path"])
def test_solid_angle_sampling_matches_lambert_under_a_near_light(integrator):
    albedo, radiance = 0.8, 4.0
    scene = square_light_over_plane(albedo, radiance, res=12)
    result = renderer.render(scene, spp=64, seed=41, integrator=integrator, max_depth=2,
                             light_sampling="solid_angle")
    results = agree_with_closed_form(result, plane_expected_image(scene, albedo, radiance),
                                     quadrants(12, 12), ALPHA, M, channels=(0,))
    print(summary(results))
    assert all(r.passed for r in results), failures(results)


def test_solid_angle_sampling_is_less_noisy_than_area_sampling_under_a_near_light():
    """The light (1 × 1) hangs one unit above the plane: area sampling's r²/cos θ_light varies
    several-fold across it, solid-angle sampling's density is constant per triangle."""
    # the ratio is about 2.5 (measured): 96 renders each give the F-test its margin
    scene = square_light_over_plane(0.8, 4.0, res=8)
    k = 96
    by_area, t_area = replicate(scene, "path_nee", k, 4, 2100, max_depth=2, light_sampling="area",
                                threads=1)
    by_angle, t_angle = replicate(scene, "path_nee", k, 4, 2300, max_depth=2,
                                  light_sampling="solid_angle", threads=1)
    ratio, p, passed = variance_ratio_test(by_area[:, 0], by_angle[:, 0], ALPHA, M)
    print(f"near light: Var[area]/Var[solid angle] = {ratio:.3g} (F-test p = {p:.3g}); "
          f"time area {t_area:.2f} s, solid angle {t_angle:.2f} s")
    assert passed, f"solid-angle sampling is not less noisy: ratio {ratio:.3g}, p = {p:.3g}"


def test_an_unknown_light_sampling_is_refused():
    with pytest.raises(ValueError, match="light_sampling"):
        renderer.render(square_light_over_plane(res=4), spp=1, integrator="path",
                        light_sampling="cone")

"""Chapter 7: light from the sky, L_i for the paths that leave the scene.

A Lambertian cube (convex, flat faces) under a constant environment L_env: a ray leaving a face
toward its outer hemisphere can never hit the cube again, so after one bounce every path
escapes, and L = ρ·L_env on the cube, exactly per sample (BSDF sampling gives β = ρ). Around
the cube the camera sees L_env. Pixels the cube covers completely, or not at all, are thus
exact and checked to float32 rounding; the pixels along the silhouette mix the two values in
proportion to the covered area c (computed exactly by clipping the pixel against the cube's
projected outline), E = c·ρ·L_env + (1 − c)·L_env, and their average is z-tested with the
render's variance (α = 0.01, Šidák-corrected over the M statistical tests of this file).
`hide_emitters` removes the sky where the camera sees it directly (background 0) but not the
sky the cube reflects.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.verify import z_test_estimate

from scenes_for_tests import cube_coverage, cube_under_sky, pixel_average

pytestmark = pytest.mark.chapter(7)

ALBEDO, SKY = 0.6, 1.5
M = 2                     # the two silhouette z-tests
ALPHA = 0.01
FLOAT32 = 2.0 ** -24


@pytest.fixture(scope="module")
def cube():
    scene = cube_under_sky(ALBEDO, SKY, res=24)
    return scene, cube_coverage(scene)


@pytest.mark.item("ch07.environment")
@pytest.mark.parametrize("hide_emitters", [False, True], ids=["sky-visible", "hide-emitters"])
def test_lambertian_cube_under_a_constant_sky(cube, hide_emitters):
    scene, cover = cube
    result = renderer.render(scene, spp=64, seed=40 + hide_emitters, integrator="path_bsdf",
                             hide_emitters=hide_emitters)
    image = result.image[..., 0].astype(float)
    on_cube = ALBEDO * SKY
    background = 0.0 if hide_emitters else SKY
    inside, outside = cover == 1, cover == 0
    edge = ~inside & ~outside
    assert inside.sum() > 50 and outside.sum() > 50 and edge.sum() > 20

    err = np.abs(image[inside] - on_cube).max() / on_cube
    assert err <= 4 * FLOAT32, (
        f"on the cube: pixels {image[inside].min():.7g}–{image[inside].max():.7g} vs "
        f"ρ·L_env = {on_cube:.7g}")
    assert np.abs(image[outside] - background).max() <= 4 * FLOAT32 * SKY, (
        f"background: pixels {image[outside].min():.7g}–{image[outside].max():.7g} vs {background}")

    expected = cover * on_cube + (1 - cover) * background
    mean, var = pixel_average(result, edge)
    r = z_test_estimate((mean[0], var[0]), expected[edge].mean(), alpha=ALPHA, m=M)
    print(f"cube silhouette ({edge.sum()} pixels), hide_emitters={hide_emitters}: {r.message}")
    assert r.passed, f"silhouette pixels: {r.message}"

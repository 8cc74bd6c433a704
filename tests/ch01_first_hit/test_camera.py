"""Camera rays follow Mitsuba's `perspective` sensor (chapter 1).

Directions are compared with Mitsuba's `sensor.sample_ray` for several film sizes and every
`fov_axis`, live when Mitsuba is installed and against the committed fixture otherwise. The
comparison is deterministic geometry, so the tolerance is float32 rounding, not statistics.
`pixel_rays` (the box filter's samples) is checked apart: every sample inside its own pixel,
uniform there (a χ² test at α = 0.01).
"""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from renderer.films.box import BoxFilter
from renderer.films.hdrfilm import HDRFilm
from renderer.sensors.perspective import PerspectiveCamera, horizontal_fov
from renderer.scene.transform import look_at
from renderer.verify import chi2_from_counts

pytestmark = pytest.mark.chapter(1)

FIXTURE = Path(__file__).parents[1] / "fixtures"
import sys  # noqa: E402

sys.path.insert(0, str(FIXTURE))
from make_camera_fixture import CONFIGS, film_points, mitsuba_rays  # noqa: E402

HAVE_MITSUBA = importlib.util.find_spec("mitsuba") is not None


def _ours(config, xy):
    w, h, fov, axis, origin, target, up = config
    cam = PerspectiveCamera(look_at(origin, target, up), fov, axis, w, h, near_clip=0.01)
    return cam.generate_rays(xy)


@pytest.mark.item("ch01.camera-rays")
@pytest.mark.parametrize("i", range(len(CONFIGS)))
def test_rays_match_mitsuba(i):
    xy = film_points()
    if HAVE_MITSUBA:
        o_ref, d_ref = mitsuba_rays(CONFIGS[i], xy)
    else:
        data = np.load(FIXTURE / "camera_rays.npz")
        np.testing.assert_allclose(data["film_xy"], xy)
        o_ref, d_ref = data[f"o{i}"], data[f"d{i}"]
    o, d = _ours(CONFIGS[i], xy)
    # float32 rounding of unit vectors and of origins a few units from 0
    np.testing.assert_allclose(d, d_ref, atol=2e-6)
    np.testing.assert_allclose(o, o_ref, atol=2e-5)


@pytest.mark.item("ch01.camera-rays")
def test_fixture_matches_live_mitsuba():
    """The committed fixture is what Mitsuba computes today (skipped without Mitsuba)."""
    if not HAVE_MITSUBA:
        pytest.skip("Mitsuba 3 is not installed (pip install '.[reference]')")
    data = np.load(FIXTURE / "camera_rays.npz")
    o, d = mitsuba_rays(CONFIGS[1], data["film_xy"])
    np.testing.assert_allclose(d, data["d1"], atol=1e-7)


@pytest.mark.item("ch01.camera-rays")
def test_image_orientation():
    """Row 0 is the top and film x grows to the right: +x in camera space is *left*."""
    cam = PerspectiveCamera(look_at((0, 0, 5), (0, 0, 0), (0, 1, 0)), 40, "x", 64, 64)
    _, d = cam.generate_rays(np.array([[0.0, 1.0, 0.5], [0.0, 1.0, 0.5]]))
    right = np.cross(d[:, 2], (0, 1, 0))  # viewer's right for a camera looking along d
    assert d[1, 0] > 0 > d[1, 1], "top-left ray must point up, bottom-right down"
    assert np.dot(d[:, 0], right) < 0 < np.dot(d[:, 1], right), "film x must grow to the right"
    np.testing.assert_allclose(d[:, 2], [0, 0, -1], atol=1e-7)


@pytest.mark.item("ch01.camera-rays")
@pytest.mark.parametrize("axis", ["x", "y", "diagonal", "smaller", "larger"])
def test_fov_along_its_axis(axis):
    """The angle between opposite film edges along `fov_axis` is the stated fov."""
    w, h, fov = 120, 80, 50.0
    cam = PerspectiveCamera(np.eye(4), fov, axis, w, h)
    effective = {"smaller": "y", "larger": "x"}.get(axis, axis)
    ends = {"x": ([0, 0.5], [1, 0.5]), "y": ([0.5, 0], [0.5, 1]), "diagonal": ([0, 0], [1, 1])}
    a, b = (np.array(p, float) for p in ends[effective])
    _, d = cam.generate_rays(np.stack([a, b], 1))
    angle = math.degrees(math.acos(np.clip(np.dot(d[:, 0], d[:, 1]), -1, 1)))
    assert angle == pytest.approx(fov, abs=1e-3)
    assert horizontal_fov(fov, "x", w, h) == fov


# --------------------------------------------------------------------------------------------
# where inside its pixel a camera sample lands (`pixel_rays`, the box filter)
# --------------------------------------------------------------------------------------------

#: a film with odd, unequal sides and a camera turned off the axes, so that no symmetry hides
#: a swapped or shifted coordinate
PIXEL_FILM = (7, 5)
PIXEL_CAMERA = ((0.3, -0.4, 2.0), (0.1, 0.2, -1.0), (0.2, 1.0, 0.1))
SUBPIXEL_CELLS = 6          # the unit pixel is cut into 6 × 6 cells for the χ² test
PIXEL_ALPHA = 0.01          # one χ² test in this family


def film_position(cam, o, d):
    """Film coordinates (2, n) in [0, 1]² of rays through the pinhole: the inverse of the
    perspective projection, from the ray's direction in camera space (+x left, +y up, +z
    forward) and the horizontal field of view alone."""
    R = cam.to_world[:3, :3] / np.linalg.norm(cam.to_world[:3, :3], axis=0)
    local = R.T @ np.asarray(d, np.float64)
    x, y = local[0] / local[2], local[1] / local[2]
    return np.stack([0.5 * (1 - x / cam.tan_half_x), 0.5 * (1 - y * cam.aspect / cam.tan_half_x)])


@pytest.mark.item("ch01.camera-rays")
def test_pixel_samples_are_uniform_inside_their_own_pixel():
    """A box-filtered pixel averages the radiance over its own square of the film: the film
    position of each camera sample must lie inside the pixel `pixel_rays` says it belongs to,
    and be uniform there. Pooled over all pixels, the position inside the pixel (in pixel
    units, [0, 1)²) is χ²-tested against the uniform density; a half-pixel shift, samples at
    the pixel centre, or one random number used for both axes all fail. The rays start on the
    near-clip plane along their direction."""
    w, h = PIXEL_FILM
    # the box filter: each sample stays in its pixel (the default film's gaussian spreads them)
    cam = PerspectiveCamera(look_at(*PIXEL_CAMERA), 45.0, "x", w, h, near_clip=0.05,
                            film=HDRFilm(w, h, BoxFilter()))
    rng = np.random.default_rng(11)
    rounds = 4000                                   # 4000 samples per pixel, 140 000 in all
    pixels = np.tile(np.arange(w * h), rounds)
    got, o, d = cam.pixel_rays(rng, pixels)
    assert np.array_equal(got, pixels), "pixel_rays must return the pixels it was asked for"
    every, _, _ = cam.pixel_rays(np.random.default_rng(1))
    assert np.array_equal(every, np.arange(w * h)), "pixels=None means every pixel, in order"

    film = film_position(cam, o, d) * np.array([[w], [h]])
    col, row = pixels % w, pixels // w
    frac = film - np.stack([col, row])
    tol = 1e-4                                       # float32 rounding, in pixel units
    outside = ~np.all((frac > -tol) & (frac < 1 + tol), axis=0)
    assert not outside.any(), (
        f"{outside.sum()} of {pixels.size} samples lie outside their own pixel (e.g. pixel "
        f"({col[outside][0]}, {row[outside][0]}) at {frac[:, outside][:, 0].round(3).tolist()} "
        f"in pixel units)")
    # the origin is on the near-clip plane: o = position + d · near_clip / cos
    cos = (cam.to_world[:3, 2:3] / np.linalg.norm(cam.to_world[:3, 2]) * d).sum(0)
    np.testing.assert_allclose(o, cam.position[:, None] + d * (cam.near_clip / cos), atol=1e-5)

    k = SUBPIXEL_CELLS
    cells = np.clip((frac * k).astype(int), 0, k - 1)
    counts = np.bincount(cells[1] * k + cells[0], minlength=k * k)
    r = chi2_from_counts(counts, np.full(k * k, pixels.size / (k * k)), alpha=PIXEL_ALPHA, m=1,
                         describe=lambda i: f"sub-pixel cell (x {i % k}/{k}, y {i // k}/{k})")
    print(f"{pixels.size} camera samples in their pixels: {r.message}")
    assert r.passed, f"positions inside the pixel are not uniform: {r.message}"

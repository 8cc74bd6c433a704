"""Camera rays follow Mitsuba's `perspective` sensor (chapter 1).

Directions are compared with Mitsuba's `sensor.sample_ray` for several film sizes and every
`fov_axis`, live when Mitsuba is installed and against the committed fixture otherwise. The
comparison is deterministic geometry, so the tolerance is float32 rounding, not statistics.
"""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from renderer.sensors.perspective import PerspectiveCamera, horizontal_fov
from renderer.scene.transform import look_at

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

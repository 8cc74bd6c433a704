"""The `projector` emitter and the spot light's `texture`.

- closed form: a projector's irradiance on a plane facing it at local depth d is
  E = π·scale·T(uv)/d² (Mitsuba's normalisation), at points whose uv is computed here from the
  pinhole geometry; outside the image and behind the projector it is 0; a bright texel in the
  image's top-left corner (u, v small) lands where a perspective camera at the projector's
  place sees its top-left (local +x, +y: Mitsuba's camera convention);
- the spot's texture: its uv spans tan(cutoff) at unit distance, u along the light's local +x,
  v along +y, and multiplies I·falloff/r²;
- the projector's light paths (`sample_ray`, the particle tracer's) bring each image cell's
  flux π·scale·T·A/d² to a plane at depth d (z-tests per texel, Šidák);
- Mitsuba: both emitters' sample_direction weights at random points equal Mitsuba's (rtol 1e-5)
  for fov_axis x / y / diagonal and two cutoffs.
"""
import math

import numpy as np
import pytest

import renderer
from renderer.emitters.projector import Projector
from renderer.emitters.spot import SpotLight
from renderer.scene import transform as tf
from renderer.textures.bitmap import Bitmap
from renderer.verify import z_test_mean

from .mitsuba_kit import mitsuba_scalar

FRAME = tf.look_at([0.2, 0.3, -1.0], [0.5, 0.1, 2.0], [0, 1, 0])


def image(h=6, w=8):
    data = np.random.default_rng(0).random((h, w, 3)).astype(np.float32) * 0.5
    data[0, 0] = [4.0, 0.0, 0.0]          # the top-left texel (u, v ≈ 0)
    return data


def points_on_plane(frame, depth, tan_half_x, aspect, n=500, seed=0, margin=1.2):
    """Points on the local plane z = depth, spread over (and a little beyond) the image."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-margin, margin, n) * depth * tan_half_x
    y = rng.uniform(-margin, margin, n) * depth * tan_half_x / aspect
    local = np.stack([x, y, np.full(n, depth), np.ones(n)])
    return (np.asarray(frame) @ local)[:3], local[:3]


@pytest.mark.parametrize("fov_axis", ["x", "y"])
def test_projector_irradiance_on_a_facing_plane(fov_axis):
    data = image()
    tex = Bitmap(data=data, filter_type="nearest")
    proj = Projector(tex, scale=2.0, to_world=FRAME, fov=40.0, fov_axis=fov_axis)
    t = math.tan(math.radians(proj.fov_x) / 2)
    a = data.shape[1] / data.shape[0]
    for depth in (0.7, 2.5):
        x, local = points_on_plane(FRAME, depth, t, a)
        s = proj.sample_direction(x.astype(np.float32), np.zeros((2, x.shape[1]), np.float32))
        # the plane's normal faces the projector: n = −(local z axis) in world space
        n = -np.asarray(FRAME)[:3, 2]
        E = s.weight * (n[:, None] * s.wi).sum(0)
        u = 0.5 - 0.5 * local[0] / (local[2] * t)
        v = 0.5 - 0.5 * a * local[1] / (local[2] * t)
        inside = (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)
        T = tex.eval(np.stack([u, v]).astype(np.float32))
        expected = np.where(inside, np.pi * 2.0 * T / depth ** 2, 0.0)
        np.testing.assert_allclose(E, expected, rtol=2e-5, atol=1e-6)
        assert inside.any() and (~inside).any()
    # behind the projector: nothing
    behind, _ = points_on_plane(FRAME, -1.0, t, a)
    assert not proj.sample_direction(behind.astype(np.float32), np.zeros((2, 500), np.float32)).weight.any()


def test_projector_image_is_oriented_as_a_camera_sees_it():
    """The bright top-left texel lights the points a camera at the projector would see at its
    top-left: local x > 0 and y > 0 (Mitsuba's perspective camera: +x left, +y up)."""
    proj = Projector(Bitmap(data=image(), filter_type="nearest"), to_world=np.eye(4), fov=60.0)
    t, a = proj.tan_half_x, proj.aspect
    corner = np.array([[0.95 * t], [0.95 * t / a], [1.0]])
    other = corner * np.array([[-1.0], [-1.0], [1.0]])
    lit = proj.sample_direction(np.hstack([corner, other]).astype(np.float32), np.zeros((2, 2), np.float32))
    assert lit.weight[0, 0] > 10 * lit.weight[0, 1]
    assert lit.weight[1, 0] == 0 and lit.weight[2, 0] == 0


def test_spot_texture_spans_the_cutoff_square():
    data = image()
    data[1, 1] = [0.0, 3.0, 0.0]
    spot = SpotLight(np.eye(4), [1.0, 1.0, 1.0], cutoff_angle=30.0, beam_width=30.0,
                     texture=Bitmap(data=data, filter_type="nearest"))
    t = math.tan(math.radians(30.0))
    # directions at unit depth toward (x, y, 1): u = ½ + ½x/t, v = ½ + ½y/t
    xy = np.array([[-0.6 * t, -0.6 * t], [0.1 * t, -0.3 * t], [0.3 * t, 0.2 * t]]).T
    d = np.vstack([xy, np.ones(3)])
    d /= np.linalg.norm(d, axis=0)
    uv = spot.direction_uv(d)
    np.testing.assert_allclose(uv, 0.5 + 0.5 * xy / t, atol=1e-6)
    # x at distance 2 along d: I·T·falloff/r²; the first direction (−x, −y) reads texel
    # (row 1, column 1) near the top-left
    s = spot.sample_direction(d.astype(np.float32) * 2.0, np.zeros((2, 3), np.float32))
    T = Bitmap(data=data, filter_type="nearest").eval(uv)
    plain = SpotLight(np.eye(4), [1.0, 1.0, 1.0], cutoff_angle=30.0, beam_width=30.0)
    np.testing.assert_allclose(s.weight, T * plain.falloff(d) / 4.0, rtol=1e-5)
    np.testing.assert_array_equal(T[:, 0], [0.0, 3.0, 0.0])      # texel (1, 1)


def test_spot_texture_must_vary():
    with pytest.raises(renderer.SceneError, match="texture"):
        renderer.load_dict({"type": "scene", "sensor": {"type": "perspective"},
                            "s": {"type": "spot", "texture": {"type": "rgb", "value": [1, 1, 1]}}})


def _mitsuba_weights(mi, emitter, x):
    out = []
    for j in range(x.shape[1]):
        it = mi.Interaction3f()
        it.p = mi.Point3f(*x[:, j].astype(float))
        it.wavelengths = []
        _, value = emitter.sample_direction(it, mi.Point2f(0.5, 0.5))
        out.append(np.array(value))
    return np.array(out).T


@pytest.mark.mitsuba
def test_projector_and_textured_spot_match_mitsuba(tmp_path):
    mi = mitsuba_scalar()
    path = tmp_path / "slide.exr"
    renderer.write_exr(path, image())
    x = (np.array([0.5, 0.1, 2.0])[:, None]
         + np.random.default_rng(1).normal(0, 0.8, (3, 300))).astype(np.float32)
    zero = np.zeros((2, 300), np.float32)
    M = mi.ScalarTransform4f(np.asarray(FRAME).tolist())
    for fov_axis in ("x", "y", "diagonal"):
        ours = Projector(Bitmap(str(path)), 2.0, FRAME, 50.0, fov_axis).sample_direction(x, zero)
        theirs = mi.load_dict({"type": "projector", "irradiance": {"type": "bitmap", "filename": str(path)},
                               "scale": 2.0, "fov": 50.0, "fov_axis": fov_axis, "to_world": M})
        want = _mitsuba_weights(mi, theirs, x)
        assert (want > 0).sum() > 100
        np.testing.assert_allclose(ours.weight, want, rtol=1e-5, atol=1e-6)
    for cutoff in (20.0, 35.0):
        ours = SpotLight(FRAME, [1, 2, 3], cutoff, None, Bitmap(str(path))).sample_direction(x, zero)
        theirs = mi.load_dict({"type": "spot", "intensity": {"type": "rgb", "value": [1, 2, 3]},
                               "cutoff_angle": cutoff, "to_world": M,
                               "texture": {"type": "bitmap", "filename": str(path)}})
        want = _mitsuba_weights(mi, theirs, x)
        assert (want > 0).sum() > 100
        np.testing.assert_allclose(ours.weight, want, rtol=1e-5, atol=1e-6)


def test_projector_light_paths_carry_its_irradiance():
    """The particle tracer's rays from the projector: the flux they carry onto the plane z = d,
    binned by image cell, over the cell's area there, is the irradiance π·scale·T/d² that
    `sample_direction` gives (a bright texel drawn by the image's luminance, nearest filter)."""
    data = image()
    tex = Bitmap(data=data, filter_type="nearest")
    proj = Projector(tex, scale=2.0, to_world=FRAME, fov=40.0)
    n, depth = 400_000, 1.5
    ray = proj.sample_ray(np.zeros((2, n), np.float32), np.random.default_rng(2).random((2, n)).astype(np.float32))
    local = np.linalg.inv(np.asarray(FRAME))[:3, :3] @ ray.direction.astype(np.float64)
    hit = local[:2] / local[2] * depth
    t, a = proj.tan_half_x, proj.aspect
    h, w = data.shape[:2]
    # texel (row, col) at u = 0.5 − 0.5·x/(d·t), v = 0.5 − 0.5·a·y/(d·t)
    col = np.floor((0.5 - 0.5 * hit[0] / (depth * t)) * w).astype(int).clip(0, w - 1)
    row = np.floor((0.5 - 0.5 * a * hit[1] / (depth * t)) * h).astype(int).clip(0, h - 1)
    cell_area = (2 * t * depth / w) * (2 * t * depth / a / h)
    expected = np.pi * 2.0 * data[:, :, 0] / depth ** 2 * cell_area
    # per sample: the flux it brings to cell k (its weight if it lands there, else 0); its mean
    # is cell k's flux E_k·A_k (z-tests, α = 0.01 Šidák over the cells)
    cell = row * w + col
    failed = []
    for k in range(h * w):
        x = np.where(cell == k, ray.weight[0].astype(np.float64), 0.0)
        r = z_test_mean(x, float(expected.ravel()[k]), alpha=0.01, m=h * w)
        if not r.passed:
            failed.append(f"texel {divmod(k, w)}: {r.message}")
    assert not failed, "\n".join(failed)

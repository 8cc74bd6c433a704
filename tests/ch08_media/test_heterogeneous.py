"""Chapter 8: heterogeneous media — grid volumes, delta tracking and ratio tracking.

- `.vol` files: what `write_vol` writes, `read_vol` reads back (Mitsuba's layout, x fastest);
  broken headers are refused with the file named;
- trilinear lookup reproduces a linear ramp between the voxel centres exactly, and `nearest`
  returns the voxel values;
- ratio tracking in a constant medium with a majorant μ > σ: E[T̂] = exp(−σd) and
  E[T̂²] = exp(−d(2σ − σ²/μ)) (z-tests of both moments);
- ratio tracking through a linear ramp σ(x) = a + b·x of a grid: E[T̂] = exp(−(a + b/2)·ℓ)
  (clamping at the outer half-voxels adds and removes the same b h²/2, so the closed form holds);
- delta tracking: the probability of flying through is the transmittance (constant and ramp),
  collision weights are the albedo, and the distances of real collisions in a constant medium
  follow σ exp(−σt) (KS), whatever the majorant;
- spectral delta tracking in an RGB medium (σ_t = 0.5, 1, 2 under one majorant, each ray's
  channel uniform): per channel k, E[β·1{through}] = exp(−σ_k d) and E[β·1{collision}] =
  α (1 − exp(−σ_k d)) — only the null collisions' weights σ_n/σ_n[c] make both hold.
α = 0.01 for the file, Šidák-corrected over its M statistical tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

from renderer.media import Heterogeneous
from renderer.scene import transform as tf
from renderer.verify import sidak, z_test_mean
from renderer.volumes import ConstVolume, GridVolume, read_vol, write_vol

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
# ratio tracking: 2 moments + ramp; delta tracking: pass (constant, ramp, scaled) + KS + RGB (3
# channels × escape and collision)
M = 3 + 4 + 6
N = 100_000


#: a constvolume's unit cube stretched to [−50, 50]³, so that the test rays stay inside it
AROUND_THE_ORIGIN = np.array([[100, 0, 0, -50], [0, 100, 0, -50], [0, 0, 100, -50], [0, 0, 0, 1]],
                             np.float64)


def rays(n, origin, direction):
    o = np.tile(np.asarray(origin, np.float32)[:, None], (1, n))
    d = np.tile(np.asarray(direction, np.float32)[:, None], (1, n))
    return o, d


def test_vol_file_round_trip(tmp_path):
    grid = np.random.default_rng(0).random((3, 4, 5, 3)).astype(np.float32)
    path = tmp_path / "g.vol"
    write_vol(path, grid)
    data = path.read_bytes()
    assert data[:3] == b"VOL" and data[3] == 3
    assert np.frombuffer(data, "<i4", 5, 4).tolist() == [1, 5, 4, 3, 3]
    # value of channel c of voxel (x, y, z) at ((z·yres + y)·xres + x)·channels + c
    x, y, z, c = 4, 1, 2, 1
    assert np.frombuffer(data, "<f4", 1, 48 + 4 * (((z * 4 + y) * 5 + x) * 3 + c))[0] == grid[z, y, x, c]
    np.testing.assert_array_equal(read_vol(path), grid)
    (tmp_path / "bad.vol").write_bytes(b"VOX" + bytes(60))
    with pytest.raises(ValueError, match="bad.vol"):
        read_vol(tmp_path / "bad.vol")
    path.write_bytes(data[:100])
    with pytest.raises(ValueError, match="truncated"):
        read_vol(path)


def ramp_volume(a, b, res=8, filter_type="trilinear", to_world=None):
    """σ at voxel centre (i + ½)/res along x is a + b·(i + ½)/res, constant in y and z."""
    x = (np.arange(res) + 0.5) / res
    grid = np.broadcast_to((a + b * x)[None, None, :, None], (4, 4, res, 1)).copy()
    return GridVolume(grid, to_world=to_world, filter_type=filter_type)


def test_trilinear_is_exact_for_a_ramp_and_nearest_picks_voxels():
    vol = ramp_volume(0.5, 2.0)
    x = np.linspace(0.5 / 8, 1 - 0.5 / 8, 50)
    p = np.stack([x, np.full_like(x, 0.3), np.full_like(x, 0.7)])
    np.testing.assert_allclose(vol.eval(p)[0], 0.5 + 2.0 * x, rtol=1e-5)
    near = ramp_volume(0.5, 2.0, filter_type="nearest")
    np.testing.assert_allclose(near.eval(np.array([[0.3], [0.5], [0.5]]))[0], 0.5 + 2.0 * 2.5 / 8, rtol=1e-6)
    # clamp: beyond the outermost centres the edge value
    np.testing.assert_allclose(vol.eval(np.array([[0.01], [0.5], [0.5]]))[0], 0.5 + 2.0 * 0.5 / 8, rtol=1e-6)


def constant_medium(sigma, albedo, majorant):
    m = Heterogeneous(ConstVolume(sigma, AROUND_THE_ORIGIN), ConstVolume(albedo))
    m.majorant = np.float32(majorant)         # pad with null collisions up to μ
    return m


@pytest.mark.item("ch08.transmittance")
@pytest.mark.item("ch08.ratio-tracking")
def test_ratio_tracking_moments_in_a_constant_medium():
    sigma, mu, d = 1.0, 2.5, 1.2
    m = constant_medium(sigma, 0.5, mu)
    o, dirs = rays(N, [0, 0, 0], [0, 0, 1])
    T = m.transmittance(o, dirs, np.full(N, d, np.float32), sampler=np.random.default_rng(1))[0].astype(float)
    r1 = z_test_mean(T, np.exp(-sigma * d), alpha=ALPHA, m=M)
    r2 = z_test_mean(T * T, np.exp(-d * (2 * sigma - sigma ** 2 / mu)), alpha=ALPHA, m=M)
    print(f"ratio tracking E[T]: {r1.message}; E[T²]: {r2.message}")
    assert r1.passed, f"E[T] vs exp(−σd): {r1.message}"
    assert r2.passed, f"E[T²] vs exp(−d(2σ − σ²/μ)): {r2.message}"


@pytest.mark.item("ch08.transmittance")
@pytest.mark.item("ch08.ratio-tracking")
def test_ratio_tracking_through_a_ramp():
    a, b, scale = 0.4, 1.6, 1.5
    length = 2.0
    # the unit cube stretched to length 2 along x and moved to start at x = −1
    vol = ramp_volume(a, b, to_world=tf.translate([-1, -0.5, -0.5]) @ tf.scale([length, 1, 1]))
    m = Heterogeneous(vol, ConstVolume(0.8), scale=scale)
    o, dirs = rays(N, [-3, 0, 0], [1, 0, 0])
    T = m.transmittance(o, dirs, np.full(N, 10, np.float32), sampler=np.random.default_rng(2))[0].astype(float)
    expected = np.exp(-scale * (a + b / 2) * length)
    r = z_test_mean(T, expected, alpha=ALPHA, m=M)
    print(f"ratio tracking through a ramp: {r.message}")
    assert r.passed, f"ratio tracking through a ramp vs exp(−∫σ) = {expected:.5f}: {r.message}"


@pytest.mark.item("ch08.free-flight")
@pytest.mark.item("ch08.delta-tracking")
def test_delta_tracking_in_a_constant_medium():
    sigma, albedo, mu, d = 1.3, 0.6, 3.0, 1.0
    m = constant_medium(sigma, albedo, mu)
    o, dirs = rays(N, [0, 0, 0], [0, 0, 1])
    s = m.sample_distance(o, dirs, np.full(N, d, np.float32), np.zeros(N, np.int64), np.random.default_rng(3))
    r = z_test_mean((~s.scattered).astype(float), np.exp(-sigma * d), alpha=ALPHA, m=M)
    print(f"delta tracking, constant: {r.message}")
    assert r.passed, f"P(flying through) vs exp(−σd): {r.message}"
    np.testing.assert_allclose(s.weight[:, s.scattered], albedo, rtol=1e-5)
    np.testing.assert_allclose(s.weight[:, ~s.scattered], 1, rtol=1e-5)
    # real collisions are distributed as σ exp(−σt) conditioned on t < d
    t = s.t[s.scattered].astype(float)
    cdf = lambda x: (1 - np.exp(-sigma * x)) / (1 - np.exp(-sigma * d))
    p = sps.kstest(t, cdf).pvalue
    print(f"delta tracking KS p = {p:.3g}")
    assert p >= sidak(ALPHA, M), f"KS of the delta-tracking collision distances: p = {p:.3g}"


@pytest.mark.item("ch08.delta-tracking")
def test_delta_tracking_with_a_scale_above_one_uses_the_scaled_majorant():
    """σ_t = scale·value with scale 2.5: the medium's own majorant must bound the scaled σ_t
    (a majorant below it makes every tentative collision real: too few flights get through)."""
    value, scale, d = 0.8, 2.5, 1.0
    m = Heterogeneous(ConstVolume(value, AROUND_THE_ORIGIN), ConstVolume(1.0), scale=scale)
    o, dirs = rays(N, [0, 0, 0], [0, 0, 1])
    s = m.sample_distance(o, dirs, np.full(N, d, np.float32), np.zeros(N, np.int64),
                          np.random.default_rng(24))
    r = z_test_mean((~s.scattered).astype(float), np.exp(-scale * value * d), alpha=ALPHA, m=M)
    print(f"delta tracking, scale {scale}: {r.message}")
    assert r.passed, f"P(flying through) vs exp(−scale·σ·d): {r.message}"


@pytest.mark.item("ch08.free-flight")
@pytest.mark.item("ch08.delta-tracking")
def test_delta_tracking_through_a_ramp():
    a, b = 0.2, 2.0
    vol = ramp_volume(a, b, to_world=tf.translate([-0.5, -0.5, -0.5]))
    m = Heterogeneous(vol, ConstVolume(1.0))
    o, dirs = rays(N, [-2, 0, 0], [1, 0, 0])
    s = m.sample_distance(o, dirs, np.full(N, 5, np.float32), np.zeros(N, np.int64), np.random.default_rng(4))
    expected = np.exp(-(a + b / 2))
    r = z_test_mean((~s.scattered).astype(float), expected, alpha=ALPHA, m=M)
    print(f"delta tracking through a ramp: {r.message}")
    assert r.passed, f"P(flying through the ramp) vs exp(−∫σ) = {expected:.5f}: {r.message}"
    inside = s.t[s.scattered]
    assert inside.min() >= 1.5 - 1e-5 and inside.max() <= 2.5 + 1e-5, "collisions outside the grid's box"


@pytest.mark.item("ch08.delta-tracking")
def test_spectral_delta_tracking_is_unbiased_per_channel():
    sigma, albedo, mu, d = np.array([0.5, 1.0, 2.0]), 0.7, 2.5, 1.0
    m = Heterogeneous(ConstVolume(sigma.tolist(), AROUND_THE_ORIGIN), ConstVolume(albedo))
    m.majorant = np.float32(mu)
    o, dirs = rays(N, [0, 0, 0], [0, 0, 1])
    channel = np.random.default_rng(5).integers(0, 3, N)
    s = m.sample_distance(o, dirs, np.full(N, d, np.float32), channel, np.random.default_rng(6))
    for k in range(3):
        T = np.exp(-sigma[k] * d)
        through = z_test_mean(np.where(s.scattered, 0, s.weight[k]).astype(float), T, alpha=ALPHA, m=M)
        collided = z_test_mean(np.where(s.scattered, s.weight[k], 0).astype(float), albedo * (1 - T),
                               alpha=ALPHA, m=M)
        print(f"spectral delta tracking, channel {k}: through {through.message}; collision {collided.message}")
        assert through.passed, f"channel {k}, E[β 1{{through}}] vs exp(−σd): {through.message}"
        assert collided.passed, f"channel {k}, E[β 1{{collision}}] vs α(1 − exp(−σd)): {collided.message}"


@pytest.mark.parametrize("mode", ["clamp", "repeat", "mirror"])
def test_wrap_modes_beyond_the_outer_voxel_centres(mode):
    """Between the outer voxel centre and the box's face a trilinear lookup needs a neighbour
    outside the grid: clamp takes the edge voxel, mirror the edge voxel too (index −1 reflects
    to 0), repeat the voxel on the opposite side. At x = 0.01 on an 8-voxel ramp the
    continuous index is −0.42: weight 0.42 on voxel −1 and 0.58 on voxel 0 (the same values
    Mitsuba's gridvolume returns for these modes, measured)."""
    vol = ramp_volume(0.5, 2.0)
    vol = GridVolume(vol._flat.reshape(4, 4, 8, 1), wrap_mode=mode)
    first, last = 0.5 + 2.0 * 0.5 / 8, 0.5 + 2.0 * 7.5 / 8
    neighbour = last if mode == "repeat" else first
    got = vol.eval(np.array([[0.01], [0.5], [0.5]]))[0, 0]
    np.testing.assert_allclose(got, 0.42 * neighbour + 0.58 * first, rtol=1e-5)
    # inside the outer centres every mode is the same trilinear ramp
    np.testing.assert_allclose(vol.eval(np.array([[0.5], [0.5], [0.5]]))[0, 0], 0.5 + 2.0 * 0.5, rtol=1e-5)

"""Chapter 8: the `thinlens` sensor — depth of field as an integral over the lens.

- χ² of the lens samples against the uniform density 1/(πR²) on the aperture disk (1e6 samples,
  32 × 32 cells of the square around it, 16-piece quadrature per cell for the disk's rim): a lens
  sampled on the square puts samples where the density is 0 and fails outright;
- a half-plane emitter (x > 0.05 emits L, the rest is black) seen out of focus: a film point whose
  pinhole ray meets the focus plane at f sees the emitter plane at X = f·D/F + a·(1 − D/F) from
  the lens point a, so the pixel is L times the share of the aperture disk on one side of a chord,
  (1/π)(acos τ − τ√(1 − τ²)); the edge is vertical, so every pixel column has one value,
  integrated exactly over the column's film x; a z-test per column;
- in focus (focus_distance = D) the same edge is as sharp as the pinhole's.
α = 0.01 for the file, Šidák over its M tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from scipy import integrate

from renderer.scene import transform as tf
from renderer.scene.errors import SceneError
from renderer.verify import chi2_planar, z_test_estimate

from scenes_for_tests import failures, pixel_average, rgb, summary

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
# χ² (1) + one z-test per pixel column (16) for each of the three cases
M = 1 + 3 * 16
RADIUS = 0.25
L = 2.0
D = 4.0          # distance of the emitter plane
EDGE = 0.05      # the emitter covers x > EDGE: the edge falls inside a pixel column


def scene_with_lens(focus, radius=RADIUS, fov=20.0, edge=EDGE, res=16, spp=256):
    return renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "thinlens", "fov": float(fov), "aperture_radius": float(radius),
                   "focus_distance": float(focus),
                   "to_world": tf.look_at([0, 0, 0], [0, 0, -1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": res, "height": res, "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "integrator": {"type": "path", "max_depth": 1},
        # the half plane x > 0 of the plane z = −D, facing the camera
        "edge": {"type": "rectangle", "to_world": tf.translate([25.0 + edge, 0, -D]) @ tf.scale([25.0, 25.0, 1.0]),
                 "bsdf": {"type": "diffuse", "reflectance": rgb(0.0)},
                 "emitter": {"type": "area", "radiance": rgb(L)}}})


def disk_share_beyond(t):
    """The share of the unit disk's area with x > t."""
    t = np.clip(t, -1, 1)
    return (np.arccos(t) - t * np.sqrt(1 - t * t)) / np.pi


def column_values(scene, focus, radius=RADIUS, edge=EDGE):
    """The expected value (W,) of each pixel column: the emitter's edge is vertical and the
    emitter plane is perpendicular to the view axis, so a pixel's value depends only on its film
    x. The pinhole ray through film x (sx in [0, 1], left to right = world +x) meets the focus
    plane at f = (2 sx − 1)·tan(fov/2)·F; integrate L·P(lit | sx) over each column exactly."""
    cam = scene.camera
    tan_half = np.tan(np.radians(cam.fov_x) / 2)
    k = 1 - D / focus

    def lit(sx):
        f = (2 * sx - 1) * tan_half * focus
        if k == 0:
            return float(f * D / focus > edge)
        # lit where a_x·k > EDGE − f·D/F, a_x the lens point's x (the marginal of a uniform disk)
        t = (edge - f * D / focus) / (k * radius)
        return float(disk_share_beyond(t)) if k > 0 else float(1 - disk_share_beyond(t))

    edges = np.linspace(0, 1, cam.width + 1)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        # the step (in focus) or the ends of the blur inside this column are break points
        f_edge = 0.5 * (1 + edge / (D * tan_half))
        points = [x for x in (f_edge,) if lo < x < hi]
        value, _ = integrate.quad(lit, lo, hi, points=points or None, limit=200, epsabs=1e-10)
        out.append(L * value / (hi - lo))
    return np.array(out)


@pytest.mark.item("ch08.thin-lens")
def test_lens_samples_are_uniform_on_the_aperture():
    cam = scene_with_lens(2.0).camera
    inside = lambda p: (p[0] ** 2 + p[1] ** 2 <= RADIUS ** 2) / (np.pi * RADIUS ** 2)
    r = chi2_planar(lambda u: cam.lens_points(u), inside, domain=((-RADIUS, RADIUS), (-RADIUS, RADIUS)),
                    n=1_000_000, res=(32, 32), seed=41, alpha=ALPHA, m=M, quad=(16, 2))
    print(f"lens χ²: {r.message}")
    assert r.passed, r.message


#: (focus distance, aperture radius, fov, edge): out of focus; in focus; in focus with the edge
#: on a column boundary 20° off the axis, where focusing on a sphere of radius F instead of the
#: plane would blur light into the dark column
CASES = [(2.0, RADIUS, 20.0, EDGE), (D, RADIUS, 20.0, EDGE),
         (D, 0.5, 60.0, (2 * 13 / 16 - 1) * np.tan(np.radians(30)) * D)]


@pytest.mark.item("ch08.thin-lens")
@pytest.mark.parametrize("focus, radius, fov, edge", CASES)
def test_half_plane_edge_through_the_lens(focus, radius, fov, edge):
    scene = scene_with_lens(focus, radius, fov, edge)
    result = renderer.render(scene, seed=42)
    expected = column_values(scene, focus, radius, edge)
    tests = []
    for col, value in enumerate(expected):
        mask = np.zeros((scene.camera.height, scene.camera.width), bool)
        mask[:, col] = True
        mean, var = pixel_average(result, mask)
        if var[0] == 0:
            # every sample of the column saw the same thing: then it must be all or nothing
            assert value in (0.0, L) and abs(mean[0] - value) < 1e-6, (col, mean[0], value)
            continue
        tests.append(z_test_estimate((mean[0], var[0]), value, alpha=ALPHA, m=M))
    assert not failures(tests), f"focus at {focus}:\n{failures(tests)}"
    print(f"thin lens, focus {focus}, fov {fov}: "
          f"{summary(tests) if tests else 'every column exactly 0 or L, as expected'}")


def test_thinlens_needs_an_aperture_radius():
    with pytest.raises(SceneError, match="aperture_radius"):
        renderer.load_dict({"type": "scene", "sensor": {
            "type": "thinlens", "film": {"type": "hdrfilm", "width": 4, "height": 4,
                                         "rfilter": {"type": "box"}}},
            "s": {"type": "rectangle"}})

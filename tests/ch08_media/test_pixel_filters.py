"""Chapter 8: the pixel integral — Mitsuba's `tent` and `gaussian` reconstruction filters.

A pixel's value is ∫ f(x − p) L(x) dx / ∫ f(x − p) dx over the film (films/separable.py); we
draw each pixel's samples from f around its centre instead of splatting. Checked here:
- χ² of the film offsets of an interior pixel against f(x)f(y)/(∫f)² (tent r = 1 and 1.5,
  gaussian σ = 0.5 and 0.3), and of a corner pixel, whose filter is cut by the film's edges;
- a vertical half-plane emitter edge seen by a pinhole camera: each pixel column is
  L·∫ f(x − p) 1{x > e} dx / ∫ f(x − p) dx (exact 1-D integrals), a z-test per column.
α = 0.01 for the file, Šidák over its M tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

import renderer
from renderer.films import GaussianFilter, TentFilter
from renderer.scene import transform as tf
from renderer.verify import chi2_planar, sidak, z_test_estimate

from scenes_for_tests import failures, pixel_average, rgb, summary

pytestmark = pytest.mark.chapter(8)

ALPHA = 0.01
FILTERS = [TentFilter(1.0), TentFilter(1.5), GaussianFilter(0.5), GaussianFilter(0.3)]
RES = 16
# χ²: 4 interior + 1 corner; edge: 16 columns for each of 2 filters
M = 5 + 2 * RES


def profile_integral(f, lo, hi):
    value, _ = integrate.quad(f.eval, max(lo, -f.radius), min(hi, f.radius), limit=200)
    return value


def offsets_sampler(f, column, row, width=RES, height=RES):
    def sample(u):
        film = f.film_positions(u, np.full(u.shape[1], column), np.full(u.shape[1], row), width, height)
        return np.stack([film[0] * width - (column + 0.5), film[1] * height - (row + 0.5)])
    return sample


@pytest.mark.parametrize("f", FILTERS, ids=repr)
def test_film_offsets_follow_the_filter(f):
    z = profile_integral(f, -np.inf, np.inf)
    pdf = lambda p: f.eval(p[0]) * f.eval(p[1]) / z ** 2
    r = chi2_planar(offsets_sampler(f, 7, 8), pdf, domain=((-f.radius, f.radius),) * 2, n=400_000,
                    res=(24, 24), seed=51, alpha=ALPHA, m=M, batch=400_000)
    print(f"{f!r} offsets χ²: {r.message}")
    assert r.passed, r.message


def test_film_offsets_at_a_corner_stay_on_the_film():
    f = GaussianFilter(0.5)
    # pixel (0, 0): offsets below −0.5 would leave the film; the density is renormalised
    z = profile_integral(f, -0.5, np.inf)
    pdf = lambda p: np.where((p[0] >= -0.5) & (p[1] >= -0.5), f.eval(p[0]) * f.eval(p[1]), 0) / z ** 2
    r = chi2_planar(offsets_sampler(f, 0, 0), pdf, domain=((-f.radius, f.radius),) * 2, n=400_000,
                    res=(24, 24), seed=52, alpha=ALPHA, m=M, batch=400_000)
    print(f"corner offsets χ²: {r.message}")
    assert r.passed, r.message


L = 2.0
D = 4.0
EDGE = 0.03


@pytest.mark.parametrize("rfilter", [{"type": "tent", "radius": 1.5}, {"type": "gaussian"}],
                         ids=["tent", "gaussian"])
def test_half_plane_edge_through_the_filter(rfilter):
    scene = renderer.load_dict({
        "type": "scene", "integrator": {"type": "path", "max_depth": 1},
        "sensor": {"type": "perspective", "fov": 20,
                   "to_world": tf.look_at([0, 0, 0], [0, 0, -1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": RES, "height": RES, "rfilter": rfilter},
                   "sampler": {"type": "independent", "sample_count": 256}},
        "edge": {"type": "rectangle", "to_world": tf.translate([25.0 + EDGE, 0, -D]) @ tf.scale([25.0, 25.0, 1.0]),
                 "bsdf": {"type": "diffuse", "reflectance": rgb(0.0)},
                 "emitter": {"type": "area", "radiance": rgb(L)}}})
    cam = scene.camera
    f = cam.film.rfilter
    tan_half = np.tan(np.radians(cam.fov_x) / 2)
    # film x (pixels) of the edge: world x = (2 sx − 1)·tan(fov/2)·D, film right = world +x
    x_edge = 0.5 * (1 + EDGE / (D * tan_half)) * RES
    result = renderer.render(scene, seed=53)
    tests = []
    for col in range(RES):
        c = col + 0.5
        lo, hi = -c, RES - c                       # the film, relative to the pixel centre
        total = profile_integral(f, lo, hi)
        lit = profile_integral(f, max(lo, x_edge - c), hi) if x_edge - c < hi else 0.0
        value = L * lit / total
        mask = np.zeros((RES, RES), bool)
        mask[:, col] = True
        mean, var = pixel_average(result, mask)
        if var[0] == 0:
            # every sample of the column saw the same thing (all dark or all lit): likely enough
            # when the lit share q is tiny (or tiny for the dark side), P = (1 − q)^n
            n = RES * 256
            q = value / L if mean[0] == 0 else 1 - value / L
            assert (1 - q) ** n >= sidak(ALPHA, M), (col, mean[0], value)
            continue
        tests.append(z_test_estimate((mean[0], var[0]), value, alpha=ALPHA, m=M))
    assert not failures(tests), failures(tests)
    print(f"edge through the {rfilter['type']} filter: {summary(tests)}")


def test_a_film_without_an_rfilter_gets_mitsubas_gaussian():
    """Mitsuba's defaults: an hdrfilm without an rfilter uses the gaussian (σ = 0.5), and a
    sensor without a film gets a 768 × 576 hdrfilm with it; both load from XML and dicts."""
    base = {"type": "scene", "s": {"type": "rectangle"}}
    no_filter = renderer.load_dict({**base, "sensor": {"type": "perspective", "film": {
        "type": "hdrfilm", "width": 32, "height": 24}}})
    no_film = renderer.load_dict({**base, "sensor": {"type": "perspective"}})
    for scene in (no_filter, no_film):
        f = scene.camera.film.rfilter
        assert isinstance(f, GaussianFilter) and f.stddev == 0.5 and f.radius == 2.0, f
    assert (no_film.camera.width, no_film.camera.height) == (768, 576)
    assert no_film.camera.film.to_mitsuba()["rfilter"] == {"type": "gaussian", "stddev": 0.5}


def test_a_film_without_an_rfilter_loads_from_xml(tmp_path):
    path = tmp_path / "default-filter.xml"
    path.write_text('<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">'
                    '<integer name="width" value="8"/><integer name="height" value="8"/></film>'
                    '</sensor><shape type="rectangle"/></scene>')
    f = renderer.load_file(path).camera.film.rfilter
    assert isinstance(f, GaussianFilter) and f.stddev == 0.5

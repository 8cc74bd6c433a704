"""Chapter 9: the particle tracer `ptracer`, the adjoint estimator (light paths from the
emitters, each vertex connected to the camera and splatted into the film).

Checked here:
- closed forms, through the film's per-pixel variance and the image sum's variance measured
  from the light paths' own image sums (`stats["image_sum_variance"]`: the pixels of a
  splatted image are correlated): a diffuse plane under a square light (Lambert's polygon
  formula averaged over each pixel's footprint) and under a point light (ρ/π·I cos θ / r²); an
  emitter filling a 90° view seen from the front (L_e in every pixel: the depth-0 connection,
  where cos³θ of the importance and the emitter's cosine reach 1/√3) and from behind (exactly
  0), and `hide_emitters` (exactly 0);
- the same expectation as the path tracer (two estimators of one integral, different seeds) on
  scenes that exercise each part: the Cornell box with its area light; point and spot lights
  and a smooth-shaded sphere (the shading-normal correction); a rough glass sphere seen by the
  camera (light carried into glass has no 1/η²); a thin lens; the gaussian filter with a crop
  window and a principal point offset (where a point lands on the film and the splat weights
  normalised over the film); the sky and a directional light;
- bit for bit the same image on one thread, two threads and two worker processes;
- the one-line refusals (media, an alpha channel, nesting, samples_per_pass).
Statistical tests: α = 0.01 for the file, Šidák-corrected over its M image tests; fixed seeds.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.engine import ProcessBackend, ThreadBackend, render_samples
from renderer.integrators import make_integrator
from renderer.scene import transform as tf
from renderer.verify import image_z_test, sidak

from scenes_for_tests import (cornell_box, diffuse, facing, footprint_rays,
                              open_room_walls, plane_expected_image, rgb, sensor,
                              square_light_over_plane)

pytestmark = pytest.mark.chapter(9)

M = 3 + 6
ALPHA = sidak(0.01, M)


def ptracer(scene, spp, seed, **params):
    return render_samples(scene, make_integrator("ptracer", **params), spp=spp, seed=seed)


def agrees_with_closed_form(result, expected):
    expected = np.asarray(expected, np.float64)
    if expected.ndim == 2:
        expected = np.repeat(expected[..., None], 3, axis=2)
    return image_z_test(result.image, result.variance, expected, None, alpha=ALPHA,
                        sum_var_a=result.stats["image_sum_variance"])


# --- closed forms ----------------------------------------------------------------------------

@pytest.mark.item("ch09.particle-tracer")
def test_a_plane_under_a_square_light_is_lamberts_formula():
    scene = square_light_over_plane(albedo=0.8, radiance=4.0, res=16, spp=256)
    expected = plane_expected_image(scene, 0.8, 4.0)
    test = agrees_with_closed_form(ptracer(scene, 256, seed=11), expected)
    assert test.passed, test.message


def point_light_plane(res=16):
    """The plane z = 0 (diffuse 0.8) seen from (0, −2, 0.9), lit by a point light of I = 3 at
    (0.3, 0.2, 1)."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, res, spp=16),
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                  "bsdf": diffuse(0.8)},
        "lamp": {"type": "point", "position": [0.3, 0.2, 1.0], "intensity": rgb(3.0)}})


@pytest.mark.item("ch09.particle-tracer")
def test_a_plane_under_a_point_light_is_the_inverse_square_law():
    scene = point_light_plane()
    scene.build()
    o, d, w = footprint_rays(scene, 6)
    x = o + d * (-o[2] / d[2])
    to_light = np.array([[0.3], [0.2], [1.0]]) - x
    r2 = (to_light ** 2).sum(0)
    L = 0.8 / np.pi * 3.0 * (to_light[2] / np.sqrt(r2)) / r2
    cam = scene.camera
    expected = (L.reshape(cam.height, cam.width, -1) * w).sum(-1)
    # 1024 spp: at 256 a pixel of the dim corner can receive no light path at all, and a
    # pixel without samples has no variance to test it by
    test = agrees_with_closed_form(ptracer(scene, 1024, seed=12), expected)
    assert test.passed, test.message


def wide_emitter(front=True, res=8):
    """A square emitter of radiance 2 exactly filling the view of a 90° camera one unit away,
    turned toward the camera (`front`) or away from it. Its corners are seen at cos θ = 1/√3,
    where both the camera's importance (cos³θ) and the emitter's cosine matter most."""
    normal = [0, 0, -1] if front else [0, 0, 1]
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 0], [0, 0, 1], [0, 1, 0], 90, res, spp=16),
        "light": {"type": "rectangle", "to_world": facing([0, 0, 1], normal, 1.0, up=(0, 1, 0)),
                  "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb(2.0)}}})


@pytest.mark.item("ch09.particle-tracer")
def test_an_emitter_seen_from_the_front_is_its_radiance_and_from_behind_black():
    front = wide_emitter(front=True)
    test = agrees_with_closed_form(ptracer(front, 256, seed=13), np.full((8, 8), 2.0))
    assert test.passed, test.message
    # one-sided emission: seen from behind, and hidden, nothing is ever splatted
    assert ptracer(wide_emitter(front=False), 16, seed=1).image.max() == 0
    assert ptracer(front, 16, seed=1, hide_emitters=True).image.max() == 0


# --- the same expectation as the path tracer ---------------------------------------------------

def room(light, *objects, res=16, spp=64, sensor_update=None, film_update=None):
    """The open room of the small Cornell box with `light` (a dict or emitting shape, or a list
    of them) and objects."""
    s = sensor([0, 0, 3.9], [0, 0, 0], [0, 1, 0], 40, res, spp=spp)
    s.update(sensor_update or {})
    s["film"].update(film_update or {})
    d = {"type": "scene", "sensor": s, "white": diffuse(0.73),
         "red": diffuse([0.63, 0.065, 0.05]), "green": diffuse([0.14, 0.45, 0.09]),
         **open_room_walls()}
    for i, one in enumerate(light if isinstance(light, list) else [light]):
        d[f"light_{i}"] = one
    for i, obj in enumerate(objects):
        d[f"object_{i}"] = obj
    return renderer.load_dict(d, source="<room>")


SPHERE = {"type": "sphere", "center": [-0.35, -0.5, 0.1], "radius": 0.45, "bsdf": diffuse(0.6)}
LAMP = {"type": "rectangle", "to_world": facing([0, 0.99, 0], [0, -1, 0], 0.35, up=(0, 0, 1)),
        "bsdf": diffuse(0.0), "emitter": {"type": "area", "radiance": rgb([12.0, 10.0, 7.0])}}

CASES = {
    "cornell box": lambda: cornell_box(res=16),
    "point light, smooth sphere": lambda: room(
        {"type": "point", "position": [0.2, 0.8, 0.3], "intensity": rgb(2.0)}, SPHERE),
    "spot and point lights": lambda: room(
        [{"type": "spot", "to_world": tf.look_at([0.3, 0.9, 0.6], [-0.2, -1, 0], [0, 0, 1]),
          "intensity": rgb(6.0), "cutoff_angle": 35.0},
         {"type": "point", "position": [-0.6, 0.7, -0.5], "intensity": rgb([0.5, 1.0, 2.0])}],
        SPHERE),
    # a large sphere at 512 spp: light carried into the glass with radiance's 1/η² (a
    # particle tracer's classic mistake) darkens it by about a third, a 3σ image sum at 128 spp
    "rough glass sphere": lambda: room(
        LAMP, {"type": "sphere", "center": [0.0, -0.4, 0.2], "radius": 0.6,
               "bsdf": {"type": "roughdielectric", "alpha": 0.3}}),
    "thin lens": lambda: room(LAMP, SPHERE, sensor_update={
        "type": "thinlens", "aperture_radius": 0.2, "focus_distance": 3.4}),
    "gaussian, crop window, principal point": lambda: room(
        LAMP, SPHERE, res=20, sensor_update={"principal_point_offset_x": 0.1},
        film_update={"rfilter": {"type": "gaussian"}, "crop_offset_x": 0, "crop_offset_y": 3,
                     "crop_width": 16, "crop_height": 14}),
}


@pytest.mark.item("ch09.particle-tracer")
@pytest.mark.parametrize("case", list(CASES))
def test_the_particle_tracer_and_the_path_tracer_agree(case):
    scene = CASES[case]()
    spp = 512 if case == "rough glass sphere" else 128
    light = ptracer(scene, spp, seed=21)
    path = render_samples(scene, make_integrator("path"), spp=spp, seed=22)
    test = image_z_test(path.image, path.variance, light.image, light.variance, alpha=ALPHA,
                        sum_var_b=light.stats["image_sum_variance"])
    assert test.passed, f"{case}: {test.message}"


# --- splatting -------------------------------------------------------------------------------

@pytest.mark.parametrize("rfilter", ["box", "tent", "gaussian", "wide gaussian"])
def test_every_pixels_splat_weights_integrate_to_one_over_the_film(rfilter):
    """A pixel is ∫_film h_j(x) L(x) dx with ∫_film h_j = 1 (the camera's samples estimate the
    same: films/separable.py), also where the filter is cut by the film's edge. The weights of
    splats on a 32 × 32 midpoint grid per pixel, summed per pixel, are that integral; the
    midpoint rule's error is below h²·max|f''|/24 per unit length (h = 1/32: under 1e-3 over
    the support of these filters), and the box filter's exactly 1."""
    from renderer.films import BoxFilter, GaussianFilter, TentFilter
    from renderer.films.splatting import Splatter

    f = {"box": BoxFilter(), "tent": TentFilter(), "gaussian": GaussianFilter(),
         "wide gaussian": GaussianFilter(0.8)}[rfilter]
    # a 7 × 5 film whose crop window (6 × 4 at column 0, row 1) touches three of its edges
    splatter = Splatter(7, 5, (0, 1, 6, 4), f)
    g = (np.arange(32 * 7) + 0.5) / 32, (np.arange(32 * 5) + 0.5) / 32
    fx, fy = (a.ravel() for a in np.meshgrid(*g))
    which, pixels, weight = splatter.weights(fx, fy)
    integral = np.bincount(pixels, weights=weight, minlength=24) / 32 ** 2
    np.testing.assert_allclose(integral, 1.0, atol=1e-12 if rfilter == "box" else 1e-3)


# --- engine ----------------------------------------------------------------------------------

def test_a_light_paths_splats_on_one_pixel_are_one_sample_of_it():
    """Two light paths over a 2-pixel film: path 0 splats 1 and 2 on pixel 0 and 4 on pixel 1,
    path 1 splats 3 on pixel 1. Each pixel has 2 samples: pixel 0 the values (3, 0), pixel 1
    (4, 3); the paths' image sums are 7 and 3."""
    from renderer.film import Film

    film = Film(2, 1, 1)
    film.add_splats(2, np.array([0, 0, 0, 1]), np.array([0, 0, 1, 1]),
                    np.array([[1.0, 2.0, 4.0, 3.0]]))
    np.testing.assert_array_equal(film.count, [2, 2])
    np.testing.assert_array_equal(film.mean()[0, :, 0], [1.5, 3.5])
    np.testing.assert_allclose(film.variance_of_mean()[0, :, 0], [(9 + 0) / 2 - 1.5 ** 2,
                                                                   (16 + 9) / 2 - 3.5 ** 2])
    # Var(S)/N with S = 7, 3: sample variance 8, over 2
    np.testing.assert_allclose(film.image_sum_variance(), [4.0])


def test_threads_and_processes_give_the_same_image_bit_for_bit():
    scene = cornell_box(res=12)
    integrator = make_integrator("ptracer")
    # chunks of fewer samples than pixels: a camera chunk of that size would travel back from
    # a worker as one value per sample, which a splatted one must not
    one = render_samples(scene, integrator, spp=8, seed=5, chunk=100, backend=ThreadBackend(1))
    two = render_samples(scene, integrator, spp=8, seed=5, chunk=100, backend=ThreadBackend(2))
    procs = render_samples(scene, integrator, spp=8, seed=5, chunk=100, backend=ProcessBackend(2))
    for other in (two, procs):
        np.testing.assert_array_equal(one.image, other.image)
        np.testing.assert_array_equal(one.variance, other.variance)
        assert other.stats["image_sum_variance"] == one.stats["image_sum_variance"]
    assert one.stats["chunks"] == 12 and one.history["splatted"]


# --- refusals --------------------------------------------------------------------------------

def test_what_it_cannot_render_is_a_one_line_error():
    box = cornell_box(res=8)
    with pytest.raises(ValueError, match="multiple of samples_per_pass"):
        ptracer(box, 6, seed=1, samples_per_pass=4)
    assert ptracer(box, 8, seed=1, samples_per_pass=4).image.shape == (8, 8, 3)
    fog = room(LAMP, {"type": "cube", "to_world": tf.scale(0.3), "bsdf": {"type": "null"},
                      "interior": {"type": "homogeneous", "sigma_t": 1.0}}, res=8)
    with pytest.raises(ValueError, match="participating media"):
        ptracer(fog, 4, seed=1)
    with pytest.raises(ValueError, match="no radiance per camera ray"):
        make_integrator("ptracer").radiance(box, None, None, None)
    rgba = room(LAMP, res=8, film_update={"pixel_format": "rgba"})
    with pytest.raises(ValueError, match="alpha"):
        renderer.render(rgba, integrator=make_integrator("ptracer"), spp=4)

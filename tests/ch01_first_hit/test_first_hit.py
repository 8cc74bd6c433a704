"""The first hit (chapter 1): distance, normal and material of what each camera ray meets.

A camera looks straight at a large square at a known distance; the depth AOV must be
d / cos(angle to the view axis) for every pixel — a closed form, so the tolerance is float32
rounding. Pixels are box-filtered, so the comparison uses the exact sample positions.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.bsdfs import Diffuse
from renderer.sensors.perspective import PerspectiveCamera
from renderer.emitters import AreaEmitter
from renderer.integrators.aov import AOVIntegrator
from renderer.scene import Mesh, Scene

pytestmark = pytest.mark.chapter(1)

DISTANCE = 3.0


def _square(z, half, bsdf, emitter=None, facing=+1):
    v = np.array([[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]])
    f = np.array([[0, 1, 2], [0, 2, 3]]) if facing > 0 else np.array([[0, 2, 1], [0, 3, 2]])
    return Mesh("square", v, f, bsdf, emitter=emitter)


def _camera(res=24, fov=40.0):
    # at the origin looking down -z (camera +z is its view direction: a 180° turn about y)
    to_world = np.diag([-1.0, 1.0, -1.0, 1.0])
    return PerspectiveCamera(to_world, fov, "x", res, res, near_clip=1e-4)


@pytest.mark.item("ch01.first-hit")
def test_depth_normal_albedo_of_a_plane():
    albedo = [0.2, 0.5, 0.8]
    scene = Scene([_square(-DISTANCE, 50.0, Diffuse(albedo))], _camera()).build()
    cam = scene.camera
    rng = np.random.default_rng(3)
    pixels, o, d = cam.pixel_rays(rng)
    out = AOVIntegrator().radiance(scene, o, d, rng)
    # the ray reaches z = -DISTANCE after t = DISTANCE / cos, with cos = -d_z (near clip included)
    expected_t = (DISTANCE + o[2]) / -d[2]
    np.testing.assert_allclose(out[6], expected_t, rtol=2e-6)
    np.testing.assert_allclose(out[3:6], np.tile([[0], [0], [1]], pixels.size), atol=1e-6)
    np.testing.assert_allclose(out[0:3], np.tile(np.array(albedo)[:, None], pixels.size), rtol=1e-6)


@pytest.mark.item("ch01.first-hit")
def test_misses_are_empty_and_nearest_surface_wins():
    near = _square(-2.0, 0.5, Diffuse([1, 0, 0]))
    far = _square(-DISTANCE, 50.0, Diffuse([0, 0, 1]))
    scene = Scene([far, near], _camera(res=32)).build()
    rng = np.random.default_rng(4)
    _, o, d = scene.camera.pixel_rays(rng)
    out = AOVIntegrator().radiance(scene, o, d, rng)
    # rays whose path crosses the small square at z = -2 stop there
    t_near = (2.0 + o[2]) / -d[2]
    x, y = o[0] + t_near * d[0], o[1] + t_near * d[1]
    inside = (np.abs(x) < 0.499) & (np.abs(y) < 0.499)
    outside = (np.abs(x) > 0.501) | (np.abs(y) > 0.501)
    assert inside.any() and outside.any()
    np.testing.assert_allclose(out[6, inside], t_near[inside], rtol=2e-6)
    assert (out[0, inside] == 1).all() and (out[2, outside] == 1).all()
    # nothing beyond the big square's edge at this field of view: no misses; make one with a turn
    scene2 = Scene([near], _camera(res=16, fov=10)).build()
    _, o2, d2 = scene2.camera.pixel_rays(rng)
    out2 = AOVIntegrator().radiance(scene2, o2, -d2, rng)
    assert (out2 == 0).all()


@pytest.mark.item("ch01.emission-only")
def test_emitter_is_one_sided():
    """A square emitter facing the camera shows L_e; flipped away, it is black from the front."""
    Le = np.array([2.0, 3.0, 4.0], np.float32)
    for facing, expected in ((+1, Le), (-1, np.zeros(3))):
        scene = Scene([_square(-DISTANCE, 50.0, Diffuse([0.5] * 3), AreaEmitter(Le), facing)],
                      _camera(res=8))
        result = renderer.render(scene, spp=2, integrator="emission")
        np.testing.assert_array_equal(result.image, np.broadcast_to(expected, result.image.shape))
        np.testing.assert_array_equal(result.variance, 0)


@pytest.mark.item("ch01.emission-only")
def test_environment_on_a_miss_and_hide_emitters():
    from renderer.emitters import ConstantEmitter

    sky = ConstantEmitter([0.25, 0.5, 1.0])
    scene = Scene([_square(-DISTANCE, 0.2, Diffuse([0.5] * 3))], _camera(res=8), environment=sky)
    image = renderer.render(scene, spp=1, integrator="emission").image
    corner = image[0, 0]
    np.testing.assert_array_equal(corner, sky.radiance)
    hidden = renderer.render(scene, spp=1, integrator="emission", hide_emitters=True).image
    assert (hidden == 0).all()


@pytest.mark.item("ch01.first-hit")
def test_hit_points_lie_on_the_rays_and_on_the_triangles():
    """p from the barycentrics equals o + t·d (to float32 rounding) and lies in the plane z = -3."""
    from renderer.interaction import surface_interaction

    slanted = Mesh("slanted", np.array([[-5, -5, -2], [5, -5, -4], [5, 5, -4], [-5, 5, -2]], float),
                   np.array([[0, 1, 2], [0, 2, 3]]), Diffuse([0.5] * 3))
    scene = Scene([slanted], _camera(res=16)).build()
    rng = np.random.default_rng(5)
    _, o, d = scene.camera.pixel_rays(rng)
    hit = scene.accel.intersect(o, d)
    assert hit.valid.all()
    si = surface_interaction(scene, hit.prim, hit.u, hit.v, hit.t)
    np.testing.assert_allclose(si.p, o + d * hit.t, atol=2e-5)
    # on the plane through the slanted square: z = -3 - x/5
    np.testing.assert_allclose(si.p[2], -3 - si.p[0] / 5, atol=2e-5)

"""The 4×4 transform helpers against closed forms, and the XML <transform> composition order."""
from __future__ import annotations

import math

import numpy as np
import pytest

from renderer.scene import transform as tf
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_string


def test_translate_and_scale_closed_forms():
    m = tf.translate([1, -2, 3])
    np.testing.assert_array_equal(m[:3, 3], [1, -2, 3])
    np.testing.assert_array_equal(m[:3, :3], np.eye(3))
    np.testing.assert_array_equal(tf.scale(2), np.diag([2, 2, 2, 1]))
    np.testing.assert_array_equal(tf.scale([1, 2, 3]), np.diag([1, 2, 3, 1]))
    p = np.array([[1.0, 1.0, 1.0]])
    moved = tf.apply_points(tf.translate([1, 2, 3]) @ tf.scale(2), p)
    np.testing.assert_allclose(moved, [[3, 4, 5]])


@pytest.mark.parametrize("angle", [0.0, 17.0, 90.0, -123.4])
def test_rotate_about_the_axes_is_right_handed(angle):
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    np.testing.assert_allclose(tf.rotate([1, 0, 0], angle)[:3, :3], rx, atol=1e-15)
    np.testing.assert_allclose(tf.rotate([0, 2, 0], angle)[:3, :3], ry, atol=1e-15)  # normalised
    np.testing.assert_allclose(tf.rotate([0, 0, 1], angle)[:3, :3], rz, atol=1e-15)


def test_rotate_about_any_axis_keeps_the_axis_and_is_orthonormal():
    axis = np.array([1.0, 2.0, -0.5])
    r = tf.rotate(axis, 33.0)[:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(r) == pytest.approx(1.0)
    np.testing.assert_allclose(r @ axis, axis, atol=1e-14)
    # the rotation angle from the trace: 1 + 2 cos θ
    assert math.degrees(math.acos((np.trace(r) - 1) / 2)) == pytest.approx(33.0)


def test_look_at_follows_mitsuba_columns():
    origin, target, up = np.array([1.0, 2.0, 3.0]), np.array([0.0, 0.0, 0.0]), np.array([0, 1.0, 0])
    m = tf.look_at(origin, target, up)
    d = (target - origin) / np.linalg.norm(target - origin)
    left = np.cross(up, d)
    left /= np.linalg.norm(left)
    np.testing.assert_allclose(m[:3, 2], d, atol=1e-15)
    np.testing.assert_allclose(m[:3, 0], left, atol=1e-15)
    np.testing.assert_allclose(m[:3, 1], np.cross(d, left), atol=1e-15)
    np.testing.assert_allclose(m[:3, 3], origin)
    np.testing.assert_allclose(m[:3, :3].T @ m[:3, :3], np.eye(3), atol=1e-14)
    # the Cornell box camera: looking down -z from z = 3.9, +x of the camera is world -x (left)
    cb = tf.look_at([0, 0, 3.9], [0, 0, 0], [0, 1, 0])
    np.testing.assert_allclose(cb, [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 3.9], [0, 0, 0, 1]],
                               atol=1e-15)


def test_look_at_without_up_picks_a_perpendicular():
    m = tf.look_at([0, 0, 5], [0, 0, 0])
    # what Mitsuba 3 gives for this lookat without an up vector (measured)
    np.testing.assert_allclose(m[:3, :3], [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-15)
    for n in ([0.3, -0.2, 0.9], [0, 0, -1.0], [1.0, 0, 0]):
        n = np.array(n) / np.linalg.norm(n)
        s, t = tf.coordinate_system(n)
        basis = np.stack([s, t, n])
        np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-14)


@pytest.mark.parametrize("call, needle", [
    (lambda: tf.rotate([0, 0, 0], 10), "zero vector"),
    (lambda: tf.look_at([1, 1, 1], [1, 1, 1], [0, 1, 0]), "same point"),
    (lambda: tf.look_at([0, 0, 0], [0, 1, 0], [0, 1, 0]), "parallel"),
    (lambda: tf.translate([0, float("nan"), 0]), "not finite"),
    (lambda: tf.check_affine(tf.scale([1, 0, 1])), "singular"),
    (lambda: tf.check_affine(np.ones((4, 4))), "last row"),
    (lambda: tf.as_matrix([1, 2, 3]), "4x4"),
    (lambda: tf.as_matrix(np.full((4, 4), np.inf)), "non-finite"),
])
def test_helpers_reject_bad_input(call, needle):
    with pytest.raises(ValueError, match=needle):
        call()


def test_as_matrix_accepts_objects_with_a_matrix_attribute():
    class Transform:
        matrix = [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]

    np.testing.assert_array_equal(tf.as_matrix(Transform()), tf.translate([5, 0, 0]))
    np.testing.assert_array_equal(tf.as_matrix(np.eye(3) * 2), tf.scale(2))


def test_normals_use_the_inverse_transpose():
    m = tf.scale([1, 4, 1])
    # the plane x + y = 0 has normal (1, 1, 0); stretching y by 4 turns it into x + y/4 = 0
    n = tf.apply_normals(m, np.array([[1.0, 1.0, 0.0]]))
    np.testing.assert_allclose(n, [[4, 1, 0] / np.linalg.norm([4, 1, 0])])
    assert tf.is_similarity(tf.rotate([1, 1, 0], 30) @ tf.scale(-2))
    assert not tf.is_similarity(m)
    assert tf.has_scale(tf.scale(2)) and not tf.has_scale(tf.rotate([0, 1, 0], 40))


XML = """<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle" id="r">
    <transform name="to_world">{steps}</transform>
  </shape>
</scene>"""


def xml_to_world(steps: str) -> np.ndarray:
    scene = load_string(XML.format(steps=steps))
    v = scene.meshes[0].vertices.astype(np.float64)
    # the rectangle's corners (-1,-1), (1,-1), (-1,1) give the columns of the matrix back
    o = (v[1] + v[2]) / 2
    return np.column_stack([(v[1] - v[0]) / 2, (v[2] - v[0]) / 2, o])


def test_xml_steps_compose_in_document_order():
    # scale, then rotate, then translate: M = T · R · S
    got = xml_to_world('<scale value="2, 3, 1"/><rotate z="1" angle="90"/>'
                       '<translate x="1" y="2" z="3"/>')
    expect = tf.translate([1, 2, 3]) @ tf.rotate([0, 0, 1], 90) @ tf.scale([2, 3, 1])
    np.testing.assert_allclose(got, expect[:3, [0, 1, 3]], atol=1e-6)
    # the other order gives another matrix
    got2 = xml_to_world('<translate x="1" y="2" z="3"/><rotate z="1" angle="90"/>')
    expect2 = tf.rotate([0, 0, 1], 90) @ tf.translate([1, 2, 3])
    np.testing.assert_allclose(got2, expect2[:3, [0, 1, 3]], atol=1e-6)


def test_xml_matrix_and_lookat_steps():
    m = tf.translate([0.5, 0, 0]) @ tf.rotate([1, 2, 3], 40)
    values = " ".join(f"{x:.17g}" for x in m.ravel())
    np.testing.assert_allclose(xml_to_world(f'<matrix value="{values}"/>'), m[:3, [0, 1, 3]],
                               atol=1e-6)
    got = xml_to_world('<lookat origin="1, 2, 3" target="0, 0, 0" up="0, 0, 1"/>')
    la = tf.look_at([1, 2, 3], [0, 0, 0], [0, 0, 1])
    np.testing.assert_allclose(got, la[:3, [0, 1, 3]], atol=1e-6)


@pytest.mark.parametrize("steps, needle", [
    ('<scale value="0"/>', "singular"),
    ('<matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 nan"/>', "not finite"),
    ('<matrix value="1 0 0 0 0 1 0 0 0 0 1 0"/>', "16 or 9 numbers"),
    ('<rotate angle="30"/>', "zero vector"),
    ('<rotate x="1"/>', "'angle'"),
    ('<rotate x="1" y="1" angle="30"/>', "not a unit vector"),
    ('<shear value="1"/>', "<shear>"),
])
def test_xml_transform_errors_name_the_step(steps, needle):
    with pytest.raises(SceneError) as info:
        xml_to_world(steps)
    assert needle in str(info.value)
    assert "<string>:" in str(info.value)


def test_the_loaders_determinant_is_numpys_on_rotations_shears_and_mirrors():
    from renderer.scene.transform import determinant3

    rng = np.random.default_rng(3)
    for a in list(rng.normal(size=(50, 3, 3))) + [np.diag([1.0, 1.0, -1.0]),
                                                  np.array([[0, 1, 0], [1, 0, 0], [0, 0, 2.0]])]:
        assert determinant3(a) == pytest.approx(np.linalg.det(a), rel=1e-12, abs=1e-14)

"""The `directional` emitter, the `orthographic` sensor and the `depth` integrator, against
closed forms and Mitsuba 3.

A diffuse plane seen by an orthographic camera and lit by a directional light has, at every
pixel, L = ρ/π · E · cos θ (θ between the normal and the light): one delta light sample per
pixel gives it exactly, with zero variance. The orthographic camera's rays are compared with
Mitsuba's `sample_ray` for the same film positions.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import renderer
from renderer.scene.load_xml import load_string
from renderer.shapes.serialized import write_serialized

FLOAT32 = 8 * 2.0 ** -24

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False
needs_mitsuba = pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")


def lit_plane_xml(direction, irradiance=3.0, rho=0.5, size=16) -> str:
    return f"""<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="2"/></integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale value="2"/>
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="{size}"/><integer name="height" value="{size // 2}"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="10"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="{rho}"/></bsdf>
    </shape>
    <emitter type="directional">
        <vector name="direction" value="{', '.join(map(str, direction))}"/>
        <rgb name="irradiance" value="{irradiance}"/>
    </emitter>
</scene>"""


@pytest.mark.parametrize("direction", [(0, 0, -1), (0.6, 0.2, -1), (-1, 0.5, -0.3)])
def test_a_directional_light_on_a_diffuse_plane_is_rho_over_pi_E_cos(direction):
    scene = load_string(lit_plane_xml(direction))
    d = np.array(direction, float) / np.linalg.norm(direction)
    expected = 0.5 / math.pi * 3.0 * max(0.0, -d[2])
    result = renderer.render(scene, spp=4, seed=1)
    np.testing.assert_allclose(result.image, expected, rtol=FLOAT32, atol=1e-7)
    assert np.all(result.variance <= (FLOAT32 * expected) ** 2)


def test_a_directional_light_from_below_leaves_the_plane_black():
    result = renderer.render(load_string(lit_plane_xml((0, 0, 1))), spp=2, seed=1)
    assert np.all(result.image == 0)


def test_orthographic_rays_are_parallel_and_start_on_the_scaled_near_plane():
    cam = load_string(lit_plane_xml((0, 0, -1))).camera
    o, d = cam.generate_rays(np.array([[0.0, 1.0, 0.5], [0.0, 1.0, 0.5]], np.float32))
    np.testing.assert_allclose(d, np.tile([[0], [0], [-1]], 3), atol=1e-7)
    # film (0, 0) is camera (+1, +1/aspect) scaled by 2; +x is left, looking down -z from z = 5
    np.testing.assert_allclose(o[:, 0], [-2, 1, 5 - 2 * 0.01], atol=1e-6)
    np.testing.assert_allclose(o[:, 1], [2, -1, 5 - 2 * 0.01], atol=1e-6)
    np.testing.assert_allclose(o[:, 2], [0, 0, 5 - 2 * 0.01], atol=1e-6)


@pytest.mark.mitsuba
@needs_mitsuba
def test_mitsuba_renders_the_same_file_to_the_same_values():
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    for direction in [(0.6, 0.2, -1), (-1, 0.5, -0.3)]:
        text = lit_plane_xml(direction)
        theirs = np.array(mi.render(mi.load_string(text), spp=4, seed=1))
        ours = renderer.render(load_string(text), spp=4, seed=1).image
        np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-7, err_msg=str(direction))


@pytest.mark.mitsuba
@needs_mitsuba
def test_orthographic_rays_match_mitsubas_sample_ray():
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    text = lit_plane_xml((0, 0, -1))
    sensor = mi.load_string(text).sensors()[0]
    cam = load_string(text).camera
    rng = np.random.default_rng(2)
    film = rng.random((2, 16)).astype(np.float32)
    o, d = cam.generate_rays(film)
    for j in range(film.shape[1]):
        ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(*film[:, j].tolist()), mi.Point2f(0.5))
        np.testing.assert_allclose(o[:, j], np.array(ray.o), atol=1e-5)
        np.testing.assert_allclose(d[:, j], np.array(ray.d), atol=1e-6)


def test_depth_is_the_distance_from_the_near_plane_to_the_first_hit():
    # orthographic, looking down from z = 5 with to_world scale 2: rays start at z = 5 − 2·0.01
    text = lit_plane_xml((0, 0, -1)).replace('<integrator type="path">'
                                              '<integer name="max_depth" value="2"/></integrator>',
                                              '<integrator type="depth"/>')
    result = renderer.render(load_string(text), spp=2, seed=1)
    np.testing.assert_allclose(result.image, 5 - 2 * 0.01, rtol=1e-6)


@pytest.mark.mitsuba
@needs_mitsuba
def test_depth_matches_mitsubas_depth_integrator_for_a_perspective_camera(request):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    text = f"""<scene version="3.0.0"><integrator type="depth"/>
      <sensor type="perspective"><float name="fov" value="60"/>
        <float name="near_clip" value="0.5"/>
        <transform name="to_world"><lookat origin="1, 2, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="8"/>
          <rfilter type="box"/></film></sensor>
      <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform></shape>
      <shape type="sphere"><float name="radius" value="0.7"/></shape></scene>"""
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    theirs = mt.render_chunks(mi, mi.load_string(text), spp=512, chunks=16, seed=1,
                              progress=False)
    ours = renderer.render(load_string(text), spp=512, seed=2)
    assert_images_agree(ours.image, ours.variance, theirs.mean, theirs.variance,
                        name="depth-perspective", alpha=0.01, request=request)


@pytest.mark.mitsuba
@needs_mitsuba
def test_direct_matches_mitsubas_direct_integrator_on_the_cornell_box(request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt
    from renderer.scene.builtin import builtin_path

    text = builtin_path("cornell-box").read_text().replace(
        '<integrator type="path">\n        <integer name="max_depth" value="$max_depth"/>\n'
        '    </integrator>', '<integrator type="direct"/>').replace(
        '<default name="max_depth" value="8"/>', '')
    assert '<integrator type="direct"/>' in text
    mi = mt.import_mitsuba("scalar_rgb")
    theirs = mt.render_chunks(mi, mi.load_string(text, res=24), spp=512, chunks=16, seed=3,
                              progress=False)
    scene = load_string(text, res=24)
    assert scene.integrator.type == "direct"
    ours = renderer.render(scene, spp=512, seed=4)
    assert_images_agree(ours.image, ours.variance, theirs.mean, theirs.variance,
                        name="direct-cornell-box", alpha=0.01, request=request)


TETRA = (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float),
         np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]), None)
QUAD = (np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float),
        np.array([[0, 1, 2], [0, 2, 3]]), np.tile([0.0, 0.0, 1.0], (4, 1)))


def serialized_scene(index: int, extra: str = "") -> str:
    return f"""<scene version="3.0.0">
      <sensor type="perspective"><film type="hdrfilm"><rfilter type="box"/></film></sensor>
      <shape type="serialized"><string name="filename" value="m.serialized"/>
        <integer name="shape_index" value="{index}"/>{extra}
        <transform name="to_world"><translate x="2"/></transform></shape></scene>"""


@pytest.mark.parametrize("version", [3, 4])
def test_serialized_meshes_are_read_by_index(version, tmp_path):
    write_serialized(tmp_path / "m.serialized", [TETRA, QUAD], version)
    tetra = load_string(serialized_scene(0), base_dir=tmp_path).meshes[0]
    np.testing.assert_allclose(tetra.vertices, TETRA[0] + [2, 0, 0])
    np.testing.assert_array_equal(tetra.faces, TETRA[1])
    assert tetra.normals is not None            # smooth normals computed, as Mitsuba does
    quad = load_string(serialized_scene(1), base_dir=tmp_path).meshes[0]
    np.testing.assert_allclose(quad.normals, QUAD[2])
    assert quad.surface_area() == pytest.approx(4.0)
    flat = load_string(serialized_scene(1, '<boolean name="face_normals" value="true"/>'),
                       base_dir=tmp_path).meshes[0]
    assert flat.normals is None
    from renderer.scene.errors import SceneError

    with pytest.raises(SceneError, match="holds 2 mesh"):
        load_string(serialized_scene(2), base_dir=tmp_path, source="s.xml")
    (tmp_path / "m.serialized").write_bytes(b"not a mesh at all")
    with pytest.raises(SceneError, match="serialized"):
        load_string(serialized_scene(0), base_dir=tmp_path, source="s.xml")


@pytest.mark.mitsuba
@needs_mitsuba
def test_mitsuba_reads_our_serialized_files_to_the_same_triangles(tmp_path):
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    write_serialized(tmp_path / "m.serialized", [TETRA, QUAD])
    for index, (v, f, _) in enumerate((TETRA, QUAD)):
        text = serialized_scene(index)
        params = mi.traverse(mi.load_string(text.replace('value="m.serialized"',
                                                         f'value="{tmp_path / "m.serialized"}"')))
        key = next(k for k in params.keys() if k.endswith("vertex_positions"))
        theirs = np.array(params[key]).reshape(-1, 3)
        ours = load_string(text, base_dir=tmp_path).meshes[0].vertices
        np.testing.assert_allclose(ours, theirs, atol=1e-6)

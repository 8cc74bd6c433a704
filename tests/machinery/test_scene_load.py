"""Loading Mitsuba 3 XML files and load_dict dicts: the Cornell box both ways, parameters,
defaults, references, emitters, sensors, samplers, includes and the built-in scenes."""
from __future__ import annotations

import math
import textwrap

import warnings

import numpy as np
import pytest

from renderer.bsdfs import Conductor, Diffuse, TwoSided
from renderer.sensors.perspective import horizontal_fov
from renderer.scene import transform as tf
from renderer.scene.builtin import BUILTIN_SCENES, builtin_path, list_builtins, load_builtin
from renderer.scene.errors import SceneError
from renderer.samplers import rounded_sample_count
from renderer.scene.load_dict import load_dict
from renderer.scene.spectra import spectrum_to_rgb
from renderer.scene.load_xml import load_file, load_string

CORNELL = builtin_path("cornell-box")


def cornell_dict():
    """mi.cornell_box() written with our transform helpers (and a box filter)."""
    T, R, S = tf.translate, tf.rotate, tf.scale
    ref = {"type": "ref", "id": "white"}
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 8},
        "sensor": {
            "type": "perspective", "fov_axis": "smaller", "near_clip": 0.001, "far_clip": 100.0,
            "focus_distance": 1000, "fov": 39.3077,
            "to_world": tf.look_at([0, 0, 3.9], [0, 0, 0], [0, 1, 0]),
            "sampler": {"type": "independent", "sample_count": 64},
            "film": {"type": "hdrfilm", "width": 256, "height": 256, "rfilter": {"type": "box"},
                     "pixel_format": "rgb", "component_format": "float32"},
        },
        "white": {"type": "diffuse",
                  "reflectance": {"type": "rgb", "value": [0.885809, 0.698859, 0.666422]}},
        "green": {"type": "diffuse",
                  "reflectance": {"type": "rgb", "value": [0.105421, 0.37798, 0.076425]}},
        "red": {"type": "diffuse",
                "reflectance": {"type": "rgb", "value": [0.570068, 0.0430135, 0.0443706]}},
        "light": {"type": "rectangle",
                  "to_world": T([0, 0.99, 0.01]) @ R([1, 0, 0], 90) @ S([0.23, 0.19, 0.19]),
                  "bsdf": ref,
                  "emitter": {"type": "area",
                              "radiance": {"type": "rgb", "value": [18.387, 13.9873, 6.75357]}}},
        "floor": {"type": "rectangle", "to_world": T([0, -1, 0]) @ R([1, 0, 0], -90), "bsdf": ref},
        "ceiling": {"type": "rectangle", "to_world": T([0, 1, 0]) @ R([1, 0, 0], 90), "bsdf": ref},
        "back": {"type": "rectangle", "to_world": T([0, 0, -1]), "bsdf": ref},
        "green-wall": {"type": "rectangle", "to_world": T([1, 0, 0]) @ R([0, 1, 0], -90),
                       "bsdf": {"type": "ref", "id": "green"}},
        "red-wall": {"type": "rectangle", "to_world": T([-1, 0, 0]) @ R([0, 1, 0], 90),
                     "bsdf": {"type": "ref", "id": "red"}},
        "small-box": {"type": "cube",
                      "to_world": T([0.335, -0.7, 0.38]) @ R([0, 1, 0], -17) @ S(0.3),
                      "bsdf": ref},
        "large-box": {"type": "cube",
                      "to_world": (T([-0.33, -0.4, -0.28]) @ R([0, 1, 0], 18.25)
                                   @ S([0.3, 0.61, 0.3])),
                      "bsdf": ref},
    }


SENSOR_XML = """<sensor type="perspective">
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="box"/></film>
  </sensor>"""


def scene_xml(body: str, sensor: str = SENSOR_XML) -> str:
    return f'<scene version="3.0.0">\n  {sensor}\n{textwrap.dedent(body)}\n</scene>'


SENSOR = {"type": "perspective", "film": {"type": "hdrfilm", "width": 8, "height": 8,
                                          "rfilter": {"type": "box"}}}


def test_cornell_box_xml():
    scene = load_file(CORNELL)
    names = [m.name for m in scene.meshes]
    assert names == ["light", "floor", "ceiling", "back", "green-wall", "red-wall", "small-box",
                     "large-box"]
    areas = {m.name: m.surface_area() for m in scene.meshes}
    assert areas["floor"] == pytest.approx(4.0)
    assert areas["light"] == pytest.approx(4 * 0.23 * 0.19)
    assert areas["small-box"] == pytest.approx(24 * 0.3 ** 2)
    assert areas["large-box"] == pytest.approx(8 * (0.3 * 0.61 * 2 + 0.3 * 0.3))
    by = {m.name: m for m in scene.meshes}
    # one white bsdf object, shared by the refs
    assert by["floor"].bsdf is by["light"].bsdf is by["large-box"].bsdf
    np.testing.assert_allclose(by["red-wall"].bsdf.reflectance, [0.570068, 0.0430135, 0.0443706])
    np.testing.assert_allclose(by["light"].emitter.radiance, [18.387, 13.9873, 6.75357])
    assert sum(m.emitter is not None for m in scene.meshes) == 1
    cam = scene.camera
    assert (cam.width, cam.height, cam.fov, cam.fov_axis) == (256, 256, 39.3077, "smaller")
    assert (cam.near_clip, cam.far_clip) == (0.001, 100.0)
    np.testing.assert_allclose(cam.to_world, tf.look_at([0, 0, 3.9], [0, 0, 0], [0, 1, 0]))
    assert scene.spp == 64
    assert (scene.integrator.type, scene.integrator.params) == ("path", {"max_depth": 8})
    assert scene.params == {"spp": "64", "res": "256", "max_depth": "8"}
    assert scene.environment is None and scene.lights == []
    # the floor faces up, the ceiling down, the light down
    for name, up in (("floor", [0, 1, 0]), ("ceiling", [0, -1, 0]), ("light", [0, -1, 0]),
                     ("red-wall", [1, 0, 0]), ("green-wall", [-1, 0, 0]), ("back", [0, 0, 1])):
        v, f = by[name].vertices.astype(np.float64), by[name].faces
        n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
        np.testing.assert_allclose(n / np.linalg.norm(n, axis=1, keepdims=True), [up] * 2,
                                   atol=1e-6)


def triangles(scene):
    return {m.name: m.vertices[m.faces].astype(np.float64) for m in scene.meshes}


def test_cornell_box_dict_and_xml_give_the_same_scene():
    xml, d = load_file(CORNELL), load_dict(cornell_dict())
    a, b = triangles(xml), triangles(d)
    assert list(a) == list(b)
    for name in a:
        np.testing.assert_allclose(a[name], b[name], atol=1e-6, err_msg=name)
    np.testing.assert_allclose(xml.camera.to_world, d.camera.to_world)
    assert (xml.camera.fov_x, xml.spp, xml.integrator) == (d.camera.fov_x, d.spp, d.integrator)
    for mx, md in zip(xml.meshes, d.meshes):
        np.testing.assert_array_equal(mx.bsdf.reflectance, md.bsdf.reflectance)


def test_parameters_override_defaults():
    scene = load_file(CORNELL, spp=4, res="32", max_depth=3)
    assert scene.spp == 4
    assert (scene.camera.width, scene.camera.height) == (32, 32)
    assert scene.integrator.params["max_depth"] == 3
    assert scene.params["res"] == "32"


def test_an_override_the_scene_never_uses_is_an_error():
    with pytest.raises(SceneError, match="'?sppp'?.*never uses"):
        load_file(CORNELL, sppp=4)


def test_a_parameter_used_without_default_can_be_given():
    text = scene_xml('<shape type="sphere"><float name="radius" value="$r"/></shape>')
    with pytest.raises(SceneError, match=r"undefined parameter \$r"):
        load_string(text)
    assert load_string(text, r=2).meshes[0].vertices.max() == pytest.approx(2)


def test_dict_errors_name_the_key_path():
    d = cornell_dict()
    d["white"]["reflectance"] = {"type": "rgb", "value": [1, 2]}
    with pytest.raises(SceneError) as info:
        load_dict(d)
    assert "<dict> scene['white']['reflectance']" in str(info.value)
    d = cornell_dict()
    d["floor"]["bsdf"] = {"type": "diffuse", "reflectance": {"type": "bitmap", "filename": "a.png"}}
    with pytest.raises(SceneError) as info:
        load_dict(d)
    assert "scene['floor']['bsdf']['reflectance']" in str(info.value)
    assert "no such image file" in str(info.value)
    d = cornell_dict()
    d["floor"]["to_world"] = tf.scale(0)
    with pytest.raises(SceneError, match=r"scene\['floor'\]\['to_world'\].*singular"):
        load_dict(d)
    d = cornell_dict()
    d["back"]["bsdf"] = {"type": "ref", "id": "blue"}
    with pytest.raises(SceneError, match=r"scene\['back'\]\['bsdf'\].*unknown id 'blue'"):
        load_dict(d)
    d = cornell_dict()
    d["sensor"]["fov"] = "wide"
    with pytest.raises(SceneError, match=r"scene\['sensor'\]\['fov'\]: 'fov' must be a number"):
        load_dict(d)
    d = cornell_dict()
    d["sensor"]["film"]["width"] = 256.0
    with pytest.raises(SceneError, match="must be an integer"):
        load_dict(d)
    with pytest.raises(SceneError, match="'type': 'scene'"):
        load_dict({"type": "rectangle"})


def test_unknown_properties_are_errors_as_in_mitsuba():
    d = cornell_dict()
    d["floor"]["roughness"] = 0.1
    with pytest.raises(SceneError) as info:
        load_dict(d)
    message = str(info.value)
    assert "scene['floor']['roughness']" in message
    assert "unknown property 'roughness' for the shape 'rectangle'" in message
    assert "to_world" in message and "flip_normals" in message


def test_default_bsdf_is_diffuse_half():
    scene = load_dict({"type": "scene", "sensor": SENSOR, "a": {"type": "rectangle"},
                       "b": {"type": "cube"}})
    for m in scene.meshes:
        assert isinstance(m.bsdf, Diffuse)
        np.testing.assert_array_equal(m.bsdf.reflectance, [0.5, 0.5, 0.5])


def test_default_bsdf_of_an_emitting_shape_is_black_as_in_mitsuba():
    scene = load_dict({"type": "scene", "sensor": SENSOR,
                       "lamp": {"type": "rectangle", "emitter": {"type": "area"}}})
    np.testing.assert_array_equal(scene.meshes[0].bsdf.reflectance, [0, 0, 0])


def test_a_constant_spectrum_on_an_emitter_is_a_flat_emission_spectrum():
    # Mitsuba's rgb variants: v·(1.20479, 0.94829, 0.90892) for radiance, v for a reflectance
    scene = load_dict({"type": "scene", "sensor": SENSOR,
                       "lamp": {"type": "rectangle", "emitter": {
                           "type": "area", "radiance": {"type": "spectrum", "value": 2.0}}}})
    np.testing.assert_allclose(scene.meshes[0].emitter.radiance, [2.40958, 1.89658, 1.81784],
                               rtol=1e-6)


def test_colour_forms():
    forms = [0.25, [0.25, 0.25, 0.25], {"type": "rgb", "value": [0.25, 0.25, 0.25]},
             {"type": "rgb", "value": 0.25}, {"type": "spectrum", "value": 0.25},
             {"type": "uniform", "value": 0.25}]
    for form in forms:
        scene = load_dict({"type": "scene", "sensor": SENSOR,
                           "s": {"type": "rectangle",
                                 "bsdf": {"type": "diffuse", "reflectance": form}}})
        np.testing.assert_allclose(scene.meshes[0].bsdf.reflectance, 0.25)
    pairs = [(400, 0.1), (550, 0.3), (700, 0.2)]
    scene = load_dict({"type": "scene", "sensor": SENSOR,
                       "s": {"type": "rectangle", "bsdf": {
                           "type": "diffuse", "reflectance": {"type": "spectrum", "value": pairs}}}})
    np.testing.assert_allclose(scene.meshes[0].bsdf.reflectance,
                               spectrum_to_rgb(*zip(*pairs), "reflectance"))
    with pytest.raises(SceneError, match="strictly increasing"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "s": {"type": "rectangle", "bsdf": {
                       "type": "diffuse",
                       "reflectance": {"type": "spectrum", "value": [(700, 0.1), (400, 0.2)]}}}})
    with pytest.raises(SceneError, match="must not be negative"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "s": {"type": "rectangle", "bsdf": {"type": "diffuse", "reflectance": -1.0}}})


def test_xml_property_tags():
    scene = load_string(scene_xml("""
        <bsdf type="twosided" id="two">
          <bsdf type="diffuse"><spectrum name="reflectance" value="0.3"/></bsdf>
        </bsdf>
        <shape type="sphere">
          <point name="center" value="1, 2, 3"/>
          <float name="radius" value="2"/>
          <integer name="segments" value="16"/>
          <boolean name="flip_normals" value="True"/>
          <ref name="bsdf" id="two"/>
        </shape>
        <shape type="disk">
          <bsdf type="conductor"/>
          <emitter type="area"><float name="radiance" value="3"/></emitter>
        </shape>
        <emitter type="point">
          <vector name="position" x="1" y="2" z="3"/>
          <rgb name="intensity" value="1 2 3"/>
        </emitter>
        <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
        <integrator type="path">
          <integer name="max_depth" value="-1"/>
          <integer name="rr_depth" value="3"/>
          <boolean name="hide_emitters" value="true"/>
        </integrator>"""))
    sphere, disk = scene.meshes
    assert isinstance(sphere.bsdf, TwoSided)
    np.testing.assert_allclose(sphere.bsdf.inner.reflectance, 0.3)
    np.testing.assert_allclose(sphere.vertices.min(0), [-1, 0, 1], atol=1e-6)
    assert isinstance(disk.bsdf, Conductor) and disk.bsdf.eta is None
    np.testing.assert_allclose(disk.emitter.radiance, 3)
    (light,) = scene.lights
    np.testing.assert_allclose(light.position, [1, 2, 3])
    np.testing.assert_allclose(light.intensity, [1, 2, 3])
    np.testing.assert_allclose(scene.environment.radiance, 0.1)
    assert scene.integrator.params == {"max_depth": -1, "rr_depth": 3, "hide_emitters": True}


def test_point_light_from_to_world_and_not_both():
    scene = load_dict({"type": "scene", "sensor": SENSOR,
                       "p": {"type": "point", "to_world": tf.translate([4, 5, 6])}})
    np.testing.assert_allclose(scene.lights[0].position, [4, 5, 6])
    np.testing.assert_allclose(scene.lights[0].intensity, 1)
    with pytest.raises(SceneError, match="not both"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "p": {"type": "point", "to_world": tf.translate([4, 5, 6]),
                         "position": [1, 2, 3]}})


def test_emitter_rules():
    with pytest.raises(SceneError, match="only one environment"):
        load_dict({"type": "scene", "sensor": SENSOR, "a": {"type": "constant"},
                   "b": {"type": "constant"}})
    with pytest.raises(SceneError, match="attached to a shape"):
        load_dict({"type": "scene", "sensor": SENSOR, "a": {"type": "area"}})
    with pytest.raises(SceneError, match="only an area emitter"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "s": {"type": "rectangle", "e": {"type": "point"}}})
    with pytest.raises(SceneError, match="second emitter"):
        load_dict({"type": "scene", "sensor": SENSOR,
                   "s": {"type": "rectangle", "e": {"type": "area"}, "f": {"type": "area"}}})


def test_sensor_defaults_follow_mitsuba():
    scene = load_dict({"type": "scene", "sensor": {"type": "perspective", "film": {
        "type": "hdrfilm", "rfilter": {"type": "box"}}}})
    cam = scene.camera
    assert (cam.width, cam.height) == (768, 576)
    assert (cam.near_clip, cam.far_clip) == (0.01, 10000.0)
    assert scene.spp == 4
    np.testing.assert_array_equal(cam.to_world, np.eye(4))
    # no fov: a 50 mm focal length on a 36 x 24 mm film, along the diagonal
    diagonal = 2 * math.degrees(math.atan(math.hypot(36, 24) / (2 * 50)))
    assert (cam.fov, cam.fov_axis) == (pytest.approx(diagonal), "diagonal")
    assert cam.fov_x == pytest.approx(horizontal_fov(diagonal, "diagonal", 768, 576))
    assert cam.fov_x == pytest.approx(38.1848, abs=1e-4)     # what Mitsuba 3 reports (measured)
    scene = load_dict({"type": "scene", "sensor": {"type": "perspective", "focal_length": "35mm",
                                                   "film": {"type": "hdrfilm",
                                                            "rfilter": {"type": "box"}}}})
    assert scene.camera.fov_x == pytest.approx(52.6225, abs=1e-4)


def test_sensor_errors():
    base = {"type": "perspective", "film": {"type": "hdrfilm", "rfilter": {"type": "box"}}}
    for extra, needle in [({"fov": 30, "focal_length": "20mm"}, "not both"),
                          ({"to_world": tf.scale(2)}, "scale factors"),
                          ({"fov": 30, "fov_axis": "z"}, "'z' is not a valid fov_axis"),
                          ({"fov": 200}, "between 0 and 180"),
                          ({"near_clip": 10.0, "far_clip": 1.0}, "must exceed"),
                          ({"film": {"type": "hdrfilm", "rfilter": {"type": "mitchell"}}},
                           "rfilter 'mitchell' is not supported"),
                          ({"film": {"type": "hdrfilm", "rfilter": {"type": "box", "radius": 1.0}}},
                           "radius 0.5")]:
        with pytest.raises(SceneError, match=needle):
            load_dict({"type": "scene", "sensor": {**base, **extra}})
    with pytest.raises(SceneError, match="no sensor"):
        load_dict({"type": "scene", "s": {"type": "rectangle"}})
    with pytest.raises(SceneError, match="second sensor"):
        load_dict({"type": "scene", "a": base, "b": base})


@pytest.mark.parametrize("sampler, n, expect", [
    ("stratified", 10, 16), ("stratified", 64, 64), ("multijitter", 10, 12),
    ("multijitter", 33, 35), ("ldsampler", 5, 16), ("ldsampler", 100, 256),
    ("orthogonal", 10, 25), ("orthogonal", 64, 121)])
def test_other_samplers_are_loaded_with_mitsubas_count(sampler, n, expect):
    assert rounded_sample_count(sampler, n) == expect
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = load_dict({"type": "scene", "sensor": {
            **SENSOR, "sampler": {"type": sampler, "sample_count": n}}})
    assert scene.spp == expect and scene.camera.sampler.name == sampler
    rounded = [w for w in caught if f"{expect} samples per pixel instead of {n}" in str(w.message)]
    assert len(rounded) == (n != expect), [str(w.message) for w in caught]


def test_integrator_types():
    scene = load_dict({"type": "scene", "sensor": SENSOR, "i": {"type": "direct"}})
    assert scene.integrator.type == "direct"
    assert load_dict({"type": "scene", "sensor": SENSOR}).integrator.type == "path"
    with pytest.raises(SceneError, match="unknown"):
        load_dict({"type": "scene", "sensor": SENSOR, "i": {"type": "pathh"}})
    with pytest.raises(SceneError, match="at least -1"):
        load_dict({"type": "scene", "sensor": SENSOR, "i": {"type": "path", "max_depth": -2}})
    # integrators are plugins like the others: a property nobody reads is an error (Mitsuba's
    # rule), and a type we do not run still loads (rendered with --integrator)
    with pytest.raises(SceneError, match="unknown property 'extra' for the integrator 'path'"):
        load_dict({"type": "scene", "sensor": SENSOR, "i": {"type": "path", "extra": "x"}})
    kept = load_dict({"type": "scene", "sensor": SENSOR, "i": {"type": "prb", "x": 1}})
    assert (kept.integrator.type, kept.integrator.params) == ("prb", {"x": 1})


def test_includes_and_relative_files(tmp_path):
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "parts" / "shapes.xml").write_text(
        '<scene version="3.0.0"><shape type="obj" id="tri">'
        '<string name="filename" value="parts/tri.obj"/></shape>'
        '<shape type="rectangle"><float name="radius" value="$r"/></shape></scene>')
    main = tmp_path / "main.xml"
    main.write_text(scene_xml('<default name="r" value="1"/>'
                              '<include filename="parts/shapes.xml"/>'))
    with pytest.raises(SceneError) as info:
        load_file(main)
    # the error in the included file names that file and line
    assert "shapes.xml:1" in str(info.value) and "'radius'" in str(info.value)
    # as in Mitsuba, a mesh file named in an included file is found from the main file's
    # folder (and the search paths), not from the included file's folder
    shapes = ('<scene version="2.1.0"><shape type="obj" id="tri">'
              '<string name="filename" value="{}"/></shape></scene>')
    (tmp_path / "parts" / "shapes.xml").write_text(shapes.format("parts/tri.obj"))
    scene = load_file(main)
    assert scene.meshes[0].name == "tri" and scene.meshes[0].surface_area() == pytest.approx(0.5)
    (tmp_path / "parts" / "shapes.xml").write_text(shapes.format("tri.obj"))
    with pytest.raises(SceneError, match="tri.obj"):
        load_file(main)


def test_generated_names_are_not_ids():
    scene = load_string(scene_xml('<shape type="rectangle"/><shape type="rectangle"/>'))
    assert [m.name for m in scene.meshes] == ["rectangle_0", "rectangle_1"]
    with pytest.raises(SceneError, match="unknown id 'rectangle_0'"):
        load_string(scene_xml('<shape type="rectangle"/>'
                              '<shape type="cube"><ref id="rectangle_0"/></shape>'))


def test_builtins():
    names = [name for name, _ in list_builtins()]
    assert "cornell-box" in names and names == sorted(BUILTIN_SCENES)
    for name, description in list_builtins():
        assert description and "\n" not in description
        scene = load_builtin(name, spp=2, res=8)
        assert scene.spp == 2 and scene.camera.width == 8
        assert builtin_path(name).parent.name == "scenes"
    with pytest.raises(SceneError, match="no built-in scene 'nope'"):
        load_builtin("nope")

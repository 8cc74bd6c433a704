"""The scene language as Mitsuba 3 reads it: search paths, includes, aliases, spectra, versions.

The scenes in `language/` are written the way Mitsuba users share them (meshes in a folder named
by `<path>`, materials and lights in included files, an alias, spectra as wavelength:value pairs
and .spd files, a version 2 header, a version 0.6 file with camelCase names). Mitsuba 3 loads
the same files: the values it reads (`mi.traverse`) and its renders are the reference.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_file, load_string
from renderer.scene.spectra import spectrum_to_rgb
from renderer.verify import sidak

HERE = Path(__file__).parent / "language"
HEADER = '<scene version="3.0.0">'

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False
needs_mitsuba = pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")

#: what Mitsuba 3.9 (scalar_rgb) reads from main.xml, printed by mi.traverse(mi.load_file(...))
MITSUBA_MAIN = {"gray": [0.497671, 0.499878, 0.497455], "red": [0.735147, 0.147178, 0.0450559],
                "green": [0.156108, 0.481994, 0.154633], "blueish": [0.0257982, 0.263097, 0.669992],
                "area": [9.63835, 7.58633, 7.27133], "sky": [0.352241, 0.235185, 0.124986]}


def _main_values(scene):
    meshes = {m.name: m for m in scene.meshes}
    obj, wall, sphere, light = scene.meshes
    return {"gray": obj.bsdf.reflectance, "red": wall.bsdf.reflectance,
            "green": sphere.bsdf.reflectance, "area": light.emitter.radiance,
            "sky": scene.environment.radiance}, meshes


def test_search_path_includes_alias_and_spectra_read_as_mitsuba_reads_them():
    scene = load_file(HERE / "main.xml")
    values, _ = _main_values(scene)
    for name, value in values.items():
        np.testing.assert_allclose(value, MITSUBA_MAIN[name], rtol=2e-5, atol=2e-7, err_msg=name)
    # the obj came through <path value="meshes"/>, scaled by 2 and moved back by 1
    obj = scene.meshes[0]
    np.testing.assert_allclose(obj.vertices[:, 2], -1.0)
    np.testing.assert_allclose(np.abs(obj.vertices[:, :2]), 2.0)
    # the alias names the same object as its source
    assert scene.meshes[1].bsdf.reflectance[0] > 0.7


def test_spectra_to_rgb_match_the_values_mitsuba_documents():
    # 400:0.1, 500:0.2, 600:0.3, 700:0.4 read as a reflectance and as an emission by Mitsuba 3
    wl, v = [400, 500, 600, 700], [0.1, 0.2, 0.3, 0.4]
    np.testing.assert_allclose(spectrum_to_rgb(wl, v, "reflectance"),
                               [0.34078, 0.24291, 0.14030], atol=1e-5)
    np.testing.assert_allclose(spectrum_to_rgb(wl, v, "emission"),
                               [0.40206, 0.23137, 0.12445], atol=1e-5)


def test_an_old_version_is_upgraded_camel_case_to_snake_case():
    scene = load_file(HERE / "old_version.xml")
    assert scene.spp == 16 and scene.integrator.params["max_depth"] == 6
    assert scene.camera.near_clip == pytest.approx(0.1)
    np.testing.assert_allclose(scene.meshes[0].bsdf.reflectance, [0.2, 0.4, 0.6])
    assert scene.meshes[1].bsdf.int_ior == pytest.approx(1.33)


SCENE = ('<sensor type="perspective"><film type="hdrfilm"><rfilter type="box"/></film>'
         '</sensor>')


@pytest.mark.parametrize("text, needle", [
    ('<scene version="2.0">' + SCENE + '</scene>', "three parts"),
    (HEADER + '<alias id="nothing" as="b"/>' + SCENE + '</scene>', "unknown id 'nothing'"),
    (HEADER + '<bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="b"/>'
     '<alias id="a" as="b"/>' + SCENE + '</scene>', "'b' is already used"),
    (HEADER + '<include filename="nowhere.xml"/>' + SCENE + '</scene>', "nowhere.xml"),
    (HEADER + '<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" '
     'value="500:0.1, 400:0.2"/></bsdf></shape>' + SCENE + '</scene>', "strictly increasing"),
    (HEADER + '<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" '
     'filename="missing.spd"/></bsdf></shape>' + SCENE + '</scene>', "missing.spd"),
    (HEADER + '<emitter type="area" id="e"/><shape type="sphere"><ref id="e"/></shape>'
     '<shape type="disk"><ref id="e"/></shape>' + SCENE + '</scene>',
     "already attached to the shape"),
    (HEADER + '<emitter type="area" id="e"/>' + SCENE + '</scene>', "<ref> it from the shape"),
])
def test_scene_language_errors_are_one_located_line(text, needle, tmp_path):
    with pytest.raises(SceneError, match=needle) as info:
        load_string(text, base_dir=tmp_path, source="t.xml")
    assert "\n" not in str(info.value) and "t.xml" in str(info.value)


def test_a_path_in_an_included_file_lasts_only_while_it_is_parsed(tmp_path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc" / "meshes").mkdir()
    (tmp_path / "inc" / "meshes" / "q.obj").write_text((HERE / "meshes" / "quad.obj").read_text())
    (tmp_path / "inc" / "part.xml").write_text(
        '<scene version="3.0.0"><path value="meshes"/></scene>')
    main = (HEADER + '<include filename="inc/part.xml"/><shape type="obj">'
            '<string name="filename" value="q.obj"/></shape>' + SCENE + '</scene>')
    (tmp_path / "main.xml").write_text(main)
    with pytest.raises(SceneError, match="q.obj"):
        load_file(tmp_path / "main.xml")
    (tmp_path / "main.xml").write_text(main.replace('<include filename="inc/part.xml"/>',
                                                    '<path value="inc/meshes"/>'))
    assert len(load_file(tmp_path / "main.xml").meshes) == 1


@pytest.mark.mitsuba
@needs_mitsuba
def test_mitsuba_reads_the_same_values_and_spectra():
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    params = mi.traverse(mi.load_file(str(HERE / "main.xml")))
    found = {k.split(".")[0]: np.array(params[k]) for k in params.keys()
             if k.endswith("reflectance.value")}
    ours = load_file(HERE / "main.xml")
    np.testing.assert_allclose(ours.meshes[0].bsdf.reflectance, found["gray"], rtol=1e-5)
    np.testing.assert_allclose(ours.meshes[1].bsdf.reflectance, found["red"], rtol=1e-5)
    rng = np.random.default_rng(3)
    for k in range(4):
        wl = np.sort(rng.uniform(360, 830, 6))
        v = rng.uniform(0, 1, 6)
        for bounded, mode in ((True, "reflectance"), (False, "emission")):
            theirs = np.array(mi.spectrum_list_to_srgb(wl.tolist(), v.tolist(), bounded=bounded,
                                                       d65=bounded))
            np.testing.assert_allclose(spectrum_to_rgb(wl, v, mode), theirs, rtol=1e-4,
                                       atol=1e-6, err_msg=f"spectrum {k} as {mode}")


IMAGE_TESTS = ("main.xml", "old_version.xml", "cylinder_directional.xml", "definitions.xml")
ALPHA = sidak(0.01, len(IMAGE_TESTS))


@pytest.mark.mitsuba
@needs_mitsuba
@pytest.mark.parametrize("name", IMAGE_TESTS)
def test_our_render_of_the_file_agrees_with_mitsubas_render_of_the_same_file(name, request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    mi = mt.import_mitsuba("scalar_rgb")
    theirs = mt.render_chunks(mi, mi.load_file(str(HERE / name)), spp=256, chunks=16, seed=5,
                              progress=False)
    ours = renderer.render(load_file(HERE / name), spp=256, seed=6)
    assert_images_agree(ours.image, ours.variance, theirs.mean, theirs.variance,
                        name=request.node.name, alpha=ALPHA, request=request)

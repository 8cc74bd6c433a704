"""`load_file(path, spp=64)` as Mitsuba users write it: spp, resx, resy, integrator and
max_depth work on any scene; a file that uses `$name` gets the value there, as in Mitsuba."""
from __future__ import annotations

import pytest

import renderer

BARE = """<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
  </sensor>
  <shape type="sphere"/>
</scene>
"""


@pytest.fixture
def bare(tmp_path):
    path = tmp_path / "bare.xml"
    path.write_text(BARE)
    return path


def test_mitsuba_overrides_apply_to_a_scene_that_does_not_declare_them(bare):
    scene = renderer.load_file(bare, spp=64, resx=16, resy=12, max_depth=3)
    assert (scene.spp, scene.camera.width, scene.camera.height) == (64, 16, 12)
    assert (scene.integrator.type, scene.integrator.params) == ("path", {"max_depth": 3})
    assert renderer.load_file(bare, integrator="aov").integrator.type == "aov"
    plain = renderer.load_file(bare)
    assert (plain.spp, plain.camera.width, plain.integrator.params) == (4, 8, {})


def test_a_declared_parameter_takes_the_value_as_in_mitsuba():
    from renderer.scene.builtin import builtin_path

    path = builtin_path("cornell-box")        # declares spp, res and max_depth
    scene = renderer.load_file(path, spp=7, max_depth=2, resx=20)
    assert scene.spp == 7 and scene.integrator.params["max_depth"] == 2
    assert (scene.camera.width, scene.camera.height) == (20, 256)   # res is its own name


def test_other_unused_parameters_and_bad_values_are_errors(bare):
    with pytest.raises(renderer.SceneError,
                       match=r"never uses \$sp .*spp, resx, resy, integrator, max_depth apply"):
        renderer.load_file(bare, sp=3)
    with pytest.raises(renderer.SceneError, match=r"override spp='x': not an integer"):
        renderer.load_file(bare, spp="x")
    with pytest.raises(renderer.SceneError, match="override resx=0 must be at least 1"):
        renderer.load_file(bare, resx=0)

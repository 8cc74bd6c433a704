"""`renderer survey`: scene files written by others are loaded, rendered in a tiny window, and
the refusals classified; missing assets get placeholders of their format."""
from __future__ import annotations

from renderer.scene.survey import make_placeholder, report, survey

SCENE = """<scene version="3.0.0">
  <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="40"/>
    <integer name="height" value="30"/></film></sensor>
  <shape type="obj"><string name="filename" value="meshes/missing.obj"/>
    <transform name="to_world"><translate z="4"/></transform>
    <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
  {extra}
</scene>"""


def test_outcomes_are_classified_and_assets_replaced(tmp_path):
    folder = tmp_path / "scenes"
    folder.mkdir()
    (folder / "a_ok.xml").write_text(SCENE.format(extra=""))
    (folder / "b_plugin.xml").write_text(SCENE.format(extra='<bsdf type="nosuchbsdf" id="x"/>'))
    (folder / "c_param.xml").write_text(SCENE.format(
        extra='<shape type="sphere"><float name="wobble" value="1"/></shape>'))
    rows = survey(folder, keep=tmp_path / "work")
    outcome = {r.file: (r.outcome, r.reason) for r in rows}
    assert outcome["a_ok.xml"] == ("rendered", "")
    assert outcome["b_plugin.xml"] == ("plugin", "bsdf 'nosuchbsdf'")
    assert outcome["c_param.xml"] == ("parameter", "shape 'sphere': 'wobble'")
    assert rows[0].placeholders == ("meshes/missing.obj",)
    assert not (folder / "meshes").exists(), "the surveyed folder itself is left untouched"
    text = report(rows)
    assert "1 of 3 rendered" in text and "1  plugin: bsdf 'nosuchbsdf'" in text


def test_placeholders_are_readable_by_our_readers(tmp_path):
    from renderer.shapes.serialized import read_serialized
    from renderer.textures.image_files import read_texture_image

    for name in ("m.obj", "m.ply", "m.serialized", "t.exr", "t.hdr", "t.png", "s.spd"):
        assert make_placeholder(tmp_path / name)
    assert not make_placeholder(tmp_path / "v.vol")
    v, f, _ = read_serialized(tmp_path / "m.serialized", "m.serialized", shape_index=3)
    assert v.shape == (4, 3) and f.shape == (2, 3)
    for name in ("t.exr", "t.hdr", "t.png"):
        assert read_texture_image(tmp_path / name).shape[:2] == (2, 2)

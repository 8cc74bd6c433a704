"""`shapegroup` + `instance` as Mitsuba 3 reads them: a group renders only through its
instances, each instance places a copy by its to_world (mirroring included), and what Mitsuba
refuses inside a group (emitters, nested groups and instances) is refused with a one-line error.
The file `language/instances.xml` is rendered by Mitsuba from the same file (mi.load_file)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import renderer
from renderer.scene.errors import SceneError
from renderer.scene.load_xml import load_string

FOLDER = Path(__file__).parent / "language"

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False

SENSOR = """<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
  <integer name="height" value="4"/><rfilter type="box"/></film></sensor>"""


def scene(body: str) -> str:
    return f'<scene version="3.0.0">{SENSOR}{body}</scene>'


def test_a_group_renders_only_through_its_instances():
    s = renderer.load_file(FOLDER / "instances.xml")
    names = [m.name for m in s.meshes]
    assert names[:4] == ["instance_0.0", "instance_0.1", "instance_1.0", "instance_1.1"]
    assert len(names) == 6                      # + the floor and the lamp, not the group itself
    first, mirrored = s.meshes[0], s.meshes[2]
    np.testing.assert_allclose(first.vertices.mean(0), [-0.8, 0, 0.3], atol=1e-3)
    # the mirrored copy keeps its outward normals (faces re-wound with the normals)
    v, f = mirrored.vertices.astype(np.float64), mirrored.faces
    ng = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    centre = v.mean(0)
    outward = ((v[f].mean(1) - centre) * ng).sum(1)
    assert (outward > 0).all()


@pytest.mark.parametrize("body,message", [
    ('<shape type="shapegroup" id="g"><shape type="sphere"><emitter type="area"/></shape>'
     '</shape>', "a shapegroup cannot hold emitters"),
    ('<shape type="shapegroup" id="g"><shape type="shapegroup"><shape type="sphere"/></shape>'
     '</shape>', "cannot hold a shapegroup"),
    ('<shape type="shapegroup" id="g"><shape type="sphere"/></shape>'
     '<shape type="instance"><shape type="sphere"/></shape>', "exactly one shapegroup"),
    ('<shape type="shapegroup" id="g"><shape type="sphere"/></shape>'
     '<shape type="instance"><ref id="g"/><ref id="g"/></shape>', "exactly one shapegroup"),
    ('<shape type="shapegroup" id="g"/>', "holds no shapes"),
])
def test_what_mitsuba_refuses_in_groups_is_refused(body, message):
    with pytest.raises(SceneError, match=message):
        load_string(scene(body))


@pytest.mark.mitsuba
@pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")
def test_instances_render_like_mitsubas(request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    mi = mt.import_mitsuba("scalar_rgb")
    path = FOLDER / "instances.xml"
    theirs = mt.render_chunks(mi, mi.load_file(str(path)), spp=256, chunks=16, seed=2,
                              progress=False)
    ours = renderer.render(renderer.load_file(path), spp=256, seed=3)
    assert_images_agree(ours.image, ours.variance, theirs.mean, theirs.variance,
                        name="instances", alpha=0.01, request=request)

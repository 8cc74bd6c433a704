"""aov types prim_index and shape_index (`name.I`): the hit triangle's index within its shape
and 1 + the shape's place in Mitsuba's shape list (0 on a miss): the exactly intersected shapes
(sphere, disk, cylinder: one primitive, index 0) first in the file's order, then the meshes
(rectangle and cube are meshes in Mitsuba 3.9)."""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.scene.load_xml import load_string


def grid_obj(path, n=4, z=0.0):
    """An n×n grid of quads in [-1, 1]², two triangles each, in row order (2n² triangles)."""
    lines = [f"v {-1 + 2 * i / n:g} {-1 + 2 * j / n:g} {z:g}"
             for j in range(n + 1) for i in range(n + 1)]
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            lines += [f"f {a} {a + 1} {a + n + 2}", f"f {a} {a + n + 2} {a + n + 1}"]
    path.write_text("\n".join(lines) + "\n")


SCENE = """<scene version="3.0.0">
  <integrator type="aov"><string name="aovs" value="p:prim_index,s:shape_index"/></integrator>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/>
      <rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="16"/></sampler></sensor>
  {shapes}
</scene>"""


def whole(img):
    """Pixels whose samples all agreed (an index is the same over the pixel)."""
    return np.all(img == np.round(img), axis=-1)


def render_in_both(text):
    """(Mitsuba scalar_rgb's image, ours) of the scene XML `text`, 16 spp each."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    theirs = np.array(mi.render(mi.load_string(text), spp=16))
    return theirs, renderer.render(load_string(text), spp=16, seed=0).image


def test_indices_of_two_shapes(tmp_path):
    grid_obj(tmp_path / "grid.obj", z=0.5)
    shapes = ('<shape type="rectangle"><transform name="to_world"><scale value="3"/>'
              '</transform></shape><shape type="obj"><string name="filename" value="grid.obj"/>'
              '</shape>')
    scene = load_string(SCENE.format(shapes=shapes), base_dir=tmp_path)
    result = renderer.render(scene, spp=16, seed=1)
    assert result.channels == ("p.I", "s.I")
    img = result.image
    ok = whole(img)
    prim, shape = img[..., 0][ok], img[..., 1][ok]
    # the rectangle behind (shape 1) has two triangles; the grid in front (shape 2) has 32
    assert set(np.unique(shape)) == {1.0, 2.0}
    assert set(np.unique(prim[shape == 1])) == {0.0, 1.0}
    grid = prim[shape == 2]
    assert grid.min() == 0 and grid.max() == 31 and len(np.unique(grid)) > 20
    # pixel (row 12, column 12) looks just below and right of the centre: x in [0, 0.5] is
    # grid column 2, y in [-0.5, 0] grid row 1 (rows of the image go down, y up), so the
    # quad 1·4 + 2 = 6, triangles 12 and 13
    assert img[12, 12, 1] == 2 and img[12, 12, 0] in (12, 13)


@pytest.mark.mitsuba
def test_indices_are_mitsubas_on_a_mesh_file(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    grid_obj(tmp_path / "grid.obj")
    text = SCENE.format(shapes='<shape type="obj"><string name="filename" value="grid.obj"/>'
                               '</shape>')
    theirs = np.array(mi.render(mi.load_string(text.replace('value="grid.obj"',
                                f'value="{tmp_path / "grid.obj"}"')), spp=16))
    ours = renderer.render(load_string(text, base_dir=tmp_path), spp=16, seed=0).image
    both = whole(theirs) & whole(ours) & (theirs[..., 1] > 0)
    assert both.sum() > 100
    np.testing.assert_array_equal(ours[both], theirs[both])


EXACT_FIRST = ('<shape type="rectangle"><transform name="to_world"><scale value="3"/>'
               '<translate z="-0.5"/></transform></shape>'
               '<shape type="cylinder"><point name="p0" x="0.1" y="-0.6" z="0"/>'
               '<point name="p1" x="1.1" y="-0.6" z="0"/><float name="radius" value="0.25"/>'
               '</shape>'
               '<shape type="sphere"><point name="center" x="-0.6" y="0.5" z="0"/>'
               '<float name="radius" value="0.4"/></shape>'
               '<shape type="disk"><transform name="to_world"><scale value="0.35"/>'
               '<translate x="0.5" y="0.6" z="0.2"/></transform></shape>')


def test_exactly_intersected_shapes_come_before_the_meshes():
    scene = load_string(SCENE.format(shapes=EXACT_FIRST))
    img = renderer.render(scene, spp=16, seed=2).image
    ok = whole(img)
    # cylinder, sphere, disk as written, then the rectangle written first
    assert set(np.unique(img[..., 1][ok])) == {1.0, 2.0, 3.0, 4.0}
    assert (img[16, 16, 1], img[7, 6, 1], img[6, 16, 1], img[20, 3, 1]) == (1, 2, 3, 4)
    assert set(np.unique(img[..., 0][ok & (img[..., 1] < 4)])) == {0.0}
    assert set(np.unique(img[..., 0][ok & (img[..., 1] == 4)])) == {0.0, 1.0}


@pytest.mark.mitsuba
def test_shape_order_and_rectangle_triangles_are_mitsubas():
    theirs, ours = render_in_both(SCENE.format(shapes=EXACT_FIRST))
    both = whole(theirs) & whole(ours) & (theirs[..., 1] > 0) & (ours[..., 1] > 0)
    assert both.sum() > 300
    assert set(np.unique(theirs[..., 1][both])) == {1.0, 2.0, 3.0, 4.0}
    np.testing.assert_array_equal(ours[both], theirs[both])


@pytest.mark.mitsuba
def test_a_cubes_triangles_are_numbered_as_mitsubas():
    """Our cube is Mitsuba's layout (face order and diagonals), so prim_index agrees."""
    text = SCENE.format(shapes='<shape type="cube"><transform name="to_world">'
                               '<rotate x="1" y="1" z="0.3" angle="37"/><scale value="0.6"/>'
                               '</transform></shape>').replace('x="1" y="1" z="0.3"',
                                                               'value="0.6917, 0.6917, 0.2075"')
    theirs, ours = render_in_both(text)
    both = whole(theirs) & whole(ours) & (theirs[..., 1] > 0)
    assert both.sum() > 60 and len(np.unique(theirs[..., 0][both])) >= 4
    np.testing.assert_array_equal(ours[both], theirs[both])


INSTANCES = ('<shape type="rectangle"><transform name="to_world"><scale value="3"/>'
             '<translate z="-0.5"/></transform></shape>'
             '<shape type="shapegroup" id="group">'
             '<shape type="sphere"><float name="radius" value="0.3"/></shape>'
             '<shape type="cube"><transform name="to_world"><scale value="0.2"/>'
             '<translate y="0.6"/></transform></shape></shape>'
             '<shape type="instance"><ref id="group"/><transform name="to_world">'
             '<translate x="-0.6"/></transform></shape>'
             '<shape type="disk"><transform name="to_world"><scale value="0.3"/>'
             '<translate x="0.1" y="-0.6" z="0.2"/></transform></shape>'
             '<shape type="instance"><ref id="group"/><transform name="to_world">'
             '<translate x="0.6"/></transform></shape>')


@pytest.mark.mitsuba
def test_an_instance_is_one_shape_and_keeps_its_groups_primitives_as_mitsuba():
    """Mitsuba lists each instance as one shape among the exactly intersected ones (file order:
    instance, disk, instance, then the floor) and gives the group shape's own prim_index."""
    theirs, ours = render_in_both(SCENE.format(shapes=INSTANCES))
    both = whole(theirs) & whole(ours) & (theirs[..., 1] > 0) & (ours[..., 1] > 0)
    assert set(np.unique(theirs[..., 1][both])) == {1.0, 2.0, 3.0, 4.0}
    assert len(np.unique(theirs[..., 0][both & (theirs[..., 1] == 1)])) >= 3
    np.testing.assert_array_equal(ours[both], theirs[both])

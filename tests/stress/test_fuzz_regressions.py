"""The cases the loader fuzzing found, kept as plain tests so that they fail at once if the
fixes go (each was a traceback or a NaN sample before its fix)."""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.stress.cases import furnace_dict
from renderer.stress.scenes import diffuse, rgb, sensor
from stress.fuzzing import judge

pytestmark = pytest.mark.stress


@pytest.mark.parametrize("where", ["top", "sampler"])
def test_a_type_that_is_an_array_is_a_scene_error(where):
    d = furnace_dict(res=4, spp=1)
    if where == "top":
        d["type"] = np.full(3, np.nan)
    else:
        del d["sensor"]["fov"]
        d["sensor"]["sampler"]["type"] = np.full(3, np.nan)
    with pytest.raises(renderer.SceneError, match="'type' must be a plugin name"):
        renderer.load_dict(d)


def test_an_array_in_a_message_stays_on_one_line():
    d = furnace_dict(res=4, spp=1)
    d["sensor"]["fov"] = np.zeros((4, 4))
    assert judge("regression", lambda: renderer.load_dict(d)) == "SceneError"


def test_adjacent_faces_far_from_the_origin_give_no_nan(tmp_path):
    """A tetrahedron with vertices 10⁶–10⁷ from the origin: a ray leaving one face can meet the
    next at a distance that rounds to 0, where the light's solid-angle density was 0/0."""
    v = [[0, 2610883.0, 0], [1, 0, 0], [0, 1e-320, 0], [19388099.0, 0, 1]]
    f = [[1, 3, 2], [1, 2, 4], [1, 4, 3], [2, 3, 4]]
    lines = [f"v {' '.join(repr(float(x)) for x in r)}" for r in v]
    lines += [f"f {' '.join(map(str, r))}" for r in f]
    (tmp_path / "m.obj").write_text("\n".join(lines))
    d = {"type": "scene", "sensor": sensor([0.3, 0.3, 3], [0.3, 0.3, 0], [0, 1, 0], 40, 8, 1),
         "mesh": {"type": "obj", "filename": str(tmp_path / "m.obj"), "bsdf": diffuse(0.5),
                  "emitter": {"type": "area", "radiance": rgb(1.0)}},
         "sky": {"type": "constant", "radiance": rgb(1.0)}}
    scene = renderer.load_dict(d)
    for name in ("path_nee", "path"):
        result = renderer.render(scene, spp=1, seed=0, integrator=name, threads=1)
        assert result.stats["non_finite_samples"] == 0, name


def test_an_unknown_roulette_rule_is_refused_before_rendering():
    from renderer.integrators import make_integrator

    with pytest.raises(ValueError, match="unknown Russian roulette rule"):
        make_integrator("path", rr="sometimes")


@pytest.mark.parametrize("value", [2.0, 4.0, [0.5, 1.2, 0.5], {"type": "rgb", "value": [1.0001, 0, 0]}])
def test_a_reflectance_above_one_is_a_scene_error(value):
    """Found by the dict fuzzer: a diffuse reflectance of 2.0 (then 4.0) in the closed furnace
    gains energy at every bounce and its long paths overflowed float32 to Inf. Mitsuba refuses
    an rgb reflectance above 1 ("Invalid RGB reflectance value") and accepts the float; both are
    refused here, naming the key."""
    d = furnace_dict(res=4, spp=1)
    d["box"]["bsdf"]["reflectance"] = value
    with pytest.raises(renderer.SceneError, match="'reflectance' is a reflectance and must lie in"):
        renderer.load_dict(d)
    assert judge("regression", lambda: renderer.load_dict(d)) == "SceneError"


@pytest.mark.parametrize("bsdf", [
    {"type": "plastic", "diffuse_reflectance": 1.5},
    {"type": "dielectric", "specular_transmittance": [1, 2, 1]},
    {"type": "conductor", "specular_reflectance": 1.1},
    {"type": "mask", "opacity": 3.0, "bsdf": {"type": "diffuse"}},
    {"type": "diffuse", "reflectance": {"type": "checkerboard", "color0": 1.5}},
])
def test_every_reflectance_key_is_bounded(bsdf):
    d = furnace_dict(res=4, spp=1)
    d["box"]["bsdf"] = bsdf
    with pytest.raises(renderer.SceneError, match="is a reflectance and must lie in"):
        renderer.load_dict(d)


def test_a_reflectance_of_exactly_one_renders_finite():
    d = furnace_dict(res=4, spp=1)
    d["box"]["bsdf"]["reflectance"] = 1.0
    d["integrator"] = {"type": "path", "max_depth": 64}
    assert judge("regression", lambda: renderer.load_dict(d)) == "rendered"


@pytest.mark.parametrize("header_type", ["count double", "coordinate empty"])
def test_a_ply_header_trimesh_cannot_parse_is_a_scene_error(tmp_path, header_type):
    """Found by the PLY fuzzer: a binary PLY whose list count is a double (numpy's dtype parser
    raised SyntaxError inside trimesh) or whose vertex property has no type (UnboundLocalError)."""
    count, coord = ("double", "float") if header_type == "count double" else ("uchar", "")
    header = ["ply", "format binary_little_endian 1.0", "element vertex 3",
              f"property {coord} x", f"property {coord} y", f"property {coord} z",
              "element face 1", f"property list {count} int vertex_indices", "end_header"]
    body = np.zeros(9, "<f4").tobytes() + np.asarray([3.0]).tobytes() + np.arange(3, dtype="<i4").tobytes()
    path = tmp_path / "mesh.ply"
    path.write_bytes(("\n".join(header) + "\n").encode() + body)
    d = furnace_dict(res=4, spp=1)
    d["mesh"] = {"type": "ply", "filename": str(path)}
    with pytest.raises(renderer.SceneError, match="cannot parse ply file"):
        renderer.load_dict(d)

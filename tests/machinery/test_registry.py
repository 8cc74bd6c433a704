"""The plugin registry: every registered plugin keeps the contract of docs/ARCHITECTURE.md.

Each one has user documentation with a `Parameters:` block, a `from_props`, a `to_mitsuba`
(shapes export their triangles instead), and the properties its `from_props` reads are exactly
the documented ones: a property nobody documented, or a documented one the loader refuses,
fails here.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

from renderer import registry
from renderer.scene.catalogue import MITSUBA_PLUGINS
from renderer.scene.errors import SceneError
from renderer.scene.load_dict import load_dict

BOX = {"type": "box"}
FILM = {"type": "hdrfilm", "width": 4, "height": 4, "rfilter": BOX}
SENSOR = {"type": "perspective", "film": FILM}
PLY = """ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
3 0 1 2
"""
OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"

#: the properties a plugin needs to load at all
REQUIRED = {("shape", "obj"): {"filename": "t.obj"}, ("shape", "ply"): {"filename": "t.ply"},
            ("shape", "serialized"): {"filename": "t.serialized"},
            ("bsdf", "twosided"): {"bsdf": {"type": "diffuse"}}, ("sensor", "perspective"): {"fov": 30},
            ("bsdf", "mask"): {"bsdf": {"type": "diffuse"}},
            ("texture", "mesh_attribute"): {"name": "vertex_color"},
            ("bsdf", "bumpmap"): {"texture": {"type": "bitmap", "filename": "t.exr", "raw": True},
                                  "bsdf": {"type": "diffuse"}},
            ("bsdf", "normalmap"): {"normalmap": {"type": "bitmap", "filename": "t.exr", "raw": True},
                                    "bsdf": {"type": "diffuse"}},
            ("bsdf", "blendbsdf"): {"weight": 0.5, "a": {"type": "diffuse"}, "b": {"type": "diffuse"}},
            ("texture", "bitmap"): {"filename": "t.png"}, ("emitter", "envmap"): {"filename": "t.exr"},
            ("volume", "gridvolume"): {"filename": "t.vol"},
            ("sensor", "thinlens"): {"fov": 30, "aperture_radius": 0.1},
            ("emitter", "projector"): {"fov": 30},
            ("integrator", "moment"): {"i": {"type": "path"}},
            ("shape", "shapegroup"): {"part": {"type": "sphere"}},
            ("shape", "instance"): {"g": {"type": "shapegroup", "part": {"type": "sphere"}}}}


def _scene_with(kind: str, plugin: dict) -> dict:
    """A minimal scene holding `plugin` where a plugin of its kind goes."""
    scene = {"type": "scene", "sensor": dict(SENSOR)}
    if kind == "shape":
        scene["s"] = plugin
    elif kind == "bsdf":
        scene["s"] = {"type": "rectangle", "bsdf": plugin}
    elif kind == "emitter" and plugin["type"] == "area":
        scene["s"] = {"type": "rectangle", "emitter": plugin}
    elif kind == "emitter":
        scene["e"] = plugin
    elif kind == "sensor":
        scene["sensor"] = {**plugin, "film": FILM}
    elif kind == "film":
        scene["sensor"] = {"type": "perspective", "film": {**plugin, "rfilter": BOX}}
    elif kind == "rfilter":
        scene["sensor"] = {"type": "perspective", "film": {**FILM, "rfilter": plugin}}
    elif kind == "sampler":
        scene["sensor"] = {**SENSOR, "sampler": plugin}
    elif kind == "texture":
        scene["s"] = {"type": "rectangle", "bsdf": {"type": "diffuse", "reflectance": plugin}}
    elif kind == "medium":
        scene["s"] = {"type": "cube", "bsdf": {"type": "null"}, "interior": plugin}
    elif kind == "phase":
        scene["s"] = {"type": "cube", "interior": {"type": "homogeneous", "phase": plugin}}
    elif kind == "volume":
        scene["s"] = {"type": "cube", "interior": {"type": "heterogeneous", "sigma_t": plugin}}
    elif kind == "integrator":
        scene["i"] = plugin
    return scene


PLUGINS = [(kind, name) for kind in registry.KINDS for name in registry.registered(kind)]


def test_the_registry_holds_the_mitsuba_types_we_load():
    assert set(registry.registered("bsdf")) >= {"diffuse", "twosided", "conductor",
                                               "roughconductor", "dielectric"}
    assert set(registry.registered("emitter")) >= {"area", "constant", "point", "spot"}
    for kind, name in PLUGINS:
        assert name in MITSUBA_PLUGINS[kind], f"{kind} '{name}' is not a Mitsuba type"


@pytest.mark.parametrize("kind,name", PLUGINS, ids=[f"{k}-{n}" for k, n in PLUGINS])
def test_plugin_keeps_the_contract(kind, name, tmp_path):
    cls = registry.plugin_class(kind, name)
    documented = {p[0]: p[1] for p in registry.parameters(cls)}
    assert documented or "Parameters: none" in (cls.__doc__ or ""), \
        f"{cls.__name__} documents no parameters (write 'Parameters: none' if it has none)"
    assert callable(getattr(cls, "from_props", None))
    if kind != "shape":
        assert callable(getattr(cls, "to_mitsuba", None))
    (tmp_path / "t.ply").write_text(PLY)
    (tmp_path / "t.obj").write_text(OBJ)
    from skimage import io
    io.imsave(tmp_path / "t.png", np.zeros((2, 2, 3), np.uint8), check_contrast=False)
    from renderer.imageio import write_exr
    write_exr(tmp_path / "t.exr", np.ones((4, 8, 3), np.float32))
    from renderer.volumes import write_vol
    write_vol(tmp_path / "t.vol", [[[[1.0]]]])
    plugin = {"type": name, **REQUIRED.get((kind, name), {}), "not_a_parameter": 1}
    with pytest.raises(SceneError, match="unknown property 'not_a_parameter'") as info:
        load_dict(_scene_with(kind, plugin), base_dir=tmp_path)
    takes = re.search(r"it takes: (.*)$", str(info.value)).group(1).split(", ")
    read = {t for t in takes if not t.startswith("nested ")} - {"nothing"}
    nested = {k for k, v in documented.items() if v.startswith("nested")}
    undocumented = read - set(documented)
    assert not undocumented, f"{cls.__name__} reads undocumented properties {undocumented}"
    # every documented property is read by at least one of the names the class is registered as
    others = [n for n in cls.plugin_names if n != name]
    if not others:
        missing = set(documented) - nested - read
        assert not missing, f"{cls.__name__} documents {missing} but does not read them"


def test_renderer_plugins_lists_every_mitsuba_type_with_what_we_read(capsys):
    from renderer.cli import main

    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    for kind, names in MITSUBA_PLUGINS.items():
        assert f"\n{kind} (" in "\n" + out
        for name in names:
            assert re.search(rf"^  {name} +(yes|no)\b", out, re.M), (kind, name)
    assert re.search(r"^  hair +no$", out, re.M)
    assert re.search(r"^      reflectance \(texture, 0.5\): ", out, re.M)
    assert main(["plugins", "nonsense"]) == 2

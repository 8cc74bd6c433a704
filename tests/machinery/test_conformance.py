"""Conformance over the registries: every registered plugin, in a small scene, loaded from XML and
from a dict, exported to Mitsuba, rendered by both, and the image test.

For each example the dict is also written as Mitsuba XML (`to_xml` below) and loaded by our XML
loader: both loaders must produce the same scene (the same Mitsuba export). Then Mitsuba renders
the export (16 chunks, so its variance is known) and we render the scene; the per-pixel image
test at α = 0.01, Šidák-corrected over the examples, must not reject. Run with `-m slow`; the
p-values are printed (`-s`) for the table in the notes.
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer import registry
from renderer.scene.catalogue import kind_of_type
from renderer.scene.load_dict import load_dict
from renderer.scene.load_xml import load_string
from renderer.scene.transform import look_at
from renderer.verify import sidak

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False

pytestmark = [pytest.mark.slow, pytest.mark.mitsuba,
              pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")]

RES = 16
SPP = 256


def rgb(*v):
    return {"type": "rgb", "value": list(v) if len(v) == 3 else [v[0]] * 3}


def sensor(kind="perspective"):
    s = {"type": kind, "to_world": look_at([0, -3.2, 1.6], [0, 0, 0.3], [0, 0, 1]),
         "film": {"type": "hdrfilm", "width": RES, "height": RES, "rfilter": {"type": "box"}},
         "sampler": {"type": "independent", "sample_count": SPP}}
    if kind == "perspective":
        s["fov"] = 45.0
    return s


def scene(*objects, sensor_kind="perspective", lights=True, sky=True):
    d = {"type": "scene", "integrator": {"type": "path", "max_depth": 4},
         "sensor": sensor(sensor_kind),
         "floor": {"type": "rectangle", "to_world": np.diag([3.0, 3.0, 1.0, 1.0]),
                   "bsdf": {"type": "diffuse", "reflectance": rgb(0.5)}}}
    if lights and sky:
        d["sky"] = {"type": "constant", "radiance": rgb(0.4)}
    if lights:
        d["lamp"] = {"type": "rectangle", "to_world": look_at([0.8, -0.5, 2.5], [0, 0, 0],
                                                              [0, 0, 1]) @ np.diag([0.3] * 3 + [1]),
                     "emitter": {"type": "area", "radiance": rgb(6.0)}}
    for i, obj in enumerate(objects):
        d[f"object_{i}"] = obj
    return d


def on_sphere(bsdf):
    return {"type": "sphere", "center": [0, 0, 0.6], "radius": 0.6, "bsdf": bsdf}


EXAMPLES = {
    ("bsdf", "diffuse"): scene(on_sphere({"type": "diffuse", "reflectance": rgb(0.2, 0.5, 0.8)})),
    ("bsdf", "twosided"): scene({"type": "rectangle", "to_world": look_at([0, 0, 0.6], [0, -1, 0.2],
                                                                         [0, 0, 1]) @ np.diag([0.6] * 3 + [1]),
                                 "flip_normals": True,
                                 "bsdf": {"type": "twosided",
                                          "bsdf": {"type": "diffuse", "reflectance": rgb(0.7)}}}),
    # no sky here: a mirror reflecting a constant sky has pixels with a spread of about 1e-5 of
    # their value, which the image test takes for noise-free and then compares exactly
    ("bsdf", "conductor"): scene(on_sphere({"type": "conductor", "eta": rgb(0.2, 0.9, 1.1),
                                            "k": rgb(3.9, 2.4, 2.2)}), sky=False),
    ("bsdf", "roughconductor"): scene(on_sphere({"type": "roughconductor", "distribution": "ggx",
                                                 "alpha": 0.3})),
    ("bsdf", "dielectric"): scene(on_sphere({"type": "dielectric", "int_ior": 1.5})),
    ("emitter", "area"): scene(),
    ("emitter", "constant"): scene(on_sphere({"type": "diffuse"})),
    ("emitter", "point"): scene(on_sphere({"type": "diffuse"}),
                                {"type": "point", "position": [1, -1, 2], "intensity": rgb(4.0)},
                                lights=False),
    ("emitter", "spot"): scene(on_sphere({"type": "diffuse"}),
                               {"type": "spot", "to_world": look_at([0.5, -1, 2.5], [0, 0, 0],
                                                                    [0, 0, 1]),
                                "intensity": rgb(20.0), "cutoff_angle": 30.0}, lights=False),
    ("emitter", "directional"): scene(on_sphere({"type": "diffuse"}),
                                      {"type": "directional", "direction": [-0.4, 0.5, -1],
                                       "irradiance": rgb(2.0)}, lights=False),
    ("shape", "rectangle"): scene(),
    ("shape", "cube"): scene({"type": "cube", "to_world": np.diag([0.4, 0.4, 0.4, 1.0]) +
                              np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.4], [0, 0, 0, 0]])}),
    ("shape", "disk"): scene({"type": "disk", "to_world": look_at([0, 0, 0.7], [0, -1, 0.9],
                                                                 [0, 0, 1]) @ np.diag([0.6] * 3 + [1])}),
    ("shape", "sphere"): scene(on_sphere({"type": "diffuse", "reflectance": rgb(0.6)})),
    ("shape", "cylinder"): scene({"type": "cylinder", "p0": [0, 0, 0], "p1": [0, 0.2, 1.0],
                                  "radius": 0.4}),
    ("sensor", "perspective"): scene(on_sphere({"type": "diffuse"})),
    ("sensor", "orthographic"): scene(on_sphere({"type": "diffuse"}), sensor_kind="orthographic"),
}
NAMES = [f"{k}-{n}" for k, n in EXAMPLES]
ALPHA = sidak(0.01, len(EXAMPLES))


def _value_xml(key, value) -> str:
    if isinstance(value, dict) and value.get("type") == "rgb":
        return f'<rgb name="{key}" value="{", ".join(map(repr, value["value"]))}"/>'
    if isinstance(value, bool):
        return f'<boolean name="{key}" value="{str(value).lower()}"/>'
    if isinstance(value, int):
        return f'<integer name="{key}" value="{value}"/>'
    if isinstance(value, float):
        return f'<float name="{key}" value="{value!r}"/>'
    if isinstance(value, str):
        return f'<string name="{key}" value="{value}"/>'
    a = np.asarray(value, float)
    if a.shape == (4, 4):
        return (f'<transform name="{key}"><matrix value="'
                f'{" ".join(repr(float(x)) for x in a.reshape(-1))}"/></transform>')
    return f'<vector name="{key}" value="{", ".join(repr(float(x)) for x in a)}"/>'


def to_xml(d: dict, tag: str = "scene", name: str | None = None) -> str:
    """A scene dict as the Mitsuba XML a user would write for it."""
    attrs = ' version="3.0.0"' if tag == "scene" else f' type="{d["type"]}"'
    inner = []
    for key, value in d.items():
        if key == "type":
            continue
        if isinstance(value, dict) and value.get("type") not in ("rgb", None):
            inner.append(to_xml(value, kind_of_type(value["type"]), key))
        else:
            inner.append(_value_xml(key, value))
    return f"<{tag}{attrs}>{''.join(inner)}</{tag}>"


def test_every_registered_bsdf_emitter_shape_and_sensor_has_an_example():
    for kind in ("bsdf", "emitter", "shape", "sensor"):
        missing = set(registry.registered(kind)) - {n for k, n in EXAMPLES if k == kind}
        # file meshes are covered by the loader tests against Mitsuba
        assert missing <= {"obj", "ply", "serialized"}, f"no conformance example for {kind} {missing}"


@pytest.mark.parametrize("key", list(EXAMPLES), ids=NAMES)
def test_plugin_conforms_to_mitsuba(key, tmp_path, request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    d = EXAMPLES[key]
    ours = load_dict(d)
    from_xml = load_string(to_xml(d))
    mi = mt.import_mitsuba("scalar_rgb")
    exported = mt.scene_to_mitsuba(ours, tmp_path / "a", spp=SPP)
    again = mt.scene_to_mitsuba(from_xml, tmp_path / "b", spp=SPP)
    assert repr(_plain(exported)) == repr(_plain(again)), "the XML and the dict loaded differently"
    theirs = mt.render_chunks(mi, mi.load_dict(exported), spp=SPP, chunks=16, seed=7,
                              progress=False)
    result = renderer.render(ours, spp=SPP, seed=8)
    verdict = assert_images_agree(result.image, result.variance, theirs.mean, theirs.variance,
                                  name=request.node.name, alpha=ALPHA, request=request)
    print(f"\nconformance {key[0]} {key[1]}: scalar_rgb, p = {_p_value(verdict)}")


def _plain(d):
    """The export with file paths and Mitsuba transforms made comparable."""
    if isinstance(d, dict):
        return {k: _plain(v) for k, v in d.items() if k != "filename"}
    if hasattr(d, "matrix"):
        return np.round(np.array(d.matrix), 6).tolist()
    return d


def _p_value(verdict) -> str:
    p = getattr(verdict, "p_value", None)
    return f"{p:.3g}" if p is not None else str(verdict)

"""Conformance over the registries: every registered plugin, in a small scene, loaded from XML and
from a dict, exported to Mitsuba, rendered by both, and the image test.

For each example the dict is also written as Mitsuba XML (`to_xml` below) and loaded by our XML
loader: both loaders must produce the same scene (the same Mitsuba export). Then Mitsuba renders
the export (16 chunks, so its variance is known) and we render the scene; the per-pixel image
test at α = 0.01, Šidák-corrected over the examples, must not reject, on every channel the
integrator writes (colour, AOVs, moments; Mitsuba's channel names). Every registered plugin of
every kind must have an example here (a plugin registered without one fails
`test_every_registered_plugin_has_an_example`). A few examples (FAST) run in the default run;
`-m slow` runs all of them; the p-values are printed (`-s`) for the table in the notes.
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
from renderer.verify.metrics import float32_terms, image_z_test

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False

needs_mitsuba = [pytest.mark.mitsuba,
                 pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")]

RES = 16
SPP = 256
#: Mitsuba renders each example as CHUNKS renders of SPP / CHUNKS samples
CHUNKS = 16


def rgb(*v):
    return {"type": "rgb", "value": list(v) if len(v) == 3 else [v[0]] * 3}


def sensor(kind="perspective"):
    s = {"type": kind, "to_world": look_at([0, -3.2, 1.6], [0, 0, 0.3], [0, 0, 1]),
         "film": {"type": "hdrfilm", "width": RES, "height": RES, "rfilter": {"type": "box"}},
         "sampler": {"type": "independent", "sample_count": SPP}}
    if kind in ("perspective", "thinlens"):
        s["fov"] = 45.0
    if kind == "thinlens":
        s.update(aperture_radius=0.08, focus_distance=3.0)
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
    ("emitter", "projector"): scene(on_sphere({"type": "diffuse"}),
                                    {"type": "projector", "scale": 3.0, "fov": 40.0,
                                     "irradiance": {"type": "bitmap", "filename": "checks.png"},
                                     "to_world": look_at([0.6, -1.5, 2.2], [0, 0, 0.3], [0, 0, 1])},
                                    lights=False),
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


def in_box(medium, integrator="volpath"):
    """A null-bounded cube holding `medium`, rendered by a volumetric path tracer."""
    d = scene({"type": "cube", "to_world": np.diag([0.5, 0.5, 0.5, 1.0]) +
               np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.5], [0, 0, 0, 0]]),
               "bsdf": {"type": "null"}, "interior": medium})
    d["integrator"] = {"type": integrator, "max_depth": 6}
    return d


def with_integrator(integrator, d=None):
    d = d or scene(on_sphere({"type": "roughconductor", "alpha": 0.2}))
    d["integrator"] = integrator
    return d


def with_film(film=None, sampler=None, d=None):
    d = d or scene(on_sphere({"type": "diffuse", "reflectance": rgb(0.3, 0.6, 0.2)}))
    if film:
        d["sensor"]["film"].update(film)
    if sampler:
        d["sensor"]["sampler"] = {**sampler, "sample_count": SPP}
    return d


def mesh_file(kind):
    return scene({"type": kind, "filename": f"tetra.{kind}",
                  "to_world": np.diag([0.8, 0.8, 0.8, 1.0]),
                  "bsdf": {"type": "diffuse", "reflectance": rgb(0.7, 0.4, 0.2)}})


def instanced(to_world=None):
    """A shapegroup (named `group`) and one instance of it."""
    d = scene()
    d["group"] = {"type": "shapegroup",
                  "part": {"type": "sphere", "center": [0, 0, 0.3], "radius": 0.3,
                           "bsdf": {"type": "diffuse", "reflectance": rgb(0.8, 0.3, 0.2)}}}
    d["copy"] = {"type": "instance", "shapegroup": {"type": "ref", "id": "group"}}
    if to_world is not None:
        d["copy"]["to_world"] = to_world
    return d

EXAMPLES.update({
    ("bsdf", "plastic"): scene(on_sphere({"type": "plastic",
                                          "diffuse_reflectance": rgb(0.2, 0.4, 0.7)})),
    ("bsdf", "roughplastic"): scene(on_sphere({"type": "roughplastic", "alpha": 0.2})),
    ("bsdf", "roughdielectric"): scene(on_sphere({"type": "roughdielectric", "alpha": 0.2})),
    ("bsdf", "thindielectric"): scene(on_sphere({"type": "thindielectric"})),
    ("bsdf", "principled"): scene(on_sphere({"type": "principled", "base_color": rgb(0.8, 0.3, 0.2),
                                             "metallic": 0.4, "roughness": 0.3, "clearcoat": 0.5,
                                             "spec_trans": 0.3, "sheen": 0.4})),
    ("bsdf", "principledthin"): scene(on_sphere({"type": "principledthin", "base_color": rgb(0.3, 0.7, 0.2),
                                                 "roughness": 0.4, "spec_trans": 0.4,
                                                 "diff_trans": 0.8, "eta": 1.33})),
    ("bsdf", "blendbsdf"): scene(on_sphere({"type": "blendbsdf", "weight": 0.3,
                                            "a": {"type": "diffuse"},
                                            "b": {"type": "roughconductor", "alpha": 0.2}})),
    ("bsdf", "mask"): scene(on_sphere({"type": "mask", "opacity": 0.6,
                                       "bsdf": {"type": "diffuse"}})),
    ("bsdf", "null"): in_box({"type": "homogeneous", "sigma_t": 1.0, "albedo": rgb(0.8)}),
    ("emitter", "envmap"): scene(on_sphere({"type": "diffuse"}),
                                 {"type": "envmap", "filename": "sky.exr", "scale": 0.8},
                                 lights=False),
    ("sensor", "thinlens"): with_film(d=scene(on_sphere({"type": "diffuse"}),
                                              sensor_kind="thinlens")),
    ("shape", "obj"): mesh_file("obj"),
    ("shape", "ply"): mesh_file("ply"),
    ("shape", "serialized"): mesh_file("serialized"),
    ("shape", "shapegroup"): instanced(),
    ("shape", "instance"): instanced(np.diag([-1.2, 1.0, 1.5, 1.0])),
    ("film", "hdrfilm"): with_film({"width": 20, "crop_offset_x": 2, "crop_width": 16}),
    ("rfilter", "box"): with_film({"rfilter": {"type": "box"}}),
    ("rfilter", "tent"): with_film({"rfilter": {"type": "tent"}}),
    ("rfilter", "gaussian"): with_film({"rfilter": {"type": "gaussian"}}),
    ("sampler", "independent"): with_film(sampler={"type": "independent"}),
    ("sampler", "stratified"): with_film(sampler={"type": "stratified"}),
    ("sampler", "multijitter"): with_film(sampler={"type": "multijitter"}),
    ("sampler", "orthogonal"): with_film(sampler={"type": "orthogonal"}),
    ("sampler", "ldsampler"): with_film(sampler={"type": "ldsampler"}),
    ("integrator", "path"): with_integrator({"type": "path", "max_depth": 3}),
    ("integrator", "direct"): with_integrator({"type": "direct", "emitter_samples": 2}),
    ("integrator", "depth"): with_integrator({"type": "depth"}),
    # exact shapes for the AOVs: a tessellated sphere's normals and depths are not Mitsuba's
    ("integrator", "aov"): with_integrator({"type": "aov", "aovs": "nn:sh_normal,dd:depth,"
                                                                   "al:albedo,pp:position"},
                                           scene({"type": "cube", "to_world": np.diag(
                                               [0.4, 0.4, 0.4, 1.0]) + np.array(
                                               [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.4],
                                                [0, 0, 0, 0]]),
                                               "bsdf": {"type": "diffuse",
                                                        "reflectance": rgb(0.7, 0.3, 0.2)}})),
    ("integrator", "moment"): with_integrator({"type": "moment",
                                               "p": {"type": "path", "max_depth": 3}}),
    ("integrator", "ptracer"): with_integrator({"type": "ptracer", "max_depth": 4},
                                               scene(on_sphere({"type": "roughconductor",
                                                                "alpha": 0.3}), sky=False)),
    ("integrator", "volpath"): in_box({"type": "homogeneous", "sigma_t": 0.8}),
    ("integrator", "volpathmis"): in_box({"type": "homogeneous", "sigma_t": 0.8}, "volpathmis"),
    ("texture", "bitmap"): scene({"type": "rectangle", "to_world": look_at(
        [0, 0, 0.7], [0, -1, 0.9], [0, 0, 1]) @ np.diag([0.6] * 3 + [1]),
        "bsdf": {"type": "diffuse", "reflectance": {"type": "bitmap",
                                                    "filename": "checks.png"}}}),
    ("texture", "checkerboard"): scene(on_sphere({"type": "diffuse", "reflectance": {
        "type": "checkerboard", "color0": rgb(0.8, 0.2, 0.1), "color1": rgb(0.1, 0.3, 0.7)}})),
    ("texture", "mesh_attribute"): scene({"type": "ply", "filename": "tetra_colours.ply",
                                          "to_world": np.diag([0.8, 0.8, 0.8, 1.0]),
                                          "bsdf": {"type": "diffuse", "reflectance": {
                                              "type": "mesh_attribute", "name": "face_col_color"}}}),
    ("bsdf", "bumpmap"): scene(on_sphere({"type": "bumpmap", "scale": 0.3,
                                          "height": {"type": "bitmap", "filename": "checks.png",
                                                     "raw": True},
                                          "bsdf": {"type": "roughconductor", "alpha": 0.2}})),
    ("bsdf", "normalmap"): scene(on_sphere({"type": "normalmap",
                                            "normalmap": {"type": "bitmap", "raw": True,
                                                          "filename": "normals.exr"},
                                            "bsdf": {"type": "diffuse"}})),
    ("medium", "homogeneous"): in_box({"type": "homogeneous", "sigma_t": 1.5,
                                       "albedo": rgb(0.9, 0.6, 0.3)}),
    ("medium", "heterogeneous"): in_box({"type": "heterogeneous",
                                         "sigma_t": {"type": "gridvolume",
                                                     "filename": "density.vol"},
                                         "scale": 2.0}),
    ("phase", "isotropic"): in_box({"type": "homogeneous", "sigma_t": 1.0,
                                    "phase": {"type": "isotropic"}}),
    ("phase", "rayleigh"): in_box({"type": "homogeneous", "sigma_t": 1.0,
                                   "phase": {"type": "rayleigh"}}),
    ("phase", "hg"): in_box({"type": "homogeneous", "sigma_t": 1.0,
                             "phase": {"type": "hg", "g": 0.6}}),
    ("volume", "constvolume"): in_box({"type": "heterogeneous",
                                       "sigma_t": {"type": "constvolume", "value": 1.2}}),
    ("volume", "gridvolume"): in_box({"type": "heterogeneous",
                                      "sigma_t": {"type": "gridvolume",
                                                  "filename": "density.vol"}}),
})
NAMES = [f"{k}-{n}" for k, n in EXAMPLES]
ALPHA = sidak(0.01, len(EXAMPLES))
#: the examples the default run renders (one per family of the loader's work)
FAST = {("integrator", "moment"), ("shape", "instance"), ("bsdf", "diffuse"),
        ("film", "hdrfilm")}


def write_files(folder):
    """The files the examples name: a tetrahedron as obj/ply/serialized, a texture, a sky and
    a density grid."""
    from skimage import io

    from renderer.imageio import write_exr
    from renderer.volumes import write_vol

    from renderer.shapes.serialized import write_serialized

    v = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0, 0.5, 0], [0, 0, 0.9]])
    f = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]])
    (folder / "tetra.obj").write_text("".join(f"v {a} {b} {c}\n" for a, b, c in v) +
                                      "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f))
    (folder / "tetra.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
        "end_header\n" + "".join(f"{a} {b} {c}\n" for a, b, c in v) +
        "".join(f"3 {a} {b} {c}\n" for a, b, c in f))
    write_serialized(folder / "tetra.serialized", [(v, f, None)])
    colours = np.array([[0.8, 0.2, 0.1], [0.1, 0.7, 0.2], [0.2, 0.3, 0.9], [0.6, 0.6, 0.1]])
    (folder / "tetra_colours.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
        "property float col_r\nproperty float col_g\nproperty float col_b\nend_header\n" +
        "".join(f"{a} {b} {c}\n" for a, b, c in v) +
        "".join(f"3 {a} {b} {c} {r} {g} {b_}\n" for (a, b, c), (r, g, b_) in zip(f, colours)))
    tilt = np.stack(np.meshgrid(np.linspace(-0.4, 0.4, 16), np.linspace(-0.3, 0.3, 8)), -1)
    normals = np.concatenate([tilt, np.ones((8, 16, 1))], -1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    write_exr(folder / "normals.exr", ((normals + 1) / 2).astype(np.float32))
    checks = (np.indices((8, 8)).sum(0) % 2)[..., None] * np.array([200, 60, 20]) + 30
    io.imsave(folder / "checks.png", checks.astype(np.uint8), check_contrast=False)
    rows = np.linspace(0.2, 1.0, 8)[:, None, None] * np.ones((8, 16, 3))
    write_exr(folder / "sky.exr", (rows * np.array([0.6, 0.8, 1.0])).astype(np.float32))
    grid = np.fromfunction(lambda z, y, x: 0.2 + (x + y + z) / 12.0, (4, 4, 4))
    write_vol(folder / "density.vol", grid[..., None], bbox=((-0.5, -0.5, 0), (0.5, 0.5, 1)))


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


def to_xml(d: dict, tag: str = "scene", name: str | None = None, top: bool = False) -> str:
    """A scene dict as the Mitsuba XML a user would write for it: top-level keys become ids,
    nested keys names."""
    if d.get("type") == "ref":
        return f'<ref id="{d["id"]}"' + (f' name="{name}"' if name else "") + "/>"
    attrs = ' version="3.0.0"' if tag == "scene" else f' type="{d["type"]}"'
    if name is not None:
        attrs += f' id="{name}"' if top else f' name="{name}"'
    inner = []
    for key, value in d.items():
        if key == "type":
            continue
        if isinstance(value, dict) and value.get("type") not in ("rgb", None):
            inner.append(to_xml(value, kind_of_type(value["type"]) if value["type"] != "ref"
                                else "ref", key, top=tag == "scene"))
        else:
            inner.append(_value_xml(key, value))
    return f"<{tag}{attrs}>{''.join(inner)}</{tag}>"


def test_every_registered_plugin_has_an_example():
    for kind in registry.KINDS:
        missing = set(registry.registered(kind)) - {n for k, n in EXAMPLES if k == kind}
        assert not missing, (f"no conformance example for the {kind} plugins {sorted(missing)}: "
                             "add one to EXAMPLES in tests/machinery/test_conformance.py")


def _mitsuba_chunks(mi, mi_scene, spp, chunks=CHUNKS, seed=7):
    """Mean and variance of the mean of every film channel (Mitsuba's order), from `chunks`
    renders of spp / chunks samples, and the variance of the image sum per channel from the
    chunks' image sums (what a splatting integrator's correlated pixels need)."""
    images = np.stack([np.array(mi.render(mi_scene, spp=spp // chunks, seed=seed + k),
                                np.float64) for k in range(chunks)])
    sums = images.sum((1, 2))
    return (images.mean(0).astype(np.float32), (images.var(0, ddof=1) / chunks).astype(np.float32),
            sums.var(0, ddof=1) / chunks)


def _params():
    for key in EXAMPLES:
        marks = needs_mitsuba + ([] if key in FAST else [pytest.mark.slow])
        yield pytest.param(key, marks=marks, id=f"{key[0]}-{key[1]}")


@pytest.mark.parametrize("key", list(_params()))
def test_plugin_conforms_to_mitsuba(key, tmp_path, request):
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    write_files(tmp_path)
    d = EXAMPLES[key]
    ours = load_dict(d, base_dir=tmp_path)
    from_xml = load_string(to_xml(d), base_dir=tmp_path)
    mi = mt.import_mitsuba("scalar_rgb")
    exported = mt.scene_to_mitsuba(ours, tmp_path / "a", spp=SPP)
    again = mt.scene_to_mitsuba(from_xml, tmp_path / "b", spp=SPP)
    assert repr(_plain(exported)) == repr(_plain(again)), "the XML and the dict loaded differently"
    mi_scene = mi.load_dict(exported)
    aov_names = list(mi_scene.integrator().aov_names())
    mean, variance, sum_variance = _mitsuba_chunks(mi, mi_scene, SPP)
    result = renderer.render(ours, spp=SPP, seed=8)
    image, var = result.image, result.variance
    # mi.render gives a bare aov's channels without the black R, G, B its EXR holds
    names = aov_names if mean.shape[-1] == len(aov_names) else ["R", "G", "B"] + aov_names
    assert list(result.channels) == names
    # a particle tracer splats: its pixels (and Mitsuba's) are correlated, and the image sums'
    # variances come from its light paths and from Mitsuba's chunks
    splats = "image_sum_variance" in result.stats
    sums = dict(sum_var_ref=sum_variance[:3], sum_var_ours=result.stats["image_sum_variance"]) \
        if splats else {}
    # Mitsuba's float32 film adds every sample within the filter's radius into a pixel; ours
    # sums in float64
    radius = ours.camera.film.rfilter.radius
    rounding = dict(terms_b=float32_terms(SPP // CHUNKS, radius), filter_radius=radius)
    # the colour (with the failure pictures), then every channel at once
    assert_images_agree(image, var, mean, variance, name=request.node.name, alpha=ALPHA,
                        request=request, terms_ref=rounding["terms_b"], filter_radius=radius,
                        **sums)
    verdict = image_z_test(image, var, mean, variance, alpha=ALPHA, **rounding,
                           **({"sum_var_b": sum_variance, "sum_var_a": sums["sum_var_ours"]}
                              if splats else {}))
    assert verdict.passed, f"channels {names}: {verdict.message}"
    print(f"\nconformance {key[0]} {key[1]}: scalar_rgb, {len(names)} channels, "
          f"p = {_p_value(verdict)}")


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

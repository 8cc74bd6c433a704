"""Integrators built through the registry, nested ones included: `moment` and `aov` write
Mitsuba's channel layout (names checked against a live Mitsuba load of the same scene, values
by the image test against Mitsuba's render), and `direct` with several samples per strategy is
unbiased (against itself with one of each, and against Mitsuba where Mitsuba is right)."""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer.films.pixel_formats import SRGB_TO_XYZ
from renderer.scene.errors import SceneError
from renderer.scene.load_dict import load_dict
from renderer.scene.load_xml import load_string
from renderer.scene.transform import look_at
from renderer.verify import sidak

try:
    import mitsuba  # noqa: F401
    HAVE_MITSUBA = True
except ImportError:
    HAVE_MITSUBA = False
needs_mitsuba = pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed")


def scene(integrator, res=8, spp=16, point=True):
    d = {"type": "scene", "integrator": integrator,
         "sensor": {"type": "perspective", "fov": 40.0,
                    "to_world": look_at([0, -3.2, 1.6], [0, 0, 0.3], [0, 0, 1]),
                    "film": {"type": "hdrfilm", "width": res, "height": res,
                             "rfilter": {"type": "box"}},
                    "sampler": {"type": "independent", "sample_count": spp}},
         "floor": {"type": "rectangle", "to_world": np.diag([3.0, 3.0, 1.0, 1.0]),
                   "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb",
                                                              "value": [0.2, 0.5, 0.8]}}},
         "ball": {"type": "sphere", "center": [0, 0, 0.6], "radius": 0.6,
                  "bsdf": {"type": "roughconductor", "alpha": 0.3}},
         "lamp": {"type": "rectangle", "to_world": look_at([0.8, -0.5, 2.5], [0, 0, 0], [0, 0, 1])
                  @ np.diag([0.4] * 3 + [1]), "emitter": {"type": "area", "radiance": 6.0}}}
    if point:
        d["bulb"] = {"type": "point", "position": [-1.0, -1.0, 2.0], "intensity": 3.0}
    return d


LAYOUTS = {
    "aov": {"type": "aov", "aovs": "dd.y:depth,nn:sh_normal,al:albedo,pp:position,uv:uv,"
                                   "gn:geo_normal"},
    "aov-nested": {"type": "aov", "aovs": "dd:depth", "my": {"type": "path", "max_depth": 3}},
    "moment": {"type": "moment", "i": {"type": "path", "max_depth": 3}},
    "moment-two": {"type": "moment", "a": {"type": "aov", "aovs": "dd:depth"},
                   "b": {"type": "direct"}},
}


@needs_mitsuba
@pytest.mark.mitsuba
@pytest.mark.parametrize("key", list(LAYOUTS))
def test_channel_names_are_mitsubas(key, tmp_path):
    """The channels we render and the EXR we write carry Mitsuba's names, in its order."""
    import OpenEXR

    from renderer.engine.save import save_render
    from renderer.reference import mitsuba as mt

    mi = mt.import_mitsuba("scalar_rgb")
    theirs = mi.load_dict(mt.scene_to_mitsuba(load_dict(scene(LAYOUTS[key])), tmp_path, spp=4))
    names = list(theirs.integrator().aov_names())
    ours = load_dict(scene(LAYOUTS[key]))
    rgb = [] if key == "aov" else ["R", "G", "B"]
    assert list(ours.integrator.channels) == rgb + names
    result = renderer.render(ours, spp=2, seed=1)
    save_render(result, tmp_path / "ours.exr")
    mi.render(theirs, spp=2)
    theirs.sensors()[0].film().bitmap().write(str(tmp_path / "theirs.exr"))
    with OpenEXR.File(str(tmp_path / "ours.exr"), separate_channels=True) as f:
        written = set(f.channels())
    with OpenEXR.File(str(tmp_path / "theirs.exr"), separate_channels=True) as f:
        expected = set(f.channels())
    extra = {"variance.R", "variance.G", "variance.B"} if rgb else set()
    assert written == expected | extra
    # both files read back: the image and the same layers
    for path in (tmp_path / "ours.exr", tmp_path / "theirs.exr"):
        image, _, layers = renderer.read_exr(path, with_layers=True)
        assert image.shape == (8, 8, 3)
        assert {n for n in layers if not n.startswith("my")} == \
            {c.rsplit(".", 1)[0] for c in names if not c.startswith("my")}


def test_nested_integrators_in_xml_get_mitsubas_names_and_refs_work():
    text = """<scene version="3.0.0">
      <integrator type="moment">
        <integrator type="direct"/>
        <integrator type="path" id="pt"><integer name="max_depth" value="2"/></integrator>
        <ref id="pt"/>
        <integrator type="depth" name="d"/>
      </integrator>
      <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
        <integer name="height" value="4"/><rfilter type="box"/></film></sensor>
    </scene>"""
    moment = load_string(text).integrator
    # Mitsuba: unnamed children and refs are _arg_N in document order, named ones keep theirs
    assert [n for n, _ in moment.nested] == ["_arg_0", "_arg_1", "_arg_2", "d"]
    assert moment.nested[1][1] is moment.nested[2][1]      # the ref is the same object
    assert moment.nested[1][1].max_depth == 2
    assert moment.channels[3:6] == ("_arg_0.X", "_arg_0.Y", "_arg_0.Z")


def test_moment_channels_are_xyz_and_their_squares():
    """X, Y, Z are the linear-sRGB colour in CIE XYZ; m2_ holds E[x²], so m2 − mean² is the
    per-sample variance the film measures (n/(n−1) apart)."""
    d = scene({"type": "moment", "i": {"type": "path", "max_depth": 3}}, spp=64)
    result = renderer.render(load_dict(d), spp=64, seed=5)
    ch = {c: result.image[..., k] for k, c in enumerate(result.channels)}
    xyz = np.einsum("ij,hwj->hwi", SRGB_TO_XYZ, result.image[..., :3])
    for k, axis in enumerate("XYZ"):
        np.testing.assert_allclose(ch[f"i.{axis}"], xyz[..., k], rtol=1e-5, atol=1e-7)
        spread = ch[f"m2_i.{axis}"] - ch[f"i.{axis}"] ** 2
        var_of_mean = result.variance[..., result.channels.index(f"i.{axis}")]
        np.testing.assert_allclose(spread / 63, var_of_mean, rtol=1e-3, atol=1e-9)


def test_aov_without_nested_integrator_is_black_in_rgb_and_previews_the_first_aov(tmp_path):
    from renderer.engine.save import save_render

    result = renderer.render(load_dict(scene({"type": "aov", "aovs": "al:albedo,dd:depth"})),
                             spp=2, seed=1)
    exr, _ = save_render(result, tmp_path / "a.exr")
    image, variance, layers = renderer.read_exr(exr, with_layers=True)
    assert (image == 0).all() and variance is None
    np.testing.assert_allclose(layers["al"], result.layer("al"))
    assert layers["dd"].shape == (8, 8) and (layers["dd"] > 0).any()


def test_bad_aovs_and_nested_types_are_one_line_errors():
    with pytest.raises(SceneError, match="unsupported AOV type 'colour'"):
        load_dict(scene({"type": "aov", "aovs": "c:colour"}))
    with pytest.raises(SceneError, match="'nn' in aovs is not name:type"):
        load_dict(scene({"type": "aov", "aovs": "nn"}))
    with pytest.raises(SceneError, match="needs at least one nested integrator"):
        load_dict(scene({"type": "moment"}))
    with pytest.raises(SceneError, match="'x' has the type 'prb', which does not run"):
        load_dict(scene({"type": "moment", "x": {"type": "prb"}}))
    with pytest.raises(SceneError, match="'x' is a particle tracer"):
        load_dict(scene({"type": "moment", "x": {"type": "ptracer"}}))
    with pytest.raises(SceneError, match="'x' is a particle tracer"):
        load_dict(scene({"type": "aov", "aovs": "dd:depth", "x": {"type": "ptracer"}}))
    with pytest.raises(SceneError, match="nested plugins inside an integrator 'prb'"):
        load_dict(scene({"type": "prb", "x": {"type": "path"}}))


def test_command_line_overrides_reach_nested_integrators():
    from renderer.integrators import from_scene

    moment = load_dict(scene(LAYOUTS["moment"])).integrator
    changed = from_scene(moment, None, max_depth=5)
    assert changed.nested[0][1].max_depth == 5 and moment.nested[0][1].max_depth == 3
    assert changed.channels == moment.channels


DIRECT_ALPHA = sidak(0.01, 3)


@pytest.mark.parametrize("counts", [(3, 2), (4, 0), (0, 3)], ids=["3-2", "4-0", "0-3"])
def test_direct_with_several_samples_agrees_with_one_of_each(counts):
    """Σ_j w_e/N_e + Σ_k w_b/N_b is unbiased for any counts: the image agrees with direct's
    one-sample image (point light included: Mitsuba's N_e-times-too-bright point light would
    fail here). emitter_samples = 0 leaves the point light to... nobody: skipped for it."""
    from renderer.compare import assert_images_agree

    ne, nb = counts
    point = ne > 0
    many = load_dict(scene({"type": "direct", "emitter_samples": ne, "bsdf_samples": nb},
                           point=point))
    one = load_dict(scene({"type": "direct"}, point=point))
    a = renderer.render(many, spp=64, seed=11)
    b = renderer.render(one, spp=256, seed=12)
    assert_images_agree(a.image, a.variance, b.image, b.variance, alpha=DIRECT_ALPHA,
                        name=f"direct-{ne}-{nb}")


def test_shading_samples_sets_both_counts_unless_given():
    direct = load_dict(scene({"type": "direct", "shading_samples": 3, "bsdf_samples": 1})).integrator
    assert (direct.n_emitter, direct.n_bsdf) == (3, 1)
    assert direct.to_mitsuba() == {"type": "direct", "emitter_samples": 3, "bsdf_samples": 1}


MITSUBA_ALPHA = sidak(0.01, 3)


def _mitsuba_chunks(mi, mi_scene, spp, chunks=16, seed=3):
    """Mean and variance of the mean of every film channel, from `chunks` renders."""
    images = np.stack([np.array(mi.render(mi_scene, spp=spp // chunks, seed=seed + k), np.float64)
                       for k in range(chunks)])
    return images.mean(0), images.var(0, ddof=1) / chunks


@needs_mitsuba
@pytest.mark.mitsuba
@pytest.mark.slow
@pytest.mark.parametrize("key,spp", [("moment", 1024), ("aov-nested", 1024),
                                     ("direct-3-2", 512)])
def test_values_agree_with_mitsuba(key, spp, tmp_path, request):
    """Every channel (colour, moments, AOVs) against Mitsuba's render of the same scene."""
    from renderer.compare import assert_images_agree
    from renderer.reference import mitsuba as mt

    integrator = LAYOUTS.get(key) or {"type": "direct", "emitter_samples": 3, "bsdf_samples": 2}
    # direct: no point light (Mitsuba overcounts it with emitter_samples > 1)
    ours = load_dict(scene(integrator, point=not key.startswith("direct")))
    mi = mt.import_mitsuba("scalar_rgb")
    mean, var = _mitsuba_chunks(mi, mi.load_dict(mt.scene_to_mitsuba(ours, tmp_path, spp=4)), spp)
    result = renderer.render(ours, spp=spp, seed=9)
    assert_images_agree(result.image, result.variance, mean.astype(np.float32),
                        var.astype(np.float32), alpha=MITSUBA_ALPHA, name=f"nested-{key}",
                        request=request)

"""The Mitsuba references (`renderer.reference`) and the committed folder `reference/`.

Without Mitsuba: the committed references match their scene files (`renderer reference check`),
have the size, variance layer and noise their manifest says, agree with the closed forms of
their scenes, and the staleness rules catch a changed scene, mesh, definition or image.
With Mitsuba (`-m mitsuba`, skipped when it is not importable): the variant probe, the export of
our loaded scene, and a small build from start to finish.

The closed-form checks use the image z-test against a constant with no variance, at α = 0.01
Šidák-corrected over the two of them; the reference's variance is its measured chunk-to-chunk
spread.
"""
from __future__ import annotations

import importlib.util
import json
import shutil

import numpy as np
import pytest
from scipy import ndimage
from scipy.stats import norm

import renderer
from renderer.verify import metrics
from renderer.cli import main
from renderer.reference import check_references, load_reference, manifest as mf
from renderer.reference import mitsuba as mt
from renderer.verify import sidak

HAVE_MITSUBA = importlib.util.find_spec("mitsuba") is not None
needs_mitsuba = pytest.mark.skipif(not HAVE_MITSUBA, reason="Mitsuba 3 is not installed "
                                   "(pip install -e '.[reference]')")
FOLDER = mf.default_dir()
ENTRIES = mf.load_manifest(FOLDER)


# ---------------------------------------------------------------------------------------------
# the committed folder
# ---------------------------------------------------------------------------------------------

def test_every_defined_reference_is_built_and_fresh(capsys):
    assert check_references(FOLDER) == {}
    assert main(["reference", "check"]) == 0
    assert "match their scene files" in capsys.readouterr().out


def test_every_built_reference_has_its_definition():
    # a built image without its [name] block in references.toml cannot be rebuilt or checked for
    # staleness, yet `check` passes: the definitions and the manifest must name the same set
    defined, built = set(mf.load_definitions(FOLDER)), set(ENTRIES)
    assert built - defined == set(), f"built but not defined in references.toml: {sorted(built - defined)}"
    assert defined - built == set(), f"defined but never built: {sorted(defined - built)}"


def test_list_shows_every_reference(capsys):
    assert main(["reference", "list"]) == 0
    out = capsys.readouterr().out
    for name in mf.load_definitions(FOLDER):
        assert name in out


def test_the_folder_stays_small():
    total = sum(p.stat().st_size for p in FOLDER.rglob("*") if p.is_file())
    assert total < 25e6, f"reference/ holds {total / 1e6:.1f} MB"


@pytest.mark.parametrize("name", sorted(ENTRIES))
def test_reference_files_match_their_manifest_entry(name):
    ref = load_reference(name)
    e = ref.entry
    w, h = e["resolution"]
    assert ref.image.shape == ref.variance.shape == (h, w, 3)
    assert np.isfinite(ref.image).all() and (ref.variance >= 0).all()
    assert e["chunks"] >= 16 and e["spp"] == e["chunks"] * e["spp_per_chunk"]
    assert (FOLDER / e["preview"]).exists()
    assert e["mitsuba"]["variant"] in mt.VARIANTS and e["mitsuba"]["version"]
    # the measured noise: the variance of the mean, and half the RMSE between the two halves,
    # estimate the same thing (up to the spread of a 16-chunk estimate)
    noise = e["noise"]
    assert noise["rms_sigma"] == pytest.approx(float(np.sqrt(np.mean(ref.variance))), rel=1e-5)
    assert 0.5 < noise["rmse_between_halves_over_2"] / noise["rms_sigma"] < 2
    assert noise["halves_z_test_p"] >= 0.01 / len(ENTRIES)


def test_the_reference_cornell_box_is_the_builtin_one():
    ours = renderer.load_builtin("cornell-box", res=96)
    theirs = renderer.load_file(FOLDER / "scenes" / "cornell-box.xml", width=96, height=96)
    for s in (ours, theirs):
        s.build()
    np.testing.assert_array_equal(ours.all_vertices, theirs.all_vertices)
    np.testing.assert_array_equal(ours.all_faces, theirs.all_faces)
    np.testing.assert_array_equal(ours.camera.to_world, theirs.camera.to_world)
    assert ours.camera.fov_x == theirs.camera.fov_x
    assert [repr(b) for b in ours.bsdfs] == [repr(b) for b in theirs.bsdfs]
    assert [repr(e) for e in ours.area_emitters] == [repr(e) for e in theirs.area_emitters]
    assert ours.integrator.params == theirs.integrator.params


CLOSED_FORM_ALPHA = sidak(0.01, 2)


def _constant_test(image, variance, value):
    target = np.broadcast_to(np.asarray(value, np.float64), image.shape)
    return metrics.image_z_test(image, variance, target, None, alpha=CLOSED_FORM_ALPHA)


def test_furnace_reference_is_two_everywhere():
    """L = L_e / (1 − ρ) = 1 / (1 − 0.5) in every pixel of the closed furnace."""
    ref = load_reference("furnace-box")
    r = _constant_test(ref.image, ref.variance, 2.0)
    assert r.passed and r.n_tested == ref.image.shape[0] * ref.image.shape[1], r.message


def _max_shading_angle(mesh) -> float:
    """The largest angle between a triangle's geometric normal and one of its vertex normals."""
    v = mesh.vertices.astype(np.float64)[mesh.faces]
    ng = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    ng /= np.linalg.norm(ng, axis=1, keepdims=True)
    ns = mesh.normals.astype(np.float64)[mesh.faces]
    return float(np.arccos(np.clip((ns * ng[:, None]).sum(-1), -1, 1)).max())


def test_sphere_reference_reflects_rho_times_the_sky():
    """Outside the silhouette L = L_env exactly; inside it L = ρ · L_env, up to the tessellation.

    Every point of a convex sphere sees only the sky, so L = ρ · L_env. Our sphere is a
    triangle mesh with smooth normals: a direction sampled within δ of the shading tangent plane
    can dip below the triangle and hit the back of a neighbour (black for a one-sided diffuse),
    where δ is the largest angle between a triangle's normal and its vertex normals. Of a
    cosine-weighted hemisphere a fraction sin²δ lies that close to the plane, so the tessellated
    sphere's mean radiance lies in [ρ · L_env · (1 − sin²δ), ρ · L_env]. The reference's mean over
    the inside must fall in that range, widened by z · its standard error.
    """
    ref = load_reference("sphere-env")
    scene = ref.scene()
    hit = renderer.render(scene, spp=4, seed=0, integrator="aov").layer("depth")[..., 0] > 0
    inside = ndimage.binary_erosion(hit, iterations=2)
    outside = ~ndimage.binary_dilation(hit, iterations=2)
    assert inside.sum() > 1000 and outside.sum() > 1000
    sky = scene.environment.radiance
    # the sky: noise-free in both, so equal within float rounding
    r = metrics.image_z_test(np.where(outside[..., None], ref.image, sky),
                             np.where(outside[..., None], ref.variance, 0.0),
                             np.broadcast_to(sky, ref.image.shape), None, alpha=CLOSED_FORM_ALPHA)
    assert r.passed, r.message
    # the sphere: the mean over its inside, per channel
    closed = np.array([0.8, 0.5, 0.2]) * sky
    loss = np.sin(_max_shading_angle(scene.meshes[0])) ** 2
    mean = ref.image[inside].astype(np.float64).mean(0)
    se = np.sqrt(ref.variance[inside].astype(np.float64).sum(0)) / inside.sum()
    z = norm.isf(sidak(CLOSED_FORM_ALPHA, 3) / 2)
    assert 0 < loss < 1e-2
    assert np.all(mean >= closed * (1 - loss) - z * se) and np.all(mean <= closed + z * se), (
        f"inside mean {mean} vs rho * L_env {closed} (tessellation loss up to {loss:.2g}, "
        f"standard error {se})")


# ---------------------------------------------------------------------------------------------
# staleness rules (no Mitsuba: an entry written by hand)
# ---------------------------------------------------------------------------------------------

MESH_SCENE = """<scene version="3.0.0">
    <default name="res" value="8"/>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="$res"/>
            <integer name="height" value="$res"/><rfilter type="box"/></film>
    </sensor>
    <include filename="part.xml"/>
</scene>
"""
PART = """<scene version="3.0.0">
    <shape type="ply"><string name="filename" value="meshes/tri.ply"/></shape>
</scene>
"""


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "scenes" / "meshes").mkdir(parents=True)
    (tmp_path / "scenes" / "scene.xml").write_text(MESH_SCENE)
    (tmp_path / "scenes" / "part.xml").write_text(PART)
    mt.write_ply(tmp_path / "scenes" / "meshes" / "tri.ply",
                 np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    (tmp_path / "references.toml").write_text(
        '[tiny]\nscene = "scenes/scene.xml"\nparams = { res = 8 }\nspp = 64\n')
    renderer.write_exr(tmp_path / "tiny.exr", np.zeros((8, 8, 3)), np.zeros((8, 8, 3)))
    entry = {**mf.load_definitions(tmp_path)["tiny"].as_dict(),
             "files": mf.scene_hashes(tmp_path / "scenes" / "scene.xml", tmp_path, {"res": 8}),
             "image": "tiny.exr", "image_sha256": mf.sha256_file(tmp_path / "tiny.exr")}
    mf.save_manifest(tmp_path, {"tiny": entry})
    return tmp_path


def test_hashes_cover_the_scene_and_every_file_it_references(folder):
    files = json.loads((folder / "manifest.json").read_text())["references"]["tiny"]["files"]
    assert sorted(files) == ["scenes/meshes/tri.ply", "scenes/part.xml", "scenes/scene.xml"]
    assert check_references(folder) == {}
    assert main(["reference", "check", "--dir", str(folder)]) == 0


@pytest.mark.parametrize("change, reason", [
    (lambda f: (f / "scenes" / "scene.xml").write_text(MESH_SCENE.replace('"8"', '"16"')),
     "scenes/scene.xml changed"),
    (lambda f: mt.write_ply(f / "scenes" / "meshes" / "tri.ply",
                            np.array([[0, 0, 0], [2, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]])),
     "scenes/meshes/tri.ply changed"),
    (lambda f: (f / "scenes" / "meshes" / "tri.ply").unlink(), "tri.ply is missing"),
    (lambda f: (f / "references.toml").write_text(
        '[tiny]\nscene = "scenes/scene.xml"\nparams = { res = 8 }\nspp = 128\n'),
     "spp is 128"),
    (lambda f: renderer.write_exr(f / "tiny.exr", np.ones((8, 8, 3)), np.zeros((8, 8, 3))),
     "differs from the one built"),
    (lambda f: (f / "references.toml").write_text(
        (f / "references.toml").read_text() + '[other]\nscene = "scenes/scene.xml"\n'),
     "never built"),
])
def test_check_lists_stale_references_and_exits_1(folder, change, reason, capsys):
    change(folder)
    problems = check_references(folder)
    assert any(reason in r for reasons in problems.values() for r in reasons), problems
    assert main(["reference", "check", "--dir", str(folder)]) == 1
    assert "stale" in capsys.readouterr().err


def test_unknown_reference_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no reference 'nope'"):
        load_reference("nope", tmp_path)


def test_libllvm_candidates_are_16_or_newer(monkeypatch):
    monkeypatch.delenv("DRJIT_LIBLLVM_PATH", raising=False)
    for path in mt.libllvm_candidates():
        assert mt._llvm_major(path) >= mt.LLVM_MIN_MAJOR
    assert mt._llvm_major("/usr/lib/libLLVM.so.19.1") == 19
    assert mt._llvm_major("/usr/lib/libLLVM-17.so.1") == 17
    assert mt._llvm_major("/usr/lib/libLLVM-15.so") == 15
    monkeypatch.setenv("DRJIT_LIBLLVM_PATH", "/some/libLLVM.so")
    assert mt.libllvm_candidates() == ["/some/libLLVM.so"]


# ---------------------------------------------------------------------------------------------
# with Mitsuba
# ---------------------------------------------------------------------------------------------

@pytest.mark.mitsuba
@needs_mitsuba
def test_auto_variant_is_one_that_works():
    variant, lib, note = mt.choose_variant("auto")
    assert variant in mt.VARIANTS and note
    if variant == "llvm_ad_rgb":
        assert mt.probe_llvm(lib)[0]


@pytest.mark.mitsuba
@needs_mitsuba
def test_a_bad_libllvm_fails_the_probe_without_killing_us(tmp_path):
    fake = tmp_path / "libLLVM.so.19"
    fake.write_bytes(b"not a library")
    ok, why = mt.probe_llvm(str(fake))
    assert not ok and str(fake) in why


@pytest.mark.mitsuba
@needs_mitsuba
def test_export_renders_the_same_emission_image_as_ours(tmp_path):
    """Emitted light only: every pixel is a coverage fraction times L_e, in both renderers."""
    scene = renderer.load_file(FOLDER / "scenes" / "cornell-box.xml", width=48, height=32,
                               fov_axis="y", max_depth=1)
    mi = mt.import_mitsuba("scalar_rgb")
    d = mt.scene_to_mitsuba(scene, tmp_path, spp=4)
    assert d["sensor"]["fov_axis"] == "x"
    assert d["sensor"]["fov"] == pytest.approx(scene.camera.fov_x)
    assert d["sensor"]["film"]["rfilter"] == {"type": "box"}
    assert d["integrator"] == {"type": "path", "max_depth": 1}
    assert len(list(tmp_path.glob("*.ply"))) == len(scene.meshes)
    result = mt.render_chunks(mi, mi.load_dict(d), 16 * 64, 16, seed=5, progress=False)
    ours = renderer.render(scene, spp=256, seed=6, integrator="emission")
    r = metrics.image_z_test(ours.image, ours.variance, result.mean, result.variance)
    assert r.passed, r.message


@pytest.mark.mitsuba
@needs_mitsuba
def test_build_check_and_list_a_small_reference(tmp_path, capsys):
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    shutil.copy(FOLDER / "scenes" / "furnace-box.xml", scenes / "furnace-box.xml")
    (tmp_path / "references.toml").write_text(
        '[mini-furnace]\nscene = "scenes/furnace-box.xml"\nparams = { res = 12 }\nspp = 64\n')
    assert main(["reference", "build", "--dir", str(tmp_path), "--quiet", "--chunks", "16",
                 "--variant", "scalar_rgb"]) == 0
    entry = mf.load_manifest(tmp_path)["mini-furnace"]
    assert entry["resolution"] == [12, 12] and entry["spp"] == 64 and entry["chunks"] == 16
    assert entry["mitsuba"]["variant"] == "scalar_rgb"
    assert entry["seeds"]["last"] - entry["seeds"]["first"] == 15
    assert main(["reference", "check", "--dir", str(tmp_path)]) == 0
    assert main(["reference", "list", "--dir", str(tmp_path)]) == 0
    assert "mini-furnace" in capsys.readouterr().out
    ref = load_reference("mini-furnace", tmp_path)
    assert _constant_test(ref.image, ref.variance, 2.0).passed
    (scenes / "furnace-box.xml").write_text((scenes / "furnace-box.xml").read_text()
                                             .replace('value="75"', 'value="70"'))
    assert main(["reference", "check", "--dir", str(tmp_path)]) == 1


@pytest.mark.mitsuba
@needs_mitsuba
def test_every_bsdf_and_light_we_have_exports_to_a_dict_mitsuba_loads():
    from renderer.bsdfs.conductor import Conductor
    from renderer.bsdfs.dielectric import Dielectric
    from renderer.bsdfs.diffuse import Diffuse
    from renderer.bsdfs.roughconductor import RoughConductor
    from renderer.bsdfs.twosided import TwoSided
    from renderer.emitters import ConstantEmitter, PointLight, SpotLight
    from renderer.scene.transform import look_at

    mi = mt.import_mitsuba("scalar_rgb")
    bsdfs = [Diffuse([0.2, 0.4, 0.6]), TwoSided(Diffuse([0.5, 0.5, 0.5])), Conductor(),
             Conductor(eta=[0.2, 0.9, 1.1], k=[3.9, 2.4, 2.2]), Dielectric(1.33, 1.0),
             RoughConductor(alpha=0.3), RoughConductor("ggx", alpha_u=0.1, alpha_v=0.3)]
    for bsdf in bsdfs:
        d = bsdf.to_mitsuba()
        mi.load_dict({"type": "scene", "shape": {"type": "sphere", "bsdf": d}})
    assert Dielectric(1.33, 1.0).to_mitsuba()["int_ior"] == pytest.approx(1.33)
    lights = [ConstantEmitter(0.5), PointLight([0, 1, 0], [3, 3, 3]),
              SpotLight(look_at([0, 2, 0], [0, 0, 0], [0, 0, 1]), [5, 5, 5], 30)]
    for light in lights:
        mi.load_dict({"type": "scene", "light": light.to_mitsuba()})
    spot = lights[2].to_mitsuba()
    axis = np.array(spot["to_world"].matrix)[:3, 2]
    np.testing.assert_allclose(axis, [0, -1, 0], atol=1e-6)
    assert spot["cutoff_angle"] == pytest.approx(30)

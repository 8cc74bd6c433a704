"""The command line and the Python API as a Mitsuba user meets them: sample counts, output
names and folders, the PNG preview's exposure and curve, the version, and RenderResult."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import renderer
from renderer import cli
from renderer.tonemap import tonemap

TINY = ["-D", "res=8", "-D", "spp=1", "--quiet"]


def test_spp_zero_and_negative_are_errors_before_anything_renders(capsys, tmp_path):
    for spp in ("0", "-3"):
        assert cli.main(["render", "--spp", spp, "--out", str(tmp_path / "x"), *TINY]) == 2
        err = capsys.readouterr().err
        assert f"--spp must be at least 1, got {spp}" in err
    assert not list(tmp_path.iterdir())
    scene = renderer.load_builtin("cornell-box", res=8)
    # the sampler refuses it first: "sample_count (spp) must be at least 1, got 0"
    with pytest.raises(ValueError, match=r"spp\)? must be at least 1, got 0"):
        renderer.render(scene, spp=0)


@pytest.mark.parametrize("out, written", [
    ("pic.png", ("pic.exr", "pic.png")), ("pic.exr", ("pic.exr", "pic.png")),
    ("pic", ("pic.exr", "pic.png")), ("v1.2", ("v1.2.exr", "v1.2.png")),
    ("sub/dir/PIC.EXR", ("sub/dir/PIC.exr", "sub/dir/PIC.png"))])
def test_out_names_the_exr_and_png_pair(out, written, tmp_path):
    exr, png = cli.output_paths(str(tmp_path / out), "cornell-box")
    assert (exr, png) == tuple(tmp_path / w for w in written)


def test_out_with_another_image_suffix_is_an_error():
    with pytest.raises(ValueError, match="give NAME, NAME.exr or NAME.png"):
        cli.output_paths("pic.jpg", "cornell-box")


def test_render_writes_pic_png_not_pic_png_exr(tmp_path, capsys):
    assert cli.main(["render", "--out", str(tmp_path / "pic.png"), *TINY]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pic.exr", "pic.png"]


def test_an_unwritable_out_fails_before_rendering(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    assert cli.main(["render", "--out", str(blocker / "pic.exr"), *TINY]) == 2
    captured = capsys.readouterr()
    assert "a-file is a file, not a folder" in captured.err
    assert "samples/s" not in captured.out   # nothing was rendered
    (tmp_path / "pic.exr").mkdir()
    assert cli.main(["render", "--out", str(tmp_path / "pic.exr"), *TINY]) == 2
    assert "is a folder, not a file name" in capsys.readouterr().err


def test_exposure_and_tonemap_shape_the_png_only(tmp_path):
    from renderer.imageio import read_exr
    from skimage.io import imread

    base = ["render", "-D", "res=8", "-D", "spp=2", "--quiet", "--seed", "3"]
    assert cli.main([*base, "--out", str(tmp_path / "a")]) == 0
    assert cli.main([*base, "--out", str(tmp_path / "b"), "--exposure", "1",
                     "--tonemap", "reinhard"]) == 0
    a, _ = read_exr(tmp_path / "a.exr")
    b, _ = read_exr(tmp_path / "b.exr")
    np.testing.assert_array_equal(a, b)                   # the EXR stays linear and unchanged
    pa = imread(tmp_path / "a.png").astype(int)
    pb = imread(tmp_path / "b.png").astype(int)
    assert pa.shape == pb.shape and not np.array_equal(pa, pb)


def test_tonemap_curves_against_their_formulas():
    x = np.array([[[0.0, 0.25, 1.0], [4.0, 4.0, 4.0]]])
    np.testing.assert_allclose(tonemap(x, 0, "clip"), np.clip(x, 0, 1))
    np.testing.assert_allclose(tonemap(x, 1, "clip"), np.clip(2 * x, 0, 1))   # one stop
    # reinhard: colour scaled by 1/(1 + luminance); grey 4 has luminance 4 -> 4/5
    np.testing.assert_allclose(tonemap(x, 0, "reinhard")[0, 1], [0.8, 0.8, 0.8])
    y = np.linspace(0, 10, 50)[None, None, :].repeat(3, 0).T.reshape(1, 50, 3)
    aces = tonemap(y, 0, "aces")[0, :, 0]
    expected = np.clip(y[0, :, 0] * (2.51 * y[0, :, 0] + 0.03)
                       / (y[0, :, 0] * (2.43 * y[0, :, 0] + 0.59) + 0.14), 0, 1)
    np.testing.assert_allclose(aces, expected)
    assert np.all(np.diff(aces) >= 0)
    with pytest.raises(ValueError, match="choose one of clip, reinhard, aces"):
        tonemap(x, 0, "filmic")


def test_version_on_the_command_line_and_in_the_package():
    done = subprocess.run([sys.executable, "-m", "renderer", "--version"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0
    assert done.stdout.strip() == f"renderer {renderer.__version__}"
    assert renderer.__version__[0].isdigit()


def test_public_names_hold_no_future_import():
    assert "annotations" not in dir(renderer)
    assert "annotations" not in renderer.__all__


def test_render_result_unpacks_and_indexes_like_a_pair():
    scene = renderer.load_builtin("cornell-box", res=8)
    result = renderer.render(scene, spp=1, integrator="emission")
    image, variance = result
    assert result[0] is image and result[1] is variance and result[-1] is variance
    assert len(result) == 2 and image.shape == (8, 8, 3)
    with pytest.raises(IndexError):
        result[2]


def test_a_render_loads_none_of_the_other_commands_modules():
    """`renderer render` builds its own parser only: the modules of compare, reference, bench,
    the course and the stress cases (and importlib.metadata, ctypes.util) stay unimported;
    without a command of its own the whole parser is built."""
    probe = ("import sys; from renderer import cli; cli.build_parser(sys.argv[1:]); "
             "print(' '.join(sorted(m for m in sys.modules if m in ("
             "'renderer.compare', 'renderer.reference', 'renderer.bench', 'renderer.course.cli', "
             "'renderer.stress.cli', 'renderer.plugin_list', 'importlib.metadata', "
             "'ctypes.util'))))")
    for argv, loaded in ((["render", "--help"], ""),
                         (["compare", "a.exr"], "renderer.bench renderer.compare "
                                                "renderer.course.cli renderer.plugin_list "
                                                "renderer.reference renderer.stress.cli")):
        done = subprocess.run([sys.executable, "-c", probe, *argv], capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == loaded
    with pytest.raises(SystemExit):
        cli.build_parser(["render"]).parse_args(["compare", "a.exr"])

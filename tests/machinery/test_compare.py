"""`renderer compare` and `assert_images_agree` (`renderer.compare`).

Images here are synthetic: pixel means of Gaussian samples with a known expectation, written as
EXR files with a variance layer. The agreeing pair is two estimates of the same expectation; the
differing pair is one of them made 5 % darker, a bias of many standard deviations of the image
sum (the test's message gives the number).
"""
from __future__ import annotations

import numpy as np
import pytest

import renderer
from renderer import compare
from renderer.cli import main


def _estimate(seed, scale=1.0, shape=(24, 32)):
    rng = np.random.default_rng(seed)
    h, w = shape
    y, x = np.mgrid[0:h, 0:w] / max(h, w)
    mu = np.stack([0.2 + x, 0.1 + 0.5 * y, 0.3 + 0.2 * x * y], -1)
    n = 64
    samples = mu[None] + 0.5 * np.sqrt(mu)[None] * rng.standard_normal((n,) + mu.shape)
    return (samples.mean(0) * scale).astype(np.float32), \
        (samples.var(0, ddof=1) / n * scale**2).astype(np.float32)


@pytest.fixture
def files(tmp_path):
    paths = {}
    for name, seed, scale in (("a", 1, 1.0), ("b", 2, 1.0), ("dark", 3, 0.95)):
        image, var = _estimate(seed, scale)
        paths[name] = tmp_path / f"{name}.exr"
        renderer.write_exr(paths[name], image, var)
    image, _ = _estimate(4)
    paths["novar"] = tmp_path / "novar.exr"
    renderer.write_exr(paths["novar"], image)
    image, var = _estimate(5, shape=(16, 16))
    paths["small"] = tmp_path / "small.exr"
    renderer.write_exr(paths["small"], image, var)
    return paths


def test_agreeing_images_exit_0_and_write_the_pictures(files, tmp_path, capsys):
    out = tmp_path / "pictures"
    assert main(["compare", str(files["a"]), str(files["b"]), "--out-dir", str(out)]) == 0
    text = capsys.readouterr().out
    for word in ("RMSE", "relMSE", "SSIM", "masked RMSE", "image z-test passed", "agree"):
        assert word in text
    for kind in ("diff", "reldiff", "zmap"):
        assert (out / f"a-vs-b-{kind}.png").stat().st_size > 0


def test_differing_images_exit_1(files, tmp_path, capsys):
    assert main(["compare", str(files["dark"]), str(files["b"]), "--out-dir", str(tmp_path)]) == 1
    assert "FAILED" in capsys.readouterr().out


def test_bad_input_exits_2(files, tmp_path, capsys):
    assert main(["compare", str(tmp_path / "missing.exr"), str(files["b"])]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["compare", str(files["small"]), str(files["b"])]) == 2
    assert "16x16" in capsys.readouterr().err
    assert main(["compare", str(files["novar"]), str(files["b"])]) == 2
    assert "variance" in capsys.readouterr().err
    not_exr = tmp_path / "text.exr"
    not_exr.write_text("hello")
    assert main(["compare", str(not_exr), str(files["b"])]) == 2


def test_threshold_judges_images_without_variance(files, tmp_path):
    a, _ = renderer.read_exr(files["novar"])
    b, _ = renderer.read_exr(files["b"])
    err = float(np.sqrt(np.mean((a.astype(np.float64) - b) ** 2)))
    args = ["compare", str(files["novar"]), str(files["b"]), "--out-dir", str(tmp_path)]
    assert main(args + ["--threshold", str(err * 1.01)]) == 0
    assert main(args + ["--threshold", str(err * 0.99)]) == 1


def test_assert_images_agree_passes_quietly(tmp_path):
    a, va = _estimate(1)
    b, vb = _estimate(2)
    result = compare.assert_images_agree(a, va, b, vb, "agree", tmp_path)
    assert result.passed
    assert not list(tmp_path.iterdir())


def test_assert_images_agree_writes_pictures_and_attaches_them(tmp_path, monkeypatch):
    from renderer.course import report

    attached = []
    monkeypatch.setattr(report, "attach_images",
                        lambda target, **images: attached.append((target, images)))
    a, va = _estimate(3, 0.95)
    b, vb = _estimate(2)
    with pytest.raises(AssertionError, match="image z-test FAILED") as info:
        compare.assert_images_agree(a, va, b, vb, "too dark", tmp_path)
    assert "too_dark" in str(info.value)
    for kind in ("ours", "reference", "diff", "reldiff", "zmap"):
        assert (tmp_path / f"too_dark-{kind}.png").exists()
    assert len(attached) == 1
    target, images = attached[0]
    assert "test_assert_images_agree_writes_pictures_and_attaches_them" in target
    assert set(images) >= {"ours", "reference", "diff", "zmap"}


def test_assert_images_agree_names_pictures_after_the_test(tmp_path):
    a, va = _estimate(3, 0.95)
    b, vb = _estimate(2)
    with pytest.raises(AssertionError):
        compare.assert_images_agree(a, va, b, vb, out_dir=tmp_path)
    assert (tmp_path / "test_assert_images_agree_names_pictures_after_the_test-zmap.png").exists()


def test_diverging_map_runs_blue_white_red():
    rgb = compare.diverging(np.array([[-2.0, -1.0, 0.0, 1.0, 2.0]]), limit=1.0)[0]
    assert (rgb[0] == rgb[1]).all() and (rgb[3] == rgb[4]).all()      # saturates at ±limit
    assert rgb[1][2] > rgb[1][0]                                        # negative: blue
    assert rgb[3][0] > rgb[3][2]                                        # positive: red
    assert rgb[2][0] == rgb[2][1] == rgb[2][2]                          # zero: neutral grey

"""`read_exr` and `renderer compare` take what other tools write and refuse the rest clearly.

Accepted: RGB and RGBA, half floats, a single channel (Y or any name), Mitsuba's own files
(tests/fixtures/mitsuba_exr, rendered by make_mitsuba_exr.py), variance layers with −0 or
rounding-level negatives. Refused with a one-line ImageError (exit 2 from `compare`): files that
are not EXR or are truncated, integer channels, two of R/G/B, NaN/Inf values, clearly negative
variances.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer.cli import main
from renderer.imageio import ImageError, read_exr, write_exr

pytestmark = pytest.mark.stress

MITSUBA = Path(__file__).parents[1] / "fixtures" / "mitsuba_exr"
H, W = 6, 5


def _image():
    return np.random.default_rng(0).uniform(0.1, 1, (H, W, 3)).astype(np.float32)


def _write(path, channels):
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {k: np.ascontiguousarray(v) for k, v in channels.items()}) as f:
        f.write(str(path))
    return path


def _rgb(img, prefix=""):
    return {f"{prefix}{c}": img[..., i] for i, c in enumerate("RGB")}


def test_rgba_half_with_variance(tmp_path):
    img = _image()
    var = np.full_like(img, 1e-3)
    half = {k: v.astype(np.float16) for k, v in {**_rgb(img), **_rgb(var, "variance.")}.items()}
    path = _write(tmp_path / "rgba.exr", {**half, "A": np.ones((H, W), np.float16)})
    image, variance = read_exr(path)
    assert image.dtype == np.float32 and image.shape == (H, W, 3)
    np.testing.assert_allclose(image, img, rtol=1e-3)
    np.testing.assert_allclose(variance, var, rtol=1e-3)


@pytest.mark.parametrize("name", ["Y", "Z", "L"])
def test_single_channel_reads_as_grey(tmp_path, name):
    img = _image()
    image, variance = read_exr(_write(tmp_path / "one.exr", {name: img[..., 0]}))
    assert variance is None
    for c in range(3):
        np.testing.assert_array_equal(image[..., c], img[..., 0])


def test_negative_zero_and_rounding_level_variance_read_as_zero(tmp_path):
    img = _image()
    var = np.full_like(img, 1e-4)
    var[0, 0, 0] = -0.0
    var[1, 1, 1] = -1e-9 * float(img[1, 1, 1]) ** 2
    _, variance = read_exr(_write(tmp_path / "v.exr", {**_rgb(img), **_rgb(var, "variance.")}))
    assert variance[0, 0, 0] == 0 and not np.signbit(variance[0, 0, 0])
    assert variance[1, 1, 1] == 0
    assert (variance >= 0).all()


def _refused(tmp_path, channels=None, raw=None):
    path = tmp_path / "bad.exr"
    if raw is not None:
        path.write_bytes(raw)
    else:
        _write(path, channels)
    with pytest.raises(ImageError) as info:
        read_exr(path)
    message = str(info.value)
    assert str(path) in message and "\n" not in message
    return message


def test_refusals_name_the_problem(tmp_path):
    img = _image()
    good = _write(tmp_path / "good.exr", _rgb(img))
    assert "not a readable OpenEXR" in _refused(tmp_path, raw=b"not an exr")
    assert "not a readable OpenEXR" in _refused(tmp_path, raw=good.read_bytes()[:120])
    assert "UINT" in _refused(tmp_path, {c: (v * 100).astype(np.uint32) for c, v in _rgb(img).items()})
    assert "expected R, G, B" in _refused(tmp_path, {"R": img[..., 0], "G": img[..., 1]})
    nan = img.copy()
    nan[2, 3, 1] = np.nan
    assert "NaN/Inf" in _refused(tmp_path, _rgb(nan))
    var = np.full_like(img, 1e-4)
    var[0, 1, 2] = -0.5
    assert "not a variance" in _refused(tmp_path, {**_rgb(img), **_rgb(var, "variance.")})


def test_mitsuba_files_read():
    rgb, var = read_exr(MITSUBA / "rgb.exr")
    assert rgb.shape == (16, 16, 3) and var is None and rgb.max() > 0
    rgba, _ = read_exr(MITSUBA / "rgba.exr")
    half, _ = read_exr(MITSUBA / "half.exr")
    np.testing.assert_allclose(half, rgb, rtol=2e-3, atol=1e-4)      # half keeps 11 bits
    y, _ = read_exr(MITSUBA / "y.exr")
    assert np.all(y[..., 0] == y[..., 1])
    aov, _, layers = read_exr(MITSUBA / "aov.exr", with_layers=True)
    assert aov.shape == (16, 16, 3)
    # the nested integrator's RGBA, the normals' X/Y/Z and the one-channel depth
    assert layers["my"].shape == (16, 16, 3) and layers["nn"].shape == (16, 16, 3)
    assert layers["dd.y"].shape == (16, 16)
    assert rgba.shape == rgb.shape


def test_compare_accepts_foreign_files_and_refuses_bad_ones(tmp_path, capsys):
    assert main(["compare", str(MITSUBA / "half.exr"), str(MITSUBA / "rgb.exr"),
                 "--threshold", "1e-2", "--out-dir", str(tmp_path)]) == 0
    img, _ = read_exr(MITSUBA / "rgb.exr")
    bad = tmp_path / "uint.exr"
    _write(bad, {c: (v * 100).astype(np.uint32) for c, v in _rgb(img).items()})
    capsys.readouterr()
    assert main(["compare", str(bad), str(MITSUBA / "rgb.exr"), "--threshold", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and "UINT" in err and "\n" not in err


def test_our_own_files_round_trip(tmp_path):
    img = _image()
    var = np.full_like(img, 2e-4)
    write_exr(tmp_path / "ours.exr", img, var, layers={"depth": img[..., 0]})
    image, variance, layers = read_exr(tmp_path / "ours.exr", with_layers=True)
    np.testing.assert_array_equal(image, img)
    np.testing.assert_array_equal(variance, var)
    np.testing.assert_array_equal(layers["depth"], img[..., 0])

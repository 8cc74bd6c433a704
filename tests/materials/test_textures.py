"""Textures (`renderer.textures`) against closed forms and against Mitsuba 3's own lookups.

- closed forms: a 2×1 black/white 8-bit image is 0.5 at its midpoint (sRGB decoded per texel
  before the blend, not after), v = 0 is the top row, repeat averages the last and first
  columns at u = 0, nearest takes floor(uv·res), mirror and clamp fold indices as defined,
  to_uv moves the lookup, checkerboard's [0, ½)² is color0 and its scalar lookup swaps colours;
- Mitsuba: the same files (8-bit PNG, EXR, HDR) and random UVs (also outside [0, 1)) through
  Mitsuba's `bitmap`, `checkerboard` and `rgb` textures, for every filter × wrap × raw: the
  values agree to float32 rounding (Mitsuba filters in float32: 1e-6 absolute on values ≤ 1).
"""
import numpy as np
import pytest

from renderer.scene.errors import SceneError
from renderer.textures import Bitmap, Checkerboard, ConstantTexture
from renderer.textures.image_files import read_texture_image, srgb_to_linear

from .mitsuba_kit import mitsuba_scalar, texture_eval


def _uv(u, v):
    return np.array([[u], [v]], np.float32)


def test_srgb_is_decoded_per_texel_before_filtering(tmp_path):
    from skimage import io

    img = np.zeros((1, 2, 3), np.uint8)
    img[0, 1] = 255
    io.imsave(tmp_path / "bw.png", img, check_contrast=False)
    t = Bitmap(tmp_path / "bw.png")
    # midway between the texel centres (u = ½): the average of the decoded 0 and 1
    np.testing.assert_allclose(t.eval(_uv(0.5, 0.5))[:, 0], 0.5, atol=1e-7)
    # a mid-grey 8-bit value decodes through the sRGB curve, raw keeps it linear
    img[0, :] = 128
    io.imsave(tmp_path / "grey.png", img, check_contrast=False)
    np.testing.assert_allclose(Bitmap(tmp_path / "grey.png").eval(_uv(0.25, 0.5))[:, 0],
                               srgb_to_linear(128 / 255), rtol=1e-6)
    np.testing.assert_allclose(Bitmap(tmp_path / "grey.png", raw=True).eval(_uv(0.25, 0.5))[:, 0],
                               128 / 255, rtol=1e-6)


def test_lookup_conventions():
    # 2 rows × 4 columns, texel (row y, column x) = 10 y + x
    data = (10 * np.arange(2)[:, None] + np.arange(4)[None, :]).astype(np.float32)[:, :, None]
    t = Bitmap(data=data)
    # texel centres: u = (x + ½)/4, v = (y + ½)/2 with v = 0 the top row
    assert t.eval_1(_uv(0.125, 0.25))[0] == 0 and t.eval_1(_uv(0.875, 0.75))[0] == 13
    # repeat at u = 0 averages the last and the first column
    assert t.eval_1(_uv(0.0, 0.25))[0] == pytest.approx(1.5)
    # nearest: floor(uv·res)
    n = Bitmap(data=data, filter_type="nearest")
    assert n.eval_1(_uv(0.99, 0.51))[0] == 13 and n.eval_1(_uv(1.01, 0.1))[0] == 0
    # clamp and mirror fold the index: u = −⅛ is the centre of column −1
    c = Bitmap(data=data, wrap_mode="clamp", filter_type="nearest")
    m = Bitmap(data=data, wrap_mode="mirror", filter_type="nearest")
    assert c.eval_1(_uv(-0.125, 0.25))[0] == 0 and m.eval_1(_uv(-0.125, 0.25))[0] == 0
    assert c.eval_1(_uv(1.375, 0.25))[0] == 3 and m.eval_1(_uv(1.375, 0.25))[0] == 2
    # to_uv: a translation by ¼ in u moves the lookup one column to the right
    shift = np.eye(4)
    shift[0, 3] = 0.25
    assert Bitmap(data=data, to_uv=shift).eval_1(_uv(0.125, 0.25))[0] == pytest.approx(1)
    # the mean is the mean luminance
    assert t.mean() == pytest.approx(data.mean())


def test_checkerboard_and_constant():
    c = Checkerboard([1, 0, 0], 0.2)
    np.testing.assert_array_equal(c.eval(_uv(0.25, 0.25))[:, 0], [1, 0, 0])
    np.testing.assert_allclose(c.eval(_uv(0.75, 0.25))[:, 0], 0.2)
    np.testing.assert_array_equal(c.eval(_uv(0.75, 0.75))[:, 0], [1, 0, 0])
    # Mitsuba's scalar lookup has the colours swapped; a constant rgb reads as its channel mean
    assert c.eval_1(_uv(0.25, 0.25))[0] == pytest.approx(0.2)
    assert c.eval_1(_uv(0.75, 0.25))[0] == pytest.approx(1 / 3)
    assert ConstantTexture([0.9, 0.1, 0.3]).eval_1(None)[0] == pytest.approx(1.3 / 3)
    with pytest.raises(ValueError, match="needs UV"):
        Bitmap(data=np.ones((2, 2, 3))).eval(None)


def test_unreadable_images_are_scene_errors(tmp_path):
    with pytest.raises(SceneError, match="no such image"):
        read_texture_image(tmp_path / "missing.png")
    (tmp_path / "bad.exr").write_bytes(b"not an exr")
    with pytest.raises(SceneError, match="OpenEXR"):
        read_texture_image(tmp_path / "bad.exr")
    (tmp_path / "bad.hdr").write_bytes(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x02")
    with pytest.raises(SceneError, match="truncated"):
        read_texture_image(tmp_path / "bad.hdr")
    (tmp_path / "x.gif").write_bytes(b"GIF89a")
    with pytest.raises(SceneError, match="unsupported image format"):
        read_texture_image(tmp_path / "x.gif")


@pytest.fixture(scope="module")
def texture_files(tmp_path_factory):
    """An 8-bit PNG and the same random linear texels as EXR and Radiance HDR (written by
    Mitsuba, so that its reader and ours see the same bytes)."""
    mi = mitsuba_scalar()
    from skimage import io

    root = tmp_path_factory.mktemp("textures")
    rng = np.random.default_rng(0)
    io.imsave(root / "t8.png", rng.integers(0, 256, (5, 7, 3), dtype=np.uint8), check_contrast=False)
    io.imsave(root / "g8.png", rng.integers(0, 256, (6, 3), dtype=np.uint8), check_contrast=False)
    texels = rng.random((5, 7, 3)).astype(np.float32)
    mi.Bitmap(texels).write(str(root / "tf.exr"))
    mi.Bitmap(texels * 7).write(str(root / "tf.hdr"))
    return root


@pytest.mark.mitsuba
@pytest.mark.parametrize("name", ["t8.png", "g8.png", "tf.exr", "tf.hdr"])
def test_bitmap_matches_mitsuba(name, texture_files):
    mi = mitsuba_scalar()
    rng = np.random.default_rng(1)
    uv = rng.uniform(-1.5, 2.5, (2, 120)).astype(np.float32)
    for filt in ("bilinear", "nearest"):
        for wrap in ("repeat", "mirror", "clamp"):
            for raw in (False, True):
                path = str(texture_files / name)
                theirs = mi.load_dict({"type": "bitmap", "filename": path, "filter_type": filt,
                                       "wrap_mode": wrap, "raw": raw})
                ours = Bitmap(path, filter_type=filt, wrap_mode=wrap, raw=raw)
                what = f"{name} {filt} {wrap} raw={raw}"
                scale = max(1.0, float(ours.data.max()))
                np.testing.assert_allclose(ours.eval(uv), texture_eval(mi, theirs, uv),
                                           atol=2e-6 * scale, err_msg=what)
                np.testing.assert_allclose(ours.eval_1(uv), texture_eval(mi, theirs, uv, scalar=True),
                                           atol=2e-6 * scale, err_msg=what)
                assert ours.mean() == pytest.approx(theirs.mean(), rel=1e-5), what


@pytest.mark.mitsuba
def test_checkerboard_and_to_uv_match_mitsuba(texture_files):
    mi = mitsuba_scalar()
    rng = np.random.default_rng(2)
    uv = rng.uniform(-2, 2, (2, 200)).astype(np.float32)
    to_uv = mi.ScalarTransform4f().translate([0.1, -0.3, 0]) @ mi.ScalarTransform4f().scale([3, 2, 1])
    m = np.array(to_uv.matrix, np.float64)
    # atol: with to_uv the transformed uv (|uv'| up to ~7) carries float32 rounding of ~1e-6,
    # which the bitmap's texel gradient (up to 7 per unit of uv) turns into ≤ 5e-5
    for ours, theirs, atol in [
        (Checkerboard([0.9, 0.1, 0.3], 0.2),
         {"type": "checkerboard", "color0": {"type": "rgb", "value": [0.9, 0.1, 0.3]}}, 2e-6),
        (Checkerboard(to_uv=m), {"type": "checkerboard", "to_uv": to_uv}, 2e-6),
        (Bitmap(str(texture_files / "t8.png"), to_uv=m),
         {"type": "bitmap", "filename": str(texture_files / "t8.png"), "to_uv": to_uv}, 5e-5),
    ]:
        t = mi.load_dict(theirs)
        np.testing.assert_allclose(ours.eval(uv), texture_eval(mi, t, uv), atol=atol)
        np.testing.assert_allclose(ours.eval_1(uv), texture_eval(mi, t, uv, scalar=True), atol=atol)
        assert ours.mean() == pytest.approx(t.mean(), rel=1e-5)

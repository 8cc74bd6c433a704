"""Reading texture images: PNG, JPEG, BMP, TGA, PPM (through scikit-image), OpenEXR, Radiance HDR
and PFM, into linear float32 texels.

Mitsuba's rule: integer images (8 and 16 bit) are sRGB-encoded and decoded texel by texel
before any filtering, unless `raw`; floating-point images (EXR, HDR, PFM) are linear already.
Alpha channels are dropped; grey images keep one channel.
"""
from __future__ import annotations

import os

import numpy as np

from ..scene.errors import SceneError

FLOAT_FORMATS = (".exr", ".hdr", ".rgbe", ".pic", ".pfm")
INTEGER_FORMATS = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".ppm", ".pgm")


def srgb_to_linear(x: np.ndarray) -> np.ndarray:
    """The sRGB decoding curve on values in [0, 1] (float64 in, float64 out)."""
    return np.where(x <= 0.04045, x / 12.92, ((x + 0.055) / 1.055) ** 2.4)


def read_texture_image(path, raw: bool = False) -> np.ndarray:
    """Texels (H, W, C) float32, C = 1 (grey) or 3 (rgb), row 0 at the top (v = 0).

    Integer formats are divided by their maximum and sRGB-decoded unless `raw`.
    """
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if not os.path.exists(path):
        raise SceneError(f"{path}: no such image file")
    if ext == ".exr":
        data = _read_exr(path)
    elif ext in (".hdr", ".rgbe", ".pic"):
        data = _read_rgbe(path)
    elif ext == ".pfm":
        data = _read_pfm(path)
    elif ext in INTEGER_FORMATS:
        data = _read_integer_image(path, raw)
    else:
        raise SceneError(f"{path}: unsupported image format {ext!r}; supported: "
                         f"{', '.join(INTEGER_FORMATS + FLOAT_FORMATS)}")
    if data.ndim == 2:
        data = data[:, :, None]
    if data.shape[2] == 2:          # grey + alpha
        data = data[:, :, :1]
    elif data.shape[2] == 4:        # rgb + alpha
        data = data[:, :, :3]
    if data.shape[2] not in (1, 3) or min(data.shape[:2]) < 1:
        raise SceneError(f"{path}: expected a grey or rgb image, got shape {data.shape}")
    data = np.ascontiguousarray(data, np.float32)
    if not np.all(np.isfinite(data)):
        raise SceneError(f"{path}: the image holds NaN or infinite values")
    return data


def _read_integer_image(path, raw: bool) -> np.ndarray:
    from skimage import io

    try:
        img = io.imread(path)
    except Exception as exc:  # the image libraries raise many different exception types
        raise SceneError(f"{path}: cannot read the image ({exc})") from None
    if img.dtype == np.uint8:
        x = img.astype(np.float64) / 255.0
    elif img.dtype == np.uint16:
        x = img.astype(np.float64) / 65535.0
    elif img.dtype == bool:
        x = img.astype(np.float64)
    else:
        raise SceneError(f"{path}: unsupported pixel type {img.dtype}")
    if not raw:
        x = x.copy()
        # alpha (the 2nd of 2 or 4th of 4 channels) is linear and is dropped later anyway
        x = srgb_to_linear(x)
    return x


def _read_exr(path) -> np.ndarray:
    import OpenEXR

    try:
        with OpenEXR.File(path, separate_channels=True) as f:
            ch = {name: np.asarray(c.pixels, np.float32) for name, c in f.channels().items()}
    except Exception as exc:  # OpenEXR raises plain exceptions with terse messages
        raise SceneError(f"{path}: not a readable OpenEXR file ({exc})") from None
    if all(c in ch for c in "RGB"):
        return np.stack([ch["R"], ch["G"], ch["B"]], -1)
    if "Y" in ch:
        return ch["Y"]
    raise SceneError(f"{path}: an EXR texture needs R, G, B or Y channels, found {', '.join(sorted(ch))}")


def _read_rgbe(path) -> np.ndarray:
    """Radiance RGBE (.hdr): header lines, a blank line, the resolution line, then scanlines,
    flat or in the adaptive run-length encoding."""
    with open(path, "rb") as f:
        blob = f.read()
    if not (blob.startswith(b"#?RADIANCE") or blob.startswith(b"#?RGBE")):
        raise SceneError(f"{path}: not a Radiance HDR file (no '#?RADIANCE' header)")
    end = blob.find(b"\n\n")
    if end < 0:
        raise SceneError(f"{path}: truncated HDR header")
    header = blob[:end].decode("latin-1")
    if "FORMAT=" in header and "32-bit_rle_rgbe" not in header:
        raise SceneError(f"{path}: only the 32-bit_rle_rgbe HDR format is supported")
    line_end = blob.find(b"\n", end + 2)
    res = blob[end + 2:line_end].decode("latin-1").split()
    if len(res) != 4 or res[0] != "-Y" or res[2] != "+X":
        raise SceneError(f"{path}: unsupported HDR orientation {' '.join(res)!r} (need -Y H +X W)")
    h, w = int(res[1]), int(res[3])
    buf = np.frombuffer(blob, np.uint8, offset=line_end + 1)
    rgbe = np.empty((h, w, 4), np.uint8)
    pos = 0
    try:
        for y in range(h):
            if 8 <= w < 32768 and buf[pos] == 2 and buf[pos + 1] == 2 and buf[pos + 2] < 128:
                pos += 4
                for c in range(4):
                    x = 0
                    while x < w:
                        count = int(buf[pos])
                        pos += 1
                        if count > 128:
                            count -= 128
                            rgbe[y, x:x + count, c] = buf[pos]
                            pos += 1
                        else:
                            rgbe[y, x:x + count, c] = buf[pos:pos + count]
                            pos += count
                        x += count
            else:
                rgbe[y] = buf[pos:pos + 4 * w].reshape(w, 4)
                pos += 4 * w
    except (IndexError, ValueError):
        raise SceneError(f"{path}: truncated HDR pixel data") from None
    e = rgbe[:, :, 3].astype(np.int32)
    scale = np.where(e > 0, np.ldexp(1.0, e - 136), 0.0)
    return (rgbe[:, :, :3] * scale[:, :, None]).astype(np.float32)


def _read_pfm(path) -> np.ndarray:
    with open(path, "rb") as f:
        kind = f.readline().strip()
        dims = f.readline().split()
        scale = float(f.readline())
        raw = f.read()
    if kind not in (b"PF", b"Pf") or len(dims) != 2:
        raise SceneError(f"{path}: not a PFM file")
    w, h = int(dims[0]), int(dims[1])
    c = 3 if kind == b"PF" else 1
    data = np.frombuffer(raw, "<f4" if scale < 0 else ">f4", count=w * h * c)
    # PFM stores the bottom row first
    return data.reshape(h, w, c)[::-1].astype(np.float32)

"""Image files: linear float32 EXR (with an optional per-pixel variance layer) and sRGB PNG.

Images are numpy arrays of shape (height, width, 3), row 0 at the top, linear RGB.
"""
from __future__ import annotations

import contextlib
import os
import uuid

import numpy as np


class ImageError(ValueError):
    """An image file that cannot be read or written; the message names the file."""


@contextlib.contextmanager
def atomic_path(path):
    """A temporary name beside `path`, renamed to `path` when the block succeeds: a reader never
    sees a half-written file. A failure is an ImageError naming the file; `path` is untouched."""
    path = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(path))
    # a hidden name in the same folder (so the rename stays on one file system), with the same
    # extension for writers that choose the format by it
    tmp = os.path.join(folder, f".{name}.{os.getpid()}-{uuid.uuid4().hex[:8]}.tmp"
                               f"{os.path.splitext(name)[1]}")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise ImageError(f"{path}: cannot write ({exc.strerror or exc})") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_exr(path, image: np.ndarray | None, variance: np.ndarray | None = None, layers=None,
              header=None, channels=None, half: bool = False) -> None:
    """Write `image` (H, W, 3) as channels R, G, B and `variance` (H, W, 3) as variance.R/G/B.

    layers: optional {name: (H, W, 3) or (H, W)} extra layers (AOVs), written as name.R/G/B or name.Y.
    channels: optional {channel name: (H, W)} written under exactly that name (Mitsuba's AOV
    and moment layouts: `dd.T`, `nn.X`, `m2_path.Y`; a film's Y or X, Y, Z instead of R, G, B
    when `image` is None).
    half: the image and `channels` as 16-bit floats (layers and variance stay float32).
    header: optional {name: str} attributes for the EXR header (the render history).
    The file appears whole or not at all (written under a temporary name, then renamed).
    """
    import OpenEXR

    kind = np.float16 if half else np.float32
    channels_out = {}
    if image is not None:
        image = np.asarray(image, np.float32)
        if image.ndim != 3 or image.shape[2] != 3:
            raise ImageError(f"{path}: expected an (H, W, 3) image, got shape {image.shape}")
        channels_out = {c: np.ascontiguousarray(image[..., i], kind) for i, c in enumerate("RGB")}
        size = image.shape[:2]
    elif channels:
        size = np.shape(next(iter(channels.values())))
    else:
        raise ImageError(f"{path}: nothing to write (no image and no channels)")
    extra = dict(layers or {})
    if variance is not None:
        extra["variance"] = variance
    for name, layer in extra.items():
        layer = np.asarray(layer, np.float32)
        if layer.shape[:2] != size:
            raise ImageError(f"{path}: layer '{name}' has shape {layer.shape}, image {size}")
        if layer.ndim == 2:
            channels_out[f"{name}.Y"] = np.ascontiguousarray(layer)
        else:
            for i, c in enumerate("RGB"):
                channels_out[f"{name}.{c}"] = np.ascontiguousarray(layer[..., i])
    for name, plane in (channels or {}).items():
        plane = np.asarray(plane, np.float32)
        if plane.shape != size:
            raise ImageError(f"{path}: channel '{name}' has shape {plane.shape}, image {size}")
        channels_out[name] = np.ascontiguousarray(plane, kind)
    attributes = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
                  **{str(k): str(v) for k, v in (header or {}).items()}}
    with atomic_path(path) as tmp, OpenEXR.File(attributes, channels_out) as f:
        try:
            f.write(tmp)
        except RuntimeError as exc:  # 'Cannot open image file "<tmp>". <reason>.'
            reason = str(exc).rsplit('". ', 1)[-1].rstrip(".")
            raise ImageError(f"{path}: cannot write ({reason})") from None


def read_exr_header(path) -> dict:
    """The header attributes of an EXR file (ImageError if it cannot be read)."""
    import OpenEXR

    if not os.path.exists(path):
        raise ImageError(f"{path}: no such file")
    try:
        with OpenEXR.File(str(path), header_only=True) as f:
            return dict(f.header())
    except Exception as exc:  # OpenEXR raises plain exceptions with terse messages
        raise ImageError(f"{path}: not a readable OpenEXR file ({exc})") from None


#: a negative variance this close to 0 (relative to the pixel's squared value) is float rounding
#: of E[x²] − E[x]² in the tool that wrote it, and reads as 0; anything below is refused
VARIANCE_ROUNDING = 8 * float(np.finfo(np.float32).eps)


def read_exr(path, with_layers: bool = False):
    """Read an EXR written by us, by Mitsuba or by another tool.

    Accepted: HALF or FLOAT channels R, G, B (an A channel is ignored), X, Y, Z (converted to
    linear sRGB), a luminance channel Y, or any single channel (read as grey), plus a
    `variance.R/G/B` layer and AOV layers.
    Returns (image (H, W, 3) float32, variance (H, W, 3) float32 or None); with `with_layers`,
    also a dict of the other layers. Variance values of −0 or negative at float-rounding level
    (|v| ≤ VARIANCE_ROUNDING · value²) read as 0. Refused with an ImageError naming the file and
    channel: unreadable files, integer (UINT) colour channels, channels of different sizes,
    NaN or infinite values, and variances that are clearly negative.
    """
    import OpenEXR

    if not os.path.exists(path):
        raise ImageError(f"{path}: no such file")
    try:
        with OpenEXR.File(str(path), separate_channels=True) as f:
            raw = {name: c.pixels for name, c in f.channels().items()}
    except Exception as exc:  # OpenEXR raises plain exceptions with terse messages
        raise ImageError(f"{path}: not a readable OpenEXR file ({exc})") from None
    ch = _float_channels(path, raw)
    if all(c in ch for c in "RGB"):
        image = np.stack([ch["R"], ch["G"], ch["B"]], -1)
    elif all(c in ch for c in "XYZ"):
        # an xyz film (Mitsuba's pixel_format xyz/xyza): back to linear sRGB
        from .films.pixel_formats import xyz_to_srgb

        image = xyz_to_srgb(np.stack([ch["X"], ch["Y"], ch["Z"]], -1))
    elif "Y" in ch or len(ch) == 1:
        grey = ch["Y"] if "Y" in ch else next(iter(ch.values()))
        image = np.repeat(grey[..., None], 3, -1)
    else:
        raise ImageError(f"{path}: has channels {', '.join(sorted(ch))}; expected R, G, B "
                         "(and optionally A), a luminance channel Y, or a single channel")
    _check_finite(path, "the image", image)
    variance = None
    if all(f"variance.{c}" in ch for c in "RGB"):
        variance = _checked_variance(path, np.stack([ch[f"variance.{c}"] for c in "RGB"], -1), image)
    if not with_layers:
        return image, variance
    # AOV layers: name.R/G/B (an A is ignored), name.X/Y/Z (Mitsuba's normals and positions,
    # moment's colours), name.U/V (uv), or a layer of one channel (name.Y, Mitsuba's depth
    # name.T)
    parts: dict[str, list[str]] = {}
    for name in ch:
        if "." in name:
            layer, c = name.rsplit(".", 1)
            if layer != "variance":
                parts.setdefault(layer, []).append(c)
    layers = {}
    for layer, cs in parts.items():
        for triple in ("RGB", "XYZ", "UV"):
            if all(k in cs for k in triple):
                layers[layer] = np.stack([ch[f"{layer}.{k}"] for k in triple], -1)
                break
        else:
            if len(cs) == 1:
                layers[layer] = ch[f"{layer}.{cs[0]}"]
    return image, variance, layers


def _float_channels(path, raw: dict) -> dict:
    """The channels as float32 (H, W) arrays, all of one size; integer channels are refused."""
    out, shape = {}, None
    for name, pixels in raw.items():
        pixels = np.asarray(pixels)
        if pixels.dtype.kind not in "f":
            raise ImageError(f"{path}: channel '{name}' holds {pixels.dtype} integers (an EXR "
                             "UINT channel), not HALF or FLOAT colour values")
        if pixels.ndim != 2:
            raise ImageError(f"{path}: channel '{name}' has shape {pixels.shape}, expected (H, W)")
        if shape is not None and pixels.shape != shape:
            raise ImageError(f"{path}: channel '{name}' is {pixels.shape[1]}x{pixels.shape[0]} but "
                             f"others are {shape[1]}x{shape[0]} (subsampled channels are not "
                             "supported)")
        shape = pixels.shape
        out[name] = pixels.astype(np.float32)
    if not out:
        raise ImageError(f"{path}: has no channels")
    return out


def _check_finite(path, what: str, values: np.ndarray) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0][:2])
        raise ImageError(f"{path}: {what} has {int(bad.sum())} NaN/Inf value(s) (first at row "
                         f"{row}, column {col})")


def _checked_variance(path, variance: np.ndarray, image: np.ndarray) -> np.ndarray:
    """The variance layer with −0 and rounding-level negatives set to 0; clearly negative or
    non-finite values are refused."""
    _check_finite(path, "the variance layer", variance)
    negative = variance < 0
    if negative.any():
        allowed = VARIANCE_ROUNDING * image.astype(np.float64) ** 2
        clearly = negative & (-variance.astype(np.float64) > allowed)
        if clearly.any():
            row, col, c = (int(i) for i in np.argwhere(clearly)[0])
            raise ImageError(f"{path}: the variance layer has {int(clearly.sum())} negative "
                             f"value(s) beyond float rounding (variance.{'RGB'[c]} = "
                             f"{float(variance[row, col, c]):.3g} at row {row}, column {col}): "
                             "not a variance")
    return np.maximum(variance, np.float32(0))


def linear_to_srgb(x: np.ndarray) -> np.ndarray:
    """The sRGB transfer curve on linear values in [0, 1] (values outside are clipped first)."""
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def to_srgb8(image: np.ndarray, exposure: float = 0.0) -> np.ndarray:
    """Tone-map a linear image (H, W, 3) to 8-bit sRGB (clip, no other curve), as Mitsuba's PNGs."""
    scaled = np.nan_to_num(np.asarray(image, np.float64) * 2.0**exposure, nan=0.0, posinf=1.0)
    return np.round(linear_to_srgb(scaled) * 255).astype(np.uint8)


def write_png(path, image: np.ndarray, exposure: float = 0.0, srgb: bool = True) -> None:
    """Write an 8-bit RGB PNG: linear input is sRGB-encoded, or `srgb=False` for data in [0, 1]."""
    img = np.asarray(image)
    if img.dtype != np.uint8:
        img = to_srgb8(img, exposure) if srgb else np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, -1)
    # Pillow directly: scikit-image's imsave would import scipy (about a second) for one PNG
    from PIL import Image

    with atomic_path(path) as tmp:
        Image.fromarray(np.ascontiguousarray(img)).save(tmp, format="PNG")

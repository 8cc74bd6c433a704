"""Writing a render to disk so that nothing is lost: the destination is checked before the
render starts, files appear whole or not at all (`imageio.atomic_path`), the EXR header carries
the render history (so the image can be resumed), and a write that fails at the end puts the
image in the temporary folder instead of dropping it."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from ..imageio import ImageError, write_exr, write_png
from .history import RANDOMISATION_LAYER, header_for


def check_destination(exr: Path) -> None:
    """ImageError now, before any rendering, if `exr` (and the PNG beside it) cannot be written:
    its folder cannot be created, is not writable, or the name is taken by a folder."""
    folder = exr.parent if str(exr.parent) else Path(".")
    for above in (folder, *folder.parents):
        if above.exists() and not above.is_dir():
            raise ImageError(f"{exr}: {above} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ImageError(f"{exr}: cannot create the folder {folder} ({exc.strerror or exc})") \
            from None
    for path in (exr, exr.with_suffix(".png")):
        if path.is_dir():
            raise ImageError(f"{path}: is a folder, not a file name")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ImageError(f"{exr}: the folder {folder} is not writable")


def _layers(result):
    """(image (H, W, 3), variance or None, {name: layer}, {channel: (H, W)}, preview (H, W, 3))
    as the EXR stores them: Mitsuba's layout, R, G, B then every other channel under its own
    name (`moment`'s `name.X` and `m2_name.X`, `aov`'s `dd.T`), plus our variance layer."""
    reps = getattr(result, "randomisations", None)
    # a correlated sampler's K randomisation means: what a resumed render needs
    layers = {} if reps is None else {f"{RANDOMISATION_LAYER}{r}": m[..., :3]
                                      for r, m in enumerate(reps)}
    if result.channels[:3] == ("R", "G", "B"):
        extra = {c: result.image[..., i] for i, c in enumerate(result.channels) if i >= 3}
        return (result.image[..., :3], result.variance[..., :3], layers, extra,
                result.image[..., :3])
    # a bare `aov`: Mitsuba writes a black R, G, B; the preview shows the first AOV
    extra = {c: result.image[..., i] for i, c in enumerate(result.channels)}
    image = np.zeros(result.image.shape[:2] + (3,), np.float32)
    first = result.image[..., :3]
    preview = first if first.shape[-1] == 3 else np.repeat(first[..., :1], 3, -1)
    return image, None, {}, extra, preview


def _film_format(film, image, variance, extra):
    """The colour channels as the film's pixel_format asks (rgb: unchanged), alpha from the
    rendered `A` channel. Returns (image or None, variance or None, extra channels)."""
    from ..films.pixel_formats import format_channels

    fmt = getattr(film, "pixel_format", "rgb")
    if fmt == "rgb":
        return image, variance, extra
    alpha = extra.pop("A", None)
    planes = format_channels(fmt, image, alpha)
    if fmt == "rgba":
        return image, variance, {"A": planes["A"], **extra}
    return None, None, {**planes, **extra}


def save_render(result, exr: Path, preview=None, film=None) -> tuple[Path, Path]:
    """Write `result` as exr and the PNG preview beside it; returns the paths written.
    `preview(image)` shapes the PNG's pixels (exposure, tone curve: `renderer.tonemap`).
    film: the scene's film, whose pixel_format and component_format shape the EXR (default rgb,
    float32).

    ImageError if the image is not finite, or if the files cannot be written — then the
    image is saved under the temporary folder and the message says where.
    """
    image, variance, layers, extra, shown = _layers(result)
    if not np.isfinite(result.image).all():
        raise ImageError(f"the render produced NaN/Inf pixels; not writing {exr}")
    image, variance, extra = _film_format(film, image, variance, extra)
    half = bool(getattr(film, "half", False))
    header = header_for(result.history) if result.history else None
    try:
        write_exr(exr, image, variance, layers=layers, header=header, channels=extra, half=half)
        png = exr.with_suffix(".png")
        write_png(png, shown if preview is None else preview(shown))
        return exr, png
    except ImageError as exc:
        fd, rescue = tempfile.mkstemp(prefix=f"{exr.stem}-", suffix=".exr")
        os.close(fd)
        write_exr(rescue, image, variance, layers=layers, header=header, channels=extra,
                  half=half)
        raise ImageError(f"{exc}; what was rendered is saved in {rescue}") from None

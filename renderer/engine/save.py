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
    """(image (H, W, 3), variance or None, {name: layer}) as the EXR stores them."""
    if result.channels[:3] == ("R", "G", "B"):
        reps = getattr(result, "randomisations", None)
        # a correlated sampler's K randomisation means: what a resumed render needs
        layers = {} if reps is None else {f"{RANDOMISATION_LAYER}{r}": m for r, m in enumerate(reps)}
        return result.image, result.variance, layers
    # AOVs: the first three channels become R, G, B, all of them are kept as named layers
    names = dict.fromkeys(c.split(".")[0] for c in result.channels)
    layers = {name: np.squeeze(result.layer(name)) for name in names}
    return result.image[..., :3], None, layers


def save_render(result, exr: Path, preview=None) -> tuple[Path, Path]:
    """Write `result` as exr and the PNG preview beside it; returns the paths written.
    `preview(image)` shapes the PNG's pixels (exposure, tone curve: `renderer.tonemap`).

    ImageError if the image is not finite, or if the files cannot be written — then the
    image is saved under the temporary folder and the message says where.
    """
    image, variance, layers = _layers(result)
    if not np.isfinite(image).all():
        raise ImageError(f"the render produced NaN/Inf pixels; not writing {exr}")
    header = header_for(result.history) if result.history else None
    try:
        write_exr(exr, image, variance, layers=layers, header=header)
        png = exr.with_suffix(".png")
        write_png(png, image if preview is None else preview(image))
        return exr, png
    except ImageError as exc:
        fd, rescue = tempfile.mkstemp(prefix=f"{exr.stem}-", suffix=".exr")
        os.close(fd)
        write_exr(rescue, image, variance, layers=layers, header=header)
        raise ImageError(f"{exc}; what was rendered is saved in {rescue}") from None

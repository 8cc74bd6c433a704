"""hdrfilm's `pixel_format`s: which channels the EXR holds, made from the rendered colour (linear
sRGB) and alpha, as Mitsuba's rgb variants write them."""
from __future__ import annotations

import numpy as np

#: the EXR channels of each pixel format, in Mitsuba's order
PIXEL_FORMATS = {"rgb": ("R", "G", "B"), "rgba": ("R", "G", "B", "A"),
                 "luminance": ("Y",), "luminance_alpha": ("Y", "A"),
                 "xyz": ("X", "Y", "Z"), "xyza": ("X", "Y", "Z", "A")}

#: linear sRGB (Rec. 709 primaries, D65 white) to CIE XYZ; the middle row is the luminance
SRGB_TO_XYZ = np.array([[0.412453, 0.357580, 0.180423],
                        [0.212671, 0.715160, 0.072169],
                        [0.019334, 0.119193, 0.950227]], np.float32)


def has_alpha(pixel_format: str) -> bool:
    return "A" in PIXEL_FORMATS[pixel_format]


def format_channels(pixel_format: str, rgb: np.ndarray, alpha: np.ndarray | None) -> dict:
    """{channel name: (H, W) float32} of `pixel_format` from rgb (H, W, 3) and alpha (H, W)."""
    xyz = np.einsum("ij,hwj->hwi", SRGB_TO_XYZ, rgb.astype(np.float32))
    planes = {"R": rgb[..., 0], "G": rgb[..., 1], "B": rgb[..., 2],
              "X": xyz[..., 0], "Y": xyz[..., 1], "Z": xyz[..., 2]}
    if alpha is not None:
        planes["A"] = alpha
    return {c: np.ascontiguousarray(planes[c], np.float32) for c in PIXEL_FORMATS[pixel_format]}


def xyz_to_srgb(xyz: np.ndarray) -> np.ndarray:
    """The inverse of SRGB_TO_XYZ on (H, W, 3): how a reader gets colour back from X, Y, Z."""
    return np.einsum("ij,hwj->hwi", np.linalg.inv(SRGB_TO_XYZ.astype(np.float64)),
                     xyz.astype(np.float64)).astype(np.float32)

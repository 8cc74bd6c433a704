"""Tone mapping for the PNG preview: exposure and a curve from scene radiance to display [0, 1].

The EXR keeps the linear radiance untouched; only the 8-bit sRGB preview is tone-mapped.
`exposure` is in stops (the image is multiplied by 2^exposure first). Curves:

- `clip`:     no curve, values above 1 clip (what Mitsuba's PNG output does; the default);
- `reinhard`: L/(1 + L) on the luminance L, colours scaled with it (Reinhard et al. 2002):
              highlights roll off instead of clipping, hue is kept;
- `aces`:     Narkowicz's fit of the ACES filmic curve, per channel:
              x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14).
"""
from __future__ import annotations

import numpy as np

__all__ = ["TONEMAPS", "tonemap"]

TONEMAPS = ("clip", "reinhard", "aces")

# Rec. 709 / sRGB luminance weights of linear R, G, B
_LUMINANCE = np.array([0.2126, 0.7152, 0.0722], np.float64)


def tonemap(image: np.ndarray, exposure: float = 0.0, curve: str = "clip") -> np.ndarray:
    """Linear (H, W, 3) radiance -> linear display values (H, W, 3) float64 in [0, 1]."""
    if curve not in TONEMAPS:
        raise ValueError(f"unknown tonemap '{curve}'; choose one of {', '.join(TONEMAPS)}")
    x = np.nan_to_num(np.asarray(image, np.float64), nan=0.0, posinf=0.0, neginf=0.0)
    x = np.maximum(x, 0.0) * 2.0 ** float(exposure)
    if curve == "reinhard":
        lum = x[..., :3] @ _LUMINANCE
        scale = np.where(lum > 0, 1.0 / (1.0 + lum), 1.0)
        x = x * scale[..., None]
    elif curve == "aces":
        x = x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)
    return np.clip(x, 0.0, 1.0)

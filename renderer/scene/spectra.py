"""Spectra in a scene file converted to linear sRGB, the way Mitsuba 3's rgb variants do it.

A `<spectrum>` is a constant, wavelength:value pairs (`400:0.1, 500:0.2`), or a `.spd` file of
such pairs. What it becomes depends on what the plugin reads (`mode`):

- "reflectance" (albedos, tints): the spectrum times D65, integrated against the CIE 1931
  observer, to sRGB, clamped to [0, 1]; a constant v stays v.
- "emission" (radiance, intensity, irradiance of emitters): integrated without D65, negatives
  clamped; a constant v becomes v·(1.20479, 0.94829, 0.90892), the rgb of a flat emission
  spectrum in Mitsuba's rgb variants.
- "unbounded" (eta, k, roughness): as reflectance, only negatives clamped.

A `blackbody` (`<spectrum type="blackbody">`, emission only) is Planck's law in W/(m²·sr·nm),
Mitsuba's unit, between wavelength_min and wavelength_max (default 360..830 nm), converted as
an emission spectrum. Mitsuba's rgb variants load it but refuse to render it ("not implemented
for non-spectral modes"); its spectral variants sample it per wavelength.

The integration: 1000 points λ_i = 360 + i·470/999 nm; the spectrum and the CIE tables are
interpolated linearly, and are 0 outside the spectrum's first..last wavelength; the sum is
scaled by 470/(106.7502593994140625·1000) and taken from XYZ to linear sRGB.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .cie import CIE_1931_D65
from .errors import SceneError

__all__ = ["MODES", "spectrum_to_rgb", "constant_to_rgb", "read_spd", "planck", "blackbody_to_rgb"]

MODES = ("reflectance", "emission", "unbounded")

#: a flat emission spectrum of value 1, in the rgb variants' linear sRGB
FLAT_EMISSION_RGB = np.array([1.20479, 0.94829, 0.90892])

XYZ_TO_SRGB = np.array([[3.240479, -1.537150, -0.498535],
                        [-0.969256, 1.875991, 0.041556],
                        [0.055648, -0.204043, 1.057311]])

_LAMBDA = 360.0 + np.arange(1000) * (470.0 / 999.0)
_CMF = np.stack([np.interp(_LAMBDA, CIE_1931_D65[:, 0], CIE_1931_D65[:, k]) for k in (1, 2, 3)])
_D65 = np.interp(_LAMBDA, CIE_1931_D65[:, 0], CIE_1931_D65[:, 4])
_SCALE = 470.0 / (106.7502593994140625 * 1000.0)


def _finish(rgb: np.ndarray, mode: str) -> np.ndarray:
    if mode == "reflectance":
        return np.clip(rgb, 0.0, 1.0)
    return np.maximum(rgb, 0.0)


def spectrum_to_rgb(wavelengths, values, mode: str = "reflectance") -> np.ndarray:
    """Linear sRGB (3,) of a spectrum given at increasing `wavelengths` (nm)."""
    wl = np.asarray(wavelengths, np.float64)
    v = np.asarray(values, np.float64)
    s = np.interp(_LAMBDA, wl, v, left=0.0, right=0.0)
    if mode != "emission":
        s = s * _D65
    xyz = (_CMF * s).sum(1) * _SCALE
    return _finish(XYZ_TO_SRGB @ xyz, mode)


#: Planck's law: h (J·s), c (m/s), k (J/K), the SI values
_H, _C, _K = 6.62607015e-34, 2.99792458e8, 1.380649e-23


def planck(wavelengths_nm, temperature: float) -> np.ndarray:
    """Spectral radiance of a black body, L_λ = 2hc²/λ⁵ / (exp(hc/(λkT)) − 1), in W/(m²·sr·nm)
    at `wavelengths_nm` (nm) for `temperature` (K)."""
    lam = np.asarray(wavelengths_nm, np.float64) * 1e-9
    with np.errstate(over="ignore"):
        per_metre = 2.0 * _H * _C ** 2 / lam ** 5 / np.expm1(_H * _C / (lam * _K * temperature))
    return per_metre * 1e-9


def blackbody_to_rgb(temperature: float, wavelength_min: float = 360.0,
                     wavelength_max: float = 830.0) -> np.ndarray:
    """Linear sRGB (3,) of a black body's emission (Planck's law, 0 outside the range),
    integrated at the same points as every emission spectrum."""
    inside = (_LAMBDA >= wavelength_min) & (_LAMBDA <= wavelength_max)
    s = np.where(inside, planck(_LAMBDA, temperature), 0.0)
    return _finish(XYZ_TO_SRGB @ ((_CMF * s).sum(1) * _SCALE), "emission")


def constant_to_rgb(value: float, mode: str = "reflectance") -> np.ndarray:
    """Linear sRGB (3,) of a constant spectrum."""
    if mode == "emission":
        return float(value) * FLAT_EMISSION_RGB
    return np.full(3, float(value))


def check_pairs(pairs) -> tuple[np.ndarray, np.ndarray]:
    """(wavelengths, values) of at least two λ:v pairs with strictly increasing λ."""
    a = np.asarray(pairs, np.float64).reshape(-1, 2)
    if len(a) < 2:
        raise SceneError("a spectrum of wavelength:value pairs needs at least two of them")
    if np.any(np.diff(a[:, 0]) <= 0):
        raise SceneError("the wavelengths of a spectrum must be strictly increasing, got "
                         f"{', '.join(f'{x:g}' for x in a[:, 0])}")
    return a[:, 0], a[:, 1]


def read_spd(path: Path, shown: str) -> tuple[np.ndarray, np.ndarray]:
    """Wavelength/value pairs from a spectrum file, read as Mitsuba reads it.

    One pair per line separated by whitespace; lines starting with '#' and empty lines are
    skipped; anything else (an indented '#', a line of blanks, commas) is an error.
    """
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise SceneError(f"cannot read the spectrum file '{shown}': {e.strerror or e}") from None
    pairs = []
    for number, line in enumerate(text.splitlines(), 1):
        if line == "" or line.startswith("#"):
            continue
        parts = line.split()
        try:
            if len(parts) != 2 or "," in line:
                raise ValueError
            pairs.append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise SceneError(f"spectrum file '{shown}', line {number}: expected two numbers "
                             f"'wavelength value', got {line!r}") from None
    return check_pairs(pairs)

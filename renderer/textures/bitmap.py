"""Mitsuba's `bitmap` texture: an image looked up at uv, bilinear or nearest, with wrap modes.

Conventions (Mitsuba 3's, checked against it):
- u runs along the columns (u = 0 the left edge), v along the rows with v = 0 the **top** row;
- `to_uv` is an affine map applied to uv before the lookup (the x, y and translation parts of
  a 4×4 transform);
- texel i covers [i, i+1)/res and is centred at (i + ½)/res: bilinear filtering blends the
  four texels around p = uv·res − ½; nearest takes floor(uv·res);
- wrapping acts on the integer texel index: `repeat` (default) takes it modulo res, so at
  u = 0 the last and first columns are averaged; `mirror` reflects it, `clamp` clips it;
- integer images are sRGB-decoded per texel before filtering, unless `raw` (see image_files);
- the scalar lookup `eval_1` of an rgb image is its luminance, and `mean` is the mean luminance;
- `sample_position` draws uv in proportion to the luminance, as Mitsuba's bitmap does: nearest
  filtering by texel (piecewise constant), bilinear by the bilinear patches between texel
  centres (`patch_distribution`), so that the density is luminance(uv) / mean luminance. The
  patches wrap around as `repeat` does; with `clamp` or `mirror` the density is still the
  repeat-mode interpolant's (Mitsuba reports its own mode's value / mean instead, which is not
  the density it samples). With a `to_uv` other than the identity the points are uniform in uv
  (Mitsuba then samples the untransformed image, whose support need not cover the lookup's).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.properties import located
from .base import LUMINANCE, Texture
from .image_files import read_texture_image
from .patch_distribution import PatchDistribution

FILTERS = ("bilinear", "nearest")
WRAP_MODES = ("repeat", "mirror", "clamp")


def wrap_index(i: np.ndarray, size: int, mode: str) -> np.ndarray:
    """Integer texel indices i (any shape) folded into [0, size) by the wrap mode."""
    if mode == "repeat":
        return np.mod(i, size)
    if mode == "clamp":
        return np.clip(i, 0, size - 1)
    # mirror: the pattern 0 … size−1, size−1 … 0 repeats with period 2·size
    j = np.mod(i, 2 * size)
    return np.where(j >= size, 2 * size - 1 - j, j)


def uv_transform(matrix) -> np.ndarray:
    """The 2×3 affine map [A | b] of a 4×4 or 3×3 `to_uv` matrix (identity for None)."""
    if matrix is None:
        return np.array([[1, 0, 0], [0, 1, 0]], np.float64)
    m = np.asarray(matrix, np.float64)
    if m.shape == (4, 4):
        return np.array([[m[0, 0], m[0, 1], m[0, 3]], [m[1, 0], m[1, 1], m[1, 3]]])
    if m.shape == (3, 3):
        return m[:2].copy()
    raise ValueError(f"to_uv must be a 4×4 or 3×3 matrix, got shape {m.shape}")


def _to_uv_transform(affine):
    """The 2×3 map as Mitsuba's 4×4 to_uv transform."""
    from ..scene.export import transform

    m = np.eye(4)
    m[0, :2], m[0, 3] = affine[0, :2], affine[0, 2]
    m[1, :2], m[1, 3] = affine[1, :2], affine[1, 2]
    return transform(m)


def apply_uv_transform(affine: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """uv (2, n) float32 mapped by the 2×3 affine map."""
    if np.array_equal(affine, [[1, 0, 0], [0, 1, 0]]):
        return uv
    a = affine.astype(np.float32)
    return (a[:, :2] @ uv + a[:, 2:]).astype(np.float32)


@register("texture", "bitmap")
class Bitmap(Texture):
    """A texture from an image file (or an array of linear texels).

    filename: PNG/JPEG/BMP/TGA/PPM (sRGB-decoded unless `raw`), EXR/HDR/PFM (linear); or
    data: texels (H, W, C) linear float, C = 1 or 3, row 0 at v = 0.
    filter_type: "bilinear" (default) or "nearest"; wrap_mode: "repeat" (default), "mirror",
    "clamp"; to_uv: 4×4 (or 3×3) affine transform applied to uv before the lookup.
    Differences from Mitsuba: no mipmaps (Mitsuba has none either), alpha is dropped.

    Parameters:
    - filename (string): the image, resolved against the scene file's folder
    - filter_type (string, "bilinear"): "bilinear" or "nearest"
    - wrap_mode (string, "repeat"): "repeat", "mirror" or "clamp"
    - raw (boolean, false): do not sRGB-decode 8- and 16-bit images
    - to_uv (transform, identity): affine map applied to uv before the lookup
    """

    def __init__(self, filename=None, data=None, filter_type: str = "bilinear",
                 wrap_mode: str = "repeat", raw: bool = False, to_uv=None):
        if (filename is None) == (data is None):
            raise ValueError("a bitmap needs exactly one of filename or data")
        if filter_type not in FILTERS:
            raise ValueError(f"filter_type {filter_type!r} is not one of {', '.join(FILTERS)}")
        if wrap_mode not in WRAP_MODES:
            raise ValueError(f"wrap_mode {wrap_mode!r} is not one of {', '.join(WRAP_MODES)}")
        if filename is not None:
            data = read_texture_image(filename, raw=raw)
        data = np.asarray(data, np.float32)
        if data.ndim == 2:
            data = data[:, :, None]
        if data.ndim != 3 or data.shape[2] not in (1, 3):
            raise ValueError(f"bitmap texels must be (H, W, 1) or (H, W, 3), got shape {data.shape}")
        self.filename = None if filename is None else str(filename)
        self.data = np.ascontiguousarray(data)
        self.height, self.width, self.channels = data.shape
        self.filter_type, self.wrap_mode, self.raw = filter_type, wrap_mode, bool(raw)
        self.to_uv = uv_transform(to_uv)
        # texels as (C, H·W) so a lookup is one np.take per corner
        self._flat = self.data.reshape(-1, self.channels).T.copy()
        lum = self.data[:, :, 0] if self.channels == 1 else self.data @ LUMINANCE
        self._flat_lum = lum.reshape(-1).astype(np.float32)
        self._mean = float(lum.mean())
        self._max = float(lum.max()) if self.channels == 1 else float(self.data.max())

    def __repr__(self):
        src = self.filename or f"array {self.width}×{self.height}"
        return f"Bitmap({src}, {self.filter_type}, {self.wrap_mode})"

    @classmethod
    def from_props(cls, props):
        filename = props.string("filename")
        # resolved as Mitsuba does: the main scene file's folder and its <path> folders
        path = props.where.resolve_file(filename)
        kwargs = dict(filter_type=props.string("filter_type", "bilinear", choices=FILTERS),
                      wrap_mode=props.string("wrap_mode", "repeat", choices=WRAP_MODES),
                      raw=props.bool("raw", False), to_uv=props.matrix("to_uv"))
        with located(props.at("filename")):
            return cls(path, **kwargs)

    def to_mitsuba(self) -> dict:
        if self.filename is None:
            raise ValueError("a bitmap made from an array has no file for Mitsuba; write it first")
        return {"type": "bitmap", "filename": self.filename, "filter_type": self.filter_type,
                "wrap_mode": self.wrap_mode, "raw": self.raw, "to_uv": _to_uv_transform(self.to_uv)}

    def mean(self):
        return self._mean

    def max(self):
        return self._max

    def eval(self, uv):
        v = self._lookup(self._flat, uv)
        return np.repeat(v, 3, axis=0) if self.channels == 1 else v

    def eval_1(self, uv):
        return self._lookup(self._flat_lum[None, :], uv)[0]

    # -- sampling uv in proportion to the luminance -------------------------------------------
    def _position_distribution(self) -> PatchDistribution | None:
        """The luminance's patches (built on first use); None where uv is sampled uniformly."""
        if not np.array_equal(self.to_uv, [[1, 0, 0], [0, 1, 0]]):
            return None
        if getattr(self, "_patches", None) is None:
            lum = self._flat_lum.reshape(self.height, self.width).astype(np.float64)
            if self.filter_type == "nearest":
                corners = np.stack([lum] * 4)
            else:
                # cell (j, i) spans the texel centres i, i + 1 and rows j, j + 1, wrapping
                right, down = np.roll(lum, -1, 1), np.roll(lum, -1, 0)
                corners = np.stack([lum, right, down, np.roll(right, -1, 0)])
            self._patches = PatchDistribution(corners)
        return self._patches

    def sample_position(self, u):
        patches = self._position_distribution()
        if patches is None or patches.black:
            return super().sample_position(u)
        j, i, fx, fy, pdf = patches.sample(u)
        shift = 0.0 if self.filter_type == "nearest" else 0.5
        uv = np.stack([np.mod((i + shift + fx) / self.width, 1.0),
                       np.mod((j + shift + fy) / self.height, 1.0)]).astype(np.float32)
        # the density of the float32 uv returned (rounding may cross a cell edge)
        return uv, self.pdf_position(uv)

    def pdf_position(self, uv):
        patches = self._position_distribution()
        if patches is None or patches.black:
            return super().pdf_position(uv)
        uv = np.asarray(uv, np.float64)
        shift = 0.0 if self.filter_type == "nearest" else 0.5
        x = np.mod(uv[0], 1.0) * self.width - shift
        y = np.mod(uv[1], 1.0) * self.height - shift
        i, j = np.floor(x), np.floor(y)
        fx, fy = x - i, y - j
        i = np.mod(i.astype(np.int64), self.width)
        j = np.mod(j.astype(np.int64), self.height)
        return patches.density(j, i, fx, fy).astype(np.float32)

    def eval_1_grad(self, uv):
        """(∂f/∂u, ∂f/∂v) (2, n) of the scalar lookup: the exact derivative of the bilinear
        interpolant inside the texel cell (times the resolution, and through `to_uv` by the
        transpose of its linear part); 0 with nearest filtering, which is piecewise constant."""
        uv = self._need_uv(uv)
        if self.filter_type == "nearest":
            return np.zeros((2, uv.shape[1]), np.float32)
        uv = apply_uv_transform(self.to_uv, uv)
        (v00, v10, v01, v11), fx, fy = self._corners(self._flat_lum[None, :], uv)
        # partials per texel step along x (u) and y (v)
        dx = (1 - fy) * (v10 - v00)[0] + fy * (v11 - v01)[0]
        dy = (1 - fx) * (v01 - v00)[0] + fx * (v11 - v10)[0]
        dx, dy = dx.astype(np.float64) * self.width, dy.astype(np.float64) * self.height
        a = self.to_uv[:, :2]
        return np.stack([a[0, 0] * dx + a[1, 0] * dy, a[0, 1] * dx + a[1, 1] * dy]).astype(np.float32)

    def _corners(self, table: np.ndarray, uv):
        """The four texels (C, n) around uv (after `to_uv`) for bilinear filtering (x0y0, x1y0,
        x0y1, x1y1) and the weights fx, fy (n,) of the second column and row."""
        w, h = self.width, self.height
        x = uv[0].astype(np.float64) * w - 0.5
        y = uv[1].astype(np.float64) * h - 0.5
        x0, y0 = np.floor(x), np.floor(y)
        fx, fy = (x - x0).astype(np.float32), (y - y0).astype(np.float32)
        x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
        ix0, ix1 = wrap_index(x0, w, self.wrap_mode), wrap_index(x0 + 1, w, self.wrap_mode)
        iy0, iy1 = wrap_index(y0, h, self.wrap_mode) * w, wrap_index(y0 + 1, h, self.wrap_mode) * w
        return ((np.take(table, iy0 + ix0, axis=1), np.take(table, iy0 + ix1, axis=1),
                 np.take(table, iy1 + ix0, axis=1), np.take(table, iy1 + ix1, axis=1)), fx, fy)

    def _lookup(self, table: np.ndarray, uv) -> np.ndarray:
        """Filtered values (C, n) float32 of `table` (C, H·W) at uv (2, n)."""
        uv = apply_uv_transform(self.to_uv, self._need_uv(uv))
        w, h = self.width, self.height
        x = uv[0].astype(np.float64) * w
        y = uv[1].astype(np.float64) * h
        if self.filter_type == "nearest":
            ix = wrap_index(np.floor(x).astype(np.int64), w, self.wrap_mode)
            iy = wrap_index(np.floor(y).astype(np.int64), h, self.wrap_mode)
            return np.take(table, iy * w + ix, axis=1)
        # bilinear: the four texel centres around p = uv·res − ½
        (v00, v10, v01, v11), fx, fy = self._corners(table, uv)
        top = v00 * (1 - fx) + v10 * fx
        bottom = v01 * (1 - fx) + v11 * fx
        return (top * (1 - fy) + bottom * fy).astype(np.float32)

"""Mitsuba's `gridvolume`: values on a regular voxel grid, read from a binary `.vol` file.

The grid fills the unit cube [0, 1]³ of its local space, mapped into the world by `to_world`;
voxel (i, j, k) of an (xres, yres, zres) grid is centred at ((i + ½)/xres, (j + ½)/yres,
(k + ½)/zres). Between centres `trilinear` filtering interpolates (`nearest` takes the closest
voxel); beyond the outermost centres `clamp` (the default) repeats the edge values.

The `.vol` format (little-endian): bytes 0–2 'VOL', 3 the version (3), 4–7 int32 encoding
(1 = float32), 8–19 int32 xres, yres, zres, 20–23 int32 channels (1, 3 or 6), 24–47 six float32
(a bounding box, which Mitsuba 3 ignores in favour of to_world), then the float32 data, the
value of channel c of voxel (x, y, z) at index ((z·yres + y)·xres + x)·channels + c.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..registry import register
from .base import Volume

FILTERS = ("trilinear", "nearest")
WRAP_MODES = ("clamp", "repeat", "mirror")


def read_vol(path) -> np.ndarray:
    """The grid of a `.vol` file as (zres, yres, xres, channels) float32; a ValueError naming
    the file and the problem for anything that is not a float32 grid volume."""
    path = Path(path)
    data = path.read_bytes()
    if len(data) < 48 or data[:3] != b"VOL":
        raise ValueError(f"{path}: not a .vol grid volume (expected the bytes 'VOL' and a 48-byte header)")
    version = data[3]
    if version != 3:
        raise ValueError(f"{path}: .vol version {version} is not supported (only version 3)")
    encoding, xres, yres, zres, channels = np.frombuffer(data, "<i4", 5, 4)
    if encoding != 1:
        raise ValueError(f"{path}: .vol encoding {encoding} is not supported (only 1, float32)")
    if channels not in (1, 3, 6) or min(xres, yres, zres) < 1:
        raise ValueError(f"{path}: bad .vol header: resolution {xres}×{yres}×{zres}, {channels} channels")
    count = int(xres) * int(yres) * int(zres) * int(channels)
    if len(data) < 48 + 4 * count:
        raise ValueError(f"{path}: the .vol file is truncated: {len(data) - 48} bytes of data for "
                         f"{count} float32 values")
    grid = np.frombuffer(data, "<f4", count, 48).reshape(zres, yres, xres, channels)
    if not np.all(np.isfinite(grid)):
        raise ValueError(f"{path}: the .vol grid holds NaN or infinite values")
    return grid.astype(np.float32)


def write_vol(path, grid: np.ndarray, bbox=((0, 0, 0), (1, 1, 1))) -> None:
    """Write a (zres, yres, xres[, channels]) grid as a version-3 float32 `.vol` file."""
    g = np.asarray(grid, np.float32)
    if g.ndim == 3:
        g = g[..., None]
    zres, yres, xres, channels = g.shape
    header = b"VOL" + bytes([3]) + np.array([1, xres, yres, zres, channels], "<i4").tobytes()
    header += np.asarray(bbox, "<f4").reshape(6).tobytes()
    Path(path).write_bytes(header + g.astype("<f4").tobytes())


@register("volume", "gridvolume")
class GridVolume(Volume):
    """Mitsuba's `gridvolume`: values on a voxel grid from a `.vol` file, filling the unit cube
    placed by to_world. In memory: grid (zres, yres, xres, channels).

    Parameters:
    - filename (string, required): the .vol file (relative to the scene file)
    - filter_type (string, trilinear): trilinear or nearest
    - wrap_mode (string, clamp): how lookups beyond the outer voxel centres find their
      neighbours: clamp (the edge voxel), repeat (the opposite side), mirror (reflected)
    - to_world (transform, identity): where the unit cube goes
    """

    @classmethod
    def from_props(cls, props):
        from ..scene.properties import located
        filename = props.string("filename")
        filter_type = props.string("filter_type", "trilinear", FILTERS)
        wrap_mode = props.string("wrap_mode", "clamp", WRAP_MODES)
        to_world = props.matrix("to_world")
        path = props.where.resolve_file(filename)
        try:
            grid = read_vol(path)
        except (OSError, ValueError) as e:
            raise props.at("filename").error(f"cannot read the grid volume: {e}") from None
        with located(props.where):
            return cls(grid, to_world, filter_type, wrap_mode, filename=path)

    def __init__(self, grid, to_world=None, filter_type="trilinear", wrap_mode="clamp", filename=None):
        g = np.asarray(grid, np.float32)
        if g.ndim == 3:
            g = g[..., None]
        if g.ndim != 4 or g.shape[-1] not in (1, 3):
            raise ValueError(f"a grid volume needs (z, y, x, 1|3) values, got shape {g.shape}")
        if filter_type not in FILTERS:
            raise ValueError(f"filter_type {filter_type!r} is not one of {', '.join(FILTERS)}")
        if wrap_mode not in WRAP_MODES:
            raise ValueError(f"wrap_mode {wrap_mode!r} is not supported; supported: {', '.join(WRAP_MODES)}")
        self.grid = g
        self.channels = g.shape[-1]
        self.res = np.array([g.shape[2], g.shape[1], g.shape[0]])      # x, y, z
        self.place(to_world)
        self.filter_type, self.wrap_mode, self.filename = filter_type, wrap_mode, filename
        self._max = float(g.max())
        self._flat = g.reshape(-1, self.channels)

    def __repr__(self):
        return f"GridVolume({'×'.join(map(str, self.res))}, {self.channels} channels, {self.filter_type})"

    def max(self):
        return self._max

    def _wrap(self, i, r):
        """Voxel indices i (n,) int64 brought into [0, r) by the wrap mode."""
        if self.wrap_mode == "repeat":
            return np.mod(i, r)
        if self.wrap_mode == "mirror":
            m = np.mod(i, 2 * r)
            return np.where(m < r, m, 2 * r - 1 - m)
        return np.clip(i, 0, r - 1)

    def _voxels(self, ix, iy, iz):
        xr, yr, zr = self.res
        idx = (self._wrap(iz, zr) * yr + self._wrap(iy, yr)) * xr + self._wrap(ix, xr)
        return self._flat[idx].T                                     # (channels, n)

    def eval(self, p):
        q = self.local(p)
        # continuous voxel coordinates: centres at integers
        c = q * self.res[:, None] - 0.5
        if self.filter_type == "nearest":
            i = np.floor(c + 0.5).astype(np.int64)
            return self._voxels(i[0], i[1], i[2]).astype(np.float32)
        base = np.floor(c).astype(np.int64)
        f = c - base
        out = np.zeros((self.channels, q.shape[1]))
        for dz in (0, 1):
            wz = f[2] if dz else 1 - f[2]
            for dy in (0, 1):
                wy = f[1] if dy else 1 - f[1]
                for dx in (0, 1):
                    wx = f[0] if dx else 1 - f[0]
                    out += (wx * wy * wz) * self._voxels(base[0] + dx, base[1] + dy, base[2] + dz)
        return out.astype(np.float32)

    def to_mitsuba(self) -> dict:
        if self.filename is None:
            raise ValueError("a grid volume built in memory has no file to export; write it with write_vol")
        from ..scene.export import transform
        return {"type": "gridvolume", "filename": str(self.filename), "filter_type": self.filter_type,
                "wrap_mode": self.wrap_mode, "to_world": transform(self.to_world)}

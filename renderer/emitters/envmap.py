"""Mitsuba's `envmap`: an environment of radiance read from a latitude–longitude image, and a
sampler that draws directions in proportion to it (chapter 9's NEE and MIS).

Orientation (Mitsuba 3's, checked against it): a direction d in the emitter's local frame
(world directions go through to_world⁻¹) has

    u = atan2(d_x, −d_z) / 2π  (mod 1),     v = arccos(d_y) / π,

so +Y is up (v = 0, the image's top row), u = 0 looks along −Z, ¼ along +X, ½ along +Z and
¾ along −X. to_world must be orthogonal (a rotation, or a rotation with a mirror, which Mitsuba
turns the map by consistently). A scale or a shear is refused: Mitsuba then reads the map at
the un-normalised A⁻¹d (v = arccos of a clamped, unscaled y) while its sampler returns the
un-normalised A·d(u, v) with the unit-frame density, so its lookup and its sampler are two
different maps (in one probe, a diffuse plane under a uniform scale 2 renders 1.75 with emitter
sampling and 0.84 with BSDF sampling in Mitsuba 3.9): there is no single environment to match. The radiance is the bilinear interpolation of the texels × `scale`: texel centres
in u sit at (i + ½)/W and wrap around, while rows are corner-aligned in v, row y at v = y/(H − 1).

Sampling, as Mitsuba 3 does it: the density in (u, v) is proportional to the bilinear
interpolation of luminance × sin θ over the W × (H − 1) cells between texel centres (u) and
rows (v), whose corner values are each texel's luminance times the sine of its row's angle,
θ_y = π·y/(H − 1). Those bilinear patches are drawn by `PatchDistribution` (a cell by the
mean of its corners, then a point inside by the marginal and conditional of its bilinear
function), so p_uv is that interpolant over its integral. With dω = sin θ dθ dφ =
2π² sin θ du dv the density per steradian is

    p(ω) = p_uv(u, v) / (2π² sin θ)

(Mitsuba's `pdf_direction` to float32 rounding, tests/materials/test_envmap.py). A cell with
four black corners is never sampled and any other point has density > 0, so the estimator
stays unbiased wherever the map has light (the pole rows themselves have sin θ = 0, a set of
zero solid angle).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import transform
from ..scene.properties import located
from ..textures import LUMINANCE
from ..textures.image_files import read_texture_image
from ..textures.patch_distribution import PatchDistribution
from .base import DirectionSample, Emitter, EmitterFlags, environment_ray


def direction_to_uv(d: np.ndarray):
    """(u, v) (n,) float64 of local directions d (3, n)."""
    d = np.asarray(d, np.float64)
    u = np.mod(np.arctan2(d[0], -d[2]) / (2 * np.pi), 1.0)
    v = np.arccos(np.clip(d[1], -1.0, 1.0)) / np.pi
    return u, v


def uv_to_direction(u: np.ndarray, v: np.ndarray):
    """Local unit directions (3, n) float64 and sin θ (n,) for (u, v) (n,)."""
    theta, phi = np.pi * np.asarray(v, np.float64), 2 * np.pi * np.asarray(u, np.float64)
    sin_t = np.sin(theta)
    return np.stack([np.sin(phi) * sin_t, np.cos(theta), -np.cos(phi) * sin_t]), sin_t


@register("emitter", "envmap")
class EnvironmentMap(Emitter):
    """filename (EXR, HDR, PFM, or an 8-bit image, sRGB-decoded) or data (H, W, 3) linear rgb;
    scale (default 1); to_world (4×4, orthogonal: a rotation, possibly mirrored; default
    identity). At most one environment
    per scene, as in Mitsuba; radiance and sampling density are Mitsuba's.

    Parameters:
    - filename (string): the lat-long image, resolved against the scene file's folder
    - scale (float, 1.0): factor on the radiance
    - to_world (transform, identity): a rotation of the map, possibly with a mirror
    """

    flags = EmitterFlags.INFINITE
    #: the scene keeps it as its `environment` (at most one)
    is_environment = True
    #: radius of the scene's bounding sphere (set by `bind`)
    scene_radius = 1.0
    scene_center = np.zeros(3)

    def __init__(self, filename=None, data=None, scale=1.0, to_world=None):
        if (filename is None) == (data is None):
            raise ValueError("an envmap needs exactly one of filename or data")
        data = read_texture_image(filename) if filename is not None else np.asarray(data, np.float32)
        if data.ndim == 2:
            data = data[:, :, None]
        if data.shape[2] == 1:
            data = np.repeat(data, 3, axis=2)
        if data.ndim != 3 or data.shape[2] != 3 or data.shape[0] < 2 or data.shape[1] < 1:
            raise ValueError(f"an envmap needs an rgb image with at least 2 rows, got shape {data.shape}")
        if not np.all(np.isfinite(data)) or data.min() < 0:
            raise ValueError("envmap texels must be finite and non-negative")
        self.filename = None if filename is None else str(filename)
        self.scale = float(scale)
        if not np.isfinite(self.scale) or self.scale < 0:
            raise ValueError(f"envmap scale must be finite and ≥ 0, got {scale!r}")
        self.data = np.ascontiguousarray(data, np.float32)
        self.height, self.width = data.shape[:2]
        m = np.eye(4) if to_world is None else np.asarray(to_world, np.float64).reshape(4, 4)
        r = m[:3, :3]
        if not np.allclose(r @ r.T, np.eye(3), atol=1e-5):
            raise ValueError("envmap to_world must be orthogonal (a rotation or a mirror); scale and "
                             "shear are refused: Mitsuba's lookup and its sampler disagree under them")
        #: local → world, orthogonal (its transpose is its inverse; solid angle is preserved)
        self.orientation = r.copy()
        self._flat = self.data.reshape(-1, 3).T.copy()          # (3, H·W)
        self._build_distribution()

    def __repr__(self):
        src = self.filename or f"array {self.width}×{self.height}"
        return f"EnvironmentMap({src}, scale={self.scale:g})"

    @classmethod
    def from_props(cls, props):
        filename = props.string("filename")
        # resolved as Mitsuba does: the main scene file's folder and its <path> folders
        path = props.where.resolve_file(filename)
        scale = props.float("scale", 1.0, nonnegative=True)
        to_world = props.matrix("to_world")
        with located(props.where):
            return cls(path, scale=scale, to_world=to_world)

    def to_mitsuba(self) -> dict:
        if self.filename is None:
            raise ValueError("an envmap made from an array has no file for Mitsuba; write it first")
        m = np.eye(4)
        m[:3, :3] = self.orientation
        return {"type": "envmap", "filename": self.filename, "scale": self.scale,
                "to_world": transform(m)}

    def bind(self, scene, index):
        self.scene_radius = max(0.5 * float(np.linalg.norm(scene.bbox[1] - scene.bbox[0])), 1e-3)
        self.scene_center = 0.5 * (np.asarray(scene.bbox[0]) + np.asarray(scene.bbox[1]))

    # -----------------------------------------------------------------------------------------
    # radiance
    # -----------------------------------------------------------------------------------------

    def to_local(self, d: np.ndarray) -> np.ndarray:
        return self.orientation.T @ np.asarray(d, np.float64)

    def _lookup(self, u, v) -> np.ndarray:
        """Bilinear radiance (3, n) float32 at (u, v), without `scale`."""
        w, h = self.width, self.height
        x = u * w - 0.5                         # texel-centred, periodic in u
        y = np.clip(v, 0, 1) * (h - 1)          # corner-aligned in v
        x0, y0 = np.floor(x), np.minimum(np.floor(y), h - 2)
        fx, fy = (x - x0).astype(np.float32), (y - y0).astype(np.float32)
        x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
        ix0, ix1 = np.mod(x0, w), np.mod(x0 + 1, w)
        r0, r1 = y0 * w, (y0 + 1) * w
        t = self._flat
        top = np.take(t, r0 + ix0, axis=1) * (1 - fx) + np.take(t, r0 + ix1, axis=1) * fx
        bottom = np.take(t, r1 + ix0, axis=1) * (1 - fx) + np.take(t, r1 + ix1, axis=1) * fx
        return top * (1 - fy) + bottom * fy

    def eval(self, directions: np.ndarray, n=None, at=None) -> np.ndarray:
        """L_i arriving from world directions (3, n) (pointing away from the scene): (3, n)."""
        u, v = direction_to_uv(self.to_local(directions))
        return (self._lookup(u, v) * np.float32(self.scale)).astype(np.float32)

    # -----------------------------------------------------------------------------------------
    # sampling
    # -----------------------------------------------------------------------------------------

    def _build_distribution(self):
        w, h = self.width, self.height
        lum = (self.data @ LUMINANCE).astype(np.float64)              # (H, W)
        # each texel's luminance × sin θ of its row (rows corner-aligned: θ_y = π·y/(H − 1))
        f = lum * np.sin(np.linspace(0, np.pi, h))[:, None]
        # cell (j, i): rows j, j + 1 and the texel centres i, i + 1 (wrapping)
        right = np.roll(f, -1, 1)
        self.patches = PatchDistribution(np.stack([f[:-1], right[:-1], f[1:], right[1:]]))
        self.black = self.patches.black

    def pdf_uv(self, u, v) -> np.ndarray:
        """The sampler's density (n,) float64 per unit area of (u, v) ∈ [0, 1)²: the bilinear
        interpolant of luminance × sin θ between texel centres, over its integral."""
        w, h = self.width, self.height
        if self.black:
            return np.zeros(np.shape(u))
        # the cell holding (u, v): columns start at texel centres, (i + ½)/W
        x = np.asarray(u, np.float64) * w - 0.5
        y = np.clip(np.asarray(v, np.float64), 0.0, 1.0) * (h - 1)
        i, j = np.floor(x), np.minimum(np.floor(y), h - 2)
        fx, fy = x - i, y - j
        return self.patches.density(j.astype(np.int64), np.mod(i.astype(np.int64), w), fx, fy)

    def sample_uv(self, u2: np.ndarray):
        """(u, v) (n,) float64 drawn with density `pdf_uv`, for uniform numbers u2 (2, n)."""
        j, i, fx, fy, _ = self.patches.sample(u2)
        return np.mod((i + 0.5 + fx) / self.width, 1.0), (j + fy) / (self.height - 1)

    def pdf(self, directions: np.ndarray) -> np.ndarray:
        """Density (n,) float32 of `sample` choosing world directions (3, n), per steradian:
        pdf_uv / (2π² sin θ)."""
        d = self.to_local(directions)
        u, v = direction_to_uv(d)
        sin_t = np.sqrt(np.maximum(d[0] * d[0] + d[2] * d[2], 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            p = self.pdf_uv(u, v) / (2 * np.pi ** 2 * sin_t)
        return np.where(sin_t > 0, p, 0.0).astype(np.float32)

    def sample(self, u2: np.ndarray):
        """World directions (3, n) float32 toward the environment, their density (n,) per
        steradian and L/p (3, n), for uniform numbers u2 (2, n)."""
        n = np.shape(u2)[1]
        if self.black:
            return np.zeros((3, n), np.float32), np.zeros(n, np.float32), np.zeros((3, n), np.float32)
        u, v = self.sample_uv(u2)
        d_local, _ = uv_to_direction(u, v)
        d = (self.orientation @ d_local).astype(np.float32)
        # density and radiance of the float32 direction returned, so that they equal pdf(d)
        # and eval(d) even where rounding moves d across a cell boundary
        pdf = self.pdf(d).astype(np.float64)
        L = self.eval(d)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(pdf > 0, L / pdf, 0)
        return d, pdf.astype(np.float32), ratio.astype(np.float32)

    # -----------------------------------------------------------------------------------------
    # the emitter interface: what NEE and MIS ask of an infinite light
    # -----------------------------------------------------------------------------------------

    def sample_direction(self, x: np.ndarray, u: np.ndarray) -> DirectionSample:
        """Directions toward the environment from points x (3, m) (at infinity, x does not
        matter), drawn by `sample`: distance ∞, weight L/p, pdf per steradian."""
        wi, pdf, ratio = self.sample(u[:2])
        m = wi.shape[1]
        return DirectionSample(wi, np.full(m, np.inf, np.float32), ratio, pdf, np.zeros(m, bool))

    def pdf_direction(self, wi: np.ndarray, distance=None, n_y=None, at=None) -> np.ndarray:
        """The density per steradian (m,) of choosing the escaping directions wi (3, m)."""
        return self.pdf(wi)

    def sample_ray(self, u_pos: np.ndarray, u_dir: np.ndarray):
        """Light arriving from the map (see `base.environment_ray`)."""
        return environment_ray(self, u_pos, u_dir)

    def power(self) -> np.ndarray:
        """Φ (3,) rgb through a disk of the scene's bounding radius r facing each direction:
        π r² ∫ L dω, the measure light selection weighs environments by."""
        w, h = self.width, self.height
        # ∫ L dω of the interpolant: each cell's corner mean × its solid angle
        t = self.data.astype(np.float64)
        corners = 0.25 * (t[:-1] + t[1:] + np.roll(t[:-1], -1, 1) + np.roll(t[1:], -1, 1))
        edges = np.linspace(0, np.pi, h)
        solid = (np.cos(edges[:-1]) - np.cos(edges[1:])) * (2 * np.pi / w)
        integral = (corners * solid[:, None, None]).sum((0, 1)) * self.scale
        return (np.pi * self.scene_radius ** 2 * integral).astype(np.float32)

"""Mitsuba's `perspective` sensor with a box pixel filter (chapter 1: camera rays).

Camera space follows Mitsuba: +z looks forward, +y is up and +x is *left* (`left = cross(up, dir)`
in `look_at`). Film coordinates (sx, sy) in [0, 1]² have (0, 0) at the top-left corner; row 0 of
the image is the top.
"""
from __future__ import annotations

import math
import re

import numpy as np

from ..registry import register
from ..scene import transform as tf
from ..scene.export import transform
from ..scene.properties import MISSING, describe, is_number

FOV_AXES = ("x", "y", "diagonal", "smaller", "larger")


def horizontal_fov(fov_deg: float, fov_axis: str, width: int, height: int) -> float:
    """Convert a field of view along `fov_axis` to the horizontal one, in degrees (Mitsuba's rule)."""
    aspect = width / height
    if fov_axis == "smaller":
        fov_axis = "y" if aspect > 1 else "x"
    elif fov_axis == "larger":
        fov_axis = "x" if aspect > 1 else "y"
    half = math.radians(fov_deg) / 2
    if fov_axis == "x":
        return fov_deg
    if fov_axis == "y":
        return math.degrees(2 * math.atan(math.tan(half) * aspect))
    if fov_axis == "diagonal":
        diagonal = 2 * math.tan(half)
        width_on_plane = diagonal / math.sqrt(1 + 1 / aspect**2)
        return math.degrees(2 * math.atan(width_on_plane / 2))
    raise ValueError(f"fov_axis {fov_axis!r} is not one of {', '.join(FOV_AXES)}")


@register("sensor", "perspective")
class PerspectiveCamera:
    """A pinhole camera.

    to_world: (4, 4) camera-to-world matrix (columns: left, up, forward, position).
    fov: field of view in degrees along `fov_axis`; width, height: film size in pixels.
    near_clip: rays start this far along the view axis, as Mitsuba's `near_clip` (its `mint`).
    `film` (an hdrfilm) and `sampler` (a `renderer.samplers.Sampler`, or None when the scene
    names none) are the nested plugins it was loaded with. The film's crop window is the image
    rendered (width × height are the window's; fov and aspect those of the whole film), and
    the principal point offset shifts the samples by that fraction of the whole film (with a
    crop window too: checked against Mitsuba 3.9).

    Parameters:
    - to_world (transform, identity): camera to world, without scale (as in Mitsuba)
    - fov (float): field of view in degrees along fov_axis (0 < fov < 180)
    - fov_axis (string, "x"): x, y, diagonal, smaller or larger
    - focal_length (string, "50mm"): 35 mm equivalent, instead of fov (the default when neither)
    - near_clip (float, 0.01): rays start on this plane
    - far_clip (float, 10000): must exceed near_clip
    - focus_distance (float, far_clip): accepted (a pinhole is in focus everywhere)
    - film (nested film): required (an hdrfilm with an rfilter)
    - sampler (nested sampler, independent 4 spp): which numbers each sample gets (Mitsuba's
      samplers; see renderer/samplers/)
    - medium (nested medium, vacuum): the participating medium the camera sits in
    - principal_point_offset_x (float, 0): shifts the samples by this fraction of the film width
    - principal_point_offset_y (float, 0): shifts the samples by this fraction of the film height
    """

    def __init__(self, to_world, fov=39.3077, fov_axis="x", width=256, height=256,
                 near_clip=0.01, far_clip=10000.0, film=None, sampler=None):
        self.to_world = np.asarray(to_world, np.float64).reshape(4, 4)
        self.fov = float(fov)
        self.fov_axis = fov_axis
        self.width, self.height = int(width), int(height)
        self.near_clip, self.far_clip = float(near_clip), float(far_clip)
        self.fov_x = horizontal_fov(self.fov, fov_axis, self.width, self.height)
        self.tan_half_x = math.tan(math.radians(self.fov_x) / 2)
        self.aspect = self.width / self.height
        # the camera's axes in the world, normalised so that rotated directions stay unit length
        R = self.to_world[:3, :3]
        self._rotation = (R / np.linalg.norm(R, axis=0)).astype(np.float32)
        self._grid = None
        if film is None:
            # a camera built in code (the chapters' tests and demos) integrates box pixels; a
            # scene's sensor without a film gets Mitsuba's gaussian from the loader instead
            from ..films import BoxFilter, HDRFilm
            film = HDRFilm(self.width, self.height, BoxFilter())
        self.film, self.sampler = film, sampler
        # the crop window (Mitsuba's crop_offset/crop_size): the image rendered is the window,
        # the field of view and aspect stay those of the whole film
        self.full_width, self.full_height = self.width, self.height
        self.crop_x, self.crop_y, self.width, self.height = getattr(
            film, "crop", (0, 0, self.width, self.height))
        #: Mitsuba's principal_point_offset_x/y, in units of the whole film's size
        self.principal_point = (0.0, 0.0)

    @classmethod
    def from_props(cls, props):
        to_world = props.matrix("to_world")
        if tf.has_scale(to_world):
            raise props.at("to_world").error("scale factors in the camera-to-world transform "
                                             "are not allowed (as in Mitsuba)")
        fov, fov_axis = read_fov(props)
        near = props.float("near_clip", 0.01, positive=True)
        far = props.float("far_clip", 10000.0, positive=True)
        if far <= near:
            raise props.at("far_clip").error(f"far_clip ({far:g}) must exceed near_clip "
                                             f"({near:g})")
        props.float("focus_distance", far)          # a pinhole is in focus everywhere
        film, sampler = read_film_and_sampler(props)
        camera = cls(to_world, fov, fov_axis, film.width, film.height, near, far, film, sampler)
        if cls is PerspectiveCamera:        # the thin lens has no principal point offset
            camera.principal_point = (props.float("principal_point_offset_x", 0.0),
                                      props.float("principal_point_offset_y", 0.0))
        # the participating medium the camera sits in (chapter 8), None for vacuum
        camera.medium = props.sensor_medium
        return camera

    def to_mitsuba(self) -> dict:
        d = {"type": "perspective", "to_world": transform(self.to_world),
             "fov": float(self.fov_x), "fov_axis": "x", "near_clip": float(self.near_clip),
             "far_clip": float(self.far_clip), "film": self.film.to_mitsuba()}
        if self.sampler is not None:
            d["sampler"] = self.sampler.to_mitsuba()
        if any(self.principal_point):
            d["principal_point_offset_x"], d["principal_point_offset_y"] = map(
                float, self.principal_point)
        return d

    def __repr__(self):
        return (f"PerspectiveCamera({self.width}x{self.height}, fov={self.fov} ({self.fov_axis}), "
                f"position={self.position.tolist()})")

    @property
    def position(self) -> np.ndarray:
        return self.to_world[:3, 3].copy()

    def generate_rays(self, film_xy: np.ndarray):
        """Rays through film positions `film_xy` (2, n) in [0, 1]² (0 at the top-left).

        Returns (origins (3, n) float32, directions (3, n) float32 unit length). Origins sit on
        the near-clip plane, like Mitsuba's rays whose `mint` is near_clip / cos.
        """
        f32 = np.float32
        film_xy = np.asarray(film_xy, f32)
        R = self._rotation
        # BEGIN EXERCISE ch01.camera-rays
        # the point on the plane z = 1 in camera space; +x is left, so film x grows to the right
        x = (f32(1) - f32(2) * film_xy[0]) * f32(self.tan_half_x)
        y = (f32(1) - f32(2) * film_xy[1]) * f32(self.tan_half_x / self.aspect)
        inv_len = f32(1) / np.sqrt(x * x + y * y + f32(1))
        # rotate the unit direction (x, y, 1)/|…| into the world (R is orthonormal: stays unit)
        d = (R[:, 0:1] * x + R[:, 1:2] * y + R[:, 2:3]) * inv_len
        # END EXERCISE
        # mint = near_clip / cos(angle to the view axis): start on the near-clip plane
        o = self.to_world[:3, 3:4].astype(f32) + d * (f32(self.near_clip) / inv_len)
        return o, d

    def ray_differentials(self, origins: np.ndarray, directions: np.ndarray):
        """Camera rays (3, n) and their neighbours one pixel to the right and one pixel down
        (Mitsuba's ray differentials, before their scaling by 1/√spp): (o, d, o_x, d_x, o_y,
        d_y), each (3, n) float64. The neighbours start where the ray does (on the near-clip
        plane, as Mitsuba's) in the direction of the film point one pixel over: on the plane
        z = 1 of camera space a pixel is 2·tan(fov_x/2)/width wide and as high, and +x is
        left, so both steps subtract."""
        R = self._rotation.astype(np.float64)
        o = np.asarray(origins, np.float64)
        c = R.T @ np.asarray(directions, np.float64)
        x, y = c[0] / c[2], c[1] / c[2]
        step = 2.0 * self.tan_half_x / self.full_width

        def direction(px, py):
            d = R[:, 0:1] * px + R[:, 1:2] * py + R[:, 2:3]
            return d / np.sqrt((d * d).sum(0))

        return o, direction(x, y), o, direction(x - step, y), o, direction(x, y - step)

    def pixel_rays(self, sampler, pixels: np.ndarray | None = None):
        """One box-filtered camera ray per pixel.

        sampler: the chunk's sample stream (its first 2D draw is the position in the pixel), or
        a numpy Generator. pixels: flat pixel indices (n,) (row-major, row 0 on top); all pixels
        when None. Returns (pixels (n,), origins (3, n), directions (3, n)).
        """
        from ..samplers import as_stream

        if pixels is None:
            pixels = np.arange(self.width * self.height)
        u = as_stream(sampler, pixels.size).next_2d()
        o, d = self.generate_rays(self.film_positions(pixels, u))
        return pixels, o, d

    def connect(self, x: np.ndarray, u: np.ndarray, infinite: bool = False):
        """The pinhole seen from points x (3, m) (directions toward points at infinity when
        `infinite`): film positions, the direction to the camera and the importance W
        (`sensors/importance.py`). u (2, m): the lens sample, unused by a pinhole (drawn all
        the same, so every sensor takes the same dimensions)."""
        from .importance import projective_connection

        return projective_connection(self, x, None, infinite)

    def film_positions(self, pixels: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Film positions (2, n) float32 in [0, 1]² of the samples u (2, n) of pixels (n,):
        uniform inside the pixel for the box filter, from the filter's own density around the
        pixel centre for the tent and gaussian filters (films/separable.py)."""
        rfilter = getattr(self.film, "rfilter", None)
        W, H = self.full_width, self.full_height
        # the crop window's place on the film, and the principal point's shift of the samples
        shift_x = np.float32(self.principal_point[0])
        shift_y = np.float32(self.principal_point[1])
        if hasattr(rfilter, "film_positions"):
            film = rfilter.film_positions(u, pixels % self.width + self.crop_x,
                                          pixels // self.width + self.crop_y, W, H)
            film[0] += shift_x
            film[1] += shift_y
            return film
        film = np.empty((2, pixels.size), np.float32)
        grid = self._grid
        if grid is None:
            # each pixel's column and row as float32, computed once (integer division is slow);
            # published as one tuple, so a thread never sees half of it
            flat = np.arange(self.width * self.height)
            grid = self._grid = ((flat % self.width + self.crop_x).astype(np.float32),
                                 (flat // self.width + self.crop_y).astype(np.float32))
        film[0] = (np.take(grid[0], pixels) + u[0]) * np.float32(1 / W) + shift_x
        film[1] = (np.take(grid[1], pixels) + u[1]) * np.float32(1 / H) + shift_y
        return film


def read_fov(props):
    """(fov in degrees, fov_axis) from Mitsuba's `fov` + `fov_axis` or `focal_length` (the
    default, 50mm, a diagonal fov), as the perspective camera and the projector read them."""
    if props.has("fov") and props.has("focal_length"):
        raise props.where.error("give either a field of view ('fov') or a focal length "
                                "('focal_length'), not both")
    if props.has("focal_length") or not props.has("fov"):
        return focal_length_fov(props), "diagonal"
    fov = props.float("fov")
    if not 0 < fov < 180:
        raise props.at("fov").error(f"'fov' must be between 0 and 180 degrees, got {fov:g}")
    return fov, props.string("fov_axis", "x", FOV_AXES)


def focal_length_fov(props) -> float:
    """Mitsuba's focal_length (35 mm equivalent, default 50mm) as a diagonal fov in degrees."""
    value = props.raw("focal_length")
    if value is MISSING:
        value = "50mm"
    text = str(value) if is_number(value) else value
    match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*(mm)?\s*", text) \
        if isinstance(text, str) else None
    if match is None or float(match.group(1)) <= 0:
        raise props.at("focal_length").error(f"'focal_length' must be a length such as '50mm', "
                                             f"got {describe(value)}")
    diagonal = math.hypot(36.0, 24.0)
    return math.degrees(2 * math.atan(diagonal / (2 * float(match.group(1)))))


def read_film_and_sampler(props):
    """A sensor's nested film (default: Mitsuba's, a 768 × 576 hdrfilm with the gaussian
    rfilter) and sampler (default: independent, 4 spp)."""
    film = sampler = None
    props.sensor_medium = None
    for kind, obj, via in props.plugins(("film", "sampler", "medium")):
        if kind == "medium":
            if props.sensor_medium is not None:
                raise via.error("the sensor has a second medium")
            props.sensor_medium = obj
        elif kind == "film":
            if film is not None:
                raise via.error("the sensor has a second film")
            film = obj
        else:
            if sampler is not None:
                raise via.error("the sensor has a second sampler")
            sampler = obj
    if film is None:
        # Mitsuba's default film: an hdrfilm of 768 × 576 pixels with the gaussian rfilter
        from ..films import GaussianFilter, HDRFilm
        film = HDRFilm(rfilter=GaussianFilter())
    # a sensor without a sampler keeps None: the scene names none (4 samples per pixel,
    # Mitsuba's independent sampler in the library, our best on the command line)
    return film, sampler

"""Mitsuba's `projector`: a pinhole that projects an image into the scene (the reciprocal of
the perspective camera)."""
from __future__ import annotations

import math

import numpy as np

from ..registry import register
from ..scene.export import transform
from ..sensors.perspective import horizontal_fov, read_fov
from ..textures.base import ConstantTexture, texture_to_mitsuba
from .base import DirectionSample, Emitter, EmitterFlags, EmitterRay


@register("emitter", "projector")
class Projector(Emitter):
    """A point light at to_world's origin shining through an image on the plane z = 1 of its
    local frame, with the perspective camera's pixel-to-direction map.

    A point with local coordinates (x, y, z), z > 0, lies behind the image point
    u = ½ − ½·x/(z·t), v = ½ − ½·a·y/(z·t) (t = tan(fov_x/2), a = the image's width/height;
    outside [0, 1]² it gets nothing), as a camera at the same place would see it. The value
    the point receives is Mitsuba's normalisation: the direct-lighting weight (I/r²) is

        π · scale · T(u, v) / (z² · cos θ),     cos θ = n·ω (n = to_world·(0, 0, 1), ω the unit
                                                 direction from the light to the point),

    so that a plane at local depth d facing the projector gets the irradiance
    E = π·scale·T(u, v)/d² (cos θ / r² = cos³θ / z² cancels the 1/(z² cos θ) up to 1/d²): on
    the plane z = 1, π·scale·T, and a diffuse plane there reflects ρ·scale·T. The field of view
    follows the perspective camera's `fov`, `fov_axis`, `focal_length`, converted to the
    horizontal one with the image's aspect (a constant or a checkerboard counts as 1 × 1, as
    in Mitsuba). Its power (for light selection) is π·scale·(image area on z = 1)·mean T.

    Parameters:
    - irradiance (texture or color, 1.0): T, the image on the plane z = 1
    - scale (float, 1.0): factor on T
    - to_world (transform, identity): the projector's frame; it shines along its local +z
    - fov (float): the field of view in degrees along fov_axis (or give focal_length)
    - fov_axis (string, "x"): x, y, diagonal, smaller or larger
    - focal_length (string, "50mm"): 35 mm-equivalent focal length (a diagonal fov)
    """

    flags = EmitterFlags.DELTA_POSITION

    def __init__(self, irradiance, scale=1.0, to_world=None, fov=None, fov_axis="x"):
        self.texture = irradiance if not isinstance(irradiance, (int, float)) \
            else ConstantTexture(irradiance)
        self.scale = float(scale)
        m = np.eye(4) if to_world is None else np.asarray(to_world, np.float64).reshape(4, 4)
        self.to_world = m
        self.to_local = np.linalg.inv(m)
        self.position = m[:3, 3].copy()
        #: to_world applied to the local axis (0, 0, 1), not normalised (as Mitsuba takes it)
        self.axis = m[:3, 2].copy()
        width, height = (getattr(self.texture, "width", 1), getattr(self.texture, "height", 1))
        self.aspect = width / height
        if fov is None:
            # Mitsuba's default: a 50 mm lens, a diagonal field of view
            fov, fov_axis = math.degrees(2 * math.atan(math.hypot(36, 24) / 100)), "diagonal"
        self.fov_x = horizontal_fov(fov, fov_axis, width, height)
        if not 0 < self.fov_x < 180:
            raise ValueError(f"a projector's horizontal field of view must lie in (0, 180) "
                             f"degrees, got {self.fov_x:g}")
        self.tan_half_x = math.tan(math.radians(self.fov_x) / 2)

    def __repr__(self):
        return (f"Projector(position={self.position.tolist()}, fov_x={self.fov_x:.4g}°, "
                f"scale={self.scale:g}, irradiance={self.texture!r})")

    @classmethod
    def from_props(cls, props):
        to_world = props.matrix("to_world")
        irradiance = props.texture("irradiance", 1.0, mode="emission")
        scale = props.float("scale", 1.0, nonnegative=True)
        fov, fov_axis = read_fov(props)
        try:
            return cls(irradiance, scale, to_world, fov, fov_axis)
        except ValueError as exc:
            raise props.at("fov").error(str(exc)) from None

    def to_mitsuba(self) -> dict:
        return {"type": "projector", "irradiance": texture_to_mitsuba(self.texture),
                "scale": self.scale, "fov": self.fov_x, "fov_axis": "x",
                "to_world": transform(self.to_world)}

    def image_uv(self, x: np.ndarray):
        """(uv (2, m) float32, local depth z (m,) float64, inside (m,) bool) of points x (3, m):
        the image point each lies behind, and whether that is inside the image and in front."""
        local = self.to_local[:3, :3] @ np.asarray(x, np.float64) + self.to_local[:3, 3:]
        z = local[2]
        front = z > 0
        safe = np.where(front, z, 1.0) * self.tan_half_x
        u = 0.5 - 0.5 * local[0] / safe
        v = 0.5 - 0.5 * self.aspect * local[1] / safe
        inside = front & (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)
        return np.stack([u, v]).astype(np.float32), z, inside

    def sample_direction(self, x, u):
        """The direction to the projector: weight π·scale·T(uv)/(z²·cos θ), no density."""
        m = x.shape[1]
        to_light = self.position.reshape(3, 1) - np.asarray(x, np.float64)
        dist = np.sqrt((to_light * to_light).sum(0))
        wi = to_light / np.maximum(dist, 1e-30)
        uv, z, inside = self.image_uv(x)
        cos_theta = -(self.axis[:, None] * wi).sum(0)
        T = self.texture.eval(uv) if not self.texture.is_constant else self.texture.eval(None)
        with np.errstate(divide="ignore", invalid="ignore"):
            # Mitsuba's normalisation: irradiance π·scale·T on the plane at unit depth
            weight = np.pi * self.scale * T / (z * z * cos_theta)
        weight = np.where(inside & (cos_theta > 0), weight, 0.0)
        point = np.broadcast_to(self.position.astype(np.float32).reshape(3, 1), (3, m))
        return DirectionSample(wi.astype(np.float32), dist.astype(np.float32),
                               weight.astype(np.float32), np.zeros(m, np.float32),
                               np.ones(m, bool), point=point.copy())

    def sample_ray(self, u_pos, u_dir):
        """A light path leaving the projector (the particle tracer): an image point uv drawn
        by the image's own sampler (`Texture.sample_position`, density p_uv), the ray through
        it. Its weight is the flux it carries, π·scale·T(uv)·(image area on z = 1)/p_uv, so
        that the irradiance on the plane z = 1 is π·scale·T as `sample_direction` gives it."""
        uv, p_uv = self.texture.sample_position(u_dir)
        m = uv.shape[1]
        t = self.tan_half_x
        local = np.stack([(1 - 2 * uv[0].astype(np.float64)) * t,
                          (1 - 2 * uv[1].astype(np.float64)) * t / self.aspect, np.ones(m)])
        d = self.to_world[:3, :3] @ local
        d /= np.linalg.norm(d, axis=0)
        T = self.texture.eval(uv) if not self.texture.is_constant else self.texture.eval(None)
        area = (2 * t) * (2 * t / self.aspect)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(p_uv > 0, np.pi * self.scale * area * T / p_uv, 0.0)
        origin = np.broadcast_to(self.position.astype(np.float32)[:, None], (3, m)).copy()
        return EmitterRay(origin, d.astype(np.float32), weight.astype(np.float32))

    def power(self):
        # flux through the image on the plane z = 1: π·scale·∫T dA, dA = its area du dv
        area = (2 * self.tan_half_x) * (2 * self.tan_half_x / self.aspect)
        if self.texture.is_constant:
            mean = self.texture.eval(None)[:, 0]
        else:
            mean = np.full(3, self.texture.mean(), np.float32)
        return (np.pi * self.scale * area * mean).astype(np.float32)

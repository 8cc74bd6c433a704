"""Mitsuba's `spot` light (chapter 9), optionally projecting a texture."""
from __future__ import annotations

import numpy as np

from ..registry import register
from ..scene.export import rgb, transform
from ..textures.base import texture_to_mitsuba
from .base import Emitter, EmitterFlags, EmitterRay, delta_position_sample


def light_frame(to_world) -> np.ndarray:
    """The orthonormal frame (3, 3) (columns x, y, z) of a light's to_world: its axes
    normalised (z is where the light shines; x and y orient a projected texture)."""
    m = np.asarray(to_world, np.float64).reshape(4, 4)[:3, :3]
    return m / np.linalg.norm(m, axis=0, keepdims=True)


@register("emitter", "spot")
class SpotLight(Emitter):
    """Mitsuba's `spot`: a point light whose intensity falls off with the angle to its axis.

    to_world: (4, 4), the light shines along its local +z. Intensity is full inside
    `beam_width` (degrees) and falls linearly in angle to 0 at `cutoff_angle` (default 20°,
    beam_width default ¾ of it), as Mitsuba's spot does.

    A `texture` multiplies the intensity toward each direction by its value at Mitsuba's uv for
    the local direction (x, y, z): u = ½ + ½·x/(z·tan cutoff), v = ½ + ½·y/(z·tan cutoff), so
    the image spans the square that circumscribes the cutoff cone at unit distance, and the
    light's local x and y axes (the normalised columns of to_world) orient it. As in Mitsuba it
    must vary over uv (a constant would be a plain intensity). Its power, which only light
    selection reads, is the untextured one times the texture's mean.

    Parameters:
    - to_world (transform): position and orientation; the light shines along its local +z
    - intensity (color, 1.0): I on the axis, in W/sr
    - cutoff_angle (float, 20): the angle in degrees where the intensity reaches 0
    - beam_width (float, ¾ cutoff_angle): the angle in degrees of full intensity
    - texture (texture, none): a spatially varying texture projected along the beam
    """

    flags = EmitterFlags.DELTA_POSITION

    def __init__(self, to_world, intensity, cutoff_angle=20.0, beam_width=None, texture=None):
        m = np.asarray(to_world, np.float64).reshape(4, 4)
        self.position = m[:3, 3].copy()
        #: local → world rotation: columns x, y (the texture's axes) and z = the axis
        self.frame = light_frame(m)
        self.axis = self.frame[:, 2].copy()
        self.texture = texture
        self.intensity = np.broadcast_to(np.asarray(intensity, np.float32), (3,)).copy()
        self.cutoff = np.radians(cutoff_angle)
        self.beam = np.radians(0.75 * cutoff_angle if beam_width is None else beam_width)

    def __repr__(self):
        return (f"SpotLight(position={self.position.tolist()}, intensity={self.intensity.tolist()}, "
                f"cutoff={np.degrees(self.cutoff):.4g}°" + ("" if self.texture is None else
                                                          f", texture={self.texture!r}") + ")")

    @classmethod
    def from_props(cls, props):
        to_world = props.matrix("to_world")
        intensity = props.color("intensity", 1.0, mode="emission")
        cutoff = props.float("cutoff_angle", 20.0, positive=True)
        beam = props.float("beam_width", 0.75 * cutoff, nonnegative=True)
        if not (0 < cutoff < 180) or beam > cutoff:
            raise props.where.error(f"a spot light needs 0 < beam_width ≤ cutoff_angle < 180 "
                                    f"degrees, got beam_width {beam}, cutoff_angle {cutoff}")
        texture = None
        if props.has("texture"):
            texture = props.texture("texture", mode="emission")
            if texture.is_constant:
                raise props.at("texture").error(
                    "a spot light's 'texture' must vary over uv (a bitmap, a checkerboard, ...); "
                    "give a constant as 'intensity' instead (Mitsuba refuses it too)")
        return cls(to_world, intensity, cutoff, beam, texture)

    def to_mitsuba(self) -> dict:
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = self.frame, self.position
        d = {"type": "spot", "intensity": rgb(self.intensity),
             "cutoff_angle": float(np.degrees(self.cutoff)),
             "beam_width": float(np.degrees(self.beam)), "to_world": transform(m)}
        if self.texture is not None:
            d["texture"] = texture_to_mitsuba(self.texture)
        return d

    def sample_direction(self, x, u):
        """The direction to the light: weight I·falloff·texture / r², no density (a delta in
        position)."""
        return delta_position_sample(x, self.position, self.intensity, self.falloff)

    def power(self):
        # full intensity inside the beam, a ramp to the cutoff: about the cone of their mean angle
        cone = 2 * np.pi * (1 - np.cos(0.5 * (self.cutoff + self.beam))) * self.intensity
        return cone if self.texture is None else cone * np.float32(self.texture.mean())

    def direction_uv(self, directions: np.ndarray) -> np.ndarray:
        """The texture's uv (2, n) float32 toward world directions (3, n) leaving the light."""
        local = self.frame.T @ np.asarray(directions, np.float64)
        scale = 0.5 / np.tan(self.cutoff)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(local[2] > 0, local[2], 1.0)
            uv = 0.5 + scale * local[:2] / z
        return np.where(local[2] > 0, uv, 0.5).astype(np.float32)

    def sample_ray(self, u_pos, u_dir):
        """From the light's position, a direction uniform in the cone of the cutoff angle
        (density 1/(2π(1 − cos θ_cutoff)) per steradian): weight I·falloff / that density."""
        from ..frame import coordinate_system, to_world
        from ..sampling import uniform_cone

        local, pdf = uniform_cone(u_dir, np.cos(self.cutoff))
        m = local.shape[1]
        axis = np.broadcast_to(self.axis.astype(np.float32)[:, None], (3, m))
        s, t = coordinate_system(axis)
        d = to_world(local, s, t, axis).astype(np.float32)
        origin = np.broadcast_to(self.position.astype(np.float32)[:, None], (3, m)).copy()
        weight = self.intensity[:, None] * (self.falloff(d) / pdf)
        return EmitterRay(origin, d, weight.astype(np.float32))

    def falloff(self, directions: np.ndarray) -> np.ndarray:
        """Angular factor toward world directions (3, n) leaving the light: (n,) in [0, 1]
        (times the texture's rgb (3, n) when it has one)."""
        cos = np.clip((self.axis[:, None] * directions).sum(0), -1, 1)
        angle = np.arccos(cos)
        ramp = (self.cutoff - angle) / max(self.cutoff - self.beam, 1e-12)
        f = np.clip(np.where(angle <= self.beam, 1.0, ramp), 0, 1).astype(np.float32)
        if self.texture is None:
            return f
        return (f * self.texture.eval(self.direction_uv(directions))).astype(np.float32)

"""Mitsuba's `dielectric`: a smooth interface between two transparent media, e.g. glass (chapter 9).

Light meeting a smooth dielectric is split between two delta lobes: the mirror direction,
with the Fresnel reflectance F, and the refracted direction given by Snell's law
(η_i sin θ_i = η_t sin θ_t), with 1 − F. `sample` picks one lobe at random with exactly those
probabilities, so the Fresnel factor cancels against the probability of the choice and the
weight is the tint alone — except on refraction, where radiance itself changes: a beam
squeezed into a medium of higher index crosses a smaller solid angle, and radiance divided by
η² is what stays constant along it. Carrying radiance from the far side (wi) to the near side
(wo) therefore multiplies it by (η_near/η_far)², i.e. 1/η² when looking into glass from air and
η² when looking out of it (η = int_ior/ext_ior), as Mitsuba does for radiance transport.
"""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFFlags, BSDFSample, tint_at, tint_parameter, tint_to_mitsuba
from .fresnel import fresnel_dielectric
from ..registry import register
from ..scene.errors import SceneError
from ..scene.export import rgb
from ..scene.properties import located

__all__ = ["Dielectric", "IOR_PRESETS", "lookup_ior", "ior_property"]

#: the named indices of refraction Mitsuba accepts for `int_ior` / `ext_ior` (its own table)
IOR_PRESETS = {
    "vacuum": 1.0, "helium": 1.000036, "hydrogen": 1.000132, "air": 1.000277,
    "carbon dioxide": 1.00045, "water": 1.333, "acetone": 1.36, "ethanol": 1.361,
    "carbon tetrachloride": 1.461, "glycerol": 1.4729, "benzene": 1.501,
    "silicone oil": 1.52045, "bromine": 1.661, "water ice": 1.31, "fused quartz": 1.458,
    "pyrex": 1.47, "acrylic glass": 1.49, "polypropylene": 1.49, "bk7": 1.5046,
    "sodium chloride": 1.544, "amber": 1.55, "pet": 1.575, "diamond": 2.419,
}


def lookup_ior(value, name: str = "ior") -> float:
    """An index of refraction from a number or one of the names of `IOR_PRESETS`."""
    if isinstance(value, str):
        key = value.strip().lower()
        if key not in IOR_PRESETS:
            raise ValueError(f"unknown {name} {value!r}; use a number or one of: {', '.join(IOR_PRESETS)}")
        return IOR_PRESETS[key]
    v = float(value)
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def ior_property(props, key: str, default):
    """An IOR property: a positive number or a name of `IOR_PRESETS` (checked later)."""
    if not props.has(key):
        return default
    try:
        return props.float(key, positive=True)
    except SceneError:
        return props.string(key)


def _rgb(value, name: str) -> np.ndarray:
    v = np.asarray(value, dtype=np.float64)
    if v.size not in (1, 3) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be a finite number or an rgb triple, got {value!r}")
    return np.broadcast_to(v.reshape(-1), (3,)).astype(np.float32)


@register("bsdf", "dielectric")
class Dielectric(BSDF):
    """A smooth dielectric interface: Fresnel-weighted mirror reflection and refraction.

    int_ior: index of the medium the normal points away from (inside; default "bk7", 1.5046);
    ext_ior: index on the side the normal points to (outside; default "air", 1.000277); each a
    number or a name of `IOR_PRESETS`. specular_reflectance, specular_transmittance: rgb tints
    of the two lobes (default 1). Two-sided by nature: wo.z < 0 means the viewer is inside.
    Both lobes are deltas: `eval` and `pdf` are 0, only `sample` produces directions.

    Parameters:
    - int_ior (float or string, "bk7"): interior index, a number or a name of IOR_PRESETS
    - ext_ior (float or string, "air"): exterior index, likewise
    - specular_reflectance (texture, 1.0): tint of the reflected lobe
    - specular_transmittance (texture, 1.0): tint of the refracted lobe
    """

    flags = BSDFFlags.DELTA | BSDFFlags.TRANSMISSION

    @classmethod
    def from_props(cls, props):
        int_ior, ext_ior = ior_property(props, "int_ior", "bk7"), ior_property(props, "ext_ior", "air")
        with located(props.where):
            return cls(int_ior, ext_ior, props.texture("specular_reflectance", 1.0),
                       props.texture("specular_transmittance", 1.0))

    def to_mitsuba(self) -> dict:
        return {"type": "dielectric", "int_ior": float(self.int_ior),
                "ext_ior": float(self.ext_ior),
                "specular_reflectance": tint_to_mitsuba(self.specular_reflectance, self.reflectance_texture),
                "specular_transmittance": tint_to_mitsuba(self.specular_transmittance, self.transmittance_texture)}

    def __init__(self, int_ior="bk7", ext_ior="air", specular_reflectance=1.0,
                 specular_transmittance=1.0):
        self.int_ior = lookup_ior(int_ior, "int_ior")
        self.ext_ior = lookup_ior(ext_ior, "ext_ior")
        #: relative index of refraction across the interface, inside over outside
        self.eta = self.int_ior / self.ext_ior
        #: the constant tints (3,) and, where they vary over the surface, their textures
        self.specular_reflectance, self.reflectance_texture = tint_parameter(
            specular_reflectance, "specular_reflectance")
        self.specular_transmittance, self.transmittance_texture = tint_parameter(
            specular_transmittance, "specular_transmittance")
        if self.reflectance_texture is not None or self.transmittance_texture is not None:
            self.flags = self.flags | BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        return f"Dielectric(int_ior={self.int_ior:g}, ext_ior={self.ext_ior:g})"

    def albedo(self):
        return self.specular_reflectance

    def eval(self, wo, wi, hit=None):
        return np.zeros((3, np.asarray(wo).shape[1]), np.float32)

    def pdf(self, wo, wi, hit=None):
        return np.zeros(np.asarray(wo).shape[1], np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        wo = np.asarray(wo, dtype=np.float32)
        u = np.asarray(u)
        cos_o = wo[2]
        # F: the share of the light that is reflected; cos_t: the refracted direction's cosine
        # (on the other side); eta_it = η_far / η_near for this crossing
        F, cos_t, eta_it = fresnel_dielectric(cos_o, self.eta)
        # reflect with probability F (always under total internal reflection, where F = 1);
        # a delta needs no numbers for the direction, so u[0] chooses when u_lobe is absent
        reflected = (u[0] if u_lobe is None else np.asarray(u_lobe)) <= F
        # Snell's law: the tangential component scales by η_near/η_far and flips with wo
        inv_eta = (np.float32(1) / eta_it).astype(np.float32)
        refracted = np.stack([-inv_eta * wo[0], -inv_eta * wo[1], cos_t])
        mirrored = np.stack([-wo[0], -wo[1], wo[2]])
        wi = np.where(reflected, mirrored, refracted).astype(np.float32)
        # weight: f cos / probability; the Fresnel factor cancels the probability of the lobe,
        # and the radiance crossing the interface is scaled by (η_near/η_far)² = 1/eta_it²
        weight = np.where(reflected, self.specular_reflectance[:, None],
                          self.specular_transmittance[:, None] * (inv_eta * inv_eta))
        if self.reflectance_texture is not None or self.transmittance_texture is not None:
            weight = weight * np.where(reflected, tint_at(self.reflectance_texture, hit),
                                       tint_at(self.transmittance_texture, hit))
        n = wo.shape[1]
        eta = np.where(reflected, np.float32(1), eta_it).astype(np.float32)
        return BSDFSample(wi, weight.astype(np.float32), np.zeros(n, np.float32), np.ones(n, bool), eta)

    def reflect_probability(self, wo) -> np.ndarray:
        """The probability (n,) float32 that `sample` picks the mirror lobe for wo (3, n): F."""
        return fresnel_dielectric(np.asarray(wo, dtype=np.float32)[2], self.eta)[0]

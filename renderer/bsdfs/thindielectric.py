"""Mitsuba's `thindielectric`: a thin sheet of glass, e.g. a window pane (chapter 8).

Light meeting the sheet is reflected by its two faces, back and forth inside it: with the
Fresnel reflectance R of one face the total reflected share is R' = R + T²R/(1 − R²) = 2R/(1 + R)
(T = 1 − R), and the rest, 1 − R', leaves on the far side. The sheet is thin, so the light that
gets through leaves in the direction it came in (no net refraction): that lobe is a **null**
lobe — wi = −wo — and `volpath` crosses it without a path vertex, and lets shadow rays through
it with the weight 1 − R'. The reflection is a mirror (a delta lobe).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .base import BSDF, BSDFFlags, BSDFSample
from .dielectric import Dielectric, _rgb, lookup_ior
from .fresnel import fresnel_dielectric


@register("bsdf", "thindielectric")
class ThinDielectric(BSDF):
    """Mitsuba's `thindielectric`: a thin glass sheet, mirror reflection R' = 2R/(1 + R) and a
    null (undeflected) transmission 1 − R'.

    Parameters:
    - int_ior (float or string, bk7): index of refraction of the sheet
    - ext_ior (float or string, air): index of refraction around it
    - specular_reflectance (color, 1): tint of the reflection
    - specular_transmittance (color, 1): tint of the transmission
    """

    @classmethod
    def from_props(cls, props):
        # the same properties as dielectric, read the same way
        d = Dielectric.from_props(props)
        return cls(d.int_ior, d.ext_ior, d.specular_reflectance, d.specular_transmittance)

    flags = BSDFFlags.DELTA | BSDFFlags.NULL

    def __init__(self, int_ior="bk7", ext_ior="air", specular_reflectance=1.0,
                 specular_transmittance=1.0):
        self.int_ior = lookup_ior(int_ior, "int_ior")
        self.ext_ior = lookup_ior(ext_ior, "ext_ior")
        self.eta = self.int_ior / self.ext_ior
        self.specular_reflectance = _rgb(specular_reflectance, "specular_reflectance")
        self.specular_transmittance = _rgb(specular_transmittance, "specular_transmittance")

    def __repr__(self):
        return f"ThinDielectric(int_ior={self.int_ior:g}, ext_ior={self.ext_ior:g})"

    @property
    def is_delta(self) -> bool:
        return True

    def albedo(self):
        return self.specular_reflectance

    def reflectance(self, cos_o: np.ndarray) -> np.ndarray:
        """R' (n,) float32, the share the sheet reflects at incidence cosines cos_o (n,)."""
        R = fresnel_dielectric(np.abs(np.asarray(cos_o, np.float32)), self.eta)[0].astype(np.float64)
        # the sum over the internal reflections, R + T²R (1 + R² + R⁴ + …) = 2R/(1 + R)
        return (2 * R / (1 + R)).astype(np.float32)

    def eval(self, wo, wi, hit=None):
        return np.zeros((3, np.asarray(wo).shape[1]), np.float32)

    def pdf(self, wo, wi, hit=None):
        return np.zeros(np.asarray(wo).shape[1], np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        wo = np.asarray(wo, np.float32)
        n = wo.shape[1]
        # the lobe: mirror with probability R', the null pass otherwise
        choice = np.asarray(u)[0] if u_lobe is None else np.asarray(u_lobe)
        reflected = choice < self.reflectance(wo[2])
        mirrored = np.stack([-wo[0], -wo[1], wo[2]])
        wi = np.where(reflected, mirrored, -wo).astype(np.float32)
        # each lobe chosen with its own share: the weight is the tint alone
        weight = np.where(reflected, self.specular_reflectance[:, None],
                          self.specular_transmittance[:, None]).astype(np.float32)
        # no refraction either way: η = 1 (eta None), the pass-through is the null lobe
        return BSDFSample(wi, weight, np.zeros(n, np.float32), np.ones(n, bool), is_null=~reflected)

    def null_transmission(self, wo, hit=None) -> np.ndarray:
        """What a shadow ray keeps crossing the sheet along −wo: (1 − R')·tint, (3, n)."""
        T = 1 - self.reflectance(np.asarray(wo, np.float32)[2])
        return (self.specular_transmittance[:, None] * T).astype(np.float32)

    def to_mitsuba(self) -> dict:
        return {"type": "thindielectric", "int_ior": self.int_ior, "ext_ior": self.ext_ior,
                "specular_reflectance": {"type": "rgb", "value": self.specular_reflectance.tolist()},
                "specular_transmittance": {"type": "rgb", "value": self.specular_transmittance.tolist()}}

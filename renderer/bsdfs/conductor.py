"""Mitsuba's `conductor`: a smooth metal, i.e. a mirror with Fresnel reflectance (chapter 4)."""
from __future__ import annotations

import numpy as np

from .base import BSDF, BSDFFlags, BSDFSample, tint_at, tint_parameter, tint_to_mitsuba
from .fresnel import fresnel_conductor
from .roughconductor import conductor_ior
from ..registry import register
from ..scene.export import rgb
from ..scene.properties import located


def reflect(w: np.ndarray) -> np.ndarray:
    """Mirror directions w (3, n) about the local normal +z."""
    return np.stack([-w[0], -w[1], w[2]])


@register("bsdf", "conductor")
class Conductor(BSDF):
    """A perfect specular reflector: f is a delta lobe at the mirror direction.

    With Mitsuba's default `material = "none"` the Fresnel factor is 1 (an ideal mirror);
    with `eta`, `k` (rgb), or a named `material` (the presets of `roughconductor`, e.g. "Au",
    as Mitsuba's rgb variants convert them), it is the exact conductor Fresnel term.
    `specular_reflectance` scales it.
    Its `eval` and `pdf` are 0 for every pair of directions: a delta can only be sampled.

    Parameters:
    - material (string, "none"): a named metal of CONDUCTOR_PRESETS ("none": an ideal mirror),
      or give eta and k
    - eta (color): real part of the metal's index of refraction (with k)
    - k (color): imaginary part (absorption), with eta
    - specular_reflectance (texture, 1.0): factor on top of the Fresnel term
    """

    flags = BSDFFlags.DELTA

    def __init__(self, eta=None, k=None, specular_reflectance=1.0, material: str = "none"):
        if eta is None and k is None and material == "none":
            self.eta = self.k = None
        else:
            # the same rules (and errors) as roughconductor: eta/k, or a named material
            self.eta, self.k = conductor_ior(material, eta, k)
        #: the constant tint (3,) and, when it varies over the surface, its texture
        self.specular_reflectance, self.reflectance_texture = tint_parameter(
            specular_reflectance, "specular_reflectance")
        if self.reflectance_texture is not None:
            self.flags = BSDFFlags.DELTA | BSDFFlags.SPATIALLY_VARYING

    def __repr__(self):
        kind = "ideal mirror" if self.eta is None else f"eta={self.eta.tolist()}, k={self.k.tolist()}"
        return f"Conductor({kind})"

    @classmethod
    def from_props(cls, props):
        material = props.string("material", "none")
        has_eta, has_k = props.has("eta"), props.has("k")
        if has_eta != has_k:
            raise props.where.error("a conductor needs both 'eta' and 'k', or neither")
        eta = props.color("eta", mode="unbounded") if has_eta else None
        k = props.color("k", mode="unbounded") if has_k else None
        with located(props.where):
            return cls(eta, k, props.texture("specular_reflectance", 1.0), material=material)

    def to_mitsuba(self) -> dict:
        d = {"type": "conductor",
             "specular_reflectance": tint_to_mitsuba(self.specular_reflectance, self.reflectance_texture)}
        if self.eta is None:
            d["material"] = "none"
        else:
            d.update(eta=rgb(self.eta), k=rgb(self.k))
        return d

    def albedo(self):
        return self.specular_reflectance[:, None]

    def fresnel(self, cos_i: np.ndarray) -> np.ndarray:
        if self.eta is None:
            return np.ones((3, cos_i.size), np.float32)
        return fresnel_conductor(cos_i, self.eta, self.k)

    def eval(self, wo, wi, hit=None):
        return np.zeros((3, wo.shape[1]), np.float32)

    def pdf(self, wo, wi, hit=None):
        return np.zeros(wo.shape[1], np.float32)

    def sample(self, wo, u, u_lobe=None, hit=None):
        # BEGIN EXERCISE ch04.mirror
        wi = reflect(wo)
        upper = wo[2] > 0
        # the delta's f·cos/pdf is just the reflectance: the cosine and the delta's 1/cos cancel
        weight = np.where(upper, self.fresnel(wo[2]) * self.specular_reflectance[:, None], np.float32(0))
        # END EXERCISE
        weight = weight * tint_at(self.reflectance_texture, hit)
        return BSDFSample(wi.astype(np.float32), weight.astype(np.float32),
                          np.zeros(wo.shape[1], np.float32), upper.copy())

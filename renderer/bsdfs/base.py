"""The interface every BSDF implements.

All directions are unit vectors in the local shading frame, `(3, n)` float32, with the shading
normal along +z. `wo` points toward the viewer (the previous path vertex), `wi` toward where the
light comes from, so `cos θ_i = wi[2]`.
"""
from __future__ import annotations

import copy
import enum
from dataclasses import dataclass

import numpy as np


class BSDFFlags(enum.Flag):
    """Which kinds of lobe a BSDF has; the scene uses them to decide which stages it needs.

    DIFFUSE, GLOSSY, DELTA: the lobes' shapes. TRANSMISSION: some lobe crosses the surface
    (wi and wo on opposite sides). NULL: a lobe that lets light pass straight through, wi = −wo,
    as if the surface were not there (`mask`, `null`). SPATIALLY_VARYING: a parameter is a
    texture, so the BSDF needs the hit's UVs (`HitAttributes`). TANGENTS: it reads the hit's
    surface tangents dp/du, dp/dv (bump and normal maps perturb the shading frame with them).
    """

    NONE = 0
    DIFFUSE = enum.auto()
    GLOSSY = enum.auto()
    DELTA = enum.auto()
    TRANSMISSION = enum.auto()
    NULL = enum.auto()
    SPATIALLY_VARYING = enum.auto()
    TANGENTS = enum.auto()


#: the flags of lobes that `eval` and `pdf` can see (the others are deltas or null passes)
SMOOTH_LOBES = BSDFFlags.DIFFUSE | BSDFFlags.GLOSSY


@dataclass
class HitAttributes:
    """What a BSDF may read about the n hit points it shades (the same n as its directions).

    uv: (2, n) float32 texture coordinates; dp_du, dp_dv: (3, n) float32 surface tangents
    ∂p/∂u, ∂p/∂v (world units per unit of uv) in the local shading frame, and ng (3, n) the
    geometric normal in that frame (for bump and normal maps), or None when not computed.
    """

    uv: np.ndarray
    dp_du: np.ndarray | None = None
    dp_dv: np.ndarray | None = None
    ng: np.ndarray | None = None
    #: the mesh attributes of the hits (`MeshAttributes`), when the scene's meshes carry any
    attributes: object | None = None

    def take(self, which: np.ndarray) -> "HitAttributes":
        """The attributes of the rays `which` (a boolean mask or indices)."""
        pick = lambda a: None if a is None else (a[:, which] if np.asarray(which).dtype == bool
                                                  else np.take(a, which, axis=1))
        attributes = None if self.attributes is None else self.attributes.take(which)
        return HitAttributes(pick(self.uv), pick(self.dp_du), pick(self.dp_dv), pick(self.ng), attributes)


def nested_bsdfs(props) -> list:
    """The nested BSDFs of a plugin's properties, built, in the alphanumeric order of their
    names (ids), the order Mitsuba gives a `blendbsdf`'s or `twosided`'s children."""
    from ..scene.properties import VALUE_TYPES

    names = [k for k, v in props.d.items()
             if k not in props.used and isinstance(v, dict) and v.get("type") not in VALUE_TYPES]
    built = props.plugins(("bsdf",))
    order = sorted(range(len(built)), key=lambda i: str(names[i]) if i < len(names) else "")
    return [built[i][1] for i in order]


def lookup_at(hit: HitAttributes | None):
    """What a BSDF's textures are looked up at: the hits' `HitAttributes` (textures read its uv,
    `mesh_attribute` its triangles and barycentrics), or None (textures that do not vary need
    nothing)."""
    return hit


def tint_parameter(value, name: str):
    """A colour factor Mitsuba accepts as a texture (`specular_reflectance`,
    `specular_transmittance`): (rgb (3,) float32, texture or None). A texture that varies over
    the surface comes back as such with rgb 1, so the constant factor and `tint_at` multiply."""
    from ..textures import Texture

    if isinstance(value, Texture):
        if not value.is_constant:
            return np.ones(3, np.float32), value
        value = value.eval(None)[:, 0]
    v = np.asarray(value, np.float64)
    if v.size not in (1, 3) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be a finite number, an rgb triple or a texture, got {value!r}")
    return np.broadcast_to(v.reshape(-1), (3,)).astype(np.float32), None


def tint_at(texture, hit) -> np.ndarray | float:
    """A tint texture's rgb (3, n) at the hits, or 1 when the tint is constant (texture None)."""
    return 1.0 if texture is None else texture.eval(hit)


def tint_to_mitsuba(value: np.ndarray, texture):
    """The Mitsuba value of a tint: the texture's export, or the rgb."""
    from ..scene.export import rgb
    from ..textures import texture_to_mitsuba

    return rgb(value) if texture is None else texture_to_mitsuba(texture)


@dataclass
class BSDFSample:
    """One sampled incident direction per ray.

    wi: (3, n) float32, the sampled direction in the local frame.
    weight: (3, n) float32, f·|cos θ_i| / pdf: the factor the path throughput is multiplied by.
    pdf: (n,) float32, the density of choosing wi, per steradian (0 where a delta lobe was chosen).
    is_delta: (n,) bool, true where wi came from a delta lobe (a mirror or a smooth interface).
    eta: (n,) float32 or None, the relative index of refraction η_far/η_near of the crossing
      (1 for reflections; None means 1 everywhere). Mitsuba's Russian roulette uses β·η²: the
      1/η² that refraction puts into the weight is not a loss of energy.
    is_null: (n,) bool or None, true where the null lobe was chosen (wi = −wo: light passing an
      index-matched interface, as thindielectric's transmission); None: no such lobe.
    """

    wi: np.ndarray
    weight: np.ndarray
    pdf: np.ndarray
    is_delta: np.ndarray
    eta: np.ndarray | None = None
    is_null: np.ndarray | None = None


class BSDF:
    """Base class. Subclasses implement `eval`, `pdf` and `sample` on `(3, n)` batches.

    `hit` (a `HitAttributes` for the same n rays, or None) carries the UVs that textured
    parameters are looked up at; a BSDF without textures ignores it.
    """

    flags: BSDFFlags = BSDFFlags.NONE

    def eval(self, wo: np.ndarray, wi: np.ndarray, hit: HitAttributes | None = None) -> np.ndarray:
        """f(wo, wi) in 1/sr, `(3, n)` float32, without the cosine factor."""
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def pdf(self, wo: np.ndarray, wi: np.ndarray, hit: HitAttributes | None = None) -> np.ndarray:
        """Density of `sample` choosing wi given wo, per steradian, `(n,)` float32."""
        raise NotImplementedError(f"{type(self).__name__}.pdf")

    def eval_pdf(self, wo: np.ndarray, wi: np.ndarray, hit: HitAttributes | None = None):
        """(f(wo, wi) (3, n), pdf (n,)) together, as `eval` and `pdf` give them: next-event
        estimation needs both for the same pair of directions. BSDFs whose value and density
        share their terms (the microfacet ones: half vector, D, G1) override it to compute
        those terms once."""
        return self.eval(wo, wi, hit), self.pdf(wo, wi, hit)

    def sample(self, wo: np.ndarray, u: np.ndarray, u_lobe: np.ndarray | None = None,
               hit: HitAttributes | None = None) -> BSDFSample:
        """Sample wi given wo: u `(2, n)` uniform in [0, 1) places the direction, u_lobe `(n,)`
        uniform in [0, 1) chooses the lobe (BSDFs with several lobes need it; the integrators
        always pass it)."""
        raise NotImplementedError(f"{type(self).__name__}.sample")

    def albedo(self) -> np.ndarray:
        """A representative reflectance for the albedo AOV: (3, 1), or (3, n) per ray."""
        return np.zeros((3, 1), np.float32)

    #: BSDFs whose calls at one vertex share terms of wo alone set this (see `for_vertex`)
    keeps_wo_terms = False
    #: on an object of one vertex: (the wo array, its terms) of the last call
    _wo_kept = None

    def for_vertex(self) -> "BSDF":
        """The object the dispatch calls for the rays of one vertex (`dispatch.bsdf_batches`):
        itself, or (`keeps_wo_terms`) a copy that keeps what its calls at that vertex share,
        the terms of wo alone between NEE's `eval_pdf` and `sample` (`_wo_terms`). The copy
        serves one vertex of one thread; the scene's object keeps nothing."""
        if not self.keeps_wo_terms:
            return self
        out = copy.copy(self)
        out._wo_kept = ()
        return out

    def _wo_terms(self, wo: np.ndarray, compute):
        """compute(), the terms of the directions wo (3, n) alone, or on an object of one vertex
        what it returned for this same wo array (the dispatch passes one array per vertex and
        group, and nobody writes into it)."""
        kept = self._wo_kept
        if kept and kept[0] is wo:
            return kept[1]
        terms = compute()
        if kept is not None:
            self._wo_kept = (wo, terms)
        return terms

    def batch_key(self):
        """BSDFs with the same non-None key can be shaded in one call (see `gather`)."""
        return None

    @staticmethod
    def gather(bsdfs, which: np.ndarray) -> "BSDF":
        """One BSDF whose parameters are those of `bsdfs[which[j]]` for ray j.

        Lets a scene with many materials of one kind (the Cornell box's three diffuse walls)
        shade them in a single vectorised call instead of one call per material.
        """
        raise NotImplementedError(f"{type(bsdfs[0]).__name__} cannot be gathered")

    @property
    def is_delta(self) -> bool:
        """True when every lobe is a delta or a null pass (no eval/pdf to speak of)."""
        return not (self.flags & SMOOTH_LOBES)

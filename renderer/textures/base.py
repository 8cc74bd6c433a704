"""The texture interface and the constant texture.

A texture maps UV coordinates `uv` (2, n) float32 to values: `eval` gives rgb (3, n), `eval_1`
a scalar (n,) (for roughness, opacity, weights). A texture that does not depend on uv may be
evaluated with `uv = None` and then returns one column (3, 1) / (1,) that broadcasts against
any batch.
"""
from __future__ import annotations

import numpy as np

#: Rec. 709 / sRGB luminance weights, as Mitsuba uses them to turn rgb into one number
LUMINANCE = np.array([0.212671, 0.715160, 0.072169], np.float32)


class Texture:
    """Base class: subclasses implement `eval`, `eval_1` and `mean`."""

    #: True when the value is the same everywhere (uv may then be None)
    is_constant = False

    def eval(self, uv: np.ndarray | None) -> np.ndarray:
        """rgb values (3, n) float32 at uv (2, n)."""
        raise NotImplementedError(f"{type(self).__name__}.eval")

    def eval_1(self, uv: np.ndarray | None) -> np.ndarray:
        """Scalar values (n,) float32 at uv (2, n)."""
        raise NotImplementedError(f"{type(self).__name__}.eval_1")

    def mean(self) -> float:
        """The texture's average value as one number (Mitsuba's `Texture::mean`)."""
        raise NotImplementedError(f"{type(self).__name__}.mean")

    def eval_1_grad(self, uv: np.ndarray | None) -> np.ndarray:
        """The gradient (∂f/∂u, ∂f/∂v) (2, n) float32 of the scalar lookup `eval_1` at uv (what
        `bumpmap` reads). Textures that cannot differentiate themselves say so."""
        raise ValueError(f"{type(self).__name__} has no gradient: a bump map needs a bitmap "
                         "(or a constant) texture")

    def max(self) -> float:
        """An upper bound of the scalar values (for parameter checks)."""
        raise NotImplementedError(f"{type(self).__name__}.max")

    def sample_position(self, u: np.ndarray):
        """uv (2, n) float32 drawn for uniform numbers u (2, n), and their density (n,) float32
        per unit area of uv ∈ [0, 1)² (what a textured area emitter samples its points by).
        Here uniform, density 1, as Mitsuba's textures without a sampler of their own; a
        bitmap draws in proportion to its luminance."""
        u = np.asarray(u, np.float32)
        return u.copy(), np.ones(u.shape[1], np.float32)

    def pdf_position(self, uv: np.ndarray) -> np.ndarray:
        """The density (n,) float32 with which `sample_position` draws uv (2, n)."""
        return np.ones(np.shape(uv)[1], np.float32)

    def _need_uv(self, uv):
        uv = getattr(uv, "uv", uv)            # a HitAttributes: its uv
        if uv is None:
            raise ValueError(f"{self!r} varies over the surface: it needs UV coordinates")
        uv = np.asarray(uv, np.float32)
        if uv.ndim != 2 or uv.shape[0] != 2:
            raise ValueError(f"uv must be a (2, n) array, got shape {uv.shape}")
        return uv


def lookup_count(at) -> int:
    """How many points a lookup is for: uv (2, n), a HitAttributes, or None (one value)."""
    if at is None:
        return 1
    uv = getattr(at, "uv", at)
    return 1 if uv is None else np.shape(uv)[1]


class ConstantTexture(Texture):
    """The same value everywhere: a number (grey) or an rgb triple."""

    is_constant = True

    def __init__(self, value):
        v = np.asarray(value, np.float64).reshape(-1)
        if v.size not in (1, 3) or not np.all(np.isfinite(v)):
            raise ValueError(f"a constant texture needs a finite number or an rgb triple, got {value!r}")
        self.scalar = v.size == 1
        self.value = np.broadcast_to(v, (3,)).astype(np.float32)

    def __repr__(self):
        return f"ConstantTexture({float(self.value[0]) if self.scalar else self.value.tolist()})"

    def eval(self, uv=None):
        n = lookup_count(uv)
        return np.repeat(self.value[:, None], n, axis=1) if n != 1 else self.value[:, None].copy()

    def eval_1(self, uv=None):
        # Mitsuba reads a constant rgb as one number by averaging its channels (a bitmap's
        # rgb texels are read through their luminance instead)
        v = np.float32(self.value.mean())
        n = lookup_count(uv)
        return np.full(n, v, np.float32)

    def mean(self):
        # Mitsuba averages a constant rgb's channels (a bitmap's mean is its mean luminance)
        return float(self.value.mean())

    def eval_1_grad(self, uv=None):
        n = lookup_count(uv)
        return np.zeros((2, n), np.float32)

    def max(self):
        return float(self.value.max())


def as_texture(value, name: str = "value") -> Texture:
    """A `Texture` from a texture, a number or an rgb triple; a clear error otherwise."""
    if isinstance(value, Texture):
        return value
    try:
        return ConstantTexture(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a texture, a finite number or an rgb triple, got {value!r}") from None


def texture_to_mitsuba(texture: Texture):
    """A texture as a Mitsuba load_dict value: an rgb (or a float) for a constant, else the
    texture plugin's own export."""
    if isinstance(texture, ConstantTexture):
        if texture.scalar:
            return float(texture.value[0])
        return {"type": "rgb", "value": [float(x) for x in texture.value]}
    return texture.to_mitsuba()

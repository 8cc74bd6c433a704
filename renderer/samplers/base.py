"""What every sampler shares: the plugin (settings, Mitsuba's sample-count rounding) and the stream
that the camera, the integrators and Russian roulette draw from.

Indices. The engine numbers the camera samples of an image 0 … P·N − 1 (P pixels, N samples per
pixel); sample i belongs to pixel p = i mod P and is that pixel's k-th sample, k = i div P. With
K independent randomisations (`randomizations`), sample k of a pixel belongs to randomisation
r = k mod K and is point j = k div K of that randomisation's pattern of M = N / K points.

Variance groups. The film estimates the variance of a pixel mean from the spread of the means
of G groups of the pixel's samples: sample k is in group (k div L) mod G (`variance_groups` G,
`group_block` L). With K ≥ 2 randomisations the groups are the randomisations (G = K, L = 1);
a sampler whose single randomisation splits into blocks that are each a randomised net of their
own (sobol) sets G and L to them; G = 1 means the per-sample variance.

Dimensions. Each call of `next_1d` or `next_2d` on a stream takes the next dimension (one call, one
dimension, whether it returns one number or two). All lanes of a stream are at the same point of
their paths when a call is made (the integrators are wavefronts), so the dimension is one counter
per stream; the lanes a call is for are given as indices into the stream's samples (the
integrators' `alive`), so dropping or reordering lanes cannot move a sample onto another's
sequence.
"""
from __future__ import annotations

import warnings

import numpy as np

from .hashing import U32, mix32, mix_scalar

#: the largest float32 below 1: stratum + jitter can round up to 1 in float32, and must not
ONE_MINUS = np.float32(1.0 - 2.0**-24)


class SampleStream:
    """The random numbers of one chunk of camera samples.

    sample_index: (n,) int64 global indices of the chunk's camera samples; pixel: (n,) their
    flat pixel indices; replicate: (n,) which randomisation each belongs to; j: (n,) uint32 the
    point of that randomisation's pattern; group: (n,) the variance group of each (see the
    module docstring), which the film keeps apart, or None for one group. `dimension` counts
    the draws made so far.
    """

    def __init__(self, sampler: "Sampler", sample_index: np.ndarray, n_pixels: int, seed: int):
        self.sampler = sampler
        self.sample_index = np.asarray(sample_index, np.int64)
        self.n = self.sample_index.size
        # i mod P as i − (i div P)·P, and likewise mod K: numpy's % divides slowly
        k = self.sample_index // n_pixels
        self.pixel = self.sample_index - k * n_pixels
        K = sampler.randomizations
        j = k // K
        self.replicate = k - j * K
        self.j = j.astype(U32)
        self.group = sampler.group_of(k)
        # one key per (seed, pixel, randomisation): which scramble / permutation of the pattern
        self.key = mix32((self.pixel * K + self.replicate).astype(U32) ^ U32(mix_scalar(seed, 0x5A3)))
        self.dimension = 0
        # the lanes of the last draw and their (j, key): the integrators draw several times
        # a bounce for the same lanes, and gathering costs more than checking they are the same
        self._last = None

    def _lanes(self, lanes):
        if lanes is None:
            return self.j, self.key
        lanes = np.asarray(lanes)
        last = self._last
        # compared by value (an index array changed in place is not the old one)
        if last is not None and lanes.shape == last[0].shape and np.array_equal(lanes, last[0]):
            return last[1], last[2]
        j, key = self.j[lanes], self.key[lanes]
        self._last = (lanes.copy(), j, key)
        return j, key

    def next_1d(self, lanes: np.ndarray | None = None) -> np.ndarray:
        """One number in [0, 1) per lane: (m,) float32 (m = len(lanes), or all samples)."""
        j, key = self._lanes(lanes)
        d = self.dimension
        self.dimension += 1
        return self.sampler.sample_1d(j, key, d)

    def next_2d(self, lanes: np.ndarray | None = None) -> np.ndarray:
        """Two numbers in [0, 1) per lane, stratified jointly: (2, m) float32."""
        j, key = self._lanes(lanes)
        d = self.dimension
        self.dimension += 1
        return self.sampler.sample_2d(j, key, d)

    def next_1d_2d(self, lanes: np.ndarray | None = None) -> np.ndarray:
        """`next_1d` then `next_2d` (the same numbers), stacked: (3, m) float32, drawn into one
        block (a sampler that can writes its rows in place: no copy that stacks them)."""
        j, key = self._lanes(lanes)
        d = self.dimension
        self.dimension += 2
        return self.sampler.sample_1d_2d(j, key, d, np.empty((3, j.size), np.float32))


class IndependentStream:
    """Independent uniform numbers from one numpy Generator, drawn in call order.

    Lanes only say how many numbers to draw. The draws are exactly those the renderer made before
    samplers existed (`rng.random((k, m), np.float32)` row by row), so images are bit for bit
    the same for a seed.
    """

    def __init__(self, rng: np.random.Generator, n: int, pixel=None, replicate=None):
        self.rng = rng
        self.n = n
        self.pixel = pixel
        self.replicate = replicate
        #: independent randomisations are the variance groups themselves
        self.group = replicate
        self.dimension = 0

    def __getattr__(self, name):
        # an integrator written for a numpy Generator (random, integers, ...) still works: it
        # draws from the same generator, in call order
        if name == "rng":
            raise AttributeError(name)
        return getattr(self.rng, name)

    def next_1d(self, lanes=None) -> np.ndarray:
        self.dimension += 1
        return self.rng.random(self.n if lanes is None else len(lanes), dtype=np.float32)

    def next_2d(self, lanes=None) -> np.ndarray:
        self.dimension += 1
        return self.rng.random((2, self.n if lanes is None else len(lanes)), dtype=np.float32)

    def next_1d_2d(self, lanes=None) -> np.ndarray:
        """`next_1d` then `next_2d`, stacked (3, k): the Generator fills the rows in order,
        so one call draws the same numbers as the two, without the copy that stacks them."""
        self.dimension += 2
        return self.rng.random((3, self.n if lanes is None else len(lanes)), dtype=np.float32)


def as_stream(source, n: int):
    """A stream from a stream, or from a numpy Generator (independent numbers) for n samples."""
    if isinstance(source, np.random.Generator):
        return IndependentStream(source, n)
    if not hasattr(source, "next_2d"):
        raise TypeError(f"expected a sample stream or a numpy Generator, got {type(source).__name__}")
    return source


class Sampler:
    """A sampler plugin: which numbers in [0, 1) each (camera sample, dimension) gets.

    sample_count: samples per pixel as asked; `sample_count` after construction is what is
    rendered (Mitsuba's rounding for its samplers, with a warning). seed: Mitsuba's seed offset,
    added to the render seed. randomizations: K independent randomisations of the pattern per
    pixel (each of sample_count / K points); with K ≥ 2 the film estimates the variance of the
    pixel mean from the spread of the K means, which stays honest for correlated samples.
    """

    name = "base"
    #: False when every number is independent of every other (the per-sample variance is honest)
    correlated = True
    #: the Mitsuba properties this sampler reads, with their defaults
    defaults: dict = {}
    default_randomizations = 1
    #: True for a sampler the scene file did not name (made by the loader for an spp override)
    implied = False

    def __init__(self, sample_count: int = 4, seed: int = 0, randomizations: int | None = None,
                 warn: bool = True, where: str = "", **props):
        unknown = sorted(set(props) - set(self.defaults))
        if unknown:
            raise ValueError(f"sampler '{self.name}' has no parameter {', '.join(unknown)}; "
                             f"it takes sample_count, seed, randomizations"
                             f"{''.join(', ' + k for k in sorted(self.defaults))}")
        for key, value in {**self.defaults, **props}.items():
            setattr(self, key, value)
        self.props = dict(props)
        self.seed = int(seed)
        K = self.default_randomizations if randomizations is None else int(randomizations)
        if K < 1:
            raise ValueError(f"randomizations must be at least 1, got {K}")
        if int(sample_count) < 1:
            raise ValueError(f"sample_count (spp) must be at least 1, got {sample_count}")
        self.randomizations = K
        self.requested = int(sample_count)
        # every randomisation gets a full pattern of the size this sampler supports
        self.pattern_count = self.round_count(-(-self.requested // K))
        self.sample_count = self.pattern_count * K
        # the film's variance groups: the randomisations, unless `prepare` finds finer ones
        self.variance_groups, self.group_block = K, 1
        self.prepare()
        if warn and self.sample_count != self.requested:
            per = f" ({K} randomisations of {self.pattern_count})" if K > 1 else ""
            warnings.warn(f"{where + ': ' if where else ''}the '{self.name}' sampler "
                          f"{self.rounding_rule}: rendering "
                          f"{self.sample_count} samples per pixel instead of {self.requested}{per}",
                          stacklevel=3)

    @classmethod
    def from_props(cls, props):
        """The sampler a scene file's `<sampler>` describes (Mitsuba's properties only: a file
        stays loadable by Mitsuba; the number of randomisations is a render setting)."""
        n = props.int("sample_count", 4, minimum=1)
        seed = props.int("seed", 0)
        extra = {}
        for key, default in cls.defaults.items():
            extra[key] = props.bool(key, default) if isinstance(default, bool) else \
                props.int(key, default, minimum=2)
        sampler = cls(n, seed, where=str(props.where), **extra)
        sampler.implied = bool(getattr(props.d, "implied", False))
        return sampler

    def to_mitsuba(self) -> dict:
        """The Mitsuba `load_dict` fragment of this sampler (its type, count, seed and options)."""
        return {"type": self.name, "sample_count": self.sample_count, "seed": self.seed,
                **self.props}

    #: how `round_count` rounds, for the warning
    rounding_rule = "takes any sample count"

    @classmethod
    def round_count(cls, n: int) -> int:
        """The pattern size this sampler renders when asked for n points (Mitsuba's rule)."""
        return n

    def prepare(self) -> None:
        """Precompute what depends on the pattern size (tables, resolutions)."""

    def with_sample_count(self, n: int, warn: bool = True) -> "Sampler":
        """The same sampler with another sample count (rounded by the same rule)."""
        return type(self)(n, self.seed, self.randomizations, warn=warn, **self.props)

    def __repr__(self):
        extra = "".join(f", {k}={v}" for k, v in self.props.items())
        return (f"{type(self).__name__}(sample_count={self.sample_count}, seed={self.seed}, "
                f"randomizations={self.randomizations}{extra})")

    def identity(self) -> str:
        """Everything that decides the numbers except the sample count, e.g. for resuming."""
        extra = "".join(f", {k}={v}" for k, v in sorted(self.props.items()))
        return f"{self.name}(seed={self.seed}, randomizations={self.randomizations}{extra})"

    @property
    def honest_variance(self) -> bool:
        """Whether the film's variance of the pixel mean is honest for this sampler: unbiased
        (independent samples, or K ≥ 2 randomisations), or conservative (sobol's blocks)."""
        return not self.correlated or self.variance_groups >= 2

    def variance_method(self) -> str:
        """How the film estimates the variance of a pixel mean, in words."""
        if self.variance_groups < 2:
            return "per-sample"
        if self.randomizations >= 2:
            return f"from {self.randomizations} randomisations"
        L = self.group_block
        return (f"from {self.variance_groups} blocks of {L} sample{'s' if L > 1 else ''} of the "
                "sequence (conservative)")

    def group_of(self, k: np.ndarray) -> np.ndarray | None:
        """The variance group (k div L) mod G of a pixel's k-th samples, (n,) int64; None for
        one group (G = 1), whose film keeps no groups apart (two int64 divisions a wavefront saved)."""
        if self.variance_groups < 2:
            return None
        g = np.asarray(k, np.int64) // self.group_block
        return g - (g // self.variance_groups) * self.variance_groups

    def stream(self, sample_index: np.ndarray, n_pixels: int, seed: int,
               rng: np.random.Generator | None = None):
        """The stream of a chunk of camera samples (global indices, see the module docstring)."""
        return SampleStream(self, sample_index, n_pixels, seed + self.seed)

    # the pattern: point j (m,) uint32 of the randomisations keyed by key (m,) uint32, dimension d
    def sample_1d(self, j: np.ndarray, key: np.ndarray, d: int) -> np.ndarray:
        raise NotImplementedError

    def sample_2d(self, j: np.ndarray, key: np.ndarray, d: int) -> np.ndarray:
        raise NotImplementedError

    def sample_1d_2d(self, j: np.ndarray, key: np.ndarray, d: int, out: np.ndarray) -> np.ndarray:
        """Dimension d's 1D draw in out[0] and dimension d + 1's 2D draw in out[1:], out (3, m)
        float32 (a sampler that can write its draws in place overrides this)."""
        out[0] = self.sample_1d(j, key, d)
        out[1:] = self.sample_2d(j, key, d + 1)
        return out


def unit(x: np.ndarray) -> np.ndarray:
    """float32 values clamped below 1 (stratum + jitter divided by the strata may round to 1).
    A float32 x is clamped in place (the samplers pass their own temporaries)."""
    x = x.astype(np.float32, copy=False)
    return np.minimum(x, ONE_MINUS, out=x)


def draw_1d(source, lanes, n: int) -> np.ndarray:
    """One 1D draw for `lanes` (n of them) from a stream or a numpy Generator: (n,) float32."""
    return as_stream(source, n).next_1d(lanes)


def draw_1d_2d(source, lanes, n: int) -> np.ndarray:
    """A 1D draw (a discrete choice: a lobe, a light) then a 2D draw (a point), stacked: (3, n).

    From a Generator this is exactly `rng.random((3, n), np.float32)` (rows in order), which a
    stream of independent numbers draws in one call (`IndependentStream.next_1d_2d`); a
    sampler's stream draws into one block (`SampleStream.next_1d_2d`), and the engine's batch of
    wavefronts hands the draw to theirs (engine/stacked.py)."""
    s = as_stream(source, n)
    if hasattr(type(s), "next_1d_2d"):
        return s.next_1d_2d(lanes)
    return np.concatenate([s.next_1d(lanes)[None], s.next_2d(lanes)])


def draw_2d(source, lanes, n: int) -> np.ndarray:
    """One 2D draw for `lanes` (n of them) from a stream or a numpy Generator: (2, n) float32."""
    return as_stream(source, n).next_2d(lanes)

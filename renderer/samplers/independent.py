"""Mitsuba's samplers as sample counts: `independent`, and the stratified family rendered with it.

Until the sampler object lands, a sampler plugin holds the number of samples per pixel; the
renderer draws independent uniform numbers. The stratified family (`stratified`,
`multijitter`, `ldsampler`, `orthogonal`) is rendered with independent numbers at the sample
count Mitsuba rounds it to, with a warning: the same expected image, different noise.
"""
from __future__ import annotations

import math
import warnings

from ..registry import register


@register("sampler", "independent")
class IndependentSampler:
    """Independent uniform numbers in [0, 1).

    Parameters:
    - sample_count (integer, 4): samples per pixel
    - seed (integer, 0): accepted and ignored (the render's seed decides)
    """

    def __init__(self, sample_count: int = 4):
        self.sample_count = int(sample_count)

    def __repr__(self):
        return f"{type(self).__name__}(sample_count={self.sample_count})"

    @classmethod
    def from_props(cls, props):
        props.int("seed", 0)
        return cls(props.int("sample_count", 4, minimum=1))

    def to_mitsuba(self) -> dict:
        return {"type": "independent", "sample_count": self.sample_count}


@register("sampler", "stratified", "multijitter", "ldsampler", "orthogonal")
class RoundedSampler(IndependentSampler):
    """Mitsuba's stratified samplers, rendered with independent numbers at Mitsuba's count.

    Difference from Mitsuba: the noise is that of the independent sampler (a warning says so);
    the sample count is rounded as Mitsuba rounds it (see `rounded_sample_count`).

    Parameters:
    - sample_count (integer, 4): samples per pixel before Mitsuba's rounding
    - seed (integer, 0): accepted and ignored
    - jitter (boolean, true): stratified, multijitter and orthogonal; accepted and ignored
    - strength (integer, 2): orthogonal only; accepted and ignored
    """

    @classmethod
    def from_props(cls, props):
        props.int("seed", 0)
        n = props.int("sample_count", 4, minimum=1)
        t = props.type
        if t in ("stratified", "multijitter", "orthogonal"):
            props.bool("jitter", True)
        if t == "orthogonal":
            props.int("strength", 2, minimum=2)
        rounded = rounded_sample_count(t, n)
        warnings.warn(f"{props.where}: the '{t}' sampler is rendered with the independent "
                      f"sampler at its {rounded} samples per pixel (same expected image, "
                      "different noise)", stacklevel=2)
        return cls(rounded)


def rounded_sample_count(sampler: str, n: int) -> int:
    """The sample count Mitsuba actually takes for each of its samplers (it rounds it up).

    stratified: a square, ⌈√n⌉²; multijitter: ⌊√n⌋ columns of ⌈n / ⌊√n⌋⌉; ldsampler: a
    power of 4, at least 4; orthogonal: p² for the smallest prime p ≥ ⌈√n⌉.
    """
    if sampler == "stratified":
        return math.ceil(math.sqrt(n)) ** 2
    if sampler == "multijitter":
        cols = max(1, math.isqrt(n))
        return cols * math.ceil(n / cols)
    if sampler == "ldsampler":
        k = 4
        while k < n:
            k *= 4
        return k
    if sampler == "orthogonal":
        p = max(2, math.ceil(math.sqrt(n)))
        while any(p % q == 0 for q in range(2, math.isqrt(p) + 1)):
            p += 1
        return p * p
    return n

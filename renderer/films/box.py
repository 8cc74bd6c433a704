"""Mitsuba's `box` reconstruction filter: each pixel averages the samples that fall inside it."""
from __future__ import annotations

from ..registry import register


@register("rfilter", "box")
class BoxFilter:
    """The box filter of radius ½ pixel: a pixel is the plain mean of the samples inside it.

    Our camera draws each sample uniformly inside its pixel, which is exactly the box filter;
    only Mitsuba's default radius is supported.

    Parameters:
    - radius (float, 0.5): only 0.5 (one pixel)
    """

    radius = 0.5

    def __repr__(self):
        return "BoxFilter()"

    @classmethod
    def from_props(cls, props):
        radius = props.float("radius", 0.5)
        if radius != 0.5:
            raise props.at("radius").error(f"only the default box radius 0.5 (one pixel) is "
                                           f"supported, got {radius:g}")
        return cls()

    def to_mitsuba(self) -> dict:
        return {"type": "box"}

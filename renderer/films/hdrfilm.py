"""Mitsuba's `hdrfilm`: the image's size and format, and its reconstruction filter."""
from __future__ import annotations

from ..registry import register
from .box import BoxFilter
from .gaussian import GaussianFilter


@register("film", "hdrfilm")
class HDRFilm:
    """The film of a sensor: width × height pixels, written as OpenEXR (R, G, B + variance).

    The pixel values themselves are accumulated by `renderer.film.Film`. As in Mitsuba, a film
    that names no rfilter uses the gaussian (σ = 0.5 pixel), sampled rather than splatted (see
    films/separable.py: same expectation, independent pixels). Difference from Mitsuba: the
    pixel and component formats are accepted and the image is always written as RGB float32
    with a variance layer.

    Parameters:
    - width (integer, 768): pixels across
    - height (integer, 576): pixels down
    - pixel_format (string, "rgb"): "rgb" or "rgba" (written as rgb)
    - component_format (string, "float16"): "float16" or "float32" (written as float32)
    - file_format (string, "openexr"): "openexr" (or "exr")
    - rfilter (nested rfilter, gaussian): box, tent or gaussian, see `renderer plugins`
    """

    def __init__(self, width: int = 768, height: int = 576, rfilter=None,
                 pixel_format: str = "rgb", component_format: str = "float16"):
        self.width, self.height = int(width), int(height)
        # built in code without a filter: the box (each sample in its own pixel); a scene file
        # that names none gets Mitsuba's gaussian (from_props)
        self.rfilter = rfilter if rfilter is not None else BoxFilter()
        self.pixel_format, self.component_format = pixel_format, component_format

    def __repr__(self):
        return f"HDRFilm({self.width}x{self.height}, {self.rfilter!r})"

    @classmethod
    def from_props(cls, props):
        width = props.int("width", 768, minimum=1)
        height = props.int("height", 576, minimum=1)
        pixel_format = props.string("pixel_format", "rgb", ("rgb", "rgba"))
        component_format = props.string("component_format", "float16", ("float16", "float32"))
        props.string("file_format", "openexr", ("openexr", "exr"))
        filters = props.plugins(("rfilter",))
        if len(filters) > 1:
            raise filters[1][2].error("the film has a second rfilter")
        # no rfilter: Mitsuba's default, the gaussian
        rfilter = filters[0][1] if filters else GaussianFilter()
        return cls(width, height, rfilter, pixel_format, component_format)

    def to_mitsuba(self) -> dict:
        return {"type": "hdrfilm", "width": self.width, "height": self.height,
                "rfilter": self.rfilter.to_mitsuba(), "pixel_format": "rgb",
                "component_format": "float32"}

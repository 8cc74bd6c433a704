"""Mitsuba's `hdrfilm`: the image's size and format, and its reconstruction filter."""
from __future__ import annotations

from ..registry import register
from .box import BoxFilter


@register("film", "hdrfilm")
class HDRFilm:
    """The film of a sensor: width × height pixels, written as OpenEXR (R, G, B + variance).

    The pixel values themselves are accumulated by `renderer.film.Film`. Difference from Mitsuba:
    the film must name its rfilter (Mitsuba's default gaussian blurs across pixels; this renderer
    refuses to change filter silently); the pixel and component formats are accepted and the
    image is always written as RGB float32 with a variance layer.

    Parameters:
    - width (integer, 768): pixels across
    - height (integer, 576): pixels down
    - pixel_format (string, "rgb"): "rgb" or "rgba" (written as rgb)
    - component_format (string, "float16"): "float16" or "float32" (written as float32)
    - file_format (string, "openexr"): "openexr" (or "exr")
    - rfilter (nested rfilter): required, see `renderer plugins`
    """

    def __init__(self, width: int = 768, height: int = 576, rfilter=None,
                 pixel_format: str = "rgb", component_format: str = "float16"):
        self.width, self.height = int(width), int(height)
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
        if not filters:
            raise props.where.error("the film has no rfilter: Mitsuba's default is gaussian, "
                                    "which blurs across pixels; add an explicit box rfilter "
                                    "(XML: <rfilter type=\"box\"/>)")
        if len(filters) > 1:
            raise filters[1][2].error("the film has a second rfilter")
        return cls(width, height, filters[0][1], pixel_format, component_format)

    def to_mitsuba(self) -> dict:
        return {"type": "hdrfilm", "width": self.width, "height": self.height,
                "rfilter": self.rfilter.to_mitsuba(), "pixel_format": "rgb",
                "component_format": "float32"}

"""Mitsuba's `hdrfilm`: the image's size, crop window and format, and its reconstruction filter."""
from __future__ import annotations

from ..registry import register
from .box import BoxFilter
from .gaussian import GaussianFilter
from .pixel_formats import PIXEL_FORMATS


@register("film", "hdrfilm")
class HDRFilm:
    """The film of a sensor: width × height pixels, written as OpenEXR.

    The pixel values themselves are accumulated by `renderer.film.Film`. A crop window
    (crop_offset_x/y, crop_width/height) renders only that part of the film, and the image is
    the window's size (as Mitsuba writes it). `pixel_format` picks the EXR channels as Mitsuba
    does (R, G, B; + A; Y; Y, A; X, Y, Z; + A), converted from our linear sRGB; alpha is the
    fraction of camera samples that hit a surface (or a visible environment).

    As in Mitsuba, a film that names no rfilter uses the gaussian (σ = 0.5 pixel), sampled
    rather than splatted (see films/separable.py: same expectation, independent pixels).
    Differences from Mitsuba: our `variance.R/G/B` layer is written beside rgb and rgba only; float32 unless float16 is asked for explicitly
    (Mitsuba's default is float16; uint32 is refused).

    Parameters:
    - width (integer, 768): pixels across
    - height (integer, 576): pixels down
    - crop_offset_x (integer, 0): the crop window's left column
    - crop_offset_y (integer, 0): the crop window's top row
    - crop_width (integer, width - crop_offset_x): the window's width (the image's)
    - crop_height (integer, height - crop_offset_y): the window's height (the image's)
    - pixel_format (string, "rgb"): rgb, rgba, luminance, luminance_alpha, xyz or xyza
    - component_format (string, "float16"): float16 or float32 (written as float32 unless given)
    - file_format (string, "openexr"): "openexr" (or "exr")
    - sample_border (boolean, false): accepted (a box filter reaches no neighbour)
    - rfilter (nested rfilter, gaussian): box, tent or gaussian, see `renderer plugins`
    """

    def __init__(self, width: int = 768, height: int = 576, rfilter=None,
                 pixel_format: str = "rgb", component_format: str = "float16", crop=None,
                 half: bool = False):
        self.width, self.height = int(width), int(height)
        # built in code without a filter: the box (each sample in its own pixel); a scene file
        # that names none gets Mitsuba's gaussian (from_props)
        self.rfilter = rfilter if rfilter is not None else BoxFilter()
        self.pixel_format, self.component_format = pixel_format, component_format
        #: (offset x, offset y, width, height) of the part rendered
        self.crop = tuple(crop) if crop is not None else (0, 0, self.width, self.height)
        #: write the image as half floats (float16 asked for explicitly)
        self.half = half

    def __repr__(self):
        crop = "" if self.crop == (0, 0, self.width, self.height) else f", crop={self.crop}"
        return f"HDRFilm({self.width}x{self.height}{crop}, {self.rfilter!r})"

    @classmethod
    def from_props(cls, props):
        width = props.int("width", 768, minimum=1)
        height = props.int("height", 576, minimum=1)
        ox = props.int("crop_offset_x", 0, minimum=0)
        oy = props.int("crop_offset_y", 0, minimum=0)
        cw = props.int("crop_width", max(width - ox, 1), minimum=1)
        ch = props.int("crop_height", max(height - oy, 1), minimum=1)
        if ox + cw > width or oy + ch > height:
            raise props.where.error(f"the crop window ({cw}x{ch} at {ox}, {oy}) does not fit "
                                    f"in the {width}x{height} film")
        pixel_format = props.string("pixel_format", "rgb", tuple(PIXEL_FORMATS))
        half = props.has("component_format") and props.raw("component_format") == "float16"
        component_format = props.string("component_format", "float16", ("float16", "float32"))
        props.string("file_format", "openexr", ("openexr", "exr"))
        props.bool("sample_border", False)
        filters = props.plugins(("rfilter",))
        if len(filters) > 1:
            raise filters[1][2].error("the film has a second rfilter")
        # no rfilter: Mitsuba's default, the gaussian
        rfilter = filters[0][1] if filters else GaussianFilter()
        return cls(width, height, rfilter, pixel_format, component_format, (ox, oy, cw, ch),
                   half)

    def to_mitsuba(self) -> dict:
        d = {"type": "hdrfilm", "width": self.width, "height": self.height,
             "rfilter": self.rfilter.to_mitsuba(), "component_format": "float32",
             # references compare colour: Mitsuba's render tensor is then R, G, B as ours
             "pixel_format": "rgb"}
        if self.crop != (0, 0, self.width, self.height):
            d.update(crop_offset_x=self.crop[0], crop_offset_y=self.crop[1],
                     crop_width=self.crop[2], crop_height=self.crop[3])
        return d

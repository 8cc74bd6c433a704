"""Mitsuba 3's catalogue of plugin types, and why a type cannot be used somewhere.

`MITSUBA_PLUGINS` lists every plugin type Mitsuba 3 (3.5–3.6) ships, by kind; what we support is
what the registry holds (`renderer.registry`). The loader uses `kind_of_type` to know what a
type is, and `type_problem` for the one-line error when it is not registered here or stands in
the wrong place.
"""
from __future__ import annotations

from .. import registry

__all__ = ["MITSUBA_PLUGINS", "kind_of_type", "type_problem", "supported", "a_kind"]

#: every plugin type of Mitsuba 3, by kind (spectra such as `regular` or `blackbody` are values)
MITSUBA_PLUGINS = {
    "shape": ("obj", "ply", "serialized", "sphere", "cube", "rectangle", "disk", "cylinder",
              "bsplinecurve", "linearcurve", "sdfgrid", "shapegroup", "instance", "ellipsoids",
              "ellipsoidsmesh", "merge"),
    "bsdf": ("diffuse", "dielectric", "thindielectric", "roughdielectric", "conductor",
             "roughconductor", "hair", "measured", "plastic", "roughplastic", "bumpmap",
             "normalmap", "blendbsdf", "mask", "twosided", "principled", "principledthin",
             "pplastic", "polarizer", "retarder", "circular", "measured_polarized", "null"),
    "emitter": ("area", "point", "constant", "envmap", "spot", "projector", "directional",
                "directionalarea", "sunsky"),
    "sensor": ("perspective", "orthographic", "thinlens", "radiancemeter", "irradiancemeter",
               "distant", "batch"),
    "film": ("hdrfilm", "specfilm"),
    "rfilter": ("box", "tent", "gaussian", "mitchell", "catmullrom", "lanczos"),
    "sampler": ("independent", "stratified", "multijitter", "orthogonal", "ldsampler"),
    "integrator": ("direct", "path", "aov", "volpath", "volpathmis", "prb", "prb_basic",
                   "direct_projective", "prb_projective", "prbvolpath", "moment", "stokes",
                   "ptracer", "depth"),
    "texture": ("bitmap", "checkerboard", "mesh_attribute", "volume"),
    "medium": ("homogeneous", "heterogeneous"),
    "phase": ("isotropic", "hg", "sggx", "tabphase", "blendphase", "rayleigh"),
    "volume": ("constvolume", "gridvolume"),
}


def supported(kind: str) -> tuple[str, ...]:
    """The Mitsuba names of `kind` that are registered (and so can be loaded)."""
    return tuple(registry.registered(kind))


def kind_of_type(t) -> str | None:
    """The kind of the plugin type `t`: registered first (our own extras too), then Mitsuba's."""
    for kind in registry.KINDS:
        if registry.plugin_class(kind, t) is not None:
            return kind
    for kind, types in MITSUBA_PLUGINS.items():
        if t in types:
            return kind
    return None


def a_kind(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def type_problem(t, kinds) -> str | None:
    """Why the plugin type `t` cannot be used where one of `kinds` is expected (None if it can)."""
    expected = " or ".join(kinds)
    if not isinstance(t, str):
        return f"the plugin type must be a string, got {type(t).__name__}"
    kind = kind_of_type(t)
    if kind is not None and kind in kinds and registry.plugin_class(kind, t) is not None:
        return None
    if kind == "integrator" and kind in kinds:
        return None                 # every Mitsuba integrator loads; the engine says what runs
    if kind == "rfilter" and supported("rfilter") == ("box",):
        return (f"rfilter '{t}' is not supported: only the box filter is (each pixel integrates "
                "a box; Mitsuba's default gaussian blurs across pixels), use rfilter type 'box'")
    if kind == "rfilter":
        return (f"rfilter '{t}' is not supported (supported: {', '.join(supported('rfilter'))}; "
                "Mitsuba's default gaussian blurs across pixels, write the filter you mean)")
    if kind in ("texture", "volume") and not supported(kind):
        return (f"textures ('{t}') are not supported; give a constant instead: an rgb, a float "
                "or a constant spectrum")
    if kind in ("medium", "phase") and not supported(kind):
        return f"participating media ({kind} '{t}') are not supported yet"
    if kind is not None and kind in kinds:
        return (f"{kind} type '{t}' is not supported yet; supported {kind} types: "
                f"{', '.join(supported(kind)) or 'none'}")
    if kind is not None:
        return f"'{t}' is {a_kind(kind)} type, not {a_kind(expected)} type"
    listed = "; ".join(f"{k} types: {', '.join(supported(k))}" for k in kinds if supported(k))
    return f"unknown {expected} type '{t}' (supported {listed})"

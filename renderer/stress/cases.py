"""The stress cases: scenes at the edges of float32 and of the models, each with its closed form.

Most cases are white furnaces. In a closed box whose every surface is diffuse with albedo a and
emits L_e toward the inside, the radiance is the same everywhere, L = L_e + a·L, so every pixel
is L_e/(1 − a) (2 for a = ½) — whatever the box's size or position, however its walls are cut
into triangles, whatever closed opaque objects of the same material stand inside it. A closed
dielectric body inside that furnace sees the field η²·L_e/(1 − a) (radiance scales by η² across
the interface) as long as no direction is trapped by total internal reflection, which a camera
at the centre of a sphere guarantees. The other closed forms are one bounce under a constant
sky (a flat surface cannot see itself: L = ρ·L_env), emitters seen directly, and the geometric
sum L_e·(1 − a^k)/(1 − a) of a furnace at max_depth k, and the irradiance of a polygonal light
by Lambert's formula (`polygon_irradiance`) for a light seen edge-on.

A case is judged on the red channel's pixel average (every scene is grey) against its closed
form, by a z-test from the film's variance of the mean; a case without noise must match to
float32 resolution. Families: scale, geometry, normals, grazing, materials, radiance, roulette,
and media (participating media: σt from 10⁻⁶ to 10⁴, albedo 0 and 1, Henyey–Greenstein
g = ±0.999), whose cases live in media.py and are appended to `CASES` at the end.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from .. import load_dict
from ..shapes import geometry as sh
from ..scene import transform as tf
from .scenes import (area, diffuse, inward_cube_faces, rgb, sensor, sliver_cube, tilted_plane,
                     write_obj)

#: the furnace's albedo and emission, and its closed form L_e/(1 − a)
FURNACE_ALBEDO, FURNACE_LE = 0.5, 1.0
FURNACE_L = FURNACE_LE / (1 - FURNACE_ALBEDO)
#: the sky and albedo of the one-bounce cases: L = ρ·L_env
SKY, RHO = 1.5, 0.6

#: the path tracers a furnace is rendered with
PATH_TRACERS = (("path_bsdf", {}), ("path_nee", {}), ("path", {}))


@dataclass
class Case:
    """One scene with a known answer.

    build(scratch) -> Scene: scratch is a folder for mesh files. expected: the closed form of
    the red channel's average over `mask(scene)` (all pixels when None). integrators: (name,
    parameters) pairs it is rendered with. fast: part of the default test run. judged: False for
    a row shown only for comparison (a rule known to fail there), which never fails the table.
    model_error: a bound on how far the closed form itself may be from the truth (a limit
    whose neglected term is known), added to the statistical allowance; 0 for exact forms.
    """

    name: str
    family: str
    what: str
    build: Callable[[Path], object]
    expected: float
    integrators: tuple = PATH_TRACERS
    spp: int = 32
    fast: bool = False
    mask: Callable | None = None
    judged: Callable[[str, dict], bool] = field(default=lambda name, params: True)
    model_error: float = 0.0


# -- furnaces ----------------------------------------------------------------------------------
def furnace_dict(size: float = 1.0, center=(0.0, 0.0, 0.0), rotation=None, res: int = 8,
                 spp: int = 32, albedo: float = FURNACE_ALBEDO) -> dict:
    """The glowing diffuse cube of half-size `size` at `center` (optionally rotated), seen from
    its centre."""
    c = np.asarray(center, float)
    r = tf.identity() if rotation is None else tf.rotate(*rotation)
    look = (r[:3, :3] @ np.array([0.3, 0.2, 1.0])) * size
    up = r[:3, :3] @ np.array([0.0, 1.0, 0.0])
    return {"type": "scene",
            "sensor": sensor(c, c + look, up, 90, res, spp, length=size),
            "box": {"type": "cube", "flip_normals": True,
                    "to_world": tf.translate(c) @ r @ tf.scale(size),
                    "bsdf": diffuse(albedo), "emitter": area(FURNACE_LE)}}


def _scaled_furnace(size, center=(0, 0, 0), rotation=None):
    return lambda scratch: load_dict(furnace_dict(size, center, rotation),
                                     source=f"<furnace size {size:g} at {tuple(center)}>")


def _sliver_furnace(scratch: Path):
    v, f = sliver_cube(slivers=2000, degenerate=True)
    path = write_obj(scratch / "sliver-cube.obj", v, f)
    d = furnace_dict()
    d["box"] = {"type": "obj", "filename": str(path), "face_normals": True,
                "bsdf": diffuse(FURNACE_ALBEDO), "emitter": area(FURNACE_LE)}
    return load_dict(d, source="<furnace of slivers>")


def _coincident_furnace(scratch: Path):
    """Inside the furnace: a second floor coincident with the first, of the same material.

    Only the path tracer without NEE has a closed form here: a ray meets one of the two copies,
    whichever Embree reports, and sees the same surface. With NEE both copies are lights and
    neither hides the other, so their emission counts twice: the scene itself is ambiguous."""
    d = furnace_dict()
    _, n, u, v = inward_cube_faces()[2]                       # the floor y = −1, facing +y
    d["floor2"] = {"type": "rectangle", "to_world": tf.translate([0, -1, 0]) @ _frame(u, v, n),
                   "bsdf": diffuse(FURNACE_ALBEDO), "emitter": area(FURNACE_LE)}
    return load_dict(d, source="<furnace with a coincident floor>")


def _touching_furnace(scratch: Path):
    """Inside the furnace: a block touching the floor and the wall x = 1 (outward normals), and
    a second block touching the first along a face, all of the furnace's material."""
    d = furnace_dict()
    d["block"] = {"type": "cube", "to_world": tf.translate([0.7, -0.7, 0.2]) @ tf.scale(0.3),
                  "bsdf": diffuse(FURNACE_ALBEDO), "emitter": area(FURNACE_LE)}
    d["block2"] = {"type": "cube", "to_world": tf.translate([0.7, -0.7, -0.4]) @ tf.scale(0.3),
                   "bsdf": diffuse(FURNACE_ALBEDO), "emitter": area(FURNACE_LE)}
    return load_dict(d, source="<furnace with touching blocks>")


def _frame(u, v, n):
    """The matrix taking the rectangle's x, y, z (front normal) axes to u, v, n."""
    m = tf.identity()
    m[:3, 0], m[:3, 1], m[:3, 2] = u, v, n
    return m


def _camera_in_solid(scratch: Path):
    """The camera inside a closed opaque cube (outward normals) that stands in the furnace: it
    sees only back faces, which neither reflect (one-sided diffuse) nor emit (one-sided area)."""
    d = furnace_dict()
    d["solid"] = {"type": "cube", "to_world": tf.scale(0.2),
                  "bsdf": diffuse(FURNACE_ALBEDO), "emitter": area(FURNACE_LE)}
    return load_dict(d, source="<camera inside a solid>")


def _glass_sphere(int_ior, ext_ior, inside: bool):
    def build(scratch: Path):
        v, f, _ = sh.sphere(64)
        path = write_obj(scratch / "sphere.obj", v, f)
        d = furnace_dict(spp=64)
        if not inside:
            d["sensor"] = sensor([0.0, 0.0, -0.95], [0.0, 0.0, 0.0], [0, 1, 0], 60, 8, 64)
        d["glass"] = {"type": "obj", "filename": str(path), "face_normals": True,
                      "to_world": tf.scale(0.5),
                      "bsdf": {"type": "dielectric", "int_ior": float(int_ior),
                               "ext_ior": float(ext_ior)}}
        where = "inside" if inside else "outside"
        return load_dict(d, source=f"<glass sphere η {int_ior:g}/{ext_ior:g}, camera {where}>")
    return build


def deep_furnace_radiance(albedo: float, max_depth: int) -> float:
    """L = L_e Σ_{j<k} a^j = L_e (1 − a^k)/(1 − a) for k = max_depth path vertices."""
    return FURNACE_LE * (1 - albedo ** max_depth) / (1 - albedo)


def _deep_furnace(albedo: float):
    return lambda scratch: load_dict(furnace_dict(res=4, spp=64, albedo=albedo),
                                     source=f"<furnace of albedo {albedo:g}>")


#: the deep furnace: albedo 0.999 at max_depth 1000
DEEP_ALBEDO, DEEP_DEPTH = 0.999, 1000


# -- one bounce under a constant sky -----------------------------------------------------------
def _sky_scene(camera: dict, shape: dict, source: str):
    return load_dict({"type": "scene", "sensor": camera, "shape": shape,
                      "sky": {"type": "constant", "radiance": rgb(SKY)}}, source=source)


def _grazing(cos_theta: float):
    """The camera at height c above the plane z = 0 looks along (1, 0, −c): every ray meets the
    plane about one unit away at cos θ ≈ c, inside a field of view of a tenth of that angle."""
    def build(scratch: Path):
        c = float(cos_theta)
        fov = np.degrees(0.1 * c)
        cam = sensor([0.0, 0.0, c], [1.0, 0.0, 0.0], [0, 0, 1], fov, 8, 32)
        plane = {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                 "bsdf": diffuse(RHO)}
        return _sky_scene(cam, plane, f"<grazing view, cos θ = {c:g}>")
    return build


# -- a light seen edge-on ----------------------------------------------------------------------
#: the edge-on light: radiance, and the square's half-size (it stands on the floor, 2 × 2)
EDGE_LE, EDGE_HALF = 2.0, 1.0


def polygon_irradiance(x, n, vertices, radiance: float) -> float:
    """Irradiance at x (3,) with normal n (3,) from a Lambertian polygon of constant radiance,
    vertices (k, 3) in order, fully above x's tangent plane and facing x (Lambert's formula):
    E = L/2 · |Σ_i Θ_i · n·Γ_i|, Θ_i the angle between the directions to vertices i and i + 1,
    Γ_i the unit normal of the plane through x and that edge."""
    r = np.asarray(vertices, np.float64) - np.asarray(x, np.float64)
    r /= np.linalg.norm(r, axis=1, keepdims=True)
    total = 0.0
    for a, b in zip(r, np.roll(r, -1, axis=0)):
        cross = np.cross(a, b)
        theta = np.arctan2(np.linalg.norm(cross), float(a @ b))
        total += theta * float(np.asarray(n, np.float64) @ cross) / max(np.linalg.norm(cross), 1e-300)
    return 0.5 * radiance * abs(total)


def _edge_on_vertices(delta: float) -> np.ndarray:
    """The light: a 2 × 2 square standing on the floor in the plane x = δ, facing −x."""
    h = EDGE_HALF
    return np.array([[delta, -h, 0.0], [delta, h, 0.0], [delta, h, 2 * h], [delta, -h, 2 * h]])


def _edge_on_patch(delta: float) -> float:
    """Half-width of the floor patch the camera sees: 10⁻³ of the distance to the light."""
    return 1e-3 * delta


def edge_on_light_radiance(delta: float) -> float:
    """ρ/π · E at the origin of the floor, the light's plane δ away (see `_edge_on_light`)."""
    return RHO / np.pi * polygon_irradiance([0, 0, 0], [0, 0, 1], _edge_on_vertices(delta), EDGE_LE)


def edge_on_light_spread(delta: float) -> float:
    """How far ρ/π·E moves over the patch the camera sees (its corners): the model error of
    judging the image's average by the value at the patch's centre."""
    w = _edge_on_patch(delta)
    centre = edge_on_light_radiance(delta)
    corners = [RHO / np.pi * polygon_irradiance([sx * w, sy * w, 0], [0, 0, 1],
                                                _edge_on_vertices(delta), EDGE_LE)
               for sx in (-1, 1) for sy in (-1, 1)]
    return max(abs(c - centre) for c in corners)


def _edge_on_light(delta: float):
    """A diffuse floor z = 0 lit only by a square emitter standing on it in the plane x = δ,
    facing the origin; the camera looks straight down at a patch around the origin. From there
    the light is seen edge-on (cos θ_light = δ/r → 0 as δ → 0), its bottom edge lies in the
    floor's plane (shadow rays toward it graze the floor) and its nearest points are δ away
    (the solid-angle density r²/(A cos θ_light) spans many orders of magnitude)."""
    def build(scratch: Path):
        h = EDGE_HALF
        # rectangle [-1, 1]² (normal +z) to world: local x → world z, local y → world y, so
        # that the normal is −x; centred at (δ, 0, h)
        to_world = np.array([[0.0, 0.0, -1.0, delta], [0.0, h, 0.0, 0.0], [h, 0.0, 0.0, h],
                             [0.0, 0.0, 0.0, 1.0]])
        fov = np.degrees(2 * np.arctan(_edge_on_patch(delta)))
        cam = sensor([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0, 1, 0], fov, 8, 32)
        return load_dict({"type": "scene", "sensor": cam,
                          "floor": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                                    "bsdf": diffuse(RHO)},
                          "light": {"type": "rectangle", "to_world": to_world,
                                    "bsdf": diffuse(0.0), "emitter": area(EDGE_LE)}},
                         source=f"<light seen edge-on, δ = {delta:g}>")
    return build


def _normals_plane(tilt: float, flip: bool):
    """A large plane with vertex normals that disagree with its geometric normal, seen from
    above under the sky. Diffuse reflection in the shading frame still sees only sky: L = ρ·L_env
    while the viewer is on the shading normal's side, and 0 when the normals point down."""
    def build(scratch: Path):
        v, f, n = tilted_plane(tilt, flip)
        path = write_obj(scratch / "plane.obj", v, f, n)
        cam = sensor([0.0, 0.0, 2.0], [0.0, 0.0, 0.0], [0, 1, 0], 20, 8, 32)
        shape = {"type": "obj", "filename": str(path), "bsdf": diffuse(RHO)}
        return _sky_scene(cam, shape, f"<plane with normals tilted {tilt:g}°{' flipped' * flip}>")
    return build


def _open_mesh(twosided: bool):
    """A single rectangle (an open mesh) seen from behind under the sky, filling the view."""
    def build(scratch: Path):
        cam = sensor([0.0, 0.0, -1.0], [0.0, 0.0, 0.0], [0, 1, 0], 40, 8, 32)
        bsdf = {"type": "twosided", "bsdf": diffuse(RHO)} if twosided else diffuse(RHO)
        shape = {"type": "rectangle", "to_world": tf.scale([5.0, 5.0, 1.0]), "bsdf": bsdf}
        return _sky_scene(cam, shape, f"<open mesh from behind{', two-sided' * twosided}>")
    return build


def _rough_mirror(alpha: float):
    """A rough conductor plane (F = 1, GGX) seen straight down in a narrow view under the sky."""
    def build(scratch: Path):
        cam = sensor([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0, 1, 0], 1.0, 8, 64)
        shape = {"type": "rectangle", "to_world": tf.scale([1e3, 1e3, 1.0]),
                 "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": float(alpha)}}
        return _sky_scene(cam, shape, f"<rough mirror α = {alpha:g}>")
    return build


#: below this roughness the GGX mirror's albedo is taken as its limit 1 (see rough_mirror_albedo)
MIRROR_LIMIT_ALPHA = 1e-2


def mirror_limit_error(alpha: float) -> float:
    """How far the albedo of a GGX mirror (F = 1) at normal incidence is below 1, at most.

    At normal incidence the reflected direction leaves at twice the facet's angle, so facets
    steeper than 45° send light below the horizon: GGX slopes have P(tan θ_m > 1) = α²/(1 + α²).
    Shadowing of the reflected ray loses no more than that again, hence 2α².
    """
    return 2 * alpha * alpha


def rough_mirror_albedo(alpha: float, nodes: int = 512) -> float:
    """∫ f(wo, wi) cos θ_i dω_i at normal incidence for the GGX conductor with F = 1, by
    Gauss–Legendre quadrature in cos θ_i (the lobe is rotationally symmetric at normal
    incidence, so one azimuth suffices). At and below α = 10⁻² the albedo is within
    `mirror_limit_error` of its mirror limit 1, which is returned."""
    from ..bsdfs.roughconductor import RoughConductor

    if alpha <= MIRROR_LIMIT_ALPHA:
        return 1.0
    bsdf = RoughConductor("ggx", alpha=alpha)
    x, w = np.polynomial.legendre.leggauss(nodes)
    # cos θ_i on (0, 1], with the nodes crowded toward 1 where the lobe is
    t = 0.5 * (x + 1)
    mu = 1 - t ** 4
    dmu = 4 * t ** 3 * 0.5 * w
    wi = np.stack([np.sqrt(1 - mu * mu), np.zeros_like(mu), mu]).astype(np.float32)
    wo = np.tile(np.array([[0.0], [0.0], [1.0]], np.float32), (1, mu.size))
    f = bsdf.eval(wo, wi)[0].astype(float)
    return float(2 * np.pi * np.sum(f * mu * dmu))


# -- radiance 10⁸ beside 10⁻⁸ -----------------------------------------------------------------
def _bright_and_dim(scratch: Path):
    cam = sensor([0.0, 0.0, -2.0], [0.0, 0.0, 0.0], [0, 1, 0], 40, 8, 16)
    def panel(x0, x1, radiance):
        c = 0.5 * (x0 + x1)
        return {"type": "rectangle",
                "to_world": tf.translate([c, 0, 0]) @ tf.scale([0.5 * (x1 - x0), 3.0, 1.0])
                @ tf.rotate([0, 1, 0], 180),
                "bsdf": diffuse(0.0), "emitter": area(radiance)}
    return load_dict({"type": "scene", "sensor": cam, "bright": panel(0.0, 3.0, 1e8),
                      "dim": panel(-3.0, 0.0, 1e-8)}, source="<radiance 1e8 beside 1e-8>")


def _columns(first: int, last: int):
    def mask(scene):
        m = np.zeros((scene.camera.height, scene.camera.width), bool)
        m[:, first:last] = True
        return m
    return mask


def _bounded_only(name, params):
    return params.get("rr") != "mitsuba"


def _judge_all(name, params):
    return True


def _all_but_nee(name, params):
    return name != "path_nee"


def _build_cases() -> list[Case]:
    cases = []
    for size in (1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6):
        cases.append(Case(f"furnace-size-{size:g}", "scale", f"closed furnace of half-size {size:g}",
                          _scaled_furnace(size), FURNACE_L, fast=size in (1e-4, 1e6)))
    cases.append(Case("furnace-at-1e5", "scale", "closed furnace 1e5 from the origin",
                      _scaled_furnace(1.0, (1e5, 0, 0)), FURNACE_L, fast=True))
    cases.append(Case("furnace-at-1e5-tilted", "scale",
                      "rotated closed furnace at (1e5, 1e5, 1e5): every axis carries error",
                      _scaled_furnace(1.0, (1e5, 1e5, 1e5), ([1, 2, 3], 37.0)), FURNACE_L, fast=True))
    cases.append(Case("furnace-of-slivers", "geometry",
                      "walls cut into slivers of aspect 4000, with zero-area triangles",
                      _sliver_furnace, FURNACE_L, fast=True))
    cases.append(Case("furnace-coincident", "geometry", "a coincident second floor (see its doc)",
                      _coincident_furnace, FURNACE_L, integrators=(("path_bsdf", {}),)))
    cases.append(Case("furnace-touching", "geometry", "blocks touching the floor, a wall and each other",
                      _touching_furnace, FURNACE_L))
    cases.append(Case("camera-inside-solid", "geometry", "camera inside a closed opaque cube",
                      _camera_in_solid, 0.0, fast=True))
    cases.append(Case("open-mesh-back", "geometry", "one-sided open mesh seen from behind",
                      _open_mesh(False), 0.0))
    cases.append(Case("open-mesh-twosided", "geometry", "two-sided open mesh seen from behind",
                      _open_mesh(True), RHO * SKY))
    cases.append(Case("normals-tilted", "normals", "vertex normals tilted up to 40° off the face",
                      _normals_plane(40.0, False), RHO * SKY, fast=True))
    cases.append(Case("normals-flipped", "normals", "vertex normals opposite the face",
                      _normals_plane(10.0, True), 0.0))
    for c in (1e-1, 1e-3, 1e-5):
        cases.append(Case(f"grazing-cos-{c:g}", "grazing", f"diffuse plane seen at cos θ = {c:g}",
                          _grazing(c), RHO * SKY, fast=c == 1e-5))
    # NEE alone is shown, not judged, once the light is close: the irradiance comes from light
    # points within a few δ of the shading point, an area fraction ~δ² that area sampling almost
    # never draws (unbiased, but its variance grows as 1/δ²: the sample mean reads far low and
    # its sample variance means nothing); MIS finds those points by BSDF sampling
    for delta in (1e-1, 1e-3, 1e-5):
        cases.append(Case(f"light-edge-on-{delta:g}", "grazing",
                          f"floor lit by a light standing {delta:g} away, seen edge-on",
                          _edge_on_light(delta), edge_on_light_radiance(delta), fast=delta == 1e-5,
                          model_error=edge_on_light_spread(delta),
                          judged=_all_but_nee if delta < 0.1 else _judge_all))
    # NEE without MIS is left out: on a near-delta lobe it finds the sky only by chance, so its
    # variance is unbounded in practice and its sample variance meaningless
    for alpha in (1e-4, 1e-2, 0.1, 0.3, 1.0):
        limit = alpha <= MIRROR_LIMIT_ALPHA
        cases.append(Case(f"roughness-{alpha:g}", "materials", f"GGX mirror of α = {alpha:g}",
                          _rough_mirror(alpha), SKY * rough_mirror_albedo(alpha),
                          integrators=(("path_bsdf", {}), ("path", {})),
                          fast=alpha in (1e-4, 1.0),
                          model_error=SKY * mirror_limit_error(alpha) if limit else 0.0))
    for int_ior, ext_ior in ((1.0001, 1.0), (1.5, 1.0), (3.0, 1.0), (1.0, 1.5)):
        eta = int_ior / ext_ior
        cases.append(Case(f"glass-inside-eta-{eta:.5g}", "materials",
                          f"camera inside a glass sphere, η = {eta:.5g}: L = η²·L_furnace",
                          _glass_sphere(int_ior, ext_ior, True), eta * eta * FURNACE_L,
                          integrators=(("path_bsdf", {}), ("path", {})), fast=eta == 3.0))
    cases.append(Case("glass-outside-eta-1.5", "materials", "glass sphere seen from outside",
                      _glass_sphere(1.5, 1.0, False), FURNACE_L,
                      integrators=(("path_bsdf", {}), ("path", {}))))
    cases.append(Case("radiance-1e8", "radiance", "an emitter of 1e8 beside one of 1e-8",
                      _bright_and_dim, 1e8, integrators=(("path", {}),), mask=_columns(0, 3),
                      fast=True))
    cases.append(Case("radiance-1e-8", "radiance", "an emitter of 1e-8 beside one of 1e8",
                      _bright_and_dim, 1e-8, integrators=(("path", {}),), mask=_columns(5, 8),
                      fast=True))
    for name, albedo, depth, integrator, fast in (
            ("deep-furnace", DEEP_ALBEDO, DEEP_DEPTH, "path_bsdf", False),
            ("deep-furnace-nee", DEEP_ALBEDO, DEEP_DEPTH, "path", False),
            ("deep-furnace-0.99", 0.99, 300, "path_bsdf", True)):
        deep = {"max_depth": depth}
        cases.append(Case(name, "roulette", f"albedo {albedo} at max_depth {depth}: the geometric sum",
                          _deep_furnace(albedo), deep_furnace_radiance(albedo, depth),
                          integrators=((integrator, {**deep, "rr": "bounded"}),
                                       (integrator, {**deep, "rr": "mitsuba"})),
                          spp=64, fast=fast, judged=_bounded_only))
    return cases


#: every stress case, in table order
CASES: list[Case] = _build_cases()

# the media family (chapter 8) lives in its own module, which builds on `Case`
from .media import media_cases  # noqa: E402

CASES.extend(media_cases())

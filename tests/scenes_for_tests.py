"""Small scenes with known answers, shared by the verification tests of chapters 3 to 7.

Every scene is a Mitsuba 3 `load_dict` dictionary loaded with `renderer.load_dict`, so the same
dict could be handed to Mitsuba itself. Images are tiny (8² to 32² pixels) because the tests
average over pixels: what matters is the number of samples, not the resolution.

Next to each scene lives what the tests need to know about it in closed form:

- `furnace_box`: a closed cube seen from inside, every face diffuse with albedo a and emitting
  L_e toward the inside. Every path bounces forever, and each vertex adds a^j·L_e, so
  L = L_e (1 − a^k)/(1 − a) for k path vertices and L_e/(1 − a) without a limit.
- `cube_under_sky`: a convex Lambertian cube under a constant environment. A ray leaving a flat
  face of a convex body can never hit it again, so one bounce sees the sky: L = ρ·L_env on the
  cube and L_env around it; `cube_coverage` gives, per pixel, the fraction of the pixel the cube
  covers (exact polygon clipping in film coordinates), so that edge pixels are known too.
- `square_light_over_plane`: a one-sided square emitter facing down over a Lambertian plane.
  The plane reflects L = ρ/π·E with E from Lambert's polygon formula (exact for flat polygons);
  `plane_expected_image` integrates that over each pixel's footprint by Gauss–Legendre.
- `mirror_to_emitter`: the camera sees a large emitter only through an ideal (or tinted) mirror.
- `facing_emitter`: a square emitter in front of the camera, seen from its front or its back.
- `twosided_plane_under_sky`: a two-sided diffuse plane seen from below, under a constant sky.
- `cornell_box`: a small diffuse Cornell box with a ceiling light and a block, no closed form;
  used to compare two estimators of the same integral.
"""
from __future__ import annotations

import numpy as np

import renderer
from renderer.radiometry import polygon_irradiance
from renderer.scene import transform as tf


def rgb(value):
    """A Mitsuba rgb value from a scalar or a 3-sequence."""
    v = np.broadcast_to(np.asarray(value, float), (3,))
    return {"type": "rgb", "value": [float(x) for x in v]}


def diffuse(value):
    return {"type": "diffuse", "reflectance": rgb(value)}


def sensor(origin, target, up, fov, width, height=None, spp=16):
    """A perspective sensor with a box filter (each sample inside its own pixel)."""
    return {"type": "perspective", "fov": float(fov), "fov_axis": "x",
            "to_world": tf.look_at(origin, target, up),
            "film": {"type": "hdrfilm", "width": int(width), "height": int(height or width),
                     "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": int(spp)}}


def facing(center, normal, half_size, up=(0, 0, 1)):
    """to_world of a rectangle ([-1, 1]² with front normal +z) centred at `center` whose front
    normal is `normal`, with half-sizes `half_size` (scalar or (sx, sy))."""
    center = np.asarray(center, float)
    hs = np.broadcast_to(np.asarray(half_size, float), (2,))
    return tf.look_at(center, center + np.asarray(normal, float), up) @ tf.scale([hs[0], hs[1], 1.0])


# --------------------------------------------------------------------------------------------
# the white furnace: a closed, glowing, diffuse box
# --------------------------------------------------------------------------------------------

def furnace_box(albedo=0.7, radiance=1.0, res=8, spp=16):
    """The cube [-1, 1]³ with its normals flipped inward, diffuse albedo `albedo` and area
    emission `radiance` on every face; the camera sits at the centre (fov 90°)."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 0], [0.3, 0.2, 1.0], [0, 1, 0], 90, res, spp=spp),
        "box": {"type": "cube", "flip_normals": True, "bsdf": diffuse(albedo),
                "emitter": {"type": "area", "radiance": rgb(radiance)}},
    }, source="<furnace box>")


def furnace_radiance(albedo, radiance, max_depth):
    """L = L_e Σ_{j<k} a^j = L_e (1 − a^k)/(1 − a) for k = max_depth path vertices; k = -1 is
    the limit L_e/(1 − a). Each channel separately (albedo and radiance may be rgb)."""
    a = np.asarray(albedo, float)
    le = np.asarray(radiance, float)
    if max_depth < 0:
        return le / (1 - a)
    return le * (1 - a ** max_depth) / (1 - a)


# --------------------------------------------------------------------------------------------
# a convex Lambertian cube under a constant sky
# --------------------------------------------------------------------------------------------

CUBE_TO_WORLD = tf.rotate([0, 0, 1], 30) @ tf.rotate([1, 0, 0], 20) @ tf.scale(0.8)


def cube_under_sky(albedo=0.6, sky=1.5, res=24, spp=16):
    """A diffuse cube (outward normals, three faces visible) under a constant environment."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0.0, -4.0, 1.2], [0, 0, 0], [0, 0, 1], 40, res, spp=spp),
        "cube": {"type": "cube", "to_world": CUBE_TO_WORLD, "bsdf": diffuse(albedo)},
        "sky": {"type": "constant", "radiance": rgb(sky)},
    }, source="<cube under sky>")


def film_coordinates(camera, points):
    """Film coordinates (2, n) in [0, 1]² (0 at the top-left) of world points (3, n) in front
    of the camera: the inverse of `PerspectiveCamera.generate_rays`."""
    R = camera.to_world[:3, :3]
    d = R.T @ (np.asarray(points, float) - camera.to_world[:3, 3:4])
    x, y = d[0] / d[2], d[1] / d[2]
    sx = 0.5 * (1 - x / camera.tan_half_x)
    sy = 0.5 * (1 - y * camera.aspect / camera.tan_half_x)
    return np.stack([sx, sy])


def _clip(polygon, a, b):
    """Sutherland–Hodgman: the part of `polygon` (list of 2-D points) left of the line a → b."""
    out = []
    if not polygon:
        return out
    def side(p):
        return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    for i, p in enumerate(polygon):
        q = polygon[(i + 1) % len(polygon)]
        sp, sq = side(p), side(q)
        if sp >= 0:
            out.append(p)
        if sp * sq < 0:
            t = sp / (sp - sq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def _area(polygon):
    if len(polygon) < 3:
        return 0.0
    p = np.asarray(polygon)
    return 0.5 * abs(float(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1))))


def cube_coverage(scene):
    """Fraction (H, W) of each pixel's area that the cube covers, exactly.

    A convex body seen through a pinhole projects onto a convex polygon of the film: the convex
    hull of its projected corners. The box filter spreads a pixel's samples uniformly over the
    pixel in film coordinates, so the fraction of samples that hit the cube is the area of
    (pixel square ∩ hull) divided by the pixel's area.
    """
    from scipy.spatial import ConvexHull

    cam = scene.camera
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float).T
    world = tf.apply_points(CUBE_TO_WORLD, corners.T).T
    film = film_coordinates(cam, world)
    pixel = film * np.array([[cam.width], [cam.height]])          # in pixel units
    hull = pixel[:, ConvexHull(pixel.T).vertices].T                # counter-clockwise
    cover = np.zeros((cam.height, cam.width))
    for row in range(cam.height):
        for col in range(cam.width):
            poly = [(col, row), (col + 1, row), (col + 1, row + 1), (col, row + 1)]
            for i in range(len(hull)):
                poly = _clip(poly, hull[i], hull[(i + 1) % len(hull)])
            cover[row, col] = _area(poly)
    return cover


# --------------------------------------------------------------------------------------------
# a square area light over a Lambertian plane
# --------------------------------------------------------------------------------------------

LIGHT_HEIGHT = 1.0
LIGHT_HALF = 0.5
#: the emitter's corners, counter-clockwise seen from below (its lit side)
LIGHT_CORNERS = np.array([[-LIGHT_HALF, -LIGHT_HALF, LIGHT_HEIGHT], [-LIGHT_HALF, LIGHT_HALF, LIGHT_HEIGHT],
                          [LIGHT_HALF, LIGHT_HALF, LIGHT_HEIGHT], [LIGHT_HALF, -LIGHT_HALF, LIGHT_HEIGHT]]).T


def square_light_over_plane(albedo=0.8, radiance=4.0, res=12, spp=64):
    """The plane z = 0 (diffuse ρ, 20 × 20) under a 1 × 1 square emitter at height 1 facing down.

    The emitter's own bsdf is black, so light reaches the camera only along camera → plane →
    emitter. The camera (at height 0.9, below the emitter) looks down at the plane: every camera
    ray goes downward and hits the plane, none can reach the emitter.
    """
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0.0, -2.0, 0.9], [0.0, 0.0, 0.0], [0, 0, 1], 30, res, spp=spp),
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                  "bsdf": diffuse(albedo)},
        "light": {"type": "rectangle",
                  "to_world": facing([0, 0, LIGHT_HEIGHT], [0, 0, -1], LIGHT_HALF, up=(0, 1, 0)),
                  "bsdf": diffuse(0.0),
                  "emitter": {"type": "area", "radiance": rgb(radiance)}},
    }, source="<square light over plane>")


def plane_expected_image(scene, albedo, radiance, order=6):
    """The expected pixel values (H, W) of `square_light_over_plane`: the average over each
    pixel of ρ/π·E(x), E from `polygon_irradiance` at the plane point x seen through the film
    point, by an order × order Gauss–Legendre rule in film coordinates (the box filter)."""
    cam = scene.camera
    g, w = np.polynomial.legendre.leggauss(order)
    g, w = 0.5 * (g + 1), 0.5 * w                                   # on [0, 1]
    cols, rows = np.meshgrid(np.arange(cam.width), np.arange(cam.height))
    gx, gy = np.meshgrid(g, g)
    wxy = np.outer(w, w).ravel()
    sx = (cols[..., None] + gx.ravel()) / cam.width                  # (H, W, order²)
    sy = (rows[..., None] + gy.ravel()) / cam.height
    o, d = cam.generate_rays(np.stack([sx.ravel(), sy.ravel()]).astype(np.float64))
    o, d = o.astype(float), d.astype(float)
    t = -o[2] / d[2]                                                 # hit the plane z = 0
    x = o + t * d
    normals = np.tile([[0.0], [0.0], [1.0]], (1, x.shape[1]))
    E = polygon_irradiance(x, normals, LIGHT_CORNERS, radiance)
    L = float(albedo) / np.pi * E
    return (L.reshape(cam.height, cam.width, -1) * wxy).sum(-1)


# --------------------------------------------------------------------------------------------
# mirrors and emitters
# --------------------------------------------------------------------------------------------

def mirror_to_emitter(radiance=3.0, reflectance=None, res=8, spp=4):
    """The camera at the origin looks along +z at a mirror tilted by 45°, which sends every
    camera ray along +x into a large emitter facing −x. Nothing else is in the scene.

    `reflectance` None is Mitsuba's ideal mirror (`conductor`, material none), otherwise its
    specular_reflectance (rgb)."""
    mirror = {"type": "conductor"}
    if reflectance is not None:
        mirror["specular_reflectance"] = rgb(reflectance)
    n = np.array([1.0, 0.0, -1.0]) / np.sqrt(2.0)
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 0], [0, 0, 1], [0, 1, 0], 20, res, spp=spp),
        "mirror": {"type": "rectangle", "to_world": facing([0, 0, 3], n, 1.5, up=(0, 1, 0)),
                   "bsdf": mirror},
        "light": {"type": "rectangle", "to_world": facing([6, 0, 3], [-1, 0, 0], 20, up=(0, 1, 0)),
                  "bsdf": diffuse(0.0),
                  "emitter": {"type": "area", "radiance": rgb(radiance)}},
    }, source="<mirror to emitter>")


def facing_emitter(radiance=2.0, front=True, res=8, spp=4):
    """A 4 × 4 square emitter 2 units in front of the camera, filling its view (fov 40°),
    turned toward the camera (`front`) or away from it."""
    normal = [0, 0, -1] if front else [0, 0, 1]
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 0], [0, 0, 1], [0, 1, 0], 40, res, spp=spp),
        "light": {"type": "rectangle", "to_world": facing([0, 0, 2], normal, 2.0, up=(0, 1, 0)),
                  "bsdf": diffuse(0.0),
                  "emitter": {"type": "area", "radiance": rgb(radiance)}},
    }, source=f"<emitter seen from the {'front' if front else 'back'}>")


def twosided_plane_under_sky(albedo=0.6, sky=2.0, res=8, spp=64):
    """A large two-sided diffuse plane (front normal +z) seen from below, under a constant sky:
    its back side reflects L = ρ·L_env."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, -2], [0, 0, 0], [0, 1, 0], 40, res, spp=spp),
        "plane": {"type": "rectangle", "to_world": tf.scale([10.0, 10.0, 1.0]),
                  "bsdf": {"type": "twosided", "bsdf": diffuse(albedo)}},
        "sky": {"type": "constant", "radiance": rgb(sky)},
    }, source="<two-sided plane under the sky>")


# --------------------------------------------------------------------------------------------
# a small Cornell box
# --------------------------------------------------------------------------------------------

def open_room_walls():
    """The five walls of the room [-1, 1]³ open toward +z, normals inward: floor, ceiling and
    back refer to the scene's "white" bsdf, the left wall to "red", the right to "green"."""
    ref = lambda name: {"type": "ref", "id": name}
    return {
        "floor": {"type": "rectangle", "to_world": facing([0, -1, 0], [0, 1, 0], 1.0, up=(0, 0, 1)),
                  "bsdf": ref("white")},
        "ceiling": {"type": "rectangle", "to_world": facing([0, 1, 0], [0, -1, 0], 1.0, up=(0, 0, 1)),
                    "bsdf": ref("white")},
        "back": {"type": "rectangle", "to_world": facing([0, 0, -1], [0, 0, 1], 1.0, up=(0, 1, 0)),
                 "bsdf": ref("white")},
        "left": {"type": "rectangle", "to_world": facing([-1, 0, 0], [1, 0, 0], 1.0, up=(0, 1, 0)),
                 "bsdf": ref("red")},
        "right": {"type": "rectangle", "to_world": facing([1, 0, 0], [-1, 0, 0], 1.0, up=(0, 1, 0)),
                  "bsdf": ref("green")},
    }


def cornell_box(res=16, spp=64):
    """The room [-1, 1]³ open toward the camera: white floor, ceiling and back wall, red left
    and green right walls (normals inward), a white block, and a 0.5 × 0.5 light just below the
    ceiling facing down."""
    white, red, green = diffuse([0.73, 0.73, 0.73]), diffuse([0.63, 0.065, 0.05]), diffuse([0.14, 0.45, 0.09])
    ref = lambda name: {"type": "ref", "id": name}
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 3.9], [0, 0, 0], [0, 1, 0], 40, res, spp=spp),
        "white": white, "red": red, "green": green,
        **open_room_walls(),
        "block": {"type": "cube",
                  "to_world": tf.translate([0.35, -0.6, -0.3]) @ tf.rotate([0, 1, 0], 20) @ tf.scale(0.4),
                  "bsdf": ref("white")},
        "light": {"type": "rectangle", "to_world": facing([0, 0.99, 0], [0, -1, 0], 0.25, up=(0, 0, 1)),
                  "bsdf": diffuse(0.0),
                  "emitter": {"type": "area", "radiance": rgb([18.0, 15.0, 10.0])}},
    }, source="<small Cornell box>")


def footprint_rays(scene, order):
    """Camera rays (o, d) (3, H·W·order²) through an order × order Gauss–Legendre rule inside
    each pixel (film coordinates, the box filter), with the rule's weights (order²,)."""
    cam = scene.camera
    g, w = np.polynomial.legendre.leggauss(order)
    g, w = 0.5 * (g + 1), 0.5 * w
    cols, rows = np.meshgrid(np.arange(cam.width), np.arange(cam.height))
    gx, gy = np.meshgrid(g, g)
    sx = (cols[..., None] + gx.ravel()) / cam.width
    sy = (rows[..., None] + gy.ravel()) / cam.height
    o, d = cam.generate_rays(np.stack([sx.ravel(), sy.ravel()]).astype(np.float64))
    return o.astype(float), d.astype(float), np.outer(w, w).ravel()


# --------------------------------------------------------------------------------------------
# pixel averages: the estimate the tests compare
# --------------------------------------------------------------------------------------------

def pixel_average(result, mask=None):
    """(mean (3,), variance of that mean (3,)) of the average over the pixels in `mask` (H, W)
    (all pixels by default). Pixels are independent, so Var[mean] = Σ Var_i / P²."""
    img = np.asarray(result.image, float)
    var = np.asarray(result.variance, float)
    if mask is None:
        mask = np.ones(img.shape[:2], bool)
    p = int(mask.sum())
    return img[mask].mean(0), var[mask].sum(0) / p ** 2


def quadrants(height, width):
    """Four boolean masks (H, W): the image's top-left, top-right, bottom-left, bottom-right."""
    rows, cols = np.mgrid[0:height, 0:width]
    top, left = rows < height // 2, cols < width // 2
    return [top & left, top & ~left, ~top & left, ~top & ~left]


def agree_with_closed_form(result, expected, masks, alpha, m, channels=(0, 1, 2)):
    """z-tests of the average over each mask of a render against the same average of the
    expected image (H, W) or (H, W, 3): one `StatResult` per mask and channel."""
    from renderer.verify import z_test_estimate

    expected = np.asarray(expected, float)
    if expected.ndim == 2:
        expected = np.repeat(expected[..., None], 3, axis=2)
    out = []
    for mask in masks:
        mean, var = pixel_average(result, mask)
        target = expected[mask].mean(0)
        out += [z_test_estimate((mean[c], var[c]), target[c], alpha=alpha, m=m) for c in channels]
    return out


def agree_with_each_other(a, b, masks, alpha, m, channels=(0, 1, 2)):
    """Two-sample z-tests between two independent renders (different seeds) of the same
    scene, on the average over each mask: one `StatResult` per mask and channel."""
    from renderer.verify import two_estimate_test

    out = []
    for mask in masks:
        ma, va = pixel_average(a, mask)
        mb, vb = pixel_average(b, mask)
        out += [two_estimate_test((ma[c], va[c]), (mb[c], vb[c]), alpha=alpha, m=m) for c in channels]
    return out


def failures(results):
    """The messages of the failed tests, one per line (for an assertion message)."""
    return "\n".join(r.message for r in results if not r.passed)


def summary(results):
    """One line for the test log: how many tests, and the smallest p-value among them."""
    worst = min(results, key=lambda r: r.p_value)
    return f"{len(results)} z-tests, smallest p = {worst.p_value:.3g} ({worst.message})"

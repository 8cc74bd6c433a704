"""Chapter 9: NEE and MIS estimate the same truncated sum as BSDF sampling, at every max_depth.

`max_depth` counts path vertices (Mitsuba's rule): at max_depth k the image is the sum of the
light that reaches the camera along paths of at most k vertices. BSDF sampling (`path_bsdf`) finds
the light of a k-vertex path only by hitting an emitter at vertex k. Next-event estimation finds
the same light one vertex earlier, with a light sample at vertex k − 1, so a tracer with NEE must
take its last light sample at vertex k − 1 and none at vertex k: one sample too many adds
(k + 1)-vertex paths, one too few drops the k-vertex ones. At small k every vertex is a large
share of the image, so this is where an off-by-one shows.

The scene has a bit of everything the tracers treat differently: diffuse walls, a rough gold
sphere (glossy: MIS weights matter), a glass sphere and a mirror block (delta vertices: no light
sample, and emission found after them keeps weight 1), a ceiling light and a dim sky seen
through the open front (area and environment light samples).

For each tracer with NEE (path_nee; path, Mitsuba's NEE + MIS, with the power and with the balance
heuristic) and
each max_depth in (2, 3, 5), the average of each image quadrant and channel is compared with
`path_bsdf` at the same max_depth by a two-sample z-test on independent renders. Family: α = 0.01,
Šidák-corrected over all of them; fixed seeds.
"""
from __future__ import annotations

import pytest

import renderer
from renderer.scene import transform as tf

from scenes_for_tests import (agree_with_each_other, diffuse, facing, failures, open_room_walls,
                             quadrants, rgb, sensor, summary)

pytestmark = pytest.mark.chapter(9)

ALPHA = 0.01
DEPTHS = (2, 3, 5)
TRACERS = [
    pytest.param("path_nee", {}, marks=pytest.mark.item("ch09.nee"), id="path_nee"),
    pytest.param("path", {"heuristic": "power"}, marks=pytest.mark.item("ch09.mis-emission"),
                 id="path-power"),
    pytest.param("path", {"heuristic": "balance"}, marks=pytest.mark.item("ch09.mis-emission"),
                 id="path-balance"),
]
RES = 16
# two-sample z-tests: tracers × depths × 4 quadrants × 3 channels
M = len(TRACERS) * len(DEPTHS) * 4 * 3
SPP_BSDF = 512          # BSDF sampling is the noisier estimator: give it more samples
SPP_NEE = 128


def mixed_room():
    """An open box [-1, 1]³ (white floor, ceiling and back, red left and green right walls)
    with a 0.8 × 0.6 light under the ceiling, a rough gold sphere, a glass sphere and a mirror
    block on the floor, under a dim constant sky that enters through the open front."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": sensor([0, 0, 3.6], [0, -0.1, 0], [0, 1, 0], 42, RES, spp=SPP_NEE),
        "white": diffuse(0.75), "red": diffuse([0.65, 0.08, 0.06]), "green": diffuse([0.15, 0.5, 0.1]),
        **open_room_walls(),
        "gold": {"type": "sphere", "center": [-0.45, -0.62, -0.2], "radius": 0.38,
                 "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.25,
                          "material": "Au"}},
        "glass": {"type": "sphere", "center": [0.45, -0.65, 0.25], "radius": 0.35,
                  "bsdf": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0}},
        "mirror": {"type": "cube",
                   "to_world": tf.translate([0.3, -0.75, -0.6]) @ tf.rotate([0, 1, 0], 30) @ tf.scale(0.25),
                   "bsdf": {"type": "conductor"}},
        "light": {"type": "rectangle", "to_world": facing([0, 0.99, 0], [0, -1, 0], (0.4, 0.3), up=(0, 0, 1)),
                  "bsdf": diffuse(0.0),
                  "emitter": {"type": "area", "radiance": rgb([6.0, 5.0, 4.0])}},
        "sky": {"type": "constant", "radiance": rgb([0.3, 0.35, 0.45])},
    }, source="<mixed room>")


@pytest.fixture(scope="module")
def scene():
    return mixed_room()


@pytest.fixture(scope="module")
def bsdf_only(scene):
    """`path_bsdf` at each max_depth (the estimator every tracer must agree with), rendered once."""
    return {depth: renderer.render(scene, spp=SPP_BSDF, seed=300 + depth, integrator="path_bsdf",
                                   max_depth=depth)
            for depth in DEPTHS}


@pytest.mark.parametrize("depth", DEPTHS)
@pytest.mark.parametrize("name, settings", TRACERS)
def test_light_sampling_tracers_agree_with_bsdf_sampling_at_small_max_depth(name, settings, depth,
                                                                           scene, bsdf_only):
    seed = 400 + 10 * depth + [t.id for t in TRACERS].index(
        name + (f"-{settings['heuristic']}" if settings else ""))
    ours = renderer.render(scene, spp=SPP_NEE, seed=seed, integrator=name, max_depth=depth, **settings)
    results = agree_with_each_other(bsdf_only[depth], ours, quadrants(RES, RES), ALPHA, M)
    print(f"{name} {settings or ''} at max_depth {depth} vs path_bsdf: {summary(results)}")
    assert all(r.passed for r in results), (
        f"{name} {settings or ''} at max_depth {depth} disagrees with BSDF sampling:\n"
        + failures(results))

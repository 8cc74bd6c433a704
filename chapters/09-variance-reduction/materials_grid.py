"""Figure: every material we support on the same sphere under the same environment map, ours
beside Mitsuba 3's (needs the optional `mitsuba`).

Each pair of images is one BSDF on a sphere over a grey floor, lit only by the reference sky
(`reference/scenes/maps/sky.exr`, with its sun): left our `path` (NEE + MIS), right Mitsuba's
`path` on the very scene we loaded (exported by `to_mitsuba`, rendered in 4 chunks so that its
variance is known), both at the same spp. The title gives the relative difference of the mean
pixel value; the printed table adds the z of that difference of means (from both per-pixel
variances; approximate, the sun makes both estimators heavy-tailed at low spp) and the share of
pixels whose own z exceeds 3.29 (0.1 % for Gaussian noise).
Every material has its own seeds (ours and Mitsuba's): with one seed for all, the floor and the
sky, half of every image, carry the same noise in every material, and the means all lean the
same way (an earlier version of this figure: 23 of 25 above Mitsuba at 32 spp, for that reason;
with independent seeds at 64 spp × 16 chunks, 7 of 25 above, all within ±0.4 %).
A picture, not a test: the committed image tests are in tests/references, and the floor's
lighting has a closed-form test (tests/materials/test_envmap.py, the diffuse plane).

Run:  .venv/bin/python chapters/09-variance-reduction/materials_grid.py [out.png] [--spp N]
      [--res R] [--columns C] [--only SUBSTRING]
(docs/materials-grid.png is `... docs/materials-grid.png --spp 32 --res 40 --columns 5`.)
"""

import argparse
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.scene.transform import look_at  # noqa: E402

SKY = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "maps" / "sky.exr"
TILES = SKY.parent / "tiles.png"
HEIGHTS = SKY.parent / "bumps-height.exr"
NORMALS = SKY.parent / "bumps-normal.exr"


def rgb(*v):
    return {"type": "rgb", "value": list(v)}


MATERIALS = [
    ("diffuse", {"type": "diffuse", "reflectance": rgb(0.6, 0.6, 0.6)}),
    ("diffuse, bitmap texture", {"type": "diffuse", "reflectance": {
        "type": "bitmap", "filename": str(TILES)}}),
    ("diffuse, checkerboard", {"type": "diffuse", "reflectance": {
        "type": "checkerboard", "color0": rgb(0.8, 0.2, 0.1), "to_uv": np.diag([8.0, 4, 1, 1])}}),
    ("plastic", {"type": "plastic", "diffuse_reflectance": rgb(0.7, 0.15, 0.1)}),
    ("plastic, nonlinear", {"type": "plastic", "diffuse_reflectance": rgb(0.7, 0.15, 0.1),
                            "nonlinear": True}),
    ("roughplastic beckmann 0.1", {"type": "roughplastic", "diffuse_reflectance": rgb(0.1, 0.25, 0.7)}),
    ("roughplastic ggx 0.3", {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3,
                              "diffuse_reflectance": rgb(0.1, 0.25, 0.7)}),
    ("dielectric", {"type": "dielectric"}),
    ("roughdielectric beckmann 0.1", {"type": "roughdielectric", "alpha": 0.1}),
    ("roughdielectric ggx 0.4", {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.4}),
    ("conductor Au", {"type": "conductor", "material": "Au"}),
    ("roughconductor Cu ggx 0.15", {"type": "roughconductor", "distribution": "ggx",
                                    "alpha": 0.15, "material": "Cu"}),
    ("roughconductor Al, checker alpha", {"type": "roughconductor", "material": "Al", "alpha": {
        "type": "checkerboard", "color0": 0.05, "color1": 0.4, "to_uv": np.diag([8.0, 4, 1, 1])}}),
    ("blendbsdf 0.4 diffuse / Cu", {"type": "blendbsdf", "weight": 0.4,
                                    "a": {"type": "diffuse", "reflectance": rgb(0.3, 0.6, 0.3)},
                                    "b": {"type": "roughconductor", "distribution": "ggx",
                                          "alpha": 0.1, "material": "Cu"}}),
    ("mask 0.5 over plastic", {"type": "mask", "opacity": 0.5,
                               "bsdf": {"type": "plastic", "diffuse_reflectance": rgb(0.7, 0.6, 0.1)}}),
    ("twosided: diffuse front, Au back", {"type": "twosided",
                                          "a": {"type": "diffuse", "reflectance": rgb(0.2, 0.5, 0.8)},
                                          "b": {"type": "roughconductor", "material": "Au"}}),
    ("thindielectric", {"type": "thindielectric"}),
    ("bumpmap over roughplastic", {"type": "bumpmap", "scale": 0.5,
                                   "height": {"type": "bitmap", "filename": str(HEIGHTS), "raw": True},
                                   "bsdf": {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2,
                                            "diffuse_reflectance": rgb(0.7, 0.5, 0.2)}}),
    ("normalmap over diffuse", {"type": "normalmap",
                                "normalmap": {"type": "bitmap", "filename": str(NORMALS), "raw": True},
                                "bsdf": {"type": "diffuse", "reflectance": rgb(0.6, 0.6, 0.6)}}),
    ("principled (defaults)", {"type": "principled"}),
    ("principled sheen + clearcoat", {"type": "principled", "base_color": rgb(0.8, 0.2, 0.1),
                                      "roughness": 0.6, "sheen": 0.8, "clearcoat": 0.8,
                                      "clearcoat_gloss": 0.6}),
    ("principled metallic, spec_tint", {"type": "principled", "base_color": rgb(0.9, 0.6, 0.3),
                                        "metallic": 0.8, "roughness": 0.35, "spec_tint": 0.5}),
    ("principled glass (spec_trans 1)", {"type": "principled", "spec_trans": 1.0, "roughness": 0.3,
                                         "base_color": rgb(0.9, 0.95, 1.0)}),
    ("principled checker base, roughness", {"type": "principled", "base_color": {
        "type": "checkerboard", "color0": rgb(0.8, 0.2, 0.1), "color1": rgb(0.9, 0.8, 0.3),
        "to_uv": np.diag([8.0, 4, 1, 1])}, "roughness": {
        "type": "checkerboard", "color0": 0.2, "color1": 0.8, "to_uv": np.diag([8.0, 4, 1, 1])}}),
    ("principledthin sheet", {"type": "principledthin", "base_color": rgb(0.4, 0.8, 0.3),
                              "roughness": 0.4, "spec_trans": 0.4, "diff_trans": 1.2, "eta": 1.33}),
]


def scene_dict(bsdf: dict, res: int, spp: int) -> dict:
    return {"type": "scene", "integrator": {"type": "path", "max_depth": 8},
            "sensor": {"type": "perspective", "fov": 32,
                       "to_world": look_at([0, 0.9, 3.4], [0, 0.05, 0], [0, 1, 0]),
                       "sampler": {"type": "independent", "sample_count": spp},
                       "film": {"type": "hdrfilm", "width": res, "height": res,
                                "rfilter": {"type": "box"}}},
            "sky": {"type": "envmap", "filename": str(SKY), "scale": 0.8},
            "ball": {"type": "sphere", "center": [0, 0.1, 0], "radius": 0.6, "bsdf": bsdf},
            "floor": {"type": "rectangle", "to_world": np.array(
                [[3, 0, 0, 0], [0, 0, 3, -0.5], [0, -3, 0, 0], [0, 0, 0, 1]], np.float64),
                "bsdf": {"type": "diffuse", "reflectance": rgb(0.4, 0.4, 0.4)}}}


MITSUBA_CHUNKS = 8


def mitsuba_render(scene, spp: int, seed: int = 7):
    """Mitsuba's mean image and the variance of that mean, from MITSUBA_CHUNKS renders with the
    seeds seed, seed + 1, ...."""
    from renderer.reference.mitsuba import choose_variant, import_mitsuba, scene_to_mitsuba

    mi = import_mitsuba(choose_variant("auto")[0])
    with tempfile.TemporaryDirectory() as tmp:
        d = scene_to_mitsuba(scene, tmp, spp=spp)
        d["integrator"] = {"type": "path", "max_depth": 8}
        chunk = max(spp // MITSUBA_CHUNKS, 1)
        images = [np.array(mi.render(mi.load_dict(d), seed=seed + k, spp=chunk))
                  for k in range(MITSUBA_CHUNKS)]
    stack = np.stack(images)
    return stack.mean(0), stack.var(0, ddof=1) / len(images)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="materials-grid.png")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--res", type=int, default=64)
    ap.add_argument("--columns", type=int, default=4, help="materials per row of the grid")
    ap.add_argument("--only", default="", help="only the materials whose label contains this")
    args = ap.parse_args()
    rows = []
    for k, (label, bsdf) in enumerate(MATERIALS):
        if args.only not in label:
            continue
        scene = renderer.load_dict(scene_dict(bsdf, args.res, args.spp))
        # seeds of their own per material (see the module docstring)
        ours = renderer.render(scene, spp=args.spp, seed=3 + 1000 * k, integrator="path")
        theirs, theirs_var = mitsuba_render(scene, args.spp, seed=7 + 1000 * k)
        pixel_var = ours.variance + theirs_var
        z = (ours.image - theirs) / np.sqrt(pixel_var + 1e-8)
        rel = ours.image.mean() / max(theirs.mean(), 1e-12) - 1
        # the mean over channels of a pixel has at most the mean of their variances
        z_mean = (ours.image.mean() - theirs.mean()) / np.sqrt(pixel_var.mean(-1).sum() / z[..., 0].size ** 2)
        rows.append((label, ours.image, theirs, rel, float(np.mean(np.abs(z) > 3.29))))
        print(f"{label:36s} mean ours/Mitsuba − 1 = {rel:+.4f} (z {z_mean:+.2f}), "
              f"|z| > 3.29 in {rows[-1][4]:.2%} of pixels")
    cols = min(args.columns, len(rows))
    lines = -(-len(rows) // cols)
    fig, axes = plt.subplots(lines, 2 * cols, figsize=(2.0 * cols, 1.25 * lines), squeeze=False)
    for axis in axes.ravel():
        axis.axis("off")
    for k, (label, a, b, rel, frac) in enumerate(rows):
        for j, (img, who) in enumerate(((a, "ours"), (b, "Mitsuba"))):
            axis = axes[k // cols, 2 * (k % cols) + j]
            axis.imshow(to_srgb8(img))
            axis.set_title((f"{label}\nours ({rel:+.1%})" if j == 0 else "\nMitsuba"), fontsize=4.5,
                           loc="left" if j == 0 else "right")
    fig.tight_layout(pad=0.3, h_pad=0.4, w_pad=0.1)
    fig.savefig(args.out, dpi=130)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

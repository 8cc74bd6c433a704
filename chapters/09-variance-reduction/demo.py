"""Chapter 9 figure: where BSDF sampling, light sampling (NEE) and MIS each win.

Two rows, written to the path given on the command line (default `ch09-variance-reduction.png`):
1. Mitsuba's Cornell box (a small light under the ceiling) at the same samples per pixel with
   `path` (BSDF sampling only), `path_nee` (next-event estimation) and `path` (both, power
   heuristic), each titled with its RMSE against a high-spp `path` render and its time;
2. a Veach-style scene: four metal plates, rough at the back to smooth at the front (GGX
   α = 0.12 … 0.005), lit by four spheres of the same power, tiny to large, rendered with
   direct light only (max_depth 2) by BSDF sampling alone, light sampling alone and MIS.
   BSDF sampling wins on the smooth plates and the big light, light sampling on the rough
   plates and the tiny light; MIS is good everywhere.
The numbers are printed too (RMSE, time, efficiency 1 / (MSE · time)).

Run:  .venv/bin/python chapters/09-variance-reduction/demo.py [out.png] [--spp N] [--res R]
      [--ref-spp N]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.verify import rmse  # noqa: E402
from renderer.scene import transform as tf  # noqa: E402

INTEGRATORS = (("path_bsdf", "BSDF sampling (path_bsdf)"), ("path_nee", "light sampling (path_nee)"),
               ("path", "MIS, power heuristic (path)"))

#: the four plates (back to front): GGX roughness α
ROUGHNESS = (0.12, 0.05, 0.02, 0.005)
#: the four spherical lights (left to right): radius; radiance ∝ 1/r² gives them equal power
RADII = (0.03, 0.1, 0.3, 0.9)
CAMERA, TARGET = np.array([0.0, 2.0, 15.0]), np.array([0.0, -2.2, 1.5])
LIGHT_ROW = np.array([0.0, 0.0, -1.5])        # the centre of the row of lights


def rgb(v):
    return {"type": "rgb", "value": [float(v)] * 3}


def plates_scene(width, height, spp):
    """Veach's multiple-importance-sampling scene, rebuilt: each plate is tilted so that it
    mirrors the row of lights toward the camera."""
    d = {"type": "scene",
         "sensor": {"type": "perspective", "fov": 40, "fov_axis": "x",
                    "to_world": tf.look_at(CAMERA, TARGET, [0, 1, 0]),
                    "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}},
                    "sampler": {"type": "independent", "sample_count": spp}},
         "floor": {"type": "rectangle", "to_world": tf.translate([0, -4.2, 0]) @ tf.rotate([1, 0, 0], -90)
                   @ tf.scale([20, 20, 1]), "bsdf": {"type": "diffuse", "reflectance": rgb(0.3)}},
         "back": {"type": "rectangle", "to_world": tf.translate([0, 0, -4]) @ tf.scale([20, 10, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": rgb(0.3)}}}
    for i, z in enumerate((0.0, 1.3, 2.6, 3.9)):
        centre = np.array([0.0, -1.75 - 0.55 * i, z])
        to_cam = (CAMERA - centre) / np.linalg.norm(CAMERA - centre)
        to_light = (LIGHT_ROW - centre) / np.linalg.norm(LIGHT_ROW - centre)
        normal = (to_cam + to_light) / np.linalg.norm(to_cam + to_light)
        d[f"plate{i}"] = {"type": "rectangle",
                          "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": ROUGHNESS[i]},
                          "to_world": tf.look_at(centre, centre + normal, [1, 0, 0]) @ tf.scale([0.6, 4.5, 1])}
    for j, r in enumerate(RADII):
        d[f"light{j}"] = {"type": "sphere", "center": [-3.75 + 2.5 * j, LIGHT_ROW[1], LIGHT_ROW[2]], "radius": r,
                          "bsdf": {"type": "diffuse", "reflectance": rgb(0.0)},
                          "emitter": {"type": "area", "radiance": rgb(0.6 * (0.9 / r) ** 2)}}
    return renderer.load_dict(d, source="<Veach's plates>")


def row(axes, scene, spp, reference, title, seed, **params):
    for ax, (name, label) in zip(axes, INTEGRATORS):
        r = renderer.render(scene, spp=spp, seed=seed, integrator=name, **params)
        err = rmse(r.image, reference)
        t = r.stats["time_s"]
        print(f"{title}, {name}: RMSE {err:.4g}, {t:.2f} s, efficiency 1/(MSE·t) = {1 / (err ** 2 * t):.4g}")
        ax.imshow(to_srgb8(r.image))
        ax.set_title(f"{label}\n{spp} spp: RMSE {err:.3g}, {t:.1f} s", fontsize=9)
        ax.axis("off")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch09-variance-reduction.png", help="image to write")
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--res", type=int, default=96, help="width of the Cornell box (the plates: twice)")
    parser.add_argument("--ref-spp", type=int, default=1024, help="samples of the reference renders")
    args = parser.parse_args(argv)

    fig, axes = plt.subplots(2, 3, figsize=(15, 9.2), gridspec_kw={"height_ratios": [1.0, 0.62]},
                             constrained_layout=True)
    box = renderer.load_builtin("cornell-box", res=args.res, spp=args.spp)
    reference = renderer.render(box, spp=args.ref_spp, seed=99, integrator="path").image
    row(axes[0], box, args.spp, reference, "Cornell box", seed=1)

    width = 2 * args.res
    plates = plates_scene(width, int(width * 9 / 16), args.spp)
    reference = renderer.render(plates, spp=args.ref_spp // 4, seed=98, integrator="path", max_depth=2).image
    row(axes[1], plates, args.spp, reference, "plates", seed=2, max_depth=2)
    fig.suptitle("Chapter 9: the same samples per pixel, three ways to find the light\n"
                 "top: Mitsuba's Cornell box; bottom: direct light only, GGX α = "
                 + ", ".join(map(str, ROUGHNESS)) + " from back to front, light radii "
                 + ", ".join(map(str, RADII)) + " (equal power)", fontsize=10)
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

"""Chapter 6 figure: Russian roulette removes the bias of a fixed depth, and shortens paths.

Two panels, written to the path given on the command line (default `ch06-russian-roulette.png`),
for the white furnace (a closed glowing box, albedo a, emission L_e on every wall):
1. the estimate of L against max_depth without roulette (the truncated series, biased low)
   and with Mitsuba's roulette from vertex 2 (unbiased for the same limit, and reaching
   L_e/(1 − a) once the limit no longer matters), with ±2 standard-error bars;
2. the rays traced per camera sample for both: max_depth without roulette, a small constant
   with it.

Run:  .venv/bin/python chapters/06-russian-roulette/demo.py [out.png] [--spp N]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.scene import transform as tf  # noqa: E402


def furnace(albedo, radiance, res=16):
    return renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 90, "to_world": tf.look_at([0, 0, 0], [0, 0, 1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": res, "height": res, "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": 16}},
        "box": {"type": "cube", "flip_normals": True,
                "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [albedo] * 3}},
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [radiance] * 3}}},
    })


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch06-russian-roulette.png", help="image to write")
    parser.add_argument("--spp", type=int, default=32)
    args = parser.parse_args(argv)
    a, Le = 0.7, 1.0
    box = furnace(a, Le)
    depths = [1, 2, 3, 4, 6, 8, 12, 16, 24, 32]
    rows = {}
    for label, params in [("no roulette", {"rr": "none"}), ("roulette from vertex 2", {"rr": "mitsuba", "rr_depth": 2})]:
        means, errs, rays = [], [], []
        for k in depths:
            r = renderer.render(box, spp=args.spp, seed=k, integrator="path_bsdf", max_depth=k, **params)
            means.append(r.image[..., 0].mean())
            errs.append(2 * np.sqrt(r.variance[..., 0].sum()) / r.variance[..., 0].size)
            rays.append(r.stats["rays"] / r.stats["samples"])
        rows[label] = (np.array(means), np.array(errs), np.array(rays))

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, (means, errs, rays) in rows.items():
        left.errorbar(depths, means, yerr=errs, fmt="o-", capsize=3, label=label)
        right.plot(depths, rays, "o-", label=label)
    left.axhline(Le / (1 - a), color="k", ls="--", lw=1, label="L_e/(1 − a)")
    left.set_xscale("log")
    left.set_xlabel("max_depth")
    left.set_ylabel("estimated L")
    left.set_title(f"White furnace, a = {a}: same mean, with or without roulette")
    left.legend()
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("max_depth")
    right.set_ylabel("rays per camera sample")
    right.set_title("Path length")
    right.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

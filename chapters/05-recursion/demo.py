"""Chapter 5 figure: hemisphere sampling, uniform against cosine, and the furnace series.

Five panels, written to the path given on the command line (default `ch05-recursion.png`):
1–2. the built-in Cornell box rendered with the `hemisphere` integrator (L_e plus one sampled
     bounce) at the same sample count, uniform and cosine-weighted: the same picture, with
     different noise;
3–4. the per-pixel standard deviation of each (from the film's variance), on one colour scale;
5.   the white furnace (albedo a, emission L_e on every wall): the recursive path tracer's L
     against max_depth, on the series L_e (1 − a^k)/(1 − a) and its limit L_e/(1 − a).

Run:  .venv/bin/python chapters/05-recursion/demo.py [out.png] [--spp N] [--res R]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.scene import transform as tf  # noqa: E402


def furnace(albedo, radiance):
    """A closed cube seen from its centre, every face diffuse and emitting toward the inside."""
    return renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 90, "to_world": tf.look_at([0, 0, 0], [0, 0, 1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": 4, "height": 4, "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": 4}},
        "box": {"type": "cube", "flip_normals": True,
                "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [albedo] * 3}},
                "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [radiance] * 3}}},
    })


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch05-recursion.png", help="image to write")
    parser.add_argument("--spp", type=int, default=512)
    parser.add_argument("--res", type=int, default=64)
    args = parser.parse_args(argv)

    scene = renderer.load_builtin("cornell-box", res=args.res, spp=args.spp)
    renders = {s: renderer.render(scene, spp=args.spp, seed=1, integrator="hemisphere", sampling=s)
               for s in ("uniform", "cosine")}
    std = {s: np.sqrt(r.variance.mean(2)) for s, r in renders.items()}
    top = max(np.percentile(v, 99) for v in std.values())

    fig, axes = plt.subplots(1, 5, figsize=(19, 4))
    for i, s in enumerate(("uniform", "cosine")):
        axes[i].imshow(to_srgb8(renders[s].image))
        axes[i].set_title(f"hemisphere, {s}, {args.spp} spp")
        im = axes[2 + i].imshow(std[s], vmin=0, vmax=top, cmap="magma")
        per_sample = renders[s].variance.sum(2).mean() * args.spp
        axes[2 + i].set_title(f"std. dev., {s} (per-sample var {per_sample:.3g})")
    for ax in axes[:4]:
        ax.axis("off")
    fig.colorbar(im, ax=axes[3], fraction=0.046)

    a, Le = 0.7, 1.0
    depths = np.arange(1, 16)
    box = furnace(a, Le)
    rendered = [renderer.render(box, spp=4, seed=0, integrator="path_recursive", max_depth=int(k),
                                rr="none").image.mean() for k in depths]
    k = np.linspace(1, 15, 200)
    axes[4].plot(k, Le * (1 - a ** k) / (1 - a), "k-", lw=1, label="L_e (1 − a^k)/(1 − a)")
    axes[4].axhline(Le / (1 - a), color="k", ls="--", lw=1, label="L_e/(1 − a)")
    axes[4].plot(depths, rendered, "o", label="path_recursive, rr none")
    axes[4].set_xlabel("max_depth k (path vertices)")
    axes[4].set_ylabel("L in the furnace")
    axes[4].set_title(f"White furnace, a = {a}")
    axes[4].legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

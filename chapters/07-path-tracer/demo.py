"""Chapter 7 figure: the iterative path tracer, and the sky it sees when paths escape.

Four panels, written to the path given on the command line (default `ch07-path-tracer.png`):
1. the built-in Cornell box, rendered by the iterative path tracer with Russian roulette;
2. a Lambertian cube (albedo ρ) under a constant sky L_env;
3. the same with hide_emitters: the sky seen directly is black, the sky the cube reflects stays;
4. one image row of panels 2 and 3 against the closed forms ρ·L_env on the cube and L_env
   (or 0) around it.

Run:  .venv/bin/python chapters/07-path-tracer/demo.py [out.png] [--spp N] [--res R]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import renderer  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.scene import transform as tf  # noqa: E402

ALBEDO, SKY = 0.6, 0.8


def cube_under_sky(res, spp):
    return renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 40, "to_world": tf.look_at([0, -4, 1.2], [0, 0, 0], [0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": res, "height": res, "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "cube": {"type": "cube", "to_world": tf.rotate([0, 0, 1], 30) @ tf.rotate([1, 0, 0], 20) @ tf.scale(0.8),
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [ALBEDO] * 3}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [SKY] * 3}},
    })


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch07-path-tracer.png", help="image to write")
    parser.add_argument("--spp", type=int, default=128)
    parser.add_argument("--res", type=int, default=96)
    args = parser.parse_args(argv)

    fig, axes = plt.subplots(1, 4, figsize=(17, 4.2))
    box = renderer.load_builtin("cornell-box", res=args.res, spp=args.spp)
    result = renderer.render(box, spp=args.spp, seed=1, integrator="path_bsdf", max_depth=-1)
    axes[0].imshow(to_srgb8(result.image))
    axes[0].set_title(f"Cornell box, path, {args.spp} spp, "
                      f"{result.stats['rays'] / result.stats['samples']:.2f} rays/sample")

    cube = cube_under_sky(args.res, 16)
    row = args.res // 2
    for ax, hide in zip(axes[1:3], (False, True)):
        image = renderer.render(cube, spp=16, seed=2, integrator="path_bsdf", hide_emitters=hide).image
        ax.imshow(to_srgb8(image))
        ax.axhline(row, color="tab:red", lw=0.8)
        ax.set_title(f"cube under the sky, hide_emitters={hide}")
        axes[3].plot(image[row, :, 0], label=f"hide_emitters={hide}")
    for ax in axes[:3]:
        ax.axis("off")
    axes[3].axhline(ALBEDO * SKY, color="k", ls="--", lw=1, label="ρ·L_env")
    axes[3].axhline(SKY, color="k", ls=":", lw=1, label="L_env")
    axes[3].set_xlabel("pixel column")
    axes[3].set_ylabel("L")
    axes[3].set_title(f"row {row}: exact on the cube and the sky")
    axes[3].legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

"""Chapter 1's figure: what the camera sees at the first hit.

Renders the Cornell box four ways — emitted light only (Mitsuba's max_depth = 1), albedo,
shading normal and depth — and lays them side by side.

    python chapters/01-the-question/demo.py [out.png] [--spp N]
"""
from __future__ import annotations

import argparse

import numpy as np

import renderer
from renderer.imageio import to_srgb8


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="ch01-first-hit.png")
    parser.add_argument("--spp", type=int, default=16)
    args = parser.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scene = renderer.load_builtin("cornell-box", res=128)
    emitted = renderer.render(scene, spp=args.spp, integrator="emission")
    aov = renderer.render(scene, spp=args.spp, integrator="aov")
    depth = aov.layer("depth")[..., 0]
    panels = [
        ("emitted light L_e (max_depth 1)", to_srgb8(emitted.image)),
        ("albedo of the first hit", to_srgb8(aov.layer("albedo"))),
        ("shading normal (x, y, z) / 2 + ½", np.clip(aov.layer("nn") * 0.5 + 0.5, 0, 1)),
        ("distance to the first hit", depth / max(depth.max(), 1e-6)),
    ]
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.8))
    for ax, (title, img) in zip(axes, panels):
        ax.imshow(img, cmap="viridis" if img.ndim == 2 else None)
        ax.set_title(title, fontsize=9)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

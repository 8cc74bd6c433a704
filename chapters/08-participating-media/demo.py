"""Chapter 8 figure: a box of fog seen with one, two and unlimited path vertices, and the
Henyey–Greenstein phase function for several g.

Top row: the fog box of reference/scenes/fog-box.xml rendered with `volpath` at max_depth 1
(only the light and what the camera sees through the fog, attenuated: transmittance), 2 (plus
single scattering: direct light scattered once, in the fog and on the floor) and -1 (all orders).
Bottom: p(θ) of HG in polar form for g = −0.5, 0, 0.5, 0.8, with the histogram of sampled
cosines over it.

Run:  .venv/bin/python chapters/08-participating-media/demo.py [out.png] [--spp N] [--res R]
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.phase import HenyeyGreenstein  # noqa: E402
from renderer.phase.hg import hg_value, sample_hg_cosine  # noqa: E402

SCENE = Path(__file__).resolve().parents[2] / "reference" / "scenes" / "fog-box.xml"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="ch08-participating-media.png")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--res", type=int, default=96)
    args = ap.parse_args()

    fig = plt.figure(figsize=(12, 8))
    for k, depth in enumerate((1, 2, -1)):
        scene = renderer.load_file(SCENE, res=args.res, max_depth=depth)
        result = renderer.render(scene, spp=args.spp, seed=1)
        ax = fig.add_subplot(2, 3, k + 1)
        ax.imshow(to_srgb8(result.image))
        ax.set_title(f"volpath, max_depth {depth}  ({result.stats['time_s']:.1f} s)")
        ax.axis("off")
        print(f"max_depth {depth:2d}: mean {result.image.mean((0, 1)).round(4).tolist()}, "
              f"{result.stats['time_s']:.1f} s")

    theta = np.linspace(0, 2 * np.pi, 721)
    ax = fig.add_subplot(2, 3, 4, projection="polar")
    for g in (-0.5, 0.0, 0.5, 0.8):
        ax.plot(theta, hg_value(g, np.cos(theta)), label=f"g = {g:g}")
    ax.set_rscale("log")
    ax.set_title("HG p(θ) per steradian (log radius)\nθ = 0: forward")
    ax.legend(loc="lower left", fontsize=8)

    ax = fig.add_subplot(2, 3, (5, 6))
    mu = np.linspace(-1, 1, 401)
    rng = np.random.default_rng(0)
    for g in (-0.5, 0.0, 0.5, 0.8):
        samples = sample_hg_cosine(HenyeyGreenstein(g).g, rng.random(200_000))
        ax.hist(samples, bins=100, range=(-1, 1), density=True, histtype="step")
        ax.plot(mu, 2 * np.pi * hg_value(g, mu), lw=0.8, label=f"g = {g:g}: mean cos {samples.mean():+.3f}")
    ax.set_yscale("log")
    ax.set_xlabel("cos θ")
    ax.set_title("density of cos θ: sampled (histogram) and 2π p (line)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

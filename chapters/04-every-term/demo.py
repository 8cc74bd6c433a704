"""Chapter 4 figure: the terms of the rendering equation, one panel each.

Four panels, written to the path given on the command line (default `ch04-every-term.png`):
1. Lambert's cosine law: the power per unit area a beam delivers, against its angle;
2. the albedo integral ∫ f_r cos θ_i dω_i of the Lambertian BRDF, computed numerically from
   `Diffuse.eval`, against ρ: it is the line y = ρ;
3. a small scene rendered with emission only (L_e: only the light shows);
4. the same scene with the path tracer: the matte floor (f_r = ρ/π) and a mirror that shows
   the light and the floor (a delta BRDF, sampled).

Run:  .venv/bin/python chapters/04-every-term/demo.py [out.png] [--spp N]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import renderer  # noqa: E402
from renderer.bsdfs import Diffuse  # noqa: E402
from renderer.imageio import to_srgb8  # noqa: E402
from renderer.scene import transform as tf  # noqa: E402


def albedo_integral(rho, cos_o=0.7, order=16):
    """∫ f(ω_o, ω_i) cos θ_i dω_i for Diffuse(rho), by a product quadrature in (cos θ_i, φ)."""
    g, w = np.polynomial.legendre.leggauss(order)
    mu, w_mu = 0.5 * (g + 1), 0.5 * w
    phi = (np.arange(2 * order) + 0.5) * np.pi / order
    MU, PHI = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1 - MU ** 2)
    wi = np.stack([s * np.cos(PHI), s * np.sin(PHI), MU]).reshape(3, -1).astype(np.float32)
    wo = np.tile(np.array([[np.sqrt(1 - cos_o ** 2)], [0], [cos_o]], np.float32), (1, wi.shape[1]))
    f = Diffuse([rho] * 3).eval(wo, wi)[0].astype(float)
    weights = np.outer(w_mu, np.full(2 * order, np.pi / order)).ravel()
    return float((f * wi[2] * weights).sum())


def scene(width, height, spp):
    def rect(center, normal, half, up=(0, 0, 1)):
        c = np.asarray(center, float)
        return tf.look_at(c, c + np.asarray(normal, float), up) @ tf.scale([half[0], half[1], 1])

    return renderer.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 50, "to_world": tf.look_at([0, -4, 1.5], [0, 0, 0.8], [0, 0, 1]),
                   "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": spp}},
        "floor": {"type": "rectangle", "to_world": tf.scale([4, 4, 1]),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.65, 0.55]}}},
        "mirror": {"type": "rectangle", "to_world": rect([0.5, 1.5, 1.0], [0, -1, -0.2], (1.2, 0.9)),
                   "bsdf": {"type": "conductor", "specular_reflectance": {"type": "rgb", "value": [0.9, 0.9, 0.95]}}},
        "light": {"type": "rectangle", "to_world": rect([-1.1, 0.3, 1.8], [0.3, -0.5, -1], (0.5, 0.5)),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [8, 7.5, 6]}}},
    })


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch04-every-term.png", help="image to write")
    parser.add_argument("--spp", type=int, default=128)
    args = parser.parse_args(argv)

    fig, axes = plt.subplots(1, 4, figsize=(16, 3.8))
    theta = np.linspace(0, 90, 91)
    axes[0].plot(theta, np.cos(np.radians(theta)))
    for t in (0, 60, 90):
        axes[0].plot(t, np.cos(np.radians(t)), "ko")
        axes[0].annotate(f"{np.cos(np.radians(t)):.1f}", (t, np.cos(np.radians(t))),
                         textcoords="offset points", xytext=(5, 5))
    axes[0].set_xlabel("angle of incidence θ (degrees)")
    axes[0].set_ylabel("power per unit area (relative)")
    axes[0].set_title("Lambert's cosine law: n·ω_i = cos θ")

    rhos = np.linspace(0, 1, 11)
    axes[1].plot(rhos, [albedo_integral(r) for r in rhos], "o", label="∫ f cos θ dω (quadrature)")
    axes[1].plot(rhos, rhos, "k--", lw=1, label="ρ")
    axes[1].set_xlabel("albedo ρ")
    axes[1].set_ylabel("reflected fraction")
    axes[1].set_title("f_r = ρ/π reflects exactly ρ")
    axes[1].legend()

    s = scene(120, 80, args.spp)
    for ax, (title, integrator, params) in zip(axes[2:], [
            ("L_e only (emission integrator)", "emission", {}),
            (f"path tracer, {args.spp} spp", "path_bsdf", {})]):
        result = renderer.render(s, spp=args.spp, seed=1, integrator=integrator, **params)
        ax.imshow(to_srgb8(result.image))
        ax.set_title(title)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

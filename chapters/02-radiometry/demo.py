"""Chapter 2 figure: closed forms of radiometry beside Monte Carlo estimates of the same integrals.

Three panels, written to the path given on the command line (default `ch02-radiometry.png`):
1. the solid angle of a cap against its half-angle: 2π(1 − cos θ) and the fraction of uniform
   random directions that fall inside the cap, times 4π;
2. the irradiance on axis under a disk against its height: π L R²/(h² + R²) and an estimate
   from points sampled uniformly on the disk (area measure, with dω = cos θ_y dA / ρ²);
3. a disk seen from further and further away: its solid angle and the power it sends to a
   small detector fall like 1/d², the radiance a pixel reads stays at L until the disk gets
   smaller than the pixel.

Run:  .venv/bin/python chapters/02-radiometry/demo.py [out.png] [--samples N] [--seed S]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from renderer import radiometry as rad  # noqa: E402


def cap_estimate(rng, half_angle, n):
    """Ω ≈ 4π × fraction of uniform sphere directions (pdf 1/(4π) per sr) inside the cap.

    Returns (mean, standard error of the mean).
    """
    cos_theta = 1.0 - 2.0 * rng.random(n)          # z of a uniform direction is uniform in [−1, 1]
    samples = 4.0 * np.pi * (cos_theta >= np.cos(half_angle))
    return samples.mean(), samples.std(ddof=1) / np.sqrt(n)


def disk_estimate(rng, radiance, radius, height, n):
    """E ≈ mean of L cos θ_x cos θ_y / ρ² / pdf over points uniform on the disk (pdf 1/(π R²) per area).

    Returns (mean, standard error of the mean).
    """
    s = radius * np.sqrt(rng.random(n))             # distance of the point from the axis
    rho2 = height ** 2 + s ** 2
    cos = height / np.sqrt(rho2)                    # the same cosine at both ends, on the axis
    samples = np.pi * radius ** 2 * radiance * cos * cos / rho2
    return samples.mean(), samples.std(ddof=1) / np.sqrt(n)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch02-radiometry.png", help="image to write")
    parser.add_argument("--samples", type=int, default=20_000, help="Monte Carlo samples per dot")
    parser.add_argument("--seed", type=int, default=2, help="seed of the random generator")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4), constrained_layout=True)

    # --- 1. solid angle of a cap ---
    theta = np.linspace(0.0, np.pi, 200)
    ax = axes[0]
    ax.plot(theta, rad.spherical_cap_solid_angle(theta), label="2π(1 − cos θ)")
    dots = np.linspace(0.1, np.pi - 0.1, 12)
    est = np.array([cap_estimate(rng, t, args.samples) for t in dots])
    ax.errorbar(dots, est[:, 0], yerr=3 * est[:, 1], fmt="o", ms=4, capsize=2,
                label=f"Monte Carlo, {args.samples} directions (±3σ)")
    for value, name in ((2 * np.pi, "hemisphere 2π"), (4 * np.pi, "sphere 4π")):
        ax.axhline(value, color="0.7", lw=0.8, ls="--")
        ax.text(0.05, value + 0.15, name, color="0.4", fontsize=8)
    ax.set(xlabel="half-angle θ (rad)", ylabel="solid angle Ω (sr)", title="Solid angle of a cap")
    ax.legend(loc="lower right", fontsize=8)

    # --- 2. irradiance under a disk ---
    radiance, radius = 1.0, 1.0
    heights = np.geomspace(0.05, 20.0, 200)
    ax = axes[1]
    ax.loglog(heights, rad.disk_irradiance(radiance, radius, heights), label="π L R² / (h² + R²)")
    ax.loglog(heights, np.full_like(heights, np.pi * radiance), color="0.7", ls="--", lw=0.8,
              label="sky: π L")
    ax.loglog(heights, np.pi * radiance * radius ** 2 / heights ** 2, color="0.5", ls=":", lw=0.8,
              label="point of intensity π R² L: I / h²")
    dots = np.geomspace(0.1, 10.0, 10)
    est = np.array([disk_estimate(rng, radiance, radius, h, args.samples) for h in dots])
    ax.errorbar(dots, est[:, 0], yerr=3 * est[:, 1], fmt="o", ms=4, capsize=2,
                label="Monte Carlo over the disk's area (±3σ)")
    ax.set(xlabel="height h (R = 1)", ylabel="irradiance E (W m⁻², L = 1)",
           title="Irradiance on the axis of a disk")
    ax.legend(loc="lower left", fontsize=8)

    # --- 3. radiance versus irradiance: backing away from the disk ---
    delta = 0.05
    distances = np.geomspace(0.2, 500.0, 300)
    view = rad.disk_emitter_view(radiance, radius, distances, detector_area=0.1, pixel_half_angle=delta)
    ax = axes[2]
    ax.loglog(distances, view.solid_angle, label="solid angle of the disk Ω")
    ax.loglog(distances, view.power, label="power on a detector of area a = 0.1: Φ = E a")
    ax.loglog(distances, view.pixel_radiance, lw=2.2, label="radiance the pixel reads")
    ax.axvline(radius / np.tan(delta), color="0.6", ls="--", lw=0.8)
    ax.text(radius / np.tan(delta) * 1.1, 1.5e-5, "disk smaller\nthan the pixel", fontsize=8, color="0.4")
    ax.set(xlabel=f"distance d (R = 1, pixel half-angle {delta} rad)", ylabel="value (L = 1)",
           title="L stays, Ω and Φ fall like 1/d²")
    ax.legend(loc="lower left", fontsize=8)

    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

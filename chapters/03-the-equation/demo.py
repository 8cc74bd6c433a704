"""Chapter 3 figure: a Monte Carlo estimate converging, and its error falling as N^(−1/2).

Two panels, written to the path given on the command line (default `ch03-the-equation.png`):
1. the running estimate of ∫_H cos²θ dω = 2π/3 as samples accumulate, for uniform and for
   cosine-weighted directions, each with its ±2 standard-error band;
2. the RMSE over repeated runs against N on log–log axes, with the fitted lines and their
   slopes (both close to −½; the cosine sampler's line sits lower: a smaller σ).

Run:  .venv/bin/python chapters/03-the-equation/demo.py [out.png] [--seed S]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from renderer import montecarlo as mc  # noqa: E402

SAMPLERS = {"uniform": mc.uniform_hemisphere, "cosine": mc.cosine_hemisphere}


def running_estimate(sampler, f, n, rng):
    """The estimate after 1, 2, …, n samples and its standard error (from the same samples)."""
    x, pdf = sampler(rng, n)
    ratios = f(x) / pdf
    k = np.arange(1, n + 1)
    mean = np.cumsum(ratios) / k
    second = np.cumsum(ratios ** 2) / k
    var = np.maximum(second - mean ** 2, 0) * k / np.maximum(k - 1, 1)
    return k, mean, np.sqrt(var / k)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="ch03-the-equation.png", help="image to write")
    parser.add_argument("--seed", type=int, default=3)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    f, exact = mc.cos_power(2), mc.cos_power_integral(2)

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    for (name, sampler), colour in zip(SAMPLERS.items(), ("tab:blue", "tab:orange")):
        k, mean, se = running_estimate(sampler, f, 4000, rng)
        left.plot(k, mean, color=colour, label=f"{name} sampling")
        left.fill_between(k[1:], (mean - 2 * se)[1:], (mean + 2 * se)[1:], color=colour, alpha=0.2)
    left.axhline(exact, color="k", lw=1, ls="--", label="2π/3")
    left.set_xscale("log")
    left.set_ylim(exact - 1.2, exact + 1.2)
    left.set_xlabel("samples N")
    left.set_ylabel("estimate of ∫ cos²θ dω")
    left.set_title("The running estimate and its ±2 SE band")
    left.legend()

    ns = 2 ** np.arange(2, 13)
    for (name, sampler), colour in zip(SAMPLERS.items(), ("tab:blue", "tab:orange")):
        study = mc.convergence_study(f, sampler, exact, ns, 400, rng)
        right.loglog(study.ns, study.rmse, "o", color=colour)
        fit = np.exp(study.intercept) * study.ns.astype(float) ** study.slope
        right.loglog(study.ns, fit, color=colour,
                     label=f"{name}: slope {study.slope:.3f} ± {study.slope_stderr:.3f}")
    right.set_xlabel("samples N")
    right.set_ylabel("RMSE over 400 runs")
    right.set_title("Error ∝ N^(−1/2)")
    right.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

"""Chapter 3 figure: where the samples go matters — RMSE against N for every sampler.

Renders the chapter's test image (`renderer.samplers.calibration.integrand`: a disk with a sharp
rim, shaded by three more dimensions of each sample) through every sampler at N = 4 … 256
samples per pixel, measures the RMSE against a 4096-spp render (Owen-scrambled Sobol), and draws
log RMSE against log N with the fitted slope of each sampler. Independent samples fall as N^−½;
stratified ones faster, because the strata remove the variance *between* strata and leave only
the variance inside each one.

Run:  .venv/bin/python chapters/03-the-equation/demo_samplers.py [out.png]
"""

import argparse
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from renderer.montecarlo import fit_loglog  # noqa: E402
from renderer.samplers import SAMPLERS, make_sampler  # noqa: E402
from renderer.samplers.calibration import render_test_image  # noqa: E402

WIDTH = 32
LADDER = (4, 16, 64, 256)


def curve(name, reference, seeds=4):
    """(spp actually rendered, RMSE averaged over `seeds` renders) per rung."""
    spps, errors = [], []
    for n in LADDER:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = make_sampler(name, n, randomizations=1)
        mse = np.mean([np.mean((render_test_image(s, WIDTH, seed)[0] - reference) ** 2)
                       for seed in range(seeds)])
        spps.append(s.sample_count)
        errors.append(float(np.sqrt(mse)))
    return spps, errors


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="ch03-samplers.png")
    args = parser.parse_args()
    reference = render_test_image(make_sampler("sobol", 4096, randomizations=1), WIDTH, 999)[0]
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
    for name in SAMPLERS:
        spps, errors = curve(name, reference)
        slope = fit_loglog(spps, errors)[0]
        ax.loglog(spps, errors, "o-", label=f"{name}: slope {slope:.2f}")
        print(f"{name:12s} " + "  ".join(f"{n:4d} spp {e:.4g}" for n, e in zip(spps, errors))
              + f"   slope {slope:.2f}")
    ax.set_xlabel("samples per pixel N")
    ax.set_ylabel("RMSE")
    ax.set_title("the same estimator, the samples placed differently")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

"""Is the image test calibrated with a sampler's variance estimate? Rejection rates over seeds.

An image of a test integrand (a disk with a sharp rim, shaded by three more dimensions of the
sample, so that both the film and later draws matter) is rendered through a sampler's streams and
the film, twice with independent seeds, and the two renders are compared with the image z-test
at α. If the film's variance of the pixel mean is honest, a correct pair is rejected at most a
fraction α of the time; over T pairs the number of rejections is at most Binomial(T, α), and a
one-sided binomial test says whether it is more. A pair whose second image is `bias` times the
first measures the power.

`python -m renderer.samplers.calibration` prints the table for every sampler.
"""
from __future__ import annotations

import argparse
import warnings

import numpy as np

from ..film import Film
from . import SAMPLERS, make_sampler


def integrand(stream, pixels: np.ndarray, width: int) -> np.ndarray:
    """One sample per lane of the test image: (3, n) float32 (the same value in R, G, B).

    Film position from a 2D draw; inside a disk of radius 0.3 around the image centre the value is
    (0.5 + u_a) · (1 + cos(2π u_b,x) · u_b,y), outside 0.2 · u_a, with u_a a 1D draw and u_b a
    2D draw; the expected pixel values follow from the disk's coverage of the pixel.
    """
    film = stream.next_2d()
    x = ((pixels % width) + film[0]) / width
    y = ((pixels // width) + film[1]) / width
    ua = stream.next_1d()
    ub = stream.next_2d()
    inside = (x - 0.5) ** 2 + (y - 0.5) ** 2 < 0.09
    value = np.where(inside, (0.5 + ua) * (1 + np.cos(2 * np.pi * ub[0]) * ub[1]), 0.2 * ua)
    return np.broadcast_to(value.astype(np.float32), (3, value.size))


def render_test_image(sampler, width: int, seed: int):
    """(mean (W, W, 3), variance of the mean (W, W, 3)) of the test integrand."""
    P = width * width
    total = P * sampler.sample_count
    film = Film(width, width, 3, sampler.variance_groups)
    stream = sampler.stream(np.arange(total), P, seed, np.random.default_rng(seed))
    film.add(stream.pixel, integrand(stream, stream.pixel, width), stream.group)
    return film.mean(), film.variance_of_mean()


def rejection_rate(sampler, trials: int = 100, width: int = 32, alpha: float = 0.01,
                   bias: float = 1.0, seed: int = 0, variance_scale: float = 1.0) -> tuple[int, float]:
    """(rejections among `trials` pairs, one-sided binomial p-value of that count at α).
    variance_scale < 1 tests with variance layers that many times the film's: an
    anti-conservative estimate, which a calibration test must catch."""
    from scipy import stats

    from ..verify.metrics import image_z_test

    rejected = 0
    for t in range(trials):
        a, va = render_test_image(sampler, width, seed + 2 * t)
        b, vb = render_test_image(sampler, width, seed + 2 * t + 1)
        va, vb = va * np.float32(variance_scale), vb * np.float32(variance_scale * bias**2)
        if not image_z_test(a, va, b * np.float32(bias), vb, alpha=alpha):
            rejected += 1
    p = float(stats.binomtest(rejected, trials, alpha, alternative="greater").pvalue)
    return rejected, p


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m renderer.samplers.calibration",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--randomizations", type=int, default=4)
    parser.add_argument("--bias", type=float, default=1.02, help="scale of the second image for power")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    print(f"image z-test at α = 0.01 on a 32² test image, {args.spp} spp, {args.trials} pairs "
          f"of independent seeds; power against a {100 * (args.bias - 1):.0f} % bias")
    print(f"{'sampler':12s} {'K':>3s} {'variance':22s} {'rejected':>9s} {'binomial p':>11s} "
          f"{'power':>6s}")
    for name in SAMPLERS:
        for K in sorted({1, args.randomizations}):
            s = make_sampler(name, args.spp, randomizations=K)
            n_rej, p = rejection_rate(s, args.trials)
            power, _ = rejection_rate(s, args.trials, bias=args.bias)
            kind = ("per-sample" if s.variance_groups < 2 else
                    f"{K} randomisations" if K > 1 else f"{s.variance_groups} blocks")
            print(f"{name:12s} {K:3d} {kind:22s} {n_rej:5d}/{args.trials:<3d} {p:11.3g} "
                  f"{power / args.trials:6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

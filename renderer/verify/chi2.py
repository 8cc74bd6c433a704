"""Pearson's χ² goodness of fit of a sampler against the density it claims (part of the test kit).

`chi2_sphere` bins directions on the sphere in equal-area cells of (cos θ, φ), `chi2_planar`
bins points of a rectangle of the plane; both integrate the claimed pdf over every cell with
Gauss–Legendre quadrature to get the expected counts, pool the cells whose expected count is
below `min_expected`, and judge Pearson's statistic with its degrees of freedom.
`chi2_from_counts` does the same for any histogram, `plot_chi2` draws observed against expected.
They are exported by `renderer.verify` with the rest of the kit (`stats.py`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..lazy import lazy_module
from .stats import StatResult, _compare, sidak

_sps = lazy_module("scipy.stats")

__all__ = ["Chi2Result", "chi2_from_counts", "chi2_sphere", "chi2_planar", "plot_chi2"]


@dataclass
class Chi2Result(StatResult):
    """A χ² goodness-of-fit outcome, with the numbers needed to explain a failure.

    dof: degrees of freedom (final cells − 1); n: samples drawn; cells: cells left after pooling;
    pooled: how many cells were merged into the pool of cells with small expected counts;
    rejected: samples the sampler returned with pdf 0 (it gave up on them); outside: valid
    samples that fell outside the tested domain; invalid: samples with NaN/Inf coordinates or
    pdf, negative pdf, or (on the sphere) not unit length; pdf_mismatch: samples where the pdf the
    sampler returned differs from `pdf_fn`; integral: ∫ pdf_fn over the domain (numerically);
    observed, expected: per-cell counts with shape `res` (None for `chi2_from_counts` on flat
    input); extent, labels: the domain (lo0, hi0, lo1, hi1) and its axis names, for pictures;
    plot_path: where the failure picture was written, if it was.
    """

    dof: int = 0
    n: int = 0
    cells: int = 0
    pooled: int = 0
    rejected: int = 0
    outside: int = 0
    invalid: int = 0
    pdf_mismatch: int = 0
    integral: float = float("nan")
    observed: np.ndarray | None = None
    expected: np.ndarray | None = None
    extent: tuple | None = None
    labels: tuple = ("x", "y")
    plot_path: str | None = None


# ---------------------------------------------------------------------------------------------
# χ² goodness of fit
# ---------------------------------------------------------------------------------------------

@dataclass
class _Pearson:
    statistic: float
    dof: int
    cells: int
    pooled: int
    empty: np.ndarray        # mask of the cells with expected count 0 (left out of the statistic)
    impossible: int          # samples observed in cells whose expected count is 0
    worst: int               # unpooled cell with the largest (o − e)²/e (−1 if none)


def _pearson(observed: np.ndarray, expected: np.ndarray, min_expected: float,
             soft: np.ndarray | None = None) -> _Pearson:
    """Pearson's statistic Σ (o − e)²/e after pooling cells whose expected count is small.

    The χ² distribution of the statistic is only a good approximation when every expected
    count is at least ~5, so cells below `min_expected` are merged into one pool (smallest
    first); if the pool itself stays below `min_expected`, the smallest remaining cells join it
    until it does. Cells with expected count exactly 0 cannot take part: any sample in one is
    an outright failure, counted in `impossible` — except the cells flagged in `soft`, whose 0
    may be an artefact of the quadrature (a sliver of the support that no node hit); those are
    pooled like any small cell.
    """
    o = np.asarray(observed, dtype=np.float64).ravel()
    e = np.maximum(np.asarray(expected, dtype=np.float64).ravel(), 0.0)
    zero = e <= 0
    if soft is not None:
        zero &= ~np.asarray(soft, dtype=bool).ravel()
    impossible = int(o[zero].sum())

    live = np.flatnonzero(~zero)
    live = live[np.argsort(e[live], kind="stable")]
    small = e[live] < min_expected
    pool = list(live[small])
    regular = list(live[~small])
    pool_o = float(o[pool].sum())
    pool_e = float(e[pool].sum())
    # an undersized pool borrows the smallest regular cells until it is large enough
    while pool and pool_e < min_expected and regular:
        j = regular.pop(0)
        pool.append(j)
        pool_o += o[j]
        pool_e += e[j]

    reg = np.asarray(regular, dtype=np.int64)
    terms = (o[reg] - e[reg]) ** 2 / e[reg] if reg.size else np.zeros(0)
    statistic = float(terms.sum())
    cells = reg.size
    if pool:
        statistic += (pool_o - pool_e) ** 2 / pool_e
        cells += 1
    worst = int(reg[np.argmax(terms)]) if reg.size else -1
    return _Pearson(statistic, cells - 1, cells, len(pool), zero, impossible, worst)


def _chi2_verdict(obs: np.ndarray, exp: np.ndarray, a: float, min_expected: float,
                  describe: Callable[[int], str], grid: int, soft: np.ndarray | None = None):
    """Pearson's test on flat counts and the message parts explaining it.

    The first `grid` cells are described by `describe`; any cells after them are bookkeeping
    cells (rejections) whose impossible samples the caller explains itself.
    `soft` as in `_pearson`. Returns (_Pearson, p-value, passed, message parts).
    """
    r = _pearson(obs, exp, min_expected, soft)
    if r.impossible:
        p = 0.0
    elif r.dof < 1:
        p = float("nan")
    else:
        p = float(_sps.chi2.sf(r.statistic, r.dof))
    passed = r.impossible == 0 and r.dof >= 1 and p >= a
    parts = []
    if r.dof < 1:
        parts.append(f"cannot test: only {r.cells} cell(s) with expected count ≥ {min_expected:g} "
                     "(draw more samples or use fewer cells)")
    else:
        pooled = f" ({r.pooled} small ones pooled into one)" if r.pooled else ""
        n_empty = int(np.count_nonzero(r.empty[:grid]))
        empty = f", {n_empty} with expected count 0 left out" if n_empty else ""
        parts.append(f"χ² = {r.statistic:.1f}, dof = {r.dof}, {_compare(p, a)} "
                     f"({int(obs.sum())} samples, {r.cells} cells tested{pooled}{empty})")
    hits = np.flatnonzero(r.empty[:grid] & (obs[:grid] > 0))
    if hits.size:
        i = int(hits[np.argmax(obs[hits])])
        parts.append(f"{int(obs[hits].sum())} samples where the pdf is 0 (most in {describe(i)}: "
                     f"{int(obs[i])} samples)")
    if r.worst >= 0 and not passed and r.worst < grid:
        i = r.worst
        parts.append(f"largest deviation: {describe(i)}: observed {int(obs[i])} vs "
                     f"expected {exp[i]:.1f}")
    return r, p, passed, parts


def chi2_from_counts(observed, expected, alpha: float = 0.01, m: int = 1,
                     min_expected: float = 5.0,
                     describe: Callable[[int], str] | None = None) -> Chi2Result:
    """Pearson's χ² test of observed counts against expected counts (same shape, any shape).

    The expected counts should sum to the number of samples (include a cell for "anything
    else" if the distribution has one). Cells with expected count < `min_expected` are pooled;
    the degrees of freedom are the number of cells after pooling minus 1; the p-value is
    `scipy.stats.chi2.sf`. A sample in a cell with expected count 0 fails the test outright.
    `describe(i)` names flat cell i in the message (default: "cell i").
    """
    a = sidak(alpha, m)
    obs = np.asarray(observed, dtype=np.float64)
    exp = np.asarray(expected, dtype=np.float64)
    if obs.shape != exp.shape:
        raise ValueError(f"observed {obs.shape} and expected {exp.shape} must have the same shape")
    describe = describe or (lambda i: f"cell {i}")
    r, p, passed, parts = _chi2_verdict(obs.ravel(), exp.ravel(), a, min_expected, describe, obs.size)
    return Chi2Result("chi-square", r.statistic, p, a, passed, "; ".join(parts),
                      dof=max(r.dof, 0), n=int(obs.sum()), cells=r.cells, pooled=r.pooled)


def _gauss_axis(lo: float, hi: float, cells: int, sub: int, order: int):
    """Composite Gauss–Legendre rule along one axis: (nodes, weights), each (cells, sub·order).

    Every cell is split into `sub` equal pieces with an `order`-point rule on each: exact for
    polynomials of degree 2·order − 1, and the splitting tames kinks and discontinuities.
    """
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(lo, hi, cells * sub + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    nodes = mid[:, None] + half[:, None] * x[None, :]
    weights = half[:, None] * w[None, :]
    return nodes.reshape(cells, sub * order), weights.reshape(cells, sub * order)


def _cell_integrals(density, axis0, axis1, block: int = 1 << 20):
    """∫∫ density over every cell of a tensor grid of quadrature rules (from `_gauss_axis`).

    density(c0, c1) takes flat coordinate arrays and returns the density there. Returns the
    integrals, (cells0, cells1) float64, and the number of nodes where the density was negative
    or not finite (counted as 0 in the integrals).
    """
    n0, w0 = axis0
    n1, w1 = axis1
    c0, q = n0.shape
    c1, r = n1.shape
    x0, x1 = n0.ravel(), n1.ravel()
    values = np.empty((x0.size, x1.size))
    rows = max(1, block // x1.size)
    for start in range(0, x0.size, rows):
        g0, g1 = np.meshgrid(x0[start:start + rows], x1, indexing="ij")
        values[start:start + rows] = np.asarray(density(g0.ravel(), g1.ravel()),
                                                dtype=np.float64).reshape(g0.shape)
    bad = ~np.isfinite(values) | (values < 0)
    n_bad = int(np.count_nonzero(bad))
    values[bad] = 0.0
    F = values.reshape(c0, q, c1, r)
    return np.einsum("iq,iqjr,jr->ij", w0, F, w1), n_bad


def _next_to_support(support: np.ndarray, wrap1: bool) -> np.ndarray:
    """Cells outside `support` (a 2-D mask) that touch it, diagonals included; the second axis
    wraps around when `wrap1` (φ on the sphere)."""
    padded = np.pad(support, 1, mode="constant")
    if wrap1:
        padded[1:-1, 0] = support[:, -1]
        padded[1:-1, -1] = support[:, 0]
    grown = np.zeros_like(support)
    rows, cols = support.shape
    for d0 in (0, 1, 2):
        for d1 in (0, 1, 2):
            grown |= padded[d0:d0 + rows, d1:d1 + cols]
    return grown & ~support


def _parse_sampler_output(out, dim: int, k: int):
    """(samples (dim, k), pdf (k,) or None) from what a sample_fn returned."""
    if isinstance(out, tuple):
        samples, pdf = out[0], np.asarray(out[1], dtype=np.float64)
        if pdf.shape != (k,):
            raise ValueError(f"sample_fn returned a pdf of shape {pdf.shape}, expected ({k},)")
    else:
        samples, pdf = out, None
    samples = np.asarray(samples)
    if samples.shape != (dim, k):
        raise ValueError(f"sample_fn returned samples of shape {samples.shape}, expected ({dim}, {k})")
    return samples, pdf


def _chi2_histogram(kind: str, sample_fn, pdf_fn, *, n: int, res, seed, alpha: float, m: int,
                    dim: int, ranges, labels, to_coords, from_coords, unit: bool, wrap1: bool, quad,
                    u_dim: int, batch: int, pdf_rtol: float, integral_tol: float,
                    min_expected: float, plot_path) -> Chi2Result:
    """The shared body of `chi2_sphere` and `chi2_planar`.

    The domain is a rectangle `ranges` = ((lo0, hi0), (lo1, hi1)) in coordinates (c0, c1) in
    which the measure of the samples' pdf is dc0·dc1 (cos θ and φ on the sphere: dω = dz dφ).
    `to_coords` maps samples (dim, k) to (c0, c1); `from_coords` maps coordinates back to points
    (dim, k) float32 for `pdf_fn`.
    """
    a = sidak(alpha, m)
    res0, res1 = (int(v) for v in res)
    (lo0, hi0), (lo1, hi1) = ((float(lo), float(hi)) for lo, hi in ranges)
    rng = np.random.default_rng(seed)
    sub, order = quad

    observed = np.zeros(res0 * res1, dtype=np.int64)
    rejected = outside = invalid = mismatch = 0
    worst_mismatch = (0.0, None)    # (relative difference, description)
    for start in range(0, n, batch):
        k = min(batch, n - start)
        u = rng.random((u_dim, k))
        samples, pdf = _parse_sampler_output(sample_fn(u), dim, k)
        # sort out what the sampler gave: rejections (pdf 0), broken samples, usable samples
        finite = np.all(np.isfinite(samples), axis=0)
        if pdf is None:
            drawn = np.ones(k, dtype=bool)
            broken = ~finite
        else:
            drawn = pdf != 0
            rejected += int(np.count_nonzero(~drawn))
            broken = drawn & (~np.isfinite(pdf) | (pdf < 0) | ~finite)
        if unit:
            norm = np.sqrt(np.sum(np.asarray(samples, dtype=np.float64) ** 2, axis=0))
            broken |= drawn & ~(np.abs(norm - 1.0) <= 1e-4)
        invalid += int(np.count_nonzero(broken))
        good = drawn & ~broken
        s = samples[:, good]

        # the pdf the sampler returned must be the density it actually samples
        if pdf is not None and s.shape[1]:
            want = np.asarray(pdf_fn(s), dtype=np.float64)
            got = pdf[good]
            diff = np.abs(got - want)
            bad = ~(diff <= pdf_rtol * np.abs(want))
            nbad = int(np.count_nonzero(bad))
            if nbad:
                mismatch += nbad
                rel = np.where(want != 0, diff / np.where(want != 0, np.abs(want), 1.0), np.inf)
                j = int(np.argmax(np.where(bad, rel, -1.0)))
                if rel[j] > worst_mismatch[0] or worst_mismatch[1] is None:
                    point = ", ".join(f"{v:.4g}" for v in s[:, j])
                    worst_mismatch = (float(rel[j]), f"returned {got[j]:.4g} vs pdf_fn {want[j]:.4g} "
                                                     f"at ({point})")

        # histogram of the usable samples in (c0, c1) cells
        c0, c1 = to_coords(s)
        c0 = np.asarray(c0, dtype=np.float64)
        c1 = np.asarray(c1, dtype=np.float64)
        inside = (c0 >= lo0) & (c0 <= hi0) & (c1 >= lo1) & (c1 <= hi1)
        outside += int(np.count_nonzero(~inside))
        i0 = np.clip(((c0[inside] - lo0) / (hi0 - lo0) * res0).astype(np.int64), 0, res0 - 1)
        i1 = np.clip(((c1[inside] - lo1) / (hi1 - lo1) * res1).astype(np.int64), 0, res1 - 1)
        observed += np.bincount(i0 * res1 + i1, minlength=res0 * res1)

    # expected counts: n × ∫ pdf over each cell (composite Gauss–Legendre per cell)
    cell_p, bad_nodes = _cell_integrals(
        lambda x0, x1: pdf_fn(from_coords(x0, x1)),
        _gauss_axis(lo0, hi0, res0, sub, order), _gauss_axis(lo1, hi1, res1, sub, order))
    integral = float(cell_p.sum())
    expected = n * cell_p

    # one more cell holds everything that is not in the grid: rejections and samples outside
    # the domain; its expected count is the probability mass the pdf leaves outside the domain
    leftover = 0.0 if integral >= 1.0 - integral_tol else n * (1.0 - integral)
    flat_obs = np.append(observed, rejected + outside).astype(np.float64)
    flat_exp = np.append(expected.ravel(), leftover)

    w0 = (hi0 - lo0) / res0
    w1 = (hi1 - lo1) / res1

    def describe(i: int) -> str:
        j0, j1 = divmod(i, res1)
        return (f"{labels[0]} ∈ [{lo0 + j0 * w0:.3g}, {lo0 + (j0 + 1) * w0:.3g}], "
                f"{labels[1]} ∈ [{lo1 + j1 * w1:.3g}, {lo1 + (j1 + 1) * w1:.3g}]")

    # a cell whose integral is 0 next to one with mass may hold a sliver of the support that
    # no quadrature node hit (the edge of a triangle clipping a cell's corner): pool it instead
    # of failing on the samples it catches
    soft = np.append(_next_to_support(cell_p > 0, wrap1=wrap1), False)
    core, p_value, core_passed, parts = _chi2_verdict(flat_obs, flat_exp, a, min_expected,
                                                      describe, res0 * res1, soft)
    if rejected and leftover == 0.0:
        parts.append(f"{rejected} samples rejected (pdf 0) although pdf_fn integrates to "
                     f"{integral:.4f} over the domain: a sampler whose pdf integrates to 1 never rejects")
    elif rejected:
        parts.append(f"{rejected} samples rejected (pdf 0), {leftover:.0f} expected")
    if outside:
        parts.append(f"{outside} samples outside the domain")
    if invalid:
        what = "NaN/Inf, negative pdf or not unit length" if unit else "NaN/Inf or negative pdf"
        parts.append(f"{invalid} invalid samples ({what})")
    if mismatch:
        parts.append(f"the returned pdf differs from pdf_fn on {mismatch} samples "
                     f"(worst: {worst_mismatch[1]})")
    too_much = integral > 1.0 + integral_tol
    if too_much:
        parts.append(f"pdf_fn integrates to {integral:.4f} over the domain (a density must give ≤ 1)")
    if bad_nodes:
        parts.append(f"pdf_fn is negative or not finite at {bad_nodes} integration points")
    passed = core_passed and not (invalid or mismatch or too_much or bad_nodes)

    result = Chi2Result(kind, core.statistic, p_value, a, passed, "; ".join(parts),
                        dof=max(core.dof, 0), n=n, cells=core.cells, pooled=core.pooled,
                        rejected=rejected, outside=outside, invalid=invalid,
                        pdf_mismatch=mismatch, integral=integral,
                        observed=observed.reshape(res0, res1), expected=expected,
                        extent=(lo0, hi0, lo1, hi1), labels=tuple(labels))
    if plot_path is not None and not passed:
        plot_chi2(result, plot_path)
        result.plot_path = str(plot_path)
        result.message += f" (picture: {plot_path})"
    return result


def chi2_sphere(sample_fn, pdf_fn, n: int = 1_000_000, res=(32, 64), seed=0,
                alpha: float = 0.01, m: int = 1, *, z_range=(-1.0, 1.0), quad=(4, 4),
                u_dim: int = 2, batch: int = 1_000_000, pdf_rtol: float = 1e-4,
                integral_tol: float = 1e-3, min_expected: float = 5.0,
                plot_path=None) -> Chi2Result:
    """χ² goodness of fit of a direction sampler against the density it claims.

    sample_fn(u): u (u_dim, k) uniform in [0, 1) from a generator seeded with `seed`; returns
      directions (3, k), or (directions (3, k), pdf (k,)). With a pdf, two more checks run:
      it must equal pdf_fn at every sample (relative tolerance `pdf_rtol`), and pdf = 0 marks a
      rejected sample (the sampler gave up).
    pdf_fn(w): w (3, k) float32 unit vectors -> (k,) density per steradian.
    res: (cells in cos θ, cells in φ). Cells are equal steps in z = cos θ over `z_range` and
      in φ over [0, 2π): equal steps in z are equal solid angles (dω = dz dφ).

    Expected count of a cell = n ∫_cell pdf_fn dω, by a composite Gauss–Legendre rule with
    quad = (pieces per cell and axis, points per piece). The probability the pdf leaves outside
    the grid (1 − ∫ pdf_fn) is one more cell, which holds rejected samples and samples outside
    `z_range`; if the integral is 1 (within `integral_tol`) that cell is empty and any
    rejection fails the test. Cells with expected count < `min_expected` are pooled; dof =
    cells after pooling − 1; the test passes when p ≥ sidak(alpha, m) and no sample is invalid
    (NaN, negative pdf, not unit length) or mismatched. A sample in a cell where pdf_fn
    integrates to 0 fails the test outright, unless that cell touches one with mass: there the
    0 may be a sliver of the support that no quadrature node hit, so such cells are pooled.
    On failure a picture of observed versus expected counts is written to `plot_path`, if given.

    Returns a `Chi2Result`. Typical use, one test of a family of m:
        r = chi2_sphere(cosine_hemisphere, cosine_hemisphere_pdf, seed=1, alpha=0.01, m=m)
        assert r.passed, r.message
    """
    def to_coords(w):
        w = np.asarray(w, dtype=np.float64)
        return w[2], np.mod(np.arctan2(w[1], w[0]), 2.0 * np.pi)

    def from_coords(z, phi):
        r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        return np.stack([r * np.cos(phi), r * np.sin(phi), z]).astype(np.float32)

    lo, hi = (float(v) for v in z_range)
    if not -1.0 <= lo < hi <= 1.0:
        raise ValueError(f"z_range must satisfy -1 ≤ lo < hi ≤ 1, got {z_range}")
    return _chi2_histogram("chi-square (sphere)", sample_fn, pdf_fn, n=n, res=res, seed=seed,
                           alpha=alpha, m=m, dim=3, ranges=((lo, hi), (0.0, 2.0 * np.pi)),
                           labels=("cos θ", "φ"), to_coords=to_coords, from_coords=from_coords,
                           unit=True, wrap1=True, quad=quad, u_dim=u_dim, batch=batch, pdf_rtol=pdf_rtol,
                           integral_tol=integral_tol, min_expected=min_expected,
                           plot_path=plot_path)


def chi2_planar(sample_fn, pdf_fn, domain=((0.0, 1.0), (0.0, 1.0)), n: int = 1_000_000,
                res=(32, 32), seed=0, alpha: float = 0.01, m: int = 1, *, quad=(4, 4),
                u_dim: int = 2, batch: int = 1_000_000, pdf_rtol: float = 1e-4,
                integral_tol: float = 1e-3, min_expected: float = 5.0,
                plot_path=None) -> Chi2Result:
    """χ² goodness of fit of a point sampler in the plane against the density it claims.

    sample_fn(u): u (u_dim, k) uniform in [0, 1); returns points (2, k), or (points (2, k),
      pdf (k,)) — a pdf is checked against pdf_fn, and pdf = 0 marks a rejected sample.
    pdf_fn(p): p (2, k) float32 -> (k,) density per unit area.
    domain: ((x0, x1), (y0, y1)), the rectangle cut into res = (nx, ny) equal cells.

    Everything else as in `chi2_sphere`. For a sampler on a surface in 3-D (a triangle, a
    rectangle) map its points to 2-D coordinates in the surface's plane with an isometry, so
    that areas, and hence densities per unit area, are unchanged. For a pdf with a sharp edge
    inside a cell (the rim of a disk) use more pieces per cell, e.g. quad=(16, 2).
    """
    (x0, x1), (y0, y1) = ((float(lo), float(hi)) for lo, hi in domain)
    if not (x0 < x1 and y0 < y1):
        raise ValueError(f"domain must be ((x0, x1), (y0, y1)) with x0 < x1 and y0 < y1, got {domain}")

    def to_coords(p):
        return p[0], p[1]

    def from_coords(x, y):
        return np.stack([x, y]).astype(np.float32)

    return _chi2_histogram("chi-square (planar)", sample_fn, pdf_fn, n=n, res=res, seed=seed,
                           alpha=alpha, m=m, dim=2, ranges=((x0, x1), (y0, y1)),
                           labels=("x", "y"), to_coords=to_coords, from_coords=from_coords,
                           unit=False, wrap1=False, quad=quad, u_dim=u_dim, batch=batch, pdf_rtol=pdf_rtol,
                           integral_tol=integral_tol, min_expected=min_expected,
                           plot_path=plot_path)


def plot_chi2(result: Chi2Result, path) -> Path:
    """Write a PNG: observed counts, expected counts and the residual (o − e)/√e side by side.

    Rows of the pictures are the first coordinate (cos θ, or y for planar tests, upward), so a
    sampler's mistake shows as a region where the observed picture differs from the expected
    one and the residual is far from 0 (|residual| > 3 is rare under a correct sampler).
    """
    from matplotlib.figure import Figure

    if result.observed is None or result.expected is None:
        raise ValueError("this result has no per-cell counts to draw")
    obs = np.asarray(result.observed, dtype=np.float64)
    exp = np.asarray(result.expected, dtype=np.float64)
    lo0, hi0, lo1, hi1 = result.extent
    spherical = result.labels[0] == "cos θ"
    if spherical:
        # rows cos θ, columns φ
        images, extent, xlabel, ylabel = (obs, exp), (lo1, hi1, lo0, hi0), result.labels[1], result.labels[0]
    else:
        # x to the right, y upward
        images, extent, xlabel, ylabel = (obs.T, exp.T), (lo0, hi0, lo1, hi1), result.labels[0], result.labels[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        resid = np.where(images[1] > 0, (images[0] - images[1]) / np.sqrt(images[1]), 0.0)
    vmax = max(float(images[0].max()), float(images[1].max()), 1.0)
    rmax = max(float(np.abs(resid).max()), 3.0)

    fig = Figure(figsize=(15, 4.5))
    axes = fig.subplots(1, 3)
    panels = ((images[0], "observed", "viridis", 0.0, vmax),
              (images[1], "expected", "viridis", 0.0, vmax),
              (resid, "(observed − expected) / √expected", "RdBu_r", -rmax, rmax))
    for ax, (img, title, cmap, lo, hi) in zip(axes, panels):
        im = ax.imshow(img, origin="lower", extent=extent, aspect="auto", cmap=cmap, vmin=lo, vmax=hi,
                       interpolation="nearest")
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        fig.colorbar(im, ax=ax)
    fig.suptitle(f"{result.test}: p = {result.p_value:.3g}, α = {result.alpha:.3g}", fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    return path

"""Comparing two renders: `renderer compare A.exr B.exr`, and `assert_images_agree` for tests.

Prints RMSE, relMSE, SSIM and the edge-masked RMSE of A against B (B is the reference), and,
when both files carry a `variance` layer, the verdict of the statistical image test
(`renderer.verify.metrics.image_z_test`). Writes three pictures with a diverging colour map (blue: A is
darker, white: equal, red: A is brighter): the difference A − B, the relative difference
(A − B) / (|B| + 0.01), and the per-pixel z map, all computed on luminance.

Exit status: 0 the images agree, 1 they differ, 2 bad input (a missing or unreadable file,
different sizes, or neither variance layers nor a --threshold to judge by).
"""
from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import numpy as np

from .verify import metrics
from .imageio import ImageError, read_exr, write_png

__all__ = ["diverging", "write_comparison_images", "compare_images", "assert_images_agree",
           "add_subparsers"]

#: the colour at -1, 0 and +1 of the diverging map (a blue-white-red ramp)
_COLD = np.array([0.230, 0.299, 0.754])
_WHITE = np.array([0.865, 0.865, 0.865])
_HOT = np.array([0.706, 0.016, 0.150])
#: |z| at which the z map saturates
Z_LIMIT = 5.0
#: the difference maps saturate at this quantile of their absolute values
DIFF_QUANTILE = 0.995


def diverging(values: np.ndarray, limit: float) -> np.ndarray:
    """Map (H, W) values in [-limit, limit] to 8-bit RGB, blue (negative) - white - red."""
    t = np.clip(np.nan_to_num(np.asarray(values, np.float64)) / max(float(limit), 1e-30), -1, 1)
    t = t[..., None]
    rgb = np.where(t < 0, _WHITE + (_COLD - _WHITE) * (-t), _WHITE + (_HOT - _WHITE) * t)
    return np.round(rgb * 255).astype(np.uint8)


def _limit(values: np.ndarray) -> float:
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0:
        return 1.0
    q = float(np.quantile(finite, DIFF_QUANTILE))
    return q if q > 0 else float(finite.max()) or 1.0


def write_comparison_images(a, b, out_dir, stem: str, z_pixel=None, ours_and_reference=False
                            ) -> dict[str, Path]:
    """Write STEM-diff.png, STEM-reldiff.png (and STEM-zmap.png when z_pixel is given).

    With `ours_and_reference`, also STEM-ours.png and STEM-reference.png (sRGB). Returns
    {kind: path}. The difference maps saturate at the 99.5th percentile of their magnitude.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ya, yb = metrics.luminance(a), metrics.luminance(b)
    diff = ya - yb
    rel = diff / (np.abs(yb) + metrics.RELMSE_EPSILON)
    paths = {"diff": out_dir / f"{stem}-diff.png", "reldiff": out_dir / f"{stem}-reldiff.png"}
    write_png(paths["diff"], diverging(diff, _limit(diff)))
    write_png(paths["reldiff"], diverging(rel, _limit(rel)))
    if z_pixel is not None:
        paths["zmap"] = out_dir / f"{stem}-zmap.png"
        write_png(paths["zmap"], diverging(z_pixel, Z_LIMIT))
    if ours_and_reference:
        paths["ours"] = out_dir / f"{stem}-ours.png"
        paths["reference"] = out_dir / f"{stem}-reference.png"
        write_png(paths["ours"], np.asarray(a, np.float32)[..., :3])
        write_png(paths["reference"], np.asarray(b, np.float32)[..., :3])
    return paths


def compare_images(a, var_a, b, var_b, alpha: float = 0.01, threshold: float | None = None,
                   method: str = "binomial", sum_var_b=None, sum_var_a=None, terms_a=None,
                   terms_b=None, filter_radius: float = 0.5):
    """Metrics of `a` against the reference `b` and the verdict (the last five arguments go to
    `image_z_test`).

    Returns (agree: bool | None, lines: list[str], test: ImageTestResult | None). agree is None
    when there is nothing to judge by (no variance on one side and no threshold).
    """
    a = np.asarray(a, np.float32)[..., :3]
    b = np.asarray(b, np.float32)[..., :3]
    if a.shape != b.shape:
        raise ValueError(f"the images have different sizes: {a.shape[1]}x{a.shape[0]} and "
                         f"{b.shape[1]}x{b.shape[0]}")
    mask = metrics.edge_mask(b)
    err = metrics.rmse(a, b)
    lines = [f"  RMSE          {err:.6g}",
             f"  relMSE        {metrics.relmse(a, b):.6g}  (epsilon {metrics.RELMSE_EPSILON:g})",
             f"  SSIM          {metrics.ssim(a, b):.6g}  (sRGB, data_range 1)",
             f"  masked RMSE   {metrics.rmse_masked(a, b, mask):.6g}  ({int(mask.sum())} edge "
             f"pixels left out)"]
    verdicts = []
    test = None
    if var_a is not None and var_b is not None:
        test = metrics.image_z_test(a, np.asarray(var_a)[..., :3], b, np.asarray(var_b)[..., :3],
                                    alpha=alpha, method=method, sum_var_b=sum_var_b,
                                    sum_var_a=sum_var_a, terms_a=terms_a, terms_b=terms_b,
                                    filter_radius=filter_radius)
        lines.append(f"  {test.message}")
        verdicts.append(test.passed)
    if threshold is not None:
        ok = err <= threshold
        lines.append(f"  RMSE {err:.6g} {'≤' if ok else '>'} threshold {threshold:g}")
        verdicts.append(ok)
    return (all(verdicts) if verdicts else None), lines, test


def _test_name() -> str:
    """The running pytest test, from PYTEST_CURRENT_TEST, as a file-name-safe string."""
    current = os.environ.get("PYTEST_CURRENT_TEST", "")
    name = current.split(" ")[0].split("::")[-1] if current else "comparison"
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "comparison"


def assert_images_agree(ours, ours_var, ref, ref_var, name: str | None = None, out_dir=None,
                        alpha: float = 0.01, request=None, method: str = "binomial",
                        sum_var_ref=None, sum_var_ours=None, terms_ours=None, terms_ref=None,
                        filter_radius: float = 0.5):
    """Assert that `ours` and the reference agree by the statistical image test.

    On failure, writes NAME-ours.png, NAME-reference.png, NAME-diff.png, NAME-reldiff.png and
    NAME-zmap.png into `out_dir` (default: $RENDERER_TEST_OUTPUT or tests/output), attaches
    them to the course report when that is available, and raises AssertionError with the test's
    message and the metrics. NAME defaults to the running test's name. sum_var_ref: the
    reference's image-sum variance per channel when its pixels are correlated (see
    `image_z_test`'s sum_var_b); sum_var_ours the same for `ours` (a particle tracer's
    `stats["image_sum_variance"]`). terms_ours / terms_ref: the float32 terms one render of
    each side adds into a pixel, and filter_radius the films' reconstruction filter radius in
    pixels (see `image_z_test`). Returns the test result.
    """
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", name) if name else _test_name()
    agree, lines, test = compare_images(ours, ours_var, ref, ref_var, alpha=alpha, method=method,
                                        sum_var_b=sum_var_ref, sum_var_a=sum_var_ours,
                                        terms_a=terms_ours, terms_b=terms_ref,
                                        filter_radius=filter_radius)
    if agree is None:
        raise ValueError("assert_images_agree needs the variance of both images")
    if agree:
        return test
    out = Path(out_dir or os.environ.get("RENDERER_TEST_OUTPUT", "tests/output"))
    paths = write_comparison_images(ours, ref, out, name, test.z_pixel, ours_and_reference=True)
    try:
        from .course.report import attach_images

        target = request if request is not None else \
            os.environ.get("PYTEST_CURRENT_TEST", "").split(" ")[0]
        if target:
            attach_images(target, ours=paths["ours"], reference=paths["reference"],
                          diff=paths["diff"], zmap=paths["zmap"], label=name)
    except (ImportError, AttributeError):
        pass
    raise AssertionError(f"{name}: {test.message}\n" + "\n".join(lines[:4]) +
                         f"\n  pictures: {out}/{name}-{{ours,reference,diff,reldiff,zmap}}.png")


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------

def cmd_compare(args) -> int:
    for path in (args.a, args.b):
        if not Path(path).exists():
            print(f"error: {path}: no such file", file=sys.stderr)
            return 2
    try:
        a, var_a = read_exr(args.a)
        b, var_b = read_exr(args.b)
    except ImageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if a.shape != b.shape:
        print(f"error: {args.a} is {a.shape[1]}x{a.shape[0]} but {args.b} is "
              f"{b.shape[1]}x{b.shape[0]}", file=sys.stderr)
        return 2
    if (var_a is None or var_b is None) and args.threshold is None:
        missing = [p for p, v in ((args.a, var_a), (args.b, var_b)) if v is None]
        print(f"error: {', '.join(missing)} has no variance layer (variance.R/G/B), so the "
              "statistical test cannot run; give --threshold RMSE to judge by RMSE",
              file=sys.stderr)
        return 2
    agree, lines, test = compare_images(a, var_a, b, var_b, alpha=args.alpha,
                                        threshold=args.threshold, method=args.method)
    print(f"{args.a} against {args.b} ({a.shape[1]}x{a.shape[0]}):")
    for line in lines:
        print(line)
    stem = f"{Path(args.a).stem}-vs-{Path(args.b).stem}"
    paths = write_comparison_images(a, b, args.out_dir, stem,
                                    None if test is None else test.z_pixel)
    print(f"  pictures: {', '.join(str(p) for p in paths.values())}")
    print("verdict: the images agree" if agree else "verdict: the images DIFFER")
    return 0 if agree else 1


def add_subparsers(sub) -> None:
    """Register `renderer compare`."""
    p = sub.add_parser("compare", help="compare two EXR renders (metrics and statistical test)")
    p.add_argument("a", metavar="A.exr", help="the image to judge")
    p.add_argument("b", metavar="B.exr", help="the reference")
    p.add_argument("--alpha", type=float, default=0.01,
                   help="significance of the image test (default 0.01)")
    p.add_argument("--threshold", type=float, metavar="RMSE",
                   help="also require RMSE <= this (the only check when a variance is missing)")
    p.add_argument("--method", choices=("binomial", "bh"), default="binomial",
                   help="how per-pixel failures are judged: binomial count or Benjamini-Hochberg")
    p.add_argument("--out-dir", default=".", help="where the difference pictures go (default .)")
    p.set_defaults(func=cmd_compare)

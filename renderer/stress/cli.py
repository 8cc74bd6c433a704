"""`renderer stress`: render every stress case, print the table, exit 1 when a judged row fails.

Also prints how often rays leaving a surface hit it again (or leak out of a closed box) against
the scene's size and position, for the renderer's error-bound offsets and two simpler rules.
"""
from __future__ import annotations

import sys
import time


def add_subparsers(sub) -> None:
    p = sub.add_parser("stress", help="the numerical stress suite: closed forms at extreme "
                                      "scales, angles, materials and depths")
    p.add_argument("--fast", action="store_true", help="only the fast subset (the default test run's)")
    p.add_argument("--case", action="append", metavar="TEXT",
                   help="only cases whose name contains TEXT (repeatable)")
    p.add_argument("--family", action="append",
                   help="only this family: scale, geometry, normals, grazing, materials, "
                        "radiance, roulette, media (repeatable)")
    p.add_argument("--spp-factor", type=float, default=1.0,
                   help="multiply every case's samples per pixel (default 1)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--alpha", type=float, default=0.01,
                   help="family-wise significance level of the z-tests (default 0.01)")
    p.add_argument("--no-self-hits", action="store_true",
                   help="skip the self-intersection table")
    p.add_argument("--roulette", action="store_true",
                   help="instead of the cases: compare the Russian roulette rules (variance, time)")
    p.add_argument("--rays", type=int, default=20_000,
                   help="rays per row of the self-intersection table (default 20000)")
    p.set_defaults(func=cmd_stress)


def cmd_stress(args) -> int:
    from . import run, selfhits

    if args.roulette:
        return _roulette(args)
    cases = run.select(args.fast, args.case, args.family)
    if not cases:
        raise ValueError("no stress case matches; `renderer stress` lists them all")
    limit = run.threshold(cases, args.alpha)
    print(f"{len(cases)} cases, {run.judged_rows(cases)} judged rows; a row fails with NaN/Inf "
          f"samples or |z| > {limit:.2f} (α = {args.alpha:g}, Šidák)")
    print(run.HEADER)
    start = time.perf_counter()
    rows = run.run_cases(cases, args.alpha, args.seed, args.spp_factor,
                         echo=lambda row: print(row.line(), flush=True))
    failed = [r for r in rows if r.judged and not r.passed]
    non_finite = sum(r.non_finite for r in rows)
    print(f"{len(rows)} rows in {time.perf_counter() - start:.1f} s: {len(failed)} failed, "
          f"{non_finite} NaN/Inf samples")
    if not args.no_self_hits:
        print()
        print("rays leaving the inside walls of a closed furnace: hits on the same wall, and leaks")
        print(selfhits.HEADER)
        for row in selfhits.table(args.rays):
            print(row.line(), flush=True)
    for r in failed:
        print(f"FAILED {r.case} with {r.integrator}", file=sys.stderr)
    return 1 if failed else 0


def _roulette(args) -> int:
    from . import roulette

    print("Russian roulette rules on the same scenes, seeds and samples (efficiency relative to "
          "the first rule of each scene)")
    print(roulette.HEADER)
    spp = max(1, int(round(64 * args.spp_factor)))
    for row in roulette.compare_rules(spp=spp, seed=args.seed):
        print(row.line(), flush=True)
    return 0

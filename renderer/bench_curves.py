"""Reading the curves of `renderer bench`: where each (integrator, sampler) curve of time
against error reaches a target, how ours compare with Mitsuba's there, and the table, CSV file
and plot of the rows. A row is a dict with the keys `COLUMNS`, one per render of the ladder.
"""
from __future__ import annotations

import csv
import math

import numpy as np

__all__ = ["COLUMNS", "time_to_reach", "crossing_report", "target_table", "contended_rungs",
           "contended_report", "format_table", "write_csv", "plot_bench"]

#: the columns of the table and of the CSV file, in order
COLUMNS = ("curve", "renderer", "integrator", "variant", "sampler", "spp", "time_s",
           "samples_per_s", "rays_per_s", "embree_share", "cores_used", "rmse", "relmse", "ssim",
           "rmse_masked", "efficiency")

#: a rung whose render used less than this fraction of the cores its curve used at a cheaper
#: rung ran beside something else (`contended_rungs`)
CONTENDED = 0.8


def time_to_reach(times, errors, target: float, extrapolate: bool = False,
                  samples=None) -> float | None:
    """The time at which a curve first reaches `target` error, by log-log interpolation.

    times, errors: the curve's points (any order). They are put in the order of `samples` (each
    point's sample count) when given, else of their times. A bench's rungs go by sample count:
    on a loaded machine a cheap rung can take longer than the next one, and ordered by time the
    curve's points would bracket the target between the wrong rungs. Between two points
    log(time) is linear in log(error), which is exact for error = c · time^(-k). Returns None
    when the curve never gets down to `target`, or starts below it (no bracketing points).
    extrapolate: when the curve ends above `target`, continue the line through its last two
    points down to it instead (None if that line does not fall).
    """
    t = np.asarray(times, np.float64)
    e = np.asarray(errors, np.float64)
    order = np.argsort(t if samples is None else np.asarray(samples, np.float64), kind="stable")
    t, e = t[order], e[order]
    if target <= 0 or t.size < 2:
        return None
    for i in range(t.size - 1):
        e0, e1 = e[i], e[i + 1]
        if e0 == target:
            return float(t[i])
        if e0 > target >= e1 and e1 > 0 and t[i] > 0:
            if e1 == target:
                return float(t[i + 1])
            return _log_line(t[i], e0, t[i + 1], e1, target)
    if extrapolate and e[-1] > target and e[-2] > e[-1] > 0 and t[-2] > 0:
        return _log_line(t[-2], e[-2], t[-1], e[-1], target)
    return None


def _log_line(t0, e0, t1, e1, target) -> float:
    """The time where the line through (log t0, log e0), (log t1, log e1) meets log target."""
    s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
    return float(math.exp(math.log(t0) + s * (math.log(t1) - math.log(t0))))


def _curves(rows) -> dict[str, tuple[list, list, list]]:
    """Each curve's (times, RMSEs, sample counts), in the order of the rows; the sample counts
    are None for a curve whose rows do not all give one."""
    out: dict[str, tuple[list, list, list]] = {}
    for r in rows:
        ts, es, ns = out.setdefault(r["curve"], ([], [], []))
        ts.append(r["time_s"])
        es.append(r["rmse"])
        ns.append(r.get("spp"))
    return {c: (ts, es, None if None in ns else ns) for c, (ts, es, ns) in out.items()}


def _comparable(sampler_a, sampler_b) -> bool:
    """Our curve with `sampler_a` is compared with a Mitsuba curve with `sampler_b` when they
    use the same sampler, or ours uses `sobol` and Mitsuba its default (rows without a sampler
    column compare with everything)."""
    if sampler_a is None or sampler_b is None:
        return True
    return sampler_a == sampler_b or (sampler_a == "sobol" and sampler_b == "independent")


def crossing_report(rows, fixed=(0.01,)) -> list[str]:
    """Lines "time to reach RMSE X: ours / Mitsuba" for every comparable pair of (our curve,
    Mitsuba curve) (`_comparable`: the same sampler, or our sobol against Mitsuba's default).

    X is the lowest RMSE both curves reach (within both ranges), and each of `fixed` that both
    reach.
    """
    curves = _curves(rows)
    sampler = {r["curve"]: r.get("sampler") for r in rows}
    ours = [c for c in curves if c.startswith("ours")]
    theirs = [c for c in curves if c.startswith("mitsuba")]
    lines = []
    for a in ours:
        for b in theirs:
            if not _comparable(sampler[a], sampler[b]):
                continue
            ta, ea, na = curves[a]
            tb, eb, nb = curves[b]
            low = max(min(ea), min(eb))
            high = min(max(ea), max(eb))
            targets = ([low] if low < high else []) + [x for x in fixed if low <= x < high]
            if not targets:
                lines.append(f"{a} and {b}: their RMSE ranges do not overlap")
            for x in targets:
                t_a = time_to_reach(ta, ea, x, samples=na)
                t_b = time_to_reach(tb, eb, x, samples=nb)
                if t_a is None or t_b is None:
                    continue
                lines.append(f"time to reach RMSE {x:.4g}: {a} {t_a:.3g} s / {b} {t_b:.3g} s "
                             f"= {t_a / t_b:.3g}x")
    return lines


def target_table(rows, target: float) -> str:
    """The time each curve needs to reach RMSE `target`, ours beside Mitsuba, one line per
    (our integrator, sampler): Mitsuba's columns are its curves with the same sampler (for our
    `sobol`, Mitsuba's default `independent`), and the ratios are ours / theirs.

    A time is interpolated log-log between the two rungs around the target (`time_to_reach`);
    a curve whose ladder ends above the target is extrapolated along its last two rungs, and
    its time (and every ratio with it) is marked "~"; "-" when a curve starts below the target.
    """
    curves = _curves(rows)
    first = {}
    for r in rows:
        first.setdefault(r["curve"], r)
    variants = list(dict.fromkeys(r["variant"] for r in first.values() if r["renderer"] != "ours"))
    reach, guessed = {}, set()
    for c in curves:
        ts, es, ns = curves[c]
        reach[c] = time_to_reach(ts, es, target, samples=ns)
        if reach[c] is None:
            reach[c] = time_to_reach(ts, es, target, extrapolate=True, samples=ns)
            if reach[c] is not None:
                guessed.add(c)

    def cell(c):
        t = reach.get(c)
        return "-" if t is None else ("~" if c in guessed else "") + f"{t:.3g}"

    def ratio(a, b):
        if reach.get(a) is None or reach.get(b) is None:
            return "-"
        return ("~" if {a, b} & guessed else "") + f"{reach[a] / reach[b]:.2f}"

    header = ["integrator", "sampler", "ours s"] + [f"{v} s" for v in variants]
    header += [f"ours/{v}" for v in variants]
    body = []
    for curve, r in first.items():
        if r["renderer"] != "ours":
            continue
        theirs = []
        for v in variants:
            match = [c for c, m in first.items() if m["variant"] == v
                     and m["renderer"] != "ours" and _comparable(r.get("sampler"), m.get("sampler"))]
            theirs.append(match[0] if match else None)
        label = r["sampler"] + (" vs their independent" if r["sampler"] == "sobol" else "")
        body.append([r["integrator"], label, cell(curve)] + [cell(t) for t in theirs]
                    + [ratio(curve, t) for t in theirs])
    widths = [max(len(h), *(len(b[i]) for b in body)) if body else len(h)
              for i, h in enumerate(header)]
    lines = [f"time to reach RMSE {target:g} (seconds, interpolated between rungs; ~: "
             f"extrapolated past the last rung):",
             "  ".join(h.ljust(w) for h, w in zip(header, widths))]
    lines += ["  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in
                        enumerate(zip(b, widths))) for b in body]
    return "\n".join(lines)


def _fmt(value, key: str) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if key in ("samples_per_s", "rays_per_s"):
        return f"{value / 1e6:.3g}M"
    return f"{value:.4g}"


def contended_rungs(rows, fraction: float = CONTENDED) -> list[tuple[dict, float]]:
    """The rows whose render ran on fewer cores than its curve managed at a cheaper rung, each
    with that figure: [(row, best cores_used at or below its spp)].

    cores_used is the process's CPU seconds over the render's wall seconds. A renderer's own
    parallelism (its threads, its serial parts, how many chunks a render splits into) does not
    fall as a curve's sample count grows; when another process takes cores from it, its CPU
    seconds stay and its wall seconds grow, so the ratio falls. A row is flagged when its
    cores_used is below `fraction` of the highest among its curve's rungs of at most its spp.
    The cheapest rung of a curve has nothing to be compared with and is never flagged, nor are
    rows without the figure (NaN: renders in worker processes).
    """
    flagged = []
    for r in rows:
        if math.isnan(_cores(r)):
            continue
        cheaper = [_cores(o) for o in rows if o["curve"] == r["curve"] and o["spp"] <= r["spp"]]
        best = max(c for c in cheaper if not math.isnan(c))     # r itself is among them
        if _cores(r) < fraction * best:
            flagged.append((r, best))
    return flagged


def _cores(row) -> float:
    """A row's cores_used, NaN where it has none (renders in worker processes)."""
    value = row.get("cores_used")
    return math.nan if value is None else float(value)


def contended_report(rows, fraction: float = CONTENDED) -> list[str]:
    """Lines naming the contended rungs (`contended_rungs`), none when there are none: their
    times measure the machine's load as much as the renderer."""
    flagged = contended_rungs(rows, fraction)
    if not flagged:
        return []
    lines = [f"contended rungs (fewer cores than the same curve used at a cheaper rung, below "
             f"{fraction:g} of it: something else took CPU; rerun them before quoting their times):"]
    lines += [f"  {r['curve']} {r['spp']} spp: {r['cores_used']:.2f} cores of {best:.2f}, "
              f"{r['time_s']:.3g} s" for r, best in flagged]
    return lines


def format_table(rows) -> str:
    """A plain-text table of the rows, one line per render, with the columns of `COLUMNS`."""
    header = list(COLUMNS)
    body = [[_fmt(r.get(k), k) for k in header] for r in rows]
    widths = [max(len(h), *(len(line[i]) for line in body)) if body else len(h)
              for i, h in enumerate(header)]
    out = ["  ".join(h.ljust(w) for h, w in zip(header, widths))]
    out += ["  ".join(c.rjust(w) if i >= 4 else c.ljust(w) for i, (c, w) in
                      enumerate(zip(line, widths))) for line in body]
    return "\n".join(out)


def write_csv(rows, path) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(COLUMNS), extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in COLUMNS})


def plot_bench(rows, path, title: str = "", reference_sigma: float | None = None) -> None:
    """Log-log RMSE against wall time, one line per curve, each point labelled with its spp."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
    for name, (ts, es, spps) in _curves(rows).items():
        ax.loglog(ts, es, "o-", label=name)
        for t, e, s in zip(ts, es, spps):
            ax.annotate(str(s), (t, e), textcoords="offset points", xytext=(3, 3), fontsize=7)
    if reference_sigma:
        ax.axhline(reference_sigma, color="grey", ls=":", lw=1, label="reference noise (rms σ)")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("RMSE against the reference")
    ax.set_title(title or "time against error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

#!/usr/bin/env python3
"""SoC/LB against time for anytime solvers, from bench.py results files (issue 13).

  anytime_figure.py RESULTS.jsonl [MORE.jsonl ...] --out FIGURE.png [--markdown TABLE.md]
                    [--maps MAP ...] [--labels LABEL ...] [--times 0.5 1 2 5 10]

Each row's `soc_over_time` stat ("ms:soc;...", written by `lacam --anytime` and `lns2 --refine`)
is a step function: the run's best SoC/LB at every time from its first solution on. Per map and
solver label, the figure shows the median over the rows (one per seed) at each time; a run
without a plan yet counts as infinitely bad, so a median exists only once half the runs have a
plan. Rows whose plan was not validated are left out and counted. Plain solvers without
`soc_over_time` (e.g. `lacam` without --anytime) appear as one point at their runtime.
Needs Debian's python3-matplotlib unless only --markdown is asked for.
"""
import argparse
import json
import math
import statistics
import sys


def load(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            rows += [json.loads(line) for line in f if line.strip()]
    return rows


def curve(row):
    """[(seconds, soc/lb)] of one run, or [] if it has no plan."""
    if not row.get("solved") or not row.get("valid") or not row.get("soc_lb"):
        return []
    lb = row["soc_lb"]
    text = (row.get("stats") or {}).get("soc_over_time")
    if not text:
        return [(row["comp_time_ms"] / 1000.0, row["soc"] / lb)]
    points = [p.split(":") for p in str(text).split(";") if p]
    out = [(int(ms) / 1000.0, int(soc) / lb) for ms, soc in points]
    out[-1] = (out[-1][0], min(out[-1][1], row["soc"] / lb))  # the written plan is the last word
    return out


def value_at(points, t):
    best = math.inf
    for time, ratio in points:
        if time <= t:
            best = min(best, ratio)
    return best


def median_at(curves, t):
    values = sorted(value_at(c, t) for c in curves)
    m = statistics.median(values) if values else math.inf
    return m if math.isfinite(m) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--out", help="figure file (PNG)")
    ap.add_argument("--markdown", help="write a Markdown table of medians at --times")
    ap.add_argument("--maps", nargs="*")
    ap.add_argument("--labels", nargs="*")
    ap.add_argument("--times", nargs="*", type=float, default=[0.5, 1, 2, 5, 10])
    args = ap.parse_args()
    rows = load(args.results)
    maps = args.maps or sorted({r["map"] for r in rows})
    labels = args.labels or sorted({r["label"] for r in rows})
    groups, invalid = {}, 0
    for r in rows:
        if r["map"] not in maps or r["label"] not in labels:
            continue
        if r.get("solved") and not r.get("valid"):
            invalid += 1
            continue
        groups.setdefault((r["map"], r["agents"], r["label"]), []).append(curve(r))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("| map | agents | solver | runs | solved | " +
                    " | ".join(f"SoC/LB @{t:g}s" for t in args.times) + " |\n")
            f.write("|---|---:|---|---:|---:|" + "---:|" * len(args.times) + "\n")
            for (m, n, label), curves in sorted(groups.items()):
                cells = []
                for t in args.times:
                    v = median_at(curves, t)
                    cells.append("—" if v is None else f"{v:.3f}")
                solved = sum(1 for c in curves if c)
                f.write(f"| {m} | {n} | {label} | {len(curves)} | {solved} | " + " | ".join(cells) + " |\n")
    if invalid:
        print(f"warning: {invalid} solved rows without a valid plan were left out", file=sys.stderr)
    if not args.out:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = sorted({(m, n) for (m, n, _l) in groups}, key=lambda k: maps.index(k[0]))
    fig, axes = plt.subplots(1, len(keys), figsize=(5 * len(keys), 4), squeeze=False)
    for ax, (m, n) in zip(axes[0], keys):
        times = [0.05 * 1.1 ** k for k in range(80) if 0.05 * 1.1 ** k <= 10.5]
        for label in labels:
            curves = groups.get((m, n, label))
            if not curves:
                continue
            ys = [median_at(curves, t) for t in times]
            ax.step(times, [math.nan if y is None else y for y in ys], where="post", label=label)
        ax.set_xscale("log")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("median SoC / LB")
        ax.set_title(f"{m}, {n} agents")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()

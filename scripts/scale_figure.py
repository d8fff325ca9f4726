#!/usr/bin/env python3
"""The scaling table and figure of issue 12 from bench.py results (bench/suites/scale.toml).

  scale_figure.py RESULTS.jsonl [MORE.jsonl ...] [--out FIGURE.png] [--markdown TABLE.md]

Per (experiment, map, agents, solver label): runs, solved, validated, median time of the solved
runs (comp_time), median SoC/LB, median peak RSS (MiB) and heuristic bytes per agent (the result's
table_bytes_per_agent). The figure is log-log: median time and peak memory against agents, one
line per map (and label). A run counts as solved only when its plan was validated; an invalid
plan is reported as such. Needs Debian's python3-matplotlib for --out.
"""
import argparse
import statistics
from collections import defaultdict

from anytime_figure import load  # bench.py JSONL rows, one per run


def median(values):
    return statistics.median(values) if values else None


def fmt(value, digits=2):
    if value is None:
        return "—"
    return f"{value:,.{digits}f}" if isinstance(value, float) else f"{value:,}"


def groups(rows):
    out = defaultdict(list)
    for r in rows:
        out[(r["experiment"], r["map"], r["label"], r["agents"])].append(r)
    return out


def summarize(runs):
    ok = [r for r in runs if r.get("solved") and r.get("valid")]
    stats = [r.get("stats") or {} for r in runs]
    return {
        "runs": len(runs),
        "solved": len(ok),
        "invalid": sum(1 for r in runs if r.get("solved") and not r.get("valid")),
        "time": median([r["comp_time_ms"] / 1000.0 for r in ok]),
        "ratio": median([r["soc_over_lb"] for r in ok if r.get("soc_over_lb")]),
        "mib": median([r["peak_mib"] for r in runs if r.get("peak_mib")]),
        "bytes": median([s["table_bytes_per_agent"] for s in stats if "table_bytes_per_agent" in s]),
        "status": ",".join(sorted({r["status"] for r in runs if not (r.get("solved") and r.get("valid"))})),
    }


def markdown(rows):
    lines = ["| experiment | map | solver | agents | solved/runs | median time (s) | median SoC/LB "
             "| median peak MiB | table bytes/agent | other statuses |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for (exp, m, label, n), runs in sorted(groups(rows).items()):
        s = summarize(runs)
        lines.append(f"| {exp} | {m} | {label} | {n:,} | {s['solved']}/{s['runs']} | {fmt(s['time'])} | "
                     f"{fmt(s['ratio'], 3)} | {fmt(s['mib'], 0)} | {fmt(s['bytes'])} | {s['status'] or '—'} |")
    return "\n".join(lines) + "\n"


def figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.2))
    lines = defaultdict(list)
    for (exp, m, label, n), runs in groups(rows).items():
        if exp.startswith("scaling"):
            lines[(m, label)].append((n, summarize(runs)))
    for (m, label), points in sorted(lines.items()):
        points.sort()
        solved = [(n, s) for n, s in points if s["time"] is not None]
        ax_t.plot([n for n, _ in solved], [s["time"] for _, s in solved], marker="o", label=m)
        ax_m.plot([n for n, _ in points], [s["mib"] for _, s in points], marker="o", label=m)
    for ax, title in ((ax_t, "median time of solved runs (s)"), (ax_m, "median peak RSS (MiB)")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("agents")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("LaCAM (L=6), Vmax 2, Trot 2, forbid: time and memory against agents")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", nargs="+")
    p.add_argument("--out")
    p.add_argument("--markdown")
    a = p.parse_args()
    rows = load(a.results)
    table = markdown(rows)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(table)
    else:
        print(table, end="")
    if a.out:
        figure(rows, a.out)


if __name__ == "__main__":
    main()

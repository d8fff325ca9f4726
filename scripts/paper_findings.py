#!/usr/bin/env python3
"""The paper's findings, checked one by one against results files (Markdown on stdout).

  paper_findings.py [--paper P.jsonl] [--heatmap H.jsonl] [--ablation A.jsonl]

Defaults: docs/data/{paper,heatmap,ablation}.jsonl. Each section prints the numbers that
docs/results.md quotes beside the paper's claim: success per solver, the largest agent count each
solver still solves (>= half of the seeds), the warehouse-20-40-10-2-1 anomaly, horizon L, paired
SoC/LB, the ablation, Vmax/Trot and the follower rule. Only the paper's model (Vmax=Trot=2,
follower forbid) counts for the first five.
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mawpf_bench.results import read_latest  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LACAM = ["LaCAM L=5", "LaCAM L=6", "LaCAM L=7"]
PIBT = ["PIBT L=5", "PIBT L=6", "PIBT L=7"]


def solved(r):
    return r.get("status") == "solved"


def rate(rows):
    return sum(map(solved, rows)) / len(rows) if rows else float("nan")


def by(rows, *keys):
    out = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return out


def ordered(rows, key):
    first = {}
    for r in rows:
        first.setdefault(r[key], r.get("index", 0))
        first[r[key]] = min(first[r[key]], r.get("index", 0))
    return sorted(first, key=first.get)


def median_ms(rows):
    t = [r["comp_time_ms"] for r in rows if solved(r)]
    return f"{statistics.median(t):.0f}" if t else "–"


def success_overview(rows, labels, maps):
    print("### Success rate per solver (all maps and counts)\n")
    print("| solver | solved | success | maps where it is best (ties count) |")
    print("|---|---:|---:|---:|")
    cells = by(rows, "map", "label")
    for lb in labels:
        mine = [r for r in rows if r["label"] == lb]
        best = sum(1 for m in maps if rate(cells.get((m, lb), [])) >= max(rate(cells.get((m, x), [])) for x in labels))
        print(f"| {lb} | {sum(map(solved, mine))}/{len(mine)} | {rate(mine):.3f} | {best}/{len(maps)} |")
    print()


def largest_solved_count(rows, labels, maps):
    print("### Largest agent count solved in at least half of the seeds\n")
    print("| map | " + " | ".join(labels) + " |")
    print("|---|" + "---:|" * len(labels))
    cells = by(rows, "map", "label", "agents")
    for m in maps:
        counts = sorted({r["agents"] for r in rows if r["map"] == m})
        out = []
        for lb in labels:
            ok = [n for n in counts if rate(cells.get((m, lb, n), [])) >= 0.5]
            out.append(str(max(ok)) if ok else f"<{counts[0]}")
        print(f"| {m} | " + " | ".join(out) + " |")
    print()


def anomaly(rows, labels):
    print("### warehouse-20-40-10-2-1 (width-one aisles) vs warehouse-20-40-10-2-2\n")
    print("| map | agents | " + " | ".join(labels) + " |")
    print("|---|---:|" + "---:|" * len(labels))
    cells = by(rows, "map", "agents", "label")
    for m in ("warehouse-20-40-10-2-1", "warehouse-20-40-10-2-2"):
        for n in sorted({r["agents"] for r in rows if r["map"] == m}):
            vals = [cells.get((m, n, lb), []) for lb in labels]
            print(f"| {m} | {n} | " + " | ".join(f"{sum(map(solved, v))}/{len(v)}" for v in vals) + " |")
    print()


def horizon(rows, maps):
    print("### Horizon L: success summed over a map's counts (L=5 / 6 / 7)\n")
    print("| map | PIBT | LaCAM | LaCAM median ms, instances all three solved |")
    print("|---|---|---|---|")
    cells = by(rows, "map", "label")
    inst = by(rows, "map", "agents", "seed")
    wins = {"PIBT": [0, 0], "LaCAM": [0, 0]}
    for m in maps:
        parts = []
        for fam, labels in (("PIBT", PIBT), ("LaCAM", LACAM)):
            s = [sum(map(solved, cells.get((m, lb), []))) for lb in labels]
            wins[fam][0] += s[1] > s[0]
            wins[fam][1] += s[2] > s[0]
            parts.append(" / ".join(map(str, s)))
        common = [g for (mm, _, _), g in inst.items() if mm == m
                  and all(any(r["label"] == lb and solved(r) for r in g) for lb in LACAM)]
        times = [median_ms([r for g in common for r in g if r["label"] == lb]) for lb in LACAM]
        print(f"| {m} | {parts[0]} | {parts[1]} | {' / '.join(times)} |")
    for fam, (w6, w7) in wins.items():
        print(f"\n{fam}: L=6 solves more than L=5 on {w6}/{len(maps)} maps, L=7 more than L=5 on {w7}/{len(maps)}.")
    print()


def paired_quality(rows, labels):
    print("### SoC/LB on instances both solved (median of each; number of instances)\n")
    print("| | " + " | ".join(labels[2:]) + " |")
    print("|---|" + "---|" * (len(labels) - 2))
    inst = by(rows, "map", "agents", "seed")
    for base in labels[:2]:
        out = []
        for other in labels[2:]:
            pairs = []
            for g in inst.values():
                a = [r for r in g if r["label"] == base and solved(r)]
                b = [r for r in g if r["label"] == other and solved(r)]
                if a and b:
                    pairs.append((a[0]["soc_over_lb"], b[0]["soc_over_lb"]))
            out.append(f"{statistics.median(p[0] for p in pairs):.2f} vs {statistics.median(p[1] for p in pairs):.2f}"
                       f" ({len(pairs)})" if pairs else "–")
        print(f"| {base} | " + " | ".join(out) + " |")
    print()


def ablation(rows):
    print("### Ablation: runtime and SoC/LB relative to All (median over the solved runs of each map)\n")
    print("| map | variant | solved | median runtime / All | mean SoC/LB (All) |")
    print("|---|---|---:|---:|---:|")
    for m in ordered(rows, "map"):
        mine = [r for r in rows if r["map"] == m]
        ref = by([r for r in mine if r["label"] == "All" and solved(r)], "agents", "seed")
        for lb in ordered(mine, "label"):
            ratios, soc, ref_soc = [], [], []
            for r in mine:
                key = (r["agents"], r["seed"])
                if r["label"] == lb and solved(r) and key in ref:
                    ratios.append(r["comp_time_ms"] / max(ref[key][0]["comp_time_ms"], 1e-9))
                    soc.append(r["soc_over_lb"])
                    ref_soc.append(ref[key][0]["soc_over_lb"])
            n = [r for r in mine if r["label"] == lb]
            if not ratios:
                print(f"| {m} | {lb} | {sum(map(solved, n))}/{len(n)} | – | – |")
                continue
            print(f"| {m} | {lb} | {sum(map(solved, n))}/{len(n)} | {statistics.median(ratios):.2f} | "
                  f"{statistics.fmean(soc):.3f} ({statistics.fmean(ref_soc):.3f}) |")
    print()


def model_effects(rows):
    rows = [r for r in rows if r["label"] == "LaCAM L=6"]
    print("### Vmax / Trot / follower (LaCAM L=6)\n")
    print("| map | agents | follower | success by Trot 1/2/3/4 | SoC/LB by Trot | median ms by Vmax 1/2/3/4 |")
    print("|---|---:|---|---|---|---|")
    for (m, n, f), g in by(rows, "map", "agents", "follower").items():
        trot = by(g, "trot")
        vmax = by(g, "vmax")
        succ = " / ".join(f"{rate(trot[t]):.2f}" for t in sorted(trot))
        soc = " / ".join(f"{statistics.fmean(r['soc_over_lb'] for r in trot[t] if solved(r)):.2f}"
                         if any(map(solved, trot[t])) else "–" for t in sorted(trot))
        ms = " / ".join(median_ms(vmax[v]) for v in sorted(vmax))
        print(f"| {m} | {n} | {f} | {succ} | {soc} | {ms} |")
    print("\n| map | agents | solved, follower forbid (all models) | solved, follower allow |")
    print("|---|---:|---:|---:|")
    for (m, n), g in by(rows, "map", "agents").items():
        f = [r for r in g if r["follower"] == "forbid"]
        a = [r for r in g if r["follower"] == "allow"]
        print(f"| {m} | {n} | {sum(map(solved, f))}/{len(f)} | {sum(map(solved, a))}/{len(a)} |")
    print()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    data = os.path.join(ROOT, "docs", "data")
    p.add_argument("--paper", default=os.path.join(data, "paper.jsonl"))
    p.add_argument("--heatmap", default=os.path.join(data, "heatmap.jsonl"))
    p.add_argument("--ablation", default=os.path.join(data, "ablation.jsonl"))
    args = p.parse_args(argv)
    paper = [r for r in read_latest([args.paper])
             if (r.get("vmax"), r.get("trot"), r.get("follower")) == (2, 2, "forbid")]
    labels, maps = ordered(paper, "label"), ordered(paper, "map")
    if not paper:
        print(f"paper_findings: {args.paper}: no runs with Vmax=Trot=2, follower forbid", file=sys.stderr)
        return 1
    success_overview(paper, labels, maps)
    largest_solved_count(paper, labels, maps)
    anomaly(paper, labels)
    horizon(paper, maps)
    paired_quality(paper, labels)
    for path, section in ((args.ablation, ablation), (args.heatmap, model_effects)):
        if os.path.exists(path):
            section(read_latest([path]))
        else:
            print(f"_{path}: no such file_\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

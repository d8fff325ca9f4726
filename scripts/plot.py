#!/usr/bin/env python3
"""Figures and Markdown tables of the mawpf paper's evaluation, from results files alone.

  plot.py RESULTS.jsonl [MORE.jsonl ...] --out DIR [--suite SUITE.toml ...]
          [--heatmap-label LABEL] [--ablation-labels A B C] [--table TITLE LABEL LABEL ...]
          [--labels L ...] [--model VMAX,TROT,FOLLOWER | --all-models]

Writes into DIR (docs/benchmarking.md has the details):
  per_map_grid.png         success rate / median runtime / mean SoC/LB vs agents, every map
  per_map/MAP.png          the same, one map per file
  cactus.png               solved instances vs runtime, all maps together
  heatmap_MAP_FOLLOWER_nN.png   Vmax x Trot: success, runtime, SoC/LB (one solver label)
  ablation.png             runtime and SoC/LB vs agents per ablation variant
  results.md               Markdown: summary table, the two paper tables, ablation, figures
Needs Debian's python3-matplotlib (not pip); --markdown-only writes results.md without it.
"""
import argparse
import collections
import math
import os
import statistics
import sys
import tomllib


def _reexec_with_system_python():
    """matplotlib comes from Debian's python3-matplotlib, which only /usr/bin/python3 sees. When
    this script runs under another python3 (a pyenv shim, a venv), run it again under the system
    one instead of failing."""
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    system = "/usr/bin/python3"
    if (os.environ.get("MAWPF_PLOT_REEXEC") or "--markdown-only" in sys.argv or not os.path.exists(system)
            or os.path.realpath(sys.executable) == os.path.realpath(system)):
        return
    os.environ["MAWPF_PLOT_REEXEC"] = "1"
    os.execv(system, [system, os.path.abspath(__file__)] + sys.argv[1:])


if __name__ == "__main__":
    _reexec_with_system_python()

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mawpf_bench.results import is_failure, read_latest  # noqa: E402

DEFAULT_HEATMAP_LABEL = "LaCAM L=6"
DEFAULT_ABLATION = ["All", "-Division sort", "-Pruning"]
DEFAULT_TABLES = [
    {"title": "Success rate: classic vs multi-step PIBT",
     "labels": ["PIBT (classic)", "Multi-step PIBT (L=6)"]},
    {"title": "Success rate: macro-successor vs rolling horizon (LaCAM, L=6)",
     "labels": ["Macro-successor", "Rolling horizon"]},
]
METRICS = [("success", "success rate"), ("runtime", "median runtime of solved [s]"),
           ("quality", "mean SoC/LB of solved")]


# ------------------------------------------------------------------------------------------
# aggregation (no matplotlib needed)

def aggregate(rows):
    """success rate, median comp_time (s) and mean SoC/LB of the solved rows, counts."""
    solved = [r for r in rows if r.get("status") == "solved"]
    times = [r["comp_time_ms"] / 1000.0 for r in solved if isinstance(r.get("comp_time_ms"), (int, float))]
    ratios = [r["soc_over_lb"] for r in solved if isinstance(r.get("soc_over_lb"), (int, float))]
    mem = [r["peak_mib"] for r in rows if isinstance(r.get("peak_mib"), (int, float))]
    nan = float("nan")
    return {
        "runs": len(rows), "solved": len(solved),
        "success": len(solved) / len(rows) if rows else nan,
        "runtime": statistics.median(times) if times else nan,
        "quality": statistics.fmean(ratios) if ratios else nan,
        "peak_mib": statistics.median(mem) if mem else nan,
        "failures": sum(is_failure(r) for r in rows),
    }


def group(rows, *keys):
    out = collections.OrderedDict()
    for r in rows:
        out.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return out


def suite_order(rows, key):
    """Values of row[key] in suite order (smallest run index, then first appearance in the file),
    not completion order."""
    first, seen = {}, {}
    for k, r in enumerate(rows):
        v = r.get(key)
        idx = r.get("index") if isinstance(r.get("index"), int) else 1 << 30
        first[v] = min(first.get(v, idx), idx)
        seen.setdefault(v, k)
    return sorted(first, key=lambda v: (first[v], seen[v]))


def label_order(rows):
    return suite_order(rows, "label")


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def heatmap_rows(rows, label):
    """Rows of one label in the (map, follower, agents) groups that have at least two (vmax, trot)
    combinations (a sweep); other groups (e.g. the default model only) are no heatmap."""
    out = []
    for rs in group([r for r in rows if r.get("label") == label], "map", "follower", "agents").values():
        if len({(r.get("vmax"), r.get("trot")) for r in rs}) >= 2:
            out.extend(rs)
    return out


def label_rows(rows, labels):
    s = set(labels)
    return [r for r in rows if r.get("label") in s]


# ------------------------------------------------------------------------------------------
# Markdown

def md_summary(rows, labels):
    """map x agents rows, one column per label: success, median runtime, mean SoC/LB."""
    if not rows:
        return "_no runs_\n"
    out = ["| map | agents | " + " | ".join(labels) + " |", "|---|---:|" + "---|" * len(labels)]
    by = group(rows, "map", "agents", "label")
    maps = suite_order(rows, "map")
    for m in maps:
        counts = sorted({r["agents"] for r in rows if r["map"] == m})
        for n in counts:
            cells = []
            for lb in labels:
                rs = by.get((m, n, lb))
                if not rs:
                    cells.append("")
                    continue
                a = aggregate(rs)
                cells.append(f"{a['solved']}/{a['runs']} · {fmt(a['runtime'] * 1000, '.0f')} ms · "
                             f"{fmt(a['quality'], '.3f')}")
            out.append(f"| {m} | {n} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n\nCells: solved/runs · median runtime (comp_time) of solved runs · " \
                            "mean SoC/LB of solved runs.\n"


def md_success_table(rows, labels):
    """One Markdown table per map: a line per label, a column per agent count, success rates."""
    parts = []
    for m in suite_order(rows, "map"):
        rs_map = [r for r in rows if r["map"] == m]
        counts = sorted({r["agents"] for r in rs_map})
        by = group(rs_map, "label", "agents")
        head = "| | " + " | ".join(f"\\|A\\|={n}" if k == 0 else str(n) for k, n in enumerate(counts)) + " |"
        lines = [f"_{m}_", "", head, "|---|" + "---:|" * len(counts)]
        sizes = set()
        for lb in labels:
            cells = []
            for n in counts:
                g = by.get((lb, n))
                if g:
                    sizes.add(len(g))
                    cells.append(fmt(aggregate(g)["success"], ".2f"))
                else:
                    cells.append("–")
            lines.append(f"| {lb} | " + " | ".join(cells) + " |")
        lines.append("")
        lines.append("Runs per cell: " + ", ".join(str(s) for s in sorted(sizes)) + ".")
        parts.append("\n".join(lines))
    return "\n\n".join(parts) + "\n"


def md_ablation(rows, labels):
    out = ["| map | agents | variant | solved | median runtime [ms] | mean SoC/LB |", "|---|---:|---|---:|---:|---:|"]
    by = group(rows, "map", "agents", "label")
    for m in suite_order(rows, "map"):
        for n in sorted({r["agents"] for r in rows if r["map"] == m}):
            for lb in labels:
                g = by.get((m, n, lb))
                if g:
                    a = aggregate(g)
                    out.append(f"| {m} | {n} | {lb} | {a['solved']}/{a['runs']} | "
                               f"{fmt(a['runtime'] * 1000, '.1f')} | {fmt(a['quality'], '.3f')} |")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------------------------------
# figures

class Figures:
    def __init__(self, out, labels_all):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        self.plt = plt
        self.out = out
        cmap = plt.get_cmap("tab10")
        self.color = {lb: cmap(k % 10) for k, lb in enumerate(labels_all)}
        self.markers = "os^vD<>ph*"
        self.written = []

    def save(self, fig, name):
        path = os.path.join(self.out, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        fig.savefig(path, dpi=120, bbox_inches="tight")
        self.plt.close(fig)
        self.written.append(name)
        return name

    def _style(self, lb, k):
        return dict(color=self.color.get(lb), marker=self.markers[k % len(self.markers)], markersize=4,
                    linewidth=1.4, label=lb)

    def _metric_axes(self, axes, rows, labels, title=None, ylabels=True):
        by = group(rows, "label", "agents")
        counts = sorted({r["agents"] for r in rows})
        for k, lb in enumerate(labels):
            xs = [n for n in counts if (lb, n) in by]
            if not xs:
                continue
            aggs = [aggregate(by[(lb, n)]) for n in xs]
            for ax, (key, _) in zip(axes, METRICS):
                ys = [a[key] for a in aggs]
                if all(math.isnan(y) for y in ys):
                    continue
                ax.plot(xs, ys, **self._style(lb, k))
        for ax, (key, name) in zip(axes, METRICS):
            ax.grid(True, alpha=0.3)
            if ylabels:
                ax.set_ylabel(name, fontsize=8)
            if key == "success":
                ax.set_ylim(-0.05, 1.05)
            if key == "runtime" and ax.lines:
                ax.set_yscale("log")
            ax.tick_params(which="both", labelsize=7)
            if counts:
                ax.set_xticks(counts)
        if title:
            axes[0].set_title(title, fontsize=9)
        axes[-1].set_xlabel("agents", fontsize=8)

    def per_map(self, rows, labels):
        maps = suite_order(rows, "map")
        names = []
        for m in maps:
            rs = [r for r in rows if r["map"] == m]
            fig, axes = self.plt.subplots(3, 1, figsize=(3.6, 7.2), sharex=True)
            self._metric_axes(axes, rs, labels, title=m)
            handles, lbs = axes[0].get_legend_handles_labels()
            if handles:
                fig.legend(handles, lbs, loc="lower center", ncol=2, fontsize=7, bbox_to_anchor=(0.5, -0.06))
            names.append(self.save(fig, f"per_map/{m}.png"))
        if not maps:
            return None
        ncols = min(6, len(maps))
        nblocks = math.ceil(len(maps) / ncols)
        fig, axes = self.plt.subplots(3 * nblocks, ncols, figsize=(2.6 * ncols, 6.0 * nblocks), squeeze=False)
        for k, m in enumerate(maps):
            b, c = divmod(k, ncols)
            col = [axes[3 * b + i][c] for i in range(3)]
            self._metric_axes(col, [r for r in rows if r["map"] == m], labels, title=m, ylabels=(c == 0))
        for k in range(len(maps), nblocks * ncols):
            b, c = divmod(k, ncols)
            for i in range(3):
                axes[3 * b + i][c].set_visible(False)
        handles = [self.plt.Line2D([], [], **self._style(lb, k)) for k, lb in enumerate(labels)]
        fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 8), fontsize=9,
                   bbox_to_anchor=(0.5, -0.02))
        fig.tight_layout(rect=(0, 0.04, 1, 1))
        return self.save(fig, "per_map_grid.png")

    def cactus(self, rows, labels):
        fig, ax = self.plt.subplots(figsize=(5.5, 4))
        total = max((len([r for r in rows if r.get("label") == lb]) for lb in labels), default=0)
        for k, lb in enumerate(labels):
            times = sorted(r["comp_time_ms"] / 1000.0 for r in rows
                           if r.get("label") == lb and r.get("status") == "solved"
                           and isinstance(r.get("comp_time_ms"), (int, float)))
            if not times:
                continue
            times = [max(t, 1e-4) for t in times]
            style = self._style(lb, k)
            style.update(marker=None)
            ax.step(times, range(1, len(times) + 1), where="post", **style)
        ax.set_xscale("log")
        ax.set_xlabel("runtime [s]")
        ax.set_ylabel(f"instances solved (of {total} per solver)")
        ax.grid(True, alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=8, loc="upper left")
        ax.set_ylim(bottom=0)
        ax.set_title(f"all maps together ({len(suite_order(rows, 'map'))})", fontsize=9)
        return self.save(fig, "cactus.png")

    def heatmaps(self, rows, label):
        """One figure per (map, follower, agents) with at least two (vmax, trot) cells."""
        names = []
        for (m, follower, n), rs in group(heatmap_rows(rows, label), "map", "follower", "agents").items():
            vmaxs = sorted({r["vmax"] for r in rs})
            trots = sorted({r["trot"] for r in rs})
            by = group(rs, "trot", "vmax")
            fig, axes = self.plt.subplots(1, 3, figsize=(12, 3.6))
            for ax, (key, name) in zip(axes, METRICS):
                grid = [[aggregate(by[(t, v)])[key] if (t, v) in by else float("nan") for v in vmaxs]
                        for t in trots]
                cmap = "viridis" if key == "success" else "viridis_r"
                kw = dict(vmin=0, vmax=1) if key == "success" else {}
                im = ax.imshow(grid, origin="lower", cmap=cmap, aspect="auto", **kw)
                ax.set_xticks(range(len(vmaxs)), [str(v) for v in vmaxs])
                ax.set_yticks(range(len(trots)), [str(t) for t in trots])
                ax.set_xlabel("Vmax")
                ax.set_ylabel("Trot")
                ax.set_title(name, fontsize=9)
                spec = ".2f" if key != "runtime" else ".2g"
                for i, line in enumerate(grid):
                    for j, val in enumerate(line):
                        # viridis is dark at its low end: white text there
                        level = float(im.norm(val)) if not math.isnan(val) else 1.0
                        dark = level < 0.45 if key == "success" else level > 0.55
                        ax.text(j, i, fmt(val, spec), ha="center", va="center", fontsize=8,
                                color="white" if dark else "black")
                fig.colorbar(im, ax=ax, fraction=0.046)
            fig.suptitle(f"{label} on {m}, {n} agents, follower {follower}", fontsize=10)
            fig.tight_layout()
            names.append(self.save(fig, f"heatmap_{m}_{follower}_n{n}.png"))
        return names

    def ablation(self, rows, labels):
        maps = suite_order(rows, "map")
        fig, axes = self.plt.subplots(len(maps), 2, figsize=(8, 3.0 * len(maps)), squeeze=False)
        for i, m in enumerate(maps):
            by = group([r for r in rows if r["map"] == m], "label", "agents")
            counts = sorted({r["agents"] for r in rows if r["map"] == m})
            for k, lb in enumerate(labels):
                xs = [n for n in counts if (lb, n) in by]
                aggs = [aggregate(by[(lb, n)]) for n in xs]
                for ax, key in zip(axes[i], ("runtime", "quality")):
                    ys = [a[key] for a in aggs]
                    if xs and not all(math.isnan(y) for y in ys):
                        ax.plot(xs, ys, **self._style(lb, k))
            for ax, key, name in zip(axes[i], ("runtime", "quality"),
                                     ("median runtime of solved [s]", "mean SoC/LB of solved")):
                ax.set_title(m, fontsize=9)
                ax.set_xlabel("agents")
                ax.set_ylabel(name, fontsize=8)
                ax.grid(True, alpha=0.3)
                if counts:
                    ax.set_xticks(counts)
                if ax.lines:
                    ax.legend(fontsize=7)
        fig.tight_layout()
        return self.save(fig, "ablation.png")


# ------------------------------------------------------------------------------------------

def report_from_suites(paths):
    """[report] of suite files: heatmap_label, ablation_labels, tables = [{title, labels, map}]."""
    rep = {}
    for p in paths:
        with open(p, "rb") as f:
            r = tomllib.load(f).get("report", {})
        for k, v in r.items():
            if k == "tables":
                rep.setdefault("tables", []).extend(v)
            else:
                rep[k] = v
    return rep


def parse_model(text):
    try:
        v, t, f = text.split(",")
        return int(v), int(t), f
    except ValueError:
        raise SystemExit(f"plot: --model {text!r}: expected VMAX,TROT,FOLLOWER, e.g. 2,2,forbid") from None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("results", nargs="+", help="JSONL results files (a later file supersedes an earlier one)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--suite", action="append", default=[], help="read [report] of this suite file (repeatable)")
    p.add_argument("--heatmap-label", help=f"solver label of the heatmaps (default {DEFAULT_HEATMAP_LABEL!r})")
    p.add_argument("--ablation-labels", nargs="+", help=f"variant labels (default {DEFAULT_ABLATION})")
    p.add_argument("--table", nargs="+", action="append", metavar=("TITLE", "LABEL"),
                   help="a success-rate table: title, then the labels of its lines (repeatable; "
                        "replaces the two default tables)")
    p.add_argument("--labels", nargs="+", help="labels of the per-map figure, cactus and summary "
                                               "(default: every label not used by the ablation or the tables)")
    p.add_argument("--model", default="2,2,forbid", help="VMAX,TROT,FOLLOWER of every figure but the heatmaps "
                                                         "(default 2,2,forbid, the paper's)")
    p.add_argument("--all-models", action="store_true", help="do not filter by --model")
    p.add_argument("--markdown-only", action="store_true", help="write results.md only (no matplotlib)")
    args = p.parse_args(argv)

    rows = read_latest(args.results)
    rep = report_from_suites(args.suite)
    heat_label = args.heatmap_label or rep.get("heatmap_label", DEFAULT_HEATMAP_LABEL)
    abl_labels = args.ablation_labels or rep.get("ablation_labels", DEFAULT_ABLATION)
    if args.table:
        tables = [{"title": t[0], "labels": t[1:]} for t in args.table]
    else:
        tables = rep.get("tables", DEFAULT_TABLES)
    model = parse_model(args.model)
    model_rows = rows if args.all_models else [r for r in rows if (r.get("vmax"), r.get("trot"),
                                                                  r.get("follower")) == model]
    all_labels = label_order(rows)
    reserved = set(abl_labels) | {lb for t in tables for lb in t["labels"]}
    main_labels = args.labels or [lb for lb in all_labels if lb not in reserved]
    main_rows = label_rows(model_rows, main_labels)
    main_labels = [lb for lb in main_labels if any(r.get("label") == lb for r in main_rows)]
    abl_rows = label_rows(model_rows, abl_labels)
    abl_present = [lb for lb in abl_labels if any(r.get("label") == lb for r in abl_rows)]

    os.makedirs(args.out, exist_ok=True)
    figs = None
    if not args.markdown_only:
        try:
            figs = Figures(args.out, all_labels)
        except ImportError:
            print("plot: matplotlib is missing (apt-get install python3-matplotlib; it is not pip-installable "
                  "here); use --markdown-only for the tables alone", file=sys.stderr)
            return 2
    model_text = "all models" if args.all_models else f"Vmax={model[0]}, Trot={model[1]}, follower={model[2]}"
    md = [f"<!-- written by scripts/plot.py from {', '.join(os.path.basename(x) for x in args.results)} -->", ""]
    statuses = collections.Counter(r.get("status") for r in rows)
    failures = [r for r in rows if is_failure(r)]
    invalid = statuses.get("invalid-plan", 0)
    md.append(f"{len(rows)} runs" + "".join(f"; {s}: {c}" for s, c in statuses.most_common()) + ".")
    if invalid:
        md.append(f"\n**{invalid} INVALID PLAN(S)**: the validator rejected plans that a solver called solved.")
    if failures:
        md.append(f"\n{len(failures)} failure rows (crash, killed, oom, invalid plan, bad options, ...) count as "
                  "unsolved in every figure and table.")
    md.append("")

    empty = []  # titles of the sections without runs: one line at the end, not empty sections

    def section(title, body):
        if body:
            md.append(f"### {title}\n")
            md.extend(body)
        else:
            empty.append(title)

    body = []
    if main_rows:
        if figs:
            body.append(f"![per-map results]({figs.per_map(main_rows, main_labels)})\n")
            figs.cactus(main_rows, main_labels)
            body.append("![cactus plot](cactus.png)\n")
        body.append(md_summary(main_rows, main_labels))
    section(f"Success rate, runtime and SoC/LB per map ({model_text})", body)

    body = []
    heat_rows = heatmap_rows(rows, heat_label)
    if heat_rows:
        body = [f"![{n}]({n})\n" for n in (figs.heatmaps(rows, heat_label) if figs else [])]
        body.append("| map | follower | agents | Vmax | Trot | solved | median runtime [ms] | mean SoC/LB |")
        body.append("|---|---|---:|---:|---:|---:|---:|---:|")
        for (m, f, n, v, t), g in sorted(group(heat_rows, "map", "follower", "agents", "vmax", "trot").items()):
            a = aggregate(g)
            body.append(f"| {m} | {f} | {n} | {v} | {t} | {a['solved']}/{a['runs']} | "
                        f"{fmt(a['runtime'] * 1000, '.1f')} | {fmt(a['quality'], '.3f')} |")
        body.append("")
    section(f"Heatmaps over Vmax x Trot ({heat_label})", body)

    body = []
    if abl_present and abl_rows:
        if figs:
            body.append(f"![ablation]({figs.ablation(abl_rows, abl_present)})\n")
        body.append(md_ablation(abl_rows, abl_present))
    section(f"Ablation ({', '.join(abl_labels)})", body)

    for t in tables:
        trows = label_rows(model_rows, t["labels"])
        if t.get("map"):
            trows = [r for r in trows if r["map"] == t["map"]]
        section(t["title"], [md_success_table(trows, t["labels"])] if trows else [])
    if empty:
        md.append("_No runs in these files for: " + "; ".join(empty) + "._")

    with open(os.path.join(args.out, "results.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(md).rstrip() + "\n")
    written = (figs.written if figs else []) + ["results.md"]
    print(f"plot: wrote {len(written)} files to {args.out}: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Lifelong MAWPF benchmark (issue 14): runs a suite of `mawpf lifelong` runs into JSONL.

  lifelong_bench.py run SUITE.toml -o OUT.jsonl [--mawpf PATH] [--maps-dir DIR] [--only EXP]
  lifelong_bench.py report OUT.jsonl [--plot PNG]

Each run: `mawpf gen` (starts; cached), `mawpf gen-tasks` (cached), `mawpf lifelong` (peak RSS
measured with /usr/bin/time), then `mawpf validate --tasks`; a run whose result does not validate
is recorded with valid=false. Re-running skips the runs already in OUT.
"""
import argparse
import itertools
import json
import os
import re
import subprocess
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KEYS = ["steps", "tasks_finished", "throughput", "agents_never_finished", "mean_step_ms", "max_step_ms", "mean_step_cpu_ms", "max_step_cpu_ms", "stop_steps", "tables_reused",
        "stuck_events", "fallback_steps", "overrun_steps", "unreachable_tasks", "tables_requested",
        "tables_ready", "tables_waited", "tables_built_ahead", "exact_radius", "tables_evicted", "tables_peak_mb", "comp_time", "solved",
        "pibt_calls", "window_searches", "window_goals", "window_calls", "step_calls"]


def expand(suite, only):
    top = {k: v for k, v in suite.items() if k != "experiment"}
    for exp in suite["experiment"]:
        if only and exp["name"] not in only.split(","):
            continue
        e = {**top, **exp}
        for m, n, v, r, f, s in itertools.product(e["maps"], e["agents"], e["vmax"], e["trot"], e["follower"],
                                                  e["seeds"]):
            yield {"experiment": e["name"], "map": m, "agents": n, "vmax": v, "trot": r, "follower": f, "seed": s,
                   "steps": e["steps"], "step_time_ms": e["step_time_ms"],
                   "tasks": max(e["tasks_min"], e["tasks_per_agent"] * n), "options": e.get("options", [])}


def run_id(r):
    # runs of 1,000 steps keep the ids of the first sweeps; other lengths say theirs
    steps = "" if r["steps"] == 1000 else f"/T{r['steps']}"
    return f"{r['map']}/N{r['agents']}/v{r['vmax']}t{r['trot']}{r['follower']}/s{r['seed']}{steps}/{' '.join(r['options'])}"


def git_commit():
    out = sh(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"])
    return out.stdout.strip() if out.returncode == 0 else "?"


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def read_keys(path):
    keys = {}
    with open(path) as f:
        for line in f:
            if line.startswith("solution="):
                break
            k, _, v = line.rstrip("\n").partition("=")
            keys[k] = v
    return keys


def one_run(r, args, work):
    mp = os.path.join(args.maps_dir, r["map"] + ".map")
    scen = os.path.join(work, f"{r['map']}-N{r['agents']}-s{r['seed']}.scen")
    tasks = os.path.join(work, f"{r['map']}-T{r['tasks']}-s{r['seed']}.tasks")
    if not os.path.exists(scen):
        # starts do not depend on the model; optimal_length is for the default model
        sh([args.mawpf, "gen", "-m", mp, "-N", str(r["agents"]), "--seed", str(r["seed"]), "-o", scen], check=True)
    if not os.path.exists(tasks):
        sh([args.mawpf, "gen-tasks", "-m", mp, "--count", str(r["tasks"]), "--seed", str(r["seed"]), "-o", tasks],
           check=True)
    out = os.path.join(work, re.sub(r"[^A-Za-z0-9.-]+", "_", run_id(r)) + ".result")
    model = ["--vmax", str(r["vmax"]), "--trot", str(r["trot"]), "--follower", r["follower"]]
    cmd = [args.mawpf, "lifelong", "-m", mp, "-i", scen, "-N", str(r["agents"]), "--tasks", tasks, "--steps",
           str(r["steps"]), "--step-time", str(r["step_time_ms"]), "--seed", str(r["seed"]), "-o", out] + model
    load_before = os.getloadavg()[0]
    proc = sh(["/usr/bin/time", "-v"] + cmd + r["options"])
    # the machine's load next to every timing (shared 2-core machine)
    row = dict(r, id=run_id(r), commit=args.commit, exit=proc.returncode, load1_before=load_before, load1_after=os.getloadavg()[0])
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", proc.stderr)
    if wall:
        h, m, sec = wall.groups()
        row["run_wall_s"] = int(h or 0) * 3600 + int(m) * 60 + float(sec)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", proc.stderr)
    row["peak_rss_mb"] = int(rss.group(1)) // 1024 if rss else None
    if proc.returncode not in (0, 1):
        row["error"] = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "crash"
        return row
    keys = read_keys(out)
    for k in KEYS:
        if k in keys:
            row[k] = float(keys[k]) if "." in keys[k] else int(keys[k])
    check = sh([args.mawpf, "validate", "-m", mp, out, "-i", scen, "--tasks", tasks])
    row["valid"] = check.returncode == 0
    row["validate"] = check.stdout.strip()
    os.remove(out)  # plans are large (10 MB at 1,000 agents); the row keeps every figure
    return row


def cmd_run(args):
    with open(args.suite, "rb") as f:
        suite = tomllib.load(f)
    done = set()
    if os.path.exists(args.output):
        with open(args.output) as f:
            done = {json.loads(line)["id"] for line in f if line.strip()}
    work = os.path.join(os.path.dirname(os.path.abspath(args.output)), "lifelong-work")
    os.makedirs(work, exist_ok=True)
    runs = [r for r in expand(suite, args.only) if run_id(r) not in done]
    args.commit = git_commit()
    for k, r in enumerate(runs):
        row = one_run(r, args, work)
        with open(args.output, "a") as f:
            f.write(json.dumps(row) + "\n")
        print(f"[{k + 1}/{len(runs)}] {row['id']}: throughput={row.get('throughput')} "
              f"mean={row.get('mean_step_ms')} max={row.get('max_step_ms')} valid={row.get('valid')}",
              file=sys.stderr, flush=True)


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if len(xs) % 2 else (xs[len(xs) // 2 - 1] + xs[len(xs) // 2]) / 2


def cmd_report(args):
    rows = []
    for path in args.results:
        with open(path) as f:
            rows += [json.loads(line) for line in f if line.strip()]
    # one row per run id and length: a later file replaces an earlier one's run
    rows = list({(r["id"], r["steps"]): r for r in rows}.values())
    groups = {}
    for r in rows:
        key = (r["map"], r["vmax"], r["trot"], r["follower"], r["agents"], r["steps"], " ".join(r["options"]) or "-")
        groups.setdefault(key, []).append(r)
    print("| map | Vmax | Trot | follower | agents | steps | options | runs | valid | throughput (mean; min-max) | "
          "tasks finished (mean) | never finished (mean) | step CPU ms mean | step CPU ms max | "
          "step wall ms mean | step wall ms max | stuck events (mean) | fallback+stop steps | peak RSS MB | load |")
    print("|" + "---|" * 20)
    for key in sorted(groups):
        g = groups[key]
        # a run that stopped early (solved=0) has no plan to count: reported, not averaged
        ok = [r for r in g if r.get("solved") == 1]
        head = f"| {' | '.join(map(str, key))} | {len(g)} | {sum(bool(r.get('valid')) and r.get('solved') == 1 for r in g)} |"
        if not ok:
            print(head + f" {g[0].get('error', 'stopped early (solved=0)')} |" + " |" * 11)
            continue
        tp = [r["throughput"] for r in ok]
        mean = lambda k: sum(r[k] for r in ok) / len(ok)  # noqa: E731
        loads = [x for r in ok for x in (r.get("load1_before"), r.get("load1_after")) if x is not None]
        load = f"{min(loads):.1f}-{max(loads):.1f}" if loads else "?"
        print(head + f" {sum(tp) / len(tp):.3f}; {min(tp):.3f}-{max(tp):.3f} | {mean('tasks_finished'):.0f} | "
              f"{mean('agents_never_finished'):.1f} | {mean('mean_step_cpu_ms'):.1f} | "
              f"{max(r['max_step_cpu_ms'] for r in ok):.0f} | {mean('mean_step_ms'):.1f} | "
              f"{max(r['max_step_ms'] for r in ok):.0f} | {mean('stuck_events'):.1f} | "
              f"{sum(r['fallback_steps'] + r.get('stop_steps', 0) for r in ok)} | "
              f"{max(r['peak_rss_mb'] or 0 for r in ok)} | {load} |")
    if args.plot:
        plot(groups, args.plot)


def plot(groups, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for m in sorted({k[0] for k in groups}):
        # per agent count the longest runs (random-64-64-20 at 500+ agents: 1,000 steps replace 200)
        longest = {}
        for k in groups:
            if k[0] == m and k[1:4] == (2, 2, "forbid") and k[6] == "-":
                longest[k[4]] = max(longest.get(k[4], 0), k[5])
        pts = sorted((k[4], [r["throughput"] for r in g if r.get("solved") == 1]) for k, g in groups.items()
                     if k[0] == m and k[1:4] == (2, 2, "forbid") and k[6] == "-" and k[5] == longest[k[4]])
        pts = [(n, tp) for n, tp in pts if tp]
        if not pts:
            continue
        xs = [n for n, _ in pts]
        ys = [sum(tp) / len(tp) for _, tp in pts]
        ax.errorbar(xs, ys, yerr=[[y - min(tp) for y, (_, tp) in zip(ys, pts)],
                                  [max(tp) - y for y, (_, tp) in zip(ys, pts)]],
                    marker="o", capsize=3, label=m)
        # per agent: flat while agents do not hinder each other, falling where congestion bends the curve
        ax2.plot(xs, [y / n for y, n in zip(ys, xs)], marker="o", label=m)
    for a in (ax, ax2):
        a.set_xscale("log")
        a.set_xlabel("agents")
        a.grid(True, alpha=0.3)
        a.legend()
    ax2.set_yscale("log")
    ax.set_ylabel("throughput (tasks per step)")
    ax2.set_ylabel("throughput per agent")
    fig.suptitle("Lifelong MAWPF, PIBT L=6, Vmax=2 Trot=2 forbid (mean over seeds, bars min-max)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("suite")
    r.add_argument("-o", "--output", required=True)
    r.add_argument("--mawpf", default=os.path.join(ROOT, "build", "mawpf"))
    r.add_argument("--maps-dir", default=os.path.normpath(os.path.join(ROOT, "..", "shared", "maps")))
    r.add_argument("--only", help="comma-separated experiments of the suite to run")
    q = sub.add_parser("report")
    q.add_argument("results", nargs="+")
    q.add_argument("--plot")
    args = p.parse_args()
    (cmd_run if args.cmd == "run" else cmd_report)(args)


if __name__ == "__main__":
    main()

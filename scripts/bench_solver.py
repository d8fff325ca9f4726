#!/usr/bin/env python3
"""Runs mawpf solvers over maps x agent counts x seeds and summarises them.

Every run is its own `mawpf solve` process (time limit + margin enforced from
outside); every written plan is checked with `mawpf validate`, and a plan that
fails validation counts as a failure and is reported loudly. One CSV row per
run; a Markdown summary (success rate, median runtime of solved runs, median
SoC/LB, peak memory) is printed at the end.

example:
  scripts/bench_solver.py --maps random-32-32-20 --agents 10 20 40 80 --seeds 10 \
      --solver pp -t 10 -j 2 --csv out/pp.csv
"""
import argparse
import concurrent.futures as cf
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_measured(cmd, timeout):
    """Runs cmd; returns (exit code or None on timeout, seconds, peak RSS MiB)."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = start + timeout
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            proc.returncode = os.waitstatus_to_exitcode(status)
            break
        if time.monotonic() > deadline:
            proc.kill()
            _, status, usage = os.wait4(proc.pid, 0)
            return None, time.monotonic() - start, usage.ru_maxrss / 1024.0
        time.sleep(0.005)
    return proc.returncode, time.monotonic() - start, usage.ru_maxrss / 1024.0


def read_keys(path):
    keys = {}
    with open(path) as f:
        for line in f:
            if line.startswith("solution="):
                break
            if "=" in line:
                k, v = line.rstrip("\n").split("=", 1)
                keys[k] = v
    return keys


def one_run(args, map_name, agents, seed, workdir):
    map_path = os.path.join(args.maps_dir, map_name + ".map")
    tag = f"{map_name}-{agents}-{seed}"
    scen = os.path.join(workdir, tag + ".scen")
    result = os.path.join(workdir, tag + f"-{args.solver}.txt")
    gen = subprocess.run([args.mawpf, "gen", "-m", map_path, "-N", str(agents), "--seed", str(seed),
                          "-o", scen, "--vmax", str(args.vmax), "--trot", str(args.trot)],
                         capture_output=True, text=True)
    if gen.returncode != 0:
        return dict(map=map_name, agents=agents, seed=seed, status="gen-error", error=gen.stderr.strip())
    cmd = [args.mawpf, "solve", "-m", map_path, "-i", scen, "-N", str(agents), "--solver", args.solver,
           "-t", str(args.time_limit), "--seed", str(seed), "--vmax", str(args.vmax), "--trot", str(args.trot),
           "--follower", args.follower, "-o", result] + args.solver_args
    code, wall, rss = run_measured(cmd, args.time_limit + 30)
    row = dict(map=map_name, agents=agents, seed=seed, solver=args.solver, options=" ".join(args.solver_args),
               vmax=args.vmax, trot=args.trot, follower=args.follower, exit=code, wall_s=round(wall, 3),
               peak_mib=round(rss, 1))
    if code is None or not os.path.exists(result):
        row["status"] = "crash" if code is not None else "killed"
        return row
    keys = read_keys(result)
    row.update(status=keys.get("status", "?"), solved=int(keys.get("solved", 0)),
               comp_time_ms=float(keys.get("comp_time", "nan")), soc=int(keys.get("soc", 0)),
               soc_lb=int(keys.get("soc_lb", 0)), makespan=int(keys.get("makespan", 0)))
    if row["solved"]:
        check = subprocess.run([args.mawpf, "validate", "-m", map_path, result, "-i", scen],
                               capture_output=True, text=True)
        row["valid"] = int(check.returncode == 0)
        if check.returncode != 0:
            print(f"INVALID PLAN: {tag} {args.solver}: {check.stdout.strip()} {check.stderr.strip()}",
                  file=sys.stderr)
            row["solved"] = 0
            row["status"] = "invalid-plan"
        row["soc_over_lb"] = round(row["soc"] / row["soc_lb"], 4) if row["soc_lb"] else None
    if not args.keep:
        os.remove(result)
    return row


def summarise(rows):
    groups = {}
    for r in rows:
        groups.setdefault((r["map"], r["agents"]), []).append(r)
    print("| map | agents | solved | median comp_time ms (solved) | median SoC/LB | median peak MiB |")
    print("|---|---|---|---|---|---|")
    for (m, n), rs in sorted(groups.items()):
        solved = [r for r in rs if r.get("solved")]
        times = [r["comp_time_ms"] for r in solved]
        ratios = [r["soc_over_lb"] for r in solved if r.get("soc_over_lb")]
        mem = [r["peak_mib"] for r in rs if "peak_mib" in r]
        med = lambda xs, fmt: (fmt % statistics.median(xs)) if xs else "-"
        print(f"| {m} | {n} | {len(solved)}/{len(rs)} | {med(times, '%.1f')} | {med(ratios, '%.3f')} | "
              f"{med(mem, '%.1f')} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mawpf", default=os.path.join(ROOT, "build", "mawpf"))
    p.add_argument("--maps-dir", default=os.environ.get("MAWPF_MAPS", os.path.join(ROOT, "..", "shared", "maps")))
    p.add_argument("--maps", nargs="+", required=True)
    p.add_argument("--agents", nargs="+", type=int, required=True)
    p.add_argument("--seeds", type=int, default=10, help="seeds 1..S")
    p.add_argument("--solver", default="lacam")
    p.add_argument("-t", "--time-limit", type=float, default=10.0)
    p.add_argument("--vmax", type=int, default=2)
    p.add_argument("--trot", type=int, default=2)
    p.add_argument("--follower", default="forbid")
    p.add_argument("-j", "--jobs", type=int, default=1)
    p.add_argument("--csv", default=None)
    p.add_argument("--keep", action="store_true", help="keep result files")
    p.add_argument("solver_args", nargs=argparse.REMAINDER, help="after --: extra solve flags")
    args = p.parse_args()
    if args.solver_args and args.solver_args[0] == "--":
        args.solver_args = args.solver_args[1:]
    workdir = tempfile.mkdtemp(prefix="mawpf-bench-")
    jobs = [(m, n, s) for m in args.maps for n in args.agents for s in range(1, args.seeds + 1)]
    rows = []
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(one_run, args, m, n, s, workdir) for m, n, s in jobs]
        for k, fut in enumerate(cf.as_completed(futures), 1):
            rows.append(fut.result())
            print(f"\r{k}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    rows.sort(key=lambda r: (r["map"], r["agents"], r["seed"]))
    if args.csv:
        os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
        fields = sorted({k for r in rows for k in r})
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            w.writeheader()
            w.writerows(rows)
    summarise(rows)
    return 1 if any(r.get("status") == "invalid-plan" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""First solution of mawpf's LaCAM against classical LaCAM (Kei18/lacam3 with
--no-all: vanilla LaCAM, one thread) on the same start and goal cells (issue 12).

lacam3 is not part of this repository: build it elsewhere and pass its binary
(`git clone https://github.com/Kei18/lacam3 && cmake -B build -DCMAKE_BUILD_TYPE=Release
&& cmake --build build --target main`). The scenario is `mawpf gen`'s file: its
first nine tab-separated fields are MovingAI's, which lacam3 reads (it ignores
the heading fields after them), so both planners get the same cells. Runs
alternate (mawpf, lacam3, mawpf, ...) so that load on the machine hits both
alike; every mawpf plan is validated by `mawpf validate`. Prints a Markdown table
with the median first-solution time of each and their ratio.

usage: compare_lacam3.py --mawpf build/mawpf --lacam3 /path/to/lacam3/build/main
                         [--maps ../shared/maps] [--cases random-64-64-20:200,warehouse-20-40-10-2-2:800]
                         [--seeds 1,2,3] [--time-limit 60] [--work /tmp/mawpf-vs-lacam3]
"""
import argparse
import os
import statistics
import subprocess
import time


def keys(path):
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            k, sep, v = line.rstrip("\n").partition("=")
            if sep and k not in ("solution", "starts", "goals"):
                out[k] = v
    return out


def run(cmd):
    start = time.monotonic()
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return done, (time.monotonic() - start) * 1000


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mawpf", required=True)
    p.add_argument("--lacam3", required=True)
    p.add_argument("--maps", default=os.path.join(here, "..", "..", "shared", "maps"))
    p.add_argument("--cases", default="random-64-64-20:200,warehouse-20-40-10-2-2:800")
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--time-limit", type=float, default=60.0)
    p.add_argument("--work", default="/tmp/mawpf-vs-lacam3")
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []
    for case in a.cases.split(","):
        name, agents = case.split(":")
        map_path = os.path.join(a.maps, name + ".map")
        ours, theirs, valid = [], [], 0
        socs = []
        for seed in a.seeds.split(","):
            scen = os.path.join(a.work, f"{name}-{agents}-{seed}.scen")
            subprocess.run([a.mawpf, "gen", "-m", map_path, "-N", agents, "--seed", seed, "-o", scen],
                           check=True, stdout=subprocess.DEVNULL)
            out = os.path.join(a.work, f"{name}-{agents}-{seed}-mawpf.txt")
            _, wall = run([a.mawpf, "solve", "-m", map_path, "-i", scen, "-N", agents, "--solver", "lacam",
                           "--seed", seed, "-t", str(a.time_limit), "-o", out])
            k = keys(out)
            if k.get("solved") == "1":
                ours.append(float(k["comp_time"]))
                socs.append(int(k["soc"]) / int(k["soc_lb"]))
                check = subprocess.run([a.mawpf, "validate", "-m", map_path, out, "-i", scen],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                valid += check.returncode == 0
            log = os.path.join(a.work, f"{name}-{agents}-{seed}-lacam3.txt")
            _, wall3 = run([a.lacam3, "-m", map_path, "-i", scen, "-N", agents, "-s", seed, "--no-all",
                            "-t", str(int(a.time_limit)), "-o", log, "-l"])
            k3 = keys(log)
            if k3.get("solved") == "1":
                theirs.append(float(k3["comp_time"]))
            print(f"{name} {agents} seed {seed}: mawpf {k.get('comp_time', '-')} ms ({k.get('status')}), "
                  f"lacam3 {k3.get('comp_time', '-')} ms (solved={k3.get('solved', '-')})", flush=True)
        med = statistics.median(ours) if ours else float("nan")
        med3 = statistics.median(theirs) if theirs else float("nan")
        rows.append((name, agents, len(ours), len(theirs), valid, med, med3,
                     statistics.median(socs) if socs else float("nan")))
    print("\n| map | agents | seeds solved (mawpf / lacam3) | mawpf valid | mawpf LaCAM median ms | "
          "lacam3 --no-all median ms | ratio | mawpf SoC/LB |")
    print("|---|---:|---|---:|---:|---:|---:|---:|")
    for name, agents, n, n3, valid, med, med3, soc in rows:
        ratio = med / med3 if med3 == med3 and med3 > 0 else float("nan")
        print(f"| {name} | {agents} | {n} / {n3} | {valid} | {med:.0f} | {med3:.0f} | {ratio:.1f}x | {soc:.3f} |")


if __name__ == "__main__":
    main()

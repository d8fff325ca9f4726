#!/usr/bin/env python3
"""The time-limit promise measured (issue 11, SPEC 7): every solver at -t 0.01, 1
and 3 on warehouse-20-40-10-2-2 (1,600 agents), random-64-64-20 (600) and a
generated 1024 x 1024 map (2,000 agents; scripts/make_large_map.py). For each
run: wall time minus the limit, the reading time (the result's read_time),
the overshoot beyond reading (wall - limit - read_time, the promise is
<= 100 ms; median and max of --repeats runs), peak RSS (/usr/bin/time -v), status, whether the file was written
and whether `mawpf validate` accepts it. Prints a Markdown table.

A solver may carry flags after '+': `lacam+anytime` runs `--solver lacam --anytime`, `lns2+refine`
`--solver lns2 --refine` (the anytime runs stop with a plan in hand, so their result file is the
largest). `--agents NAME:N,...` changes an instance's agent count (e.g. warehouse-20-40-10-2-2:400,
where anytime LaCAM has its first plan within a second).

usage: time_limit_table.py --mawpf build/mawpf [--maps ../shared/maps] [--work /tmp/mawpf-tl]
                           [--solvers lacam,pibt,pp,lns2] [--limits 0.01,1,3] [--instances all] [--repeats 3]
                           [--agents NAME:N,...]
"""
import argparse
import os
import random
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def instances(maps, work):
    large = os.path.join(work, "random-1024-1024-20.map")
    if not os.path.exists(large):
        subprocess.run([sys.executable, os.path.join(HERE, "make_large_map.py"), "-o", large], check=True)
    return [
        ("warehouse-20-40-10-2-2", os.path.join(maps, "warehouse-20-40-10-2-2.map"), 1600),
        ("random-64-64-20", os.path.join(maps, "random-64-64-20.map"), 600),
        ("random-1024-1024-20", large, 2000),
    ]


def read_map(path):
    with open(path) as f:
        lines = f.read().splitlines()
    start = lines.index("map") + 1
    height = int(lines[1].split()[1]) if lines[1].startswith("height") else int(lines[2].split()[1])
    rows = lines[start:start + height]
    return len(rows[0]), height, rows


def components(width, height, rows):
    comp = [-1] * (width * height)
    label = 0
    for start in range(width * height):
        if comp[start] >= 0 or rows[start // width][start % width] not in ".GS":
            continue
        comp[start] = label
        stack = [start]
        while stack:
            c = stack.pop()
            x, y = c % width, c // width
            for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                if 0 <= nx < width and 0 <= ny < height and rows[ny][nx] in ".GS":
                    n = ny * width + nx
                    if comp[n] < 0:
                        comp[n] = label
                        stack.append(n)
        label += 1
    return comp


def scenario(name, map_path, agents, work, seed=1):
    """Random distinct starts and goals (goal in the start's component), headings
    uniform over 0/90/180/270. Written here, not by `mawpf gen`, because gen computes
    every c*_i (2,000 tables of 32 MB on the large map); optimal_length is 0."""
    scen = os.path.join(work, f"{name}-{agents}.scen")
    if os.path.exists(scen):
        return scen
    width, height, rows = read_map(map_path)
    comp = components(width, height, rows)
    rng = random.Random(seed)
    cells = [c for c in range(width * height) if comp[c] >= 0]
    starts = rng.sample(cells, agents)
    by_comp = {}
    for c in cells:
        by_comp.setdefault(comp[c], []).append(c)
    for pool in by_comp.values():
        rng.shuffle(pool)
    used = {k: 0 for k in by_comp}
    with open(scen, "w") as f:
        f.write("version 1\n")
        for s in starts:
            k = comp[s]
            g = by_comp[k][used[k]]
            used[k] += 1
            f.write(f"0\t{os.path.basename(map_path)}\t{width}\t{height}\t{s % width}\t{s // width}\t"
                    f"{g % width}\t{g // width}\t0\t{90 * rng.randrange(4)}\t{90 * rng.randrange(4)}\n")
    return scen


def timed_solve(mawpf, map_path, scen, agents, solver, limit, out):
    if os.path.exists(out):
        os.remove(out)
    name, *flags = solver.split("+")
    cmd = ["/usr/bin/time", "-v", mawpf, "solve", "-m", map_path, "-i", scen, "-N", str(agents),
           "--solver", name, *[f"--{flag}" for flag in flags], "-t", str(limit), "-o", out]
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    outer_wall = time.monotonic() - start
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", proc.stderr)
    seconds = outer_wall
    if wall:
        h = int(wall.group(1) or 0)
        seconds = h * 3600 + int(wall.group(2)) * 60 + float(wall.group(3))
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", proc.stderr)
    keys = {}
    if os.path.exists(out):
        with open(out) as f:
            for line in f:
                if line.startswith("solution="):
                    break
                k, _, v = line.rstrip("\n").partition("=")
                keys[k] = v
    return {
        "wall": seconds, "rc": proc.returncode, "rss_mb": int(rss.group(1)) / 1024 if rss else float("nan"),
        "written": bool(keys), "keys": keys,
        "stderr": [l for l in proc.stderr.splitlines() if l.startswith("error")],
    }


def validates(mawpf, map_path, scen, out):
    proc = subprocess.run([mawpf, "validate", "-m", map_path, out, "-i", scen], capture_output=True, text=True)
    return proc.returncode == 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mawpf", required=True)
    p.add_argument("--maps", default=os.path.join(HERE, "..", "..", "shared", "maps"))
    p.add_argument("--work", default="/tmp/mawpf-time-limit")
    p.add_argument("--solvers", default="lacam,pibt,pp,lns2")
    p.add_argument("--limits", default="0.01,1,3")
    p.add_argument("--instances", default="all", help="comma-separated names, or all")
    p.add_argument("--repeats", type=int, default=3, help="runs per row (median and max shown)")
    p.add_argument("--agents", default="", help="NAME:N,... agent counts instead of the defaults")
    a = p.parse_args()
    counts = {}
    for item in filter(None, a.agents.split(",")):
        key, _, value = item.partition(":")
        if not value.isdigit() or int(value) < 1:
            p.error(f"--agents: '{item}' is not NAME:N with N >= 1")
        counts[key] = int(value)
    os.makedirs(a.work, exist_ok=True)
    print("| solver | map | agents | -t (s) | wall - limit (ms) | read_time (ms) | beyond reading (ms), median / max "
          "| peak RSS (MB) | status | soc_lb_exact | file written | valid | exit |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    worst = -1e9
    for name, map_path, agents in instances(a.maps, a.work):
        if a.instances != "all" and name not in a.instances.split(","):
            continue
        agents = counts.get(name, agents)
        scen = scenario(name, map_path, agents, a.work)
        for solver in a.solvers.split(","):
            for limit in [float(x) for x in a.limits.split(",")]:
                runs = []
                for rep in range(a.repeats):
                    out = os.path.join(a.work, f"{name}-{solver}-{limit}-{rep}.txt")
                    r = timed_solve(a.mawpf, map_path, scen, agents, solver, limit, out)
                    r["read_ms"] = float(r["keys"].get("read_time", "nan"))
                    r["over_ms"] = (r["wall"] - limit) * 1000
                    r["beyond"] = r["over_ms"] - r["read_ms"]
                    r["valid"] = validates(a.mawpf, map_path, scen, out) if r["written"] else False
                    runs.append(r)
                    for line in r["stderr"]:
                        print(f"<!-- {solver} {name} {limit}: {line} -->")
                med = lambda key: statistics.median(x[key] for x in runs)
                beyond_max = max(x["beyond"] for x in runs)
                worst = max(worst, beyond_max)
                status = "/".join(sorted({x["keys"].get("status", "-") for x in runs}))
                exact = "/".join(sorted({x["keys"].get("soc_lb_exact", "1") for x in runs}))
                print(f"| {solver} | {name} | {agents} | {limit:g} | {med('over_ms'):.0f} | {med('read_ms'):.0f} "
                      f"| {med('beyond'):.0f} / {beyond_max:.0f} | {max(x['rss_mb'] for x in runs):.0f} | {status} "
                      f"| {exact} | {'yes' if all(x['written'] for x in runs) else 'NO'} "
                      f"| {'yes' if all(x['valid'] for x in runs) else 'NO'} "
                      f"| {'/'.join(sorted({str(x['rc']) for x in runs}))} |", flush=True)
    print(f"\nruns per row: {a.repeats}; worst overshoot beyond reading: {worst:.0f} ms")

if __name__ == "__main__":
    main()

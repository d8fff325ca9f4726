#!/usr/bin/env python3
"""The Python module's overhead: mawpf.solve against `mawpf solve` on one instance.

Alternates the two (CLI first, then Python, --rounds times) in the same run and
prints the medians: the wall time of the whole call (the CLI process from
exec to exit; the Python call from solve() to the written result file) and
comp_time (the solver's own clock, the same code path in both), and the CPU
time (user + system: the CLI process's; the Python call's, measured in this
process), which a loaded machine disturbs less than wall time. It also checks
that both wrote the same plan. With --fresh each Python call runs in a new
interpreter too (a cold heap like the CLI's; the wall time is then the whole
python3 process, import included). Usage (from the repository root, after a build):

  PYTHONPATH=build/python python3 scripts/python_overhead.py --mawpf build/mawpf
"""
import argparse
import os
import resource
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time


def solution_lines(path: pathlib.Path) -> list:
    lines = path.read_text().splitlines()
    return [l for l in lines if not l.startswith("comp_time=")]


def comp_time(path: pathlib.Path) -> float:
    for line in path.read_text().splitlines():
        if line.startswith("comp_time="):
            return float(line.split("=", 1)[1])
    raise ValueError(f"{path}: no comp_time")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mawpf", default="build/mawpf", help="the mawpf binary")
    parser.add_argument("--maps", default=os.environ.get("MAWPF_MAPS", "../shared/maps"))
    parser.add_argument("--map", default="random-64-64-20")
    parser.add_argument("--agents", type=int, default=200)
    parser.add_argument("--solver", default="lacam")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--fresh", action="store_true", help="each Python call in a new interpreter")
    args = parser.parse_args()

    import mawpf  # from PYTHONPATH (build/python) or an installed package

    map_path = pathlib.Path(args.maps) / f"{args.map}.map"
    work = pathlib.Path(tempfile.mkdtemp(prefix="mawpf-overhead-"))
    scen = work / "instance.scen"
    subprocess.run([args.mawpf, "gen", "-m", map_path, "-N", str(args.agents), "--seed", str(args.seed),
                    "-o", scen], check=True, capture_output=True)
    cli_out, py_out = work / "cli.txt", work / "py.txt"
    cli_wall, py_wall, cli_comp, py_comp, cli_cpu, py_cpu, py_call = [], [], [], [], [], [], []

    def children_cpu() -> float:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime
    for _ in range(args.rounds):
        start, cpu = time.perf_counter(), children_cpu()
        proc = subprocess.run([args.mawpf, "solve", "-m", map_path, "-i", scen, "-N", str(args.agents),
                               "--solver", args.solver, "--seed", str(args.seed), "-t", "60", "-o", cli_out],
                              capture_output=True, text=True)
        cli_wall.append(time.perf_counter() - start)
        cli_cpu.append(children_cpu() - cpu)
        if proc.returncode != 0:
            print(f"mawpf solve failed ({proc.returncode}): {proc.stderr.strip()}", file=sys.stderr)
            return 1
        cli_comp.append(comp_time(cli_out))

        start, cpu, own_cpu = time.perf_counter(), children_cpu(), time.process_time()
        if args.fresh:
            code = ("import time, mawpf; t = time.perf_counter(); "
                    "mawpf.solve(map=%r, scen=%r, agents=%d, solver=%r, seed=%d, time_limit=60).write(%r); "
                    "print(time.perf_counter() - t)"
                    % (str(map_path), str(scen), args.agents, args.solver, args.seed, str(py_out)))
            child = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
            py_wall.append(time.perf_counter() - start)
            py_call.append(float(child.stdout.strip()))
            py_cpu.append(children_cpu() - cpu)
            py_comp.append(comp_time(py_out))
        else:
            res = mawpf.solve(map=str(map_path), scen=str(scen), agents=args.agents, solver=args.solver,
                              seed=args.seed, time_limit=60)
            res.write(py_out)
            py_wall.append(time.perf_counter() - start)
            py_cpu.append(time.process_time() - own_cpu)
            py_comp.append(res.comp_time_ms)
        if solution_lines(cli_out) != solution_lines(py_out):
            print("the plans differ", file=sys.stderr)
            return 1

    def row(name, cli, py):
        c, p = statistics.median(cli), statistics.median(py)
        print(f"{name:<16} cli median {c:10.1f}  python median {p:10.1f}  python/cli {p / c:6.3f}")

    mode = "python in a fresh interpreter per call" if args.fresh else "python calls in this process"
    print(f"{args.map}, {args.agents} agents, {args.solver}, seed {args.seed}, {args.rounds} rounds alternating "
          f"({mode}); same plan in every round: yes")
    row("wall ms", [w * 1000 for w in cli_wall], [w * 1000 for w in py_wall])
    if py_call:  # the call alone inside the fresh interpreter (no startup, no import)
        row("call wall ms", [w * 1000 for w in cli_wall], [w * 1000 for w in py_call])
    row("comp_time ms", cli_comp, py_comp)
    row("cpu ms", [c * 1000 for c in cli_cpu], [c * 1000 for c in py_cpu])
    print("cli wall ms:   ", " ".join(f"{w * 1000:.0f}" for w in cli_wall))
    print("python wall ms:", " ".join(f"{w * 1000:.0f}" for w in py_wall))
    if py_call:
        print("python call ms:", " ".join(f"{w * 1000:.0f}" for w in py_call))
    return 0


if __name__ == "__main__":
    sys.exit(main())

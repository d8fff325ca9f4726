#!/usr/bin/env python3
"""Writes the seed corpus of the libFuzzer harnesses (fuzz/): a few valid and
slightly broken maps, scenarios, result files, task files and command lines, so that the
fuzzers start from the formats' shape instead of from nothing. The result
seeds are real results of `mawpf solve` on the harnesses' 6 x 3 map when
--mawpf is given. Same output every run.

usage: fuzz_corpus.py OUTDIR [--mawpf PATH]
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_warehouse_map  # noqa: E402

SMALL_MAP = "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n"
SMALL_SCEN = "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n"


def maps():
    w, h, rows = make_warehouse_map.build(2, 2, 3, 1, 1, 1)
    ware = f"type octile\nheight {h}\nwidth {w}\nmap\n" + "\n".join(rows) + "\n"
    return {
        "small": SMALL_MAP,
        "crlf": SMALL_MAP.replace("\n", "\r\n"),
        "no-final-newline": SMALL_MAP[:-1],
        "warehouse": ware,
        "all-chars": "type octile\nheight 2\nwidth 7\nmap\n.GS@OTW\nWTO@SG.\n",
        "short-row": "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
        "huge-header": "type octile\nheight 99999999999999999999\nwidth 1e3\nmap\n",
    }


def scenarios():
    lines = [
        "0\tf.map\t8\t4\t0\t0\t7\t2\t9.5",
        "1\tf.map\t8\t4\t3\t0\t0\t2\t4\t90\t270",
        "0\tf.map\t8\t4\t7\t0\t1\t0\t6\t45\t0",
        "0 f.map 8 4 4 2 2 0 3",
    ]
    return {
        "plain": "version 1\n" + "\n".join(lines[:1] + lines[3:]) + "\n",
        "headings": "version 1\n" + "\n".join(lines[:3]) + "\n",
        "small": SMALL_SCEN,
        "bad-heading": "version 1\n0\tf.map\t8\t4\t0\t0\t7\t2\t9\t1e300\t0\n",
        "hex": "version 1\n0\tf.map\t8\t4\t0x1\t0\t7\t2\t9\n",
    }


def task_files():
    return {
        "plain": "tasks 1\n1 0\n4 0\n7 2\n3 3\n0 0\n",
        "comments": "tasks 1\n# errands\n\n4 0\n  2 2  \n",
        "crlf": "tasks 1\r\n4 0\r\n1 0\r\n",
        "repeats": "tasks 1\n4 0\n4 0\n4 0\n0 0\n",
        "blocked": "tasks 1\n1 1\n",
        "outside": "tasks 1\n8 0\n-1 2\n",
        "hex": "tasks 1\n0x1 0\n",
        "no-header": "4 0\n",
    }


def commands():
    return {
        "lifelong": "lifelong\n-m\nm.map\n-i\na.scen\n-N\n2\n--tasks\nt.tasks\n--steps\n3\n-o\nl.txt",
        "gen-tasks": "gen-tasks\n-m\nm.map\n--count\n20\n--seed\n4\n-o\ng.tasks",
        "validate-tasks": "validate\n-m\nm.map\nl.txt\n-i\na.scen\n--tasks\nt.tasks",
        "solve": "solve\n-m\nm.map\n-i\na.scen\n-N\n2\n--solver\npp\n-o\nout.txt",
        "solve-lacam": "solve\n-m\nm.map\n-i\na.scen\n-N\n2\n--seed\n7\n--vmax\n1\n--trot\n3\n-o\nout.txt",
        "validate": "validate\n-m\nm.map\nr.txt\n-i\na.scen\n--check-lb",
        "gen": "gen\n-m\nm.map\n-N\n3\n--seed\n18446744073709551615\n-o\ng.scen",
        "export": "export\n--format\njson\n-m\nm.map\nr.txt\n-o\ne.json",
        "view": "view\n-m\nm.map\nr.txt\n-o\np.html",
        "bad-seed": "solve\n-m\nm.map\n-i\na.scen\n-N\n2\n--seed\n1e23",
        "help": "--help",
    }


def results(mawpf):
    out = {"unsolved": "agents=2\nmap_file=m.map\nsolver=pp\nsolved=0\nsoc=0\nsoc_lb=18\nmakespan=0\n"
                       "comp_time=1.0\nvmax=2\ntrot=2\nfollower=forbid\nstarts=(0,0,0,0),(5,0,180,0),\n"
                       "goals=(5,2,180,0),(0,2,0,0),\nsolution=\n"}
    if not mawpf:
        return out
    with tempfile.TemporaryDirectory() as tmp:
        m, s = os.path.join(tmp, "m.map"), os.path.join(tmp, "a.scen")
        open(m, "w").write(SMALL_MAP)
        open(s, "w").write(SMALL_SCEN)
        for solver in ["pp", "lacam", "pibt"]:
            r = os.path.join(tmp, f"{solver}.txt")
            subprocess.run([mawpf, "solve", "-m", m, "-i", s, "-N", "2", "--solver", solver, "-o", r],
                           check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            if os.path.exists(r):
                out[solver] = open(r).read()
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("outdir")
    p.add_argument("--mawpf")
    a = p.parse_args()
    sets = {"fuzz_map": maps(), "fuzz_scenario": scenarios(), "fuzz_result": results(a.mawpf),
            "fuzz_cli": commands(), "fuzz_tasks": task_files()}
    for harness, seeds in sets.items():
        d = os.path.join(a.outdir, harness)
        os.makedirs(d, exist_ok=True)
        for name, text in seeds.items():
            with open(os.path.join(d, name), "w", newline="") as f:
                f.write(text)
    print(f"corpus: {sum(len(s) for s in sets.values())} seeds in {a.outdir}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes a large random MovingAI map (default 1024 x 1024 cells, 20% blocked,
like random-64-64-20 scaled up) for the time-limit and memory experiments
(scripts/time_limit_table.sh). Maps are never stored in the repository: write
it outside, e.g. /tmp. Same seed, same file.

usage: make_large_map.py [--width 1024] [--height 1024] [--blocked 0.2] [--seed 1] -o FILE
"""
import argparse
import random


def build(width, height, blocked, seed):
    rng = random.Random(seed)
    return ["".join("@" if rng.random() < blocked else "." for _ in range(width)) for _ in range(height)]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--width", type=int, default=1024)
    p.add_argument("--height", type=int, default=1024)
    p.add_argument("--blocked", type=float, default=0.2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("-o", "--output", required=True)
    a = p.parse_args()
    rows = build(a.width, a.height, a.blocked, a.seed)
    with open(a.output, "w") as f:
        f.write(f"type octile\nheight {a.height}\nwidth {a.width}\nmap\n")
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes a small warehouse-like MovingAI map: blocks of shelves separated by
aisles, with open bands at the left and right for stations. The project's own
demo map (examples/warehouse-small.map) is produced by this script, so the
default demo needs no downloaded data.

usage: make_warehouse_map.py [--blocks-x 4] [--blocks-y 3] [--shelf-w 5] [--shelf-h 2]
                             [--aisle 2] [--margin 3] -o FILE
"""
import argparse


def build(blocks_x, blocks_y, shelf_w, shelf_h, aisle, margin):
    width = 2 * margin + blocks_x * shelf_w + (blocks_x + 1) * aisle
    height = blocks_y * shelf_h + (blocks_y + 1) * aisle
    rows = [["."] * width for _ in range(height)]
    for by in range(blocks_y):
        for bx in range(blocks_x):
            x0 = margin + aisle + bx * (shelf_w + aisle)
            y0 = aisle + by * (shelf_h + aisle)
            for y in range(y0, y0 + shelf_h):
                for x in range(x0, x0 + shelf_w):
                    rows[y][x] = "@"
    return width, height, ["".join(r) for r in rows]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--blocks-x", type=int, default=4)
    p.add_argument("--blocks-y", type=int, default=3)
    p.add_argument("--shelf-w", type=int, default=5)
    p.add_argument("--shelf-h", type=int, default=2)
    p.add_argument("--aisle", type=int, default=2)
    p.add_argument("--margin", type=int, default=3)
    p.add_argument("-o", "--output", required=True)
    a = p.parse_args()
    width, height, rows = build(a.blocks_x, a.blocks_y, a.shelf_w, a.shelf_h, a.aisle, a.margin)
    with open(a.output, "w") as f:
        f.write(f"type octile\nheight {height}\nwidth {width}\nmap\n")
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Draws docs/figures/timed-frame.png: the frame of timed trajectories.

Grid cells (col, row) with row 0 at the top as in the map file; the metric
frame of `mawpf export --format timed-*` and Result.timed(): origin at the
map's bottom-left corner, x east, y north, yaw counter-clockwise from +x
(ROS REP 103), cell centre ((col + 0.5), (H - row - 0.5)) * cell_size.
Usage: python3 scripts/timed_frame_figure.py [-o docs/figures/timed-frame.png]
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

W, H = 5, 3
BLOCKED = {(2, 1)}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("-o", "--output", default="docs/figures/timed-frame.png")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for col in range(W):
        for row in range(H):
            x0, y0 = col, H - row - 1
            face = "#555555" if (col, row) in BLOCKED else "white"
            ax.add_patch(plt.Rectangle((x0, y0), 1, 1, facecolor=face, edgecolor="#999999"))
            if (col, row) not in BLOCKED:
                ax.text(x0 + 0.5, y0 + 0.82, f"col {col}, row {row}", ha="center", fontsize=7, color="#666666")
    for row in range(H):
        ax.text(-0.15, H - row - 0.5, f"row {row}", ha="right", va="center", fontsize=8)
    # World axes at the bottom-left corner.
    ax.annotate("", xy=(1.3, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=2.5, color="C3"))
    ax.annotate("", xy=(0, 1.3), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=2.5, color="C2"))
    ax.text(1.35, -0.12, "x (east)", va="center", color="C3")
    ax.text(-0.12, 1.3, "y (north)", ha="right", color="C2")
    ax.plot([0], [0], "ko")
    ax.text(-0.08, -0.2, "origin (0, 0)", fontsize=8, ha="right")
    # The headings of a cell as yaw.
    cx, cy = 0.5, H - 1 - 0.5  # cell (col 0, row 1)
    for degrees, label in [(0, "0"), (90, "π/2"), (180, "π"), (270, "−π/2"), (45, "π/4")]:
        a = math.radians(degrees)
        ax.annotate("", xy=(cx + 0.3 * math.cos(a), cy + 0.3 * math.sin(a)), xytext=(cx, cy),
                    arrowprops=dict(arrowstyle="->", color="C0"))
        ax.text(cx + 0.4 * math.cos(a), cy + 0.4 * math.sin(a), label, fontsize=7, color="C0",
                ha="center", va="center")
    ax.text(1.05, H - 0.45, "yaw of θ = 0, 45, 90, 180, 270°\n(θ > 180° as θ − 360°)", fontsize=7, color="C0",
            va="center")
    # An example: agent at rest at (col 0, row 2) accelerates east, 2 cells, brakes.
    xs = [0.5, 0.5, 1.5, 2.5, 3.5, 4.5]
    ys = [0.5] * 6
    vs = [0, 1, 1, 1, 1, 0]
    ax.plot(xs, ys, "-", color="C1", lw=1.5)
    for k, (x, y, v) in enumerate(zip(xs, ys, vs)):
        ax.plot(x, y, "o", color="C1")
        if k == 0:
            continue  # t=0 (v=0) and t=1 (v=1) share the cell
        label = "t=0, v=0\nt=Δ, v=s/Δ" if k == 1 else f"t={k}Δ\nv={'s/Δ' if v else '0'}"
        ax.text(x, y - 0.33, label, ha="center", fontsize=7, color="C1")
    ax.text(2.5, -0.75, "cell centre = ((col + 0.5), (H − row − 0.5)) · s    (s = cell size, Δ = step time, H = 3 here)",
            ha="center", fontsize=9)
    ax.set_xlim(-1.3, W + 0.3)
    ax.set_ylim(-1.2, H + 0.3)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("Timed trajectories: REP 103 frame over the grid (row 0 at the top)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

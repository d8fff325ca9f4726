#!/usr/bin/env python3
"""A notebook-style tour of the Python module (run it as a script, or cell by
cell in Jupyter: each "# %%" starts a cell).

  python3 -m venv --system-site-packages .venv && .venv/bin/pip install --no-build-isolation .
  .venv/bin/python examples/python_quickstart.py [--maps ../shared/maps] [--out out/python-example]

It solves a benchmark instance with LaCAM, checks the plan with the
validator, plots the paths with matplotlib, writes the result file, the viewer
page and the robots' timed trajectories (REP 103 frame).
"""
# %% Setup
import argparse
import json
import os
import pathlib

import matplotlib

matplotlib.use("Agg")  # a file, no window; drop this line in a notebook
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mawpf  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--maps", default=os.environ.get("MAWPF_MAPS", "../shared/maps"))
parser.add_argument("--map", default="warehouse-10-20-10-2-2")
parser.add_argument("--agents", type=int, default=30)
parser.add_argument("--out", default="out/python-example")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
map_path = pathlib.Path(args.maps) / f"{args.map}.map"

# %% A random instance (the same as `mawpf gen`), then a solve (the same as `mawpf solve`)
starts, goals = mawpf.generate(map_path, args.agents, seed=1, output=out / "instance.scen")
res = mawpf.solve(map=map_path, scen=out / "instance.scen", agents=args.agents, solver="lacam",
                  time_limit=10.0, seed=0, vmax=2, trot=2, follower="forbid")
print(f"solved={res.solved} status={res.status} soc={res.soc} soc_lb={res.soc_lb} "
      f"makespan={res.makespan} comp_time={res.comp_time_ms:.0f} ms")
assert res.solved, "no plan within the time limit: try fewer agents"

# %% The validator is the oracle: check the plan, in memory and as a written file
print("in memory:", res.validate())
res.write(out / "result.txt")
print("result file:", mawpf.validate(map=map_path, result=out / "result.txt", scen=out / "instance.scen"))

# %% The plan: an array (makespan + 1, agents, 4) of x, y, heading degrees, v
plan = res.plan
print("plan", plan.shape, plan.dtype, "- agent 0 at t=0..3:", plan[:4, 0].tolist())

# %% Plot the paths over the map (row 0 at the top, as in the map file)
grid = res.grid
fig, ax = plt.subplots(figsize=(10, 10 * grid.height / grid.width))
ax.imshow(~grid.passable, cmap="Greys", origin="upper", vmin=0, vmax=1.5)
colors = plt.cm.tab20(np.linspace(0, 1, res.agents))
for i in range(res.agents):
    ax.plot(plan[:, i, 0], plan[:, i, 1], "-", color=colors[i], lw=1.2)
    ax.plot(*plan[0, i, :2], "o", color=colors[i], ms=4)
    ax.plot(*plan[-1, i, :2], "*", color=colors[i], ms=8)
ax.set_title(f"{args.map}: {res.agents} agents, LaCAM, SoC {res.soc} (LB {res.soc_lb}), makespan {res.makespan}")
ax.set_xticks([])
ax.set_yticks([])
fig.tight_layout()
fig.savefig(out / "paths.png", dpi=110)
print("wrote", out / "paths.png")

# %% The viewer page (the same page as `mawpf view`): open it in a browser
res.write_viewer(out / "plan.html", title=f"{args.map}, {res.agents} agents")
print("wrote", out / "plan.html")

# %% Timed trajectories for robots: 0.8 m cells, 0.5 s steps
timed = res.timed(cell_size=0.8, step_time=0.5)  # (agents, makespan + 1, 6): t, x, y, yaw, v, omega
t, x, y, yaw, v, omega = timed[0].T
print(f"agent 0: {len(t)} waypoints, top speed {v.max():.2f} m/s, top turn rate {np.abs(omega).max():.2f} rad/s")
doc = {"cell_size": 0.8, "step_time": 0.5, "fields": ["t", "x", "y", "yaw", "v", "omega"],
       "agents": [a.tolist() for a in timed]}
(out / "timed.json").write_text(json.dumps(doc))
print("wrote", out / "timed.json")

# %% In memory: a map from strings, starts and goals from arrays (x, y, heading degrees)
small = mawpf.solve(["......", ".@@@@.", "......"], starts=[[0, 0, 0], [5, 2, 180]],
                    goals=[[5, 0, 0], [0, 2, 180]], solver="pp")
print("in-memory corridor:", small.status, "soc", small.soc, small.validate())

# %% Lifelong (SPEC 8): the same fleet keeps getting errands; throughput = tasks per step
tasks = mawpf.generate_tasks(map_path, 2000, seed=1, output=out / "tasks.txt")
fleet = mawpf.lifelong(map_path, out / "instance.scen", res.agents, out / "tasks.txt", steps=300, seed=1)
print(f"lifelong: {fleet.tasks_finished} tasks in {fleet.steps} steps (throughput {fleet.throughput:.2f}),"
      f" mean step {fleet.step_ms.mean():.1f} ms, {fleet.validate()}")
fleet.write_viewer(out / "lifelong.html", title=f"{args.map}, {res.agents} agents, lifelong")
print("wrote", out / "lifelong.html")

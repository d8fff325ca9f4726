"""Timed trajectories: res.timed and `mawpf export --format timed-*`, converted back to the grid plan."""
import csv
import io
import json
import math

import numpy as np
import pytest

import mawpf
from conftest import make_scen, run


def grid_plan_from_timed(timed, height, cell_size, step_time):
    """The inverse of the documented frame, written here independently of the C++ code."""
    x, y, yaw, v = timed[..., 1], timed[..., 2], timed[..., 3], timed[..., 4]
    col = np.floor(x / cell_size).astype(int)
    row = height - 1 - np.floor(y / cell_size).astype(int)
    degrees = np.mod(np.round(np.degrees(yaw), 6), 360.0)
    speed = np.round(v * step_time / cell_size).astype(int)
    return np.stack([col, row, degrees, speed], axis=-1).transpose(1, 0, 2)  # (steps, agents, 4)


@pytest.mark.parametrize("cell_size,step_time,trot", [(1.0, 1.0, 2), (0.8, 0.25, 2), (1.5, 0.4, 4)])
def test_timed_converts_back_to_the_plan(maps, scen_dir, cell_size, step_time, trot):
    scen = make_scen(maps, scen_dir, "warehouse-10-20-10-2-2", 40)
    res = mawpf.solve(maps / "warehouse-10-20-10-2-2.map", scen, 40, trot=trot)
    assert res.solved
    timed = res.timed(cell_size, step_time)
    steps = res.makespan + 1
    assert timed.shape == (40, steps, 6)
    np.testing.assert_allclose(timed[:, :, 0], np.broadcast_to(np.arange(steps) * step_time, (40, steps)))
    back = grid_plan_from_timed(timed, res.grid.height, cell_size, step_time)
    np.testing.assert_array_equal(back, res.plan)
    # Cell centres, yaw in (-pi, pi].
    assert np.allclose(np.mod(timed[..., 1] / cell_size, 1.0), 0.5)
    assert (timed[..., 3] > -math.pi).all() and (timed[..., 3] <= math.pi + 1e-12).all()
    # v and omega over [t_k, t_k+1) take waypoint k exactly to waypoint k+1.
    cur, nxt = timed[:, :-1], timed[:, 1:]
    np.testing.assert_allclose(nxt[..., 1], cur[..., 1] + cur[..., 4] * step_time * np.cos(cur[..., 3]), atol=1e-9)
    np.testing.assert_allclose(nxt[..., 2], cur[..., 2] + cur[..., 4] * step_time * np.sin(cur[..., 3]), atol=1e-9)
    turned = np.angle(np.exp(1j * (cur[..., 3] + cur[..., 5] * step_time - nxt[..., 3])))
    np.testing.assert_allclose(turned, 0, atol=1e-9)
    assert (timed[:, -1, 5] == 0).all()
    assert np.abs(timed[..., 5]).max() <= (math.pi / 2) / trot / step_time + 1e-12


def test_cli_timed_exports_match_the_module(maps, scen_dir, tmp_path, binary):
    map_path = maps / "random-32-32-20.map"
    scen = make_scen(maps, scen_dir, "random-32-32-20", 20)
    res = mawpf.solve(map_path, scen, 20)
    result = tmp_path / "r.txt"
    res.write(result)
    timed = res.timed(0.5, 0.2)

    proc = run(binary, "export", "--format", "timed-json", "--cell-size", 0.5, "--step-time", 0.2, "-m", map_path, result)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["format"] == "mawpf-timed-trajectory" and doc["fields"] == ["t", "x", "y", "yaw", "v", "omega"]
    assert doc["frame"]["cell_size"] == 0.5 and doc["frame"]["map_height"] == 32
    from_json = np.array([a["waypoints"] for a in doc["agents"]])
    np.testing.assert_allclose(from_json, timed, atol=1e-12)

    proc = run(binary, "export", "--format", "timed-csv", "--cell-size", 0.5, "--step-time", 0.2, "-m", map_path, result)
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert len(rows) == 20 * (res.makespan + 1)
    from_csv = np.array([[float(r[k]) for k in ("t", "x", "y", "yaw", "v", "omega")] for r in rows]).reshape(timed.shape)
    np.testing.assert_allclose(from_csv, timed, atol=1e-8)
    back = grid_plan_from_timed(from_csv, 32, 0.5, 0.2)
    np.testing.assert_array_equal(back, res.plan)


def test_timed_bad_input(maps, scen_dir, tmp_path, binary):
    map_path = maps / "random-32-32-10.map"
    scen = make_scen(maps, scen_dir, "random-32-32-10", 5)
    res = mawpf.solve(map_path, scen, 5)
    with pytest.raises(ValueError, match="cell size must be a positive"):
        res.timed(0.0, 1.0)
    with pytest.raises(ValueError, match="step time must be a positive"):
        res.timed(1.0, -2.0)
    result = tmp_path / "r.txt"
    res.write(result)
    proc = run(binary, "export", "--format", "json", "--cell-size", 2, "-m", map_path, result)
    assert proc.returncode == 2 and "apply to --format timed-json and timed-csv only" in proc.stderr
    proc = run(binary, "export", "--format", "timed-csv", "--step-time", 0, "-m", map_path, result)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1

"""mawpf.solve on the benchmark maps: every solver, plan shape, validity, the CLI's plan."""
import numpy as np
import pytest

import mawpf
from conftest import make_scen, run

SOLVERS = ["lacam", "pibt", "pp", "lns2"]


def check_plan(res, agents):
    """Shape, Q_0 = starts, Q_k = goals, speeds and headings in the model, validator ok."""
    assert res.solved and res.status == "solved"
    plan = res.plan
    assert plan.shape == (res.makespan + 1, agents, 4)
    assert plan.dtype == np.int32
    np.testing.assert_array_equal(plan[0], res.starts)
    np.testing.assert_array_equal(plan[-1], res.goals)
    assert (plan[:, :, 3] >= 0).all() and (plan[:, :, 3] <= res.vmax).all()
    assert ((plan[:, :, 2] % (90 // res.trot)) == 0).all()
    ok, message = res.validate()
    assert ok, message
    assert res.soc >= res.soc_lb > 0
    assert res.comp_time_ms > 0


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("name,agents", [("random-32-32-10", 20), ("warehouse-10-20-10-2-2", 20)])
def test_each_solver_solves_and_validates(maps, scen_dir, tmp_path, solver, name, agents):
    scen = make_scen(maps, scen_dir, name, agents)
    res = mawpf.solve(map=maps / f"{name}.map", scen=scen, agents=agents, solver=solver, time_limit=20.0)
    check_plan(res, agents)
    assert res.solver == solver
    out = tmp_path / "r.txt"
    res.write(out)
    ok, message = mawpf.validate(map=maps / f"{name}.map", result=out, scen=scen)
    assert ok, message
    assert message == f"valid: agents={agents} solved=1 soc={res.soc} makespan={res.makespan}"


@pytest.mark.parametrize("solver", SOLVERS)
def test_same_plan_and_file_as_the_cli(maps, scen_dir, tmp_path, binary, solver):
    map_path = maps / "random-32-32-20.map"
    scen = make_scen(maps, scen_dir, "random-32-32-20", 15, seed=3)
    cli_out = tmp_path / "cli.txt"
    proc = run(binary, "solve", "-m", map_path, "-i", scen, "-N", 15, "--solver", solver, "--seed", 7,
               "-t", 20, "-o", cli_out)
    assert proc.returncode == 0, proc.stderr
    res = mawpf.solve(map=str(map_path), scen=str(scen), agents=15, solver=solver, seed=7, time_limit=20)
    py_out = tmp_path / "py.txt"
    res.write(py_out)

    timing = ("comp_time=", "collisions_over_time=", "first_solution_ms=", "read_time=", "tables_ms=",
              "start_distances_ms=")

    def keyed(path):
        # Every line but the timings is the same.
        return [line for line in path.read_text().splitlines() if not line.startswith(timing)]

    assert keyed(py_out) == keyed(cli_out)


def test_result_file_keys_and_stats(maps, scen_dir):
    scen = make_scen(maps, scen_dir, "random-32-32-10", 30)
    res = mawpf.solve(maps / "random-32-32-10.map", scen, 30)
    text = res.to_text()
    assert "agents=30\n" in text and "solver=lacam\n" in text and "solved=1\n" in text
    assert f"soc={res.soc}\n" in text and f"makespan={res.makespan}\n" in text
    assert res.stats["status"] == "solved" and res.stats["seed"] == "0"
    assert res.stats["horizon"] == "6"  # the CLI's default --horizon, decided in one place
    assert res.stats["scen_file"] == str(scen)


def test_in_memory_map_from_rows_and_from_array(tmp_path):
    rows = ["......", ".@@@@.", "......"]
    starts = [[0, 0, 0], [5, 2, 180]]
    goals = [[5, 0, 0], [0, 2, 180]]
    a = mawpf.solve(rows, starts=starts, goals=goals, solver="pp")
    passable = np.array([[c == "." for c in r] for r in rows])
    b = mawpf.solve(passable, starts=np.array(starts), goals=np.array(goals), solver="pp")
    grid = mawpf.Grid(rows, name="corridor.map")
    c = mawpf.solve(grid, starts=starts, goals=goals, solver="pp")
    for res in (a, b, c):
        check_plan(res, 2)
        assert res.grid.width == 6 and res.grid.height == 3
        np.testing.assert_array_equal(res.grid.passable, passable)
    np.testing.assert_array_equal(a.plan, b.plan)
    np.testing.assert_array_equal(a.plan, c.plan)
    assert "map_file=in-memory\n" in a.to_text() and "map_file=corridor.map\n" in c.to_text()
    # The written result validates against the same map as a file.
    map_file = tmp_path / "corridor.map"
    map_file.write_text("type octile\nheight 3\nwidth 6\nmap\n" + "\n".join(rows) + "\n")
    c.write(tmp_path / "r.txt")
    assert mawpf.validate(map_file, tmp_path / "r.txt")[0]


def test_generate_matches_the_cli_and_feeds_solve(maps, tmp_path, binary):
    map_path = maps / "room-32-32-4.map"
    starts, goals = mawpf.generate(map_path, 40, seed=5, output=tmp_path / "py.scen")
    proc = run(binary, "gen", "-m", map_path, "-N", 40, "--seed", 5, "-o", tmp_path / "cli.scen")
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "py.scen").read_text() == (tmp_path / "cli.scen").read_text()
    assert starts.shape == (40, 4) and goals.shape == (40, 4)
    again, _ = mawpf.generate(str(map_path), 40, seed=5)
    np.testing.assert_array_equal(starts, again)
    res = mawpf.solve(map_path, starts=starts, goals=goals)
    check_plan(res, 40)
    np.testing.assert_array_equal(res.starts, starts)
    np.testing.assert_array_equal(res.goals, goals)
    # The in-memory instance is the scenario's: the same plan as from the file.
    from_file = mawpf.solve(map_path, tmp_path / "py.scen", 40)
    np.testing.assert_array_equal(res.plan, from_file.plan)


def test_viewer_page(maps, scen_dir, tmp_path):
    scen = make_scen(maps, scen_dir, "random-32-32-10", 30)
    res = mawpf.solve(maps / "random-32-32-10.map", scen, 30, solver="pibt")
    res.write_viewer(tmp_path / "plan.html", title="pytest page")
    html = (tmp_path / "plan.html").read_text()
    assert html.startswith("<!DOCTYPE html>") or html.lstrip().lower().startswith("<!doctype html>")
    assert "pytest page" in html

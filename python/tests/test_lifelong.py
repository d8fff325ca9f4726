"""mawpf.lifelong and mawpf.generate_tasks: the CLI's run and files, in-memory input, errors."""
import numpy as np
import pytest

import mawpf
from conftest import make_scen, run

MAP = "warehouse-10-20-10-2-2"


@pytest.fixture(scope="module")
def setup(maps, scen_dir):
    scen = make_scen(maps, scen_dir, MAP, 30)
    tasks = scen_dir / f"{MAP}.tasks"
    rows = mawpf.generate_tasks(maps / f"{MAP}.map", 400, seed=3, output=tasks)
    return maps / f"{MAP}.map", scen, tasks, rows


def test_generate_tasks_matches_the_cli(setup, binary, tmp_path):
    map_path, _, tasks, rows = setup
    assert rows.shape == (400, 2) and rows.dtype == np.int32
    assert (rows[1:] != rows[:-1]).any(axis=1).all()  # no two consecutive tasks equal
    cli_tasks = tmp_path / "cli.tasks"
    assert run(binary, "gen-tasks", "-m", map_path, "--count", 400, "--seed", 3, "-o", cli_tasks).returncode == 0
    assert cli_tasks.read_text() == tasks.read_text()
    grid = mawpf.Grid.load(map_path)
    assert grid.passable[rows[:, 1], rows[:, 0]].all()


def test_lifelong_from_files_is_the_cli_run(setup, binary, tmp_path):
    map_path, scen, tasks, _ = setup
    res = mawpf.lifelong(map_path, scen, 30, tasks, steps=120, seed=5)
    assert res.solved and res.steps == 120 and res.agents == 30
    assert res.plan.shape == (121, 30, 4)
    np.testing.assert_array_equal(res.plan[0], res.starts)
    assert res.tasks_finished == sum(res.finished_per_agent) > 0
    assert res.throughput == pytest.approx(res.tasks_finished / 120)
    assert res.step_ms.shape == (120,) and (res.step_ms >= 0).all()
    assert res.stats["tasks_finished"] == str(res.tasks_finished)
    ok, message = res.validate()
    assert ok, message
    out = tmp_path / "py.txt"
    res.write(out)
    cli_out = tmp_path / "cli.txt"
    done = run(binary, "lifelong", "-m", map_path, "-i", scen, "-N", 30, "--tasks", tasks, "--steps", 120,
               "--seed", 5, "-o", cli_out)
    assert done.returncode == 0, done.stderr

    def plan_lines(path):  # timing keys differ between runs; the plan and the counts must not
        keep = ("solution=", "tasks_finished=", "throughput=", "starts=", "agents=", "steps=")
        return [line for line in path.read_text().splitlines() if line.startswith(keep)]

    assert plan_lines(out) == plan_lines(cli_out)
    checked = run(binary, "validate", "-m", map_path, out, "-i", scen, "--tasks", tasks)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    page = tmp_path / "page.html"
    res.write_viewer(page)
    assert "finished" in page.read_text()


def test_lifelong_in_memory_and_options(setup):
    map_path, _, _, rows = setup
    grid = mawpf.Grid.load(map_path)
    _, first = np.unique(rows, axis=0, return_index=True)
    starts = rows[np.sort(first)[:10]]  # ten distinct passable cells
    res = mawpf.lifelong(grid, starts=starts, tasks=rows[10:], steps=60, vmax=1, trot=1, no_unstick=True,
                         horizon=4)
    assert res.solved and res.vmax == 1 and res.trot == 1
    assert res.stats["unstick"] == "0" and res.stats["horizon"] == "4"
    ok, message = res.validate()
    assert ok, message
    default = mawpf.lifelong(grid, starts=starts, tasks=rows[10:], steps=60, vmax=1, trot=1, no_unstick=False)
    assert default.stats["unstick"] == "1"
    np.testing.assert_array_equal(res.tasks, rows[10:])


def test_lifelong_bad_input_raises_the_cli_message(setup, binary, tmp_path):
    map_path, scen, tasks, rows = setup
    bad = tmp_path / "bad.tasks"
    bad.write_text("tasks 1\n1 1\n0 0 0\n")
    with pytest.raises(ValueError) as py_error:
        mawpf.lifelong(map_path, scen, 30, bad, steps=10)
    done = run(binary, "lifelong", "-m", map_path, "-i", scen, "-N", 30, "--tasks", bad, "--steps", 10,
               "-o", tmp_path / "r.txt")
    assert done.returncode == 2
    assert str(py_error.value) in done.stderr
    with pytest.raises(ValueError, match="steps"):
        mawpf.lifelong(map_path, scen, 30, tasks, steps=0)
    with pytest.raises(ValueError, match="horizon"):
        mawpf.lifelong(map_path, scen, 30, tasks, steps=10, horizon=99)
    with pytest.raises(ValueError, match="no-such-flag"):
        mawpf.lifelong(map_path, scen, 30, tasks, steps=10, no_such_flag=1)
    with pytest.raises(ValueError, match="blocked"):
        grid = mawpf.Grid.load(map_path)
        blocked = np.argwhere(~grid.passable)[0]
        mawpf.lifelong(grid, starts=rows[:2], tasks=[[blocked[1], blocked[0]]], steps=5)
    with pytest.raises(ValueError, match="tasks"):
        mawpf.lifelong(map_path, scen, 30, steps=5)

"""Bad input raises ValueError with the CLI's one line; options are the CLI's."""
import numpy as np
import pytest

import mawpf
from conftest import make_scen, run

ROWS = ["......", ".@@@@.", "......"]


def cli_error(binary, *args) -> str:
    proc = run(binary, *args)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    line = proc.stderr.strip()
    assert "\n" not in line and line.startswith("error: ")
    return line[len("error: "):]


def test_missing_map_file_same_message_as_cli(maps, scen_dir, tmp_path, binary):
    scen = make_scen(maps, scen_dir, "random-32-32-10", 5)
    missing = tmp_path / "nope.map"
    with pytest.raises(ValueError) as err:
        mawpf.solve(missing, scen, 5)
    assert str(err.value) == cli_error(binary, "solve", "-m", missing, "-i", scen, "-N", 5, "-o", tmp_path / "r")


def test_bad_scenario_line_same_message_as_cli(maps, tmp_path, binary):
    scen = tmp_path / "bad.scen"
    scen.write_text("version 1\n0\trandom-32-32-10.map\t32\t32\t1\t1\tx\t2\t3\n")
    map_path = maps / "random-32-32-10.map"
    with pytest.raises(ValueError) as err:
        mawpf.solve(map_path, scen, 1)
    assert str(err.value) == cli_error(binary, "solve", "-m", map_path, "-i", scen, "-N", 1, "-o", tmp_path / "r")
    assert f"{scen}:2:" in str(err.value)


def test_too_many_agents_same_message_as_cli(maps, scen_dir, tmp_path, binary):
    scen = make_scen(maps, scen_dir, "random-32-32-10", 5)
    map_path = maps / "random-32-32-10.map"
    with pytest.raises(ValueError) as err:
        mawpf.solve(map_path, scen, 6)
    assert str(err.value) == cli_error(binary, "solve", "-m", map_path, "-i", scen, "-N", 6, "-o", tmp_path / "r")


def test_wrong_options_raise_as_in_the_cli(maps, scen_dir, tmp_path, binary):
    scen = make_scen(maps, scen_dir, "random-32-32-10", 5)
    map_path = maps / "random-32-32-10.map"
    base = ["solve", "-m", map_path, "-i", scen, "-N", 5, "-o", tmp_path / "r"]
    cases = [
        ({"solver": "pp", "horizon": 3}, ["--solver", "pp", "--horizon", "3"]),
        ({"solver": "astar"}, ["--solver", "astar"]),
    ]
    for options, flags in cases:
        with pytest.raises(ValueError) as err:
            mawpf.solve(map_path, scen, 5, **options)
        assert str(err.value) == cli_error(binary, *base, *flags), options
    # Parse errors: the CLI adds "(see mawpf --help)", the module does not.
    # Keywords become "--name=value" flags.
    # Strict number checks (--vmax, -t) are parse errors too.
    for options, flags in [({"horizon": 99}, ["--horizon=99"]), ({"follower": "maybe"}, ["--follower=maybe"]),
                           ({"no_such_option": 1}, ["--no-such-option=1"]), ({"vmax": 0}, ["--vmax", "0"]),
                           ({"time_limit": -1}, ["-t", "-1"])]:
        with pytest.raises(ValueError) as err:
            mawpf.solve(map_path, scen, 5, **options)
        assert str(err.value) + " (see mawpf --help)" == cli_error(binary, *base, *flags), options
    with pytest.raises(ValueError, match="does not apply to --solver lacam"):
        mawpf.solve(map_path, scen, 5, refine=True)
    with pytest.raises(ValueError, match="agents is required"):
        mawpf.solve(map_path, scen)


@pytest.mark.parametrize(
    "starts,goals,match",
    [
        ([[1, 1, 0]], [[5, 0, 0]], r"starts/goals:1: start \(1,1\) is on a blocked cell"),
        ([[0, 0, 0], [0, 0, 90]], [[5, 0, 0], [5, 2, 0]], "starts/goals:2: agent 1 starts on the same cell"),
        ([[0, 0, 45]], [[5, 0, 0]], "not a multiple of 90/Trot"),
        ([[9, 0, 0]], [[5, 0, 0]], "outside the map"),
        ([[0.5, 0, 0]], [[5, 0, 0]], "whole numbers"),
        ([[0, 0, 0, 1]], [[5, 0, 0, 0]], "v must be 0"),
        ([[0, 0, 0]], [[5, 0, 0], [5, 2, 0]], "differ in length"),
        ([[0, 0]], [[5, 0, 0]], "headings for both"),
    ],
)
def test_bad_in_memory_instances(starts, goals, match):
    with pytest.raises(ValueError, match=match):
        mawpf.solve(ROWS, starts=starts, goals=goals, trot=1)


def test_bad_grids():
    with pytest.raises(ValueError, match=r"grid rows:2: row has 3 characters, expected 6"):
        mawpf.Grid(["......", "..."])
    with pytest.raises(ValueError, match="invalid map character 'x' at column 2"):
        mawpf.Grid(["..x..."])
    with pytest.raises(ValueError, match="2-D array"):
        mawpf.Grid(np.ones(5, dtype=bool))
    unreachable = ["..@..", "..@.."]
    with pytest.raises(ValueError, match="goal of agent 0 is not reachable"):
        mawpf.solve(unreachable, starts=[[0, 0]], goals=[[4, 0]])


def test_options_reach_the_solver(maps, scen_dir):
    map_path = maps / "random-32-32-10.map"
    scen = make_scen(maps, scen_dir, "random-32-32-10", 30)
    res = mawpf.solve(map_path, scen, 30, horizon=3, sort_k=4, no_prune=True)
    assert res.solved and res.stats["horizon"] == "3" and res.stats["macro"] == "0"
    assert res.validate()[0]
    macro = mawpf.solve(map_path, scen, 30, macro=True, time_limit=0.3)  # solved or not, the flag arrived
    assert macro.stats["macro"] == "1" and macro.validate()[0]
    if not macro.solved:  # an unsolved result: no plan, no waypoints
        assert macro.plan.shape == (0, 30, 4) and macro.status == "timeout"
        with pytest.raises(ValueError, match="no plan"):
            macro.timed()
    few = make_scen(maps, scen_dir, "random-32-32-10", 10)
    classic = mawpf.solve(map_path, few, 10, solver="lacam", pibt_variant="classic")
    multistep = mawpf.solve(map_path, few, 10, solver="lacam")
    assert classic.solved and classic.validate()[0] and multistep.solved
    assert classic.stats["generator_calls"] != multistep.stats["generator_calls"] or \
        not np.array_equal(classic.plan, multistep.plan)
    slow = mawpf.solve(map_path, scen, 30, vmax=1, trot=1, follower="allow")
    assert (slow.vmax, slow.trot, slow.follower) == (1, 1, "allow")
    assert slow.solved and slow.plan[:, :, 3].max() <= 1 and (slow.plan[:, :, 2] % 90 == 0).all()
    assert "follower=allow\n" in slow.to_text() and slow.validate()[0]
    fine = mawpf.solve(map_path, scen, 30, trot=4)
    assert fine.plan.dtype == np.float64  # 22.5-degree headings
    assert fine.solved and fine.validate()[0]
    lns = mawpf.solve(map_path, scen, 30, solver="lns2", neighborhood="random", neighbor_size=4)
    assert lns.solved and lns.validate()[0]
    # The same seed gives the same plan; False for a flag is the default.
    a = mawpf.solve(map_path, scen, 30, solver="pp", seed=4, pp_restarts=False)
    b = mawpf.solve(map_path, scen, 30, solver="pp", seed=4)
    np.testing.assert_array_equal(a.plan, b.plan)
    # --threads changes the warm-up, not the plan.
    one = mawpf.solve(map_path, scen, 30, threads=1)
    np.testing.assert_array_equal(one.plan, res_default(map_path, scen).plan)
    with pytest.raises(ValueError, match="--threads"):
        mawpf.solve(map_path, scen, 30, threads=0)


def res_default(map_path, scen):
    return mawpf.solve(map_path, scen, 30)


def test_validate_reports_violations_and_unreadable_files(maps, scen_dir, tmp_path):
    map_path = maps / "random-32-32-10.map"
    scen = make_scen(maps, scen_dir, "random-32-32-10", 10)
    res = mawpf.solve(map_path, scen, 10)
    good = tmp_path / "good.txt"
    res.write(good)
    lines = good.read_text().splitlines()
    # Swap the last configuration for the first: the plan no longer ends at the goals.
    first = next(i for i, l in enumerate(lines) if l.startswith("0:"))
    lines[-1] = f"{res.makespan}:" + lines[first].split(":", 1)[1]
    bad = tmp_path / "bad.txt"
    bad.write_text("\n".join(lines) + "\n")
    ok, message = mawpf.validate(map_path, bad)
    assert not ok and message.startswith("invalid: ")
    with pytest.raises(ValueError, match="cannot open file"):
        mawpf.validate(map_path, tmp_path / "missing.txt")

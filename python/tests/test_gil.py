"""The solve releases the GIL: Python threads run during it and two solves overlap.

The development machine is shared (2 cores, often a load of 10 or more), so a
CPU-bound pair of solves cannot show that they ran at the same time: the
process gets the same CPU share either way. The timing test therefore uses a
workload bound by wall time: LNS2 with --refine improves its plan until the
time limit (1 s), whatever CPU it gets. Two such solves on two threads take
about one time limit when the GIL is released and two when it is held.
"""
import threading
import time

import pytest

import mawpf
from conftest import make_scen

LIMIT = 1.0


@pytest.fixture(scope="module")
def instance(maps, scen_dir):
    return maps / "random-32-32-10.map", make_scen(maps, scen_dir, "random-32-32-10", 30)


def refine_for_the_time_limit(instance, results):
    map_path, scen = instance
    res = mawpf.solve(map_path, scen, 30, solver="lns2", refine=True, time_limit=LIMIT)
    results.append(res)


def test_python_runs_while_a_solve_runs(instance):
    results = []
    worker = threading.Thread(target=refine_for_the_time_limit, args=(instance, results))
    ticks = 0
    worker.start()
    while worker.is_alive():  # with the GIL held by the solve this loop could not run
        ticks += 1
        time.sleep(0.001)
    worker.join()
    assert results and results[0].solved and results[0].validate()[0]
    assert ticks >= 50, f"the main thread ran only {ticks} times during a {LIMIT} s solve"


def test_two_threads_take_about_the_time_of_one(instance):
    results = []
    start = time.perf_counter()
    refine_for_the_time_limit(instance, results)
    refine_for_the_time_limit(instance, results)
    sequential = time.perf_counter() - start
    threads = [threading.Thread(target=refine_for_the_time_limit, args=(instance, results)) for _ in range(2)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - start
    assert len(results) == 4 and all(r.solved and r.validate()[0] for r in results)
    # Each solve runs until the limit less its output reserve (SPEC 7): 40 ms
    # and 260 ns a state of the plan, well under 10 ms more for 30 agents.
    assert sequential >= 2 * (LIMIT - 0.05)
    # About one time limit (plus the setup of each solve), far from two.
    assert parallel < 0.75 * sequential, f"parallel {parallel:.2f} s, sequential {sequential:.2f} s"

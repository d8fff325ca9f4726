"""mawpf: multi-agent warehouse pathfinding for differential-drive AGVs.

The C++ planner (headings, speeds, Trot steps per 90-degree turn, follower
collisions) as a Python module. ``solve`` takes the options of ``mawpf solve``
as keywords (``time_limit=5``, ``horizon=4``, ``no_prune=True``); the CLI's
own parser reads them, so names, defaults and checks are the CLI's. Bad input
raises ``ValueError`` with the CLI's one-line message. See docs/python.md.
"""
from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from ._mawpf import (Grid, LifelongResult, Result, _generate, _generate_tasks, _lifelong_files,
                     _lifelong_memory, _load_tasks, _run_cli, _solve_files, _solve_memory)

__all__ = ["Grid", "Result", "LifelongResult", "solve", "lifelong", "validate", "generate",
           "generate_tasks", "run_cli"]

PathLike = Union[str, "os.PathLike[str]"]


def _flag_args(options: dict) -> list:
    """Keywords -> `mawpf solve` flags: time_limit=5 -> --time-limit=5, macro=True -> --macro."""
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            args.append(f"{flag}={'true' if value else 'false'}")
        elif value is None:
            raise ValueError(f"{flag}: None is not a value")
        else:
            args.append(f"{flag}={value}")
    return args


def _is_path(value: Any) -> bool:
    return isinstance(value, (str, os.PathLike))


def _as_grid(map: Any) -> Grid:
    if isinstance(map, Grid):
        return map
    if _is_path(map):
        return Grid.load(os.fspath(map))
    if isinstance(map, np.ndarray):
        return Grid(map.astype(bool))
    return Grid(list(map))


def solve(map: Any, scen: Optional[PathLike] = None, agents: Optional[int] = None, *,
          starts: Any = None, goals: Any = None, **options: Any) -> Result:
    """Solves an instance as ``mawpf solve`` does; the GIL is released meanwhile.

    Either ``map`` and ``scen`` are files and ``agents`` the first N lines,
    or ``starts`` and ``goals`` are arrays of rows (x, y) or (x, y, heading
    degrees) and ``map`` is a file, a ``Grid``, a list of row strings or a
    boolean array [row, column]. Keywords are ``mawpf solve``'s flags:
    solver, time_limit, seed, vmax, trot, follower, verbose and the solver
    options (horizon, sort_k, no_prune, macro, neighborhood, ...).
    """
    args = _flag_args(options)
    if scen is not None:
        if starts is not None or goals is not None:
            raise ValueError("give either scen or starts and goals, not both")
        if not _is_path(map):
            raise ValueError("with scen, map must be a map file")
        if agents is None:
            raise ValueError("-N: agents is required with scen")
        return _solve_files(os.fspath(map), os.fspath(scen), int(agents), args)
    if starts is None or goals is None:
        raise ValueError("give scen (and agents), or starts and goals")
    starts_array = np.asarray(starts, dtype=float)
    goals_array = np.asarray(goals, dtype=float)
    if agents is not None and agents != len(starts_array):
        raise ValueError(f"agents={agents} but starts has {len(starts_array)} rows")
    return _solve_memory(_as_grid(map), starts_array, goals_array, args)


def lifelong(map: Any, scen: Optional[PathLike] = None, agents: Optional[int] = None,
             tasks: Any = None, *, steps: int, starts: Any = None, **options: Any) -> LifelongResult:
    """Runs a lifelong fleet as ``mawpf lifelong`` does (SPEC 8); the GIL is released meanwhile.

    Either ``map`` and ``scen`` are files and ``agents`` the first N lines, or
    ``starts`` is an array of rows (x, y) or (x, y, heading degrees) and ``map``
    is a file, a ``Grid``, a list of row strings or a boolean array. ``tasks``
    is a task file or an array of rows (x, y) in hand-out order. ``steps`` is T.
    Keywords are ``mawpf lifelong``'s flags: seed, vmax, trot, follower,
    step_time (ms), horizon, prefetch, table_cache_mb, max_fallback,
    stuck_window, no_unstick, step_calls, subtree_budget, best_first, planner, window, window_nodes,
    commit.
    """
    if tasks is None:
        raise ValueError("--tasks: tasks (a task file or an array of rows x, y) is required")
    args = _flag_args(dict(options, steps=steps))
    if scen is not None:
        if starts is not None:
            raise ValueError("give either scen or starts, not both")
        if not _is_path(map):
            raise ValueError("with scen, map must be a map file")
        if agents is None:
            raise ValueError("-N: agents is required with scen")
        if not _is_path(tasks):
            raise ValueError("with scen, tasks must be a task file")
        return _lifelong_files(os.fspath(map), os.fspath(scen), int(agents), os.fspath(tasks), args)
    if starts is None:
        raise ValueError("give scen (and agents), or starts")
    starts_array = np.asarray(starts, dtype=float)
    if agents is not None and agents != len(starts_array):
        raise ValueError(f"agents={agents} but starts has {len(starts_array)} rows")
    grid = _as_grid(map)
    if _is_path(tasks):
        tasks_rows = _load_tasks(os.fspath(tasks), grid)  # the task file reader of the CLI
    else:
        tasks_rows = np.asarray(tasks, dtype=float)
    return _lifelong_memory(grid, starts_array, tasks_rows, args)


def generate_tasks(map: Any, count: int, seed: int = 0, output: Optional[PathLike] = None) -> np.ndarray:
    """Tasks as ``mawpf gen-tasks`` makes them: array (count, 2) of cells x, y.

    With ``output`` the task file is written too (the same file as ``mawpf gen-tasks -o``).
    """
    return _generate_tasks(_as_grid(map), int(count), int(seed), "" if output is None else os.fspath(output))


def validate(map: PathLike, result: PathLike, scen: Optional[PathLike] = None) -> Tuple[bool, str]:
    """``mawpf validate``: (True, "valid: ...") or (False, "invalid: ...").

    Raises ValueError with the CLI's message when a file cannot be read.
    """
    args = ["validate", "-m", os.fspath(map), os.fspath(result)]
    if scen is not None:
        args += ["-i", os.fspath(scen)]
    code, out, err = _run_cli(args)
    if code == 2:
        raise ValueError(_one_line(err))
    return code == 0, out.strip()


def generate(map: Any, agents: int, seed: int = 0, vmax: int = 2, trot: int = 2,
             output: Optional[PathLike] = None) -> Tuple[np.ndarray, np.ndarray]:
    """A random instance as ``mawpf gen`` makes it: (starts, goals), rows (x, y, heading degrees, v).

    With ``output`` the scenario file is written too (the same file as
    ``mawpf gen -o``). The rows' first three columns can be passed to solve.
    """
    grid = _as_grid(map)
    return _generate(grid, int(agents), int(seed), int(vmax), int(trot),
                     "" if output is None else os.fspath(output))


def run_cli(*args: str) -> Tuple[int, str, str]:
    """Runs ``mawpf ARGS...`` in process: (exit code, stdout, stderr)."""
    return _run_cli([os.fspath(a) for a in args])


def _one_line(err: str) -> str:
    line = err.strip().splitlines()[0] if err.strip() else "error"
    return line[len("error: "):] if line.startswith("error: ") else line

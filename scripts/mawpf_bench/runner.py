"""Runs one suite run: `mawpf gen` (cached), `mawpf solve` in its own measured process,
`mawpf validate` of every solved plan, and turns the outcome into one result row.

Nothing a solver does (crash, hang, memory blow-up, bad plan) raises out of here: it becomes
the row's status.
"""
import datetime
import hashlib
import os
import re
import resource
import signal
import socket
import subprocess
import threading
import time

from .suite import fmt_num

# keys of the result file that have their own row field (or are too big to keep)
RESULT_KEYS = {"agents", "map_file", "solver", "solved", "soc", "soc_lb", "makespan", "comp_time", "vmax",
               "trot", "follower", "status", "seed", "scen_file", "starts", "goals", "solution"}
OOM_PATTERNS = ("out of memory", "bad_alloc", "cannot allocate memory")
HOST = socket.gethostname()


def slug(text):
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", text).strip("_") or "x"


def tail(path, limit=4000):
    """Last lines of a text file (at most limit bytes), stripped; '' if unreadable."""
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - limit))
            return f.read().decode("utf-8", "replace").strip()
    except OSError:
        return ""


def last_line(text):
    lines = [ln for ln in text.splitlines() if ln.strip()]
    return lines[-1].strip() if lines else ""


def parse_value(v):
    for conv in (int, float):
        try:
            return conv(v)
        except ValueError:
            pass
    return v


def read_result_header(path):
    """key=value lines of a result file up to the plan; None if the file is missing."""
    keys = {}
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith("solution=") or line[:1].isdigit():
                    break
                if "=" in line:
                    k, v = line.rstrip("\r\n").split("=", 1)
                    if k not in ("starts", "goals"):
                        keys[k] = v
    except OSError:
        return None
    return keys


class Measured:
    """Outcome of one measured process."""
    __slots__ = ("code", "killed", "wall", "peak_mib", "spawn_error")

    def __init__(self):
        self.code, self.killed, self.wall, self.peak_mib, self.spawn_error = None, False, 0.0, None, None


class Runner:
    def __init__(self, mawpf, work_dir, keep_results=False, validate_timeout=600.0, gen_timeout=600.0):
        self.mawpf = mawpf
        self.work_dir = work_dir
        self.keep_results = keep_results
        self.validate_timeout = validate_timeout
        self.gen_timeout = gen_timeout
        self.stopping = threading.Event()
        self._lock = threading.Lock()
        self._scen_locks = {}
        self._active = set()  # process group ids of running children

    # -- processes ---------------------------------------------------------------------------
    def measure(self, cmd, timeout, mem_cap_mib, stderr_path, stdout_path=None):
        """Runs cmd in its own session (process group), kills the whole group after timeout
        seconds, and reports exit code (negative: signal), wall seconds and peak RSS."""
        m = Measured()
        cap = mem_cap_mib * 1024 * 1024 if mem_cap_mib else 0

        def limit_memory():  # runs in the child between fork and exec
            if cap:
                resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

        start = time.monotonic()
        try:
            with open(stderr_path, "wb") as err, \
                    (open(stdout_path, "wb") if stdout_path else open(os.devnull, "wb")) as out:
                proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                        start_new_session=True, preexec_fn=limit_memory if cap else None)
        except OSError as e:
            m.spawn_error = f"cannot start {cmd[0]}: {e.strerror or e}"
            return m
        state = {"done": False}
        lock = threading.Lock()

        def on_timeout():
            with lock:
                if not state["done"]:
                    m.killed = True
                    self._killpg(proc.pid)

        with self._lock:
            self._active.add(proc.pid)
        timer = threading.Timer(timeout, on_timeout)
        timer.daemon = True
        timer.start()
        try:
            # wait for the exit without reaping: the pid (and so the group id) stays ours until
            # wait4 below, so the timer can never signal a recycled pid
            os.waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOWAIT)
            with lock:
                state["done"] = True
            timer.cancel()
            self._killpg(proc.pid)  # leftovers of a wrapper script (the leader is a zombie)
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            with self._lock:
                self._active.discard(proc.pid)
        m.wall = time.monotonic() - start
        m.code = os.waitstatus_to_exitcode(status)
        proc.returncode = m.code  # reaped here, not by Popen
        m.peak_mib = round(usage.ru_maxrss / 1024.0, 1)  # ru_maxrss is in KiB on Linux
        return m

    @staticmethod
    def _killpg(pgid):
        try:
            os.killpg(pgid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass

    def kill_all(self):
        """Stops every running child (Ctrl-C, SIGTERM); their runs are not recorded."""
        self.stopping.set()
        with self._lock:
            for pgid in list(self._active):
                self._killpg(pgid)

    # -- scenarios ---------------------------------------------------------------------------
    def scenario(self, map_name, map_path, agents, seed, vmax, trot):
        """Path of the cached scenario file (generated once; shared by all solvers), or raises
        RuntimeError with mawpf's message."""
        d = os.path.join(self.work_dir, "scen", slug(map_name))
        path = os.path.join(d, f"{slug(map_name)}-n{agents}-s{seed}-v{vmax}-r{trot}.scen")
        with self._lock:
            lock = self._scen_locks.setdefault(path, threading.Lock())
        with lock:
            if os.path.isfile(path):
                return path
            os.makedirs(d, exist_ok=True)
            tmp = f"{path}.tmp{os.getpid()}.{threading.get_ident()}"
            cmd = [self.mawpf, "gen", "-m", map_path, "-N", str(agents), "--seed", str(seed),
                   "--vmax", str(vmax), "--trot", str(trot), "-o", tmp]
            try:
                p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.PIPE, text=True, timeout=self.gen_timeout)
            except subprocess.TimeoutExpired:
                raise RuntimeError(f"mawpf gen took more than {self.gen_timeout:g} s") from None
            except OSError as e:
                raise RuntimeError(f"cannot start {self.mawpf}: {e.strerror or e}") from None
            if p.returncode != 0 or not os.path.isfile(tmp):
                try:
                    os.remove(tmp)
                except OSError:
                    pass
                raise RuntimeError(last_line(p.stderr) or f"mawpf gen exited with {p.returncode}")
            os.replace(tmp, path)  # atomic: shards sharing a work dir never see half a file
            return path

    # -- one run -----------------------------------------------------------------------------
    def base_row(self, run):
        return {
            "run_id": run.run_id, "suite": run.suite, "experiment": run.experiment, "index": run.index,
            "map": run.map,
            "agents": run.agents, "seed": run.seed, "label": run.label, "solver": run.solver,
            "options": list(run.options), "vmax": run.vmax, "trot": run.trot, "follower": run.follower,
            "time_limit": run.time_limit, "status": None, "exit_code": None, "signal": None,
            "solved": False, "valid": None, "comp_time_ms": None, "wall_s": None, "soc": None,
            "soc_lb": None, "soc_over_lb": None, "makespan": None, "peak_mib": None,
            "mem_cap_mib": run.mem_cap_mib, "stats": {}, "error": None, "host": HOST, "finished": None,
        }

    def solve_cmd(self, run, scen, result):
        return ([self.mawpf, "solve", "-m", run.map_path, "-i", scen, "-N", str(run.agents),
                 "--solver", run.solver, "-t", fmt_num(run.time_limit), "--seed", str(run.seed),
                 "--vmax", str(run.vmax), "--trot", str(run.trot), "--follower", run.follower,
                 "-o", result] + list(run.options))

    def execute(self, run):
        """Runs one suite run; returns its row, or None when the harness is stopping."""
        if self.stopping.is_set():
            return None
        row = self.base_row(run)
        try:
            scen = self.scenario(run.map, run.map_path, run.agents, run.seed, run.vmax, run.trot)
        except RuntimeError as e:
            row.update(status="gen-error", error=str(e))
            return self._finish(row)
        d = os.path.join(self.work_dir, "runs", slug(run.map))
        os.makedirs(d, exist_ok=True)
        base = os.path.join(d, f"{slug(run.map)}-n{run.agents}-s{run.seed}-v{run.vmax}-r{run.trot}-"
                               f"{run.follower}-{slug(run.label)}-"
                               f"{hashlib.sha256(run.run_id.encode()).hexdigest()[:8]}")
        result, err_path = base + ".result", base + ".stderr"
        for p in (result, err_path):
            if os.path.exists(p):
                os.remove(p)
        m = self.measure(self.solve_cmd(run, scen, result), run.time_limit + run.timeout_margin,
                         run.mem_cap_mib, err_path)
        if self.stopping.is_set():
            return None
        stderr = tail(err_path)
        oom = any(pat in stderr.lower() for pat in OOM_PATTERNS)
        row.update(exit_code=m.code, wall_s=round(m.wall, 3), peak_mib=m.peak_mib)
        if m.spawn_error:
            row.update(status="spawn-error", error=m.spawn_error)
        elif m.killed:
            row.update(status="killed", error=f"still running {run.time_limit + run.timeout_margin:g} s "
                                              f"after start (time limit + margin): killed")
        elif m.code < 0:
            sig = -m.code
            try:
                name = signal.Signals(sig).name
            except ValueError:
                name = f"signal {sig}"
            row.update(status="oom" if oom else "crash", signal=name,
                       error=last_line(stderr) or f"killed by {name}")
        elif m.code == 2:
            row.update(status="oom" if oom else "bad-options", error=last_line(stderr))
        elif m.code not in (0, 1):
            row.update(status="oom" if oom else "crash", error=last_line(stderr) or f"exit code {m.code}")
        else:
            self._read_result(row, run, result, scen, stderr)
        keep = self.keep_results or row["status"] not in ("solved", "timeout", "unsolvable", "failed")
        if keep and os.path.exists(result):
            row["result_file"] = result
        elif os.path.exists(result):
            os.remove(result)
        if row["status"] in ("solved", "timeout", "unsolvable", "failed") and os.path.exists(err_path):
            os.remove(err_path)
        elif os.path.exists(err_path):
            row["stderr_file"] = err_path
        return self._finish(row)

    def _read_result(self, row, run, result, scen, stderr):
        keys = read_result_header(result)
        if keys is None:
            row.update(status="no-result", error=f"exit code {row['exit_code']} but no result file; "
                                                 f"{last_line(stderr)}".strip("; "))
            return
        num = lambda k: parse_value(keys[k]) if k in keys else None  # noqa: E731
        solved = keys.get("solved") == "1"
        row.update(solved=solved, comp_time_ms=num("comp_time"), soc=num("soc"), soc_lb=num("soc_lb"),
                   makespan=num("makespan"))
        row["stats"] = {k: parse_value(v) for k, v in keys.items() if k not in RESULT_KEYS}
        if solved and isinstance(row["soc"], int) and isinstance(row["soc_lb"], int) and row["soc_lb"] > 0:
            row["soc_over_lb"] = round(row["soc"] / row["soc_lb"], 5)
        if (row["exit_code"] == 0) != solved:
            row.update(status="inconsistent", solved=False,
                       error=f"exit code {row['exit_code']} but the result says solved={keys.get('solved')}")
            return
        if not solved:
            if "self_check" in keys:  # the CLI's own validator rejected the solver's plan
                row.update(status="self-check-failed", error=keys["self_check"])
            else:
                st = keys.get("status", "failed")
                row["status"] = st if st in ("timeout", "unsolvable", "failed") else "failed"
            return
        cmd = [self.mawpf, "validate", "-m", run.map_path, result, "-i", scen]
        try:
            v = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                               timeout=self.validate_timeout)
            code, msg = v.returncode, last_line(v.stdout + "\n" + v.stderr)
        except subprocess.TimeoutExpired:
            code, msg = None, f"mawpf validate took more than {self.validate_timeout:g} s"
        row["valid"] = code == 0
        if code == 0:
            row["status"] = "solved"
        else:
            row.update(status="invalid-plan", solved=False, validate_exit=code, error=msg)

    @staticmethod
    def _finish(row):
        row["finished"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
        return row

    # -- preflight ---------------------------------------------------------------------------
    def preflight(self, runs):
        """Solves a 1-agent instance on a 4x4 open map once per distinct solver command and model,
        without memory cap. Returns [(label, command text, mawpf's message)] for every
        combination that mawpf rejects with exit code 2 (unknown solver, flag not valid for it)."""
        d = os.path.join(self.work_dir, "preflight")
        os.makedirs(d, exist_ok=True)
        map_path = os.path.join(d, "open-4-4.map")
        if not os.path.isfile(map_path):
            with open(map_path + ".tmp", "w") as f:
                f.write("type octile\nheight 4\nwidth 4\nmap\n" + "....\n" * 4)
            os.replace(map_path + ".tmp", map_path)
        bad, seen = [], set()
        for r in runs:
            key = (r.solver, r.options, r.vmax, r.trot, r.follower)
            if key in seen:
                continue
            seen.add(key)
            text = " ".join([r.solver] + list(r.options)) + f" (vmax {r.vmax}, trot {r.trot}, {r.follower})"
            try:
                scen = self.scenario("open-4-4", map_path, 1, 1, r.vmax, r.trot)
            except RuntimeError as e:
                bad.append((r.label, text, str(e)))
                continue
            cmd = [self.mawpf, "solve", "-m", map_path, "-i", scen, "-N", "1", "--solver", r.solver, "-t", "1",
                   "--seed", "1", "--vmax", str(r.vmax), "--trot", str(r.trot), "--follower", r.follower,
                   "-o", os.path.join(d, "preflight.result")] + list(r.options)
            err = os.path.join(d, "preflight.stderr")
            m = self.measure(cmd, 60, 0, err)
            if m.spawn_error:
                bad.append((r.label, text, m.spawn_error))
            elif m.code == 2:
                bad.append((r.label, text, last_line(tail(err)) or "exit code 2"))
        return bad

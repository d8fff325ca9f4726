"""Suite files (TOML) and their deterministic expansion into runs.

The format is documented in docs/benchmarking.md. A suite is a set of experiments; the
top-level keys are the defaults of every experiment, and a suite without [[experiment]]
tables is one experiment made of its top-level keys.
"""
import dataclasses
import hashlib
import os
import shlex
import tomllib
from dataclasses import dataclass

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

DEFAULTS = {
    "seeds": 1,
    "time_limit": 10.0,
    "timeout_margin": 10.0,
    "mem_cap_mib": 8192,
    "vmax": [2],
    "trot": [2],
    "follower": ["forbid"],
    "agents_per_map": {},
}
# keys an experiment may set (and so the top level, as defaults)
EXPERIMENT_KEYS = {"name", "description", "maps", "agents", "agents_per_map", "seeds", "time_limit",
                   "timeout_margin", "mem_cap_mib", "vmax", "trot", "follower", "solvers"}
TOP_KEYS = EXPERIMENT_KEYS | {"experiment", "report"}
SOLVER_KEYS = {"label", "solver", "options"}
FOLLOWER_MODES = ("forbid", "allow")


class SuiteError(Exception):
    """A suite file that cannot be expanded; the message names the file and the fault."""


def default_maps_dir():
    return os.environ.get("MAWPF_MAPS") or os.path.normpath(os.path.join(ROOT, "..", "shared", "maps"))


@dataclass(frozen=True)
class Run:
    index: int            # position in the expanded suite (0-based)
    run_id: str           # stable identity of the run (see run_id())
    suite: str
    experiment: str
    map: str              # map name (file stem)
    map_path: str
    agents: int
    seed: int
    vmax: int
    trot: int
    follower: str
    label: str
    solver: str
    options: tuple
    time_limit: float
    timeout_margin: float
    mem_cap_mib: int


def fmt_num(x):
    """10.0 -> '10', 2.5 -> '2.5' (used in run ids and on the command line)."""
    return format(float(x), "g")


def run_id(map_name, agents, seed, vmax, trot, follower, time_limit, label, solver, options):
    """map|nAGENTS|sSEED|vVMAX|rTROT|FOLLOWER|tLIMIT|LABEL|SOLVER OPTIONS...

    Everything that changes what a run computes is in the id, so editing a solver's options or
    the time limit in a suite makes new runs instead of silently reusing old rows."""
    cmd = " ".join([solver] + list(options))
    return (f"{map_name}|n{agents}|s{seed}|v{vmax}|r{trot}|{follower}|t{fmt_num(time_limit)}"
            f"|{label}|{cmd}")


def shard_of(rid, n):
    """The 0-based shard of a run id among n shards: sha256(run id) mod n.

    Depends on the id only, so a shard keeps its runs when runs are added to or removed from
    the suite, and each solver's runs spread over all shards (machines)."""
    return int(hashlib.sha256(rid.encode()).hexdigest()[:16], 16) % n


def parse_shard(text):
    """'i/n' -> (i, n) with 1 <= i <= n."""
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise SuiteError(f"--shard {text!r}: expected i/n, e.g. 2/8") from None
    if not 1 <= i <= n:
        raise SuiteError(f"--shard {text!r}: need 1 <= i <= n")
    return i, n


def select_shard(runs, shard):
    if shard is None:
        return list(runs)
    i, n = shard
    return [r for r in runs if shard_of(r.run_id, n) == i - 1]


def _as_list(where, key, value, kind):
    values = value if isinstance(value, list) else [value]
    if not values:
        raise SuiteError(f"{where}: '{key}' is empty")
    for v in values:
        if kind is int and (isinstance(v, bool) or not isinstance(v, int)):
            raise SuiteError(f"{where}: '{key}' must be an integer or a list of integers, got {v!r}")
        if kind is str and not isinstance(v, str):
            raise SuiteError(f"{where}: '{key}' must be a string or a list of strings, got {v!r}")
    return values


def _positive_number(where, key, value, allow_zero=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0 or (value == 0 and not allow_zero):
        raise SuiteError(f"{where}: '{key}' must be a {'non-negative' if allow_zero else 'positive'} number, "
                         f"got {value!r}")
    return value


def _solvers(where, entries):
    if not isinstance(entries, list) or not entries:
        raise SuiteError(f"{where}: needs at least one [[solvers]] entry")
    out, labels = [], set()
    for k, s in enumerate(entries):
        w = f"{where}: solvers[{k}]"
        if not isinstance(s, dict):
            raise SuiteError(f"{w}: must be a table with label, solver, options")
        unknown = set(s) - SOLVER_KEYS
        if unknown:
            raise SuiteError(f"{w}: unknown key(s) {sorted(unknown)} (known: {sorted(SOLVER_KEYS)})")
        if "solver" not in s or not isinstance(s["solver"], str) or not s["solver"]:
            raise SuiteError(f"{w}: 'solver' (lacam, pibt, pp, lns2, ...) is required")
        opts = s.get("options", [])
        if isinstance(opts, str):
            opts = shlex.split(opts)
        if not isinstance(opts, list) or not all(isinstance(o, (str, int, float)) for o in opts):
            raise SuiteError(f"{w}: 'options' must be a list of strings, e.g. [\"--horizon\", \"6\"]")
        opts = tuple(str(o) for o in opts)
        label = s.get("label", " ".join((s["solver"],) + opts))
        if not isinstance(label, str) or not label or "|" in label or "\n" in label:
            raise SuiteError(f"{w}: 'label' must be a non-empty string without '|'")
        if label in labels:
            raise SuiteError(f"{w}: label {label!r} used twice in one experiment")
        labels.add(label)
        out.append((label, s["solver"], opts))
    return out


def _resolve_map(name, suite_dir, maps_dir):
    """A bare name is looked up as MAPS_DIR/NAME.map; a name with '/' or ending in '.map' is a
    path (relative to the suite file)."""
    if "/" in name or name.endswith(".map"):
        path = name if os.path.isabs(name) else os.path.join(suite_dir, name)
        stem = os.path.basename(name)
        return (stem[:-4] if stem.endswith(".map") else stem), os.path.normpath(path)
    return name, os.path.join(maps_dir, name + ".map")


@dataclass
class Suite:
    name: str
    path: str
    maps_dir: str
    runs: list
    report: dict

    def missing_maps(self):
        return sorted({r.map_path for r in self.runs if not os.path.isfile(r.map_path)})

    def by_id(self):
        return {r.run_id: r for r in self.runs}


def load_suite(path, maps_dir=None, max_seeds=None):
    maps_dir = maps_dir or default_maps_dir()
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise SuiteError(f"{path}: cannot read ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise SuiteError(f"{path}: not valid TOML: {e}") from None
    unknown = set(data) - TOP_KEYS
    if unknown:
        raise SuiteError(f"{path}: unknown key(s) {sorted(unknown)} (known: {sorted(TOP_KEYS)})")
    suite_name = data.get("name") or os.path.splitext(os.path.basename(path))[0]
    report = data.get("report", {})
    if not isinstance(report, dict):
        raise SuiteError(f"{path}: [report] must be a table")
    defaults = {k: v for k, v in data.items() if k in EXPERIMENT_KEYS and k not in ("name", "description")}
    experiments = data.get("experiment")
    if experiments is None:
        experiments = [{"name": suite_name}]
    elif not isinstance(experiments, list) or not experiments:
        raise SuiteError(f"{path}: 'experiment' must be an array of tables ([[experiment]])")
    suite_dir = os.path.dirname(os.path.abspath(path))
    runs, seen = [], {}
    for k, exp in enumerate(experiments):
        if not isinstance(exp, dict):
            raise SuiteError(f"{path}: experiment[{k}] must be a table")
        unknown = set(exp) - EXPERIMENT_KEYS
        if unknown:
            raise SuiteError(f"{path}: experiment[{k}]: unknown key(s) {sorted(unknown)}")
        cfg = dict(DEFAULTS)
        cfg.update(defaults)
        cfg.update(exp)
        exp_name = exp.get("name", f"experiment{k + 1}" if len(experiments) > 1 else suite_name)
        where = f"{path}: experiment {exp_name!r}" if "experiment" in data else path
        for run in _expand(where, suite_name, exp_name, cfg, suite_dir, maps_dir, max_seeds):
            if run.run_id in seen:  # experiments may overlap (a sweep that includes the default model)
                continue
            seen[run.run_id] = exp_name
            runs.append(dataclasses.replace(run, index=len(runs)))
    return Suite(suite_name, os.path.abspath(path), maps_dir, runs, report)


def _expand(where, suite_name, exp_name, cfg, suite_dir, maps_dir, max_seeds=None):
    if "maps" not in cfg:
        raise SuiteError(f"{where}: 'maps' is required")
    maps = _as_list(where, "maps", cfg["maps"], str)
    per_map = cfg["agents_per_map"]
    if not isinstance(per_map, dict):
        raise SuiteError(f"{where}: 'agents_per_map' must be a table: map name = [counts]")
    for m in per_map:
        if m not in maps:
            raise SuiteError(f"{where}: agents_per_map names {m!r}, which is not in 'maps'")
    seeds = cfg["seeds"]
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise SuiteError(f"{where}: 'seeds' = {seeds}: need at least 1")
        seeds = list(range(1, seeds + 1))
    else:
        seeds = _as_list(where, "seeds", seeds, int)
    if max_seeds is not None:  # a slice of the protocol: the first N seeds, so a larger N later resumes it
        seeds = seeds[:max_seeds]
    vmaxs = _as_list(where, "vmax", cfg["vmax"], int)
    trots = _as_list(where, "trot", cfg["trot"], int)
    followers = _as_list(where, "follower", cfg["follower"], str)
    for f in followers:
        if f not in FOLLOWER_MODES:
            raise SuiteError(f"{where}: follower {f!r}: must be forbid or allow")
    limit = float(_positive_number(where, "time_limit", cfg["time_limit"]))
    margin = float(_positive_number(where, "timeout_margin", cfg["timeout_margin"], allow_zero=True))
    mem_cap = cfg["mem_cap_mib"]
    if isinstance(mem_cap, bool) or not isinstance(mem_cap, int) or mem_cap < 0:
        raise SuiteError(f"{where}: 'mem_cap_mib' must be a non-negative integer (0: no cap)")
    solvers = _solvers(where, cfg.get("solvers"))
    index = 0
    for m in maps:
        map_name, map_path = _resolve_map(m, suite_dir, maps_dir)
        if m in per_map:
            agent_counts = _as_list(f"{where}: agents_per_map.{m}", "agents", per_map[m], int)
        elif "agents" in cfg:
            agent_counts = _as_list(where, "agents", cfg["agents"], int)
        else:
            raise SuiteError(f"{where}: no agent counts for map {m!r} (set 'agents' or agents_per_map)")
        for n in agent_counts:
            if n < 1:
                raise SuiteError(f"{where}: agent count {n} for map {m!r}: need at least 1")
            for vmax in vmaxs:
                for trot in trots:
                    for follower in followers:
                        for seed in seeds:
                            for label, solver, opts in solvers:
                                rid = run_id(map_name, n, seed, vmax, trot, follower, limit, label, solver, opts)
                                yield Run(index, rid, suite_name, exp_name, map_name, map_path, n, seed, vmax,
                                          trot, follower, label, solver, opts, limit, margin, mem_cap)
                                index += 1

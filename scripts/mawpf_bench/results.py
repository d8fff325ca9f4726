"""Results files: JSON Lines, one object per run (fields in docs/benchmarking.md).

Within one file a later row for a run id supersedes an earlier one (that is how --retry
re-runs work); readers use latest_by_id().
"""
import json
import os
import sys
import threading

# statuses of runs that ended the way a solver may end: counted as results, not as failures of
# the tool chain. Everything else (crash, killed, oom, invalid-plan, ...) is a failure row.
SOLVER_OUTCOMES = ("solved", "timeout", "unsolvable", "failed")
# rows that say nothing about the solver (the run could not start); re-run on resume
INFRA_STATUSES = ("bad-options", "gen-error", "spawn-error")


def is_failure(row):
    return row.get("status") not in SOLVER_OUTCOMES


def read_rows(path, warn=True):
    """All rows of a JSONL file, in file order. A line that is not a JSON object (e.g. the
    last line of a file whose writer was killed mid-line) is skipped with a warning."""
    rows = []
    if not os.path.exists(path):
        return rows
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                row = None
            if not isinstance(row, dict) or "run_id" not in row:
                if warn:
                    print(f"warning: {path}:{lineno}: not a result row, skipped", file=sys.stderr)
                continue
            rows.append(row)
    return rows


def latest_by_id(rows):
    """run id -> last row with that id (dict order: first appearance of each id)."""
    out = {}
    for r in rows:
        out[r["run_id"]] = r
    return out


def read_latest(paths, warn=True):
    """Rows of several files, one per run id (a later file supersedes an earlier one)."""
    rows = []
    for p in paths:
        rows.extend(read_rows(p, warn))
    return list(latest_by_id(rows).values())


class ResultWriter:
    """Appends rows to a JSONL file, one write + flush per row, safe across threads."""

    def __init__(self, path):
        self.path = path
        self.lock = threading.Lock()
        d = os.path.dirname(os.path.abspath(path))
        os.makedirs(d, exist_ok=True)
        needs_newline = False
        if os.path.exists(path) and os.path.getsize(path) > 0:
            with open(path, "rb") as f:
                f.seek(-1, os.SEEK_END)
                needs_newline = f.read(1) != b"\n"
        self.f = open(path, "a", encoding="utf-8")
        if needs_newline:  # a previous writer died mid-line: keep that fragment on its own line
            self.f.write("\n")
            self.f.flush()

    def write(self, row):
        line = json.dumps(row, sort_keys=False, separators=(",", ":")) + "\n"
        with self.lock:
            self.f.write(line)
            self.f.flush()
            os.fsync(self.f.fileno())

    def close(self):
        self.f.close()


def write_all(path, rows):
    """Writes rows to path atomically (temporary file, then rename)."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        for r in rows:
            f.write(json.dumps(r, separators=(",", ":")) + "\n")
    os.replace(tmp, path)

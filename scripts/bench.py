#!/usr/bin/env python3
"""mawpf benchmark harness: runs suites of mawpf solves, one process per run, into a JSONL file.

  bench.py run SUITE.toml -o RESULTS.jsonl [-j N] [--shard i/n] [--mawpf PATH] [--maps-dir DIR]
  bench.py list SUITE.toml [--shard i/n] [--count]
  bench.py merge OUT.jsonl IN1.jsonl IN2.jsonl ... [--suite SUITE.toml]
  bench.py summary RESULTS.jsonl ... [--suite SUITE.toml]

Every run is `mawpf gen` (cached per map/agents/seed/vmax/trot, shared by all solvers), then
`mawpf solve` in its own process group with an outside timeout (time limit + margin), a memory
cap (RLIMIT_AS) and peak RSS measured, then `mawpf validate` of every solved plan. Crashes, hangs,
memory blow-ups and invalid plans become failure rows; the suite goes on. Re-running skips the
runs already in the output file. Details: docs/benchmarking.md.
"""
import argparse
import collections
import concurrent.futures as cf
import dataclasses
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from mawpf_bench.results import (INFRA_STATUSES, SOLVER_OUTCOMES, ResultWriter, is_failure,  # noqa: E402
                                 latest_by_id, read_latest, read_rows, write_all)
from mawpf_bench.runner import Runner  # noqa: E402
from mawpf_bench.suite import ROOT, SuiteError, load_suite, parse_shard, select_shard  # noqa: E402


def eprint(*a):
    print(*a, file=sys.stderr, flush=True)


def hms(seconds):
    if seconds is None:
        return "?"
    s = int(round(seconds))
    return f"{s // 3600}h{s % 3600 // 60:02d}m{s % 60:02d}s" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


def default_mawpf():
    return os.environ.get("MAWPF_BIN") or os.path.join(ROOT, "build", "mawpf")


class Progress:
    """One status line on stderr: rewritten in place on a terminal, else printed every 15 s."""

    def __init__(self, total, already, jobs):
        self.total, self.already, self.jobs = total, already, jobs
        self.done = self.failures = 0
        self.start = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last = 0.0

    def line(self):
        el = time.monotonic() - self.start
        eta = el / self.done * (self.total - self.done) if self.done else None
        return (f"[bench] {self.done}/{self.total} runs done ({self.already} already in the file), "
                f"{self.failures} failures, elapsed {hms(el)}, ETA {hms(eta)}")

    def update(self, failed):
        self.done += 1
        self.failures += int(failed)
        now = time.monotonic()
        if self.tty:
            sys.stderr.write("\r\033[K" + self.line())
            sys.stderr.flush()
        elif now - self.last >= 15 or self.done == self.total:
            self.last = now
            eprint(self.line())

    def message(self, text):
        """A line of its own (failures), not overwritten by the status line."""
        if self.tty:
            sys.stderr.write("\r\033[K")
        eprint(text)
        if self.tty:
            sys.stderr.write(self.line())
            sys.stderr.flush()

    def close(self):
        if self.tty and self.total:
            sys.stderr.write("\n")


def loud_invalid(row):
    bar = "!" * 78
    return (f"{bar}\n!!! INVALID PLAN: {row['run_id']}\n!!! mawpf validate: {row.get('error')}\n"
            f"!!! result file kept: {row.get('result_file', '(none)')}\n{bar}")


def describe_failure(row):
    return f"[bench] FAILURE {row['status']}: {row['run_id']}: {row.get('error') or ''}".rstrip(": ")


def summarise(rows, out=sys.stdout, title="summary"):
    """Prints counts per status and per solver label; returns the failure rows."""
    print(f"== {title}: {len(rows)} runs ==", file=out)
    statuses = collections.Counter(r.get("status") for r in rows)
    order = list(SOLVER_OUTCOMES) + sorted(s for s in statuses if s not in SOLVER_OUTCOMES)
    print("status: " + ", ".join(f"{s} {statuses[s]}" for s in order if statuses[s]), file=out)
    by_label = collections.OrderedDict()
    for r in rows:
        by_label.setdefault(r.get("label"), []).append(r)
    if by_label:
        print("| label | runs | solved | timeout/unsolved | failures |", file=out)
        print("|---|---|---|---|---|", file=out)
        for label, rs in by_label.items():
            solved = sum(r.get("status") == "solved" for r in rs)
            fail = sum(is_failure(r) for r in rs)
            print(f"| {label} | {len(rs)} | {solved} | {len(rs) - solved - fail} | {fail} |", file=out)
    failures = [r for r in rows if is_failure(r)]
    if failures:
        print(f"failures ({len(failures)}; crash/killed/oom/invalid-plan/... are tool or solver bugs):", file=out)
        for r in failures[:30]:
            print(f"  {r['status']}: {r['run_id']}: {r.get('error') or ''}", file=out)
        if len(failures) > 30:
            print(f"  ... and {len(failures) - 30} more", file=out)
    invalid = [r for r in rows if r.get("status") == "invalid-plan"]
    if invalid:
        eprint(f"!!! {len(invalid)} INVALID PLAN(S) — the validator rejected a plan the solver called solved:")
        for r in invalid:
            eprint(loud_invalid(r))
        print(f"INVALID PLANS: {len(invalid)} (details on stderr)", file=out)
    return failures


def cmd_run(args):
    suite = load_suite(args.suite, args.maps_dir, args.seeds)
    if not (os.path.isfile(args.mawpf) and os.access(args.mawpf, os.X_OK)):
        raise SuiteError(f"mawpf binary {args.mawpf!r} not found or not executable (build it, or pass --mawpf)")
    missing = suite.missing_maps()
    if missing:
        raise SuiteError(f"{args.suite}: map file(s) not found: {', '.join(missing)} "
                         f"(maps dir {suite.maps_dir}; set --maps-dir or MAWPF_MAPS)")
    runs = select_shard(suite.runs, parse_shard(args.shard) if args.shard else None)
    overrides = {}
    if args.mem_cap is not None:
        overrides["mem_cap_mib"] = args.mem_cap
    if args.timeout_margin is not None:
        overrides["timeout_margin"] = args.timeout_margin
    if overrides:
        runs = [dataclasses.replace(r, **overrides) for r in runs]
    work_dir = args.work_dir or (os.path.splitext(args.output)[0] + ".work")
    runner = Runner(os.path.abspath(args.mawpf), work_dir, keep_results=args.keep_results)

    if not args.no_preflight:
        bad = runner.preflight(runs)
        if bad:
            for label, text, msg in bad:
                eprint(f"bench: solver {label!r} ({text}) is not usable with {args.mawpf}: {msg}")
            eprint("bench: nothing run; fix the suite or the build, or pass --no-preflight to record "
                   "these runs as 'bad-options' rows")
            return 2

    existing = latest_by_id(read_rows(args.output))
    retry = set(INFRA_STATUSES) | set(s for s in (args.retry or "").split(",") if s)
    todo = [r for r in runs if r.run_id not in existing or existing[r.run_id].get("status") in retry]
    already = len(runs) - len(todo)
    eprint(f"[bench] suite {suite.name}: {len(suite.runs)} runs"
           + (f", shard {args.shard}: {len(runs)}" if args.shard else "")
           + f"; {already} already in {args.output}, {len(todo)} to run with -j {args.jobs}; work dir {work_dir}")

    writer = ResultWriter(args.output)
    progress = Progress(len(todo), already, args.jobs)
    new_rows = {}

    def stop(signum, frame):
        raise KeyboardInterrupt

    old_term = signal.signal(signal.SIGTERM, stop)
    pool = cf.ThreadPoolExecutor(max_workers=max(1, args.jobs))
    interrupted = False
    try:
        futures = [pool.submit(runner.execute, r) for r in todo]
        for fut in cf.as_completed(futures):
            row = fut.result()
            if row is None:
                continue
            writer.write(row)
            new_rows[row["run_id"]] = row
            failed = is_failure(row)
            progress.update(failed)
            if row["status"] == "invalid-plan":
                progress.message(loud_invalid(row))
            elif failed:
                progress.message(describe_failure(row))
    except KeyboardInterrupt:
        interrupted = True
        runner.kill_all()
        pool.shutdown(wait=True, cancel_futures=True)
    finally:
        pool.shutdown(wait=True)
        signal.signal(signal.SIGTERM, old_term)
        writer.close()
        progress.close()
    if interrupted:
        eprint(f"[bench] interrupted: {len(new_rows)} runs recorded in {args.output}; "
               f"run the same command again to resume")
        return 130
    rows = [new_rows.get(r.run_id) or existing.get(r.run_id) for r in runs]
    failures = summarise([r for r in rows if r], title=f"summary of {suite.name}"
                         + (f" shard {args.shard}" if args.shard else ""))
    return 1 if failures else 0


def cmd_list(args):
    suite = load_suite(args.suite, args.maps_dir, args.seeds)
    runs = select_shard(suite.runs, parse_shard(args.shard) if args.shard else None)
    if args.count:
        print(len(runs))
    else:
        for r in runs:
            print(r.run_id)
    return 0


def outcome(row):
    return (row.get("status"), row.get("soc"), row.get("valid"))


def cmd_merge(args):
    """Joins result files: one row per run id; a later file supersedes an earlier one."""
    merged, origin, conflicts, duplicates = {}, {}, [], 0
    for path in args.inputs:
        if not os.path.exists(path):
            raise SuiteError(f"merge: {path}: no such file")
        for rid, row in latest_by_id(read_rows(path)).items():
            if rid in merged:
                duplicates += 1
                if outcome(merged[rid]) != outcome(row):
                    conflicts.append((rid, origin[rid], merged[rid], path, row))
            merged[rid] = row
            origin[rid] = path
    rows = list(merged.values())
    missing, extra = [], []
    if args.suite:
        suite = load_suite(args.suite, args.maps_dir, args.seeds)
        ids = suite.by_id()
        order = {r.run_id: r.index for r in suite.runs}
        rows.sort(key=lambda r: order.get(r["run_id"], len(order)))
        missing = [r.run_id for r in suite.runs if r.run_id not in merged]
        extra = [rid for rid in merged if rid not in ids]
        if args.drop_extra:  # e.g. runs of agent counts that a later version of the suite removed
            rows = [r for r in rows if r["run_id"] in ids]
    elif args.drop_extra:
        raise SuiteError("merge: --drop-extra needs --suite")
    write_all(args.output, rows)
    eprint(f"merge: {len(rows)} runs from {len(args.inputs)} files into {args.output} "
           f"({duplicates} duplicate rows, {len(conflicts)} conflicts)")
    for rid, p1, r1, p2, r2 in conflicts[:30]:
        eprint(f"merge: CONFLICT {rid}: {p1} has {outcome(r1)}, {p2} has {outcome(r2)}; kept {p2}'s")
    if args.suite:
        eprint(f"merge: suite {args.suite}: {len(suite.runs)} runs, {len(missing)} missing, "
               f"{len(extra)} rows not in the suite ({'dropped' if args.drop_extra else 'kept'})")
        for rid in missing[:30]:
            eprint(f"merge: MISSING {rid}")
        if len(missing) > 30:
            eprint(f"merge: ... and {len(missing) - 30} more missing")
    return 1 if (missing or conflicts) else 0


def cmd_summary(args):
    rows = read_latest(args.results)
    if args.suite:
        ids = load_suite(args.suite, args.maps_dir, args.seeds).by_id()
        rows = [r for r in rows if r["run_id"] in ids]
    failures = summarise(rows)
    return 1 if failures else 0


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: need a positive integer")
    return value


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp):
        sp.add_argument("--maps-dir", default=None,
                        help="folder of .map files (default: $MAWPF_MAPS, else ../shared/maps of the repo)")
        sp.add_argument("--seeds", type=positive_int, metavar="N",
                        help="only the first N seeds of every experiment (a slice of the protocol; "
                             "a later run with a larger N adds the missing seeds)")

    r = sub.add_parser("run", help="run a suite (or one shard of it) into a JSONL file; resumes")
    r.add_argument("suite")
    r.add_argument("-o", "--output", required=True, help="results file (JSONL), appended to")
    r.add_argument("-j", "--jobs", type=int, default=1, help="runs at once (default 1)")
    r.add_argument("--shard", help="i/n: run only shard i of n (runs with sha256(run id) %% n == i-1)")
    r.add_argument("--mawpf", default=default_mawpf(), help="mawpf binary (default: $MAWPF_BIN, else build/mawpf)")
    r.add_argument("--work-dir", help="scenario cache and kept result files (default: OUTPUT without .jsonl + .work)")
    r.add_argument("--keep-results", action="store_true", help="keep every result file (default: failures only)")
    r.add_argument("--retry", help="comma-separated statuses to run again (e.g. crash,killed); "
                                   f"{', '.join(INFRA_STATUSES)} are always run again")
    r.add_argument("--mem-cap", type=int, help="memory cap in MiB for every run (RLIMIT_AS; 0: none); "
                                               "default: the suite's mem_cap_mib (8192)")
    r.add_argument("--timeout-margin", type=float, help="seconds past the time limit before a run is killed "
                                                        "(default: the suite's timeout_margin, 10)")
    r.add_argument("--no-preflight", action="store_true",
                   help="do not check solvers and options first; rejected runs become bad-options rows")
    common(r)
    r.set_defaults(func=cmd_run)

    ls = sub.add_parser("list", help="print the run ids of a suite (or shard) in suite order")
    ls.add_argument("suite")
    ls.add_argument("--shard")
    ls.add_argument("--count", action="store_true", help="print only the number of runs")
    common(ls)
    ls.set_defaults(func=cmd_list)

    m = sub.add_parser("merge", help="join results files (shards): one row per run id")
    m.add_argument("output")
    m.add_argument("inputs", nargs="+")
    m.add_argument("--suite", help="report runs of this suite missing from the inputs")
    m.add_argument("--drop-extra", action="store_true", help="with --suite: leave out rows of runs not in the suite")
    common(m)
    m.set_defaults(func=cmd_merge)

    s = sub.add_parser("summary", help="print counts per status and label of results files")
    s.add_argument("results", nargs="+")
    s.add_argument("--suite", help="only rows of this suite's runs")
    common(s)
    s.set_defaults(func=cmd_summary)

    args = p.parse_args(argv)
    try:
        return args.func(args)
    except SuiteError as e:
        eprint(f"bench: {e}")
        return 2
    except BrokenPipeError:  # `bench.py list ... | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())

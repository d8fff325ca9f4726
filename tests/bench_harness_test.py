#!/usr/bin/env python3
"""Tests of the benchmark harness (scripts/bench.py, scripts/plot.py) on a tiny 8x8 map.

  python3 tests/bench_harness_test.py --mawpf build/mawpf      (ctest runs it as bench_harness)

A fake `mawpf` (a bash wrapper around the real binary) crashes, hangs, blows the memory cap or
tampers with its result file when it sees the test-only flags --x-crash, --x-hang, --x-oom,
--x-tamper, so the harness's handling of misbehaving solvers is exercised with real processes.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "scripts", "bench.py")
PLOT = os.path.join(ROOT, "scripts", "plot.py")
FINDINGS = os.path.join(ROOT, "scripts", "paper_findings.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from mawpf_bench.suite import SuiteError, load_suite  # noqa: E402

MAWPF = os.environ.get("MAWPF_BIN") or os.path.join(ROOT, "build", "mawpf")
# --mem-cap MIB: the cap of every run whose test does not check the cap itself. A sanitizer build
# passes 0: AddressSanitizer reserves terabytes of shadow address space, so any RLIMIT_AS cap kills
# the solver at startup.
MEM_CAP = None


def mem_cap_args(args=()):
    """--mem-cap MEM_CAP for a `bench.py run` command line that does not set a cap itself."""
    return ["--mem-cap", MEM_CAP] if MEM_CAP is not None and "--mem-cap" not in args else []

WRAPPER = r"""#!/bin/bash
# test double of mawpf: delegates to the real binary, misbehaves on the test-only --x-* flags
REAL="@REAL@"
if [ "$1" = solve ]; then
  mode=""; args=(); out=""; n=""; prev=""
  for a in "$@"; do
    case "$a" in
      --x-crash|--x-hang|--x-oom|--x-tamper) mode="${a#--x-}" ;;
      *) args+=("$a") ;;
    esac
    [ "$prev" = "-o" ] && out="$a"
    [ "$prev" = "-N" ] && n="$a"
    prev="$a"
  done
  if [ "$n" != 1 ]; then   # the harness's preflight solves 1 agent: behave there
    case "$mode" in
      crash) kill -SEGV $$ ;;
      hang) sleep 600; exit 0 ;;
      oom) if ! "@PY@" -c 'bytearray(1 << 30)' 2>/dev/null; then echo "error: out of memory" >&2; exit 2; fi ;;
      tamper) "$REAL" "${args[@]}"; rc=$?; sed -i 's/^soc=.*/soc=1/' "$out"; exit $rc ;;
    esac
  fi
  exec "$REAL" "${args[@]}"
fi
exec "$REAL" "$@"
"""

SUITE = """
name = "tiny"
maps = ["open8"]
agents = [2, 3]
seeds = 2
time_limit = 1
timeout_margin = 1

[[experiment]]
name = "main"
[[experiment.solvers]]
label = "PP"
solver = "pp"
[[experiment.solvers]]
label = "PP restarts"
solver = "pp"
options = ["--pp-restarts"]
[[experiment.solvers]]
label = "crash"
solver = "pp"
options = ["--x-crash"]
[[experiment.solvers]]
label = "hang"
solver = "pp"
options = ["--x-hang"]
[[experiment.solvers]]
label = "tamper"
solver = "pp"
options = ["--x-tamper"]

[[experiment]]
name = "sweep"
agents = [2]
seeds = [7]
vmax = [1, 2]
trot = [1, 2]
follower = ["forbid", "allow"]
[[experiment.solvers]]
label = "HM"
solver = "pp"
"""

PLAIN_SUITE = """
maps = ["open8"]
agents = [2, 3, 4]
seeds = 3
time_limit = 1
[agents_per_map]
open8 = [2, 3, 4]
[[solvers]]
label = "PP"
solver = "pp"
[[solvers]]
label = "PP restarts"
solver = "pp"
options = "--pp-restarts"
"""


def run(*args, check=None, **kw):
    p = subprocess.run([sys.executable] + list(args), capture_output=True, text=True, **kw)
    if check is not None and p.returncode != check:
        raise AssertionError(f"{args}: exit {p.returncode} (expected {check})\nstdout:\n{p.stdout}\n"
                             f"stderr:\n{p.stderr}")
    return p


def rows_of(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def read_text(path):
    with open(path) as f:
        return f.read()


def have_matplotlib():
    for py in (sys.executable, "/usr/bin/python3"):
        if os.path.exists(py) and subprocess.run([py, "-c", "import matplotlib"],
                                                 capture_output=True).returncode == 0:
            return True
    return False


class HarnessTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(MAWPF, os.X_OK):
            raise unittest.SkipTest(f"no mawpf binary at {MAWPF} (pass --mawpf)")
        cls.tmp = tempfile.mkdtemp(prefix="mawpf-bench-test-")
        cls.maps = os.path.join(cls.tmp, "maps")
        os.makedirs(cls.maps)
        with open(os.path.join(cls.maps, "open8.map"), "w") as f:
            f.write("type octile\nheight 8\nwidth 8\nmap\n" + "........\n" * 8)
        cls.fake = os.path.join(cls.tmp, "fake-mawpf")
        with open(cls.fake, "w") as f:
            f.write(WRAPPER.replace("@REAL@", os.path.abspath(MAWPF)).replace("@PY@", sys.executable))
        os.chmod(cls.fake, 0o755)
        # the tests drive the pp solver; a build without it cannot run them
        m8 = os.path.join(cls.maps, "open8.map")
        probe = os.path.join(cls.tmp, "probe.scen")
        subprocess.run([MAWPF, "gen", "-m", m8, "-N", "1", "-o", probe], capture_output=True)
        p = subprocess.run([MAWPF, "solve", "-m", m8, "-i", probe, "-N", "1", "--solver", "pp", "-t", "1",
                            "-o", os.path.join(cls.tmp, "probe.result")], capture_output=True, text=True)
        if p.returncode == 2 and "unknown solver" in p.stderr:
            print(f"\nSKIPPED: {MAWPF} has no pp solver ({p.stderr.strip()})", file=sys.stderr)
            shutil.rmtree(cls.tmp, ignore_errors=True)
            raise unittest.SkipTest("mawpf build without the pp solver")
        cls.suite = cls.write("tiny.toml", SUITE)
        cls.plain = cls.write("plain.toml", PLAIN_SUITE)
        cls.out = os.path.join(cls.tmp, "out", "tiny.jsonl")
        cls.first = cls.bench("run", cls.suite, "-o", cls.out, "-j", "4")

    @classmethod
    def tearDownClass(cls):
        if hasattr(cls, "tmp") and not os.environ.get("KEEP_BENCH_TEST"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def write(cls, name, text):
        path = os.path.join(cls.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    @classmethod
    def bench(cls, *args, check=None, mawpf=None, suite_cap=False):
        extra = ["--maps-dir", cls.maps]
        if args[0] == "run":
            extra += ["--mawpf", mawpf or cls.fake]
            if not suite_cap:
                extra += mem_cap_args(args)
        return run(BENCH, *args, *extra, check=check)

    def lines(self, suite, shard=None):
        p = self.bench("list", suite, *(["--shard", shard] if shard else []), check=0)
        return [ln for ln in p.stdout.splitlines() if ln]

    def by_label(self, rows):
        out = {}
        for r in rows:
            out.setdefault(r["label"], []).append(r)
        return out

    # -- the first run -----------------------------------------------------------------------
    def test_01_rows_written(self):
        self.assertEqual(self.first.returncode, 1, self.first.stderr)  # failures present -> exit 1
        rows = rows_of(self.out)
        expected = self.lines(self.suite)
        self.assertEqual(len(expected), 2 * 2 * 5 + 2 * 2 * 2)
        self.assertEqual(sorted(r["run_id"] for r in rows), sorted(expected))
        lab = self.by_label(rows)
        for r in lab["PP"] + lab["PP restarts"]:
            self.assertEqual(r["status"], "solved", r)
            self.assertIs(r["valid"], True)
            self.assertEqual(r["exit_code"], 0)
            self.assertGreaterEqual(r["soc"], r["soc_lb"])
            self.assertAlmostEqual(r["soc_over_lb"], r["soc"] / r["soc_lb"], places=4)
            for k in ("comp_time_ms", "wall_s", "makespan", "peak_mib"):
                self.assertIsInstance(r[k], (int, float), k)
            self.assertGreater(r["peak_mib"], 0)
            self.assertIn("astar_expansions", r["stats"])  # solver statistics of the result file
            self.assertEqual(r["map"], "open8")
        self.assertEqual({r["options"] == ["--pp-restarts"] for r in lab["PP restarts"]}, {True})
        self.assertIn("[bench]", self.first.stderr)
        self.assertIn("runs done", self.first.stderr)

    def test_02_crash_is_a_row(self):
        rows = self.by_label(rows_of(self.out))["crash"]
        self.assertEqual(len(rows), 4)
        for r in rows:
            self.assertEqual(r["status"], "crash", r)
            self.assertEqual(r["signal"], "SIGSEGV")
            self.assertIs(r["solved"], False)

    def test_03_hang_is_killed(self):
        rows = self.by_label(rows_of(self.out))["hang"]
        self.assertEqual(len(rows), 4)
        for r in rows:
            self.assertEqual(r["status"], "killed", r)
            self.assertGreaterEqual(r["wall_s"], 2.0)  # time limit 1 s + margin 1 s
            self.assertLess(r["wall_s"], 6.0)

    def test_04_invalid_plan_is_flagged(self):
        rows = self.by_label(rows_of(self.out))["tamper"]
        self.assertEqual(len(rows), 4)
        for r in rows:
            self.assertEqual(r["status"], "invalid-plan", r)
            self.assertIs(r["valid"], False)
            self.assertIs(r["solved"], False)
            self.assertIn("soc", r["error"])
            self.assertTrue(os.path.exists(r["result_file"]))  # kept for a post-mortem
        self.assertIn("INVALID PLAN", self.first.stderr)
        self.assertIn("INVALID PLANS: 4", self.first.stdout)

    def test_05_sweep_experiment(self):
        rows = self.by_label(rows_of(self.out))["HM"]
        self.assertEqual({(r["vmax"], r["trot"], r["follower"]) for r in rows},
                         {(v, t, f) for v in (1, 2) for t in (1, 2) for f in ("forbid", "allow")})
        self.assertEqual({r["experiment"] for r in rows}, {"sweep"})
        self.assertTrue(all(r["status"] == "solved" and r["seed"] == 7 for r in rows))
        # the scenario is generated once per map/agents/seed/vmax/trot and shared
        scen = os.path.join(self.tmp, "out", "tiny.work", "scen", "open8")
        self.assertEqual(len([f for f in os.listdir(scen) if f.endswith(".scen")]), 2 * 2 + 4)

    # -- resume ------------------------------------------------------------------------------
    def test_06_resume_runs_nothing(self):
        before = read_text(self.out)
        p = self.bench("run", self.suite, "-o", self.out, "-j", "2")
        self.assertIn("0 to run", p.stderr)
        self.assertEqual(read_text(self.out), before)
        self.assertEqual(p.returncode, 1)  # the summary still reports the earlier failures

    def test_07_resume_after_lost_rows_and_torn_line(self):
        out = os.path.join(self.tmp, "resume.jsonl")
        self.bench("run", self.plain, "-o", out, "-j", "2", check=0)
        lines = read_text(out).splitlines()
        self.assertEqual(len(lines), 3 * 3 * 2)
        with open(out, "w") as f:  # two rows lost, the last write torn in the middle
            f.write("\n".join(lines[:-2]) + "\n" + lines[-1][:25])
        p = self.bench("run", self.plain, "-o", out, "-j", "2", check=0)
        self.assertIn("2 to run", p.stderr)
        self.assertIn("not a result row", p.stderr)
        p = self.bench("run", self.plain, "-o", out, check=0)
        self.assertIn("0 to run", p.stderr)
        self.assertEqual(sorted({r["run_id"] for r in rows_of_lenient(out)}), sorted(self.lines(self.plain)))

    def test_08_retry_status(self):
        out = os.path.join(self.tmp, "retry.jsonl")
        shutil.copy(self.out, out)
        p = self.bench("run", self.suite, "-o", out, "--retry", "crash")
        self.assertIn("4 to run", p.stderr)
        self.assertEqual(len(rows_of(out)), len(rows_of(self.out)) + 4)

    # -- checks before running ---------------------------------------------------------------
    def test_09_preflight_rejects_bad_options(self):
        bad = self.write("bad.toml", PLAIN_SUITE + '[[solvers]]\nlabel = "PP L=3"\nsolver = "pp"\n'
                                                  'options = ["--horizon", "3"]\n'
                                                  '[[solvers]]\nlabel = "nope"\nsolver = "no-such-solver"\n')
        out = os.path.join(self.tmp, "bad.jsonl")
        p = self.bench("run", bad, "-o", out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("'PP L=3' (pp --horizon 3", p.stderr)
        self.assertIn("'nope'", p.stderr)
        self.assertFalse(os.path.exists(out))
        p = self.bench("run", bad, "-o", out, "--no-preflight", "-j", "2")
        self.assertEqual(p.returncode, 1)
        st = {r["label"]: r["status"] for r in rows_of(out)}
        self.assertEqual((st["PP L=3"], st["nope"], st["PP"]), ("bad-options", "bad-options", "solved"))
        # bad-options rows say nothing about the solver: a later run tries them again
        p = self.bench("run", bad, "-o", out, "--no-preflight")
        self.assertIn(f"{2 * 9} to run", p.stderr)

    def test_10_memory_cap(self):
        oom = self.write("oom.toml", 'maps = ["open8"]\nagents = [2]\nmem_cap_mib = 300\n'
                                     '[[solvers]]\nlabel = "oom"\nsolver = "pp"\noptions = ["--x-oom"]\n')
        out = os.path.join(self.tmp, "oom.jsonl")
        self.bench("run", oom, "-o", out, check=1, suite_cap=True)
        self.assertEqual(rows_of(out)[0]["status"], "oom")
        out2 = os.path.join(self.tmp, "nocap.jsonl")
        self.bench("run", oom, "-o", out2, "--mem-cap", "0", check=0)
        self.assertEqual(rows_of(out2)[0]["status"], "solved")

    def test_11_suite_errors_are_one_line(self):
        cases = {
            "typo.toml": PLAIN_SUITE.replace("time_limit", "time_limt"),
            "nomap.toml": PLAIN_SUITE.replace('maps = ["open8"]', 'maps = ["open8", "nowhere"]'),
            "notoml.toml": "maps = [",
        }
        for name, text in cases.items():
            p = self.bench("run", self.write(name, text), "-o", os.path.join(self.tmp, name + ".jsonl"))
            self.assertEqual(p.returncode, 2, name)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertTrue(p.stderr.startswith("bench: "), p.stderr)
        p = self.bench("run", self.plain, "-o", os.path.join(self.tmp, "x.jsonl"), mawpf="/nonexistent/mawpf")
        self.assertEqual(p.returncode, 2)
        self.assertIn("not found", p.stderr)

    def test_12_expansion_is_deterministic(self):
        a = load_suite(self.suite, self.maps)
        b = load_suite(self.suite, self.maps)
        self.assertEqual([r.run_id for r in a.runs], [r.run_id for r in b.runs])
        self.assertEqual([r.index for r in a.runs], list(range(len(a.runs))))
        first = a.runs[0]
        self.assertEqual(first.run_id, "open8|n2|s1|v2|r2|forbid|t1|PP|pp")
        self.assertEqual(a.runs[1].run_id, "open8|n2|s1|v2|r2|forbid|t1|PP restarts|pp --pp-restarts")
        with self.assertRaises(SuiteError):
            load_suite(self.write("dup.toml", PLAIN_SUITE + '[[solvers]]\nlabel = "PP"\nsolver = "pp"\n'), self.maps)
        # overlapping experiments: a run both expand to is run once, under the first
        over = load_suite(self.write("overlap.toml", 'maps = ["open8"]\nagents = [2]\nseeds = 2\n'
                                     '[[solvers]]\nlabel = "PP"\nsolver = "pp"\n'
                                     '[[experiment]]\nname = "a"\n'
                                     '[[experiment]]\nname = "b"\nvmax = [1, 2]\n'), self.maps)
        self.assertEqual([(r.experiment, r.vmax, r.seed) for r in over.runs],
                         [("a", 2, 1), ("a", 2, 2), ("b", 1, 1), ("b", 1, 2)])
        self.assertEqual([r.index for r in over.runs], [0, 1, 2, 3])
        for name in ("paper", "heatmap", "ablation", "tables", "quick"):  # the repository's suites
            self.assertGreater(len(load_suite(os.path.join(ROOT, "bench", "suites", name + ".toml")).runs), 0)

    # -- shards ------------------------------------------------------------------------------
    def test_13_shards_merge_to_the_whole_suite(self):
        full = self.lines(self.plain)
        parts = [self.lines(self.plain, f"{i}/3") for i in (1, 2, 3)]
        self.assertEqual(sorted(sum(parts, [])), sorted(full))  # disjoint and complete
        outs = []
        for i in (1, 2):
            o = os.path.join(self.tmp, "shards", f"s{i}.jsonl")
            self.bench("run", self.plain, "--shard", f"{i}/2", "-o", o, check=0)
            self.assertEqual(sorted(r["run_id"] for r in rows_of(o)), sorted(self.lines(self.plain, f"{i}/2")))
            outs.append(o)
        merged = os.path.join(self.tmp, "shards", "merged.jsonl")
        p = self.bench("merge", merged, *outs, "--suite", self.plain, check=0)
        self.assertIn("0 missing", p.stderr)
        ids = [r["run_id"] for r in rows_of(merged)]
        self.assertEqual(ids, full)  # suite order, each run once
        # rows of runs a suite no longer has are kept, or dropped with --drop-extra
        plus = os.path.join(self.tmp, "shards", "plus.jsonl")
        self.bench("run", self.suite, "-o", plus, check=1)
        p = self.bench("merge", merged + ".k", *outs, plus, "--suite", self.plain, check=0)
        self.assertIn("rows not in the suite (kept)", p.stderr)
        self.assertGreater(len(rows_of(merged + ".k")), len(full))
        p = self.bench("merge", merged + ".d", *outs, plus, "--suite", self.plain, "--drop-extra", check=0)
        self.assertIn("rows not in the suite (dropped)", p.stderr)
        self.assertEqual([r["run_id"] for r in rows_of(merged + ".d")], full)
        # one shard alone: the merge names what is missing
        p = self.bench("merge", merged + ".half", outs[0], "--suite", self.plain, check=1)
        self.assertIn("MISSING", p.stderr)
        # the same shard twice is fine; a differing duplicate is a reported conflict
        rows = rows_of(outs[0])
        rows[0]["status"] = "timeout"
        other = os.path.join(self.tmp, "shards", "other.jsonl")
        with open(other, "w") as f:
            f.write("".join(json.dumps(r) + "\n" for r in rows))
        p = self.bench("merge", merged + ".c", outs[0], outs[0], outs[1], check=0)
        self.assertIn("0 conflicts", p.stderr)
        p = self.bench("merge", merged + ".c", outs[0], other, outs[1], check=1)
        self.assertIn("CONFLICT", p.stderr)

    def test_14_shards_with_gnu_parallel(self):
        if shutil.which("parallel") is None:
            print("\nSKIPPED: GNU parallel is not on PATH (apt-get install parallel); sharding with it "
                  "untested", file=sys.stderr)
            self.skipTest("GNU parallel not installed")
        d = os.path.join(self.tmp, "par")
        os.makedirs(d)
        cmd = ["parallel", "--will-cite", "-j", "3", sys.executable, BENCH, "run", self.plain, "--shard", "{}/3",
               "-o", os.path.join(d, "shard{}.jsonl"), "--maps-dir", self.maps, "--mawpf", self.fake,
               *mem_cap_args(), ":::", "1", "2", "3"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        shards = [os.path.join(d, f"shard{i}.jsonl") for i in (1, 2, 3)]
        ids = [r["run_id"] for s in shards for r in rows_of(s)]
        self.assertEqual(len(ids), len(set(ids)))  # no run doubled
        merged = os.path.join(d, "all.jsonl")
        p = self.bench("merge", merged, *shards, "--suite", self.plain, check=0)
        self.assertEqual([r["run_id"] for r in rows_of(merged)], self.lines(self.plain))  # none lost

    # -- plots -------------------------------------------------------------------------------
    def test_15_plot(self):
        if not have_matplotlib():
            print("\nSKIPPED: matplotlib missing (apt-get install python3-matplotlib): no PNG checked",
                  file=sys.stderr)
            self.skipTest("matplotlib missing")
        d = os.path.join(self.tmp, "plots")
        p = run(PLOT, self.out, "--out", d, "--heatmap-label", "HM", "--ablation-labels", "PP", "PP restarts",
                "--table", "PP vs restarts", "PP", "PP restarts", "--labels", "PP", "PP restarts", "crash",
                "hang", "tamper", check=0)
        expected = ["per_map_grid.png", "per_map/open8.png", "cactus.png", "ablation.png",
                    "heatmap_open8_forbid_n2.png", "heatmap_open8_allow_n2.png", "results.md"]
        for name in expected:
            path = os.path.join(d, name)
            self.assertTrue(os.path.isfile(path) and os.path.getsize(path) > 0, f"{name}: {p.stdout}")
        with open(os.path.join(d, "per_map_grid.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        md = read_text(os.path.join(d, "results.md"))
        self.assertIn("### PP vs restarts", md)
        self.assertIn("| PP | 1.00 | 1.00 |", md)
        self.assertIn("| map | agents | PP | PP restarts | crash | hang | tamper |", md)
        self.assertIn("INVALID PLAN", md)
        # an empty results file: every group empty, nothing may crash
        empty = self.write("empty.jsonl", "")
        p = run(PLOT, empty, "--out", os.path.join(d, "empty"), check=0)
        self.assertTrue(os.path.isfile(os.path.join(d, "empty", "results.md")))

    def test_16_plot_markdown_only(self):
        d = os.path.join(self.tmp, "plots-md")
        # default labels (those of bench/suites/*.toml), none of them in this file
        run(PLOT, self.out, "--out", d, "--markdown-only", check=0)
        self.assertEqual(os.listdir(d), ["results.md"])
        md = read_text(os.path.join(d, "results.md"))
        self.assertIn("| map | agents | PP | PP restarts | crash | hang | tamper | HM |", md)
        self.assertIn("_No runs in these files for: Heatmaps over Vmax x Trot (LaCAM L=6); Ablation (All, "
                      "-Division sort, -Pruning); Success rate: classic vs multi-step PIBT; Success rate: "
                      "macro-successor vs rolling horizon (LaCAM, L=6)._", md)
        self.assertNotIn("### Ablation", md)

    def test_17_seed_slice_then_the_rest(self):
        full = self.lines(self.plain)
        p = self.bench("list", self.plain, "--seeds", "1", check=0)
        first_seed = [ln for ln in p.stdout.splitlines() if ln]
        self.assertEqual(first_seed, [rid for rid in full if "|s1|" in rid])
        self.assertEqual(len(first_seed) * 3, len(full))
        # a 1-seed slice, then the whole suite into the same file: only the other seeds run
        o = os.path.join(self.tmp, "slice", "plain.jsonl")
        self.bench("run", self.plain, "--seeds", "1", "-o", o, "-j", "2", check=0)
        self.assertEqual(sorted(r["run_id"] for r in rows_of(o)), sorted(first_seed))
        p = self.bench("run", self.plain, "-o", o, "-j", "2", check=0)
        self.assertIn(f"{len(first_seed)} already in", p.stderr)
        self.assertEqual(sorted(r["run_id"] for r in rows_of(o)), sorted(full))
        bad = self.bench("list", self.plain, "--seeds", "0")
        self.assertEqual(bad.returncode, 2)
        self.assertIn("need a positive integer", bad.stderr)

    def test_18_paper_findings(self):
        missing = os.path.join(self.tmp, "none.jsonl")
        p = run(FINDINGS, "--paper", self.out, "--heatmap", self.out, "--ablation", missing, check=0)
        # the tiny suite's Vmax=Trot=2/forbid rows: 2 counts x 2 seeds per label
        self.assertIn("| PP | 4/4 | 1.000 |", p.stdout)
        self.assertIn("| crash | 0/4 | 0.000 | 0/1 |", p.stdout)
        self.assertIn("| open8 | 3 | 3 | <2 |", p.stdout)  # largest count: PP, PP restarts, crash
        self.assertIn(f"_{missing}: no such file_", p.stdout)
        empty = self.write("findings-empty.jsonl", "")
        self.assertEqual(run(FINDINGS, "--paper", empty).returncode, 1)


def rows_of_lenient(path):
    out = []
    with open(path) as f:
        for line in f:
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                pass
    return out


if __name__ == "__main__":
    argv = sys.argv[:1]
    args = iter(sys.argv[1:])
    for a in args:
        if a == "--mawpf":
            MAWPF = next(args)
        elif a.startswith("--mawpf="):
            MAWPF = a.split("=", 1)[1]
        elif a == "--mem-cap":
            MEM_CAP = next(args)
        else:
            argv.append(a)
    unittest.main(argv=argv, verbosity=2)

"""The mawpf benchmark harness: suite files, running, results files (docs/benchmarking.md)."""

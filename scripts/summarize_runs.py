#!/usr/bin/env python3
"""Markdown table per (experiment, map, agents) of a bench.py results file:
solved, median comp_time of solved runs, median SoC/LB, peak memory.
usage: scripts/summarize_runs.py RESULTS.jsonl"""
import json, statistics as st, sys
from collections import defaultdict
rows=[json.loads(l) for l in open(sys.argv[1])]
g=defaultdict(list)
for r in rows: g[(r['experiment'], r['label'], r['map'], r['agents'])].append(r)
print("| solver | map | agents | solved | median comp_time ms (solved) | median SoC/LB | median peak MiB | max peak MiB |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for (e,l,m,n),rs in g.items():
    s=[r for r in rs if r['status']=='solved']
    med=lambda xs,f="%.1f": f%st.median(xs) if xs else "-"
    print(f"| {l} | {m} | {n} | {len(s)}/{len(rs)} | {med([r['comp_time_ms'] for r in s],'%.0f')} | {med([r['soc_over_lb'] for r in s],'%.3f')} | {med([r['peak_mib'] for r in rs],'%.0f')} | {max(r['peak_mib'] for r in rs):.0f} |")
bad=[r for r in rows if r['status']=='solved' and not r.get('valid')]
print("solved but invalid:", len(bad), " statuses:", {k:sum(1 for r in rows if r['status']==k) for k in set(r['status'] for r in rows)})

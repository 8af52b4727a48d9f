#!/usr/bin/env python3
"""Per-iteration cost against the tree size, from the progress rows of OMPL-format benchmark logs
(lgsst-bench and ompl-sst-stl write them: time, iterations and graph states every 0.05 s).

    tree_curve.py LABEL=RUN.log ... > curves-tree-size.csv

For every pair of consecutive progress rows of every run: the time per iteration between them
(microseconds) and the tree size (mean of the two graph-state counts), binned by quarter decades of
the tree size; prints the median per bin and how many intervals fell in it, as CSV."""
import math, sys
def runs(path):
    lines = open(path).read().splitlines()
    i = next(k for k, l in enumerate(lines) if l.endswith("progress properties for each run"))
    nprop = int(lines[i].split()[0])
    names = [lines[i + 1 + j].rsplit(" ", 1)[0] for j in range(nprop)]
    k = i + 1 + nprop
    nruns = int(lines[k].split()[0])
    for r in range(nruns):
        rows = []
        for cell in lines[k + 1 + r].split(";"):
            if not cell.strip(): continue
            v = cell.rstrip(",").split(",")
            rows.append(dict(zip(names, v)))
        yield rows
bins = [10 ** (e / 4) for e in range(8, 26)]  # quarter decades 1e2 .. 1e6.25
print("label,nodes,us_per_iteration,samples")
for arg in sys.argv[1:]:
    label, path = arg.split("=", 1)
    acc = {}
    for rows in runs(path):
        for a, b in zip(rows, rows[1:]):
            di = float(b["iterations"]) - float(a["iterations"])
            dt = float(b["time"]) - float(a["time"])
            n = 0.5 * (float(a["graph states"]) + float(b["graph states"]))
            if di <= 0 or n <= 0: continue
            e = round(4 * math.log10(n)) / 4
            acc.setdefault(e, []).append(1e6 * dt / di)
    for e in sorted(acc):
        v = sorted(acc[e]); med = v[len(v) // 2]
        print(f"{label},{10**e:.0f},{med:.3f},{len(v)}")

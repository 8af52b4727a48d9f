#!/usr/bin/env python3
"""Per-iteration cost against the tree size, from the progress rows of OMPL-format benchmark logs
(lgsst-bench and ompl-sst-stl write them: time, iterations and graph states every 0.05 s).

    tree_curve.py LABEL=RUN.log ... > curves-tree-size.csv

For every pair of consecutive progress rows of every run (of every planner in the log): the time per
iteration between them (microseconds) and the tree size (mean of the two graph-state counts), binned
by quarter decades of the tree size; prints the median per bin and how many intervals fell in it, as
CSV. The log is read by the parser that tests/tools/check-ompl-log.py checks against OMPL's own reader."""
import importlib.util
import math
import os
import sys

_checker = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "tools", "check-ompl-log.py")
_spec = importlib.util.spec_from_file_location("check_ompl_log", _checker)
_check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_check)


def intervals(path):
    """(tree size, microseconds per iteration) for consecutive progress rows of every run."""
    for planner in _check.parse_log(path)["planners"]:
        names = [n for n, _ in planner["progress_properties"]]
        t, it, gs = names.index("time"), names.index("iterations"), names.index("graph states")
        for rows in planner["progress"]:
            for a, b in zip(rows, rows[1:]):
                di = float(b[it]) - float(a[it])
                n = 0.5 * (float(a[gs]) + float(b[gs]))
                if di > 0 and n > 0:
                    yield n, 1e6 * (float(b[t]) - float(a[t])) / di


print("label,nodes,us_per_iteration,samples")
for arg in sys.argv[1:]:
    label, path = arg.split("=", 1)
    acc = {}
    for n, us in intervals(path):
        acc.setdefault(round(4 * math.log10(n)) / 4, []).append(us)
    for e in sorted(acc):
        v = sorted(acc[e])
        print(f"{label},{10**e:.0f},{v[len(v) // 2]:.3f},{len(v)}")

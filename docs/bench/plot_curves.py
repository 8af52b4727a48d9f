#!/usr/bin/env python3
"""Plots the curves of issue 12 (docs/benchmarks.md, "Curves") from the CSV files next to this
script into docs/img/curves-issue12.svg: per-iteration cost against the tree size
(curves-tree-size.csv, written by tree_curve.py), first solution and enumeration time against the
number of goals (curves-ring.csv), instructions per iteration and collision-query cost against the
obstacles (curves-obstacles.csv), monitor cost against the number of conjuncts (curves-monitor.csv).

    /usr/bin/python3 docs/bench/plot_curves.py   (needs python3-matplotlib)
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))


def rows(name):
    return list(csv.DictReader(open(os.path.join(here, name))))


def finish(axis, title, xlabel, ylabel=None, legend_size=7):
    """Labels, title, legend and grid of one panel (scales are set by the panel)."""
    axis.set_xlabel(xlabel)
    if ylabel:
        axis.set_ylabel(ylabel)
    axis.set_title(title, fontsize=10)
    axis.legend(fontsize=legend_size)
    axis.grid(True, which="both", alpha=0.3)


fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))

# (a) per-iteration cost against the tree size
a = ax[0][0]
tree = rows("curves-tree-size.csv")
styles = {}
for r in tree:
    styles.setdefault(r["label"], []).append((float(r["nodes"]), float(r["us_per_iteration"]), int(r["samples"])))
for label, pts in styles.items():
    a.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=label)
a.set_xscale("log")
a.set_yscale("log")
finish(a, "(a) per-iteration cost against the tree size", "tree size (graph states)",
       "time per iteration (us), median")

# (b) goals on a ring
b = ax[0][1]
ring = rows("curves-ring.csv")
n = [int(r["n"]) for r in ring]
b.plot(n, [float(r["wide_median_s"]) for r in ring], "o-", label="LG first solution, wide windows")
b.plot(n, [float(r["tight_median_s"]) for r in ring], "s-", label="LG first solution, tight windows")
b.plot(n, [float(r["tight_sst_median_s"]) for r in ring], "^--", label="SST-STL first solution, tight")
b.plot(n, [max(float(r["enumeration_ms"]), 0.05) / 1000 for r in ring], "x:", color="k",
       label="CandidatePlans enumeration (wide)")
b.axhline(2.0, color="#888", ls="--", lw=1)
b.text(2, 2.1, "2 s (issue 12, 12 goals)", fontsize=7, color="#555")
b.set_yscale("log")
finish(b, "(b) goals on a ring", "goals on the ring", "seconds (median over 20 seeds; SST-STL 5)")

# (c) obstacles: the tree's iterations per second (wall clock, one run each) and, where measured,
# callgrind's instructions per iteration relative to the empty map's
c = ax[1][0]
obs = rows("curves-obstacles.csv")
for ws, mark, name in (("shapes", "o-", "boxes as shapes"), ("map2000", "s--", "boxes in a 2000 x 2000 map")):
    pts = [r for r in obs if r["workspace"] == ws]
    xs = [max(int(r["boxes"]), 10) for r in pts]
    c.plot(xs, [float(r["lg_tree_it_per_s"]) / 1000 for r in pts], mark, color="#1f77b4", label=f"LG-SST-STL, {name}")
    c.plot(xs, [float(r["sst_tree_it_per_s"]) / 1000 for r in pts], mark, color="#d62728", label=f"SST-STL, {name}")
empty = next(float(r["lg_instructions_per_iteration"]) for r in obs if r["boxes"] == "0")
empty_rate = next(float(r["lg_tree_it_per_s"]) for r in obs if r["boxes"] == "0" and r["workspace"] == "shapes")
ins = [r for r in obs if r["lg_instructions_per_iteration"]]
c.plot([max(int(r["boxes"]), 10) for r in ins],
       [empty_rate / 1000 * empty / float(r["lg_instructions_per_iteration"]) for r in ins], "k^", ms=7,
       label="LG: the empty map's rate scaled by instructions (callgrind)")
c.axhline(empty_rate / 2000, color="#888", ls=":", lw=1)
c.text(12, empty_rate / 2000 * 1.05, "50% of the empty map (target)", fontsize=7, color="#555")
c.set_xscale("log")
finish(c, "(c) iterations per second against the obstacles", "random 0.2 m boxes in 40 x 40 m (0 plotted at 10)",
       "thousand iterations / s (tree phase)", legend_size=6)

# (d) monitor
d = ax[1][1]
mon = rows("curves-monitor.csv")
k = [int(r["conjuncts"]) for r in mon]
d.plot(k, [float(r["step_ns_per_sample"]) for r in mon], "o-", label="incremental monitor, ns / sample")
d.plot(k, [float(r["verdict_ns_per_edge"]) for r in mon], "s-", label="verdict, ns / edge")
d.plot(k, [float(r["offline_ns_per_sample"]) for r in mon], "^--", label="offline robustness, ns / sample")
d.set_xscale("log", base=2)
d.set_yscale("log")
finish(d, "(d) STL monitor cost against the specification size", "timed conjuncts in the specification")

fig.suptitle("Issue 12 curves (one thread, this machine; data: docs/bench/curves-*.csv)", fontsize=11)
fig.tight_layout()
out = os.path.join(here, "..", "img", "curves-issue12.svg")
fig.savefig(out, metadata={"Date": None})
print("wrote", os.path.normpath(out))

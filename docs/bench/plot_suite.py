#!/usr/bin/env python3
"""Plots docs/bench/suite-ninth-session.csv (the example suite, 20 seeds x 10 s, stop at first; the
table of docs/benchmarks.md, "Stay-within orders and targets, slices by rank") as
docs/img/suite-first-solution.svg: per problem, the median first-solution time of LG-SST-STL and
plain SST-STL with the range over the solved runs, and how many of the runs each solved.

    /usr/bin/python3 docs/bench/plot_suite.py   (needs python3-matplotlib)
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "suite-ninth-session.csv"))))
rows.reverse()  # first problem on top
fig, ax = plt.subplots(figsize=(9, 0.32 * len(rows) + 1.4))
for i, r in enumerate(rows):
    for off, key, colour, label in ((0.17, "lg", "#1f77b4", "LG-SST-STL"), (-0.17, "sst", "#d62728", "SST-STL")):
        if not r[f"{key}_median_s"]:
            continue
        med, lo, hi = (float(r[f"{key}_{k}"]) for k in ("median_s", "min_s", "max_s"))
        ax.errorbar(med, i + off, xerr=[[med - lo], [hi - med]], fmt="o", ms=4, color=colour, capsize=2,
                    lw=1, label=label if i == 0 else None)
    ax.text(14, i, f"{r['lg_solved']}/{r['runs']}  {r['sst_solved']}/{r['runs']}", va="center", fontsize=8,
            family="monospace")
ax.axvline(0.5, color="#888", ls="--", lw=1)
ax.text(0.5, len(rows) - 0.2, " 0.5 s (issue 10)", fontsize=8, color="#555", va="bottom")
ax.set_xscale("log")
ax.set_xlim(1e-4, 12)
ax.set_yticks(range(len(rows)))
ax.set_yticklabels([r["problem"] for r in rows], fontsize=8)
ax.set_ylim(-0.7, len(rows) + 0.3)
ax.set_xlabel("first solution (s): median over the solved runs, range min-max; right: solved LG, SST")
ax.legend(loc="lower left", fontsize=8)
ax.set_title("33 example problems, 20 seeds x 10 s, one thread, stop at first", fontsize=10)
fig.tight_layout()
out = os.path.join(here, "..", "img", "suite-first-solution.svg")
fig.savefig(out, metadata={"Date": None})
print("wrote", os.path.normpath(out))

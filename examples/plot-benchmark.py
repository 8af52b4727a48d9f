#!/usr/bin/python3
"""Plots lgsst benchmark logs (OMPL's log format, as lgsst-bench and ompl-sst-stl write them).

Needs Python 3 and matplotlib: Debian's `apt-get install -y python3-matplotlib`, which installs it for
/usr/bin/python3 (hence the first line; run it as `/usr/bin/python3 examples/plot-benchmark.py ...` where
another python3 comes first in PATH).

    examples/plot-benchmark.py LOG [LOG...] [--out docs/img] [--prefix bench-] [--format svg|png]

Logs of the same experiment (e.g. lgsst-bench's and ompl-sst-stl's on one problem) go into one figure,
<out>/<prefix><experiment>.<format>, in the manner of the paper's figure "Comparison of the SST-STL and
LG-SST-STL planners": per planner, the robustness of the best trajectory and the best cost over time
(median line, quartile band), the share of runs solved over time and the graph states over time, and
box plots of the time to first solution and of the graph states at the end.

Values the log stores as NULL for SQLite ("nan", "inf") are read back as what they mean here: a
robustness "nan" is -inf (nothing measured yet: a window not reached), a best cost "inf" is +inf (no
satisfying trajectory yet). Quartiles are order statistics, so they may be infinite; infinite parts of a
curve are not drawn (the solved-share panel shows when the cost becomes finite).
"""

import argparse
import importlib.util
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
# The log parser is the one the tests check against OMPL's own reader (tests/tools/check-ompl-log.py).
_CHECKER = next(
    p
    for p in (os.path.join(HERE, "check-ompl-log.py"), os.path.join(HERE, "..", "tests", "tools", "check-ompl-log.py"))
    if os.path.exists(p)
)
_spec = importlib.util.spec_from_file_location("check_ompl_log", _CHECKER)
_check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_check)
parse_log = _check.parse_log

COLORS = {"lg-sst-stl": "#1f77b4", "sst-stl": "#ff7f0e", "ompl-sst-stl": "#2ca02c"}
LABELS = {"lg-sst-stl": "LG-SST-STL (lgsst)", "sst-stl": "SST-STL (lgsst)", "ompl-sst-stl": "SST-STL (OMPL 1.5.2)"}
ORDER = ["lg-sst-stl", "sst-stl", "ompl-sst-stl"]


def number(text, null):
    """A log value: "" / "nan" -> `null`, "inf" -> +inf."""
    if text in ("", "nan"):
        return null
    if text == "inf":
        return math.inf
    return float(text)


def load(paths):
    """{experiment: {planner: {"runs": [dict], "progress": [ {column: np.array} ]}}}."""
    experiments = {}
    for path in paths:
        log = parse_log(path)
        exp = experiments.setdefault(log["name"], {"time_limit": log["timelimit"], "planners": {}})
        exp["time_limit"] = max(exp["time_limit"], log["timelimit"])
        for p in log["planners"]:
            entry = exp["planners"].setdefault(p["name"], {"runs": [], "progress": []})
            names = [n for n, _ in p["properties"]]
            for values in p["runs"]:
                entry["runs"].append({n: v for n, v in zip(names, values)})
            pnames = [n for n, _ in p["progress_properties"]]
            for samples in p["progress"]:
                cols = {}
                for i, n in enumerate(pnames):
                    null = -math.inf if n == "robustness" else (math.inf if n == "best cost" else math.nan)
                    cols[n] = np.array([number(s[i], null) for s in samples], dtype=float)
                entry["progress"].append(cols)
    return experiments


def quantiles(matrix):
    """Median and quartiles per column, as order statistics (exact with infinities)."""
    if matrix.size == 0:
        return None
    return [np.quantile(matrix, q, axis=0, method="nearest") for q in (0.25, 0.5, 0.75)]


def on_grid(progress, column):
    """Runs x grid matrix of `column`, on the grid of the shortest run (all runs share the grid)."""
    series = [p[column] for p in progress if column in p and len(p[column])]
    if not series:
        return None, None
    n = min(len(s) for s in series)
    times = [p["time"][:n] for p in progress if column in p and len(p[column])][0]
    return times, np.vstack([s[:n] for s in series])


def finite(a):
    b = np.array(a, dtype=float)
    b[~np.isfinite(b)] = np.nan
    return b


def band(ax, progress_by_planner, column, ylabel, log_scale=False):
    drawn = False
    for name in progress_by_planner:
        times, m = on_grid(progress_by_planner[name], column)
        if times is None:
            continue
        lo, med, hi = quantiles(m)
        color = COLORS.get(name)
        ax.fill_between(times, finite(lo), finite(hi), color=color, alpha=0.2, linewidth=0)
        ax.plot(times, finite(med), color=color, label=LABELS.get(name, name), linewidth=1.6)
        drawn = True
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    if log_scale:
        ax.set_yscale("log")
    ax.grid(True, color="#dddddd", linewidth=0.6)
    return drawn


def boxes(ax, runs_by_planner, column, ylabel, log_scale=False):
    data, labels, colors = [], [], []
    for name, runs in runs_by_planner.items():
        values = [number(r.get(column, ""), math.nan) for r in runs]
        values = [v for v in values if math.isfinite(v)]
        solved = sum(1 for r in runs if r.get("solved") == "1")
        labels.append("%s\n%d/%d solved" % (LABELS.get(name, name).replace(" (", "\n("), solved, len(runs)))
        data.append(values)
        colors.append(COLORS.get(name, "#777777"))
    positions = list(range(1, len(data) + 1))
    nonempty = [i for i, d in enumerate(data) if d]
    if nonempty:
        bp = ax.boxplot([data[i] for i in nonempty], positions=[positions[i] for i in nonempty], widths=0.5,
                        patch_artist=True, showfliers=True, medianprops={"color": "black"})
        for patch, i in zip(bp["boxes"], nonempty):
            patch.set_facecolor(colors[i])
            patch.set_alpha(0.5)
        for i in nonempty:
            jitter = np.linspace(-0.12, 0.12, len(data[i])) if len(data[i]) > 1 else [0.0]
            ax.scatter([positions[i] + j for j in jitter], data[i], s=9, color=colors[i], zorder=3)
    for i, d in enumerate(data):
        if not d:
            ax.text(positions[i], 0.5, "none", transform=ax.get_xaxis_transform(), ha="center", va="center",
                    color="#777777")
    ax.set_xticks(positions)
    ax.set_xticklabels(labels, fontsize=7)
    ax.set_xlim(0.4, len(data) + 0.6)
    ax.set_ylabel(ylabel)
    if log_scale and any(v > 0 for d in data for v in d):
        ax.set_yscale("log")
        # label the minor ticks too: the boxes often span less than a decade
        ax.yaxis.set_minor_formatter(matplotlib.ticker.LogFormatterSciNotation(labelOnlyBase=False,
                                                                               minor_thresholds=(2, 0.4)))
    ax.grid(True, axis="y", color="#dddddd", linewidth=0.6)


def figure(name, exp, out_path):
    planners = {p: exp["planners"][p] for p in sorted(exp["planners"], key=lambda n: (ORDER.index(n) if n in ORDER else 99, n))}
    progress = {p: v["progress"] for p, v in planners.items()}
    runs = {p: v["runs"] for p, v in planners.items()}
    nruns = ", ".join("%s %d" % (p, len(v["runs"])) for p, v in planners.items())
    fig, axes = plt.subplots(2, 3, figsize=(13.5, 7.6))
    fig.suptitle("%s: %s runs, %g s each" % (name, nruns, exp["time_limit"]), fontsize=11)
    band(axes[0][0], progress, "robustness", "robustness of the best trajectory")
    axes[0][0].axhline(0.0, color="#999999", linewidth=0.8, linestyle="--")
    band(axes[0][1], progress, "best cost", "best cost J (satisfying trajectories)")
    # the share of solved runs: a mean over runs, not a quantile
    for p, prog in progress.items():
        times, m = on_grid(prog, "best cost")
        if times is None:
            continue
        axes[0][2].plot(times, 100.0 * np.mean(np.isfinite(m), axis=0), color=COLORS.get(p), label=LABELS.get(p, p))
    axes[0][2].set_ylim(-3, 103)
    axes[0][2].set_xlabel("time (s)")
    axes[0][2].set_ylabel("runs with a satisfying trajectory (%)")
    axes[0][2].grid(True, color="#dddddd", linewidth=0.6)
    band(axes[1][0], progress, "graph states", "graph states", log_scale=True)
    boxes(axes[1][1], runs, "time to first solution", "time to first solution (s)")
    boxes(axes[1][2], runs, "graph states", "graph states at the end", log_scale=True)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if not handles:
        handles, labels = axes[1][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False, fontsize=9)
    fig.text(0.5, 0.045, "lines: median over runs; bands: quartiles; a curve is missing where the median is infinite "
             "(robustness -inf: a window not reached yet; cost inf: no satisfying trajectory yet)",
             ha="center", fontsize=7.5, color="#555555")
    fig.tight_layout(rect=(0, 0.07, 1, 0.96))
    fig.savefig(out_path, metadata={"Date": None} if out_path.endswith(".svg") else None)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("logs", nargs="+")
    ap.add_argument("--out", default=".", help="folder of the figures (default: current)")
    ap.add_argument("--prefix", default="bench-", help="file name prefix (default %(default)s)")
    ap.add_argument("--format", default="svg", choices=["svg", "png"])
    args = ap.parse_args()
    plt.rcParams["svg.hashsalt"] = "lgsst"  # reproducible SVG ids
    plt.rcParams["font.size"] = 9
    try:
        experiments = load(args.logs)
    except (OSError, _check.LogFormatError, ValueError) as e:
        print("plot-benchmark: %s" % e, file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    for name, exp in experiments.items():
        path = os.path.join(args.out, "%s%s.%s" % (args.prefix, name, args.format))
        figure(name, exp, path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Plans the paper's experiment 3 from Python and plots it (needs the lgsst module and matplotlib).

    PYTHONPATH=build/default/python /usr/bin/python3 examples/python/plan_experiment3.py \
        [--problem examples/problems/paper-exp3.json] [--seed 1] [--time-limit 10] [--stop-at-first] \
        [--out paper-exp3.png]

Left: the workspace, the goal discs of the specification's F[a,b](dist((x,y),(cx,cy)) <= r) terms
with their windows, the start and the trajectory. Right, top: each goal predicate's robustness over
time (lgsst.robustness_trace) with the goal's window; bottom: the robustness as lgsst.Monitor sees
it while the samples arrive (the offline robustness of the samples so far, -inf until the last
window opens, and the bounds on every extension), ending at the result's robustness. Writes a PNG (matplotlib's Agg backend: no
display needed). Exit 0 satisfied, 1 not satisfied.
"""

import argparse
import json
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

import lgsst  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
GOAL = re.compile(r"F\[([^,\]]+),([^\]]+)\]\(dist\(\(x,\s*y\),\s*\(([^,]+),([^)]+)\)\)\s*<=\s*([^)]+)\)")


def goals(spec):
    """(a, b, cx, cy, r) of every F[a,b](dist((x,y),(cx,cy)) <= r) term, in the normalised text."""
    return [tuple(float(v) for v in m.groups()) for m in GOAL.finditer(spec)]


def draw_workspace(ax, problem):
    ws = problem["workspace"]
    ax.add_patch(Rectangle((ws["x"][0], ws["y"][0]), ws["x"][1] - ws["x"][0], ws["y"][1] - ws["y"][0],
                           fill=False, lw=1.5))
    for o in ws.get("obstacles", []):
        if o["type"] == "box":
            (x0, y0), (x1, y1) = o["min"], o["max"]
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.4"))
        elif o["type"] == "circle":
            ax.add_patch(Circle(o["center"], o["radius"], color="0.4"))
        else:
            ax.add_patch(Polygon(o["points"], color="0.4"))
    ax.set_xlim(ws["x"][0] - 0.2, ws["x"][1] + 0.2)
    ax.set_ylim(ws["y"][0] - 0.2, ws["y"][1] + 0.2)
    ax.set_aspect("equal")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--problem", default=str(HERE.parent / "problems" / "paper-exp3.json"))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--stop-at-first", action="store_true")
    parser.add_argument("--out", default="paper-exp3.png")
    args = parser.parse_args()

    problem = json.loads(pathlib.Path(args.problem).read_text())
    result = lgsst.plan(args.problem, seed=args.seed, time_limit=args.time_limit,
                        stop_at_first=args.stop_at_first)
    print(result)

    # Robustness over time: the planner's incremental monitor, fed the trajectory sample by sample.
    monitor = lgsst.Monitor(problem["spec"], result.state_names)
    value, lower, upper = [], [], []
    for t, state in zip(result.times, result.states):
        monitor.push(t, state)
        value.append(monitor.value)
        lower.append(monitor.lower)
        upper.append(monitor.upper)
    assert monitor.value == result.robustness, "the monitor ends at the offline robustness"

    fig = plt.figure(figsize=(14, 6))
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 1.3])
    ax, ag, ar = fig.add_subplot(grid[:, 0]), fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    draw_workspace(ax, problem)
    colors = plt.get_cmap("tab10")
    signals = {n: result.states[:, i] for i, n in enumerate(result.state_names)}
    for i, (a, b, cx, cy, r) in enumerate(goals(lgsst.parse(problem["spec"], result.state_names))):
        c = colors(i % 10)
        ax.add_patch(Circle((cx, cy), r, color=c, alpha=0.35))
        ax.annotate(f"g{i} [{a:g},{b:g}]", (cx, cy), textcoords="offset points", xytext=(8, 8), fontsize=8)
        # The goal predicate's robustness at every sample (r - distance), and the goal's time window.
        margin = lgsst.robustness_trace(f"dist((x,y),({cx!r},{cy!r})) <= {r!r}", result.times, signals)
        ag.plot(result.times, margin, color=c, lw=1, label=f"g{i}")
        ag.axvspan(a, min(b, result.times[-1]), color=c, alpha=0.08)
    ag.axhline(0.0, color="k", lw=0.8)
    ag.set_ylim(-1.5, 0.5)
    ag.set_ylabel("r - distance to goal")
    ag.legend(loc="lower right", fontsize=7, ncol=3)
    ag.set_title("goal predicates over time (shaded: each goal's window)")
    xs, ys = result.states[:, 0], result.states[:, 1]
    path = ax.scatter(xs, ys, c=result.times, s=3, cmap="viridis")
    ax.plot(xs, ys, lw=0.6, color="tab:blue", alpha=0.5)
    ax.plot(xs[0], ys[0], "ko", ms=5)
    fig.colorbar(path, ax=ax, label="t (s)", shrink=0.8)
    ax.set_title(f"{result.problem}, seed {result.seed}: "
                 f"{'satisfied' if result.satisfied else 'NOT satisfied'}, robustness {result.robustness:.4f}")

    finite = lambda vs: [v if math.isfinite(v) else float("nan") for v in vs]  # noqa: E731
    ar.plot(result.times, finite(value), label="robustness of the samples so far", color="tab:blue")
    ar.plot(result.times, finite(upper), label="upper bound on every extension", color="tab:orange", lw=0.8)
    ar.plot(result.times, finite(lower), label="lower bound", color="tab:purple", lw=0.8, ls=":")
    ar.axhline(0.0, color="k", lw=0.8)
    ar.axhline(result.robustness, color="tab:green", ls="--", lw=0.8, label="final robustness")
    ar.set_xlim(ag.get_xlim())
    ar.set_ylim(-1.0, 0.5)
    ar.set_xlabel("t (s)")
    ar.set_ylabel("robustness")
    ar.legend(loc="lower right", fontsize=7)
    ar.set_title(f"lgsst.Monitor over the trajectory ({result.iterations} iterations, "
                 f"{result.planning_time:.2f} s)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0 if result.satisfied else 1


if __name__ == "__main__":
    sys.exit(main())

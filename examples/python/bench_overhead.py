#!/usr/bin/python3
"""Overhead of one lgsst.plan() call against the lgsst-plan program (docs/benchmarks.md "Python").

    PYTHONPATH=build/default/python /usr/bin/python3 examples/python/bench_overhead.py \
        --program build/default/examples/lgsst-plan [--problem examples/problems/paper-exp1.json] [--runs 20]

Plans the problem with stop_at_first (seed 1) `runs` times each way, interleaved (program, module,
program, ...) so that a machine busy with other work slows both alike, and prints the medians of the
wall time and of the planning_time each reports: for the program, the process's wall time (start-up,
loading, planning, writing --out) and its result file's planning_time; for the module, the wall time of
the plan() call (loading, planning, building the arrays and the result JSON) and result.planning_time;
then the module alone, `runs` calls back to back.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import lgsst

HERE = pathlib.Path(__file__).resolve().parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--program", required=True)
    parser.add_argument("--problem", default=str(HERE.parent / "problems" / "paper-exp1.json"))
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as scratch:
        problem = pathlib.Path(scratch) / "problem.json"
        doc = json.loads(pathlib.Path(args.problem).read_text())
        doc["planner"]["stop_at_first"] = True
        problem.write_text(json.dumps(doc))
        out = pathlib.Path(scratch) / "out.json"
        prog_wall, prog_plan, mod_wall, mod_plan, same = [], [], [], [], 0
        for _ in range(args.runs):
            start = time.perf_counter()
            subprocess.run([args.program, str(problem), "--out", str(out), "--quiet"], check=True,
                           stdout=subprocess.DEVNULL)
            prog_wall.append(time.perf_counter() - start)
            program = json.loads(out.read_text())
            prog_plan.append(program["planning_time"])

            start = time.perf_counter()
            r = lgsst.plan(problem)
            mod_wall.append(time.perf_counter() - start)
            mod_plan.append(r.planning_time)
            same += r.to_dict()["trajectory"] == program["trajectory"]
        # The module alone, calls back to back (warm caches, no process in between).
        warm_wall, warm_plan = [], []
        for _ in range(args.runs):
            start = time.perf_counter()
            r = lgsst.plan(problem)
            warm_wall.append(time.perf_counter() - start)
            warm_plan.append(r.planning_time)

    ms = lambda xs: f"{1000 * statistics.median(xs):8.3f} ms"  # noqa: E731
    print(f"{doc.get('name', problem.stem)}, stop_at_first, seed {doc['planner'].get('seed', 1)}, "
          f"{args.runs} runs each, interleaved; medians:")
    print(f"  lgsst-plan process   wall {ms(prog_wall)}   planning_time {ms(prog_plan)}")
    print(f"  lgsst.plan() call    wall {ms(mod_wall)}   planning_time {ms(mod_plan)}")
    print(f"  plan() back to back  wall {ms(warm_wall)}   planning_time {ms(warm_plan)}")
    print(f"  wall - planning_time: program {ms([w - p for w, p in zip(prog_wall, prog_plan)])}, "
          f"plan() {ms([w - p for w, p in zip(mod_wall, mod_plan)])}, "
          f"back to back {ms([w - p for w, p in zip(warm_wall, warm_plan)])}")
    print(f"  same trajectory in {same} of {args.runs} pairs")


if __name__ == "__main__":
    main()

"""lgsst.plan() against the lgsst-plan program: same problem, seed and max_iterations, same result file."""

import json
import re
import threading
import time

import numpy as np
import pytest

import lgsst
from conftest import PROBLEMS, run

# The only values of a result file that depend on the clock.
CLOCK_FIELDS = re.compile(r'"(planning_time|time_to_first_solution)": [^,\n]*')


def mask_clock(text):
    masked, count = CLOCK_FIELDS.subn(r'"\1": CLOCK', text)
    assert count == 2, "both clock fields are in the result file"
    return masked


def bounded(name, **planner):
    """A paper problem whose run is bounded by iterations, not by the clock (so it is reproducible)."""
    doc = json.loads((PROBLEMS / f"{name}.json").read_text())
    doc["planner"].update({"max_iterations": 20000, "time_limit": 1000.0}, **planner)
    return doc


def test_experiment2_equals_the_program(lgsst_plan, tmp_path):
    doc = bounded("paper-exp2")
    problem = tmp_path / "paper-exp2.json"
    problem.write_text(json.dumps(doc))
    out = tmp_path / "program.json"
    p = run([lgsst_plan, str(problem), "--out", str(out), "--quiet"])
    assert p.returncode == 0, p.stderr
    program_text = out.read_text()

    r = lgsst.plan(problem)  # an os.PathLike
    # The whole result file, byte for byte, but for the two wall-clock times.
    assert mask_clock(r.to_json()) == mask_clock(program_text)

    # The arrays are the very numbers of the file (to the bit, not approximately).
    program = json.loads(program_text)
    samples = np.array(program["trajectory"]["samples"], dtype=float)
    assert np.array_equal(r.times, samples[:, 0])
    assert np.array_equal(r.states, samples[:, 1:])
    assert np.array_equal(r.controls, np.array([c["u"] for c in program["controls"]]))
    assert np.array_equal(r.durations, np.array([c["duration"] for c in program["controls"]]))
    assert np.array_equal(r.steps, np.array([c["steps"] for c in program["controls"]]))
    assert r.satisfied == program["satisfied"] and r.robustness == program["robustness"]
    assert r.iterations == program["iterations"] == 20000
    assert r.tree_states == program["tree_states"]
    assert r.orders == program["orders"]
    assert r.to_dict() == json.loads(r.to_json())

    # The same problem as a dict (named as the file), and as the original file with overrides.
    assert mask_clock(lgsst.plan(doc).to_json()) == mask_clock(program_text)
    via_overrides = lgsst.plan(str(PROBLEMS / "paper-exp2.json"), max_iterations=20000, time_limit=1000.0)
    assert mask_clock(via_overrides.to_json()) == mask_clock(program_text)

    # Another seed is another trajectory: the comparison above can fail.
    other = lgsst.plan(doc, seed=2)
    assert other.seed == 2 and mask_clock(other.to_json()) != mask_clock(program_text)


def test_seed_override_equals_the_program_flag(lgsst_plan, tmp_path):
    problem = tmp_path / "exp1.json"
    problem.write_text(json.dumps(bounded("paper-exp1", max_iterations=3000)))
    out = tmp_path / "out.json"
    p = run([lgsst_plan, str(problem), "--seed", "7", "--algorithm", "sst-stl", "--out", str(out), "--quiet"])
    assert p.returncode in (0, 1), p.stderr
    r = lgsst.plan(problem, seed=7, algorithm="sst-stl")
    assert r.algorithm == "sst-stl"
    assert mask_clock(r.to_json()) == mask_clock(out.read_text())


def test_result_is_consistent():
    doc = json.loads((PROBLEMS / "paper-exp1.json").read_text())
    r = lgsst.plan(doc, stop_at_first=True, max_iterations=200000)
    assert r.problem == "paper-exp1" and not r.interrupted
    assert r.satisfied == (r.robustness >= 0)
    assert r.satisfied, "experiment 1 is solved within 200000 iterations"
    assert r.state_names == ["x", "y", "theta"] and r.control_names == ["v", "steer"]
    n = len(r.times)
    assert r.states.shape == (n, 3) and r.controls.shape == (len(r.steps), 2)
    assert r.durations.shape == r.steps.shape
    assert np.array_equal(r.durations, r.steps * r.step)
    assert int(r.steps.sum()) + 1 == n
    assert r.times[0] == 0.0 and np.all(np.diff(r.times) > 0)
    assert np.allclose(r.times, np.arange(n) * r.step, rtol=0, atol=1e-9)
    assert np.allclose(r.states[0], doc["start"], rtol=0, atol=1e-12)
    # robustness is the offline value on the returned samples: recompute it with lgsst.robustness.
    assert lgsst.robustness(doc["spec"], r.times, r.states, names=r.state_names) == r.robustness
    assert isinstance(r.time_to_first_solution, float) and 0 <= r.time_to_first_solution <= r.planning_time
    assert r.iterations > 0 and r.tree_states > 0
    assert set(r.orders) == {"candidates", "tried", "chosen"}
    assert r.to_dict()["trajectory"]["names"] == ["t", "x", "y", "theta"]
    with pytest.raises(ValueError):
        r.states[0, 0] = 1.0  # read-only: the arrays keep matching to_json()
    assert "paper-exp1" in repr(r) and "satisfied" in repr(r)


def test_unsatisfied_result_has_no_first_solution():
    doc = json.loads((PROBLEMS / "paper-exp1.json").read_text())
    doc["spec"] = "F[0,0.1](x >= 11)"  # 10 m away in 0.1 s: impossible
    r = lgsst.plan(doc, max_iterations=500)
    assert not r.satisfied and r.robustness < 0
    assert r.time_to_first_solution is None
    assert r.to_dict()["time_to_first_solution"] is None
    assert len(r.times) >= 1


def test_the_gil_is_released_while_planning():
    counter = 0
    result = {}

    def work():
        result["r"] = lgsst.plan(str(PROBLEMS / "paper-exp2.json"), time_limit=1.0)

    t = threading.Thread(target=work)
    start = time.monotonic()
    t.start()
    while t.is_alive():
        counter += 1
    elapsed = time.monotonic() - start
    assert elapsed >= 0.9
    # With the GIL held for the whole second this loop would barely run; free, it runs millions of times.
    assert counter > 100000
    assert result["r"].planning_time >= 0.9


def test_parallel_orders():
    r = lgsst.plan(str(PROBLEMS / "paper-exp3.json"), threads=2, time_limit=2.0, stop_at_first=True)
    assert r.satisfied

"""Every error path of the module raises a ValueError subclass whose message names the position
(spec:L:C) or the JSON path, and lgsst.plan() reports bad problems exactly as lgsst-plan does."""

import copy
import json
import math
import os

import numpy as np
import pytest

import lgsst
from conftest import PROBLEMS, SOURCE_DIR, run

BAD = SOURCE_DIR / "tests" / "bad_inputs"
CASES = json.loads((BAD / "cases.json").read_text())["cases"]
BASE = json.loads((BAD / "base-problem.json").read_text())


def pointer_tokens(pointer):
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]


def apply_row(row):
    """The problem document of a row of tests/bad_inputs/cases.json (as run_case.cmake builds it)."""
    if "problem" in row:
        return copy.deepcopy(row["problem"])
    doc = copy.deepcopy(BASE)
    for pointer, value in row.get("set", {}).items():
        *parents, last = pointer_tokens(pointer)
        node = doc
        for t in parents:
            node = node[int(t)] if isinstance(node, list) else node[t]
        if isinstance(node, list):
            i = int(last)
            if i == len(node):
                node.append(value)
            else:
                node[i] = value
        else:
            node[last] = value
    for pointer in row.get("remove", []):
        *parents, last = pointer_tokens(pointer)
        node = doc
        for t in parents:
            node = node[int(t)] if isinstance(node, list) else node[t]
        del node[int(last) if isinstance(node, list) else last]
    return doc


def problem_text(row):
    text = row["problem_text"]
    return text if isinstance(text, str) else "".join(piece * count for piece, count in text)


PLAN_ROWS = [r for r in CASES if r["program"] == "lgsst-plan" and r.get("exit", 2) == 2 and "args" not in r]


def program_message(lgsst_plan, path):
    p = run([lgsst_plan, str(path), "--quiet"])
    assert p.returncode == 2, p.stdout + p.stderr
    prefix = f"lgsst-plan: {os.fsencode(path).decode('utf-8', 'backslashreplace')}: "
    assert p.stderr.startswith(prefix), p.stderr
    return p.stderr[len(prefix):].rstrip("\n")


@pytest.mark.parametrize("row", PLAN_ROWS, ids=[r["name"] for r in PLAN_ROWS])
def test_bad_problem_raises_the_programs_message(row, lgsst_plan, tmp_path):
    path = tmp_path / "problem.json"
    if "problem_text" in row:
        path.write_text(problem_text(row), encoding="utf-8", errors="surrogateescape")
        as_dict = None
    else:
        doc = apply_row(row)
        path.write_text(json.dumps(doc))
        as_dict = doc
    expected = program_message(lgsst_plan, path)
    for substring in row.get("stderr", []):
        assert substring in expected
    with pytest.raises(lgsst.ProblemError) as e:
        lgsst.plan(path)
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError) and isinstance(e.value, lgsst.Error)
    assert expected.startswith(e.value.path + ": ") or (e.value.path == "/" and expected.startswith("/: "))
    if as_dict is not None:
        # The same document as Python objects: the same message (json.loads of the file is the dict).
        with pytest.raises(lgsst.ProblemError) as d:
            lgsst.plan(as_dict)
        assert str(d.value) == expected


def test_unreadable_files(lgsst_plan, tmp_path):
    not_utf8_name = tmp_path / "caf\udce9.json"  # a file name whose bytes are not UTF-8
    for path in (tmp_path / "missing.json", tmp_path, BAD / "files" / "invalid-utf8.json", not_utf8_name):
        expected = program_message(lgsst_plan, path)
        with pytest.raises(lgsst.ProblemError) as e:
            lgsst.plan(str(path))
        assert str(e.value) == expected


def base():
    return copy.deepcopy(BASE)


def message_of(problem, **overrides):
    with pytest.raises(lgsst.ProblemError) as e:
        lgsst.plan(problem, **overrides)
    return str(e.value), e.value.path


def test_python_values_that_are_not_json():
    doc = base()
    doc["start"] = {1, 2, 3}
    assert message_of(doc) == ("/start: expected a JSON value (dict, list, tuple, str, int, float, bool or None), "
                               "got set", "/start")
    doc = base()
    doc["robot"][3] = "x"
    msg, path = message_of(doc)
    assert path == "/robot" and "object keys must be strings, got int 3" in msg
    doc = base()
    doc["planner"]["seed"] = 2**70
    assert message_of(doc)[1] == "/planner/seed"
    doc = base()
    cyclic = {}
    cyclic["a"] = cyclic
    doc["workspace"]["obstacles"] = [cyclic]
    msg, path = message_of(doc)
    assert path.startswith("/workspace/obstacles/0/a/a/a") and "nested more than 256 levels deep" in msg
    doc = base()
    doc["start"][0] = math.nan
    assert message_of(doc) == ("/start/0: must be finite, got nan", "/start/0")
    doc = base()
    doc["name"] = "\udc80"
    assert message_of(doc)[1] == "/name"
    doc = base()
    doc["workspace"]["x~/y"] = 1
    assert message_of(doc)[1] == "/workspace/x~0~1y"  # RFC 6901 escaping


def test_numpy_values_are_json_numbers():
    doc = base()
    doc["planner"].update(max_iterations=500, time_limit=100.0, stop_at_first=False)
    plain = lgsst.plan(doc)
    doc["start"] = np.array(doc["start"])
    doc["planner"]["max_iterations"] = np.int64(500)
    doc["planner"]["stop_at_first"] = np.bool_(False)
    doc["workspace"]["x"] = (np.float32(doc["workspace"]["x"][0]), doc["workspace"]["x"][1])
    numpy = lgsst.plan(doc)
    assert numpy.iterations == 500
    assert numpy.to_dict()["trajectory"] == plain.to_dict()["trajectory"]


def test_overrides_are_checked_like_the_files_keys():
    msg, path = message_of(base(), frobnicate=1)
    assert path == "/planner/frobnicate" and msg.startswith("/planner/frobnicate: unknown key")
    assert message_of(base(), seed=-1)[1] == "/planner/seed"
    assert message_of(base(), time_limit=0) == ("/planner/time_limit: must be > 0, got 0", "/planner/time_limit")
    assert message_of(base(), stop_at_first="yes")[1] == "/planner/stop_at_first"
    assert message_of(base(), seed={1})[1] == "/planner/seed"
    doc = base()
    doc["planner"] = 3
    assert message_of(doc, seed=1)[1] == "/planner"
    doc = base()
    del doc["planner"]
    assert lgsst.plan(doc, max_iterations=100, time_limit=100.0).iterations == 100
    msg, path = message_of(str(PROBLEMS / "paper-exp1.json"), max_steps=0)
    assert path == "/planner/max_steps"


def test_spec_errors_in_a_problem_carry_the_position():
    doc = base()
    doc["spec"] = "F[0,20](x >= 1) &\n  G(q <= 2)"
    msg, path = message_of(doc)
    assert path == "/spec" and msg.startswith("/spec: spec:2:5: unknown signal 'q'")


def test_problem_of_the_wrong_type():
    with pytest.raises(TypeError, match="dict .* or a path"):
        lgsst.plan(42)
    with pytest.raises(TypeError):
        lgsst.plan(["not", "a", "dict"])


def test_spec_errors():
    with pytest.raises(lgsst.SpecError) as e:
        lgsst.parse("F[0,3](x >= ", ["x"])
    assert str(e.value).startswith("spec:1:13: ") and (e.value.line, e.value.column) == (1, 13)
    assert isinstance(e.value, ValueError) and isinstance(e.value, lgsst.Error)
    with pytest.raises(lgsst.SpecError) as e:
        lgsst.parse("G[0,1](x >= 1)\n & F[2,1](x <= 0)", ["x"])
    assert e.value.line == 2 and str(e.value).startswith("spec:2:")
    with pytest.raises(lgsst.SpecError, match=r"^spec:1:3: unknown signal 'z'"):
        lgsst.robustness("F z >= 1", [0.0], {"x": [1.0]})
    with pytest.raises(lgsst.SpecError, match=r"^spec:1:1: "):
        lgsst.Monitor("", ["x"])
    with pytest.raises(TypeError):
        lgsst.parse("x >= 1", "x")  # names is a sequence, not one string
    with pytest.raises(TypeError, match="names must be a sequence of strings"):
        lgsst.parse("x >= 1", [1, 2])


def test_bad_signals():
    ok = {"x": [0.0, 1.0]}
    cases = [
        (lambda: lgsst.robustness("x >= 0", [0.0, 0.0], ok), "strictly increasing"),
        (lambda: lgsst.robustness("x >= 0", [1.0, 2.0], ok), "first sample time must be 0"),
        (lambda: lgsst.robustness("x >= 0", [0.0, math.nan], ok), "strictly increasing"),
        (lambda: lgsst.robustness("x >= 0", [], {"x": []}), "no samples"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], {"x": [1.0]}), "signal 'x' has 1 samples, times has 2"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], {"x": [[1.0], [2.0]]}), "signal 'x' must be a 1-D array"),
        (lambda: lgsst.robustness("x >= 0", [[0.0, 1.0]], ok), "times must be a 1-D array"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], np.zeros((2, 2)), names=["x"]), "2 columns, names has 1"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], np.zeros((3, 1)), names=["x"]), "3 rows"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], np.zeros(2), names=["x"]), "2-D array"),
        (lambda: lgsst.robustness("x >= 0", [0.0, 1.0], ok, names=["x"]), "names= is only for a 2-D array"),
        (lambda: lgsst.robustness("x >= 0", [0.0], {1: [0.0]}), "must be strings"),
        (lambda: lgsst.robustness_trace("x >= 0", [0.0, -1.0], ok), "strictly increasing"),
    ]
    for call, text in cases:
        with pytest.raises(lgsst.Error, match=text):
            call()
    with pytest.raises(TypeError, match="names= is required"):
        lgsst.robustness("x >= 0", [0.0], np.zeros((1, 1)))


def test_bad_monitor_samples():
    m = lgsst.Monitor("F[0,1](x >= 1)", ["x", "y"])
    with pytest.raises(lgsst.Error, match="first sample must be at t = 0"):
        m.push(0.5, [0.0, 0.0])
    with pytest.raises(lgsst.Error, match="state has 1 values, expected 2"):
        m.push(0.0, [0.0])
    with pytest.raises(lgsst.Error, match="1-D"):
        m.push(0.0, [[0.0, 0.0]])
    m.push(0.0, [0.0, 0.0])
    with pytest.raises(lgsst.Error, match="must increase strictly"):
        m.push(0.0, [0.0, 0.0])
    with pytest.raises(lgsst.Error, match="must be finite"):
        m.push(math.inf, [0.0, 0.0])
    assert m.samples == 1
    with pytest.raises(TypeError):
        lgsst.Monitor("x >= 1", None)

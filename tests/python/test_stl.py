"""lgsst.robustness / robustness_trace / parse / Monitor against the C++ evaluator (lgsst-stl-eval)."""

import math
import random

import numpy as np
import pytest

import lgsst
from conftest import run

NAMES = ["x", "y"]


# ---- random formulas and signals (the Python twin of tests/unit/stl_test_support.hpp) ----------------------

def gen_expr(rng, depth):
    atoms = ["x", "y", "x", "y", "0", "1", "2", "0.5", "1e-1", "3"]
    if depth <= 0 or rng.random() < 0.3:
        return rng.choice(atoms)
    a = gen_expr(rng, depth - 1)
    return rng.choice([
        lambda: f"{a} + {gen_expr(rng, depth - 1)}",
        lambda: f"({a}) - ({gen_expr(rng, depth - 1)})",
        lambda: f"({a})*{gen_expr(rng, 0)}",
        lambda: f"({a}) / {rng.choice(['2', '0.25'])}",
        lambda: f"-({a})",
        lambda: f"abs({a})",
        lambda: f"sqrt(abs({a}))",
        lambda: f"min({a}, {gen_expr(rng, depth - 1)})",
        lambda: f"max({a},{gen_expr(rng, depth - 1)})",
        lambda: f"dist(({a}, y), (1, {gen_expr(rng, 0)}))",
    ])()


def gen_interval(rng):
    bounds = ["0", "0.5", "1", "1.5", "2", "3", "0.25"]
    kind = rng.randrange(6)
    if kind == 0:
        return ""
    a, b = rng.choice(bounds), rng.choice(bounds)
    if float(a) > float(b):
        a, b = b, a
    if kind == 1:
        b = "inf"
    if kind == 2:
        b = a
    return f"[{a}{rng.choice([',', ':'])}{b}]"


def gen_pred(rng):
    return f"{gen_expr(rng, 2)}{rng.choice([' >= ', ' > ', ' <= ', ' < '])}{gen_expr(rng, 1)}"


def gen_formula(rng, depth, fragment=False, temporal_ok=True):
    if depth <= 0 or rng.random() < 0.15:
        k = rng.randrange(12)
        return "true" if k == 0 else "false" if k == 1 else gen_pred(rng)
    sub = lambda: gen_formula(rng, depth - 1, fragment, temporal_ok and not fragment)  # noqa: E731
    choices = [
        lambda: f"!({sub()})",
        lambda: f"({sub()}) & ({sub()})",
        lambda: f"({sub()}) | ({sub()})",
        lambda: f"({sub()}) -> ({sub()})",
    ]
    if temporal_ok:
        choices += [
            lambda: f"F{gen_interval(rng)}({sub()})",
            lambda: f"G{gen_interval(rng)}({sub()})",
            lambda: f"({sub()}) U{gen_interval(rng)} ({sub()})",
            lambda: f"eventually{gen_interval(rng)} ({sub()})",
        ]
    return rng.choice(choices)()


def gen_signal(rng):
    n = rng.randrange(1, 25)
    times = [0.0]
    for _ in range(n - 1):
        times.append(times[-1] + rng.choice([0.05, 0.25, 0.5, 1.0, rng.uniform(0.01, 1.5)]))
    values = np.array([[rng.uniform(-2, 3) for _ in NAMES] for _ in range(n)])
    return np.array(times), values


def write_csv(path, times, values):
    lines = ["t," + ",".join(NAMES)]
    lines += [",".join(repr(float(v)) for v in [t, *row]) for t, row in zip(times, values)]
    path.write_text("\n".join(lines) + "\n")


def number(text):
    return float(text)  # "inf", "-inf", "nan" and %.17g read back exactly


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


# ---- tests --------------------------------------------------------------------------------------------------

def test_robustness_equals_the_cpp_evaluator(lgsst_stl_eval, tmp_path):
    rng = random.Random(14)
    csv = tmp_path / "signal.csv"
    checked = 0
    for case in range(150):
        spec = gen_formula(rng, 3)
        times, values = gen_signal(rng)
        write_csv(csv, times, values)
        p = run([lgsst_stl_eval, "--spec", spec, "--signal", str(csv), "--trace"])
        assert p.returncode == 0, (spec, p.stderr)
        rows = [line.split(",") for line in p.stdout.strip().splitlines()[1:]]
        expected = np.array([number(rho) for _, rho in rows])
        trace = lgsst.robustness_trace(spec, times, values, names=NAMES)
        assert trace.shape == expected.shape
        for a, b in zip(trace, expected):
            assert same(a, b), (case, spec)
        value = lgsst.robustness(spec, times, {"x": values[:, 0], "y": values[:, 1]})
        assert same(value, expected[0]), (case, spec)
        checked += 1
    assert checked == 150


def test_robustness_value_without_trace_matches_the_program(lgsst_stl_eval, tmp_path):
    csv = tmp_path / "s.csv"
    times = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    values = np.array([[0.0, 0.0], [0.5, 0.1], [1.2, 0.2], [0.7, 0.3], [0.1, 0.4]])
    write_csv(csv, times, values)
    spec = "F[0,1.5](x >= 1) & G(y <= 0.35 | x < 0.5)"
    p = run([lgsst_stl_eval, "--spec", spec, "--signal", str(csv)])
    assert p.returncode == 0, p.stderr
    assert lgsst.robustness(spec, times, values, names=NAMES) == number(p.stdout.strip())


def test_signal_forms_agree():
    rng = random.Random(3)
    for _ in range(50):
        spec = gen_formula(rng, 3)
        times, values = gen_signal(rng)
        a = lgsst.robustness(spec, times, values, names=NAMES)
        b = lgsst.robustness(spec, list(times), {"y": list(values[:, 1]), "x": values[:, 0]})  # any key order
        c = lgsst.robustness(spec, times, values[:, ::-1], names=NAMES[::-1])
        assert same(a, b) and same(a, c), spec
        # Integer arrays and lists of ints are converted to doubles.
        ints = np.round(values).astype(np.int64)
        assert same(lgsst.robustness(spec, times, ints, names=NAMES),
                    lgsst.robustness(spec, times, ints.astype(float), names=NAMES)), spec
        assert same(lgsst.robustness(spec, times, ints.tolist(), names=NAMES),
                    lgsst.robustness(spec, times, ints.astype(float), names=NAMES)), spec


def test_parse_gives_the_normalised_text():
    assert lgsst.parse("eventually[0:3] (x>=1) and not(y<2)", NAMES) == "F[0,3](x >= 1) & !(y < 2)"
    assert lgsst.parse("always (x >= 1 implies y <= 2)", NAMES) == "G(x >= 1 -> y <= 2)"
    rng = random.Random(5)
    for _ in range(200):
        spec = gen_formula(rng, 3)
        text = lgsst.parse(spec, NAMES)
        assert lgsst.parse(text, NAMES) == text, spec  # a fixed point
        times, values = gen_signal(rng)
        assert same(lgsst.robustness(text, times, values, names=NAMES),
                    lgsst.robustness(spec, times, values, names=NAMES)), spec


@pytest.mark.parametrize("fragment", [True, False])
def test_monitor_bounds_and_decided_value_equal_offline_robustness(fragment):
    rng = random.Random(41 if fragment else 42)
    decided_seen = 0
    for case in range(300):
        spec = gen_formula(rng, 3, fragment=fragment)
        times, values = gen_signal(rng)
        full = lgsst.robustness(spec, times, values, names=NAMES)
        m = lgsst.Monitor(spec, NAMES)
        assert m.samples == 0 and not m.decided and m.bounds == (-math.inf, math.inf)
        for k in range(len(times)):
            m.push(times[k], values[k])
            prefix = lgsst.robustness(spec, times[: k + 1], values[: k + 1], names=NAMES)
            lo, hi = m.bounds
            assert (lo, hi) == (m.lower, m.upper) and m.samples == k + 1 and m.last_time == times[k]
            # Sound: the prefix itself and the full signal (one of its extensions) lie within the bounds.
            for rho in (prefix, full):
                assert math.isnan(rho) or lo <= rho <= hi, (case, spec, k)
            if m.exact:
                assert same(m.value, prefix), (case, spec, k)
            if m.decided:
                decided_seen += 1
                assert m.value == prefix == full, (case, spec, k)
        if m.exact:
            assert same(m.value, full)
        m.reset()
        assert m.samples == 0
    assert decided_seen > 100, "the property is exercised on decided verdicts"


def test_monitor_on_a_planned_trajectory():
    spec = "F[0,3](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3)"
    times = np.arange(0, 21, 0.5)
    xs = np.interp(times, [0, 3, 10, 21], [0.5, 0.5, 5, 5])
    ys = np.interp(times, [0, 3, 10, 21], [1, 4, 4, 4])
    m = lgsst.Monitor(spec, ["x", "y", "theta"])
    assert m.exact and m.spec == lgsst.parse(spec, ["x", "y", "theta"])
    for t, x, y in zip(times, xs, ys):
        m.push(t, [x, y, 0.0])
    offline = lgsst.robustness(spec, times, {"x": xs, "y": ys, "theta": np.zeros_like(xs)})
    assert m.decided and m.value == m.lower == m.upper == offline

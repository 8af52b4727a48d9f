#!/usr/bin/env python3
"""Stop-and-keep checks of lgsst-plan and lgsst-bench (FORMATS.md section 5): the program runs as a child
process, gets a signal, and must keep what it found.

    signal-test.py plan  --plan P --stl-eval E --problem paper-exp2.json --signal INT|TERM --dir D
    signal-test.py twice --plan P --problem paper-exp2.json --dir D
    signal-test.py bench --bench B --problem paper-exp2.json --checker check-ompl-log.py --dir D

plan:  lgsst-plan with a 60 s limit gets the signal after 2 s; it must exit 0 (experiment 2 is satisfied
       by then) within 3 s of wall time, write a result file whose robustness lgsst-stl-eval reproduces
       on its samples (17 significant digits), and a complete picture.
twice: two SIGINTs 5 ms apart (the second while the first is still being handled: stopping, then
       writing the result and the picture take longer): exit status 130 (128 + SIGINT) at once. (Sent
       back to back, the kernel may merge them into one pending signal.)
bench: lgsst-bench, 5 runs of 1 s, gets SIGINT after 2.5 s: exit 0, a log with the finished runs (2,
       unless the machine is slow) and not the interrupted one, that
       tests/tools/check-ompl-log.py accepts through OMPL's own reader (exit 77 = skipped when the reader
       is not installed, passed on to ctest).
Exit status: 0 pass, 1 fail, 77 skipped.
"""

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import time


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run_with_signal(cmd, delay, sigs, gap=0.0):
    """Starts cmd, sends the signals in `sigs` after `delay` s, `gap` s apart, waits; -> (status, wall, out, err)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(delay)
    if p.poll() is not None:
        out, err = p.communicate()
        fail("the program ended before the signal (status %d): %s %s" % (p.returncode, out, err))
    for i, s in enumerate(sigs):
        if i > 0:
            time.sleep(gap)
        p.send_signal(s)
    try:
        out, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        fail("the program did not stop within 60 s of the signal")
    return p.returncode, time.monotonic() - t0, out.decode(errors="replace"), err.decode(errors="replace")


def check_plan(a):
    sig = {"INT": signal.SIGINT, "TERM": signal.SIGTERM}[a.signal]
    out_json = os.path.join(a.dir, "result-%s.json" % a.signal)
    out_svg = os.path.join(a.dir, "picture-%s.svg" % a.signal)
    for f in (out_json, out_svg):
        if os.path.exists(f):
            os.remove(f)
    status, wall, out, err = run_with_signal(
        [a.plan, a.problem, "--time-limit", "60", "--out", out_json, "--svg", out_svg], 2.0, [sig])
    print("lgsst-plan: status %d after %.2f s\n%s%s" % (status, wall, out, err))
    if status != 0:
        fail("exit status %d, expected 0 (satisfied)" % status)
    if wall >= 3.0:
        fail("took %.2f s of wall time, expected < 3 s" % wall)
    if "stopped by SIG%s" % a.signal not in err:
        fail("stderr does not say it was stopped by SIG%s" % a.signal)
    with open(out_json) as f:
        r = json.load(f)
    if r["satisfied"] is not True or not isinstance(r["robustness"], (int, float)) or r["robustness"] < 0:
        fail("result not satisfied: %r" % r["robustness"])
    if not r["planning_time"] < 3.0:
        fail("planning_time %r, expected < 3 s" % r["planning_time"])
    with open(out_svg) as f:
        if not f.read().rstrip().endswith("</svg>"):
            fail("the picture is incomplete")
    # lgsst-stl-eval on the result's own samples must reproduce the reported robustness.
    with open(a.problem) as f:
        spec = json.load(f)["spec"]
    csv = os.path.join(a.dir, "signal-%s.csv" % a.signal)
    with open(csv, "w") as f:
        f.write(",".join(r["trajectory"]["names"]) + "\n")
        for row in r["trajectory"]["samples"]:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    ev = subprocess.run([a.stl_eval, "--spec", spec, "--signal", csv], capture_output=True, text=True)
    if ev.returncode != 0:
        fail("lgsst-stl-eval failed: %s" % ev.stderr)
    rho = float(ev.stdout.strip())
    if not math.isclose(rho, r["robustness"], rel_tol=0, abs_tol=1e-12):
        fail("lgsst-stl-eval says %r, the result file %r" % (rho, r["robustness"]))
    print("PASS: exit 0 after %.2f s, robustness %r reproduced by lgsst-stl-eval" % (wall, rho))


def check_twice(a):
    out_json = os.path.join(a.dir, "result-twice.json")
    status, wall, out, err = run_with_signal(
        [a.plan, a.problem, "--time-limit", "60", "--out", out_json, "--svg", out_json + ".svg"], 1.0,
        [signal.SIGINT, signal.SIGINT], gap=0.005)
    print("lgsst-plan: status %d after %.2f s\n%s%s" % (status, wall, out, err))
    if status != 128 + signal.SIGINT:
        fail("exit status %d, expected %d (128 + SIGINT) for a second signal" % (status, 128 + signal.SIGINT))
    if wall >= 3.0:
        fail("took %.2f s, expected to quit at once" % wall)
    print("PASS: the second SIGINT quit at once with status 130")


def check_bench(a):
    log = os.path.join(a.dir, "interrupted.log")
    if os.path.exists(log):
        os.remove(log)
    status, wall, out, err = run_with_signal(
        [a.bench, a.problem, "--runs", "5", "--time-limit", "1", "--algorithms", "lg-sst-stl", "--log", log],
        2.5, [signal.SIGINT])
    print("lgsst-bench: status %d after %.2f s\n%s%s" % (status, wall, out, err))
    if status != 0:
        fail("exit status %d, expected 0" % status)
    if "not logged" not in err:
        fail("stderr does not say that the interrupted run was left out")
    finished = sum(1 for line in err.splitlines() if line.startswith("[lg-sst-stl ") and "satisfied" in line)
    if not 1 <= finished < 5:
        fail("expected 1 to 4 finished runs before the signal, found %d" % finished)
    with open(log) as f:
        text = f.read()
    if "\n%d runs\n" % finished not in text:
        fail("the log does not hold exactly the %d finished runs" % finished)
    chk = subprocess.run([sys.executable, a.checker, log], capture_output=True, text=True)
    print(chk.stdout + chk.stderr)
    if chk.returncode == 77:
        print("SKIP: OMPL's reader is not installed")
        sys.exit(77)
    if chk.returncode != 0:
        fail("check-ompl-log.py rejects the log")
    print("PASS: the %d finished runs were logged and OMPL's reader accepts the log" % finished)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=("plan", "twice", "bench"))
    ap.add_argument("--plan")
    ap.add_argument("--stl-eval")
    ap.add_argument("--bench")
    ap.add_argument("--checker")
    ap.add_argument("--problem", required=True)
    ap.add_argument("--signal", default="INT")
    ap.add_argument("--dir", required=True)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    {"plan": check_plan, "twice": check_twice, "bench": check_bench}[a.mode](a)


if __name__ == "__main__":
    main()

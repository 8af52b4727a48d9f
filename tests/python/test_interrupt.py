"""Ctrl-C while lgsst.plan() runs: the planner stops and plan() returns the best so far (interrupted=True)."""

import json
import os
import signal
import threading
import time

import pytest

import lgsst
from conftest import PROBLEMS

EXP2 = str(PROBLEMS / "paper-exp2.json")


def send_later(sig, delay):
    timer = threading.Timer(delay, os.kill, (os.getpid(), sig))
    timer.start()
    return timer


def test_sigint_returns_the_best_so_far():
    timer = send_later(signal.SIGINT, 0.5)
    start = time.monotonic()
    try:
        r = lgsst.plan(EXP2, time_limit=60.0)  # no stop_at_first: it would run the whole minute
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert elapsed < 2.0, f"plan() returned {elapsed:.2f} s after a Ctrl-C sent at 0.5 s"
    assert r.interrupted
    assert 0.4 < r.planning_time < 2.0
    # A real trajectory, robustness recomputed on it (experiment 2 is solved within 0.5 s).
    assert len(r.times) > 1 and r.satisfied
    spec = json.loads(open(EXP2).read())["spec"]
    assert lgsst.robustness(spec, r.times, r.states, names=r.state_names) == r.robustness
    # The KeyboardInterrupt was consumed: the next plan() runs normally.
    again = lgsst.plan(EXP2, max_iterations=2000)
    assert not again.interrupted and again.iterations == 2000


def test_another_handlers_exception_stops_and_propagates():
    class Alarm(Exception):
        pass

    def handler(signum, frame):
        raise Alarm()

    old = signal.signal(signal.SIGALRM, handler)
    try:
        timer = send_later(signal.SIGALRM, 0.3)
        start = time.monotonic()
        with pytest.raises(Alarm):
            lgsst.plan(EXP2, time_limit=60.0)
        assert time.monotonic() - start < 2.0
        timer.cancel()
    finally:
        signal.signal(signal.SIGALRM, old)

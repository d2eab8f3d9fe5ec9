"""The time limit on a student's function (qanim.exercises.time_limit), on the main thread and
off it."""

from __future__ import annotations

import inspect
import math
import signal
import sys
import threading
import time

import pytest

from qanim.exercises import (
    check,
    framework,
)
from qanim.exercises.time_limit import TimeUp, time_limit
from tests.test_exercises_framework import good_product, product_check


def spin(*args):
    while True:
        pass


def spin_on_one_line(*args):
    while True: pass  # noqa: E701  (no line events: only opcode tracing sees it)


def stubborn(*args):
    """A loop that swallows every ``Exception`` (the time limit is not one)."""
    while True:
        try:
            time.sleep(0.01)
        except Exception:
            pass


def test_the_default_time_limit_is_ten_seconds():
    assert framework.TIME_LIMIT == 10.0
    assert inspect.signature(framework.check).parameters["time_limit"].default is None


def test_a_function_that_never_returns_is_stopped_with_a_verdict_naming_the_input(monkeypatch):
    monkeypatch.setattr(framework, "TIME_LIMIT", 0.2)
    start = time.monotonic()
    verdict = product_check(spin)
    elapsed = time.monotonic() - start
    assert verdict.status == "wrong" and verdict.message == (
        "your function did not return within 0.2 s on input [0, 1, 0, 0], [0, 0, 1, 0]: "
        "an infinite loop?"
    )
    assert 0.2 <= elapsed < 2
    assert product_check(good_product)  # and the notebook goes on
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # no alarm left behind


def test_on_the_main_thread_even_a_long_sleep_is_stopped():
    start = time.monotonic()
    verdict = check("sleepy", lambda: time.sleep(30), lambda: 0.0, [()], time_limit=0.2)
    assert "did not return within 0.2 s" in verdict.message
    assert time.monotonic() - start < 2  # only the alarm can stop a call into C


def test_a_loop_that_catches_exceptions_is_stopped_too():
    verdict = check("stubborn", stubborn, lambda: 0.0, [()], time_limit=0.2)
    assert verdict.message == (
        "your function did not return within 0.2 s with no arguments: an infinite loop?"
    )


def test_the_time_limit_restores_the_previous_alarm_handler_and_timer():
    rang = []
    previous = signal.signal(signal.SIGALRM, lambda signum, frame: rang.append(signum))
    try:
        handler = signal.getsignal(signal.SIGALRM)
        signal.setitimer(signal.ITIMER_REAL, 5.0)
        assert not check("spin", spin, lambda: 0.0, [()], time_limit=0.1)
        assert check("quick", lambda: 0.0, lambda: 0.0, [()], time_limit=0.1)
        assert signal.getsignal(signal.SIGALRM) is handler
        remaining, interval = signal.getitimer(signal.ITIMER_REAL)
        assert 4.0 < remaining < 5.0 and interval == 0.0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert not rang


def test_off_the_main_thread_a_trace_function_stops_pure_python_loops():
    outcome = {}

    def tracer(frame, event, arg):  # a debugger's or coverage's trace function
        return None

    def run():
        sys.settrace(tracer)
        before = sys.gettrace()
        outcome["spin"] = check("spin", spin, lambda: 0.0, [()], time_limit=0.2)
        outcome["one line"] = check("one", spin_on_one_line, lambda: 0.0, [()], time_limit=0.2)
        outcome["stubborn"] = check("stubborn", stubborn, lambda: 0.0, [()], time_limit=0.2)
        outcome["quick"] = check("quick", lambda: 0.0, lambda: 0.0, [()], time_limit=0.2)
        outcome["trace restored"] = before is tracer and sys.gettrace() is tracer
        sys.settrace(None)

    thread = threading.Thread(target=run, daemon=True)  # a daemon: a failure cannot hang pytest
    thread.start()
    thread.join(10)
    assert not thread.is_alive()
    assert "did not return within 0.2 s" in outcome["spin"].message
    assert "did not return within 0.2 s" in outcome["one line"].message
    assert "did not return within 0.2 s" in outcome["stubborn"].message
    assert outcome["quick"] and outcome["trace restored"]


def test_an_infinite_time_limit_is_no_limit():
    assert check("slow", lambda: time.sleep(0.05) or 1.0, lambda: 1.0, [()], time_limit=math.inf)


@pytest.mark.parametrize("seconds", [0.0, -1.0, float("nan")])
def test_a_time_limit_must_be_positive(seconds):
    with pytest.raises(ValueError, match="positive number of seconds"), time_limit(seconds):
        pass


def test_time_up_is_not_an_exception_a_student_catches():
    assert issubclass(TimeUp, BaseException) and not issubclass(TimeUp, Exception)

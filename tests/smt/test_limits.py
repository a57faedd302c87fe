"""Limits that hold (issue 20 item 3): the library's time-out covers the encoding, the
memory estimate refuses large bounds, the worker stops overrunning checks."""

from __future__ import annotations

import time

import pytest

from gmaprewrite.errors import SolverError
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import Unknown, find_counterexample
from gmaprewrite.smt.limits import Stopped, estimate_memory, run_each

LIB = load_library()


def test_the_library_timeout_includes_building_the_encoding() -> None:
    """The deadline is checked while the encoding is built: the verdict says so (the
    deterministic part), and the call returns long before the build would end.  At 400
    darts the build alone takes tens of seconds (about 15 s wall at 200 darts under load
    10, quadratic in the bound), so a 10 s bound on a 1 s time-out tells the two apart on
    any machine without timing the time-out's own precision (CI of stop 22 saw 2.3 s for
    the 1 s time-out: the check runs between construction steps, not in them)."""
    t0 = time.perf_counter()
    v = find_counterexample(LIB["red_face"], 400, timeout=1)
    took = time.perf_counter() - t0
    assert isinstance(v, Unknown) and "while building the encoding" in v.reason, v
    assert took < 10.0, took


def test_memory_is_estimated_and_refused_before_building() -> None:
    assert estimate_memory(64, 2) < estimate_memory(128, 2) < estimate_memory(128, 3)
    with pytest.raises(SolverError, match=r"needs about .* MB"):
        find_counterexample(LIB["red_face"], 5000)
    with pytest.raises(SolverError, match="limit of 10 MB"):
        find_counterexample(LIB["red_face"], 32, max_memory_mb=10)


def _boom() -> None:
    raise SolverError("boom")


def test_run_each_stops_an_overrunning_job_and_goes_on() -> None:
    t0 = time.perf_counter()
    got = list(run_each([lambda: 1, lambda: time.sleep(30), lambda: 3], timeout=0.5))
    assert time.perf_counter() - t0 < 5
    assert [k for k, _, _ in got] == [0, 1, 2]
    assert got[0][1] == 1 and got[2][1] == 3
    assert isinstance(got[1][1], Stopped) and got[1][1].reason == "time-out"
    with pytest.raises(SolverError, match="boom"):
        list(run_each([_boom], timeout=5))

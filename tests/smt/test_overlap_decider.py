"""The Z3 overlap decider is registered by default and bounded by its time-out
(issue 15 item 3)."""

from __future__ import annotations

import time

import gmaprewrite.smt  # noqa: F401  (registers the decider)
from gmaprewrite.checks import OVERLAP_DECIDERS
from gmaprewrite.examples.objects import POS
from gmaprewrite.gmap.topological import same_orbit
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt.overlap import DECIDER_TIMEOUT, overlap_decider


def test_the_decider_is_registered_on_import() -> None:
    assert overlap_decider in OVERLAP_DECIDERS
    assert DECIDER_TIMEOUT <= 10


def test_the_decider_finds_a_verified_witness_within_its_time_out() -> None:
    t0 = time.perf_counter()
    # 0.1-0.4 s wall at load 12: a 30 s time-out is never what decides the verdict
    got = overlap_decider(load_library()["face_stretch"], POS, "p", "q", timeout=30.0)
    # a bound on a hang, not a speed: the time-out, plus encoding and replay, on a loaded machine
    assert time.perf_counter() - t0 < 30.0 + 15.0
    assert got is not None
    W, m = got
    assert same_orbit(W.graph, m.node("p"), m.node("q"), POS.orbit)

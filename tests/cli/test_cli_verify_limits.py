"""``verify --timeout`` bounds each rule whatever it is doing, and a bound whose memory
is estimated above ``--max-memory`` is refused first (issue 20 item 3)."""

from __future__ import annotations

import re
import time

from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_VIOLATION


def _rule_wall(out: str) -> float:
    """The wall seconds ``verify`` spent on the (one) rule, start-up and parsing apart."""
    return float(re.search(r"time: .*?([0-9.]+) s wall", out).group(1))


def test_timeout_bounds_the_encoding_of_a_large_bound(run) -> None:
    t0 = time.perf_counter()
    code, out, _ = run("verify", "paper.rules", "red_face", "--max-darts", "400", "--timeout", "2")
    took = time.perf_counter() - t0
    assert code == EXIT_VIOLATION and "red_face: Unknown" in out and "Proved" not in out
    # Bounds on a hang, not on the time-out's precision (checked between construction
    # steps): the encoding at 400 darts alone takes tens of seconds, so 2 + 6 s per rule
    # and 2 + 20 s for the command (start-up and parsing included, loaded CI) tell a
    # stopped rule from a finished one on any machine.
    assert _rule_wall(out) < 2 + 6.0, out
    assert took < 2 + 20.0, took


def test_timeout_stops_an_orbit_rule_with_a_large_max_orbit(run) -> None:
    t0 = time.perf_counter()
    code, out, err = run(
        "verify", "modeller2d", "dual", "--max-darts", "8", "--max-orbit", "8", "--timeout", "2"
    )
    took = time.perf_counter() - t0
    assert code == EXIT_VIOLATION and "dual: Unknown (stopped at the time-out" in out
    assert "grow exponentially" in err  # said up front
    # unstopped, this rule still runs after 60 s (measured: stopped at a 60 s time-out)
    assert _rule_wall(out) < 2 + 6.0, out
    assert took < 2 + 20.0, took


def test_a_bound_estimated_above_the_memory_limit_is_refused_with_the_figure(run) -> None:
    t0 = time.perf_counter()
    code, _, err = run("verify", "paper.rules", "red_face", "--max-darts", "10000")
    assert code == EXIT_BAD_INPUT and "needs about" in err and "limit of 4096 MB" in err
    assert time.perf_counter() - t0 < 5.0  # refused before building (that would take minutes)
    code, _, err = run(
        "verify", "paper.rules", "red_face", "--max-darts", "400", "--max-memory", "1000"
    )
    assert code == EXIT_BAD_INPUT and "limit of 1000 MB" in err


def test_each_rule_of_a_file_gets_its_time_and_the_total_is_printed(run) -> None:
    code, out, _ = run("verify", "paper.rules", "--max-darts", "8", "--timeout", "20")
    assert out.count("s checking,") >= 10
    assert "rules verified in" in out
    assert code == EXIT_VIOLATION  # the file has unsafe rules

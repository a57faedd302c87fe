"""The inputs of the searches: dart bounds, time-outs, dimensions — refused when they
make no sense, raised (and said so) when nothing would be checked."""

from __future__ import annotations

import pytest

from gmaprewrite.category import Graph, Rule
from gmaprewrite.errors import GmapRewriteError, SolverError
from gmaprewrite.examples.negative import NEGATIVE_EXAMPLES
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import Counterexample, Proved, find_counterexample, find_overlap
from gmaprewrite.smt.campaign import Job, run_job

LIB = load_library()


def _unsew() -> Rule:
    """2-unsew one pair of darts: unsafe in dimension ≥ 2 (Def 4 cycle)."""
    L = Graph.undirected("ab", [("a", "b", 2)], dict.fromkeys("ab", 1))
    K = Graph(["a", "b"], node_labels=dict.fromkeys("ab", 1))
    R = Graph.undirected("ab", [("a", "a", 2), ("b", "b", 2)], dict.fromkeys("ab", 1))
    return Rule(L, K, R, name="unsew")


# -- bounds -------------------------------------------------------------------------------------
@pytest.mark.parametrize("bound", [0, -3, 2.5, True])
@pytest.mark.parametrize(
    "call",
    [
        lambda N: find_counterexample(LIB["remove_edge"], N),
        lambda N: find_counterexample(LIB["remove_edge"], N, check="topology"),
        lambda N: find_counterexample(_unsew(), N, 2, check="topology"),
        lambda N: find_counterexample(
            NEGATIVE_EXAMPLES["15a"]().rule, N, 2, embeddings=["pos: <1 2> -> point2D"]
        ),
        lambda N: find_overlap(LIB["face_stretch"], N),
    ],
)
def test_a_non_positive_bound_is_refused(call, bound) -> None:
    with pytest.raises(SolverError, match=r"max_darts=.*positive integer"):
        call(bound)


@pytest.mark.parametrize("timeout", [0, -1.0])
def test_a_non_positive_timeout_is_refused(timeout) -> None:
    with pytest.raises(SolverError, match="positive number of seconds, or None"):
        find_counterexample(LIB["red_face"], 8, timeout=timeout)
    assert find_counterexample(LIB["red_face"], 8, timeout=None).proved  # None: no limit


@pytest.mark.parametrize(
    "name, check",
    [("flip_flap", "topology"), ("flip_flap", "embedding"), ("triangulate_5", "embedding")],
)
def test_a_bound_below_the_darts_of_L_is_raised_and_said(name, check) -> None:
    size = len(LIB[name].L.nodes)
    v = find_counterexample(LIB[name], 8, check=check, method="bounded")
    assert isinstance(v, Proved)
    assert v.bound == size  # searched at |L|, not an empty "Proved up to 8"
    assert f"bound raised from 8 to {size} darts: L has {size} darts" in v.note
    assert f"up to {size} darts" in str(v) and "bound raised" in str(v)


def test_a_counterexample_at_a_raised_bound_says_so() -> None:
    v = find_counterexample(LIB["remove_edge_inconsistent"], 4)
    assert isinstance(v, Counterexample) and v.bound == 8 and v.darts == 8
    assert "bound raised from 4 to 8 darts" in str(v)


def test_no_raise_at_or_above_the_darts_of_L() -> None:
    v = find_counterexample(LIB["flip_flap"], 12, check="topology", method="bounded")
    assert v.proved and v.bound == 12 and v.note == ""


def test_a_rule_that_never_derives_is_proved_for_every_size() -> None:
    v = find_counterexample(NEGATIVE_EXAMPLES["15b"]().rule, 4, 2, check="topology")
    assert v.proved and v.method == "static" and v.bound is None


def test_the_campaign_reports_the_raised_bound_and_errors_on_a_bad_one() -> None:
    row = run_job(Job("lib:flip_flap", "embedding", 8, 60.0))
    assert row.verdict == "proved" and row.detail.startswith("N raised to 12 = |L|")
    row = run_job(Job("lib:remove_edge", "topology", 0, 60.0))
    assert row.verdict == "error" and "positive integer" in row.detail


# -- dimensions ---------------------------------------------------------------------------------
@pytest.mark.parametrize("check", ["auto", "topology", "embedding"])
def test_a_scheme_is_checked_in_its_own_dimension_only(check) -> None:
    with pytest.raises(SolverError) as info:
        find_counterexample(LIB["remove_edge"], 8, dim=1, check=check)
    msg = str(info.value)
    assert "'remove_edge'" in msg and "dimension 2" in msg and "pass dim=2 or omit dim" in msg
    assert isinstance(info.value, GmapRewriteError)
    assert find_counterexample(LIB["remove_edge"], 8, dim=2, check=check).proved
    with pytest.raises(SolverError, match="dimension 3"):
        find_counterexample(LIB["bending_spring_3d"], 8, dim=2, check=check)


def test_a_plain_rule_is_checked_in_the_dimension_given() -> None:
    # a 2-arc matches nothing in a 1-G-map; in dimensions 2 and 3 the unsewing breaks Def 4
    v1 = find_counterexample(_unsew(), 8, 1, check="topology")
    assert v1.proved and v1.method == "static" and "1-G-map" in v1.note
    for n in (2, 3):
        v = find_counterexample(_unsew(), 8, n, check="topology")
        assert isinstance(v, Counterexample) and v.dimension == n
    with pytest.raises(SolverError, match="dim=-1"):
        find_counterexample(_unsew(), 8, -1, check="topology")

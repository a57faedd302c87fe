"""The engine's numpy executor (engine.arrays): writes, propagation with clash
detection, and a fault at every write position leaves the map as it was."""

from __future__ import annotations

import numpy as np
import pytest

from gmaprewrite.data import Point
from gmaprewrite.engine.arrays import ArrayEmbedding, ArrayPlan, execute
from gmaprewrite.errors import EmbeddingError
from gmaprewrite.gmap.build import polygon

from .._faults import check_every_position
from ._kit import same_snapshot, snapshot


def plan_at(M, a: int, b: int, va, vb) -> ArrayPlan:
    """Nodes a, b (one dart each, kept), two pos classes with the values *va*, *vb*,
    both spread to their whole vertex orbit."""
    pos = M.embedding("pos")
    layer = ArrayEmbedding(
        pos,
        cls=np.array([0, 1]),
        roots=np.array([0, 1]),
        values=np.array([va, vb], dtype=np.float64),
        expressed=np.array([True, True]),
        open_nodes=("a", "b"),
    )
    return ArrayPlan(
        "move",
        1,
        ("a", "b"),
        {"a": np.array([a]), "b": np.array([b])},
        kept=("a", "b"),
        created=(),
        deleted=(),
        letters=(),
        arcs=(),
        embeddings=(layer,),
    )


def test_values_spread_to_the_whole_result_orbit():
    M = polygon(4)
    a, b = 0, M.alpha(0, 0)  # the two ends of one edge: two vertex orbits
    r = execute(M, plan_at(M, a, b, (7, 7), (9, 9)))
    assert r.touched == 2  # α1(a) and α1(b), outside the rule
    assert {M.label(d, "pos") for d in M.orbit(a, "<1 2>").tolist()} == {Point(7.0, 7.0)}
    assert {M.label(d, "pos") for d in M.orbit(b, "<1 2>").tolist()} == {Point(9.0, 9.0)}


def test_two_values_meeting_in_one_orbit_are_a_clash_and_nothing_is_written():
    M = polygon(4)
    before = snapshot(M)
    a = 0
    b = M.alpha(0, 1)  # the same vertex orbit
    with pytest.raises(EmbeddingError, match=r"pos-orbit holds"):
        execute(M, plan_at(M, a, b, (7, 7), (9, 9)))
    assert same_snapshot(snapshot(M), before)
    execute(M, plan_at(M, a, b, (7, 7), (7, 7)))  # equal values: no clash


def test_a_fault_at_any_write_of_the_numpy_executor_changes_nothing(monkeypatch):
    M = polygon(4)
    plan = plan_at(M, 0, M.alpha(0, 0), (7, 7), (9, 9))
    assert check_every_position(monkeypatch, lambda: (M.copy(),), lambda s: execute(s[0], plan)) > 2

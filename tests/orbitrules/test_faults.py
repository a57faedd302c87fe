"""Issue 20 item 1: every orbit-rule application path rolls back on any exception.

A fault (``KeyboardInterrupt``, ``MemoryError``, ``ValueError``, a library error) is
injected at every write position — before each journalled write, after each store write
— of the plan path, the numpy path (single applications, batches, everywhere) and of
the plain Python and numpy evaluations; the map stays bit-identical and valid, and the
same application then succeeds exactly as on an untouched map
(:func:`tests._faults.check_every_position`).
"""

from __future__ import annotations

import numpy as np
import pytest

from gmaprewrite.data.paper import Point
from gmaprewrite.gmap.build import disjoint_union, grid_quads, polygon
from gmaprewrite.orbitrules import apply
from gmaprewrite.orbitrules.engine import apply_batch, apply_everywhere

from .._faults import check_every_position
from ._kit import EMB, LIB, numpy_path, params_for


def coloured_grid(w=2, h=2):
    M = grid_quads(w, h)
    M.add_embedding(EMB[1])
    from gmaprewrite.data.paper import BLUE, RED

    for k, d in enumerate(M.representatives("<0 1>").tolist()):
        M.set_orbit_label(d, "col", [RED, BLUE][k % 2])
    return M


def two_polygons(k=4, shift=(3, 0)):
    A, B = polygon(k), polygon(k)
    d, _ = B.values("pos")
    B.set_values(np.arange(len(B)), "pos", d.T + np.array(shift))
    return disjoint_union(A, B)


LOCAL = [
    ("triangulate", coloured_grid, 0),
    ("extrude_face", coloured_grid, 0),
    ("collapse_edge", coloured_grid, 2),
    ("insert_vertex", coloured_grid, 0),
    ("catmull_clark", lambda: grid_quads(2, 2), 0),
    ("sew_a2", two_polygons, [0, 9]),
    ("unsew_a2", lambda: grid_quads(2, 1), 2),
]


@pytest.mark.parametrize("vectorise", [False, "auto"])
@pytest.mark.parametrize(("name", "make", "hooks"), LOCAL, ids=[c[0] for c in LOCAL])
def test_plan_path_rolls_back_at_every_write(monkeypatch, name, make, hooks, vectorise):
    rule = LIB[name]
    params = params_for(rule)

    def run(state):
        apply(rule, state[0], hooks, params, vectorise=vectorise)

    # the engine journals a rule's relinks in one entry: unsew_a2 has one position
    assert check_every_position(monkeypatch, lambda: (make(),), run) >= 1


@pytest.mark.parametrize(("name", "make", "hooks"), LOCAL, ids=[c[0] for c in LOCAL])
def test_numpy_path_rolls_back_at_every_write(monkeypatch, name, make, hooks):
    rule = LIB[name]
    params = params_for(rule)

    def run(state):
        with numpy_path():
            apply(rule, state[0], hooks, params)

    assert check_every_position(monkeypatch, lambda: (make(),), run) >= 2


def test_catmull_clark_on_a_grid_the_issue_case(monkeypatch):
    # the issue's case, smaller: a fault in the second link_many left 4× the darts
    def run(state):
        apply(LIB["catmull_clark"], state[0], 0)

    assert check_every_position(monkeypatch, lambda: (grid_quads(4, 4),), run) > 10


def test_batches_and_everywhere_roll_back_at_every_write(monkeypatch):
    rule = LIB["triangulate"]

    def batch(state):
        M = state[0]
        apply_batch(rule, M, M.representatives("<0 1>").tolist())

    def everywhere(state):
        apply_everywhere(rule, state[0])

    assert check_every_position(monkeypatch, lambda: (coloured_grid(3, 2),), batch) > 3
    assert check_every_position(monkeypatch, lambda: (coloured_grid(3, 2),), everywhere) > 3


def test_a_clash_after_the_relinks_still_rolls_back(monkeypatch):
    # an object column: its writes go through the column's own set (journalled)
    def make():
        M = grid_quads(2, 1)
        M.add_embedding("tag: <0 1> -> stiffness")
        for d in M.representatives("<0 1>").tolist():
            M.set_orbit_label(d, "tag", Point(d, 0))
        return (M,)

    def run(state):
        apply(LIB["triangulate"], state[0], 0, vectorise=False)

    assert check_every_position(monkeypatch, make, run) >= 2

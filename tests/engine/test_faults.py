"""Issue 20 item 1 for the node-variable engine: a fault of any type at every write
position of the generated applier, the generic commit and the batches (per match and
vectorised) leaves the map bit-identical and valid; the engine then applies the same rule
exactly as on an untouched map (:func:`tests._faults.check_every_position`)."""

from __future__ import annotations

import pytest

from gmaprewrite.data import Vector
from gmaprewrite.engine import Engine
from gmaprewrite.engine.batch import apply_batch
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.schemes.library import load_library

from .._faults import Injected, check_every_position, install
from ._kit import PALETTE_FLOAT, colour_faces, same_snapshot, snapshot

LIB = load_library()

SINGLE = [
    # (rule, hook, params): relabel only, create, delete, create + relink
    ("translate_vertex", 0, {"v": Vector(0.5, 0.25)}),
    ("fold_edge", 0, {"w": Vector(0, -1)}),
    ("remove_edge", 1, {}),
    ("triangulate_4", 0, {}),
]


def grid():
    return colour_faces(grid_quads(2, 2), PALETTE_FLOAT)


@pytest.mark.parametrize("fast", [True, False], ids=["generated", "generic"])
@pytest.mark.parametrize(("name", "hook", "params"), SINGLE, ids=[c[0] for c in SINGLE])
def test_single_applications_roll_back_at_every_write(monkeypatch, name, hook, params, fast):
    def make():
        M = grid()
        M.delete_darts([M.add_darts(3)[1]])  # a free slot to recycle
        return M, Engine(M, fast=fast)

    def run(state):
        state[1].apply(LIB[name], hook, params)

    check_every_position(monkeypatch, make, run)


@pytest.mark.parametrize(
    ("mode", "vectorise"),
    [("sequential", False), ("simultaneous", False), ("simultaneous", True)],
)
def test_batches_roll_back_at_every_write(monkeypatch, mode, vectorise):
    def make():
        M = grid()
        return M, Engine(M)

    def run(state):
        M, eng = state
        apply_batch(
            eng, LIB["triangulate_4"], M.representatives("<0 1>"), mode=mode, vectorise=vectorise
        )

    assert check_every_position(monkeypatch, make, run) > 4


def test_a_vectorised_relabelling_batch_rolls_back_at_every_write(monkeypatch):
    def make():
        M = grid()
        return M, Engine(M)

    def run(state):
        M, eng = state
        res = apply_batch(
            eng, LIB["translate_vertex"], M.representatives("<1 2>"), {"v": Vector(0.5, 0.5)}
        )
        assert res.vectorised

    check_every_position(monkeypatch, make, run)


def test_undo_after_a_fault_is_exact(monkeypatch):
    # a committed application stays undoable after a later one failed half-way
    def make():
        M = grid()
        eng = Engine(M, history=3)
        eng.apply(LIB["fold_edge"], 0, {"w": Vector(0, -1)})
        return M, eng

    def run(state):
        state[1].apply(LIB["remove_edge"], 1)

    check_every_position(monkeypatch, make, run)
    M, eng = make()
    before = grid()
    with pytest.raises(KeyboardInterrupt), monkeypatch.context() as mp:
        install(mp, Injected(2, KeyboardInterrupt))
        eng.apply(LIB["remove_edge"], 1)
    assert eng.undo() == 1
    assert same_snapshot(snapshot(before), snapshot(M))


def test_strategies_roll_back_at_every_write(monkeypatch):
    # apply_all and apply_once_everywhere are one transaction each
    from gmaprewrite.engine.strategies import apply_all, apply_once_everywhere

    def make():
        M = grid()
        return M, Engine(M)

    def run_all(state):
        apply_all(state[1], LIB["remove_edge"], max_steps=3)

    def run_once(state):
        apply_once_everywhere(state[1], LIB["fold_edge"], {"w": Vector(0, 1)}, orbit="<0 2>")

    assert check_every_position(monkeypatch, make, run_all) > 4
    assert check_every_position(monkeypatch, make, run_once, max_positions=120) > 4

"""One numbering of created darts (issue 13: one writer): the engine's vectorised batch
(:func:`gmaprewrite.engine.batch.apply_batch`) and its numpy executor
(:func:`gmaprewrite.engine.arrays.execute`, compiled by the orbit rules' numpy path)
number the darts a batch creates by one rule (:func:`gmaprewrite.engine.arrays.created_slots`),
so that the same batch gives the same map **bit for bit** on both.
"""

from __future__ import annotations

import contextlib

import numpy as np
from hypothesis import event, given, settings
from hypothesis import strategies as st

from gmaprewrite.engine.arrays import ArrayPlan, created_slots, execute
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.orbitrules import apply as orbit_apply
from gmaprewrite.orbitrules import apply_batch as orbit_batch
from gmaprewrite.orbitrules import apply_everywhere, load_orbit_library
from gmaprewrite.orbitrules import engine as oengine
from gmaprewrite.orbitrules import plans as plans_mod
from gmaprewrite.strategies import surfaces

from .._faults import check_every_position
from ..orbitrules._kit import params_for
from ._kit import isomorphic, same_snapshot, snapshot

ORBIT = load_orbit_library()
#: Library orbit rules that create darts (2D), with the orbit their hooks name.
CREATING = ["triangulate", "triangulate_color", "cone_face", "extrude_face", "insert_vertex"]


@contextlib.contextmanager
def numpy_path():
    limit = plans_mod.LIMIT
    plans_mod.LIMIT = 0
    try:
        yield
    finally:
        plans_mod.LIMIT = limit


def run_both(M, run):
    """``run`` on the engine's batch executor and on the numpy path: (path, snapshot) or
    (error type, snapshot) for each."""
    out = []
    for numpy in (False, True):
        D = M.copy()
        with numpy_path() if numpy else contextlib.nullcontext():
            try:
                how = run(D).path
            except GmapRewriteError as exc:
                how = type(exc)
        out.append((how, snapshot(D)))
    return out


def with_free_slots(M, data):
    """*M* after a few of its isolated darts were added and deleted (a free list the
    created darts take first), or *M* itself."""
    k = data.draw(st.integers(0, 3))
    if k:
        ds = M.add_darts(k)
        M.delete_darts(ds[data.draw(st.permutations(list(range(k))))])
    return M


@settings(max_examples=120)
@given(st.data())
def test_the_vectorised_batch_and_the_numpy_executor_number_created_darts_alike(data):
    """Batches (1–6 places, or every orbit) of the library's creating orbit rules on grids
    and random surfaces, with or without free slots: whenever the engine's batch runs
    vectorised (one shape, or several at once), the numpy path gives the same map bit for
    bit (α, liveness, free list, high-water mark, every column)."""
    M = data.draw(
        st.one_of(
            st.builds(grid_quads, st.integers(1, 4), st.integers(1, 3)),
            surfaces(max_size=3),
        )
    )
    M = with_free_slots(M, data)
    rule = ORBIT[data.draw(st.sampled_from(CREATING))]
    params = params_for(rule, M.embedding("pos").sort[-2:])
    if data.draw(st.booleans()):

        def run(D):
            return apply_everywhere(rule, D, params)
    else:
        orbit = "<0>" if rule.name == "insert_vertex" else "<0 1>"
        reps = M.representatives(orbit).tolist()
        hooks = data.draw(st.lists(st.sampled_from(reps), min_size=1, max_size=6, unique=True))

        def run(D):
            return orbit_batch(rule, D, hooks, params)

    (a, sa), (b, sb) = run_both(M, run)
    event(str(a))
    if str(a).startswith("engine batch, vectorised"):  # one shape or several
        assert b == "numpy"
        assert same_snapshot(sa, sb), (rule.name, a)


def test_a_batch_on_a_map_with_free_slots_is_numbered_alike():
    """Triangulating every face of a grid from which darts were deleted (so the created
    darts take the free slots first, then fresh ones): one map on both executors, and
    the darts of each face's match come as one block, face after face."""
    G = grid_quads(3, 2)
    extra = G.add_darts(10)
    G.delete_darts(extra[[3, 1, 4, 0, 9, 2, 6, 5, 8, 7]])
    (a, sa), (b, sb) = run_both(G, lambda D: apply_everywhere(ORBIT["triangulate"], D))
    assert (a, b) == ("engine batch, vectorised", "numpy")
    assert same_snapshot(sa, sb)
    D = G.copy()
    app = apply_everywhere(ORBIT["triangulate"], D)
    # the block: the free list's last slots first, in list order, then fresh ones
    assert app.added[:10].tolist() == G.lowlevel().free[-10:]
    assert app.added[10:].tolist() == list(range(G.high_water, G.high_water + 6 * 16 - 10))


def test_created_slots_is_one_block_cut_match_after_match():
    """The rule itself: one block from the store, cut match after match, node by node
    inside a match (unequal matches too)."""
    M = polygon(3)  # darts 0-5
    darts, block = created_slots(M, [], 3, [2, 1, 3])
    assert block.tolist() == list(range(6, 24))
    # match 0: slots 0-1, match 1: slot 2, match 2: slots 3-5; 3 created nodes each
    expect = np.empty((3, 6), dtype=np.int64)
    pos = 6
    for m0, s in ((0, 2), (2, 1), (3, 3)):
        for j in range(3):
            expect[j, m0 : m0 + s] = np.arange(pos, pos + s)
            pos += s
    assert darts.tolist() == expect.tolist()


def test_orbits_no_plan_takes_are_listed_dart_by_dart_with_the_same_result(monkeypatch):
    """A whole-map application on orbits above ``TRAVERSED`` darts (catmull_clark on a
    12×12 grid's component: 1 152 darts) lists them dart by dart; traversing them
    breadth first instead numbers the result otherwise, and gives an isomorphic map
    with the same values."""

    G = grid_quads(12, 12)
    assert len(G) > oengine.TRAVERSED
    A = G.copy()
    assert apply_everywhere(ORBIT["catmull_clark"], A).path == "numpy"
    monkeypatch.setattr(oengine, "TRAVERSED", 10**9)
    B = G.copy()
    apply_everywhere(ORBIT["catmull_clark"], B)
    assert isomorphic(A, B)
    assert not same_snapshot(snapshot(A), snapshot(B))  # (the other order)


def test_a_fault_at_any_write_of_the_numbered_batches_changes_nothing(monkeypatch):
    """The writes this numbering orders — several shapes at once (all deletions, then one
    block of created darts: insert_vertex on a grid's border and inner edges), the numpy
    executor creating darts (triangulate everywhere) and deleting them first
    (collapse_edge on two far edges) — leave the map as it was when a fault hits any
    of them."""

    G = grid_quads(3, 2)
    assert orbit_everywhere_path(G) == "engine batch, vectorised, 2 shapes"
    check_every_position(
        monkeypatch, lambda: (G.copy(),), lambda s: apply_everywhere(ORBIT["insert_vertex"], s[0])
    )
    with numpy_path():
        check_every_position(
            monkeypatch, lambda: (G.copy(),), lambda s: apply_everywhere(ORBIT["triangulate"], s[0])
        )
        P = polygon(6)
        assert orbit_apply(ORBIT["collapse_edge"], P.copy(), 0).path == "numpy"
        check_every_position(
            monkeypatch, lambda: (P.copy(),), lambda s: orbit_apply(ORBIT["collapse_edge"], s[0], 0)
        )


def orbit_everywhere_path(G):
    return apply_everywhere(ORBIT["insert_vertex"], G.copy()).path


def test_the_numpy_executor_releases_deleted_darts_before_creating(monkeypatch):
    """A plan that deletes a node's darts and creates another's (no library orbit rule
    does both): the deleted darts are released first, so the created ones take their
    slots (free list first), and what linked to them is free before the rule's arcs
    link it again — the engine's order (engine.core deletes, then allocates)."""

    M = polygon(2)  # darts 0-3: α0 pairs 0|1, 2|3; α1 pairs 1|2, 3|0
    plan = ArrayPlan(
        "swap",
        2,
        ("a", "b"),
        {"a": np.array([0, 2]), "d": np.array([1, 3])},
        kept=("a",),
        created=("b",),
        deleted=("d",),
        letters=(),
        arcs=(("a", "b", 0),),
        embeddings=(),
    )
    D = M.copy()
    r = execute(D, plan)
    assert r.added.tolist() == [1, 3] and r.darts["b"].tolist() == [1, 3]
    assert D.high_water == 4 and D.lowlevel().free == []
    assert [D.alpha(0, 0), D.alpha(2, 0)] == [1, 3]
    assert [D.alpha(0, 1), D.alpha(2, 1)] == [0, 2]  # were linked to deleted darts: free
    assert all(D.alpha(D.alpha(d, i), i) == d for d in range(4) for i in range(3))
    check_every_position(monkeypatch, lambda: (M.copy(),), lambda s: execute(s[0], plan))

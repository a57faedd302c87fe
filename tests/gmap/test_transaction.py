"""The store's transactions and its one undo log (issue 13 item 1, issue 20 item 1).

Random sequences of the store's write methods inside ``with M.transaction()``: an
exception of any type at the end (or in the middle) restores the map bit for bit; a
commit keeps the writes and ``tx.undo()`` restores them; nested transactions commit into
the outer one.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.paper import BLUE, RED, Point
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.gmap.transaction import Journal, Transaction, TransactionError

from .._faults import pristine_above_high_water
from ..engine._kit import same_snapshot, snapshot


def base():
    M = grid_quads(2, 2)
    M.add_embedding("col: <0 1> -> color")
    M.add_embedding("tag: <0> -> stiffness")  # stored as objects
    M.set_orbit_label(0, "col", RED)
    M.delete_darts([5])
    M.set_name(3, "c")
    return M


OPS = st.lists(
    st.tuples(
        st.sampled_from(
            [
                "add",
                "add_many",
                "add_named",
                "delete",
                "link",
                "link_many",
                "unlink",
                "set_alpha",
                "label",
                "orbit_label",
                "labels",
                "values",
                "object",
                "name",
                "sew",
                "emb_add",
                "emb_del",
            ]
        ),
        st.integers(0, 10**6),
    ),
    max_size=12,
)


def do(M, op, r):
    live = M.darts().tolist()
    d = live[r % len(live)] if live else None
    e = live[(r // 7) % len(live)] if live else None
    if op == "add":
        M.add_darts(1 + r % 3)
    elif op == "add_many":
        M.add_darts(70 + r % 5)
    elif op == "add_named":
        M.add_darts(2, names=[f"n{r}", f"m{r}"])
    elif op == "delete" and d is not None:
        M.delete_darts(live[r % len(live) :: 5][:20])
    elif op == "link" and d is not None:
        M.link(r % 3, d, e)
    elif op == "link_many" and d is not None:
        M.link_many(1, [d], [e])
    elif op == "unlink" and d is not None:
        M.unlink(r % 3, d)
    elif op == "set_alpha" and d is not None:
        M.set_alpha(0, d, e)
    elif op == "label" and d is not None:
        M.set_label(d, "pos", Point(r % 5, 1.5))
    elif op == "orbit_label" and d is not None:
        M.set_orbit_label(d, "col", BLUE if r % 2 else None)
    elif op == "labels" and d is not None:
        M.set_labels([d, e], "pos", Point(1, 2) if r % 3 else "not a point")  # converts
    elif op == "values" and d is not None:
        M.set_values([d], "col", [RED])
    elif op == "object" and d is not None:
        M.set_label(d, "tag", (r, "x"))
    elif op == "name" and d is not None:
        if M.name(d) == d or r % 2:
            M.set_name(d, None if r % 3 == 0 else f"x{r}")
    elif op == "sew" and d is not None:
        if M.can_sew(2, d, e):
            M.sew(2, d, e, embeddings="first")
    elif op == "emb_add" and "extra" not in M.storage():
        M.add_embedding("extra: <1> -> real")
    elif op == "emb_del" and "tag" in M.storage():
        M.remove_embedding("tag")


def run_ops(M, ops):
    for op, r in ops:
        try:
            do(M, op, r)
        except Exception as exc:  # a refused write (bad name, …) writes nothing
            if not hasattr(exc, "violations"):
                raise


@settings(max_examples=60)
@given(ops=OPS, kind=st.sampled_from([KeyboardInterrupt, MemoryError, ValueError]))
def test_rollback_on_any_exception_is_bit_identical(ops, kind):
    M = base()
    before = snapshot(M)
    with pytest.raises(kind), M.transaction():
        run_ops(M, ops)
        raise kind("late")
    assert same_snapshot(before, snapshot(M))
    assert M.journal is None


@settings(max_examples=60)
@given(ops=OPS)
def test_commit_then_undo_is_bit_identical(ops):
    M = base()
    before = snapshot(M)
    with M.transaction() as tx:
        run_ops(M, ops)
    after = snapshot(M)
    assert tx.state == "committed"
    tx.undo()
    assert same_snapshot(before, snapshot(M))
    # the same operations again give the same map (nothing left behind)
    with M.transaction():
        run_ops(M, ops)
    assert same_snapshot(after, snapshot(M))


@settings(max_examples=40)
@given(outer=OPS, inner=OPS, fail_inner=st.booleans())
def test_nested_transactions(outer, inner, fail_inner):
    M = base()
    before = snapshot(M)
    with pytest.raises(KeyboardInterrupt), M.transaction():
        run_ops(M, outer)
        mid = snapshot(M)
        try:
            with M.transaction():
                run_ops(M, inner)
                if fail_inner:
                    raise ValueError("inner")
        except ValueError:
            assert same_snapshot(mid, snapshot(M))
        raise KeyboardInterrupt
    assert same_snapshot(before, snapshot(M))


def test_misuse_is_refused():
    P = polygon(3)
    tx = P.transaction()
    with pytest.raises(TransactionError):
        tx.undo()  # still open
    inner = P.transaction()
    with pytest.raises(TransactionError):
        tx.commit()  # the inner one is open
    inner.commit()
    tx.commit()
    with pytest.raises(TransactionError):
        tx.commit()
    with P.transaction(), pytest.raises(TransactionError):
        tx.undo()  # another transaction is open
    tx.undo()
    with pytest.raises(TransactionError):
        tx.undo()
    assert isinstance(tx, Transaction) and repr(tx).startswith("<Transaction")


def test_one_undo_log():
    # the journal is the only undo log of the package (issue 13's "one undo log")
    import pathlib
    import re

    import gmaprewrite

    root = pathlib.Path(gmaprewrite.__file__).parent
    found = []
    for p in root.rglob("*.py"):
        for line in p.read_text(encoding="utf-8").splitlines():
            if re.search(r"class .*Journal|_Undo\b|class _Log\b", line):
                found.append((p.name, line.strip()))
    assert found == [("transaction.py", "class Journal:")], found
    assert Journal.entries_factory is list


def _arrays(M):
    """Identities of every array a raw view may point into."""
    V = M.lowlevel()
    return (
        id(V.alpha),
        id(V.alive),
        tuple((k, id(c), id(c.data), id(c.mask), c.codec) for k, c in V.columns.items()),
    )


@settings(max_examples=60)
@given(ops=OPS, undo=st.sampled_from(["keep", "rollback", "undo"]))
def test_layout_generation_moves_whenever_an_array_is_replaced(ops, undo):
    """Raw views (the engine's readers, the store's memoryview caches) trust
    ``lowlevel().layout``: whenever a write, a rollback or an undo replaces α, liveness,
    a column or its storage, the generation moves (it may move without a replacement)."""
    M = base()
    cell = M.lowlevel().layout
    seen = [(cell[0], _arrays(M))]

    def step():
        g, key = seen[-1]
        now = _arrays(M)
        assert cell[0] != g or now == key
        seen.append((cell[0], now))

    tx = M.transaction()
    try:
        for op, r in ops:
            run_ops(M, [(op, r)])
            step()
        if undo == "rollback":
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        tx.rollback()
    else:
        tx.commit()
        if undo == "undo":
            tx.undo()
    step()
    assert cell[0] != seen[0][0] or _arrays(M) == seen[0][1]


@settings(max_examples=60)
@given(ops=OPS, end=st.sampled_from(["keep", "rollback", "undo"]))
def test_slots_above_the_high_water_mark_stay_pristine(ops, end):
    M = base()
    M.reserve(200)
    tx = M.transaction()
    try:
        for op, r in ops:
            run_ops(M, [(op, r)])
            assert pristine_above_high_water(M)
        if end == "rollback":
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        tx.rollback()
    else:
        tx.commit()
        if end == "undo":
            tx.undo()
    assert pristine_above_high_water(M)

"""The engine's compiled term evaluators against the literal one (Def 8).

Random terms of the paper's signature over one node ``a`` (labels and collects of ``a``
and of its neighbours, parameters, constants, every function with a rows kernel), random
darts of a map with float positions: the object evaluator gives the value of
:func:`~gmaprewrite.schemes.terms.evaluate_node_term`, and the raw and vector evaluators,
when the compiler builds them, give the same floats bit for bit (or all fail).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.data import Vector
from gmaprewrite.data.terms import App, Const, Term
from gmaprewrite.engine.terms import Reader, TermCompiler, to_value
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.orbit_type import OrbitType
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.terms import (
    Collect,
    LabelOf,
    Neighbour,
    NodeVar,
    Param,
    evaluate_node_term,
)

from ._kit import jitter_positions

RULE = load_library()["translate_vertex"]  # L = one node a, parameter $v : vector2D
PARAMS = {"v": Vector(0.5, -0.25)}
#: One topology (the darts are the same), several float positions: kernels that differ
#: in their float operations (e.g. p + (q − p)/2 against (p + q)/2) differ on some of them.
MAPS = [jitter_positions(grid_quads(2, 2), seed=s) for s in range(8)]
M = MAPS[0]
maps = st.sampled_from(MAPS)

_FAILS = (GmapRewriteError, ArithmeticError, ValueError)

nodes = st.lists(st.integers(0, 2), max_size=3).map(lambda path: _node(path))


def _node(path: list[int]) -> Term:
    t: Term = NodeVar("a")
    for i in path:
        t = Neighbour(t, i)
    return t


orbits = st.sampled_from([(0,), (1,), (0, 1), (1, 2), (0, 2), (0, 1, 2)])
reals = st.sampled_from([2, -1, 3.0, 0.5, Fraction(1, 3), 0.1]).map(lambda v: Const(v, "real"))


def terms(depth: int) -> tuple[Any, Any, Any]:
    """Strategies of point2D, vector2D and real terms of at most *depth* levels."""
    point: Any = st.one_of(
        nodes.map(lambda n: LabelOf(n, "pos")),
        st.tuples(orbits, nodes).map(
            lambda on: App("bary", (Collect("pos", OrbitType(on[0]), on[1]),))
        ),
    )
    vector: Any = st.one_of(
        st.just(Param("v")),
        st.tuples(point, point).map(lambda pq: App("vec", pq)),
    )
    real: Any = reals
    if depth > 0:
        p, v, r = terms(depth - 1)
        point = st.one_of(
            point,
            st.tuples(p, v).map(lambda x: App("+", x)),
            st.tuples(p, v).map(lambda x: App("-", x)),
            st.tuples(p, p).map(lambda x: App("center", x)),
        )
        vector = st.one_of(
            vector,
            st.tuples(p, p).map(lambda x: App("-", x)),
            st.tuples(v, v).map(lambda x: App("+", x)),
            v.map(lambda x: App("-", (x,))),
            st.tuples(r, v).map(lambda x: App("*", x)),
            st.tuples(v, r).map(lambda x: App("*", x)),
            st.tuples(v, r).map(lambda x: App("/", x)),
        )
        real = st.one_of(
            real,
            v.map(lambda x: App("norm", (x,))),
            st.tuples(v, v).map(lambda x: App("dot", x)),
            st.tuples(r, r).map(lambda x: App("+", x)),
            st.tuples(r, r).map(lambda x: App("*", x)),
        )
    return point, vector, real


P2, V2, R2 = terms(2)
any_term = st.one_of(P2, V2, R2)


def _bits(v: Any) -> Any:
    """A value's floats as hex (so that 0.0 and -0.0 differ)."""
    coords = getattr(v, "coords", None)
    if coords is not None:
        return (type(v).__name__, tuple(float(c).hex() for c in coords))
    return float(v).hex()


def _outcome(f: Any) -> Any:
    try:
        return f()
    except _FAILS as exc:
        return exc


@given(t=any_term, dart=st.sampled_from(M.darts().tolist()), M=maps)
def test_compiled_evaluators_equal_the_literal_one(t: Term, dart: int, M: Any) -> None:
    comp = TermCompiler(RULE, M)
    ct = comp.compile(t)
    lit = _outcome(
        lambda: evaluate_node_term(
            t, assignment={"a": dart}, view=M, algebra=RULE.algebra, params=PARAMS
        )
    )
    obj = _outcome(lambda: ct.object(Reader(M), [dart], PARAMS))
    if isinstance(lit, Exception):
        assert isinstance(obj, Exception), (t, obj)
    else:
        assert not isinstance(obj, Exception), (t, obj)
        assert obj == lit
    if ct.raw is not None:
        raw = _outcome(lambda: ct.raw(Reader(M), [dart], PARAMS))
        if isinstance(lit, Exception) or isinstance(raw, Exception):
            # the raw path fails where the literal does (a non-finite intermediate is
            # only the literal's failure: the engine checks written values itself)
            assert isinstance(raw, Exception) or not _finite(raw), (t, lit, raw)
        else:
            assert _bits(to_value(ct.sort, _floats(raw))) == _bits(_as_float(lit)), t
    if ct.vector is not None and not isinstance(lit, Exception):
        out = _outcome(lambda: ct.vector(M, np.array([[dart]]), PARAMS))
        assert not isinstance(out, Exception), (t, out)
        got = np.asarray(out, dtype=np.float64)
        if got.ndim == 2:
            got = got[:, 0]
        elif got.ndim == 1 and ct.sort == "real":
            got = got[0]
        vals = tuple(float(x) for x in np.atleast_1d(got))
        want = _bits(_as_float(lit))
        if isinstance(want, str):
            assert float(vals[0]).hex() == want, t
        else:
            assert tuple(x.hex() for x in vals) == want[1], t


def _floats(raw: Any) -> Any:
    return tuple(float(x) for x in raw) if isinstance(raw, tuple) else float(raw)


def _as_float(v: Any) -> Any:
    coords = getattr(v, "coords", None)
    if coords is not None:
        return to_value(
            ("point" if type(v).__name__ == "Point" else "vector") + "2D",
            tuple(float(c) for c in coords),
        )
    return float(v)


def _finite(raw: Any) -> bool:
    xs = raw if isinstance(raw, tuple) else (raw,)
    return all(math.isfinite(float(x)) for x in xs)


def test_the_raw_path_is_taken() -> None:
    # the property above compares something: stock terms on float columns compile to
    # raw and vector evaluators
    comp = TermCompiler(RULE, M)
    for text in (
        App("center", (LabelOf(NodeVar("a"), "pos"), LabelOf(Neighbour(NodeVar("a"), 0), "pos"))),
        App("bary", (Collect("pos", OrbitType((0, 1)), NodeVar("a")),)),
        App("norm", (App("vec", (LabelOf(NodeVar("a"), "pos"), LabelOf(NodeVar("a"), "pos"))),)),
    ):
        assert comp.compile(text).raw is not None, text


@given(
    t=any_term, darts=st.lists(st.sampled_from(M.darts().tolist()), min_size=2, max_size=4), M=maps
)
def test_the_vector_evaluator_on_a_batch_is_the_literal_one_per_match(
    t: Term, darts: list[int], M: Any
) -> None:
    """One vector call over several matches: column j is the literal value at match j."""
    ct = TermCompiler(RULE, M).compile(t)
    if ct.vector is None:
        return
    lits = [
        _outcome(
            lambda d=d: evaluate_node_term(
                t, assignment={"a": d}, view=M, algebra=RULE.algebra, params=PARAMS
            )
        )
        for d in darts
    ]
    if any(isinstance(v, Exception) for v in lits):
        return
    out = np.asarray(ct.vector(M, np.array([[d] for d in darts]), PARAMS), dtype=np.float64)
    for j, lit in enumerate(lits):
        want = _bits(_as_float(lit))
        if isinstance(want, str):  # a real: one value per match (or a constant)
            got = out if out.ndim == 0 else out.reshape(-1)[j if out.size > 1 else 0]
            assert float(got).hex() == want, (t, j)
        else:
            col = out[:, j] if out.shape[1] > 1 else out[:, 0]
            assert tuple(float(x).hex() for x in col) == want[1], (t, j)


_P0 = LabelOf(NodeVar("a"), "pos")
_P1 = LabelOf(Neighbour(NodeVar("a"), 0), "pos")
_P2 = LabelOf(Neighbour(Neighbour(NodeVar("a"), 1), 0), "pos")
_V = App("vec", (_P0, _P1))
STOCK_TERMS = [
    App("center", (_P0, _P1)),
    App("+", (_P0, App("/", (App("vec", (_P2, _P1)), Const(3, "real"))))),
    App("-", (_P2, Param("v"))),
    App("*", (Const(0.1, "real"), _V)),
    App("*", (_V, Const(Fraction(1, 3), "real"))),
    App("-", (App("-", (_P1, _P2)),)),
    App("norm", (App("+", (_V, App("vec", (_P0, _P2)))),)),
    App("dot", (_V, App("vec", (_P2, _P0)))),
    App("bary", (Collect("pos", OrbitType((0, 1)), NodeVar("a")),)),
    App(
        "center",
        (App("bary", (Collect("pos", OrbitType((1, 2)), Neighbour(NodeVar("a"), 0)),)), _P2),
    ),
]


@pytest.mark.parametrize("t", STOCK_TERMS, ids=str)
def test_every_stock_kernel_at_every_dart_of_every_map(t: Term) -> None:
    """Each stock function on float labels, at every dart of every map: the raw and vector
    evaluators give the literal value's floats exactly (a kernel doing other float
    operations than its implementation differs somewhere here)."""
    checked = 0
    for M in MAPS:
        ct = TermCompiler(RULE, M).compile(t)
        assert ct.raw is not None, t
        darts = M.darts().tolist()
        vec = None if ct.vector is None else ct.vector(M, np.array([[d] for d in darts]), PARAMS)
        for j, d in enumerate(darts):
            lit = evaluate_node_term(
                t, assignment={"a": d}, view=M, algebra=RULE.algebra, params=PARAMS
            )
            want = _bits(_as_float(lit))
            assert _bits(to_value(ct.sort, _floats(ct.raw(Reader(M), [d], PARAMS)))) == want
            if vec is not None:
                got = np.asarray(vec, dtype=np.float64)
                if isinstance(want, str):
                    assert float(got.reshape(-1)[j]).hex() == want
                else:
                    assert tuple(float(x).hex() for x in got[:, j]) == want[1]
            checked += 1
    assert checked == len(MAPS) * len(M.darts())

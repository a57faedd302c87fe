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
M = jitter_positions(grid_quads(2, 2), seed=3)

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


@given(t=any_term, dart=st.sampled_from(M.darts().tolist()))
def test_compiled_evaluators_equal_the_literal_one(t: Term, dart: int) -> None:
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

"""Semantic term equality and semantic embedding consistency, under user laws.

The paper's embedding-consistency condition (Thm 2, Thm 4) asks the terms of one
orbit to be *syntactically* equal and notes this is sufficient, not necessary (§8.3).
Here two node terms are compared **semantically**: equal for every embedded G-map
(darts an uninterpreted sort of any size, αi involutions with αi αj = αj αi, labels
constant on their orbits, collects constant on theirs), every algebra of the signature
(sorts and functions uninterpreted) that satisfies the declared laws
(:mod:`gmaprewrite.smt.laws`), and — inside a scheme — every kernel match (the nodes of
L are distinct darts linked as in L).

- :func:`terms_equal` — :class:`~gmaprewrite.smt.results.Proved` (``"unbounded"``, or
  ``"sympy"`` when both terms are arithmetic over a sort declared
  :func:`~gmaprewrite.smt.laws.arithmetic`) or a :class:`Distinguished` model;
- :func:`semantic_consistency_violations` — the embedding-consistency condition of
  Thm 2/Thm 4 on a scheme with semantic equality: the pairs of one orbit that are not
  provably equal.

The same laws passed to :func:`gmaprewrite.smt.find_counterexample` make the scheme
search semantic as a whole (a rule the syntactic check rejects is then ``Proved``).

Examples
--------
>>> from gmaprewrite.data import PAPER_ALGEBRA
>>> from gmaprewrite.schemes import parse_term
>>> from gmaprewrite.smt.laws import commutative
>>> a, b = parse_term("mix(e.col, g.col)"), parse_term("mix(g.col, e.col)")
>>> embs = ["col: <0 1> -> color"]
>>> terms_equal(a, b, PAPER_ALGEBRA.signature, embs).kind
'distinguished'
>>> terms_equal(a, b, PAPER_ALGEBRA.signature, embs, laws=[commutative("mix")]).proved
True
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import z3

from ..data.signature import Signature
from ..data.symbolic import sympy
from ..data.terms import App, Const, Term, TermVisitor
from ..errors import Violation
from ..gmap.constraints import _as_embedding
from ..gmap.orbit_type import Embedding
from ..gmap.topological import orbit_classes
from ..schemes.terms import MAP_CASES, LabelOf, node_variables
from .laws import interpreted_sorts
from .results import Proved, Unknown
from .terms import TermEncoder

__all__ = ["Distinguished", "semantic_consistency_violations", "terms_equal"]


@dataclass(frozen=True)
class Distinguished:
    """Two terms told apart by a model: a map, a kernel match and an algebra where
    they evaluate to different values (``lhs_value`` ≠ ``rhs_value``)."""

    lhs: Term
    rhs: Term
    lhs_value: str
    rhs_value: str
    seconds: float
    model: str = ""

    proved = False
    kind = "distinguished"

    def __bool__(self) -> bool:
        return False

    def __str__(self) -> str:
        return (
            f"{self.lhs} ≠ {self.rhs}: a model gives {self.lhs_value} and {self.rhs_value} "
            f"({self.seconds:.2f} s)"
        )


class _QuantifiedMap:
    """An embedded G-map of any size, as uninterpreted functions with ∀ axioms."""

    def __init__(self, n: int, embeddings: Iterable[Embedding], enc: TermEncoder) -> None:
        self.n = n
        self.enc = enc
        self.sort = z3.DeclareSort("SDart")
        self.alphas = [z3.Function(f"salpha{i}", self.sort, self.sort) for i in range(n + 1)]
        self.embs = {e.name: e for e in embeddings}
        self.labels: dict[str, z3.FuncDeclRef] = {}
        self.collects: dict[tuple[str, tuple[int, ...]], z3.FuncDeclRef] = {}
        self.nodes: dict[str, z3.ExprRef] = {}
        self.axioms: list[z3.BoolRef] = []
        d = z3.Const("d", self.sort)
        for i, a in enumerate(self.alphas):
            self.axioms.append(z3.ForAll([d], a(a(d)) == d, patterns=[a(d)]))
            for j in range(i + 2, n + 1):
                b = self.alphas[j]
                self.axioms.append(z3.ForAll([d], a(b(d)) == b(a(d)), patterns=[a(b(d))]))

    def _constant_on(self, f: z3.FuncDeclRef, dims: Iterable[int]) -> None:
        d = z3.Const("d", self.sort)
        for i in dims:
            if i <= self.n:
                a = self.alphas[i]
                self.axioms.append(z3.ForAll([d], f(a(d)) == f(d), patterns=[f(a(d))]))

    def dart(self, name: str) -> z3.ExprRef:
        if name not in self.nodes:
            self.nodes[name] = z3.Const(f"node_{name}", self.sort)
        return self.nodes[name]

    def alpha(self, i: int, d: z3.ExprRef) -> z3.ExprRef:
        return self.alphas[i](d)

    def label(self, d: z3.ExprRef, emb: str, sort: str) -> z3.ExprRef:
        if emb not in self.labels:
            f = z3.Function(f"slab_{emb}", self.sort, self.enc.sort(sort))
            self.labels[emb] = f
            self._constant_on(f, self.embs[emb].orbit.dims)
        return self.labels[emb](d)

    def collect(self, d: z3.ExprRef, emb: str, orbit, sort: str) -> z3.ExprRef:
        key = (emb, tuple(orbit.dims))
        if key not in self.collects:
            f = z3.Function(
                f"scol_{emb}_{'_'.join(map(str, key[1]))}", self.sort, self.enc.sort(sort)
            )
            self.collects[key] = f
            self._constant_on(f, key[1])
        return self.collects[key](d)


def _sympy_equal(t1: Term, t2: Term, interpreted: frozenset[str], emb_sorts, params) -> bool:
    """Both terms are + − * / over interpreted-sort leaves and sympy proves them equal."""
    conv = _Arithmetic(interpreted, emb_sorts)
    try:
        return sympy.simplify(conv.visit(t1) - conv.visit(t2)) == 0
    except (ValueError, TypeError, ZeroDivisionError):
        return False


class _Arithmetic(TermVisitor):
    """A term as a sympy expression: ``+ − * /`` interpreted, labels of interpreted sorts,
    collects, parameters, node terms and named constants as symbols (one per distinct
    subterm); ``ValueError`` for anything else."""

    cases = MAP_CASES

    def __init__(self, interpreted: frozenset[str], emb_sorts: Mapping[str, str]) -> None:
        self.interpreted = interpreted
        self.emb_sorts = emb_sorts
        self.leaves: dict[Term, Any] = {}

    def leaf(self, t: Term) -> Any:
        if t not in self.leaves:
            self.leaves[t] = sympy.Symbol(f"s{len(self.leaves)}")
        return self.leaves[t]

    def visit_label_of(self, t: LabelOf) -> Any:
        if self.emb_sorts.get(t.embedding) not in self.interpreted:
            raise ValueError(t)
        return self.leaf(t)

    def visit_collect(self, t: Term) -> Any:
        return self.leaf(t)

    visit_param = visit_node_var = visit_neighbour = visit_collect

    def visit_const(self, t: Const) -> Any:
        return sympy.nsimplify(t.value)

    def visit_app(self, t: App) -> Any:
        if not t.args:
            return self.leaf(t)
        if t.name in ("+", "-", "*", "/") and len(t.args) in (1, 2):
            args = [self.visit(a) for a in t.args]
            if len(args) == 1:
                return -args[0]
            a, b = args
            return {"+": a + b, "-": a - b, "*": a * b, "/": a / b}[t.name]
        raise ValueError(t)

    def visit_var(self, t: Term) -> Any:
        raise ValueError(t)

    def visit_other(self, t: Term) -> Any:
        raise ValueError(t)


def terms_equal(
    t1: Term,
    t2: Term,
    signature: Signature,
    embeddings: Iterable[Embedding | str],
    *,
    dimension: int = 2,
    params: Mapping[str, str] | None = None,
    laws: Iterable[Any] = (),
    context: Any = None,
    timeout: float = 10.0,
) -> Proved | Distinguished | Unknown:
    """Whether *t1* and *t2* are equal in every map, algebra (with *laws*) and match.

    Parameters
    ----------
    context
        A graph (the L of a scheme): its nodes are distinct darts linked by its arcs.
    """
    t0 = time.perf_counter()
    laws = list(laws)
    embs = [_as_embedding(e) for e in embeddings]
    emb_sorts = {e.name: e.sort for e in embs}
    params = dict(params or {})
    if t1 == t2:
        return Proved(None, time.perf_counter() - t0, "syntactic")
    interp = interpreted_sorts(laws)
    if interp and _sympy_equal(t1, t2, interp, emb_sorts, params):
        return Proved(None, time.perf_counter() - t0, "sympy")
    enc = TermEncoder(signature, interpreted=interp)
    Q = _QuantifiedMap(dimension, embs, enc)
    s = z3.Solver()
    s.set("timeout", int(min(timeout, 2.0) * 1000))
    if context is not None:
        for x in context.nodes:
            Q.dart(str(x))
        if len(Q.nodes) > 1:
            s.add(z3.Distinct(*Q.nodes.values()))
        for _e, a, b, lab in context.arc_items():
            if isinstance(lab, int) and 0 <= lab <= dimension:
                s.add(Q.alpha(lab, Q.dart(str(a))) == Q.dart(str(b)))
    for v in node_variables(t1) | node_variables(t2):
        Q.dart(v)
    e1 = enc.encode(t1, Q, emb_sorts, params)
    e2 = enc.encode(t2, Q, emb_sorts, params)
    for law in laws:
        s.add(law.axioms(enc))
    s.add(Q.axioms)
    s.add(e1 != e2)
    # a distinguishing model on a few darts first (quantifier instantiation seldom
    # builds models of the G-map axioms), then the unbounded proof attempt
    k = 2 * max(1, len(Q.nodes)) + 2
    fin = [z3.Const(f"fin_{u}", Q.sort) for u in range(k)]
    d = z3.Const("d", Q.sort)
    s.push()
    s.add(z3.ForAll([d], z3.Or([d == c for c in fin])))
    s.set("timeout", int(min(timeout, 2.0) * 1000))
    r = s.check()
    if r != z3.sat:
        s.pop()
        s.set("timeout", int(max(0.5, timeout - (time.perf_counter() - t0)) * 1000))
        r = s.check()
        if r == z3.unsat:
            return Proved(None, time.perf_counter() - t0, "unbounded")
    if r == z3.sat:
        m = s.model()
        return Distinguished(
            t1,
            t2,
            str(m.eval(e1, model_completion=True)),
            str(m.eval(e2, model_completion=True)),
            time.perf_counter() - t0,
            str(m)[:2000],
        )
    return Unknown(f"solver: {s.reason_unknown()}", time.perf_counter() - t0)


def semantic_consistency_violations(
    scheme: Any, laws: Iterable[Any] = (), *, timeout: float = 10.0
) -> list[Violation]:
    """Thm 2/Thm 4's embedding-consistency condition on *scheme*, read semantically:
    two labelled nodes of one ⟨o⟩-orbit of L, K or R must carry terms equal under
    *laws* for every map and match (:func:`terms_equal`).  Empty when it holds."""
    from ..schemes.scheme import complete_scheme

    laws = list(laws)
    sc = complete_scheme(scheme, scheme.embeddings)
    out: list[Violation] = []
    for side, G in (("L", sc.L), ("K", sc.K), ("R", sc.R)):
        for emb in sc.embeddings:
            for cls in orbit_classes(G, emb.orbit):
                xs = [x for x in G.nodes if x in cls]
                terms = [(x, (G.node_label(x) or {}).get(emb.name)) for x in xs]
                terms = [(x, t) for x, t in terms if t is not None]
                if len(terms) < 2:
                    continue
                x0, t0 = terms[0]
                for x, t in terms[1:]:
                    if t == t0:
                        continue
                    r = terms_equal(
                        t0,
                        t,
                        sc.algebra.signature,
                        sc.embeddings,
                        dimension=sc.dimension,
                        params=sc.params,
                        laws=laws,
                        context=sc.L,
                        timeout=timeout,
                    )
                    if r.proved:
                        continue
                    why = str(r) if not isinstance(r, Unknown) else f"undecided: {r.reason}"
                    out.append(
                        Violation(
                            "Thm 2 embedding consistency (semantic)",
                            f"in {side}, {x0} and {x} are in one {emb.orbit}-orbit with the "
                            f"{emb.name} terms {t0} and {t}, which are not equal under the "
                            f"laws ({why})",
                            (x0, x),
                            clause=emb.name,
                            details=(("side", side), ("terms", (t0, t))),
                        )
                    )
    return out

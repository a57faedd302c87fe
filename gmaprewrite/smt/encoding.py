"""The bounded encoding of an n-G-map on N darts (hybrid Bool matrix + pointers).

Measured on this machine (``benchmarks/bench_smt.py``; ``../shared/notes/z3-encodings.md``)
the fastest representation is the *hybrid* one:

- one Bool ``E[i][u][v]`` per unordered pair {u, v} and dimension i, shared by (u, v)
  and (v, u): the graph is symmetric by construction, and ``E[i][u][u]`` is the border
  i-loop of u;
- ``PbEq(E[i][u][·], 1)``: every dart has exactly one i-arc (Def 4 adjacent arcs);
- a bit-vector *pointer* ``P[i][u]`` with ``E[i][u][v] == (P[i][u] == v)``: αi as a
  value, so that compositions are cheap; αi is then an involution;
- for 0 ≤ i, i + 2 ≤ j ≤ n a pointer ``Q[i,j][u]`` with ``E[j][u][v] → Q == P[i][v]`` and
  ``E[i][u][v] → Q == P[j][v]``: αi αj = αj αi, i.e. the ijij cycle of Def 4 (for
  involutions (αi αj)² = id iff they commute).

Darts are numbered 0..N−1.  A rule's match is *fixed* to the first |L| darts (darts are
anonymous, so this loses no generality and needs no match variables).  **Monotone
bound**: padding a G-map with isolated darts (every αi a loop) keeps a G-map and does
not touch the match, so ``unsat`` at N covers every size ≤ N, and the minimisation of a
counterexample is a search over assumptions "darts ≥ k are isolated" in one solver.

Embeddings π: ⟨o⟩ → τ label every dart with a constant of the *uninterpreted* sort τ
(:class:`Values`), constant along the i-arcs, i ∈ o (Def 5): a verdict then holds for
every data type.  The collect ``π⟨o′⟩(v)`` of a term is abstracted as a value of the
uninterpreted sort τ• constant along the o′-arcs (see :mod:`gmaprewrite.smt.terms`).

Examples
--------
>>> import z3
>>> M = BoundedGMap(6, 2)
>>> s = z3.Solver(); s.add(M.axioms())
>>> s.add([z3.Not(M.E(0, u, u)) for u in range(6)])     # no 0-border
>>> s.check()
sat
>>> G = M.decode(s.model())
>>> from gmaprewrite.gmap import is_gmap
>>> is_gmap(G, 2)
True
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Sequence
from functools import lru_cache
from typing import Any

import z3

from ..category.graph import Graph
from ..gmap.topological import gmap_graph
from .limits import check_clock

__all__ = ["BoundedGMap", "Values", "bv_width", "select"]


def bv_width(size: int) -> int:
    """Bits for dart numbers below *size* (with one spare value)."""
    return max(4, (size + 1).bit_length())


@lru_cache(maxsize=65536)
def bv(k: int, width: int) -> z3.BitVecNumRef:
    """The (cached) bit-vector constant k."""
    return z3.BitVecVal(k, width)


def select(values: Sequence[z3.ExprRef], index: z3.ExprRef, default: z3.ExprRef | None = None):
    """``values[index]`` for a symbolic bit-vector *index* (an If chain).

    Out-of-range indices give *default* (or the last value)."""
    n = len(values)
    if n == 0:
        if default is None:
            raise ValueError("select from an empty sequence")
        return default
    out = values[n - 1] if default is None else default
    start = n - 2 if default is None else n - 1
    w = index.size()
    for k in range(start, -1, -1):
        out = z3.If(index == bv(k, w), values[k], out)
    return out


# -- connectives over z3 formulas and Python bools, folding the constants -------------------------
def _or_raw(a: Any, b: Any) -> Any:
    if a is True or b is True:
        return True
    if a is False:
        return b
    if b is False:
        return a
    return z3.Or(a, b)


def _and_raw(a: Any, b: Any) -> Any:
    if a is False or b is False:
        return False
    if a is True:
        return b
    if b is True:
        return a
    return z3.And(a, b)


def _not_raw(a: Any) -> Any:
    if a is True:
        return False
    if a is False:
        return True
    return z3.Not(a)


def _xor_raw(a: Any, b: Any) -> Any:
    if isinstance(a, bool) and isinstance(b, bool):
        return a != b
    if a is False:
        return b
    if b is False:
        return a
    if a is True:
        return z3.Not(b)
    if b is True:
        return z3.Not(a)
    return z3.Xor(a, b)


def _disj_raw(xs: list[Any]) -> Any:
    if any(x is True for x in xs):
        return True
    xs = [x for x in xs if x is not False]
    if not xs:
        return False
    return z3.Or(xs) if len(xs) > 1 else xs[0]


def _axioms_cached(N: int, n: int, width: int) -> tuple[tuple, dict, dict, dict]:
    """The axioms of N darts, cached for the small sizes used again and again
    (N ≤ 128: a few MB each; larger sets are rebuilt — tens of millions of terms)."""
    if N > 128:
        return _axioms(N, n, width)
    return _axioms_small(N, n, width)


@lru_cache(maxsize=12)
def _axioms_small(N: int, n: int, width: int) -> tuple[tuple, dict, dict, dict]:
    return _axioms(N, n, width)


# -- raw constructors: the axioms are tens of thousands of terms, and z3's Python
# operators coerce and sort-check each argument (two thirds of the building time)
def _raw_eq(a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef:
    ctx = a.ctx
    return z3.BoolRef(z3.Z3_mk_eq(ctx.ref(), a.as_ast(), b.as_ast()), ctx)


def _raw_implies(a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef:
    ctx = a.ctx
    return z3.BoolRef(z3.Z3_mk_implies(ctx.ref(), a.as_ast(), b.as_ast()), ctx)


def _raw_and(xs: list[z3.BoolRef]) -> z3.BoolRef:
    ctx = xs[0].ctx
    arr = (z3.Ast * len(xs))(*(x.as_ast() for x in xs))
    return z3.BoolRef(z3.Z3_mk_and(ctx.ref(), len(xs), arr), ctx)


def _raw_or(xs: list[z3.BoolRef]) -> z3.BoolRef:
    ctx = xs[0].ctx
    arr = (z3.Ast * len(xs))(*(x.as_ast() for x in xs))
    return z3.BoolRef(z3.Z3_mk_or(ctx.ref(), len(xs), arr), ctx)


def _raw_ult(a: z3.ExprRef, b: z3.ExprRef) -> z3.BoolRef:
    ctx = a.ctx
    return z3.BoolRef(z3.Z3_mk_bvult(ctx.ref(), a.as_ast(), b.as_ast()), ctx)


def _raw_exactly_one(xs: list[z3.BoolRef]) -> z3.BoolRef:
    import ctypes

    ctx = xs[0].ctx
    arr = (z3.Ast * len(xs))(*(x.as_ast() for x in xs))
    ones = (ctypes.c_int * len(xs))(*([1] * len(xs)))
    return z3.BoolRef(z3.Z3_mk_pbeq(ctx.ref(), len(xs), arr, ones, 1), ctx)


def _axioms(N: int, n: int, width: int) -> tuple[tuple, dict, dict, dict]:
    E: dict[tuple[int, int, int], z3.BoolRef] = {}
    P: dict[tuple[int, int], z3.BitVecRef] = {}
    Q: dict[tuple[int, int, int], z3.BitVecRef] = {}
    out: list[z3.BoolRef] = []
    for i in range(n + 1):
        for u in range(N):
            check_clock()
            for v in range(u, N):
                b = z3.Bool(f"E{i}_{u}_{v}")
                E[i, u, v] = b
                E[i, v, u] = b
        for u in range(N):
            check_clock()
            p = z3.BitVec(f"P{i}_{u}", width)
            P[i, u] = p
            row = [E[i, u, v] for v in range(N)]
            out.append(_raw_exactly_one(row))
            for v in range(N):
                out.append(_raw_eq(row[v], _raw_eq(p, bv(v, width))))
    for i in range(n + 1):
        for j in range(i + 2, n + 1):
            for u in range(N):
                check_clock()
                q = z3.BitVec(f"Q{i}{j}_{u}", width)
                Q[i, j, u] = q
                for v in range(N):
                    out.append(_raw_implies(E[j, u, v], _raw_eq(q, P[i, v])))
                    out.append(_raw_implies(E[i, u, v], _raw_eq(q, P[j, v])))
    return (_raw_and(out),), E, P, Q


class BoundedGMap:
    """An n-G-map on N darts as Z3 variables (see the module docstring).

    Parameters
    ----------
    N
        Number of darts of G (numbered 0..N−1).
    n
        Dimension.
    extra
        Further dart numbers (N..N+extra−1) the caller needs as values (the darts a
        rule adds to H); they only widen the bit-vectors.
    """

    def __init__(self, N: int, n: int, extra: int = 0) -> None:
        self.N = N
        self.n = n
        self.width = bv_width(N + extra)
        self._axioms, self._E, self._P, self._Q = _axioms_cached(N, n, self.width)

    # -- variables ---------------------------------------------------------------------------
    def axioms(self) -> list[z3.BoolRef]:
        """Def 4 on N darts (symmetry by construction, adjacent arcs, cycles), as one
        cached conjunction (adding tens of thousands of assertions one by one costs
        more in Python than solving)."""
        return list(self._axioms)

    def E(self, i: int, u: int, v: int) -> z3.BoolRef:
        """The Bool "u and v are i-linked" (a loop when u = v)."""
        return self._E[i, u, v]

    def P(self, i: int, u: int) -> z3.BitVecRef:
        """The pointer αi(u) for a dart number u < N."""
        return self._P[i, u]

    def val(self, k: int) -> z3.BitVecNumRef:
        """The bit-vector constant of dart number k."""
        return bv(k, self.width)

    def Q(self, i: int, j: int, u: int) -> z3.BitVecRef:
        """The pointer αi αj(u) = αj αi(u) for i + 2 ≤ j and u < N."""
        return self._Q[i, j, u]

    def number(self, e: z3.ExprRef) -> int | None:
        """The dart number of a constant expression, ``None`` when symbolic."""
        return e.as_long() if z3.is_bv_value(e) else None

    def alpha(self, i: int, d: int | z3.ExprRef) -> z3.ExprRef:
        """αi(d) for a dart number or a symbolic dart (If chain over the N pointers)."""
        if isinstance(d, int):
            return self._P[i, d]
        return select([self._P[i, k] for k in range(self.N)], d)

    def isolated(self, u: int) -> z3.BoolRef:
        """Dart u is isolated: every αi is a loop."""
        return z3.And([self._E[i, u, u] for i in range(self.n + 1)])

    # -- decoding --------------------------------------------------------------------------
    def alpha_table(self, model: z3.ModelRef) -> dict[int, dict[int, int]]:
        """``{i: {u: αi(u)}}`` from a model."""
        out: dict[int, dict[int, int]] = {}
        for i in range(self.n + 1):
            row = {}
            for u in range(self.N):
                row[u] = model.eval(self._P[i, u], model_completion=True).as_long()
            out[i] = row
        return out

    def decode(
        self,
        model: z3.ModelRef,
        *,
        keep: Iterable[int] = (),
        names: Callable[[int], Hashable] | None = None,
        labels: Callable[[int], Any] | None = None,
        drop_isolated: bool = True,
    ) -> Graph:
        """The literal G-map of a model: darts ``names(u)`` (default u), isolated darts
        dropped unless listed in *keep*, node labels ``labels(u)``."""
        table = self.alpha_table(model)
        return graph_from_alpha(
            self.n,
            self.N,
            table,
            keep=keep,
            names=names,
            labels=labels,
            drop_isolated=drop_isolated,
        )


def graph_from_alpha(
    n: int,
    N: int,
    table: dict[int, dict[int, int]],
    *,
    keep: Iterable[int] = (),
    names: Callable[[int], Hashable] | None = None,
    labels: Callable[[int], Any] | None = None,
    drop_isolated: bool = True,
) -> Graph:
    """A literal n-G-map (via :func:`gmaprewrite.gmap.topological.gmap_graph`) from an
    α table on darts 0..N−1."""
    keep = set(keep)
    name = names or (lambda u: u)
    darts = [
        u
        for u in range(N)
        if u in keep or not drop_isolated or any(table[i][u] != u for i in range(n + 1))
    ]
    alpha: dict[int, list[tuple[Hashable, Hashable]]] = {}
    for i in range(n + 1):
        pairs = []
        for u in darts:
            v = table[i][u]
            if u <= v:
                pairs.append((name(u), name(v)))
        alpha[i] = pairs
    lab: dict[str, dict[Hashable, Any]] | None = None
    G = gmap_graph(n, [name(u) for u in darts], alpha, check=False)
    if labels is not None:
        lab = {name(u): labels(u) for u in darts}
        G = G.with_node_labels(lab)
    return G


class Values:
    """Uninterpreted sorts for the data types of embeddings and their multisets.

    ``sort("point2D")`` is an uninterpreted Z3 sort; ``sort("point2D•")`` the sort of its
    collects.  Sorts are cached by name (Z3 sorts are global to the context).
    """

    def __init__(self) -> None:
        self._sorts: dict[str, z3.SortRef] = {}

    def sort(self, name: str) -> z3.SortRef:
        key = str(name)
        if key not in self._sorts:
            safe = key.replace("•", "_ms")
            self._sorts[key] = z3.DeclareSort(f"T_{safe}")
        return self._sorts[key]

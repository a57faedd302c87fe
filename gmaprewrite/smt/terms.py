"""Node terms (Def 7) as Z3 terms over uninterpreted data types.

Every sort τ of the user signature is an uninterpreted Z3 sort, τ• another one; every
function *profile* (``- : point2D × vector2D → point2D``) is an uninterpreted function
symbol, so that a verdict holds for **every** algebra of the signature (and, with
:mod:`gmaprewrite.smt.laws`, for every algebra satisfying the declared laws).  Rule
parameters ``$v`` and literals are constants.  The node part is given by an
*environment* (:class:`MapEnv`): darts, ``.αi``, ``.π`` and the collects of the G-map
being transformed.

**Collect abstraction.**  ``π⟨o′⟩(v)`` is encoded as ``C(v)``, a value of the
uninterpreted sort τ• that is constant along the o′-arcs of G (it depends only on the
orbit), and nothing else.  Every real map, with the real multisets represented by
distinct values, is a model of the abstraction: the abstraction *over-approximates*
the behaviours, so ``unsat`` (a proof) is sound; a model may be spurious (two orbits
carrying equal multisets given different values) — the replay of every counterexample
catches that, and the search then adds the missing equality and tries again.

Examples
--------
>>> from gmaprewrite.data import PAPER_ALGEBRA
>>> from gmaprewrite.schemes import parse_term
>>> enc = TermEncoder(PAPER_ALGEBRA.signature)
>>> class Env:
...     def dart(self, name): return name
...     def label(self, d, emb, sort): return z3.Const(f"{d}.{emb}", enc.sort(sort))
>>> t = enc.encode(parse_term("mix(e.col, g.col)"), Env(), {"col": "color"})
>>> t
mix__color_color(e.col, g.col)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import z3

from ..data.signature import FunctionSymbol, MultisetSort, Signature, Sort, as_sort
from ..data.terms import App, Const, Term, TermVisitor, Var
from ..errors import SolverError
from ..schemes.terms import MAP_CASES, Collect, LabelOf, Neighbour, NodeVar, Param
from .encoding import Values

__all__ = ["MapEnv", "TermEncoder", "sort_name"]


def sort_name(s: Sort) -> str:
    """``"point2D"`` or ``"point2D•"``."""
    return str(s)


def _safe(name: str) -> str:
    table = {"+": "plus", "-": "minus", "*": "times", "/": "div"}
    return table.get(name, name)


class MapEnv(Protocol):
    """What term encoding needs from the map: darts and their labels/neighbours."""

    def dart(self, name: str) -> Any: ...

    def label(self, d: Any, embedding: str, sort: str) -> z3.ExprRef: ...


class TermEncoder:
    """Translate node terms into Z3 over one signature (caches sorts and symbols).

    Parameters
    ----------
    signature
        The user signature Ω_π.
    values
        The uninterpreted sorts (shared with the map encoding).
    interpreted
        Sort names read as Z3 reals with ``+ - * /`` interpreted (see
        :func:`gmaprewrite.smt.laws.arithmetic`); empty by default.
    """

    def __init__(
        self,
        signature: Signature,
        values: Values | None = None,
        interpreted: frozenset[str] = frozenset(),
    ) -> None:
        self.signature = signature
        self.values = values or Values()
        self.interpreted = frozenset(interpreted)
        self.functions: dict[FunctionSymbol, z3.FuncDeclRef] = {}
        self.params: dict[str, z3.ExprRef] = {}
        self.literals: dict[tuple[str, Any], z3.ExprRef] = {}

    # -- sorts and symbols --------------------------------------------------------------------
    def sort(self, s: Sort | str) -> z3.SortRef:
        s = as_sort(s)
        if isinstance(s, str) and s in self.interpreted:
            return z3.RealSort()
        return self.values.sort(sort_name(s))

    def function(self, sym: FunctionSymbol) -> z3.FuncDeclRef:
        if sym not in self.functions:
            args = "_".join(sort_name(s).replace("•", "ms") for s in sym.arg_sorts)
            name = f"{_safe(sym.name)}__{args}" if args else _safe(sym.name)
            self.functions[sym] = z3.Function(
                name, *[self.sort(s) for s in sym.arg_sorts], self.sort(sym.result_sort)
            )
        return self.functions[sym]

    def apply(self, sym: FunctionSymbol, args: list[z3.ExprRef]) -> z3.ExprRef:
        res = sym.result_sort
        if (
            isinstance(res, str)
            and res in self.interpreted
            and all(isinstance(s, str) and s in self.interpreted for s in sym.arg_sorts)
        ):
            if sym.name == "+" and len(args) == 2:
                return args[0] + args[1]
            if sym.name == "-" and len(args) == 2:
                return args[0] - args[1]
            if sym.name == "-" and len(args) == 1:
                return -args[0]
            if sym.name == "*" and len(args) == 2:
                return args[0] * args[1]
            if sym.name == "/" and len(args) == 2:
                return args[0] / args[1]
        f = self.function(sym)
        return f(*args) if args else f()

    def param(self, name: str, sort: Sort) -> z3.ExprRef:
        if name not in self.params:
            self.params[name] = z3.Const(f"param_{name}", self.sort(sort))
        return self.params[name]

    def literal(self, value: Any, sort: Sort) -> z3.ExprRef:
        key = (sort_name(sort), value)
        if key not in self.literals:
            if isinstance(sort, str) and sort in self.interpreted:
                self.literals[key] = z3.RealVal(str(value))
            else:
                self.literals[key] = z3.Const(
                    f"lit_{sort_name(sort)}_{len(self.literals)}", self.sort(sort)
                )
        return self.literals[key]

    # -- terms ------------------------------------------------------------------------------
    def sort_of(self, t: Term, emb_sorts: Mapping[str, str], params: Mapping[str, str]) -> Sort:
        return _Sorts(self, emb_sorts, params).visit(t)

    def symbol(self, t: App, emb_sorts: Mapping[str, str], params: Mapping[str, str]):
        return _Sorts(self, emb_sorts, params).symbol(t)

    def encode(
        self,
        t: Term,
        env: Any,
        emb_sorts: Mapping[str, str],
        params: Mapping[str, str] | None = None,
        variables: Mapping[str, z3.ExprRef] | None = None,
    ) -> z3.ExprRef:
        """The Z3 term of *t* in the map environment *env*.

        *env* provides ``dart(name)`` (the dart of a node variable), ``alpha(i, d)``
        (its i-neighbour), ``label(d, embedding, sort)`` and
        ``collect(d, embedding, orbit, sort)``.
        """
        return _Encode(self, env, emb_sorts, params or {}, variables).visit(t)


class _Sorts(TermVisitor):
    """The sort of a value term (embeddings' and parameters' sorts as given)."""

    cases = MAP_CASES

    def __init__(
        self, enc: TermEncoder, emb_sorts: Mapping[str, str], params: Mapping[str, str]
    ) -> None:
        self.enc = enc
        self.emb_sorts = emb_sorts
        self.params = params

    def symbol(self, t: App) -> FunctionSymbol:
        return self.enc.signature.lookup(t.name, [self.visit(a) for a in t.args])

    def visit_label_of(self, t: LabelOf) -> Sort:
        return as_sort(self.emb_sorts[t.embedding])

    def visit_collect(self, t: Collect) -> Sort:
        return MultisetSort(self.emb_sorts[t.embedding])

    def visit_param(self, t: Param) -> Sort:
        return as_sort(self.params.get(t.name, t.sort))

    def visit_const(self, t: Const) -> Sort:
        return as_sort(t.sort)

    def visit_var(self, t: Var) -> Sort:
        return as_sort(t.sort)

    def visit_app(self, t: App) -> Sort:
        return self.symbol(t).result_sort

    def visit_node_var(self, t: Term) -> Sort:
        raise SolverError(f"{t} is not a data term")

    visit_neighbour = visit_other = visit_node_var


class _Dart(TermVisitor):
    """The dart of a node term in the environment."""

    cases = frozenset({"node_var", "neighbour"})

    def __init__(self, env: Any) -> None:
        self.env = env

    def visit_node_var(self, n: NodeVar) -> Any:
        return self.env.dart(n.name)

    def visit_neighbour(self, n: Neighbour) -> Any:
        return self.env.alpha(n.i, self.visit(n.node))

    def visit_other(self, n: Term) -> Any:
        raise SolverError(f"{n} is not a node term")


class _Encode(TermVisitor):
    """The Z3 term of a value term (:meth:`TermEncoder.encode`)."""

    cases = MAP_CASES

    def __init__(
        self,
        enc: TermEncoder,
        env: Any,
        emb_sorts: Mapping[str, str],
        params: Mapping[str, str],
        variables: Mapping[str, z3.ExprRef] | None,
    ) -> None:
        self.enc = enc
        self.env = env
        self.emb_sorts = emb_sorts
        self.sorts = _Sorts(enc, emb_sorts, params)
        self.variables = variables
        self.node = _Dart(env).visit

    def visit_label_of(self, x: LabelOf) -> z3.ExprRef:
        return self.env.label(self.node(x.node), x.embedding, self.emb_sorts[x.embedding])

    def visit_collect(self, x: Collect) -> z3.ExprRef:
        return self.env.collect(
            self.node(x.node),
            x.embedding,
            x.orbit,
            sort_name(MultisetSort(self.emb_sorts[x.embedding])),
        )

    def visit_param(self, x: Param) -> z3.ExprRef:
        return self.enc.param(x.name, self.sorts.visit(x))

    def visit_const(self, x: Const) -> z3.ExprRef:
        return self.enc.literal(x.value, as_sort(x.sort))

    def visit_var(self, x: Var) -> z3.ExprRef:
        if self.variables and x.name in self.variables:
            return self.variables[x.name]
        return z3.Const(f"var_{x.name}", self.enc.sort(x.sort))

    def visit_app(self, x: App) -> z3.ExprRef:
        sym = self.sorts.symbol(x)
        return self.enc.apply(sym, [self.visit(a) for a in x.args])

    def visit_node_var(self, x: Term) -> z3.ExprRef:
        # a node term is a dart, not a value (it is read through .π or a collect)
        raise SolverError(f"cannot encode {type(x).__name__} {x}")

    visit_neighbour = visit_other = visit_node_var

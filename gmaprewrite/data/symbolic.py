"""Deciding the equality of arithmetic terms with sympy (SPEC §5, §8 remark on Thm 4).

The syntactic embedding-consistency check of Theorem 4 compares *terms*; the paper
notes that terms equal in the algebra could relax it.  :func:`terms_equal_symbolically`
decides that equality for the arithmetic fragment: ``+ - * /`` (and unary ``-``) are
read as the operations of a field / vector space over the reals (as in the paper's
algebra: reals, vectors, points in coordinates), numbers as exact rationals.  Every
other subterm is opaque:

- variables (:class:`~gmaprewrite.data.terms.Var`, and the rule parameters of
  ``schemes``) are *free* symbols, ranging over all values;
- other function applications ``f(t1, …)`` are uninterpreted functions, applied to
  the (normalised) arguments, so ``f(x + y)`` and ``f(y + x)`` are equal;
- named constants, non-numeric constants and node terms (``a.pos``, ``pos⟨0 1⟩(a)``)
  are opaque symbols that are *not* free: ``a.pos`` and ``a.α1.pos`` may denote the
  same value (one vertex orbit), so the function never says they differ.

The answer is ``True`` when the difference normalises to 0 (sound: equal wherever both
are defined), ``False`` when the difference is a non-zero rational function of free
symbols only (sound: some values of the variables tell them apart), ``None`` otherwise
(cannot decide), including when a division by the constant 0 appears.

Examples
--------
>>> from gmaprewrite.data.terms import App, Const, Var
>>> x, y = Var("x", "real"), Var("y", "real")
>>> def add(a, b): return App("+", (a, b))
>>> def mul(a, b): return App("*", (a, b))
>>> one, two = Const(1, "real"), Const(2, "real")
>>> terms_equal_symbolically(add(x, y), add(y, x))
True
>>> terms_equal_symbolically(mul(add(x, one), two), add(mul(two, x), two))
True
>>> terms_equal_symbolically(add(x, one), add(x, two))
False
>>> terms_equal_symbolically(App("mix", (x, y)), App("mix", (y, x)))  # mix may commute
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

from ..errors import GmapRewriteError
from .signature import INFIX_OPERATORS, Signature, Sort
from .terms import DATA_CASES, App, Const, Term, TermVisitor, sort_of

__all__ = ["DEFAULT_NUMERIC_SORTS", "terms_equal_symbolically", "to_sympy"]


class _LazySympy:
    """sympy, imported on first use (it takes most of the package's import time, and
    only symbolic term equality needs it)."""

    def __getattr__(self, name: str) -> Any:
        import sympy as module

        globals()["sympy"] = module
        return getattr(module, name)


sympy: Any = _LazySympy()

#: Sorts on which ``+ - * /`` are read as field / vector-space operations by default.
DEFAULT_NUMERIC_SORTS: frozenset[str] = frozenset(
    {"real", "int", "rational", "point2D", "vector2D", "point3D", "vector3D"}
)

_OP_NAMES = {"+": "add", "-": "sub", "*": "mul", "/": "div"}


class _Context(TermVisitor):
    cases = DATA_CASES

    def __init__(self, sorts: Callable[[Term], Sort] | None, numeric: frozenset[str]):
        self.sorts = sorts
        self.numeric = numeric
        self.atoms: dict[Term, sympy.Symbol] = {}
        self.free: set[sympy.Symbol] = set()
        self.functions: dict[str, Any] = {}

    def atom(self, t: Term) -> sympy.Symbol:
        sym = self.atoms.get(t)
        if sym is None:
            sym = sympy.Symbol(f"_t{len(self.atoms)}")
            self.atoms[t] = sym
            if t._is_variable():
                self.free.add(sym)
        return sym

    def function(self, name: str) -> Any:
        f = self.functions.get(name)
        if f is None:
            f = sympy.Function("_f_" + _OP_NAMES.get(name, name))
            self.functions[name] = f
        return f

    def interpreted(self, t: App) -> bool:
        if t.name not in INFIX_OPERATORS:
            return False
        if self.sorts is None:
            return True
        try:
            return str(self.sorts(t)) in self.numeric
        except GmapRewriteError:
            return False

    def convert(self, t: Term) -> Any:
        return self.visit(t)

    def visit_var(self, t: Term) -> Any:
        return self.atom(t)

    def visit_other(self, t: Term) -> Any:  # node terms, parameters, gathers: opaque
        return self.atom(t)

    def visit_const(self, t: Const) -> Any:
        v = t.value
        if isinstance(v, bool):
            return self.atom(t)
        if isinstance(v, int):
            return sympy.Integer(v)
        if isinstance(v, Fraction):
            return sympy.Rational(v.numerator, v.denominator)
        if isinstance(v, float):
            return sympy.Rational(v) if v == v and abs(v) != float("inf") else self.atom(t)
        return self.atom(t)

    def visit_app(self, t: App) -> Any:
        if not t.args:
            return self.atom(t)
        args = [self.convert(a) for a in t.args]
        if self.interpreted(t):
            if len(args) == 1:
                return -args[0]
            a, b = args
            if t.name == "+":
                return a + b
            if t.name == "-":
                return a - b
            if t.name == "*":
                return a * b
            return a / b
        return self.function(t.name)(*args)


def to_sympy(
    term: Term,
    *,
    signature: Signature | None = None,
    sorts: Callable[[Term], Sort] | None = None,
    numeric_sorts: frozenset[str] = DEFAULT_NUMERIC_SORTS,
) -> tuple[Any, dict[Term, Any]]:
    """The sympy expression of *term* and the map from opaque subterms to their symbols.

    Examples
    --------
    >>> from gmaprewrite.data.terms import App, Var
    >>> e, atoms = to_sympy(App("-", (Var("x", "real"), Var("x", "real"))))
    >>> e, list(atoms)
    (0, [Var(name='x', sort='real')])
    """
    ctx = _context(signature, sorts, numeric_sorts)
    return ctx.convert(term), dict(ctx.atoms)


def _context(
    signature: Signature | None,
    sorts: Callable[[Term], Sort] | None,
    numeric_sorts: frozenset[str],
) -> _Context:
    if sorts is None and signature is not None:
        sig = signature

        def sorts(t: Term) -> Sort:
            return sort_of(t, sig)

    return _Context(sorts, frozenset(numeric_sorts))


def terms_equal_symbolically(
    t1: Term,
    t2: Term,
    *,
    signature: Signature | None = None,
    sorts: Callable[[Term], Sort] | None = None,
    numeric_sorts: frozenset[str] = DEFAULT_NUMERIC_SORTS,
) -> bool | None:
    """Whether *t1* and *t2* denote the same value for every assignment (see module doc).

    Parameters
    ----------
    t1, t2
        Terms (data terms or node terms).
    signature, sorts
        When given (``sorts`` as a function from a subterm to its sort, or a
        ``signature`` for data terms), ``+ - * /`` are interpreted only on the
        *numeric_sorts*; other uses are uninterpreted.  Without either, every
        ``+ - * /`` is interpreted (right for the paper's algebra).
    numeric_sorts
        The sort names on which the operators are the field / vector-space ones.

    Returns
    -------
    bool or None
        ``True`` (equal), ``False`` (different for some values of the free variables),
        ``None`` (cannot decide).

    Examples
    --------
    >>> from gmaprewrite.data.terms import App, Var
    >>> p, q = Var("p", "point2D"), Var("q", "point2D")
    >>> terms_equal_symbolically(App("center", (p, q)), App("center", (q, p))) is None
    True
    >>> terms_equal_symbolically(App("+", (p, App("-", (q, p)))), q)
    True
    """
    if t1 == t2:
        return True
    ctx = _context(signature, sorts, numeric_sorts)
    try:
        e1, e2 = ctx.convert(t1), ctx.convert(t2)
        diff = sympy.cancel(sympy.together(e1 - e2))
    except (ZeroDivisionError, TypeError, ValueError, sympy.SympifyError):
        return None
    if diff.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return None
    if diff == 0:
        return True
    if diff.atoms(sympy.Function):
        return None
    if diff.free_symbols <= ctx.free:
        return False
    return None

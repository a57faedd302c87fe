"""Ω-algebras and the evaluation of terms (paper §3.4).

"An Ω-algebra A consists of an S-indexed family of nonempty sets A_s and for each
f : s1 × … × sm → s(m+1) in F, of a function f_A : A_s1 × … × A_sm → A_s(m+1), where
for s• ∈ S•, A_s• = {⟦a1, …, ap⟧ | 0 ≤ p, a_k ∈ A_s}" (§3.4).

"For σ an S-indexed family of assignments σ_s : X_s → A_s, the evaluation σ̄ of a term
t : s is defined as: σ̄(x) = σ_s(x) for variables; σ̄(f(t1, …, tm)) = f_A(σ̄(t1), …,
σ̄(tm))" (§3.4) — :meth:`Algebra.evaluate` is literally that homomorphic extension.

Carriers are given per sort as a Python type (``Point``), a tuple of types, or a
predicate ``value -> bool``; the carrier of s• is derived: the :class:`Multiset` values
whose elements all lie in A_s.  Implementations are plain callables, given per
function *name* (one callable serving every profile of an overloaded name) or per
:class:`FunctionSymbol` (one callable per profile).  A constant (0-ary symbol) may be
given as its value directly.

Examples
--------
>>> from gmaprewrite.data.signature import Signature
>>> from gmaprewrite.data.terms import App, Const, Var
>>> sig = Signature(["int"], ["+ : int × int → int", "zero : → int"])
>>> alg = Algebra(sig, {"int": int}, {"+": lambda a, b: a + b, "zero": 0})
>>> x = Var("x", "int")
>>> alg.evaluate(App("+", (x, App("+", (Const(2, "int"), App("zero"))))), {"x": 40})
42
>>> alg.evaluate(x, {})
Traceback (most recent call last):
...
gmaprewrite.errors.EvaluationError: variable x : int has no value in the assignment; give it one, e.g. {'x': ...}
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ..errors import DataError, EvaluationError, GmapRewriteError
from .multiset import Multiset
from .signature import FunctionSymbol, MultisetSort, Signature, Sort, as_sort
from .terms import DATA_CASES, App, Const, Term, TermVisitor, Var

__all__ = ["Algebra", "Carrier", "rows_kernel", "with_rows_kernel"]

Carrier = type | tuple[type, ...] | Callable[[Any], bool]


def with_rows_kernel(
    kernel: Callable[..., Any],
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Attach *kernel*, the float specialisation of an implementation, to it.

    A *rows kernel* computes an implementation on its values' float rows — a ``float``
    for a number, a tuple of floats for a point, vector or colour, a list of rows in
    the multiset's canonical (sorted) order for a multiset — with the *same
    floating-point operations in the same order*, so that its result is the rows of
    the implementation's result bit for bit whenever the arguments' coordinates are
    floats; where the implementation raises, the kernel raises (an ``ArithmeticError``,
    ``ValueError`` or :class:`~gmaprewrite.errors.GmapRewriteError`).  The fast paths
    (the engine's compiled terms, which also run the orbit rules' shape plans) use the kernel of
    :meth:`Algebra.rows_kernel`; the definition stays the implementation, the kernel
    sits beside it and is property-tested equal to it (``tests/data/test_kernels.py``).

    Examples
    --------
    >>> @with_rows_kernel(lambda a, b: a + b)
    ... def plus(a, b):
    ...     return a + b
    >>> rows_kernel(plus)(0.5, 0.25)
    0.75
    """

    def attach(fn: Callable[..., Any]) -> Callable[..., Any]:
        fn.rows_kernel = kernel  # type: ignore[attr-defined]
        return fn

    return attach


def rows_kernel(implementation: Any) -> Callable[..., Any] | None:
    """The rows kernel attached to *implementation* by :func:`with_rows_kernel`, or
    ``None``.

    Examples
    --------
    >>> rows_kernel(len) is None
    True
    """
    return getattr(implementation, "rows_kernel", None)


def _short(value: Any, limit: int = 60) -> str:
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def _carrier_name(c: Carrier) -> str:
    if isinstance(c, type):
        return c.__qualname__
    if isinstance(c, tuple):
        return " | ".join(t.__qualname__ for t in c)
    return getattr(c, "__name__", "a predicate")


class Algebra:
    """An Ω-algebra: carriers per sort and an implementation per function (§3.4).

    Parameters
    ----------
    signature
        The signature Ω = (S, F).
    carriers
        ``{sort name: type | tuple of types | predicate}``, one per sort of S.
    functions
        ``{name or FunctionSymbol: callable}``.  Every profile of the signature needs an
        implementation, by its name or by its exact symbol (the latter wins).  0-ary
        symbols may map to a non-callable value.
    strict
        When true (the default), every argument, variable value and result is checked
        against the carrier of its sort, so that a user function returning a value of
        the wrong type is reported where it happens.

    Raises
    ------
    DataError
        If a sort has no carrier, a carrier names an undeclared sort, an implementation
        names an undeclared function, or a declared profile has no implementation.

    Examples
    --------
    >>> sig = Signature(["real"], ["inv : real → real"])
    >>> alg = Algebra(sig, {"real": (int, float)}, {"inv": lambda x: 1 / x})
    >>> alg.apply("inv", (4,))
    0.25
    >>> alg.apply("inv", (0,))
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.EvaluationError: inv(0) failed: ZeroDivisionError: division by zero (implementation of inv : real → real)
    >>> Algebra(sig, {"real": float}, {})
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DataError: the algebra has no implementation for inv : real → real; add functions={'inv': <callable>}
    """

    __slots__ = ("_by_symbol", "_carriers", "_impl_by_name", "_signature", "strict")

    def __init__(
        self,
        signature: Signature,
        carriers: Mapping[str, Carrier],
        functions: Mapping[str | FunctionSymbol, Any],
        *,
        strict: bool = True,
    ) -> None:
        if not isinstance(signature, Signature):
            raise DataError(f"{signature!r} is not a Signature")
        self._signature = signature
        self.strict = strict
        cars: dict[str, Carrier] = {}
        for s, c in carriers.items():
            ns = as_sort(s)
            if isinstance(ns, MultisetSort):
                raise DataError(
                    f"give the carrier of {ns.base!r}, not of {ns}: multiset carriers are derived"
                )
            if ns not in signature.sorts:
                raise DataError(
                    f"carrier given for {ns!r}, which is not a sort of the signature; "
                    "declare it with Signature.extend(sorts=[...])"
                )
            if not (
                isinstance(c, type)
                or (isinstance(c, tuple) and all(isinstance(t, type) for t in c))
                or callable(c)
            ):
                raise DataError(
                    f"carrier of {ns!r} is {c!r}; give a type, a tuple of types or a predicate"
                )
            cars[ns] = c
        missing = [s for s in signature.sorts if s not in cars]
        if missing:
            raise DataError(
                "the algebra has no carrier for the sort(s) "
                + ", ".join(repr(s) for s in missing)
                + "; give carriers={sort: type or predicate}"
            )
        self._carriers = cars
        by_name: dict[str, Any] = {}
        by_symbol: dict[FunctionSymbol, Any] = {}
        for key, impl in functions.items():
            if isinstance(key, FunctionSymbol):
                if key not in signature.profiles(key.name):
                    raise DataError(
                        f"implementation given for {key}, which is not in the signature"
                    )
                by_symbol[key] = impl
            elif isinstance(key, str):
                if not signature.has_function(key):
                    raise DataError(
                        f"implementation given for {key!r}, which is not a function of the "
                        "signature; declare it or fix the name"
                    )
                by_name[key] = impl
            else:
                raise DataError(f"function key {key!r} is neither a name nor a FunctionSymbol")
        for sym in signature.functions:
            impl = by_symbol.get(sym, by_name.get(sym.name, _MISSING))
            if impl is _MISSING:
                raise DataError(
                    f"the algebra has no implementation for {sym}; add "
                    f"functions={{{sym.name!r}: <callable>}}"
                )
            if not callable(impl) and not sym.is_constant:
                raise DataError(
                    f"the implementation of {sym} is {_short(impl)}, which is not callable"
                )
        self._impl_by_name = by_name
        self._by_symbol = by_symbol

    # -- accessors --------------------------------------------------------------------
    @property
    def signature(self) -> Signature:
        """The signature Ω."""
        return self._signature

    @property
    def carriers(self) -> dict[str, Carrier]:
        """A copy of the carriers, per sort of S."""
        return dict(self._carriers)

    def implementation(self, symbol: FunctionSymbol) -> Any:
        """The callable (or constant value) implementing *symbol*."""
        impl = self._by_symbol.get(symbol, self._impl_by_name.get(symbol.name, _MISSING))
        if impl is _MISSING:
            raise DataError(f"{symbol} is not implemented by this algebra")
        return impl

    def rows_kernel(self, name: str, arg_sorts: Any = None) -> Callable[..., Any] | None:
        """The float specialisation of *name* (:func:`with_rows_kernel`) when every
        profile of *name* — or, given *arg_sorts*, the profile they resolve — is
        implemented by one callable that has one, else ``None`` (a user's own
        implementation, or one that overrides a stock function, has none unless it
        attaches one).

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_ALGEBRA
        >>> PAPER_ALGEBRA.rows_kernel("vec")((0.0, 1.0), (2.0, 3.0))
        (2.0, 2.0)
        >>> PAPER_ALGEBRA.extend(functions={"vec": lambda p, q: q - p}).rows_kernel("vec") is None
        True
        >>> PAPER_ALGEBRA.rows_kernel("+", ("real", "real"))(0.5, 0.25)
        0.75
        """
        if arg_sorts is not None:
            try:
                sym = self._signature.lookup(name, tuple(arg_sorts))
            except GmapRewriteError:
                return None
            return rows_kernel(self.implementation(sym))
        syms = self._signature.profiles(name)
        if not syms:
            return None
        impls = {id(self.implementation(s)): self.implementation(s) for s in syms}
        if len(impls) != 1:
            return None
        return rows_kernel(next(iter(impls.values())))

    def contains(self, sort: Sort | str, value: Any) -> bool:
        """Whether *value* lies in the carrier A_s (multiset carriers derived, §3.4).

        Examples
        --------
        >>> alg = Algebra(Signature(["int"]), {"int": int}, {})
        >>> alg.contains("int", 3), alg.contains("int•", Multiset([1, 1])), alg.contains("int•", [1])
        (True, True, False)
        """
        s = as_sort(sort)
        if isinstance(s, MultisetSort):
            return isinstance(value, Multiset) and all(
                self.contains(s.base, x) for x in value.distinct()
            )
        c = self._carriers.get(s)
        if c is None:
            raise DataError(f"{s!r} is not a sort of this algebra's signature")
        if isinstance(c, (type, tuple)):
            if isinstance(value, bool) and bool not in (c if isinstance(c, tuple) else (c,)):
                return False
            return isinstance(value, c)
        try:
            return bool(c(value))
        except Exception:  # a predicate that cannot judge a foreign value says no
            return False

    def _check(self, sort: Sort, value: Any, what: str) -> None:
        if self.strict and not self.contains(sort, value):
            s = as_sort(sort)
            car = "Multiset" if isinstance(s, MultisetSort) else _carrier_name(self._carriers[s])
            raise EvaluationError(
                f"{what} is {_short(value)}, which is not a value of sort {s} (carrier: {car})"
            )

    # -- application --------------------------------------------------------------------
    def resolve(self, name: str, values: tuple[Any, ...]) -> FunctionSymbol:
        """The profile of *name* whose argument carriers contain *values* (first declared).

        Used when the argument sorts are not known statically.

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point, Vector
        >>> print(PAPER_ALGEBRA.resolve("-", (Point(1, 2), Vector(1, 0))))
        - : point2D × vector2D → point2D
        >>> print(PAPER_ALGEBRA.resolve("-", (Point(1, 2), Point(0, 0))))
        - : point2D × point2D → vector2D
        """
        profiles = self._signature.profiles(name)
        if not profiles:
            raise EvaluationError(f"unknown function {name!r}; declare it in the signature")
        cands = [f for f in profiles if f.arity == len(values)]
        for f in cands:
            if all(self.contains(s, v) for s, v in zip(f.arg_sorts, values)):
                return f
        args = ", ".join(_short(v, 40) for v in values)
        raise EvaluationError(
            f"no profile of {name!r} accepts the values ({args}); profiles: "
            + "; ".join(str(f) for f in profiles)
        )

    def apply(
        self,
        name: str,
        values: tuple[Any, ...] | list[Any],
        arg_sorts: tuple[Sort, ...] | None = None,
    ) -> Any:
        """``f_A(values)``, the profile chosen by *arg_sorts* or by the values' carriers.

        User errors are wrapped in :class:`EvaluationError` naming the function and the
        arguments; a result outside the result carrier is reported (strict mode).

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point, Vector
        >>> PAPER_ALGEBRA.apply("+", (Point(1, 2), Vector(1, 0)))
        Point(2, 2)
        >>> PAPER_ALGEBRA.apply("vec", [Point(0, 0), Point(2, 2)], ("point2D", "point2D"))
        Vector(2, 2)
        """
        vals = tuple(values)
        if arg_sorts is None:
            sym = self.resolve(name, vals)
        else:
            try:
                sym = self._signature.lookup(name, arg_sorts)
            except GmapRewriteError as exc:
                raise EvaluationError(exc.message) from None
            for k, (s, v) in enumerate(zip(sym.arg_sorts, vals)):
                self._check(s, v, f"argument {k + 1} of {name!r}")
        impl = self.implementation(sym)
        if sym.is_constant and not callable(impl):
            result = impl
        else:
            try:
                result = impl(*vals)
            except EvaluationError:
                raise
            except Exception as exc:
                args = ", ".join(_short(v, 40) for v in vals)
                raise EvaluationError(
                    f"{name}({args}) failed: {type(exc).__name__}: {exc} (implementation of {sym})"
                ) from exc
        self._check(sym.result_sort, result, f"the result of {sym}")
        return result

    # -- evaluation (§3.4) ----------------------------------------------------------------
    def evaluate(self, term: Term, assignment: Mapping[Any, Any] | None = None) -> Any:
        """σ̄(term): the homomorphic extension of the assignment σ (§3.4).

        Parameters
        ----------
        term
            A data term (:class:`Var`, :class:`Const`, :class:`App`).
        assignment
            Values of the variables, keyed by :class:`Var` or by variable name.

        Raises
        ------
        TypeCheckError
            If the term is ill-typed (profiles are resolved by the argument sorts).
        EvaluationError
            If a variable has no value, a value lies outside its carrier, or a user
            function fails.

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point
        >>> from gmaprewrite.data.terms import App, Var
        >>> p, q = Var("p", "point2D"), Var("q", "point2D")
        >>> PAPER_ALGEBRA.evaluate(App("center", (p, q)), {p: Point(0, 1), "q": Point(2, 1)})
        Point(1, 1)
        """
        return self._eval(term, assignment or {})[0]

    def _eval(self, t: Term, asg: Mapping[Any, Any]) -> tuple[Any, Sort]:
        return _Evaluate(self, asg).visit(t)

    # -- building -----------------------------------------------------------------------
    def extend(
        self,
        *,
        sorts: Mapping[str, Carrier] | None = None,
        functions: Mapping[str | FunctionSymbol, Any] | None = None,
        symbols: list[FunctionSymbol | str] | tuple[FunctionSymbol | str, ...] = (),
        strict: bool | None = None,
    ) -> Algebra:
        """A new algebra over an extended signature (users' own sorts and functions).

        Parameters
        ----------
        sorts
            New sorts with their carriers.
        functions
            New implementations (by name or symbol); may override existing ones.
        symbols
            New function symbols (or profile strings) to declare.

        Examples
        --------
        >>> alg = Algebra(Signature(["int"]), {"int": int}, {})
        >>> alg2 = alg.extend(symbols=["succ : int → int"], functions={"succ": lambda n: n + 1})
        >>> alg2.apply("succ", (1,))
        2
        """
        sig = self._signature.extend(list(sorts or {}), symbols)
        cars = {**self._carriers, **(sorts or {})}
        funcs: dict[str | FunctionSymbol, Any] = {**self._impl_by_name, **self._by_symbol}
        funcs.update(functions or {})
        return Algebra(sig, cars, funcs, strict=self.strict if strict is None else strict)

    def __repr__(self) -> str:
        return (
            f"<Algebra over {len(self._signature.sorts)} sorts and "
            f"{len(self._signature.functions)} profiles>"
        )


class _Evaluate(TermVisitor):
    """σ̄ of §3.4 (:meth:`Algebra.evaluate`): (value, sort) of a data term."""

    cases = DATA_CASES

    def __init__(self, algebra: Algebra, asg: Mapping[Any, Any]) -> None:
        self.algebra = algebra
        self.asg = asg

    def visit_var(self, t: Var) -> tuple[Any, Sort]:
        asg = self.asg
        if t in asg:
            v = asg[t]
        elif t.name in asg:
            v = asg[t.name]
        else:
            raise EvaluationError(
                f"variable {t.name} : {t.sort} has no value in the assignment; "
                f"give it one, e.g. {{{t.name!r}: ...}}"
            )
        self.algebra._check(t.sort, v, f"the value of variable {t.name}")
        return v, t.sort

    def visit_const(self, t: Const) -> tuple[Any, Sort]:
        self.algebra._check(t.sort, t.value, f"constant {t}")
        return t.value, t.sort

    def visit_app(self, t: App) -> tuple[Any, Sort]:
        pairs = [self.visit(a) for a in t.args]
        sorts = tuple(s for _, s in pairs)
        alg = self.algebra
        sym = alg.signature.lookup(t.name, sorts)
        return alg.apply(t.name, tuple(v for v, _ in pairs), sorts), sym.result_sort

    def visit_other(self, t: Term) -> tuple[Any, Sort]:
        raise EvaluationError(
            f"{t} is a {type(t).__name__}, not a data term; evaluate node terms with "
            "gmaprewrite.schemes.evaluate_node_term"
        )


class _Missing:
    def __repr__(self) -> str:
        return "<missing>"


_MISSING = _Missing()

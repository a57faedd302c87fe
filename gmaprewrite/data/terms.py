"""Terms T_Ω(X) over a signature and variables (paper §3.4).

"The set T_Ω(X) of terms over Ω is the least set satisfying: for all variables x in
X_s, x ∈ T_Ω(X)_s; for all function names f : s1 × … × sm → s(m+1) in F, for all terms
t1 : s1, …, tm : sm, f(t1, …, tm) ∈ T_Ω(X)_s(m+1)" (§3.4).

Three kinds of data terms, all immutable and hashable, ``==`` being literal structure:

- :class:`Var` ``(name, sort)`` — a variable of X_s (the attribute variables of §3.3);
- :class:`Const` ``(value, sort)`` — a value of the carrier A_s used directly in a term
  (number literals, or the result of substituting a value for a variable);
- :class:`App` ``(name, args)`` — ``f(t1, …, tm)``; named constants such as ``red`` are
  0-ary applications ``App("red", ())`` of a constant symbol ``red : → color``.

:class:`Term` is the common base class; :mod:`gmaprewrite.schemes.terms` adds the node
terms of Def 7 as further subclasses, so every generic operation here (printing,
:meth:`Term.variables`, :meth:`Term.substitute`, positions) works on them too.

Printing: ``str(t)`` is the paper's notation, :meth:`Term.to_text` the ASCII one (they
differ only for node terms: ``α``/``a``, ``⟨⟩``/``<>``).  The names ``+ - * /`` print
infix with the usual precedences (``*`` and ``/`` bind tighter, all left-associative,
unary ``-`` tighter still), with the fewest parentheses.  ``repr`` round-trips.

Examples
--------
>>> x, y = Var("x", "real"), Var("y", "real")
>>> t = App("*", (App("+", (x, Const(1, "real"))), y))
>>> print(t)
(x + 1) * y
>>> sorted(v.name for v in t.variables())
['x', 'y']
>>> print(t.substitute({"x": 4}))
(4 + 1) * y
>>> from gmaprewrite.data.signature import Signature
>>> sig = Signature(["real"], ["+ : real × real → real", "* : real × real → real"])
>>> sort_of(t, sig)
'real'
>>> t == eval(repr(t))
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, ClassVar

from ..errors import TermError, TypeCheckError
from .signature import INFIX_OPERATORS, Signature, Sort, as_sort

__all__ = [
    "DATA_CASES",
    "App",
    "Const",
    "SortOf",
    "Term",
    "TermVisitor",
    "Var",
    "format_number",
    "sort_of",
    "term_constructors",
]

#: Precedence levels used by the printers (and mirrored by the parser).
PREC_ADD = 1
PREC_MUL = 2
PREC_UNARY = 3
PREC_ATOM = 4

Position = tuple[int, ...]


class Term:
    """Base class of every term (data terms here, node terms in ``schemes``).

    Subclasses are frozen dataclasses that implement :meth:`children`,
    :meth:`with_children`, :meth:`_format` and, for leaves that hold a value or a
    variable, nothing else.

    Examples
    --------
    >>> x = Var("x", "real")
    >>> t = App("+", (x, App("*", (Const(2, "real"), x))))
    >>> str(t), t.size(), t.depth(), t.is_ground()
    ('x + 2 * x', 5, 3, False)
    >>> list(t.positions()), str(t.at((1,)))
    ([(), (0,), (1,), (1, 0), (1, 1)], '2 * x')
    """

    __slots__ = ()

    #: The name of this constructor's case in a :class:`TermVisitor` (``"app"`` →
    #: ``visit_app``); every concrete constructor class sets it, which registers it
    #: (:func:`term_constructors`).
    case: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        case = cls.__dict__.get("case")
        if case:
            if not (isinstance(case, str) and case.isidentifier()):
                raise TermError(f"term constructor {cls.__name__}: case {case!r} is no identifier")
            old = _CONSTRUCTORS.get(case)
            if old is not None and old.__qualname__ != cls.__qualname__:
                raise TermError(
                    f"term constructors {old.__qualname__} and {cls.__qualname__} both take "
                    f"the visitor case {case!r}; give one another name"
                )
            # (a slots dataclass is a second class of the same name: it replaces the first)
            _CONSTRUCTORS[case] = cls

    # -- structure ------------------------------------------------------------------
    def children(self) -> tuple[Term, ...]:
        """The immediate subterms, in order."""
        return ()

    def with_children(self, children: tuple[Term, ...]) -> Term:
        """The same constructor with other immediate subterms."""
        if children:
            raise TermError(f"{type(self).__name__} has no subterms")
        return self

    def subterms(self) -> Iterator[Term]:
        """Every subterm, the term itself first (preorder)."""
        yield self
        for c in self.children():
            yield from c.subterms()

    def positions(self) -> Iterator[Position]:
        """Every position (tuple of child indices), ``()`` being the root (preorder)."""
        yield ()
        for i, c in enumerate(self.children()):
            for p in c.positions():
                yield (i, *p)

    def at(self, position: Position) -> Term:
        """The subterm at *position*."""
        t: Term = self
        for i in position:
            kids = t.children()
            if not 0 <= i < len(kids):
                raise TermError(f"position {position} does not exist in {self}")
            t = kids[i]
        return t

    def replace_at(self, position: Position, new: Term) -> Term:
        """A copy with the subterm at *position* replaced by *new*.

        Examples
        --------
        >>> x = Var("x", "real")
        >>> print(App("+", (x, x)).replace_at((1,), Const(3, "real")))
        x + 3
        """
        if not position:
            return new
        kids = list(self.children())
        i = position[0]
        if not 0 <= i < len(kids):
            raise TermError(f"position {position} does not exist in {self}")
        kids[i] = kids[i].replace_at(position[1:], new)
        return self.with_children(tuple(kids))

    def size(self) -> int:
        """The number of subterm occurrences."""
        return 1 + sum(c.size() for c in self.children())

    def depth(self) -> int:
        """The height of the term tree (a leaf has depth 1)."""
        return 1 + max((c.depth() for c in self.children()), default=0)

    def map_bottom_up(self, f: Callable[[Term], Term]) -> Term:
        """Rebuild the term applying *f* to every subterm, children first."""
        kids = self.children()
        t = self.with_children(tuple(c.map_bottom_up(f) for c in kids)) if kids else self
        return f(t)

    # -- variables ------------------------------------------------------------------
    def variables(self) -> frozenset[Var]:
        """The data variables :class:`Var` occurring in the term."""
        return frozenset(t for t in self.subterms() if isinstance(t, Var))

    def is_ground(self) -> bool:
        """Whether the term has no variable of any kind (data, node or parameter)."""
        return all(not t._is_variable() for t in self.subterms())

    def _is_variable(self) -> bool:
        return False

    def substitute(self, mapping: Mapping[Any, Any]) -> Term:
        """Replace variables (or any subterm) according to *mapping*.

        Keys are terms (replaced wherever they occur, outermost first) or strings
        (the name of a :class:`Var`).  Values are terms, or plain values, which become
        ``Const(value, sort)`` with the sort of the variable they replace.

        Examples
        --------
        >>> x = Var("x", "int")
        >>> App("+", (x, x)).substitute({x: 2})
        App(name='+', args=(Const(value=2, sort='int'), Const(value=2, sort='int')))
        """
        if not mapping:
            return self
        by_name = {k: v for k, v in mapping.items() if isinstance(k, str)}
        by_term = {k: v for k, v in mapping.items() if isinstance(k, Term)}
        bad = [k for k in mapping if not isinstance(k, (str, Term))]
        if bad:
            raise TermError(f"substitution key {bad[0]!r} is neither a term nor a variable name")
        return self._subst(by_name, by_term)

    def _subst(self, by_name: dict[str, Any], by_term: dict[Term, Any]) -> Term:
        if self in by_term:
            return _as_term(by_term[self], self)
        if isinstance(self, Var) and self.name in by_name:
            return _as_term(by_name[self.name], self)
        kids = self.children()
        if not kids:
            return self
        return self.with_children(tuple(c._subst(by_name, by_term) for c in kids))

    # -- printing -------------------------------------------------------------------
    def precedence(self) -> int:
        """The binding strength of the outermost constructor when printed."""
        return PREC_ATOM

    def _format(self, style: str) -> str:  # pragma: no cover - abstract
        raise NotImplementedError

    def __str__(self) -> str:
        return self._format("paper")

    def to_text(self) -> str:
        """The ASCII form (``a2`` for α2, ``<0 1>`` for ⟨0 1⟩), parseable back."""
        return self._format("ascii")


_CONSTRUCTORS: dict[str, type[Term]] = {}


def term_constructors() -> dict[str, type[Term]]:
    """Every term constructor class registered so far, by its visitor case.

    The data terms register here; :mod:`gmaprewrite.schemes.terms` (node terms, Def 7)
    and :mod:`gmaprewrite.orbitrules.terms` (gathers) add theirs when imported.

    Examples
    --------
    >>> sorted(c for c in term_constructors() if c in DATA_CASES)
    ['app', 'const', 'var']
    """
    return dict(_CONSTRUCTORS)


class TermVisitor:
    """One traversal of the term classes: one method ``visit_<case>`` per constructor.

    Every evaluator of terms — the literal evaluation (Def 8), the type checks, the
    compilers of the engine, the vectorised and generated paths, the Z3 encoding — is a
    subclass; :meth:`visit` dispatches on the constructor's :attr:`Term.case`, so adding a
    constructor means adding one method to each visitor, and a visitor that lacks one
    is found by :meth:`missing_cases` (a test walks every visitor of the package) and,
    at run time, by a :class:`~gmaprewrite.errors.TermError` naming the visitor and the
    method to add.

    A visitor defined on a part of the term language sets :attr:`cases` to the cases it
    handles (e.g. :data:`DATA_CASES`) and defines ``visit_other``, which receives every
    other term (typically to raise the visitor's own typed error); with :attr:`cases`
    ``None`` (the default) it must handle every registered constructor.  Methods take
    the term first, then whatever the visitor passes down (``visit(t, *args)``).
    Visitors are used to *compile* terms on the fast paths (the compiled closures and
    generated sources do no dispatch per application).

    Examples
    --------
    >>> class Size(TermVisitor):
    ...     cases = DATA_CASES
    ...     def visit_var(self, t): return 1
    ...     def visit_const(self, t): return 1
    ...     def visit_app(self, t): return 1 + sum(self.visit(a) for a in t.args)
    ...     def visit_other(self, t): raise TermError(f"{t} is not a data term")
    >>> Size().visit(App("+", (Var("x", "real"), Const(1, "real"))))
    3
    >>> Size.missing_cases()
    []
    >>> class Broken(TermVisitor):
    ...     cases = DATA_CASES
    ...     def visit_var(self, t): return 1
    ...     def visit_other(self, t): return 0
    >>> Broken.missing_cases()
    ['visit_app', 'visit_const']
    >>> Broken().visit(Const(1, "real"))
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.TermError: Broken has no case for Const terms (1): define Broken.visit_const
    """

    #: The cases this visitor handles (``None``: every registered constructor); the
    #: others go to ``visit_other``.
    cases: ClassVar[frozenset[str] | None] = None
    #: Set to ``True`` in the body of a base class meant only to be subclassed (its
    #: subclasses are the complete visitors; the coverage test skips the base).
    abstract: ClassVar[bool] = False

    def visit(self, t: Term, /, *args: Any) -> Any:
        """The visitor's method for *t*'s constructor, applied to *t* and *args*."""
        case = t.case
        method = getattr(self, "visit_" + case, None) if case else None
        if method is None:
            cases = self.cases
            if cases is not None and case not in cases:
                return self.visit_other(t, *args)  # type: ignore[attr-defined]
            raise TermError(
                f"{type(self).__name__} has no case for {type(t).__name__} terms ({t}): "
                f"define {type(self).__name__}.visit_{case or type(t).__name__.lower()}"
            )
        return method(t, *args)

    @classmethod
    def missing_cases(cls) -> list[str]:
        """The ``visit_<case>`` methods this visitor lacks among the cases it must handle
        (every registered constructor, or :attr:`cases`), plus ``visit_other`` when it
        handles only some; ``[]`` for a complete visitor."""
        need = set(_CONSTRUCTORS) if cls.cases is None else set(cls.cases)
        out = sorted(f"visit_{c}" for c in need if not callable(getattr(cls, f"visit_{c}", None)))
        if cls.cases is not None and not callable(getattr(cls, "visit_other", None)):
            out.append("visit_other")
        return out


def _as_term(value: Any, replaced: Term) -> Term:
    if isinstance(value, Term):
        return value
    sort = getattr(replaced, "sort", None)
    if sort is None:
        raise TermError(
            f"cannot substitute the plain value {value!r} for {replaced}: its sort is "
            "unknown; give a term such as Const(value, sort)"
        )
    return Const(value, sort)


def format_number(value: Any) -> str | None:
    """The literal text of a number constant, or ``None`` if *value* is not one.

    ints and finite floats print as Python literals (so they parse back); Fractions
    print as ``n/d`` (which parses back as a division, equal in value).

    Examples
    --------
    >>> from fractions import Fraction
    >>> format_number(3), format_number(0.5), format_number(Fraction(1, 3)), format_number(True)
    ('3', '0.5', '1/3', None)
    """
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float) and math.isfinite(value):
        return repr(value)
    if isinstance(value, Fraction):
        return str(value)
    return None


@dataclass(frozen=True, slots=True)
class Var(Term):
    """A variable x of X_s: a name and a sort (§3.4).

    Examples
    --------
    >>> Var("x", "real"), str(Var("x", "real"))
    (Var(name='x', sort='real'), 'x')
    """

    name: str
    sort: Sort
    case: ClassVar[str] = "var"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise TermError(f"variable name {self.name!r} must be an identifier")
        object.__setattr__(self, "sort", as_sort(self.sort))

    def _is_variable(self) -> bool:
        return True

    def _format(self, style: str) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Const(Term):
    """A value of the carrier A_s written directly in a term (§3.4).

    Number literals are constants (``Const(2, "real")``); so are the values a
    substitution puts in place of variables.  The value must be hashable.

    Examples
    --------
    >>> print(Const(2, "real"), Const(-1.5, "real"), Const("red", "color"))
    2 -1.5 red
    """

    value: Any
    sort: Sort
    case: ClassVar[str] = "const"

    def __post_init__(self) -> None:
        object.__setattr__(self, "sort", as_sort(self.sort))
        try:
            hash(self.value)
        except TypeError as exc:
            raise TermError(
                f"constant {self.value!r} is not hashable; terms are immutable values, "
                "use an immutable value (tuple, frozen dataclass)"
            ) from exc

    def precedence(self) -> int:
        text = format_number(self.value)
        if text is not None and text.startswith("-"):
            return PREC_UNARY
        if isinstance(self.value, Fraction) and self.value.denominator != 1:
            return PREC_MUL
        return PREC_ATOM

    def is_number(self) -> bool:
        """Whether the value is a number literal (int, float or Fraction)."""
        return format_number(self.value) is not None

    def _format(self, style: str) -> str:
        text = format_number(self.value)
        return text if text is not None else str(self.value)


@dataclass(frozen=True, slots=True)
class App(Term):
    """The application f(t1, …, tm) of a function name to argument terms (§3.4).

    The profile is resolved by the argument sorts (:func:`sort_of`), so one name may
    be overloaded.  ``App("red", ())`` is the named constant ``red``.

    Examples
    --------
    >>> a = App("mix", (App("red", ()), App("blue", ())))
    >>> print(a), a.is_constant
    mix(red, blue)
    (None, False)
    >>> print(App("-", (App("-", (Var("x", "real"), Const(3, "real"))),)))
    -(x - 3)
    """

    name: str
    args: tuple[Term, ...] = ()
    case: ClassVar[str] = "app"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not (
            self.name in INFIX_OPERATORS or self.name.isidentifier()
        ):
            raise TermError(f"function name {self.name!r} must be an identifier or + - * /")
        if isinstance(self.args, Term) or not isinstance(self.args, (tuple, list)):
            raise TermError(
                f"the arguments of {self.name!r} must be a tuple of terms, not "
                f"{self.args!r}; write App({self.name!r}, (t,)) for one argument"
            )
        args = tuple(self.args)
        for k, a in enumerate(args):
            if not isinstance(a, Term):
                raise TermError(
                    f"argument {k + 1} of {self.name!r} is {a!r}, not a term; wrap values "
                    "as Const(value, sort)"
                )
        if self.name in INFIX_OPERATORS and len(args) not in (1, 2):
            raise TermError(f"operator {self.name!r} takes 2 arguments, not {len(args)}")
        if self.name in INFIX_OPERATORS and len(args) == 1 and self.name != "-":
            raise TermError(f"only '-' has a one-argument (prefix) form, not {self.name!r}")
        object.__setattr__(self, "args", args)

    @property
    def is_constant(self) -> bool:
        """Whether this is a named constant (no argument)."""
        return not self.args

    def children(self) -> tuple[Term, ...]:
        return self.args

    def with_children(self, children: tuple[Term, ...]) -> Term:
        return App(self.name, tuple(children))

    def precedence(self) -> int:
        if self.name in INFIX_OPERATORS:
            if len(self.args) == 1:
                return PREC_UNARY
            return PREC_ADD if self.name in ("+", "-") else PREC_MUL
        return PREC_ATOM

    def _format(self, style: str) -> str:
        if self.name in INFIX_OPERATORS and len(self.args) == 2:
            p = self.precedence()
            left, right = self.args
            ls = left._format(style)
            rs = right._format(style)
            if left.precedence() < p:
                ls = f"({ls})"
            if right.precedence() <= p:
                rs = f"({rs})"
            return f"{ls} {self.name} {rs}"
        if self.name == "-" and len(self.args) == 1:
            (arg,) = self.args
            s = arg._format(style)
            bare_number = isinstance(arg, Const) and arg.is_number()
            if arg.precedence() < PREC_UNARY or bare_number:
                s = f"({s})"
            return f"-{s}"
        if not self.args:
            return self.name
        return f"{self.name}(" + ", ".join(a._format(style) for a in self.args) + ")"


# -- type checking ------------------------------------------------------------------

LeafSort = Callable[[Term, Callable[[Term], Sort]], Sort]


#: The cases of the data terms of this module (§3.4).
DATA_CASES: frozenset[str] = frozenset({"var", "const", "app"})


def sort_of(
    term: Term,
    signature: Signature,
    *,
    other: LeafSort | None = None,
) -> Sort:
    """The sort s with ``term ∈ T_Ω(X)_s``, checking the term against *signature* (§3.4).

    Parameters
    ----------
    term
        A data term.
    signature
        The signature Ω.
    other
        For term kinds other than :class:`Var`, :class:`Const`, :class:`App` (the node
        terms of ``schemes``): ``other(t, recurse)`` returns the sort of ``t``, using
        ``recurse`` for its subterms.

    Raises
    ------
    TypeCheckError
        Naming the offending subterm, the function and argument position, the sorts
        involved and the fix.

    Examples
    --------
    >>> sig = Signature(["color", "real"], ["mix : color × color → color", "red : → color"])
    >>> sort_of(App("mix", (App("red"), App("red"))), sig)
    'color'
    >>> sort_of(App("mix", (App("red"), Const(1, "real"))), sig)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.TypeCheckError: in mix(red, 1): argument 2 of 'mix' has sort real, but 'mix' expects color there (profile mix : color × color → color)
    """

    return SortOf(term, signature, other).visit(term)


class SortOf(TermVisitor):
    """The traversal of :func:`sort_of` for the data terms of *term*; terms of other
    constructors go to *other* (``other(t, recurse)``), or are refused.
    :func:`gmaprewrite.schemes.terms.check_term` extends it to the node terms (Def 7).

    Examples
    --------
    >>> sig = Signature(["real"], ["+ : real × real → real"])
    >>> t = App("+", (Var("x", "real"), Const(1, "real")))
    >>> SortOf(t, sig).visit(t)
    'real'
    """

    cases = DATA_CASES

    def __init__(self, term: Term, signature: Signature, other: LeafSort | None = None) -> None:
        self.term = term
        self.signature = signature
        self.other = other

    def _declared(self, sort: Sort, what: str) -> Sort:
        """*sort*, the sort of *what*, when the signature declares it."""
        if not self.signature.has_sort(sort):
            raise TypeCheckError(
                f"in {self.term}: {what} has the undeclared sort {sort}; "
                f"declare {str(sort).rstrip('•')!r} in the signature"
            )
        return sort

    def visit_var(self, t: Var) -> Sort:
        return self._declared(t.sort, f"variable {t.name}")

    def visit_const(self, t: Const) -> Sort:
        return self._declared(t.sort, f"constant {t}")

    def visit_app(self, t: App) -> Sort:
        arg_sorts = [self.visit(a) for a in t.args]
        try:
            return self.signature.lookup(t.name, arg_sorts).result_sort
        except TypeCheckError as exc:
            term = self.term
            where = f"in {term}: " if t == term else f"in {term}, at {t}: "
            raise TypeCheckError(where + exc.message) from None

    def visit_other(self, t: Term) -> Sort:
        if self.other is not None:
            return self.other(t, self.visit)
        raise TypeCheckError(
            f"{t} is a {type(t).__name__}, not a data term; check node terms with "
            "gmaprewrite.schemes.check_term"
        )

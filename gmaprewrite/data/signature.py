"""Data type signatures Ω = (S, F) (paper §3.4).

"A data type signature Ω = (S, F) consists of a set S of type names and a family of
function names provided with a profile on S ∪ S• where S• = {s• | s ∈ S} is the set of
multisets over types in S" (§3.4).

Conventions of this module (others rely on them):

- a **sort** of S is a plain ``str`` that is an identifier (``"point2D"``, ``"real"``);
- a **multiset sort** s• is a :class:`MultisetSort` value, ``MultisetSort("point2D")``,
  printed ``point2D•``.  Wherever a sort is accepted, the strings ``"point2D•"`` and
  ``"point2D*"`` are read as that multiset sort (:func:`as_sort`).  Multisets of
  multisets do not exist (the paper has S•, not S••);
- a **function symbol** has a name and one profile; a name may have *several*
  profiles (overloading: ``+ : point2D × vector2D → point2D`` and
  ``+ : vector2D × vector2D → vector2D``), resolved by the argument sorts;
- **constants** are function symbols with no argument (``red : → color``);
- the names ``+ - * /`` are the **infix** operators: with two arguments they print infix,
  ``-`` with one argument prints as prefix negation (:data:`INFIX_OPERATORS`).

Examples
--------
>>> sig = Signature(["point2D", "vector2D"],
...                 [FunctionSymbol("+", ("point2D", "vector2D"), "point2D"),
...                  FunctionSymbol("bary", ("point2D•",), "point2D")])
>>> print(sig.lookup("bary", (MultisetSort("point2D"),)))
bary : point2D• → point2D
>>> sig.lookup("+", ("vector2D", "vector2D"))
Traceback (most recent call last):
...
gmaprewrite.errors.TypeCheckError: argument 1 of '+' has sort vector2D, but '+' expects point2D there (profile + : point2D × vector2D → point2D)
>>> big = sig.extend(sorts=["color"], functions=["mix : color × color → color"])
>>> [str(f) for f in big.profiles("mix")]
['mix : color × color → color']
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Union

from ..errors import DataError, TypeCheckError

__all__ = [
    "INFIX_OPERATORS",
    "FunctionSymbol",
    "MultisetSort",
    "Signature",
    "Sort",
    "as_sort",
    "is_multiset_sort",
    "multiset_of",
]

#: The function names printed (and parsed) infix: ``a + b``, ``a - b``, ``a * b``, ``a / b``.
INFIX_OPERATORS: frozenset[str] = frozenset({"+", "-", "*", "/"})


@dataclass(frozen=True, order=True)
class MultisetSort:
    """The sort s• of the multisets over the sort *base* (§3.4).

    Examples
    --------
    >>> s = MultisetSort("color")
    >>> s, str(s), s == as_sort("color•") == as_sort("color*")
    (MultisetSort('color'), 'color•', True)
    """

    base: str

    def __post_init__(self) -> None:
        if not isinstance(self.base, str) or not self.base.isidentifier():
            raise DataError(
                f"multiset sort over {self.base!r}: the base must be a sort name (an identifier); "
                "multisets of multisets are not sorts of the paper's S ∪ S•"
            )

    def __str__(self) -> str:
        return f"{self.base}•"

    def __repr__(self) -> str:
        return f"MultisetSort({self.base!r})"


Sort = Union[str, MultisetSort]  # noqa: UP007 - a runtime alias usable in isinstance-free code


def as_sort(sort: object) -> Sort:
    """Normalise a sort: ``"s"`` stays, ``"s•"`` / ``"s*"`` become ``MultisetSort("s")``.

    Raises
    ------
    DataError
        When *sort* is neither an identifier, nor an identifier followed by ``•``/``*``,
        nor a :class:`MultisetSort`.

    Examples
    --------
    >>> as_sort("real"), as_sort(" point2D• ")
    ('real', MultisetSort('point2D'))
    """
    if isinstance(sort, MultisetSort):
        return sort
    if isinstance(sort, str):
        s = sort.strip()
        if s[-1:] in ("•", "*"):
            return MultisetSort(s[:-1].strip())
        if s.isidentifier():
            return s
    raise DataError(
        f"{sort!r} is not a sort: write a name such as 'point2D', or 'point2D•' "
        "(also 'point2D*') for the multisets of point2D"
    )


def multiset_of(sort: str) -> MultisetSort:
    """The multiset sort s• of the sort *sort*.

    Examples
    --------
    >>> s = multiset_of("point2D")
    >>> s, str(s), s == as_sort("point2D•")
    (MultisetSort('point2D'), 'point2D•', True)
    """
    return MultisetSort(sort)


def is_multiset_sort(sort: object) -> bool:
    """Whether *sort* is a multiset sort s•.

    Examples
    --------
    >>> is_multiset_sort(as_sort("point2D•")), is_multiset_sort("point2D")
    (True, False)
    """
    return isinstance(sort, MultisetSort)


def _valid_function_name(name: str) -> bool:
    return name in INFIX_OPERATORS or name.isidentifier()


_PROFILE_RE = re.compile(r"^\s*(\S+)\s*:\s*(.*?)\s*(?:->|→)\s*(\S+)\s*$")


@dataclass(frozen=True)
class FunctionSymbol:
    """A function name with one profile ``f : s1 × … × sm → s(m+1)`` (§3.4).

    Parameters
    ----------
    name
        An identifier, or one of the infix operators ``+ - * /``.
    arg_sorts
        The argument sorts (strings or :class:`MultisetSort`; ``"s•"`` accepted).
    result_sort
        The result sort.

    Examples
    --------
    >>> f = FunctionSymbol("mix", ["color", "color"], "color")
    >>> f
    FunctionSymbol(name='mix', arg_sorts=('color', 'color'), result_sort='color')
    >>> print(f), f.arity, f.is_infix
    mix : color × color → color
    (None, 2, False)
    >>> print(FunctionSymbol.parse("bary : point2D* -> point2D"))
    bary : point2D• → point2D
    >>> print(FunctionSymbol("red", (), "color"))
    red : → color
    """

    name: str
    arg_sorts: tuple[Sort, ...]
    result_sort: Sort

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _valid_function_name(self.name):
            raise DataError(f"function name {self.name!r} must be an identifier or one of + - * /")
        object.__setattr__(self, "arg_sorts", tuple(as_sort(s) for s in self.arg_sorts))
        object.__setattr__(self, "result_sort", as_sort(self.result_sort))
        if self.name in INFIX_OPERATORS and self.arity not in (1, 2):
            raise DataError(
                f"operator {self.name!r} is infix: declare it with 2 arguments "
                f"(or 1 for prefix '-'), not {self.arity}"
            )
        if self.name in INFIX_OPERATORS and self.arity == 1 and self.name != "-":
            raise DataError(f"only '-' may be declared with one argument, not {self.name!r}")

    @classmethod
    def parse(cls, text: str) -> FunctionSymbol:
        """Read ``"mix : color × color → color"`` (ASCII `` x `` and ``->`` accepted).

        A constant is written ``"red : → color"`` or ``"red : -> color"``.
        """
        m = _PROFILE_RE.match(text)
        if not m:
            raise DataError(
                f"cannot read function profile {text!r}: write it as "
                "'name : s1 × s2 → s' (or 'name : s1 x s2 -> s')"
            )
        name, args, result = m.groups()
        parts = [p.strip() for p in re.split(r"\s+x\s+|×", args)] if args else []
        return cls(name, tuple(p for p in parts if p), result)

    @property
    def arity(self) -> int:
        """The number of arguments."""
        return len(self.arg_sorts)

    @property
    def is_constant(self) -> bool:
        """Whether the symbol takes no argument (a named constant)."""
        return not self.arg_sorts

    @property
    def is_infix(self) -> bool:
        """Whether the symbol prints infix (``+ - * /`` with two arguments)."""
        return self.name in INFIX_OPERATORS and self.arity == 2

    @property
    def sorts(self) -> tuple[Sort, ...]:
        """All sorts of the profile, arguments then result."""
        return (*self.arg_sorts, self.result_sort)

    def __str__(self) -> str:
        args = " × ".join(str(s) for s in self.arg_sorts)
        return f"{self.name} : {args + ' ' if args else ''}→ {self.result_sort}"


def _base(sort: Sort) -> str:
    return sort.base if isinstance(sort, MultisetSort) else sort


class Signature:
    """A data type signature Ω = (S, F) (§3.4), with overloaded function names.

    Parameters
    ----------
    sorts
        The sort names S (identifiers).
    functions
        Function symbols (or profile strings for :meth:`FunctionSymbol.parse`).
        Every sort of every profile must be in S or S•.  Declaring the same name with
        the same argument sorts twice is allowed only with the same result sort.

    Raises
    ------
    DataError
        On an undeclared sort in a profile or a conflicting redeclaration.

    Examples
    --------
    >>> sig = Signature(["real"], ["+ : real × real → real", "zero : → real"])
    >>> sig
    Signature(sorts=['real'], functions=[FunctionSymbol(name='+', arg_sorts=('real', 'real'), result_sort='real'), FunctionSymbol(name='zero', arg_sorts=(), result_sort='real')])
    >>> sig.has_function("zero"), sig.has_sort("real•"), [c.name for c in sig.constants()]
    (True, True, ['zero'])
    >>> Signature(["real"], ["f : point → real"])
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DataError: function f : point → real uses the sort 'point', which is not declared; add 'point' to the sorts of the signature
    """

    __slots__ = ("_by_name", "_functions", "_sorts")

    def __init__(
        self,
        sorts: Iterable[str] = (),
        functions: Iterable[FunctionSymbol | str] = (),
    ) -> None:
        sort_list: list[str] = []
        for s in sorts:
            ns = as_sort(s)
            if isinstance(ns, MultisetSort):
                raise DataError(
                    f"declare the sort {ns.base!r}, not {s!r}: its multiset sort "
                    f"{ns} exists automatically"
                )
            if ns not in sort_list:
                sort_list.append(ns)
        self._sorts: tuple[str, ...] = tuple(sort_list)
        fs: list[FunctionSymbol] = []
        by_name: dict[str, list[FunctionSymbol]] = {}
        for f in functions:
            sym = FunctionSymbol.parse(f) if isinstance(f, str) else f
            if not isinstance(sym, FunctionSymbol):
                raise DataError(f"{f!r} is not a FunctionSymbol nor a profile string")
            for s in sym.sorts:
                if _base(s) not in self._sorts:
                    raise DataError(
                        f"function {sym} uses the sort {_base(s)!r}, which is not declared; "
                        f"add {_base(s)!r} to the sorts of the signature"
                    )
            same = [g for g in by_name.get(sym.name, []) if g.arg_sorts == sym.arg_sorts]
            if same:
                if same[0].result_sort != sym.result_sort:
                    raise DataError(
                        f"{sym} conflicts with {same[0]}: one name and argument sorts "
                        "must have one result sort; rename one of them"
                    )
                continue
            fs.append(sym)
            by_name.setdefault(sym.name, []).append(sym)
        self._functions: tuple[FunctionSymbol, ...] = tuple(fs)
        self._by_name: dict[str, tuple[FunctionSymbol, ...]] = {
            k: tuple(v) for k, v in by_name.items()
        }

    # -- contents -------------------------------------------------------------------
    @property
    def sorts(self) -> tuple[str, ...]:
        """The sort names S, in declaration order."""
        return self._sorts

    @property
    def functions(self) -> tuple[FunctionSymbol, ...]:
        """All function symbols, in declaration order."""
        return self._functions

    def has_sort(self, sort: object) -> bool:
        """Whether *sort* is in S ∪ S•."""
        try:
            s = as_sort(sort)
        except DataError:
            return False
        return _base(s) in self._sorts

    def check_sort(self, sort: object) -> Sort:
        """Return the normalised *sort*, or raise :class:`TypeCheckError` if undeclared."""
        s = as_sort(sort)
        if _base(s) not in self._sorts:
            hint = difflib.get_close_matches(_base(s), self._sorts, n=1)
            did = f"; did you mean {hint[0]!r}?" if hint else ""
            raise TypeCheckError(
                f"unknown sort {str(s)!r}{did} (declared sorts: {', '.join(self._sorts)})"
            )
        return s

    def has_function(self, name: str) -> bool:
        """Whether some profile is declared for *name*."""
        return name in self._by_name

    def profiles(self, name: str) -> tuple[FunctionSymbol, ...]:
        """Every profile declared for *name* (empty when unknown).

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_SIGNATURE
        >>> [str(f) for f in PAPER_SIGNATURE.profiles("bary")]
        ['bary : point2D• → point2D', 'bary : point3D• → point3D']
        """
        return self._by_name.get(name, ())

    def constants(self) -> tuple[FunctionSymbol, ...]:
        """The 0-ary symbols (named constants)."""
        return tuple(f for f in self._functions if f.is_constant)

    def function_names(self) -> tuple[str, ...]:
        """The distinct function names, in declaration order."""
        return tuple(self._by_name)

    # -- lookup -------------------------------------------------------------------
    def lookup(self, name: str, arg_sorts: Iterable[object]) -> FunctionSymbol:
        """The profile of *name* taking exactly *arg_sorts*.

        Raises
        ------
        TypeCheckError
            Naming the function, and the argument position and sorts when the name
            exists but no profile accepts the arguments.

        Examples
        --------
        >>> from gmaprewrite.data.paper import PAPER_SIGNATURE
        >>> print(PAPER_SIGNATURE.lookup("+", ["point2D", "vector2D"]))
        + : point2D × vector2D → point2D
        >>> PAPER_SIGNATURE.lookup("+", ["point2D", "point2D"])
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.TypeCheckError: argument 2 of '+' has sort point2D, but '+' expects vector2D there (profile + : point2D × vector2D → point2D)
        """
        args = tuple(as_sort(s) for s in arg_sorts)
        cands = self._by_name.get(name)
        if not cands:
            hint = difflib.get_close_matches(name, list(self._by_name), n=1)
            did = f"; did you mean {hint[0]!r}?" if hint else ""
            what = "constant" if not args else "function"
            raise TypeCheckError(
                f"unknown {what} {name!r}{did}; declare it in the signature "
                f"(e.g. Signature.extend(functions=['{name} : ... → ...']))"
            )
        for f in cands:
            if f.arg_sorts == args:
                return f
        same_arity = [f for f in cands if f.arity == len(args)]
        if not same_arity:
            arities = sorted({f.arity for f in cands})
            raise TypeCheckError(
                f"{name!r} takes {' or '.join(map(str, arities))} argument(s), "
                f"not {len(args)}; profiles: " + "; ".join(str(f) for f in cands)
            )

        def prefix(f: FunctionSymbol) -> int:
            k = 0
            while k < len(args) and f.arg_sorts[k] == args[k]:
                k += 1
            return k

        best = max(prefix(f) for f in same_arity)
        closest = [f for f in same_arity if prefix(f) == best]
        expected = []
        for f in closest:
            if f.arg_sorts[best] not in expected:
                expected.append(f.arg_sorts[best])
        exp = " or ".join(str(s) for s in expected)
        profs = "; ".join(f"profile {f}" for f in closest)
        raise TypeCheckError(
            f"argument {best + 1} of {name!r} has sort {args[best]}, but {name!r} "
            f"expects {exp} there ({profs})"
        )

    # -- building -------------------------------------------------------------------
    def extend(
        self,
        sorts: Iterable[str] = (),
        functions: Iterable[FunctionSymbol | str] = (),
    ) -> Signature:
        """A new signature with more sorts and functions (users' own types).

        Examples
        --------
        >>> sig = Signature(["real"]).extend(["mass"], ["weight : mass → real"])
        >>> sig.sorts, [str(f) for f in sig.functions]
        (('real', 'mass'), ['weight : mass → real'])
        """
        return Signature([*self._sorts, *sorts], [*self._functions, *functions])

    def merge(self, other: Signature) -> Signature:
        """The union of two signatures (raises :class:`DataError` on a conflict)."""
        return self.extend(other.sorts, other.functions)

    __or__ = merge

    # -- value semantics ------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Signature):
            return NotImplemented
        return set(self._sorts) == set(other._sorts) and set(self._functions) == set(
            other._functions
        )

    def __hash__(self) -> int:
        return hash((frozenset(self._sorts), frozenset(self._functions)))

    def __repr__(self) -> str:
        return f"Signature(sorts={list(self._sorts)!r}, functions={list(self._functions)!r})"

    def __str__(self) -> str:
        lines = ["sorts: " + ", ".join(self._sorts)]
        lines += [f"  {f}" for f in self._functions]
        return "\n".join(lines)

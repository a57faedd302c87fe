"""The algebra of a Z3 model: where a scheme counterexample lives and is replayed.

A model of the scheme encoding interprets every sort by a finite set of elements and
every function symbol by a finite table.  :func:`model_algebra` turns it into an
ordinary :class:`~gmaprewrite.data.algebra.Algebra` of the user signature: carriers are
:class:`Sym` values (``color#0``), functions evaluate the model's tables, the collects
(multisets of :class:`Sym`) are sent to the abstract values the model gave them.  The
project's literal instantiation and application then run in that algebra, unchanged —
that is the replay.

Examples
--------
>>> import z3
>>> from gmaprewrite.data import PAPER_ALGEBRA
>>> from gmaprewrite.smt.terms import TermEncoder
>>> enc = TermEncoder(PAPER_ALGEBRA.signature)
>>> a, b = z3.Consts("a b", enc.sort("color"))
>>> mix = enc.function(PAPER_ALGEBRA.signature.lookup("mix", ["color", "color"]))
>>> s = z3.Solver(); s.add(mix(a, b) != mix(b, a)); s.check()
sat
>>> alg, conv = model_algebra(enc, s.model())
>>> x, y = conv.to_py(s.model().eval(a), "color"), conv.to_py(s.model().eval(b), "color")
>>> alg.apply("mix", (x, y)) != alg.apply("mix", (y, x))
True
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from numbers import Number
from typing import Any

import z3

from ..data.algebra import Algebra
from ..data.multiset import Multiset
from ..data.signature import MultisetSort, Sort, as_sort
from ..errors import EvaluationError
from ..gmap.codecs import register_value_class

__all__ = ["Converter", "Sym", "model_algebra"]


@dataclass(frozen=True, order=True)
class Sym:
    """A value of an uninterpreted sort found by the solver (printed ``point2D#0``).

    Its ``repr`` is a value text of the ``.gmap`` format (the class is registered with
    :func:`gmaprewrite.gmap.codecs.register_value_class` when this module is imported),
    so counterexample maps are written with their labels and read back equal.

    Examples
    --------
    >>> from gmaprewrite.gmap.codecs import text_to_value, value_to_text
    >>> value_to_text(Sym("color", 1))
    "Sym(sort='color', index=1)"
    >>> text_to_value("Sym(sort='color', index=1)") == Sym("color", 1)
    True
    """

    sort: str
    index: int

    def __str__(self) -> str:
        return f"{self.sort}#{self.index}"


# a counterexample's G carries Sym values: let the .gmap format write and read them back
# (``Sym(sort='color', index=0)``; see gmaprewrite.gmap.codecs.register_value_class)
register_value_class("Sym", Sym)


class Converter:
    """Between model elements and Python values (:class:`Sym`, numbers, multisets)."""

    def __init__(self, enc, model: z3.ModelRef) -> None:
        self.enc = enc
        self.model = model
        self._py: dict[tuple[str, str], Any] = {}
        self._z3: dict[Any, z3.ExprRef] = {}
        self.multisets: dict[str, dict[Multiset, z3.ExprRef]] = {}
        self.literal_values: dict[str, set[Any]] = {}
        for (sort, value), c in enc.literals.items():
            self.literal_values.setdefault(sort, set()).add(value)
            self._z3[(sort, value)] = model.eval(c, model_completion=True)

    def interpreted(self, sort: Sort) -> bool:
        return isinstance(sort, str) and sort in self.enc.interpreted

    def to_py(self, v: z3.ExprRef, sort: Sort | str) -> Any:
        sort = as_sort(sort)
        if self.interpreted(sort):
            if z3.is_rational_value(v):
                return Fraction(v.numerator_as_long(), v.denominator_as_long())
            if z3.is_algebraic_value(v):  # pragma: no cover - irrational reals
                return float(v.approx(20).as_fraction())
            return Fraction(0)
        key = (str(sort), str(v))
        if key not in self._py:
            idx = sum(1 for k in self._py if k[0] == str(sort))
            sym = Sym(str(sort), idx)
            self._py[key] = sym
            self._z3[sym] = v
        return self._py[key]

    def to_z3(self, value: Any, sort: Sort | str) -> z3.ExprRef:
        sort = as_sort(sort)
        if isinstance(value, Sym):
            return self._z3[value]
        if isinstance(value, Multiset):
            table = self.multisets.get(str(sort), {})
            if value not in table:
                raise EvaluationError(
                    f"the model gives no value to the collect {value} (a spurious model "
                    "under the collect abstraction)"
                )
            return table[value]
        if self.interpreted(sort) and isinstance(value, Number):
            return z3.RealVal(str(Fraction(value)))
        key = (str(sort), value)
        if key in self._z3:
            return self._z3[key]
        raise EvaluationError(f"the model knows no value {value!r} of sort {sort}")

    def accepts(self, sort: str, value: Any) -> bool:
        if isinstance(value, Sym):
            return value.sort == sort
        if self.interpreted(sort):
            return isinstance(value, Number) and not isinstance(value, bool)
        return value in self.literal_values.get(sort, ()) if _hashable(value) else False


def _hashable(v: Any) -> bool:
    try:
        hash(v)
    except TypeError:
        return False
    return True


def model_algebra(
    enc, model: z3.ModelRef, multisets: Mapping[str, Mapping[Multiset, z3.ExprRef]] | None = None
) -> tuple[Algebra, Converter]:
    """The algebra of *model* for the signature of *enc* (a TermEncoder), and the
    converter between its values and the model's elements."""
    conv = Converter(enc, model)
    for k, table in (multisets or {}).items():
        conv.multisets[k] = dict(table)
    sig = enc.signature
    carriers = {s: (lambda v, s=s: conv.accepts(s, v)) for s in sig.sorts}
    functions: dict[Any, Any] = {}
    for sym in sig.functions:

        def impl(*args: Any, sym=sym) -> Any:
            zs = [conv.to_z3(a, s) for a, s in zip(args, sym.arg_sorts)]
            res = model.eval(enc.apply(sym, zs), model_completion=True)
            return conv.to_py(res, sym.result_sort)

        if sym.arity == 0:
            functions[sym] = impl()
        else:
            functions[sym] = impl
    return Algebra(sig, carriers, functions), conv


def is_multiset(sort: Sort) -> bool:
    return isinstance(sort, MultisetSort)

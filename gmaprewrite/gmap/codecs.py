"""Value codecs: how the fast store keeps embedding values in numpy columns (SPEC §11).

The fast :class:`~gmaprewrite.gmap.store.GMap` stores the values of an embedding
π: ⟨o⟩ → τ *per dart*.  When the data type τ has a registered :class:`Codec` whose
``(width, encode, decode)`` round-trips the values **exactly**, the values live in a
``float64`` column of that width (a 2D point takes 2 floats, a colour 3); otherwise in
an object column (one pointer per dart, the values shared).  Either way ``label``
returns a value equal to the one stored, of the same type, with the same ``repr``:
numeric storage is an optimisation, never a change of meaning.

The paper's arithmetic is exact (ints and Fractions, :mod:`gmaprewrite.data.paper`),
so each numeric sort has two codecs: one for values with ``float`` components and one
for values with ``int`` components (|x| ≤ 2⁵³).  A point with a Fraction coordinate,
or with mixed int/float coordinates, goes to an object column.

Registry: :func:`register_codec` adds a codec for a sort (tried before the built-in
ones), :func:`codecs_for` lists them, :func:`choose_codec` picks the first one that
round-trips every given value.

The module also holds the *text* form of values used by the file formats
(:func:`value_to_text`, :func:`text_to_value`): ``repr`` written, read back by a safe
evaluator that accepts Python literals and calls of registered value classes
(``Point``, ``Vector``, ``Color``, ``Fraction``, ``Multiset`` …, see
:func:`register_value_class`) — never arbitrary code.

Examples
--------
>>> from gmaprewrite.data.paper import Point, Color, YELLOW
>>> c = choose_codec("point2D", [Point(0.0, 1.5), Point(2.0, 3.0)])
>>> c.name, c.width, c.try_encode(Point(0.0, 1.5))
('point2D/float', 2, (0.0, 1.5))
>>> choose_codec("point2D", [Point(0, 1)]).name
'point2D/int'
>>> from fractions import Fraction
>>> choose_codec("point2D", [Point(Fraction(1, 3), 0)]) is None
True
>>> choose_codec("color", [YELLOW]).decode([1.0, 1.0, 0.0])
Color(1, 1, 0)
>>> text_to_value(value_to_text(Point(Fraction(1, 2), 3)))
Point(Fraction(1, 2), 3)
"""

from __future__ import annotations

import ast
import math
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from ..errors import DataError, EmbeddingError
from ..limits import clip, current, exact_number

__all__ = [
    "Codec",
    "choose_codec",
    "codecs_for",
    "register_codec",
    "register_value_class",
    "sort_problem",
    "text_to_value",
    "value_to_text",
]

_MAX_EXACT_INT = 2**53


@dataclass(frozen=True)
class Codec:
    """A fixed-width numeric representation of the values of one sort.

    Parameters
    ----------
    name
        A label such as ``"point2D/float"`` (shown in ``GMap.storage()``).
    sort
        The data type τ it serves.
    width
        Number of float64 components per value.
    encode
        ``value -> sequence of width numbers``; may raise ``TypeError``/``ValueError``/
        ``DataError`` (or return ``None``) for values it does not represent.
    decode
        ``list of width Python floats -> value``.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import TWO_FACES_POINTS
    >>> c = choose_codec("point2D", TWO_FACES_POINTS.values())
    >>> c.name, c.sort, c.width, c.try_encode(TWO_FACES_POINTS["A"]), c.decode([1.0, 2.0])
    ('point2D/int', 'point2D', 2, (1.0, 2.0), Point(1, 2))
    """

    name: str
    sort: str
    width: int
    encode: Callable[[Any], Sequence[float] | None]
    decode: Callable[[list[float]], Any]

    def try_encode(self, value: Any) -> tuple[float, ...] | None:
        """The row for *value*, or ``None`` when the codec cannot round-trip it exactly.

        Exact means ``decode(encode(v))`` equals *v*, has its type and its ``repr``.

        Examples
        --------
        >>> from fractions import Fraction
        >>> from gmaprewrite.data.paper import Point
        >>> c = codecs_for("point2D")[1]
        >>> c.name, c.try_encode(Point(0, 1)), c.try_encode(Point(Fraction(1, 2), 1))
        ('point2D/int', (0.0, 1.0), None)
        """
        if value is None:
            return None
        try:
            row = self.encode(value)
            if row is None or len(row) != self.width:
                return None
            frow = tuple(float(x) for x in row)
            back = self.decode(list(frow))
        except (TypeError, ValueError, ArithmeticError, DataError, AttributeError):
            return None
        if type(back) is not type(value) or back != value or repr(back) != repr(value):
            return None
        return frow


# -- built-in codecs for the paper's sorts --------------------------------------------------


def _real_components(coords: Iterable[Any], kind: type) -> list[float] | None:
    out = []
    for c in coords:
        if type(c) is not kind:
            return None
        if kind is int and abs(c) > _MAX_EXACT_INT:
            return None
        if kind is float and not math.isfinite(c):
            return None
        out.append(float(c))
    return out


def _paper() -> Any:
    from ..data import paper

    return paper


def _coords_codec(sort: str, cls_name: str, dim: int, kind: type) -> Codec:
    conv: Callable[[float], Any] = float if kind is float else int

    def encode(v: Any) -> list[float] | None:
        cls = getattr(_paper(), cls_name)
        if type(v) is not cls or len(v.coords) != dim:
            return None
        return _real_components(v.coords, kind)

    def decode(row: list[float]) -> Any:
        cls = getattr(_paper(), cls_name)
        return cls(*(conv(x) for x in row))

    return Codec(f"{sort}/{kind.__name__}", sort, dim, encode, decode)


def _color_codec(kind: type) -> Codec:
    conv: Callable[[float], Any] = float if kind is float else int

    def encode(v: Any) -> list[float] | None:
        if type(v) is not _paper().Color:
            return None
        return _real_components((v.r, v.g, v.b), kind)

    def decode(row: list[float]) -> Any:
        return _paper().Color(*(conv(x) for x in row))

    return Codec(f"color/{kind.__name__}", "color", 3, encode, decode)


def _real_codec(kind: type) -> Codec:
    conv: Callable[[float], Any] = float if kind is float else int

    def encode(v: Any) -> list[float] | None:
        return _real_components((v,), kind)

    def decode(row: list[float]) -> Any:
        return conv(row[0])

    return Codec(f"real/{kind.__name__}", "real", 1, encode, decode)


_BUILTIN: dict[str, tuple[Codec, ...]] = {
    "point2D": (
        _coords_codec("point2D", "Point", 2, float),
        _coords_codec("point2D", "Point", 2, int),
    ),
    "point3D": (
        _coords_codec("point3D", "Point", 3, float),
        _coords_codec("point3D", "Point", 3, int),
    ),
    "vector2D": (
        _coords_codec("vector2D", "Vector", 2, float),
        _coords_codec("vector2D", "Vector", 2, int),
    ),
    "vector3D": (
        _coords_codec("vector3D", "Vector", 3, float),
        _coords_codec("vector3D", "Vector", 3, int),
    ),
    "color": (_color_codec(float), _color_codec(int)),
    "real": (_real_codec(float), _real_codec(int)),
}

_USER: dict[str, list[Codec]] = {}


def register_codec(
    sort: str | Codec,
    width: int | None = None,
    encode: Callable[[Any], Sequence[float] | None] | None = None,
    decode: Callable[[list[float]], Any] | None = None,
    *,
    name: str | None = None,
) -> Codec:
    """Register a numeric codec for *sort*; it is tried before the built-in ones.

    Either pass a :class:`Codec` or ``(sort, width, encode, decode)``.

    Examples
    --------
    >>> c = register_codec("temperature", 1, lambda v: [v.kelvin], lambda r: None)
    >>> c.name, codecs_for("temperature")[0] is c
    ('temperature/1', True)
    >>> _USER.pop("temperature") and None
    """
    if isinstance(sort, Codec):
        codec = sort
    else:
        if width is None or encode is None or decode is None or width < 1:
            raise EmbeddingError(
                "register_codec needs (sort, width ≥ 1, encode, decode) or a Codec"
            )
        codec = Codec(name or f"{sort}/{width}", sort, int(width), encode, decode)
    _USER.setdefault(codec.sort, []).insert(0, codec)
    return codec


def codecs_for(sort: str) -> tuple[Codec, ...]:
    """The codecs tried for *sort*, user ones first.

    Examples
    --------
    >>> [c.name for c in codecs_for("color")]
    ['color/float', 'color/int']
    >>> codecs_for("bool")
    ()
    """
    return tuple(_USER.get(sort, ())) + _BUILTIN.get(sort, ())


def choose_codec(sort: str, values: Iterable[Any]) -> Codec | None:
    """The first codec of *sort* that round-trips every value of *values* (``None``s are
    skipped), or ``None`` (object storage).  With no values, the first codec.

    Examples
    --------
    >>> from gmaprewrite.data.paper import BLUE, YELLOW, mix
    >>> choose_codec("color", [YELLOW, BLUE]).name
    'color/int'
    >>> mix(YELLOW, BLUE)                  # grey, with Fraction components: no exact codec
    Color(Fraction(1, 2), Fraction(1, 2), Fraction(1, 2))
    >>> choose_codec("color", [YELLOW, mix(YELLOW, BLUE)]) is None
    True
    >>> choose_codec("stiffness", [1.0]) is None            # no codec: object storage
    True
    """
    cands = list(codecs_for(sort))
    if not cands:
        return None
    seen: set[Any] = set()
    for v in values:
        if v is None:
            continue
        key = (type(v), repr(v))  # 1 == 1.0: equal values may still need other codecs
        if key in seen:
            continue
        seen.add(key)
        cands = [c for c in cands if c.try_encode(v) is not None]
        if not cands:
            return None
    return cands[0]


# -- text form of values (file formats) -------------------------------------------------------

_CLASSES: dict[str, Callable[..., Any]] = {"Fraction": Fraction}

#: Classes registered by upper layers, named here only to say what to import when a
#: file uses one before it is registered (this layer never imports them itself).
_PROVIDERS: dict[str, str] = {"Sym": "gmaprewrite.smt (the values of Z3 counterexamples)"}


def register_value_class(name: str, constructor: Callable[..., Any]) -> None:
    """Allow ``name(...)`` calls in value text read by :func:`text_to_value`.

    >>> register_value_class("Fraction", Fraction)

    Examples
    --------
    >>> from collections import namedtuple
    >>> Mass = namedtuple("Mass", "kg")
    >>> register_value_class("Mass", Mass)
    >>> text_to_value(value_to_text(Mass(2)))
    Mass(kg=2)
    >>> _CLASSES.pop("Mass") and None
    """
    _CLASSES[name] = constructor


def _classes() -> dict[str, Callable[..., Any]]:
    if "Point" not in _CLASSES:
        paper = _paper()
        from ..category.labels import Labels
        from ..data.multiset import Multiset

        _CLASSES.update(
            Point=paper.Point,
            Vector=paper.Vector,
            Color=paper.Color,
            Multiset=Multiset,
            Labels=Labels,
        )
    return _CLASSES


def _eval_node(node: ast.AST, depth: int = 0) -> Any:
    if depth > current().max_nesting:
        raise ValueError(f"nesting deeper than {current().max_nesting}")
    sub = depth + 1
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Tuple):
        return tuple(_eval_node(e, sub) for e in node.elts)
    if isinstance(node, ast.List):
        return [_eval_node(e, sub) for e in node.elts]
    if isinstance(node, ast.Set):
        return {_eval_node(e, sub) for e in node.elts}
    if isinstance(node, ast.Dict):
        return {_eval_node(k, sub): _eval_node(v, sub) for k, v in zip(node.keys, node.values)}  # type: ignore[arg-type]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval_node(node.operand, sub)
        if not isinstance(v, (int, float, complex)) or isinstance(v, bool):
            raise ValueError("unary sign on a non-number")
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
        cls = _classes().get(node.func.id)
        if cls is None:
            name = node.func.id
            fix = (
                f"import {_PROVIDERS[name]} before reading, which registers it"
                if name in _PROVIDERS
                else "register its class with gmaprewrite.gmap.codecs.register_value_class"
            )
            raise ValueError(f"unknown constructor {clip(name, 40)}; {fix}")
        args = [_eval_node(a, sub) for a in node.args]
        kwargs = {k.arg: _eval_node(k.value, sub) for k in node.keywords if k.arg is not None}
        if cls is Fraction:
            # Fraction("1e50000000") would compute 10**50000000: read the text exactly,
            # within the digit and exponent limits (gmaprewrite.limits)
            args = [exact_number(a) if isinstance(a, str) else a for a in args]
        return cls(*args, **kwargs)
    if isinstance(node, ast.Name) and node.id in ("inf", "nan"):
        return float(node.id)
    raise ValueError(f"unsupported syntax {type(node).__name__}")


_SIGNS = re.compile(r"(?:[-+~]\s*)+")
_BRACKETS = re.compile(r"[][(){}]")


def _nesting_problem(text: str) -> str | None:
    """Why *text* nests too deep for the value reader (checked before ``ast.parse``)."""
    lim = current().max_nesting
    for m in _SIGNS.finditer(text):
        run = m.group()
        if len(run) > lim and len(run) - sum(map(str.isspace, run)) > lim:
            return f"more than {lim} signs in a row at column {m.start() + 1}"
    depth = 0
    for m in _BRACKETS.finditer(text):
        depth += 1 if m.group() in "([{" else -1
        if depth > lim:
            return f"nesting deeper than {lim} at column {m.start() + 1}"
    return None


def text_to_value(text: str) -> Any:
    """Read a value written by :func:`value_to_text`.

    Raises :class:`~gmaprewrite.errors.DataError` (a ``ValueError``, with the reason)
    on anything else, and on texts above the limits of :mod:`gmaprewrite.limits`
    (nesting, digits, exponents).

    Examples
    --------
    >>> text_to_value("Color(1, Fraction(1, 2), 0)")
    Color(1, Fraction(1, 2), 0)
    >>> text_to_value("__import__('os')")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DataError: cannot read value "__import__('os')": unknown constructor __import__; register its class with gmaprewrite.gmap.codecs.register_value_class
    >>> text_to_value('Fraction("1e50000000")')
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DataError: cannot read value 'Fraction("1e50000000")': '1e50000000': exponent 50000000 is above the limit 1000 (gmaprewrite.limits)
    """
    t = text.strip()
    if len(t) > current().max_value_chars:
        raise DataError(
            f"cannot read value {clip(t, 60)!r}: longer than {current().max_value_chars} "
            "characters (gmaprewrite.limits)"
        )
    try:
        problem = _nesting_problem(t)
        if problem:
            raise ValueError(problem)
        tree = ast.parse(t, mode="eval")
        return _eval_node(tree.body)
    except (SyntaxError, ValueError, TypeError, DataError, ArithmeticError) as exc:
        raise DataError(f"cannot read value {clip(t)!r}: {clip(str(exc))}") from None
    except (RecursionError, MemoryError):
        raise DataError(f"cannot read value {clip(t)!r}: it nests too deep") from None


def value_to_text(value: Any) -> str:
    """The text of *value* (its ``repr``), checked to read back equal.

    Raises :class:`EmbeddingError` when the value has no readable text form (register
    its class with :func:`register_value_class`).

    Examples
    --------
    >>> value_to_text((1, 2.5, "x"))
    "(1, 2.5, 'x')"
    """
    text = repr(value)
    if "\n" in text:
        raise EmbeddingError(f"value {value!r} has a multi-line repr; it cannot be written")
    try:
        back = text_to_value(text)
    except ValueError as exc:
        raise EmbeddingError(
            f"value {value!r} cannot be written as text ({exc}); register its class with "
            "gmaprewrite.gmap.codecs.register_value_class"
        ) from None
    if back != value:
        raise EmbeddingError(f"value {value!r} does not read back equal from its repr {text!r}")
    return text


# -- values of the declared sort ---------------------------------------------------------------

_EXACT_SORTS = {
    "point2D": ("Point", 2),
    "point3D": ("Point", 3),
    "vector2D": ("Vector", 2),
    "vector3D": ("Vector", 3),
}


def _number_problem(x: Any, allow_nonfinite: bool) -> str | None:
    if isinstance(x, bool) or not isinstance(x, (int, float, Fraction)):
        import numbers

        if isinstance(x, bool) or not isinstance(x, numbers.Real):
            return f"{clip(repr(x), 60)} is not a number"
    if not allow_nonfinite and isinstance(x, float) and not math.isfinite(x):
        return f"{x!r} is not finite"
    return None


def sort_problem(sort: str, value: Any, *, allow_nonfinite: bool | None = None) -> str | None:
    """Why *value* is not a value of the exact sort *sort*, or ``None``.

    The exact sorts are the paper's: ``real`` (a number), ``point2D`` / ``point3D``
    (a :class:`~gmaprewrite.data.paper.Point` with 2 / 3 coordinates), ``vector2D`` /
    ``vector3D``, ``color`` and ``bool``; their numbers must be finite (NaN and ±inf
    are refused unless *allow_nonfinite*, by default
    :func:`gmaprewrite.limits.current`'s).  Any other sort is the user's: every
    value is accepted.  A symbolic value (an object whose ``sort`` attribute is
    *sort*, e.g. the solver's ``Sym``) is accepted in any sort.

    Examples
    --------
    >>> from gmaprewrite.data.paper import Point
    >>> sort_problem("point2D", Point(1, 2)) is None, sort_problem("density", "hello")
    (True, None)
    >>> sort_problem("point2D", "hello")
    "'hello' is not a point2D (a Point with 2 coordinates)"
    >>> sort_problem("point2D", Point(float("nan"), 0))
    'coordinate 0 of Point(nan, 0): nan is not finite'
    >>> sort_problem("real", float("-inf")), sort_problem("real", float("inf"), allow_nonfinite=True)
    ('-inf is not finite', None)
    """
    if value is None or getattr(value, "sort", None) == sort:
        return None
    allow = current().allow_nonfinite if allow_nonfinite is None else allow_nonfinite
    if sort in _EXACT_SORTS:
        cls_name, dim = _EXACT_SORTS[sort]
        cls = getattr(_paper(), cls_name)
        if type(value) is not cls or len(value.coords) != dim:
            return f"{clip(repr(value), 80)} is not a {sort} (a {cls_name} with {dim} coordinates)"
        for k, c in enumerate(value.coords):
            p = _number_problem(c, allow)
            if p:
                return f"coordinate {k} of {clip(repr(value), 80)}: {p}"
        return None
    if sort == "real":
        return _number_problem(value, allow)
    if sort == "color":
        if type(value) is not _paper().Color:
            return f"{clip(repr(value), 80)} is not a color (a Color)"
        for name in ("r", "g", "b"):
            p = _number_problem(getattr(value, name), allow)
            if p:
                return f"component {name} of {clip(repr(value), 80)}: {p}"
        return None
    if sort == "bool" and not isinstance(value, bool):
        return f"{clip(repr(value), 80)} is not a bool"
    return None


def is_exact_sort(sort: str) -> bool:
    """True for the sorts whose values :func:`sort_problem` checks.

    Examples
    --------
    >>> is_exact_sort("point2D"), is_exact_sort("density")
    (True, False)
    """
    return sort in _EXACT_SORTS or sort in ("real", "color", "bool")

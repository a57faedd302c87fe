"""The paper's data types: points, vectors, colours and their functions (§3.4, §9).

Sorts of :data:`PAPER_SIGNATURE`:

========== ================================================ ============================
sort       carrier                                          examples
========== ================================================ ============================
real       int, Fraction, float (not bool)                  masses m, stiffnesses k,
                                                            rest lengths l0, scalars
point2D    :class:`Point` with 2 coordinates                positions ``pos``
vector2D   :class:`Vector` with 2 coordinates               translations, forces ``F``
point3D    :class:`Point` with 3 coordinates
vector3D   :class:`Vector` with 3 coordinates
color      :class:`Color` (r, g, b) in [0, 1]               ``col``
========== ================================================ ============================

plus the multiset sorts ``point2D•`` etc.  Functions, for D in {2D, 3D}:

- ``+ : pointD × vectorD → pointD`` (translation), ``+ : vectorD × vectorD → vectorD``;
- ``- : pointD × pointD → vectorD``, ``- : pointD × vectorD → pointD``,
  ``- : vectorD × vectorD → vectorD``, ``- : vectorD → vectorD``;
- ``* : real × vectorD → vectorD``, ``* : vectorD × real → vectorD``,
  ``/ : vectorD × real → vectorD`` (scalar operations);
- ``vec : pointD × pointD → vectorD`` — ``vec(p, q) = q − p``, the vector *from p to q*.
  This is the argument order of Fig 43: ``a.pos + vec(bary(pos⟨0 1⟩(a)), a.pos) / 2``
  moves a away from the barycentre (by half the barycentre-to-a vector);
- ``center : pointD × pointD → pointD`` — the midpoint (p + q) / 2 (Figs 24b, 42, 45);
- ``bary : pointD• → pointD`` — the barycentre (mean) of a non-empty multiset of
  points, each counted with its multiplicity (Fig 27);
- ``sprF : pointD × real × pointD × real × real × real → vectorD`` — see :func:`sprF`;
- ``norm : vectorD → real`` (may be irrational, hence float), ``dot : vectorD × vectorD →
  real``, ``sum : vectorD• → vectorD``;
- constructors ``point2D(x, y)``, ``vector2D(x, y)``, ``point3D(x, y, z)``,
  ``vector3D(x, y, z)``;

and ``+ - * /`` (and unary ``-``) on ``real``; ``mix : color × color → color`` (the
component-wise average, Figs 2, 26, 31); ``color : real × real × real → color``; the
named constants ``red green blue yellow cyan magenta white black grey : → color``.

Arithmetic is **exact** when the inputs are ints or Fractions (``/`` gives a Fraction,
integral Fractions are normalised to int); floats propagate as floats.  The value
classes are frozen, hashable and ordered (so multisets of them iterate canonically).

Users add their own sorts and functions with :func:`paper_algebra` (or
``PAPER_ALGEBRA.extend(...)``).

Examples
--------
>>> a, b = Point(0, 0), Point(3, 1)
>>> vec(a, b), center(a, b), a + Vector(1, 1) / 2
(Vector(3, 1), Point(Fraction(3, 2), Fraction(1, 2)), Point(Fraction(1, 2), Fraction(1, 2)))
>>> print(mix(YELLOW, BLUE)), print(mix(RED, RED)), print(mix(RED, WHITE))
grey
red
color(1, 1/2, 1/2)
(None, None, None)
>>> bary(Multiset([Point(0, 0), Point(2, 0), Point(1, 3)]))
Point(1, 1)
>>> from gmaprewrite.data.terms import App, Var
>>> p, v = Var("p", "point2D"), Var("v", "vector2D")
>>> PAPER_ALGEBRA.evaluate(App("+", (p, v)), {"p": Point(1, 2), "v": Vector(10, 0)})
Point(11, 2)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, ClassVar

from ..errors import DataError
from ..limits import current as current_limits
from .algebra import Algebra, Carrier, with_rows_kernel
from .multiset import Multiset
from .signature import FunctionSymbol, Signature

__all__ = [
    "BLACK",
    "BLUE",
    "COLOR_NAMES",
    "CYAN",
    "GREEN",
    "GREY",
    "MAGENTA",
    "PAPER_ALGEBRA",
    "PAPER_SIGNATURE",
    "RED",
    "WHITE",
    "YELLOW",
    "Color",
    "Point",
    "Vector",
    "bary",
    "center",
    "is_real",
    "mix",
    "paper_algebra",
    "paper_signature",
    "sprF",
    "spring_force_numpy",
    "vec",
]

Number = int | Fraction | float


# -- exact scalar arithmetic -----------------------------------------------------------


def is_real(value: Any) -> bool:
    """Carrier predicate of ``real``: a real number that is not a bool.

    Examples
    --------
    >>> from fractions import Fraction
    >>> is_real(2), is_real(Fraction(1, 3)), is_real(0.5), is_real(True), is_real("1")
    (True, True, True, False, False)
    """
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _num(value: Any, what: str) -> Number:
    if not is_real(value):
        raise DataError(f"{what} is {value!r}; it must be a real number (int, Fraction, float)")
    if isinstance(value, Fraction):
        return value.numerator if value.denominator == 1 else value
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Rational):
        return _num(Fraction(value.numerator, value.denominator), what)
    return float(value)


def _norm_exact(value: Number) -> Number:
    if isinstance(value, Fraction) and value.denominator == 1:
        return value.numerator
    return value


def _div(a: Number, b: Number) -> Number:
    if isinstance(a, (int, Fraction)) and isinstance(b, (int, Fraction)):
        return _norm_exact(Fraction(a) / b)
    return a / b


def _fmt(x: Number) -> str:
    return str(x)


# -- value classes ---------------------------------------------------------------------


class _Coordinates:
    """What :class:`Point` and :class:`Vector` share: 2 or 3 exact or float coordinates
    (``_kind`` names the class in messages)."""

    coords: tuple[Number, ...]
    _kind: ClassVar[str]
    _what: ClassVar[tuple[str, ...]]  # what _num's messages call each coordinate

    def __init_subclass__(cls, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        cls._what = tuple(f"coordinate {k} of a {cls._kind}" for k in range(3))

    def __init__(self, *coords: Any) -> None:
        if len(coords) == 1 and isinstance(coords[0], (tuple, list)):
            coords = tuple(coords[0])
        if len(coords) not in (2, 3):
            cls = type(self).__name__
            raise DataError(
                f"{cls}{coords!r}: a {self._kind} has 2 or 3 coordinates, write {cls}(x, y) "
                f"or {cls}(x, y, z)"
            )
        what = self._what
        object.__setattr__(self, "coords", tuple(_num(c, what[k]) for k, c in enumerate(coords)))

    @property
    def dim(self) -> int:
        """2 or 3."""
        return len(self.coords)

    @property
    def x(self) -> Number:
        return self.coords[0]

    @property
    def y(self) -> Number:
        return self.coords[1]

    @property
    def z(self) -> Number:
        if self.dim < 3:
            raise DataError(f"{self!r} is a 2D {self._kind}: it has no z coordinate")
        return self.coords[2]

    def _same_dim(self, other: Point | Vector, op: str) -> None:
        if other.dim != self.dim:
            raise DataError(
                f"{self!r} {op} {other!r}: dimensions {self.dim} and {other.dim} differ"
            )

    def to_numpy(self) -> Any:
        """The coordinates as a float ``numpy`` array.

        Examples
        --------
        >>> Point(1, 2).to_numpy().tolist(), Point(0, 0, 1).dim
        ([1.0, 2.0], 3)
        """
        import numpy as np

        return np.array([float(c) for c in self.coords])


@dataclass(frozen=True, order=True, init=False)
class Point(_Coordinates):
    """A point of the plane or of space: ``Point(x, y)`` or ``Point(x, y, z)``.

    Examples
    --------
    >>> p = Point(1, Fraction(1, 2))
    >>> p, str(p), p.x, p.dim
    (Point(1, Fraction(1, 2)), '(1, 1/2)', 1, 2)
    >>> p - Point(0, 0), p - Vector(1, 1)
    (Vector(1, Fraction(1, 2)), Point(0, Fraction(-1, 2)))
    """

    coords: tuple[Number, ...]
    _kind = "point"

    def __add__(self, other: object) -> Point:
        if not isinstance(other, Vector):
            return NotImplemented
        self._same_dim(other, "+")
        return Point(*(a + b for a, b in zip(self.coords, other.coords)))

    def __sub__(self, other: object) -> Any:
        if isinstance(other, Point):
            self._same_dim(other, "-")
            return Vector(*(a - b for a, b in zip(self.coords, other.coords)))
        if isinstance(other, Vector):
            self._same_dim(other, "-")
            return Point(*(a - b for a, b in zip(self.coords, other.coords)))
        return NotImplemented

    def __repr__(self) -> str:
        return "Point(" + ", ".join(repr(c) for c in self.coords) + ")"

    def __str__(self) -> str:
        return "(" + ", ".join(_fmt(c) for c in self.coords) + ")"


@dataclass(frozen=True, order=True, init=False)
class Vector(_Coordinates):
    """A vector of the plane or of space: ``Vector(x, y)`` or ``Vector(x, y, z)``.

    Examples
    --------
    >>> u = Vector(1, 2)
    >>> u + u, -u, 2 * u, u * 2, u / 4, u.dot(u)
    (Vector(2, 4), Vector(-1, -2), Vector(2, 4), Vector(2, 4), Vector(Fraction(1, 4), Fraction(1, 2)), 5)
    >>> str(u)
    '⟨1, 2⟩'
    """

    coords: tuple[Number, ...]
    _kind = "vector"

    @classmethod
    def zero(cls, dim: int = 2) -> Vector:
        """The null vector of dimension *dim*."""
        return cls(*([0] * dim))

    def __add__(self, other: object) -> Any:
        if isinstance(other, Vector):
            self._same_dim(other, "+")
            return Vector(*(a + b for a, b in zip(self.coords, other.coords)))
        return NotImplemented

    def __sub__(self, other: object) -> Vector:
        if not isinstance(other, Vector):
            return NotImplemented
        self._same_dim(other, "-")
        return Vector(*(a - b for a, b in zip(self.coords, other.coords)))

    def __neg__(self) -> Vector:
        return Vector(*(-a for a in self.coords))

    def __mul__(self, k: object) -> Vector:
        if not is_real(k):
            return NotImplemented
        kk = _num(k, "a scalar")
        return Vector(*(a * kk for a in self.coords))

    __rmul__ = __mul__

    def __truediv__(self, k: object) -> Vector:
        if not is_real(k):
            return NotImplemented
        kk = _num(k, "a scalar")
        if kk == 0:
            raise ZeroDivisionError(f"{self!r} / 0: division of a vector by zero")
        return Vector(*(_div(a, kk) for a in self.coords))

    def dot(self, other: Vector) -> Number:
        """The scalar product.

        Examples
        --------
        >>> Vector(1, 2).dot(Vector(3, -1)), Vector(3, 4).norm2(), Vector(3, 4).norm()
        (1, 25, 5)
        """
        self._same_dim(other, "·")
        return _norm_exact(sum((a * b for a, b in zip(self.coords, other.coords)), 0))

    def norm2(self) -> Number:
        """The squared Euclidean norm (exact for exact coordinates)."""
        return self.dot(self)

    def norm(self) -> Number:
        """The Euclidean norm: exact when it is rational, a float otherwise."""
        return _sqrt(self.norm2())

    def __repr__(self) -> str:
        return "Vector(" + ", ".join(repr(c) for c in self.coords) + ")"

    def __str__(self) -> str:
        return "⟨" + ", ".join(_fmt(c) for c in self.coords) + "⟩"


def _sqrt(x: Number) -> Number:
    """√x, exact when x is the square of a rational, a float otherwise."""
    if x < 0:
        raise DataError(f"square root of the negative number {x}")
    if isinstance(x, (int, Fraction)):
        f = Fraction(x)
        n, d = math.isqrt(f.numerator), math.isqrt(f.denominator)
        if n * n == f.numerator and d * d == f.denominator:
            return _norm_exact(Fraction(n, d))
    return math.sqrt(x)


@dataclass(frozen=True, order=True, init=False)
class Color:
    """An RGB colour, components in [0, 1]; named colours print by their name.

    Examples
    --------
    >>> Color(1, 1, 0) == YELLOW, str(YELLOW), repr(YELLOW)
    (True, 'yellow', 'Color(1, 1, 0)')
    >>> Color(2, 0, 0)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DataError: component r=2 of Color(2, 0, 0) is outside [0, 1]; ...
    """

    r: Number
    g: Number
    b: Number

    def __init__(self, r: Any, g: Any, b: Any) -> None:
        comps = []
        for name, c in (("r", r), ("g", g), ("b", b)):
            v = _num(c, f"component {name} of a colour")
            if not 0 <= v <= 1:
                raise DataError(
                    f"component {name}={v} of Color({r!r}, {g!r}, {b!r}) is outside [0, 1]; "
                    "colour components are fractions of full intensity"
                )
            comps.append(v)
        object.__setattr__(self, "r", comps[0])
        object.__setattr__(self, "g", comps[1])
        object.__setattr__(self, "b", comps[2])

    @property
    def name(self) -> str | None:
        """The colour's name when it is one of :data:`COLOR_NAMES`.

        Examples
        --------
        >>> YELLOW.name, mix(YELLOW, BLUE).name, Color(1, 0.5, 0).name is None
        ('yellow', 'grey', True)
        """
        return _NAME_OF.get(self)

    def __repr__(self) -> str:
        return f"Color({self.r!r}, {self.g!r}, {self.b!r})"

    def __str__(self) -> str:
        n = self.name
        return n if n is not None else f"color({_fmt(self.r)}, {_fmt(self.g)}, {_fmt(self.b)})"


RED = Color(1, 0, 0)
GREEN = Color(0, 1, 0)
BLUE = Color(0, 0, 1)
YELLOW = Color(1, 1, 0)
CYAN = Color(0, 1, 1)
MAGENTA = Color(1, 0, 1)
WHITE = Color(1, 1, 1)
BLACK = Color(0, 0, 0)
GREY = Color(Fraction(1, 2), Fraction(1, 2), Fraction(1, 2))

#: The named colours, also declared as constants ``red : → color`` … in the signature.
COLOR_NAMES: dict[str, Color] = {
    "red": RED,
    "green": GREEN,
    "blue": BLUE,
    "yellow": YELLOW,
    "cyan": CYAN,
    "magenta": MAGENTA,
    "white": WHITE,
    "black": BLACK,
    "grey": GREY,
}
_NAME_OF: dict[Color, str] = {c: n for n, c in COLOR_NAMES.items()}


# -- rows kernels: the float specialisations of the functions below ----------------------
# (gmaprewrite.data.algebra.with_rows_kernel: the same float operations in the same
# order as the implementation on float coordinates; property-tested equal to it in
# tests/data/test_kernels.py).  A point, vector or colour is a tuple of floats, a
# multiset a list of them in its canonical (sorted) order.


def _r_plus(a: Any, b: Any) -> Any:
    if type(a) is tuple:
        return tuple([x + y for x, y in zip(a, b)])
    return a + b


def _r_minus(*args: Any) -> Any:
    if len(args) == 1:
        a = args[0]
        return tuple([-x for x in a]) if type(a) is tuple else -a
    a, b = args
    if type(a) is tuple:
        return tuple([x - y for x, y in zip(a, b)])
    return a - b


def _r_times(a: Any, b: Any) -> Any:
    if type(a) is tuple:
        return tuple([x * b for x in a])
    if type(b) is tuple:
        return tuple([a * x for x in b])
    return a * b


def _r_divide(a: Any, b: Any) -> Any:
    if b == 0:
        raise ZeroDivisionError("division by zero")
    if type(a) is tuple:
        return tuple([x / b for x in a])
    return a / b


def _r_vec(p: Any, q: Any) -> Any:
    return tuple([b - a for a, b in zip(p, q)])


def _r_center(p: Any, q: Any) -> Any:
    return tuple([a + (b - a) / 2 for a, b in zip(p, q)])


def _r_midpoint(p: Any, q: Any) -> Any:
    # (p + q)/2 per coordinate: the kernel of the modeller's exactly commutative center
    # (gmaprewrite.orbitrules.algebra.center), kept here beside the paper's kernels
    if len(p) == 3:
        a0, a1, a2 = p
        b0, b1, b2 = q
        return ((a0 + b0) / 2, (a1 + b1) / 2, (a2 + b2) / 2)
    return tuple([(a + b) / 2 for a, b in zip(p, q)])


def _r_bary(ms: Any) -> Any:
    n = len(ms)
    if not n:
        raise DataError("bary of the empty multiset ⟦⟧ is undefined")
    return tuple([sum([p[k] for p in ms], 0) / n for k in range(len(ms[0]))])


def _r_mix(a: Any, b: Any) -> Any:
    out = tuple([(x + y) / 2 for x, y in zip(a, b)])
    for v in out:
        if not 0 <= v <= 1:
            raise DataError(f"mix: component {v} outside [0, 1]")
    return out


def _r_dot(a: Any, b: Any) -> Any:
    return sum([x * y for x, y in zip(a, b)], 0)


def _r_norm(a: Any) -> Any:
    n2 = _r_dot(a, a)
    if n2 < 0:
        raise DataError(f"square root of the negative number {n2}")
    return math.sqrt(n2)


def _r_sprF(pa: Any, ma: Any, pb: Any, mb: Any, k: Any, l0: Any) -> Any:
    d = tuple([x - y for x, y in zip(pb, pa)])
    length = _r_norm(d)
    if length == 0:
        raise DataError("sprF: the particles coincide; the spring direction is undefined")
    scale = k * (length - l0) / length
    return tuple([x * scale for x in d])


def _r_sum(vs: Any) -> Any:
    if not vs:
        raise DataError("sum of the empty multiset ⟦⟧: its dimension is unknown")
    total = vs[0]
    for v in vs[1:]:
        total = tuple([x + y for x, y in zip(total, v)])
    return total


#: The stock rows kernels by name: the names under which the engine's vectorised and
#: generated paths keep their numpy and inline versions of these very operations
#: (:meth:`gmaprewrite.engine.terms.TermCompiler.kernel`).
STOCK_KERNELS: dict[str, Any] = {
    "+": _r_plus,
    "-": _r_minus,
    "*": _r_times,
    "/": _r_divide,
    "vec": _r_vec,
    "center": _r_center,
    "midpoint": _r_midpoint,
    "bary": _r_bary,
    "mix": _r_mix,
    "sprF": _r_sprF,
    "norm": _r_norm,
    "dot": _r_dot,
    "sum": _r_sum,
}


# -- the paper's functions -------------------------------------------------------------


@with_rows_kernel(_r_vec)
def vec(p: Point, q: Point) -> Vector:
    """``vec(p, q) = q − p``: the vector from *p* to *q* (Fig 43's order).

    Examples
    --------
    >>> vec(Point(1, 1), Point(4, 5))
    Vector(3, 4)
    """
    if not (isinstance(p, Point) and isinstance(q, Point)):
        raise DataError(f"vec({p!r}, {q!r}): both arguments must be points")
    return q - p


@with_rows_kernel(_r_center)
def center(p: Point, q: Point) -> Point:
    """The midpoint of *p* and *q* (``center`` of §3.4, Figs 24b, 42, 45).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import TWO_FACES_POINTS as P
    >>> center(P["B"], P["C"]), center(P["B"], P["D"])       # midpoints of edges B–C and B–D
    (Point(1, 1), Point(0, Fraction(1, 2)))
    """
    if not (isinstance(p, Point) and isinstance(q, Point)):
        raise DataError(f"center({p!r}, {q!r}): both arguments must be points")
    return p + vec(p, q) / 2


@with_rows_kernel(_r_bary)
def bary(points: Multiset) -> Point:
    """The barycentre of a non-empty multiset of points, multiplicities counted (§3.4).

    Examples
    --------
    >>> bary(Multiset([Point(0, 0), Point(0, 0), Point(3, 0)]))
    Point(1, 0)
    """
    if not isinstance(points, Multiset):
        raise DataError(f"bary({points!r}): the argument must be a Multiset of points")
    pts = list(points)
    if not pts:
        raise DataError("bary of the empty multiset ⟦⟧ is undefined")
    if not all(isinstance(p, Point) for p in pts):
        raise DataError(f"bary({points}): every element must be a Point")
    dim = pts[0].dim
    if any(p.dim != dim for p in pts):
        raise DataError(f"bary({points}): the points have different dimensions")
    total = [sum((p.coords[k] for p in pts), 0) for k in range(dim)]
    return Point(*(_div(t, len(pts)) for t in total))


@with_rows_kernel(_r_mix)
def mix(c1: Color, c2: Color) -> Color:
    """The average colour of *c1* and *c2*, component-wise (§3.4, Figs 2, 26, 31).

    Examples
    --------
    >>> mix(RED, BLUE)
    Color(Fraction(1, 2), 0, Fraction(1, 2))
    """
    if not (isinstance(c1, Color) and isinstance(c2, Color)):
        raise DataError(f"mix({c1!r}, {c2!r}): both arguments must be colours")
    return Color(_div(c1.r + c2.r, 2), _div(c1.g + c2.g, 2), _div(c1.b + c2.b, 2))


@with_rows_kernel(_r_sprF)
def sprF(pos_a: Point, m_a: Number, pos_b: Point, m_b: Number, k: Number, l0: Number) -> Vector:
    """The stretch-spring force on particle a from the spring a–b (Hooke; paper §9.2).

    With ``d = pos_b − pos_a`` and ``L = |d|``::

        sprF = k · (L − l0) · d / L

    i.e. a spring stretched beyond its rest length ``l0`` (L > l0) pulls a towards b,
    a compressed one pushes a away; the magnitude is ``k·|L − l0|``.  The masses
    ``m_a`` and ``m_b`` are part of the paper's profile (Fig 46 passes them) and are
    checked to be reals, but Hooke's force does not depend on them (accelerations
    F/m are the integrator's business).  The result is exact when L is rational
    (e.g. axis-aligned springs with exact coordinates), a float otherwise.
    :func:`spring_force_numpy` computes the same formula on arrays.

    Raises
    ------
    DataError
        When the two particles coincide (L = 0): the spring direction is undefined.

    Examples
    --------
    >>> sprF(Point(0, 0), 1, Point(3, 4), 1, 2, 4)
    Vector(Fraction(6, 5), Fraction(8, 5))
    >>> sprF(Point(0, 0), 1, Point(1, 0), 1, 10, 2)
    Vector(-10, 0)
    """
    if not (isinstance(pos_a, Point) and isinstance(pos_b, Point)):
        raise DataError(f"sprF: positions must be points, got {pos_a!r} and {pos_b!r}")
    for what, v in (("m_a", m_a), ("m_b", m_b), ("k", k), ("l0", l0)):
        _num(v, f"sprF argument {what}")
    d = pos_b - pos_a
    length = d.norm()
    if length == 0:
        raise DataError(
            f"sprF: the particles coincide at {pos_a}; the spring direction is undefined"
        )
    scale = _div(_num(k, "k") * (length - _num(l0, "l0")), length)
    return d * scale


def spring_force_numpy(pos_a: Any, m_a: Any, pos_b: Any, m_b: Any, k: Any, l0: Any) -> Any:
    """:func:`sprF` on ``numpy`` arrays: positions of shape ``(..., dim)``, scalars broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> spring_force_numpy(np.array([[0., 0.]]), 1, np.array([[3., 4.]]), 1, 2, 4).tolist()
    [[1.2, 1.6]]
    """
    import numpy as np

    a = np.asarray(pos_a, dtype=float)
    b = np.asarray(pos_b, dtype=float)
    d = b - a
    length = np.linalg.norm(d, axis=-1, keepdims=True)
    k_ = np.asarray(k, dtype=float)[..., None] if np.ndim(k) else float(k)
    l0_ = np.asarray(l0, dtype=float)[..., None] if np.ndim(l0) else float(l0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return k_ * (length - l0_) * d / length


# -- the signature and algebra ---------------------------------------------------------


def _finite(xs: Iterable[Any]) -> bool:
    """Every number of *xs* finite — or NaN / ±inf allowed by
    :func:`gmaprewrite.limits.limits` ``(allow_nonfinite=True)``."""
    for x in xs:
        if isinstance(x, float) and not math.isfinite(x):
            return current_limits().allow_nonfinite
    return True


def _is_real_value(v: Any) -> bool:
    return is_real(v) and _finite((v,))


_is_real_value.__name__ = "finite real number"


def _is_color_value(v: Any) -> bool:
    return isinstance(v, Color) and _finite((v.r, v.g, v.b))


_is_color_value.__name__ = "Color"


def _is_point(dim: int) -> Any:
    def pred(v: Any) -> bool:
        return isinstance(v, Point) and v.dim == dim and _finite(v.coords)

    pred.__name__ = f"Point with {dim} finite coordinates"
    return pred


def _is_vector(dim: int) -> Any:
    def pred(v: Any) -> bool:
        return isinstance(v, Vector) and v.dim == dim and _finite(v.coords)

    pred.__name__ = f"Vector with {dim} finite coordinates"
    return pred


def _profiles() -> list[str]:
    fs = [
        "+ : real × real → real",
        "- : real × real → real",
        "* : real × real → real",
        "/ : real × real → real",
        "- : real → real",
    ]
    for d in ("2D", "3D"):
        p, v = f"point{d}", f"vector{d}"
        fs += [
            f"+ : {p} × {v} → {p}",
            f"+ : {v} × {v} → {v}",
            f"- : {p} × {p} → {v}",
            f"- : {p} × {v} → {p}",
            f"- : {v} × {v} → {v}",
            f"- : {v} → {v}",
            f"* : real × {v} → {v}",
            f"* : {v} × real → {v}",
            f"/ : {v} × real → {v}",
            f"vec : {p} × {p} → {v}",
            f"center : {p} × {p} → {p}",
            f"bary : {p}• → {p}",
            f"sprF : {p} × real × {p} × real × real × real → {v}",
            f"norm : {v} → real",
            f"dot : {v} × {v} → real",
            f"sum : {v}• → {v}",
        ]
    fs += [
        "point2D : real × real → point2D",
        "vector2D : real × real → vector2D",
        "point3D : real × real × real → point3D",
        "vector3D : real × real × real → vector3D",
        "mix : color × color → color",
        "color : real × real × real → color",
    ]
    fs += [f"{name} : → color" for name in COLOR_NAMES]
    return fs


_SORTS = ["real", "point2D", "vector2D", "point3D", "vector3D", "color"]


def paper_signature(
    extra_sorts: Iterable[str] = (), extra_functions: Iterable[FunctionSymbol | str] = ()
) -> Signature:
    """The signature of the paper's examples, optionally extended.

    Examples
    --------
    >>> sig = paper_signature(["density"], ["dens : point2D → density"])
    >>> sig.has_sort("density"), len(sig.profiles("+"))
    (True, 5)
    """
    return Signature(_SORTS, _profiles()).extend(extra_sorts, extra_functions)


@with_rows_kernel(_r_plus)
def _plus(a: Any, b: Any) -> Any:
    return _norm_exact(a + b) if is_real(a) and is_real(b) else a + b


@with_rows_kernel(_r_minus)
def _minus(*args: Any) -> Any:
    if len(args) == 1:
        return -args[0]
    a, b = args
    return _norm_exact(a - b) if is_real(a) and is_real(b) else a - b


@with_rows_kernel(_r_times)
def _times(a: Any, b: Any) -> Any:
    return _norm_exact(a * b) if is_real(a) and is_real(b) else a * b


@with_rows_kernel(_r_divide)
def _divide(a: Any, b: Any) -> Any:
    if isinstance(a, Vector):
        return a / b
    if b == 0:
        raise ZeroDivisionError(f"{a} / 0: division by zero")
    return _div(a, b)


@with_rows_kernel(_r_sum)
def _sum_vectors(vs: Multiset) -> Vector:
    items = list(vs)
    if not items:
        raise DataError("sum of the empty multiset ⟦⟧: its dimension is unknown")
    total = items[0]
    for v in items[1:]:
        total = total + v
    return total


@with_rows_kernel(_r_norm)
def _norm(v: Vector) -> Number:
    return v.norm()


@with_rows_kernel(_r_dot)
def _dot(u: Vector, v: Vector) -> Number:
    return u.dot(v)


_CARRIERS: dict[str, Carrier] = {
    "real": _is_real_value,
    "point2D": _is_point(2),
    "vector2D": _is_vector(2),
    "point3D": _is_point(3),
    "vector3D": _is_vector(3),
    "color": _is_color_value,
}

_FUNCTIONS: dict[str | FunctionSymbol, Any] = {
    "+": _plus,
    "-": _minus,
    "*": _times,
    "/": _divide,
    "vec": vec,
    "center": center,
    "bary": bary,
    "sprF": sprF,
    "norm": _norm,
    "dot": _dot,
    "sum": _sum_vectors,
    "point2D": Point,
    "vector2D": Vector,
    "point3D": Point,
    "vector3D": Vector,
    "mix": mix,
    "color": Color,
    **COLOR_NAMES,
}


def paper_algebra(
    *,
    sorts: Mapping[str, Carrier] | None = None,
    symbols: Iterable[FunctionSymbol | str] = (),
    functions: Mapping[str | FunctionSymbol, Any] | None = None,
    strict: bool = True,
) -> Algebra:
    """The algebra of the paper's examples, optionally extended with the user's own.

    Parameters
    ----------
    sorts
        Extra sorts with their carriers.
    symbols
        Extra function symbols or profile strings.
    functions
        Implementations of the extra symbols (may also override built-in ones).

    Examples
    --------
    >>> alg = paper_algebra(symbols=["orange : → color", "half : real → real"],
    ...                     functions={"orange": Color(1, Fraction(1, 2), 0),
    ...                                "half": lambda x: x / 2})
    >>> alg.apply("mix", (alg.apply("orange", ()), RED))
    Color(1, Fraction(1, 4), 0)
    """
    base = Algebra(paper_signature(), _CARRIERS, _FUNCTIONS, strict=strict)
    if not sorts and not symbols and not functions:
        return base
    return base.extend(sorts=sorts, symbols=tuple(symbols), functions=functions)


#: The paper's signature (sorts real, point2D, vector2D, point3D, vector3D, color).
PAPER_SIGNATURE: Signature = paper_signature()
#: The paper's algebra over :data:`PAPER_SIGNATURE`.
PAPER_ALGEBRA: Algebra = paper_algebra()

"""The modeller's algebra: the paper's data types plus what subdivision schemes need.

:data:`MODELLER_ALGEBRA` extends :data:`gmaprewrite.data.PAPER_ALGEBRA` (the user
algebra of the paper, §3.4 and §9) with

- ``bag : τ → τ•`` and ``union : τ• × τ• → τ•`` for every sort τ — the multiset
  constructors into which a :class:`~gmaprewrite.orbitrules.terms.Gather` unfolds, so
  that an unfolded rule is an ordinary rule scheme over Ω_Map (Def 7);
- ``cc_vertex : p × p• × p• → p`` — Catmull–Clark's vertex point
  (F̄ + 2R̄ + (k − 3)S)/k from the old position S, the face points around it and the
  midpoints of the k edges around it;
- ``center`` re-implemented as (p + q)/2 coordinate-wise, exactly commutative in
  floating point (see :func:`center`);
- ``loop_vertex : p × p• → p`` — Loop's vertex point (1 − kβ)S + βΣ neighbours, with
  Warren's β = 3/(8k) (3/16 for k = 3), exact on exact inputs;

for p in point2D, point3D.  :data:`COMMUTATIVE` names the functions whose arguments
may be permuted (``center``, ``mix``): the consistency checks compare terms modulo
this commutativity (the paper notes, end of §8, that equal-by-algebra terms could
relax its purely syntactic condition; this is the smallest such relaxation).

Examples
--------
>>> from gmaprewrite.data.multiset import Multiset
>>> from gmaprewrite.data.paper import Point
>>> MODELLER_ALGEBRA.apply("union", (Multiset([Point(0, 0)]), Multiset([Point(1, 1)])))
Multiset([Point(0, 0), Point(1, 1)])
>>> MODELLER_ALGEBRA.apply("loop_vertex", (Point(0, 0), Multiset([Point(1, 0)] * 3)))
Point(Fraction(9, 16), 0)
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ..data.algebra import Algebra, with_rows_kernel
from ..data.multiset import Multiset
from ..data.paper import STOCK_KERNELS, Point, bary, paper_algebra
from ..errors import DataError

__all__ = [
    "COMMUTATIVE",
    "MODELLER_ALGEBRA",
    "cc_vertex",
    "center",
    "loop_beta",
    "loop_vertex",
    "uses_stock",
]

_SORTS = ("real", "point2D", "vector2D", "point3D", "vector3D", "color")

#: Function names whose arguments commute (compared modulo permutation).
COMMUTATIVE: frozenset[str] = frozenset({"center", "mix"})


def _bag(x: Any) -> Multiset:
    return Multiset([x])


def _union(a: Multiset, b: Multiset) -> Multiset:
    return a + b


def cc_vertex(S: Point, faces: Multiset, mids: Multiset) -> Point:
    """Catmull–Clark's new position of an old vertex S of valence k = |mids|.

    >>> from gmaprewrite.data.paper import Point
    >>> cc_vertex(Point(0, 0), Multiset([Point(1, 1)] * 4), Multiset([Point(1, 0)] * 4))
    Point(Fraction(3, 4), Fraction(1, 4))
    """
    k = len(mids)
    Q = bary(faces)
    R = bary(mids)
    return S + ((Q - S) + (R - S) * 2) / k


@with_rows_kernel(STOCK_KERNELS["midpoint"])  # (p + q)/2 on floats: the same operations
def center(p: Point, q: Point) -> Point:
    """The midpoint (p + q)/2, computed coordinate-wise so that it is *exactly*
    commutative in floating point too (the paper's ``p + vec(p, q)/2`` is the same
    value up to rounding); exact on ints and Fractions.

    >>> from gmaprewrite.data.paper import Point
    >>> center(Point(0.1, 1), Point(0.7, 2)) == center(Point(0.7, 2), Point(0.1, 1))
    True
    """
    out = []
    for a, b in zip(p.coords, q.coords):
        t = a + b
        out.append(
            t / 2 if isinstance(t, float) else Fraction(t, 2) if isinstance(t, int) else t / 2
        )
    return Point(*(int(x) if isinstance(x, Fraction) and x.denominator == 1 else x for x in out))


def loop_beta(k: int) -> Fraction:
    """Warren's weight β(k) for Loop's vertex rule."""
    return Fraction(3, 16) if k == 3 else Fraction(3, 8 * k)


def loop_vertex(S: Point, neighbours: Multiset) -> Point:
    """Loop's new position of an old vertex S with the given neighbour positions."""
    k = len(neighbours)
    beta = loop_beta(k)
    total = None
    for q in neighbours:
        v = q - S
        total = v if total is None else total + v
    assert total is not None
    return S + total * beta


def _symbols() -> list[str]:
    out = []
    for s in _SORTS:
        out += [f"bag : {s} → {s}•", f"union : {s}• × {s}• → {s}•"]
    for p in ("point2D", "point3D"):
        out += [f"cc_vertex : {p} × {p}• × {p}• → {p}", f"loop_vertex : {p} × {p}• → {p}"]
    return out


#: The paper's algebra extended for the orbit-variable library.
MODELLER_ALGEBRA = paper_algebra(
    symbols=_symbols(),
    functions={
        "bag": _bag,
        "center": center,
        "union": _union,
        "cc_vertex": cc_vertex,
        "loop_vertex": loop_vertex,
    },
)


def uses_stock(algebra: Algebra, name: str) -> bool:
    """Every profile of *name* is implemented by the stock function of
    :data:`MODELLER_ALGEBRA` (whose numpy versions the vectorised paths compute).

    Examples
    --------
    >>> uses_stock(MODELLER_ALGEBRA, "center")
    True
    >>> uses_stock(MODELLER_ALGEBRA.extend(functions={"center": lambda p, q: p}), "center")
    False
    """
    syms = algebra.signature.profiles(name)
    if not syms:
        return False
    try:
        return all(algebra.implementation(s) is MODELLER_ALGEBRA.implementation(s) for s in syms)
    except DataError:  # a profile MODELLER_ALGEBRA does not have
        return False

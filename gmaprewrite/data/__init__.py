"""Data types of the paper's §3.4: multisets, signatures, terms, algebras, evaluation.

This layer has no graph dependency.  :mod:`~gmaprewrite.data.paper` ships the paper's
signature and algebra (points, vectors, colours, ``bary``, ``mix``, ``sprF`` …).

Examples
--------
>>> from gmaprewrite.data import PAPER_ALGEBRA, App, Var, Point, Vector
>>> t = App("+", (Var("p", "point2D"), Var("v", "vector2D")))
>>> print(t), PAPER_ALGEBRA.evaluate(t, {"p": Point(0, 0), "v": Vector(1, 2)})
p + v
(None, Point(1, 2))
"""

from .algebra import Algebra, Carrier, rows_kernel, with_rows_kernel
from .multiset import Multiset
from .paper import (
    BLACK,
    BLUE,
    COLOR_NAMES,
    CYAN,
    GREEN,
    GREY,
    MAGENTA,
    PAPER_ALGEBRA,
    PAPER_SIGNATURE,
    RED,
    WHITE,
    YELLOW,
    Color,
    Point,
    Vector,
    bary,
    center,
    is_real,
    mix,
    paper_algebra,
    paper_signature,
    sprF,
    spring_force_numpy,
    vec,
)
from .signature import (
    INFIX_OPERATORS,
    FunctionSymbol,
    MultisetSort,
    Signature,
    Sort,
    as_sort,
    is_multiset_sort,
    multiset_of,
)
from .symbolic import DEFAULT_NUMERIC_SORTS, terms_equal_symbolically, to_sympy
from .terms import (
    DATA_CASES,
    App,
    Const,
    Term,
    TermVisitor,
    Var,
    format_number,
    sort_of,
    term_constructors,
)

__all__ = [
    "BLACK",
    "BLUE",
    "COLOR_NAMES",
    "CYAN",
    "DATA_CASES",
    "DEFAULT_NUMERIC_SORTS",
    "GREEN",
    "GREY",
    "INFIX_OPERATORS",
    "MAGENTA",
    "PAPER_ALGEBRA",
    "PAPER_SIGNATURE",
    "RED",
    "WHITE",
    "YELLOW",
    "Algebra",
    "App",
    "Carrier",
    "Color",
    "Const",
    "FunctionSymbol",
    "Multiset",
    "MultisetSort",
    "Point",
    "Signature",
    "Sort",
    "Term",
    "TermVisitor",
    "Var",
    "Vector",
    "as_sort",
    "bary",
    "center",
    "format_number",
    "is_multiset_sort",
    "is_real",
    "mix",
    "multiset_of",
    "paper_algebra",
    "paper_signature",
    "rows_kernel",
    "sort_of",
    "sprF",
    "spring_force_numpy",
    "term_constructors",
    "terms_equal_symbolically",
    "to_sympy",
    "vec",
    "with_rows_kernel",
]

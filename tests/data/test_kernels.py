"""Rows kernels (``data.algebra.with_rows_kernel``) equal their implementations.

A kernel is the float specialisation of one implementation, defined beside it; the fast
paths (the engine's compiled terms, orbit rules' shape plans included) call the kernel.  Here,
for every profile of the paper's and of the modeller's algebra whose implementation
has a kernel: on float arguments the kernel gives the rows of the implementation's
result bit for bit, or both raise.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.data import PAPER_ALGEBRA, Color, Multiset, Point, Vector
from gmaprewrite.data.algebra import rows_kernel
from gmaprewrite.data.signature import MultisetSort
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.orbitrules.algebra import MODELLER_ALGEBRA

ALGEBRAS = {"paper": PAPER_ALGEBRA, "modeller": MODELLER_ALGEBRA}

#: The functions the fast paths evaluate on rows: each must keep its kernel.
STOCK = ("+", "-", "*", "/", "vec", "center", "bary", "mix", "sprF", "norm", "dot", "sum")

_coord = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False),
    st.sampled_from([0.0, -0.0, 0.1, 0.2, 0.3, 1.0, 3.0, 1e-300]),
)
_unit = st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 0.1, 0.5, 1.0]))


def _value(sort: Any) -> st.SearchStrategy[Any]:
    if isinstance(sort, MultisetSort):
        return st.lists(_value(sort.base), max_size=4).map(Multiset)
    name = str(sort)
    if name == "real":
        return _coord
    if name == "color":
        return st.tuples(_unit, _unit, _unit).map(lambda c: Color(*c))
    k = 2 if name.endswith("2D") else 3
    cls = Point if name.startswith("point") else Vector
    return st.tuples(*[_coord] * k).map(lambda c: cls(*c))


def _rows(v: Any) -> Any:
    if isinstance(v, Multiset):
        return [_rows(x) for x in v]  # the canonical order
    if isinstance(v, (Point, Vector)):
        return tuple(v.coords)
    if isinstance(v, Color):
        return (v.r, v.g, v.b)
    return v


def _bits(r: Any) -> Any:
    if isinstance(r, tuple):
        return tuple(_bits(x) for x in r)
    assert type(r) is float, r
    return r.hex()


def _with_kernel(algebra: Any) -> list[Any]:
    return [s for s in algebra.signature.functions if rows_kernel(algebra.implementation(s))]


CASES = [(a, s) for a, alg in ALGEBRAS.items() for s in _with_kernel(alg)]

_FAILS = (ArithmeticError, ValueError, GmapRewriteError)


@pytest.mark.parametrize(("alg", "sym"), CASES, ids=[f"{a}-{s}" for a, s in CASES])
@given(data=st.data())
def test_kernel_is_the_implementation_on_floats(alg: str, sym: Any, data: Any) -> None:
    algebra = ALGEBRAS[alg]
    impl = algebra.implementation(sym)
    args = tuple(data.draw(_value(s), label=str(s)) for s in sym.arg_sorts)
    try:
        want: Any = _bits(_rows(impl(*args)))
    except _FAILS as e:
        want = type(e)
    try:
        got: Any = _bits(rows_kernel(impl)(*[_rows(a) for a in args]))
    except _FAILS as e:
        got = type(e)
    if isinstance(want, type) or isinstance(got, type):
        assert isinstance(want, type) and isinstance(got, type), (want, got)
    else:
        assert got == want


@pytest.mark.parametrize("alg", ALGEBRAS)
def test_the_stock_functions_have_kernels(alg: str) -> None:
    algebra = ALGEBRAS[alg]
    missing = [n for n in STOCK if algebra.rows_kernel(n) is None]
    assert missing == []


def test_the_modeller_center_has_its_own_kernel() -> None:
    # (p + q)/2, not the paper's p + (q − p)/2: they differ in floats
    p, q = (0.1, 0.0), (0.7, 0.0)
    assert MODELLER_ALGEBRA.rows_kernel("center")(p, q) == ((0.1 + 0.7) / 2, 0.0)
    assert PAPER_ALGEBRA.rows_kernel("center")(p, q) == (0.1 + (0.7 - 0.1) / 2, 0.0)
    assert (0.1 + 0.7) / 2 != 0.1 + (0.7 - 0.1) / 2


def test_an_overriding_implementation_has_no_kernel() -> None:
    alg = MODELLER_ALGEBRA.extend(functions={"+": lambda a, b: a})
    assert alg.rows_kernel("+") is None
    assert alg.rows_kernel("-") is not None
    assert math.isclose(alg.rows_kernel("norm")((3.0, 4.0)), 5.0)

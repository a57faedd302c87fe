"""Dart allocation: the small-count path of ``GMap.add_darts`` (dart by dart, slices for
fresh slots) against the numpy one it replaces, array for array."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.data.paper import RED, Point
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.store import _SMALL_ADD, GMap


def _reference_add_darts(M: GMap, k: int) -> np.ndarray:
    """The numpy allocation (``add_darts`` for large counts, and for every count before
    the small path existed), written against the store's fields."""
    take = min(k, len(M._free))
    reused = M._free[len(M._free) - take :] if take else []
    if take:
        del M._free[len(M._free) - take :]
    fresh = k - take
    if M._size + fresh > M.capacity:
        M._grow(M._size + fresh)
    ds = np.array(reused + list(range(M._size, M._size + fresh)), dtype=np.int32)
    M._size += fresh
    M._alpha[:, ds] = ds
    M._alive[ds] = True
    for c in M._cols.values():
        c.mask[ds] = False
        if c.codec is None:
            c.data[ds] = None
    M._count += k
    M._touch()
    return ds


def _state(M: GMap) -> tuple:
    cols = {
        name: (c.codec and c.codec.name, c.mask.tolist(), c.data.tolist())
        for name, c in M._cols.items()
    }
    return (
        M._alpha.tolist(),
        M._alive.tolist(),
        M._size,
        M._count,
        list(M._free),
        cols,
    )


def _base() -> GMap:
    M = grid_quads(2, 1)  # float positions
    M.add_embedding("tag: <0> -> color")  # an object column
    for d in range(0, 16, 3):
        M.set_label(d, "tag", RED)
    return M


@given(
    st.lists(
        st.tuples(
            st.integers(0, _SMALL_ADD + 4),  # darts to add
            st.lists(st.integers(0, 200), max_size=12),  # darts to delete first
        ),
        min_size=1,
        max_size=8,
    )
)
def test_small_add_darts_is_the_numpy_allocation(steps):
    got, ref = _base(), _base()
    for k, dels in steps:
        live = [d for d in dict.fromkeys(dels) if got.is_dart(d)]
        if live:
            # dirty the slots before deleting them: the allocation must reset them
            for M in (got, ref):
                M.set_label(live[0], "pos", Point(7, 7))
                M.set_label(live[0], "tag", RED)
                M.delete_darts(live)
        a = got.add_darts(k)
        b = _reference_add_darts(ref, k)
        assert a.dtype == b.dtype == np.int32
        assert a.tolist() == b.tolist()
        assert _state(got) == _state(ref)
        assert got == ref
    assert got.validate() == ref.validate()


def test_the_list_variant_returns_the_same_darts_as_ints():
    M, R = _base(), _base()
    M.delete_darts([3, 5, 9])
    R.delete_darts([3, 5, 9])
    ds = M._add_darts_list(12)
    assert all(type(d) is int for d in ds)
    assert ds == _reference_add_darts(R, 12).tolist()
    assert _state(M) == _state(R)


def test_small_add_darts_grows_the_arrays():
    M = GMap(2, 8)  # capacity 8: every fresh dart grows
    assert M.add_darts(3).tolist() == [8, 9, 10]
    assert M.capacity >= 11 and len(M) == 11 and M.validate() == []
    assert all(M.alpha(d, i) == d for d in (8, 9, 10) for i in range(3))

"""The fast G-map store (SPEC §11): α arrays, per-dart embedding columns, vectorised checks.

:class:`GMap` is the mutable store for real sizes.  The literal layer
(:mod:`gmaprewrite.gmap.topological`, :mod:`~gmaprewrite.gmap.constraints`,
:mod:`~gmaprewrite.gmap.quotient`) is the reference; every query here is
property-tested against it (``tests/gmap/test_store_vs_literal.py``).

Storage layout
--------------
- darts are indices ``0 … capacity−1``; ``alive`` (bool) marks the live ones, a free
  list recycles deleted slots, so creating and deleting a dart is O(1) amortised;
- α is one int32 array of shape ``(n + 1, capacity)``: ``alpha[i, d]`` is αi(d), −1
  when d has no i-arc (a partial map such as a rule's left-hand side); a border dart
  is its own i-neighbour (an i-loop, Def 4);
- each embedding π: ⟨o⟩ → τ is a column with a ``defined`` mask (⊥ = not defined) and
  the values **per dart**, kept equal on each ⟨o⟩-orbit by orbit-level updates
  (:meth:`GMap.set_orbit_label`): ``float64`` of shape ``(width, capacity)`` when τ
  has an exact :class:`~gmaprewrite.gmap.codecs.Codec` (2 floats for a 2D point, 3 for
  a colour), else an object array (values shared, one pointer per dart);
- optional dart names (the paper's a … n, the node ids of a literal graph).

A 2-G-map with a 2D position and a colour takes 3·4 (α) + 1 (alive) + 2·8 + 1 (pos)
+ 3·8 + 1 (col) = 55 bytes per dart (:meth:`GMap.nbytes`).  Orbit labellings computed
for all darts at once are cached until the next topological change.

API overview
------------
- reading: ``alpha(d, i)``, ``label(d, name)``, ``labels(d)``, ``collect(d, o, name)``
  (the ``MapView`` protocol of :mod:`gmaprewrite.schemes.terms`), ``orbit(d, o)``;
- all-darts queries (vectorised): ``orbit_ids(o)``, ``orbit_groups(o)``, ``orbits(o)``,
  ``orbit_count(o)``, ``representatives(o)``, ``cells(i)``, ``cell_counts()``,
  ``euler_characteristic()``, ``components()``, ``border_darts(i)``,
  ``orientation()``, ``is_orientable()``, ``validate()``, ``is_valid()``;
- embeddings: ``add_embedding``, ``set_label``, ``set_orbit_label``, ``set_labels``,
  ``set_values``, ``values``, ``storage``;
- mutation (the engine's API, no checks): ``add_darts``, ``delete_darts``, ``link``,
  ``link_many``, ``unlink``, ``set_alpha``; checked: ``sew``, ``unsew``, ``can_sew``;
- conversion: ``to_graph``, ``GMap.from_graph``, ``copy``, ``compacted``, ``==``
  (literal), :func:`is_isomorphic`.

Examples
--------
The two-face object of SPEC §10 (Fig 12), built by sewing:

>>> M = GMap(2, names="abcdefghijklmn")
>>> for i, pairs in {0: "ac bd ef gh ik jl mn", 1: "ab ce df gi hj km ln",
...                  2: "eg fh"}.items():
...     for u, v in pairs.split():
...         M.link(i, M.dart(u), M.dart(v))
>>> M.is_valid(), M.cell_counts(), M.euler_characteristic()
(True, (5, 6, 2), 1)
>>> sorted(M.name(d) for d in M.orbit(M.dart("e"), "<1 2>"))
['c', 'e', 'g', 'i']
>>> M.name(M.alpha(M.dart("e"), 2)), M.border_darts(2).size
('g', 10)
>>> M.to_graph() == GMap.from_graph(M.to_graph(), 2).to_graph()
True
"""

from __future__ import annotations

import ast
import contextlib
from collections.abc import Hashable, Iterable, Mapping, Sequence
from numbers import Integral
from typing import Any

import numpy as np

from ..category.graph import Graph
from ..category.labels import Labels
from ..category.notation import fmt_element as _fmt
from ..errors import EmbeddingError, InvalidGraphError, NotAGMapError, SewingError, Violation
from ..limits import current as current_limits
from . import _store_kernels as K
from .classes import class_values
from .codecs import Codec, choose_codec, is_exact_sort, sort_problem, text_to_value, value_to_text
from .orbit_type import Embedding, OrbitType, _as_embedding
from .transaction import LAYOUT, Journal, StoreView, Transaction

__all__ = ["REPR_DARTS", "GMap", "is_isomorphic"]

#: Up to this many live darts ``repr(M)`` is an expression that evaluates back to an
#: equal map (:meth:`GMap.from_literal`, one tuple per dart, one text per value); a
#: larger map's repr is the summary ``<GMap n=… darts=… embeddings=[…]>`` (its literal
#: would run over pages: write it to a file instead, ``gr.write``).
REPR_DARTS = 64

#: Up to this many darts without names, :meth:`GMap.add_darts` writes dart by dart
#: (memoryviews) instead of with numpy temporaries, whose fixed cost dominates there.
_SMALL_ADD = 64

OrbitLike = OrbitType | Iterable[int] | str


class _Column:
    """The values of one embedding, per dart (private)."""

    __slots__ = ("codec", "data", "emb", "mask")

    def __init__(self, emb: Embedding, codec: Codec | None, cap: int) -> None:
        self.emb = emb
        self.codec = codec
        self.mask = np.zeros(cap, dtype=bool)
        self.data: np.ndarray = (
            np.zeros((codec.width, cap), dtype=np.float64)
            if codec is not None
            else np.full(cap, None, dtype=object)
        )

    def grow(self, cap: int) -> None:
        old = len(self.mask)
        mask = np.zeros(cap, dtype=bool)
        mask[:old] = self.mask
        self.mask = mask
        if self.codec is not None:
            data = np.zeros((self.codec.width, cap), dtype=np.float64)
            data[:, :old] = self.data
        else:
            data = np.full(cap, None, dtype=object)
            data[:old] = self.data
        self.data = data

    def get(self, d: int) -> Any:
        if not self.mask[d]:
            return None
        if self.codec is None:
            return self.data[d]
        return self.codec.decode(self.data[:, d].tolist())

    def to_object(self) -> None:
        """Switch to object storage (a value the codec cannot represent arrived)."""
        if self.codec is None:
            return
        data = np.full(len(self.mask), None, dtype=object)
        codec = self.codec
        for d in np.flatnonzero(self.mask).tolist():
            data[d] = codec.decode(self.data[:, d].tolist())
        self.data = data
        self.codec = None
        LAYOUT[0] += 1

    def set(self, ds: np.ndarray | int, value: Any) -> None:
        if value is None:
            self.mask[ds] = False
            if self.codec is None:
                self.data[ds] = None
            return
        if self.codec is not None:
            row = self.codec.try_encode(value)
            if row is None and not self.mask.any():
                other = choose_codec(self.emb.sort, (value,))
                if other is not None:
                    self.codec = other
                    self.data = np.zeros((other.width, len(self.mask)), dtype=np.float64)
                    LAYOUT[0] += 1
                    row = other.try_encode(value)
            if row is not None:
                if isinstance(ds, (int, np.integer)):
                    self.data[:, ds] = row
                else:
                    self.data[:, ds] = np.asarray(row, dtype=np.float64)[:, None]
                self.mask[ds] = True
                return
        # a value no codec represents: it must still be a value of the declared sort
        # (a point2D is a Point with two finite coordinates, never 'hello' or NaN)
        problem = sort_problem(self.emb.sort, value)
        if problem:
            raise EmbeddingError(f"{self.emb.name} ({self.emb.sort}): {problem}")
        if self.codec is not None:
            self.to_object()
        box = np.empty(1, dtype=object)
        box[0] = value
        if isinstance(ds, (int, np.integer)):
            self.data[ds] = value
        else:
            self.data[ds] = box
        self.mask[ds] = True

    def copy(self) -> _Column:
        c = object.__new__(_Column)
        c.emb = self.emb
        c.codec = self.codec
        c.mask = self.mask.copy()
        c.data = self.data.copy()
        return c


class GMap:
    """A mutable n-G-map store with numpy α arrays and per-dart embedding columns.

    Parameters
    ----------
    n
        The dimension (α0 … αn).
    darts
        Number of isolated darts to create (every αi a loop), or omitted with *names*.
    embeddings
        Embedding operations π: ⟨o⟩ → τ (values or text ``"pos: <1 2> -> point2D"``).
    names
        Optional dart names (any hashable, distinct); their number fixes *darts*.

    Examples
    --------
    >>> M = GMap(1, 2, embeddings=["val: <> -> real"])
    >>> M.link(0, 0, 1)
    >>> M.set_label(0, "val", 1.5)
    >>> M.alpha(0, 0), M.alpha(0, 1), M.label(0, "val"), M.label(1, "val") is None
    (1, 0, 1.5, True)
    >>> M.validate()[0].condition
    'Def 5 totality'
    """

    __slots__ = (
        "__weakref__",
        "_alive",
        "_alpha",
        "_cache",
        "_cols",
        "_count",
        "_cv",
        "_dims_cache",
        "_flat",
        "_free",
        "_index",
        "_mv",
        "_n",
        "_names",
        "_size",
        "_tx",
        "_version",
        "_view",
    )

    def __init__(
        self,
        n: int,
        darts: int | None = None,
        *,
        embeddings: Iterable[Embedding | str] = (),
        names: Iterable[Hashable] | None = None,
    ) -> None:
        if not isinstance(n, Integral) or isinstance(n, bool) or n < 0:
            raise NotAGMapError(f"the dimension n must be an integer ≥ 0, not {n!r}")
        name_list = list(names) if names is not None else None
        if darts is None:
            darts = len(name_list) if name_list is not None else 0
        if name_list is not None and len(name_list) != darts:
            raise InvalidGraphError(f"{len(name_list)} names given for {darts} darts")
        self._n = int(n)
        cap = max(int(darts), 8)
        self._alpha = np.empty((self._n + 1, cap), dtype=np.int32)
        self._alpha[:] = np.arange(cap, dtype=np.int32)
        self._alive = np.zeros(cap, dtype=bool)
        self._alive[:darts] = True
        self._size = int(darts)
        self._count = int(darts)
        self._free: list[int] = []
        self._cols: dict[str, _Column] = {}
        self._names: list[Hashable | None] | None = None
        self._index: dict[Hashable, int] | None = None
        self._flat = False
        self._version = 0
        self._cache: dict[Any, Any] = {}
        self._dims_cache: dict[Any, tuple[int, ...]] = {}
        self._mv: list[memoryview] | None = None
        self._cv: tuple | None = None
        self._tx: Journal | None = None
        self._view: StoreView | None = None
        for e in embeddings:
            self.add_embedding(e)
        if name_list is not None:
            for d, nm in enumerate(name_list):
                self.set_name(d, nm)

    # -- size and capacity -----------------------------------------------------------------
    @property
    def n(self) -> int:
        """The dimension n.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import cube
        >>> cube().n, cube(dim=2).n, GMap(0).dim
        (3, 2, 0)
        """
        return self._n

    dim = n

    def __len__(self) -> int:
        """The number of live darts."""
        return self._count

    @property
    def capacity(self) -> int:
        """Allocated dart slots.

        Examples
        --------
        >>> M = GMap(2, 3)
        >>> len(M), M.capacity, M.high_water
        (3, 8, 3)
        >>> M.reserve(100); M.capacity
        100
        """
        return self._alpha.shape[1]

    @property
    def high_water(self) -> int:
        """One more than the largest dart index ever allocated (arrays are used up to it).

        Examples
        --------
        >>> M = GMap(2, 4)
        >>> M.delete_darts([3])
        >>> len(M), M.high_water, M.darts().tolist()
        (3, 4, [0, 1, 2])
        """
        return self._size

    def darts(self) -> np.ndarray:
        """The live darts, in increasing index order (int32 array).

        Examples
        --------
        >>> M = GMap(2, 5)
        >>> M.delete_darts([1, 3])
        >>> M.darts().tolist(), list(M)
        ([0, 2, 4], [0, 2, 4])
        """
        return np.flatnonzero(self._alive[: self._size]).astype(np.int32)

    def __iter__(self):
        return iter(self.darts().tolist())

    def is_dart(self, d: Any) -> bool:
        """True when *d* is the index of a live dart.

        Examples
        --------
        >>> M = GMap(2, 2)
        >>> M.is_dart(1), M.is_dart(2), M.is_dart("a")
        (True, False, False)
        """
        return isinstance(d, Integral) and 0 <= d < self._size and bool(self._alive[d])

    def _check_dart(self, d: Any, what: str = "dart") -> int:
        if not self.is_dart(d):
            raise NotAGMapError(f"{what} {d!r} is not a live dart of this G-map")
        return int(d)

    def _check_darts(self, ds: np.ndarray) -> None:
        """Refuse an index array naming a slot that is not a live dart (a deleted slot or
        one above the high-water mark, which must stay unlabelled: a created dart takes
        it as it is)."""
        if ds.size == 0:
            return
        bad = (ds < 0) | (ds >= self._size)
        if not bad.any():
            bad = ~self._alive[ds]
        if bad.any():
            d = int(ds.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]])
            raise NotAGMapError(f"dart {d} is not a live dart of this G-map")

    def reserve(self, capacity: int) -> None:
        """Grow the arrays to hold at least *capacity* darts.

        Examples
        --------
        >>> M = GMap(2)
        >>> M.reserve(1000)
        >>> M.capacity >= 1000, len(M)
        (True, 0)
        """
        if capacity > self.capacity:
            self._grow(capacity)

    def _grow(self, need: int) -> None:
        old = self.capacity
        cap = max(need, 2 * old, 8)
        alpha = np.empty((self._n + 1, cap), dtype=np.int32)
        alpha[:, :old] = self._alpha
        alpha[:, old:] = np.arange(old, cap, dtype=np.int32)
        self._alpha = alpha
        alive = np.zeros(cap, dtype=bool)
        alive[:old] = self._alive
        self._alive = alive
        for c in self._cols.values():
            c.grow(cap)
        if self._names is not None:
            self._names.extend([None] * (cap - old))
        self._mv = None
        LAYOUT[0] += 1

    def clear_caches(self) -> None:
        """Forget cached orbit labellings (they are recomputed on demand; mutations clear
        them automatically).  For benchmarks."""
        self._touch()

    def _touch(self) -> None:
        self._version += 1
        if self._cache:
            self._cache.clear()

    def nbytes(self, *, per_dart: bool = False) -> float:
        """Bytes held by the arrays (α, alive mask, embedding columns and masks).

        Object columns count their pointer array only (values are shared).  With
        ``per_dart``, divided by the number of live darts.

        Examples
        --------
        >>> GMap(2, 10).nbytes(per_dart=True)
        13.0
        """
        total = self._alpha.nbytes + self._alive.nbytes
        for c in self._cols.values():
            total += c.mask.nbytes + c.data.nbytes
        if self._names is not None:
            total += 8 * len(self._names)
        if per_dart:
            return total / max(self._count, 1)
        return float(total)

    # -- names ----------------------------------------------------------------------------------
    @property
    def named(self) -> bool:
        """True when some dart carries a name.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> GMap(2, names="abc").named, grid_quads(2, 1).named
        (True, False)
        """
        return self._names is not None

    def set_name(self, d: int, name: Hashable | None) -> None:
        """Give dart *d* the name *name* (``None`` removes it); names are unique.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> P = polygon(3)
        >>> P.set_name(0, "a"); P.name(0), P.dart("a"), P.name(1)
        ('a', 0, 1)
        >>> P.set_name(1, "a")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.InvalidGraphError: dart name 'a' is already used by dart 0
        """
        d = self._check_dart(d)
        E = self._tx
        if self._names is None:
            if name is None:
                return
            if E is not None:
                E.entries.append(("names_init",))
            self._names = [None] * self.capacity
            self._index = {}
        assert self._index is not None
        old = self._names[d]
        if name is not None:
            other = self._index.get(name)
            if other is not None and other != d:
                raise InvalidGraphError(f"dart name {name!r} is already used by dart {other}")
        if E is not None:
            E.entries.append(("name", d, old))
        if old is not None:
            del self._index[old]
        self._names[d] = name
        if name is not None:
            self._index[name] = d

    def name(self, d: int) -> Hashable:
        """The name of dart *d*, or its index when it has none.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> [T.name(d) for d in T.orbit(T.dart("a"), "<0 1>")]      # the triangle's darts
        ['a', 'c', 'b', 'e', 'd', 'f']
        """
        if self._names is not None:
            nm = self._names[d]
            if nm is not None:
                return nm
        return int(d)

    def dart(self, name: Hashable) -> int:
        """The dart called *name* (an unnamed dart is called by its index).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> T.dart("e"), T.name(T.alpha(T.dart("e"), 2))
        (4, 'g')
        >>> T.dart("z")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.NotAGMapError: no dart is called 'z'
        """
        if self._index is not None and name in self._index:
            return self._index[name]
        if (isinstance(name, Integral) and self.is_dart(name)) and (
            self._names is None or self._names[int(name)] is None
        ):
            return int(name)
        raise NotAGMapError(f"no dart is called {name!r}")

    def _label_of_dart(self, d: int) -> str:
        return _fmt(self.name(d))

    # -- α ----------------------------------------------------------------------------------------
    def _dims(self, o: OrbitLike | None) -> tuple[int, ...]:
        if o is None:
            return tuple(range(self._n + 1))
        try:
            hit = self._dims_cache.get(o)  # type: ignore[arg-type]
        except TypeError:
            hit = None
        if hit is not None:
            return hit
        if isinstance(o, OrbitType):
            dims = o.dims
        elif isinstance(o, str):
            dims = OrbitType.parse(o).dims
        else:
            dims = OrbitType(o).dims
        bad = [i for i in dims if i > self._n]
        if bad:
            raise EmbeddingError(
                f"orbit type ⟨{' '.join(map(str, dims))}⟩ uses α{bad[0]}, but this is a "
                f"{self._n}-G-map (dimensions 0..{self._n})"
            )
        with contextlib.suppress(TypeError):
            self._dims_cache[o] = dims  # type: ignore[index]
        return dims

    def _rows_mv(self) -> list[memoryview]:
        if self._mv is None:
            self._mv = [memoryview(self._alpha[i]) for i in range(self._n + 1)]
        return self._mv

    def _colviews(self) -> tuple:
        """Memoryviews of the columns for dart-by-dart writers, cached while the arrays
        live: ``(key, alive, alive view, [(name, mask, rows or None, objects or None)],
        alive bytes view)``
        — *key* the layout generation (:data:`~.transaction.LAYOUT`) they were read at,
        *rows* the row views of a numeric column, *objects* the array of an object
        column."""
        cv = self._cv
        if cv is not None and cv[0] == LAYOUT[0] and cv[1] is self._alive:
            return cv
        cols = self._cols
        views = []
        for name, c in cols.items():
            if c.codec is not None:
                views.append((name, memoryview(c.mask), tuple(memoryview(r) for r in c.data), None))
            else:
                views.append((name, memoryview(c.mask), None, c.data))
        alive_mv = memoryview(self._alive)
        cv = self._cv = (LAYOUT[0], self._alive, alive_mv, views, alive_mv.cast("B"))
        return cv

    def alpha(self, d: int, i: int) -> int:
        """αi(d), the unique i-neighbour of dart *d* (O(1)).

        Raises :class:`NotAGMapError` when d has no i-arc (a partial map) or i > n.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> e = T.dart("e")
        >>> [T.name(T.alpha(e, i)) for i in range(3)], T.name(T.alpha(T.dart("a"), 2))  # a is on the border
        (['f', 'c', 'g'], 'a')
        """
        if not 0 <= i <= self._n:
            raise NotAGMapError(
                f"α{i} is not defined: the dimensions of this G-map are 0..{self._n}"
            )
        if not 0 <= d < self._size:
            raise NotAGMapError(f"{d!r} is not a dart of this G-map")
        e = int(self._alpha[i, d])
        if e < 0:
            raise NotAGMapError(f"dart {self._label_of_dart(d)} has no {i}-arc")
        return e

    def alpha_or_none(self, d: int, i: int) -> int | None:
        """αi(d), or ``None`` when d has no i-arc.

        Examples
        --------
        >>> M = GMap(1, 2)
        >>> M.set_alpha(0, 0, -1)          # dart 0 loses its 0-arc (a partial map)
        >>> M.alpha_or_none(0, 0), M.alpha_or_none(1, 0)
        (None, 1)
        """
        e = int(self._alpha[i, d])
        return None if e < 0 else e

    def alphas(self) -> np.ndarray:
        """A read-only view of α on the used slots: shape ``(n + 1, high_water)``.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> polygon(2).alphas().tolist()
        [[1, 0, 3, 2], [3, 2, 1, 0], [0, 1, 2, 3]]
        """
        v = self._alpha[:, : self._size]
        v = v.view()
        v.flags.writeable = False
        return v

    # -- embeddings ---------------------------------------------------------------------------------
    @property
    def embeddings(self) -> tuple[Embedding, ...]:
        """The declared embeddings, in declaration order.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> [str(e) for e in T.embeddings], str(T.embedding("col"))
        (['pos: ⟨1 2⟩ → point2D', 'col: ⟨0 1⟩ → color'], 'col: ⟨0 1⟩ → color')
        """
        return tuple(c.emb for c in self._cols.values())

    def embedding(self, name: str) -> Embedding:
        """The embedding called *name* (raises :class:`EmbeddingError`)."""
        return self._col(name).emb

    def _col(self, name: str) -> _Column:
        try:
            return self._cols[name]
        except KeyError:
            known = ", ".join(self._cols) or "none"
            raise EmbeddingError(
                f"unknown embedding {name!r}; this map declares: {known}"
            ) from None

    def add_embedding(self, emb: Embedding | str, *, storage: str = "auto") -> Embedding:
        """Declare an embedding; every dart starts unlabelled (⊥) for it.

        *storage* is ``"auto"`` (numeric when the sort has a codec), ``"object"``, or a
        codec name such as ``"point2D/int"``.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> print(M.add_embedding("col: <0 1> -> color"))
        col: ⟨0 1⟩ → color
        >>> M.storage(), M.label(0, "col") is None
        ({'pos': 'point2D/float', 'col': 'color/float'}, True)
        """
        e = _as_embedding(emb)
        if e.name in self._cols:
            raise EmbeddingError(f"embedding {e.name!r} is declared twice")
        self._dims(e.orbit)
        codec: Codec | None
        if storage == "object":
            codec = None
        elif storage == "auto":
            codec = choose_codec(e.sort, ())
        else:
            from .codecs import codecs_for

            found = [c for c in codecs_for(e.sort) if c.name == storage]
            if not found:
                raise EmbeddingError(f"no codec {storage!r} for sort {e.sort!r}")
            codec = found[0]
        col = _Column(e, codec, self.capacity)
        if self._tx is not None:
            self._tx.entries.append(("emb_add", e.name))
        self._put_column(e.name, col)
        return e

    def _put_column(self, name: str, col: _Column) -> None:
        """Declare column *col* as *name* (raw views read before are stale)."""
        self._cols[name] = col
        LAYOUT[0] += 1

    def remove_embedding(self, name: str) -> None:
        """Forget the embedding *name* and its values.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.remove_embedding("pos")
        >>> M.embeddings, M.is_valid()
        ((), True)
        """
        col = self._col(name)
        if self._tx is not None:
            self._tx.entries.append(("emb_del", name, col, list(self._cols)))
        del self._cols[name]
        LAYOUT[0] += 1

    def storage(self) -> dict[str, str]:
        """``{embedding name: codec name or "object"}``.

        Examples
        --------
        >>> GMap(2, embeddings=["pos: <1 2> -> point2D", "k: <0 2> -> stiffness"]).storage()
        {'pos': 'point2D/float', 'k': 'object'}
        """
        return {k: (c.codec.name if c.codec else "object") for k, c in self._cols.items()}

    def label(self, d: int, name: str) -> Any:
        """``d.π``: the value of embedding *name* at dart *d*, ``None`` for ⊥ (O(1)).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> T.label(T.dart("a"), "pos"), T.label(T.dart("g"), "col")
        (Point(1, 2), Color(0, 0, 1))
        """
        if not 0 <= d < self._size:
            raise NotAGMapError(f"{d!r} is not a dart of this G-map")
        return self._col(name).get(d)

    def labels(self, d: int) -> Labels | None:
        """The record of every defined embedding value at *d* (``None`` when none).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> T.labels(T.dart("e")), GMap(2, 1).labels(0) is None
        (Labels(col=Color(1, 1, 0), pos=Point(0, 1)), True)
        """
        rec = {k: c.get(d) for k, c in self._cols.items()}
        lab = Labels(rec)
        return lab if len(lab) else None

    def is_labelled(self, d: int, name: str) -> bool:
        """True when *d* has a value for *name*.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> _ = M.add_embedding("col: <0 1> -> color")
        >>> M.is_labelled(0, "pos"), M.is_labelled(0, "col")
        (True, False)
        """
        return bool(self._col(name).mask[d])

    def set_label(self, d: int, name: str, value: Any) -> None:
        """Set the value of *name* at the single dart *d* (``None`` = ⊥); no orbit update.

        Examples
        --------
        >>> from gmaprewrite.data.paper import Point
        >>> from gmaprewrite.gmap.build import polygon
        >>> P = polygon(3)
        >>> P.set_label(0, "pos", Point(5, 5))       # one dart only: the vertex orbit is now split
        >>> P.label(0, "pos"), [v.condition for v in P.validate()][:1]
        (Point(5, 5), ['Def 5 consistency'])
        """
        d = self._check_dart(d)
        col = self._col(name)
        if self._tx is not None:
            self._tx.entries.append(Journal.cells_entry(self, name, [d]))
        col.set(d, value)

    def set_orbit_label(self, d: int, name: str, value: Any) -> np.ndarray:
        """Set *name* to *value* on the whole π-orbit ⟨o⟩(d); returns the darts set.

        Examples
        --------
        >>> from gmaprewrite.data.paper import RED
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> sorted(T.name(d) for d in T.set_orbit_label(T.dart("a"), "col", RED))  # the triangle
        ['a', 'b', 'c', 'd', 'e', 'f']
        >>> str(T.label(T.dart("f"), "col")), T.is_valid()
        ('red', True)
        """
        d = self._check_dart(d)
        col = self._col(name)
        ds = self.orbit(d, col.emb.orbit)
        if self._tx is not None:
            self._tx.entries.append(Journal.cells_entry(self, name, ds))
        col.set(ds, value)
        return ds

    def set_labels(self, darts: Sequence[int] | np.ndarray, name: str, value: Any) -> None:
        """Give every dart of *darts* the value *value* for *name* (``None`` = ⊥); no
        orbit update (vectorised).  A slot that is not a live dart is refused
        (:class:`~gmaprewrite.errors.NotAGMapError`), as :meth:`set_label` does.

        Examples
        --------
        >>> from gmaprewrite.data.paper import BLUE
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> _ = M.add_embedding("col: <0 1> -> color")
        >>> M.set_labels(M.darts(), "col", BLUE)
        >>> M.is_valid(), str(M.label(9, "col"))
        (True, 'blue')
        """
        col = self._col(name)
        ds = np.asarray(darts, dtype=np.int64)
        self._check_darts(ds)
        if self._tx is not None:
            self._tx.entries.append(Journal.cells_entry(self, name, ds))
        col.set(ds, value)

    def set_values(self, darts: Sequence[int] | np.ndarray, name: str, values: Any) -> None:
        """Per-dart assignment: ``values[k]`` for ``darts[k]`` — a sequence of values or,
        for a numeric column, a float array of shape ``(len(darts), width)``.  A slot that
        is not a live dart is refused (:class:`~gmaprewrite.errors.NotAGMapError`).

        Examples
        --------
        >>> import numpy as np
        >>> from gmaprewrite.gmap.build import polygon
        >>> P = polygon(2)
        >>> P.set_values([0, 1, 2, 3], "pos", np.array([[0, 0], [1, 0], [1, 0], [0, 0]]))
        >>> P.label(1, "pos"), P.is_valid()
        (Point(1.0, 0.0), True)
        """
        col = self._col(name)
        ds = np.asarray(darts, dtype=np.int64)
        self._check_darts(ds)
        if isinstance(values, np.ndarray) and values.ndim == 2 and col.codec is not None:
            if values.shape != (len(ds), col.codec.width):
                raise EmbeddingError(
                    f"values of shape {values.shape} for {len(ds)} darts of width {col.codec.width}"
                )
            if not current_limits().allow_nonfinite and not bool(np.isfinite(values).all()):
                k = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0])
                raise EmbeddingError(
                    f"{name} ({col.emb.sort}): row {k} {values[k].tolist()} is not finite "
                    "(gmaprewrite.limits.limits(allow_nonfinite=True) allows NaN and ±inf)"
                )
            if self._tx is not None:
                self._tx.entries.append(Journal.cells_entry(self, name, ds))
            col.data[:, ds] = values.T
            col.mask[ds] = True
            return
        vals = list(values)
        if len(vals) != len(ds):
            raise EmbeddingError(f"{len(vals)} values for {len(ds)} darts")
        sort = col.emb.sort
        for k, v in enumerate(vals):  # all checked before any is written
            problem = sort_problem(sort, v)
            if problem:
                raise EmbeddingError(f"{name} ({sort}): value {k}: {problem}")
        if self._tx is not None:
            self._tx.entries.append(Journal.cells_entry(self, name, ds))
        for d, v in zip(ds.tolist(), vals):
            col.set(d, v)

    def values(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Read-only views ``(data, defined)`` of the column *name* on the used slots.

        ``data`` has shape ``(width, high_water)`` for numeric storage, ``(high_water,)``
        of objects otherwise.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> data, defined = grid_quads(2, 1).values("pos")
        >>> data.shape, bool(defined.all()), data[:, 2].tolist()
        ((2, 16), True, [1.0, 0.0])
        """
        col = self._col(name)
        N = self._size
        data = col.data[..., :N].view()
        data.flags.writeable = False
        mask = col.mask[:N].view()
        mask.flags.writeable = False
        return data, mask

    # -- orbits ---------------------------------------------------------------------------------------
    def orbit(self, d: int, o: OrbitLike | None = None) -> np.ndarray:
        """The darts of the ⟨o⟩-orbit of *d* (breadth first from d; default ⟨0 … n⟩).

        O(size of the orbit); no subgraph is built.  α is followed forwards: on a
        broken map whose αi is not an involution see :meth:`orbit_ids`.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> sorted(T.name(d) for d in T.orbit(T.dart("e"), "<1 2>"))     # vertex B
        ['c', 'e', 'g', 'i']
        >>> len(T.orbit(T.dart("e"))), len(T.orbit(T.dart("e"), "<0 2>"))   # component, edge
        (14, 4)
        """
        dims = self._dims(o)
        mv = self._rows_mv()
        rows = [mv[i] for i in dims]
        d = int(d)
        # A Python set of visited darts: measured faster in CPython than a reusable
        # numpy mark array (whose per-element access and clearing cost more).
        out = [d]
        seen = {d}
        k = 0
        while k < len(out):
            x = out[k]
            k += 1
            for r in rows:
                y = r[x]
                if y not in seen and y >= 0:
                    seen.add(y)
                    out.append(y)
        return np.array(out, dtype=np.int32)

    def _state(self) -> tuple[list[np.ndarray], bool]:
        """Rows restricted to [0, N) with broken links replaced by self-loops, and whether
        every row is an involution (cached until the next topological change)."""
        key = ("rows",)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        N = self._size
        idx = np.arange(N, dtype=np.int32)
        alive = self._alive[:N]
        all_alive = bool(alive.all())
        rows = []
        invol = True
        for i in range(self._n + 1):
            r = self._alpha[i, :N]
            bad = (r < 0) | (r >= N)
            if not all_alive:
                bad |= ~alive
                bad |= ~np.take(alive, np.where(bad, 0, r))
            if bad.any():
                r = np.where(bad, idx, r)
            rows.append(r)
            if invol and not K.is_involution(r, idx):
                invol = False
        self._cache[key] = (rows, invol)
        return rows, invol

    def orbit_ids(self, o: OrbitLike | None = None) -> np.ndarray:
        """For every slot, the smallest dart of its ⟨o⟩-orbit (−1 for dead slots).

        Vectorised (pointer doubling / hook-and-compress in numpy), computed for all
        darts at once; uses the symmetric closure ≡⟨o⟩ of Def 3.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> ids = grid_quads(2, 1).orbit_ids("<0 1>")     # faces: darts 0-7 and 8-15
        >>> sorted(set(ids.tolist()))
        [0, 8]
        """
        dims = self._dims(o)
        key = ("ids", dims)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        rows, invol = self._state()
        lab = K.label_orbits([rows[i] for i in dims], self._size, involutive=invol)
        if self._count != self._size:
            lab = np.where(self._alive[: self._size], lab, -1).astype(np.int32)
        lab.flags.writeable = False
        self._cache[key] = lab
        return lab

    def orbit_groups(self, o: OrbitLike | None = None) -> tuple[np.ndarray, np.ndarray]:
        """All ⟨o⟩-orbits at once: ``(darts, starts)`` with orbit k being
        ``darts[starts[k]:starts[k + 1]]``, orbits ordered by their smallest dart.

        Examples
        --------
        >>> M = GMap(0, 3); M.link(0, 0, 2)
        >>> darts, starts = M.orbit_groups("<0>")
        >>> darts.tolist(), starts.tolist()
        ([0, 2, 1], [0, 2, 3])
        """
        lab = self.orbit_ids(o)
        live = self.darts()
        return K.group(lab[live], live)

    def orbits(self, o: OrbitLike | None = None) -> list[np.ndarray]:
        """The ⟨o⟩-orbits as a list of dart arrays, ordered by their smallest dart.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> [sorted(T.name(d) for d in o) for o in T.orbits("<0 2>")][:3]     # the first edges
        [['a', 'c'], ['b', 'd'], ['e', 'f', 'g', 'h']]
        """
        darts, starts = self.orbit_groups(o)
        return [darts[starts[k] : starts[k + 1]] for k in range(len(starts) - 1)]

    def orbit_count(self, o: OrbitLike | None = None) -> int:
        """The number of ⟨o⟩-orbits.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.orbit_count("<1 2>"), M.orbit_count("<0 2>"), M.orbit_count("<0 1>"), M.orbit_count()
        (6, 7, 2, 1)
        """
        lab = self.orbit_ids(o)
        live = self.darts()
        return int(np.count_nonzero(lab[live] == live))

    def representatives(self, o: OrbitLike | None = None) -> np.ndarray:
        """One dart per ⟨o⟩-orbit: its smallest dart.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> grid_quads(2, 1).representatives("<0 1>").tolist()
        [0, 8]
        """
        lab = self.orbit_ids(o)
        live = self.darts()
        return live[lab[live] == live]

    def cells(self, i: int) -> list[np.ndarray]:
        """The i-cells, the ⟨[0, n] − {i}⟩-orbits.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> [len(c) for c in T.cells(2)], [len(c) for c in T.cells(0)]   # 2 faces; 5 vertices
        ([6, 8], [2, 4, 4, 2, 2])
        """
        return self.orbits(OrbitType.cell(i, self._n))

    def cell_counts(self) -> tuple[int, ...]:
        """The numbers of 0-cells, 1-cells, …, n-cells.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import cube, grid_quads
        >>> grid_quads(2, 1).cell_counts(), cube().cell_counts()
        ((6, 7, 2), (8, 12, 6, 1))
        """
        return tuple(self.orbit_count(OrbitType.cell(i, self._n)) for i in range(self._n + 1))

    def euler_characteristic(self) -> int:
        """``c0 − c1 + c2 − …`` (V − E + F in 2D).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import cube, grid_quads, torus
        >>> grid_quads(2, 1).euler_characteristic(), cube(dim=2).euler_characteristic()
        (1, 2)
        >>> torus(2, 2).euler_characteristic()
        0
        """
        return sum((-1) ** i * c for i, c in enumerate(self.cell_counts()))

    def components(self) -> list[np.ndarray]:
        """The connected components (⟨0 … n⟩-orbits) as dart arrays.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import disjoint_union, polygon
        >>> M = disjoint_union(polygon(3), polygon(4))
        >>> [len(c) for c in M.components()], M.component_count()
        ([6, 8], 2)
        """
        return self.orbits(None)

    def component_count(self) -> int:
        """The number of connected components.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> grid_quads(2, 1).component_count(), GMap(2, 3).component_count()
        (1, 3)
        """
        return self.orbit_count(None)

    def border_darts(self, i: int) -> np.ndarray:
        """The live darts on the i-border: αi(d) = d.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.border_darts(2).tolist()           # the 2-free darts; 2, 3, 14, 15 are sewn
        [0, 1, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13]
        """
        if not 0 <= i <= self._n:
            raise NotAGMapError(f"there is no α{i} in a {self._n}-G-map")
        live = self.darts()
        return live[self._alpha[i, live] == live]

    def is_closed(self) -> bool:
        """True when no dart is on any border (no i-loop for any i).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import cube, grid_quads
        >>> grid_quads(2, 1).is_closed(), cube(dim=2).is_closed()
        (False, True)
        """
        return all(self.border_darts(i).size == 0 for i in range(self._n + 1))

    def orientation(self) -> np.ndarray | None:
        """A 0/1 colour per slot such that every non-loop α-link joins two colours, or
        ``None`` when some component is not orientable.

        Computed on the orientation double cover: (d, c) – (αi(d), 1 − c).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import mobius, polygon
        >>> polygon(2).orientation().tolist(), mobius(3).orientation() is None
        ([0, 1, 0, 1], True)
        """
        rows, invol = self._state()
        N = self._size
        idx = np.arange(N, dtype=np.int32)
        cover = []
        for r in rows:
            loop = r == idx
            top = np.where(loop, idx, r + N)
            bot = np.where(loop, idx + N, r)
            cover.append(np.concatenate((top, bot)).astype(np.int32))
        lab = K.label_orbits(cover, 2 * N, involutive=invol)
        a, b = lab[:N], lab[N:]
        live = self._alive[:N]
        if np.any((a == b) & live):
            return None
        return (a > b).astype(np.int8)

    def is_orientable(self) -> bool:
        """True when every connected component is orientable (borders allowed).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> grid_quads(2, 2).is_orientable()
        True
        """
        return self.orientation() is not None

    # -- checks ---------------------------------------------------------------------------------------
    def validate(self, *, total: bool = True, limit: int | None = None) -> list[Violation]:
        """Every violation of Def 4 (and Def 5 for the embeddings), vectorised.

        Checks, in order: links to deleted darts; symmetry (αi is an involution); adjacent
        arcs (every dart has an i-arc: totality of α); the i j i j cycles for i + 2 ≤ j;
        per embedding, consistency (Def 5: equal values on each ⟨o⟩-orbit) and, with
        *total*, that every dart is labelled.  Conditions are named as in
        :mod:`gmaprewrite.gmap.constraints`.  *limit* caps the number reported per check.

        Examples
        --------
        >>> M = GMap(2, 4)
        >>> M.link(0, 0, 1); M.link(0, 2, 3); M.link(2, 0, 2)
        >>> [(v.condition, v.clause, v.elements) for v in M.validate()]
        [('Def 4 cycle', '0202', (0, 2)), ('Def 4 cycle', '0202', (1, 3)), ('Def 4 cycle', '0202', (2, 0)), ('Def 4 cycle', '0202', (3, 1))]
        """
        out: list[Violation] = []
        N = self._size
        full = self._count == N  # no holes: live darts are exactly 0..N-1
        live = np.arange(N, dtype=np.int32) if full else self.darts()
        alive = self._alive[:N]
        A = self._alpha[:, :N]
        nm = self._label_of_dart

        def cap(arr: np.ndarray) -> list[int]:
            return arr.tolist() if limit is None else arr[:limit].tolist()

        any_missing = False
        for i in range(self._n + 1):
            a = A[i] if full else np.take(A[i], live)
            if bool((a < 0).any()):
                any_missing = True
                for d in cap(live[a < 0]):
                    out.append(
                        Violation(
                            "Def 4 adjacent arcs",
                            f"dart {nm(d)} is the source of no {i}-arc; add its {i}-link "
                            f"(a {i}-loop if {nm(d)} is on the {i}-border)",
                            (self.name(d),),
                            clause=f"no {i}-arc",
                            details=(("dart", self.name(d)), ("i", i), ("count", 0)),
                        )
                    )
                ok = a >= 0
                src, tgt = live[ok], a[ok]
            else:
                src, tgt = live, a
            oob = tgt >= N
            if bool(oob.any()):
                tgt = np.where(oob, src, tgt)
            dead = oob if full else (~np.take(alive, tgt) | oob)
            if bool(dead.any()):
                for d, e in zip(cap(src[dead]), cap(tgt[dead])):
                    out.append(
                        Violation(
                            "store dangling link",
                            f"dart {nm(d)} has α{i} pointing to slot {e}, which is not a live "
                            "dart; relink or unlink it",
                            (self.name(d),),
                            clause=f"α{i}",
                        )
                    )
            back = np.take(A[i], tgt)
            bad = back != src
            if bool(bad.any()):
                bad &= ~dead
                for d, e in zip(cap(src[bad]), cap(tgt[bad])):
                    out.append(
                        Violation(
                            "Def 4 symmetry",
                            f"arc {nm(d)} –{i}→ {nm(e)} has no reverse arc from {nm(e)} to "
                            f"{nm(d)}; make α{i} an involution (αi(αi(d)) = d)",
                            (self.name(d), self.name(e)),
                            details=(("arc", (self.name(d), i, self.name(e))), ("label", i)),
                        )
                    )
        safe = not any_missing and not out
        for i in range(self._n + 1):
            for j in range(i + 2, self._n + 1):
                if safe:
                    x = np.take(A[j], np.take(A[i], np.take(A[j], np.take(A[i], live))))
                else:
                    x = live
                    for s_ in (i, j, i, j):
                        xc = np.where((x < 0) | (x >= N), 0, x)
                        x = np.where((x < 0) | (x >= N), -1, np.take(A[s_], xc))
                bad = x != live
                if bool(bad.any()):
                    for d in cap(live[bad]):
                        out.append(self._cycle_violation(d, i, j))
        for col in self._cols.values():
            out.extend(self._embedding_violations(col, total, limit))
            out.extend(self._sort_violations(col, limit))
        return out

    def _sort_violations(self, col: _Column, limit: int | None) -> list[Violation]:
        """Values of an exact sort that are no value of it: NaN / ±inf in a numeric
        column, an ill-typed object (``'hello'`` as a point) in an object column."""
        emb = col.emb
        if not is_exact_sort(emb.sort):
            return []
        N = self._size
        live = self.darts()
        defined = live[col.mask[live]] if N else live
        bad: list[tuple[int, str]] = []
        if col.codec is not None:
            if current_limits().allow_nonfinite or not defined.size:
                return []
            data = col.data[:, defined]
            ok = np.isfinite(data).all(axis=0)
            for d in defined[~ok][: limit or None].tolist():
                bad.append((d, f"{col.get(d)!r} is not finite"))
        else:
            judged: dict[int, str | None] = {}
            for d in defined.tolist():
                v = col.data[d]
                p = judged.get(id(v), "?")
                if p == "?":
                    p = judged[id(v)] = sort_problem(emb.sort, v)
                if p:
                    bad.append((d, p))
                    if limit is not None and len(bad) >= limit:
                        break
        nm = self._label_of_dart
        return [
            Violation(
                "value sort",
                f"dart {nm(d)} has the {emb.name} value: {p}; a {emb.sort} value is needed "
                "(gmaprewrite.limits.limits(allow_nonfinite=True) allows NaN and ±inf)",
                (self.name(d),),
                clause=emb.name,
            )
            for d, p in bad
        ]

    def _cycle_violation(self, d: int, i: int, j: int) -> Violation:
        nm = self._label_of_dart
        x = d
        walked: list[int] = []
        for s in (i, j, i, j):
            y = int(self._alpha[s, x])
            if y < 0:
                msg = (
                    f"from dart {nm(d)} the path labelled {i} {j} {i} {j} stops after "
                    f"{' '.join(map(str, walked)) or 'nothing'} at {nm(x)}, which has no "
                    f"{s}-arc; complete the adjacent arcs first"
                )
                return Violation(
                    "Def 4 cycle",
                    msg,
                    (self.name(d),),
                    clause=f"{i}{j}{i}{j}",
                    details=(
                        ("dart", self.name(d)),
                        ("i", i),
                        ("j", j),
                        ("ends", ()),
                        ("stopped_at", (self.name(x),)),
                    ),
                )
            walked.append(s)
            x = y
        gloss = (
            "faces must be glued along whole edges"
            if (i, j) == (0, 2)
            else f"{j}-cells must be glued along whole {j - 1}-cells"
        )
        return Violation(
            "Def 4 cycle",
            f"from dart {nm(d)} the path labelled {i} {j} {i} {j} ends at {nm(x)}, not at "
            f"{nm(d)}; make (α{i} α{j})² the identity at {nm(d)} ({gloss})",
            (self.name(d), self.name(x)),
            clause=f"{i}{j}{i}{j}",
            details=(
                ("dart", self.name(d)),
                ("i", i),
                ("j", j),
                ("ends", (self.name(x),)),
                ("stopped_at", ()),
            ),
        )

    def _embedding_violations(
        self, col: _Column, total: bool, limit: int | None
    ) -> list[Violation]:
        out: list[Violation] = []
        emb = col.emb
        N = self._size
        full = self._count == N
        live = np.arange(N, dtype=np.int32) if full else self.darts()
        mask = col.mask[:N]
        defined = mask if full else np.take(mask, live)
        nm = self._label_of_dart
        if total and not bool(defined.all()):
            missing = live[~defined]
            if limit is not None:
                missing = missing[:limit]
            for d in missing.tolist():
                out.append(
                    Violation(
                        "Def 5 totality",
                        f"dart {nm(d)} has no {emb.name} value; an embedded G-map labels "
                        f"every dart (give its {emb.orbit} orbit a {emb.sort})",
                        (self.name(d),),
                        clause=emb.name,
                    )
                )
        dims = self._dims(emb.orbit)
        if not dims or not defined.any():
            return out
        rows, _ = self._state()
        pairs: list[tuple[int, int]] = []
        if bool(defined.all()):
            ident = self._count == N
            for i in dims:
                nb = rows[i] if ident else np.take(rows[i], live)
                diff = self._differs(col, live, nb, ident=ident)
                pairs.extend(zip(live[diff].tolist(), nb[diff].tolist()))
                if limit is not None and len(pairs) >= limit:
                    break
        else:
            lab = self.orbit_ids(emb.orbit)
            ds = live[defined]
            ids = lab[ds]
            order, starts = K.group(ids, ds)
            first = np.repeat(order[starts[:-1]], np.diff(starts))
            diff = self._differs(col, order, first)
            pairs.extend(zip(first[diff].tolist(), order[diff].tolist()))
        seen: set[frozenset[int]] = set()
        for d, e in pairs:
            key = frozenset((d, e))
            if key in seen:
                continue
            seen.add(key)
            if limit is not None and len(seen) > limit:
                break
            vd, ve = col.get(d), col.get(e)
            out.append(
                Violation(
                    "Def 5 consistency",
                    f"darts {nm(d)} and {nm(e)} are in one {emb.orbit}-orbit but carry "
                    f"different {emb.name} values {vd!r} and {ve!r}; give the whole orbit "
                    "one value",
                    (self.name(d), self.name(e)),
                    clause=emb.name,
                    details=(("embedding", emb.name), ("values", (vd, ve))),
                )
            )
        return out

    def _differs(
        self, col: _Column, xs: np.ndarray, ys: np.ndarray, *, ident: bool = False
    ) -> np.ndarray:
        """Where the values at xs and ys are both defined and differ.  With *ident*, xs is
        the identity ``0..N-1`` and every dart is defined (the fast path)."""
        N = len(xs)
        if col.codec is not None:
            diff = np.zeros(N, dtype=bool)
            for k in range(col.codec.width):
                row = col.data[k]
                vx = row[:N] if ident else np.take(row, xs)
                vy = np.take(row, ys)
                d = vx != vy
                if row.dtype.kind == "f" and d.any():  # one NaN (allow_nonfinite) is one value
                    d &= ~(np.isnan(vx) & np.isnan(vy))
                diff |= d
            if ident:
                return diff
            return diff & np.take(col.mask, xs) & np.take(col.mask, ys)
        both = np.take(col.mask, xs) & np.take(col.mask, ys)
        vx = col.data[xs]
        vy = col.data[ys]
        res = np.fromiter(
            (a is not b and bool(a != b) for a, b in zip(vx.tolist(), vy.tolist())),
            dtype=bool,
            count=len(xs),
        )
        return res & both

    def is_valid(self, *, total: bool = True) -> bool:
        """True when :meth:`validate` finds nothing.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.is_valid()
        True
        >>> _ = M.add_embedding("col: <0 1> -> color")    # no colour yet: not total (Def 5)
        >>> M.is_valid(), M.is_valid(total=False)
        (False, True)
        """
        return not self.validate(total=total, limit=1)

    # -- MapView (Def 8) ---------------------------------------------------------------------------------
    def collect(self, d: int, orbit: OrbitLike, name: str, *, partial: bool = False):
        """``π⟨o′⟩(d)``: the multiset of π-labels of the quotient ⟨o′⟩(d)/π (Def 8).

        One value per π-class *inside* the orbit graph ⟨o′⟩(d), i.e. per ⟨o′ ∩ o⟩-orbit
        of its darts (as :func:`gmaprewrite.gmap.quotient.collect`).  Raises
        :class:`EmbeddingError` when a class carries two values (no quotient, Def 6) or,
        unless *partial*, none.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> print(grid_quads(1, 1).collect(0, "<0 1>", "pos"))
        ⟦(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)⟧
        """
        from ..data.multiset import Multiset

        col = self._col(name)
        outer = self._dims(orbit)
        inner = tuple(i for i in outer if i in col.emb.orbit.dims)
        darts = self.orbit(d, outer).tolist()
        mv = self._rows_mv()
        rows = [mv[i] for i in inner]

        def clash(y: int, val: Any, v: Any) -> None:
            raise EmbeddingError(
                f"the {col.emb.name} class of dart {self._label_of_dart(y)} inside "
                f"⟨{' '.join(map(str, outer))}⟩({self._label_of_dart(d)}) carries "
                f"{val!r} and {v!r}: the quotient does not exist (Def 6)"
            )

        values = []
        for x, val in class_values(darts, rows, col.mask, col.get, clash):
            if val is not None:
                values.append(val)
            elif not partial:
                raise EmbeddingError(
                    f"cannot collect {col.emb.name}⟨{' '.join(map(str, outer))}⟩"
                    f"({self._label_of_dart(d)}): the {col.emb.orbit}-orbit of "
                    f"{self._label_of_dart(x)} inside it has no {col.emb.name} label "
                    "(Def 8 needs a total embedding)"
                )
        return Multiset(values)

    # -- conversion ------------------------------------------------------------------------------------
    def to_graph(self) -> Graph:
        """The literal n-G-map: nodes = dart names (indices when unnamed), arcs ``(u, i, v)``
        (loops ``(u, i, u)``) labelled i, node labels ``Labels`` records (Def 4, SPEC §6).

        Exact inverse of :meth:`from_graph` on graphs whose arc ids follow
        :meth:`Graph.undirected`.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> G = T.to_graph()
        >>> G == two_faces(), len(G.nodes), len(G.arcs)
        (True, 14, 42)
        """
        live = self.darts().tolist()
        names = [self.name(d) for d in live]
        if len(set(names)) != len(names):
            raise InvalidGraphError("two darts have the same name (an unnamed dart's index)")
        arcs: dict[Any, tuple[Any, Any]] = {}
        arc_labels: dict[Any, int] = {}
        for i in range(self._n + 1):
            row = self._alpha[i]
            for d, u in zip(live, names):
                e = int(row[d])
                if e < 0:
                    continue
                if not self.is_dart(e):
                    raise NotAGMapError(
                        f"dart {_fmt(u)} has α{i} pointing to slot {e}, which is not a live dart"
                    )
                v = self.name(e)
                arcs[(u, i, v)] = (u, v)
                arc_labels[(u, i, v)] = i
        node_labels: dict[Any, Any] = {}
        if self._cols:
            cols = list(self._cols.items())
            for d, u in zip(live, names):
                if self._flat:
                    v = cols[0][1].get(d)
                    if v is not None:
                        node_labels[u] = v
                    continue
                rec = {}
                for k, c in cols:
                    if c.mask[d]:
                        rec[k] = c.get(d)
                if rec:
                    node_labels[u] = Labels(rec)
        return Graph(names, arcs, node_labels, arc_labels)

    @classmethod
    def from_graph(cls, G: Graph, n: int, embeddings: Iterable[Embedding | str] = ()) -> GMap:
        """The store of a literal n-topological graph (darts named by the node ids).

        A node may lack some i-arcs (stored as −1, reported by :meth:`validate`);
        an arc label outside [0, n] or two i-arcs at one node cannot be stored and
        raise :class:`NotAGMapError`.  Node labels are ``Labels`` records whose kinds
        must be declared *embeddings* (a flat label is accepted with exactly one
        embedding).  Nodes named ``0 … N−1`` in order give an unnamed store.

        Examples
        --------
        >>> G = Graph.undirected("ab", [("a", "b", 0), ("a", "a", 1), ("b", "b", 1)],
        ...                      {"a": Labels(v=1)})
        >>> M = GMap.from_graph(G, 1, ["v: <1> -> real"])
        >>> M.name(M.alpha(M.dart("a"), 0)), M.label(M.dart("a"), "v"), M.to_graph() == G
        ('b', 1, True)
        """
        nodes = list(G.nodes)
        N = len(nodes)
        index = {v: k for k, v in enumerate(nodes)}
        embs = [_as_embedding(e) for e in embeddings]
        M = cls(n, N, embeddings=())
        rows = [[-1] * N for _ in range(M._n + 1)]
        for e, s, t, lab in G.arc_items():
            if not isinstance(lab, Integral) or isinstance(lab, bool) or not 0 <= lab <= M._n:
                raise NotAGMapError(
                    f"arc {e!r} is labelled {lab!r}; arcs of an {M._n}-topological graph are "
                    f"labelled 0..{M._n} (Def 3)"
                )
            si, ti = index[s], index[t]
            row = rows[int(lab)]
            if row[si] != -1:
                raise NotAGMapError(
                    f"dart {_fmt(s)} is the source of two {lab}-arcs (to {_fmt(nodes[row[si]])} "
                    f"and {_fmt(t)}); the store keeps exactly one {lab}-arc per dart (Def 4)",
                    [
                        Violation(
                            "Def 4 adjacent arcs",
                            f"dart {_fmt(s)} is the source of 2 {lab}-arcs",
                            (s,),
                            clause=f"several {lab}-arcs",
                        )
                    ],
                )
            row[si] = ti
        if N:
            M._alpha[:, :N] = np.array(rows, dtype=np.int32)
        if nodes != list(range(N)):
            M._names = [None] * M.capacity
            M._index = {}
            for k, v in enumerate(nodes):
                M._names[k] = v
                M._index[v] = k
        # labels
        by_name = {e.name: e for e in embs}
        if len(by_name) != len(embs):
            raise EmbeddingError("an embedding is declared twice")
        values: dict[str, dict[int, Any]] = {e.name: {} for e in embs}
        flat = None
        for k, v in enumerate(nodes):
            lab = G.node_label(v)
            if lab is None:
                continue
            if isinstance(lab, Labels):
                if flat:
                    raise EmbeddingError("the graph mixes flat labels and Labels records")
                flat = False
                for kind, val in lab.items():
                    if kind not in values:
                        raise EmbeddingError(
                            f"node {_fmt(v)} carries a {kind!r} label, but no embedding "
                            f"{kind!r} is declared; declare it (e.g. '{kind}: <1 2> -> sort')"
                        )
                    values[kind][k] = val
            else:
                if flat is False or len(embs) != 1:
                    raise EmbeddingError(
                        f"node {_fmt(v)} carries the flat label {lab!r}; flat labels need "
                        "exactly one declared embedding (use Labels records otherwise)"
                    )
                flat = True
                values[embs[0].name][k] = lab
        M._flat = bool(flat)
        for e in embs:
            vals = values[e.name]
            codec = choose_codec(e.sort, vals.values())
            M._dims(e.orbit)
            col = _Column(e, codec, M.capacity)
            M._put_column(e.name, col)
            if not vals:
                continue
            ds = np.fromiter(vals.keys(), dtype=np.int64, count=len(vals))
            if codec is not None:
                arr = np.array([codec.try_encode(x) for x in vals.values()], dtype=np.float64)
                col.data[:, ds] = arr.T
            else:
                for d, x in vals.items():
                    col.data[d] = x
            col.mask[ds] = True
        return M

    def copy(self) -> GMap:
        """An independent copy (same indices, names, embeddings and values).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> C = M.copy(); C.unsew(2, 2)
        [(2, 15), (3, 14)]
        >>> C == M, M.cell_counts(), C.cell_counts()
        (False, (6, 7, 2), (8, 8, 2))
        """
        M = object.__new__(GMap)
        M._n = self._n
        M._alpha = self._alpha.copy()
        M._alive = self._alive.copy()
        M._size = self._size
        M._count = self._count
        M._free = list(self._free)
        M._cols = {k: c.copy() for k, c in self._cols.items()}
        M._names = list(self._names) if self._names is not None else None
        M._index = dict(self._index) if self._index is not None else None
        M._flat = self._flat
        M._version = 0
        M._cache = {}
        M._dims_cache = {}
        M._mv = None
        M._tx = None
        M._view = None
        M._cv = None
        return M

    def compacted(
        self, order: OrbitType | str | Sequence[int] | np.ndarray | None = None
    ) -> tuple[GMap, np.ndarray]:
        """A copy whose live darts are renumbered 0 … k−1, and the map ``old index →
        new index`` (−1 for dead slots).  The copy is isomorphic to the map (the same
        map up to the numbering: :func:`is_isomorphic`), names and values travel with
        their darts.

        Parameters
        ----------
        order
            The new order of the live darts: ``None`` (default) keeps index order; an
            orbit type (text such as ``"<1 2>"`` or an
            :class:`~gmaprewrite.gmap.orbit_type.OrbitType`) numbers the darts orbit by
            orbit — orbits by their smallest dart, the darts of one orbit in index order
            (each orbit then occupies consecutive slots); a sequence of darts lists every
            live dart once, in its new order.

        Notes
        -----
        The numbering is where the darts' α entries and values lie in memory.  A rule
        application reads and writes a few orbits around its match; on a map larger than
        the processor caches every distinct 64-byte line it touches is a cache miss, so
        applications at scattered hooks cost more on a large map than on a small one.
        The builders (:mod:`gmaprewrite.gmap.build`) number darts face by face (a quad's
        8 darts are consecutive), so that a face rule touches one line per array, but a
        vertex of a quad grid then has its 8 darts in 4 faces, i.e. 4 lines per value
        row.  ``compacted(order="<1 2>")`` puts each vertex's darts side by side (one or
        two lines per row).  Measured on a quad grid of 10⁶ darts (``benchmarks/run.py``,
        hooks spread over the map, the generated Python applier): a vertex translation
        touches 7 lines instead of 22 and costs about 3.5 µs instead of 4.5 (2.8 µs on a
        map of 10³ darts); edge folding and face triangulation cost the same in either
        numbering, but an edge removal (its two faces then spread over 6 vertices: 33
        lines instead of 17) costs 5–12 % more: choose the numbering of the rules that
        run most.  The compiled tier (:mod:`gmaprewrite.engine.jit`) overlaps its misses:
        there the numbering matters less (2.5 µs instead of 2.8 at 10⁶ darts, 2.3 at
        10³).

        Raises
        ------
        InvalidGraphError
            When a sequence *order* does not list every live dart exactly once.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads, polygon
        >>> P = polygon(3)
        >>> P.delete_darts([0, 1])
        >>> C, new = P.compacted()
        >>> len(C), C.high_water, new.tolist()
        (4, 4, [-1, -1, 0, 1, 2, 3])
        >>> T = polygon(3)
        >>> C, new = T.compacted(order=[5, 4, 3, 2, 1, 0])
        >>> new.tolist(), C.alpha(int(new[2]), 1) == int(new[T.alpha(2, 1)])
        ([5, 4, 3, 2, 1, 0], True)

        Vertex by vertex: each ⟨1 2⟩-orbit on consecutive darts.

        >>> G = grid_quads(2, 2)
        >>> V, new = G.compacted(order="<1 2>")
        >>> [sorted(V.orbit(d, "<1 2>").tolist()) for d in (0, 2, 6)]   # corner, side, centre
        [[0, 1], [2, 3, 4, 5], [6, 7, 8, 9, 10, 11, 12, 13]]
        >>> is_isomorphic(V, G), V == G
        (True, False)
        """
        if order is None:
            live = self.darts()
        elif isinstance(order, (str, OrbitType)):
            live = self.orbit_groups(order)[0]
        else:
            live = np.asarray(order, dtype=np.int64).reshape(-1)
            mine = self.darts()
            if len(live) != len(mine) or not np.array_equal(np.sort(live), mine):
                raise InvalidGraphError(
                    f"the new order lists {len(live)} darts; it must list each of the "
                    f"{len(mine)} live darts once (a permutation of M.darts())"
                )
        N = self._size
        new = np.full(max(N, 1), -1, dtype=np.int32)
        new[live] = np.arange(len(live), dtype=np.int32)
        M = GMap(self._n, len(live))
        for i in range(self._n + 1):
            a = self._alpha[i, live]
            M._alpha[i, : len(live)] = np.where(a < 0, -1, new[np.where(a < 0, 0, a)])
        for k, c in self._cols.items():
            nc = _Column(c.emb, c.codec, M.capacity)
            nc.mask[: len(live)] = c.mask[live]
            nc.data[..., : len(live)] = c.data[..., live]
            M._put_column(k, nc)
        if self._names is not None:
            for d in live.tolist():
                nm = self._names[d]
                if nm is not None:
                    M.set_name(int(new[d]), nm)
        M._flat = self._flat
        return M, new

    def __eq__(self, other: object) -> bool:
        """Literal equality: same dimension, darts (indices and names), α, embeddings and
        values.  Isomorphism is :func:`is_isomorphic`."""
        if not isinstance(other, GMap):
            return NotImplemented
        if self is other:
            return True
        if self._n != other._n or self._count != other._count:
            return False
        a, b = self.darts(), other.darts()
        if not np.array_equal(a, b):
            return False
        if not np.array_equal(self._alpha[:, a], other._alpha[:, b]):
            return False
        if (self._names is not None or other._names is not None) and any(
            self.name(d) != other.name(d) for d in a.tolist()
        ):
            return False
        if self.embeddings != other.embeddings:
            return False
        return all(_columns_equal(self._cols[k], a, other._cols[k], b) for k in self._cols)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        """``GMap.from_literal(…)``, which evaluates back to an equal map (``GMap`` in
        scope, e.g. ``gr.GMap``), for maps of at most :data:`REPR_DARTS` live darts whose
        names are Python literals and whose values have a text
        (:func:`~gmaprewrite.gmap.codecs.value_to_text`); otherwise the summary
        ``<GMap n=… darts=… embeddings=[…]>``, which is not evaluable.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> M = polygon(1)
        >>> M
        GMap.from_literal(2, [(1, 1, 0), (0, 0, 1)], embeddings=['pos: <1 2> -> point2D'], values={'pos': [((0, 1), 'Point(1.0, 0.0)')]})
        >>> eval(repr(M)) == M
        True
        >>> polygon(40)
        <GMap n=2 darts=80 embeddings=['pos: ⟨1 2⟩ → point2D']>
        """
        literal = self._literal() if self._count <= REPR_DARTS else None
        if literal is not None:
            return literal
        embs = ", ".join(repr(str(e)) for e in self.embeddings)
        return f"<GMap n={self._n} darts={self._count} embeddings=[{embs}]>"

    def _literal(self) -> str | None:
        """The text of :meth:`from_literal` for this map, or ``None`` when a name is not
        a Python literal or a value has no text.  ``storage=`` is written only for the
        columns whose storage the values alone would not give (a history: a Fraction
        once stored, since removed)."""
        live = self.darts().tolist()
        alpha = [tuple(int(e) for e in self._alpha[:, d]) for d in live]
        kw: dict[str, Any] = {}
        if live != list(range(len(live))):
            kw["darts"] = live
        if self._names is not None:
            names = [self._names[d] for d in live]
            try:
                if ast.literal_eval(repr(names)) != names:
                    return None
            except (ValueError, SyntaxError):
                return None
            kw["names"] = names
        if self.embeddings:
            kw["embeddings"] = [f"{e.name}: {e.orbit.ascii()} -> {e.sort}" for e in self.embeddings]
            values: dict[str, list[tuple[tuple[int, ...], str]]] = {}
            for e in self.embeddings:
                col = self._cols[e.name]
                groups: dict[str, list[int]] = {}
                for d in live:
                    if col.mask[d]:
                        try:
                            text = value_to_text(col.get(d))
                        except EmbeddingError:
                            return None
                        groups.setdefault(text, []).append(d)
                values[e.name] = [(tuple(ds), t) for t, ds in groups.items()]
            kw["values"] = values
            mine, rebuilt = self.storage(), GMap.from_literal(self._n, alpha, **kw).storage()
            if mine != rebuilt:
                kw["storage"] = {k: v for k, v in mine.items() if rebuilt[k] != v}
        args = [str(self._n), repr(alpha), *(f"{k}={v!r}" for k, v in kw.items())]
        return f"GMap.from_literal({', '.join(args)})"

    @classmethod
    def from_literal(
        cls,
        n: int,
        alpha: Sequence[Sequence[int]],
        *,
        darts: Sequence[int] | None = None,
        names: Sequence[Hashable | None] | None = None,
        embeddings: Iterable[Embedding | str] = (),
        values: Mapping[str, Iterable[tuple[Iterable[int], str]]] | None = None,
        storage: Mapping[str, str] | None = None,
    ) -> GMap:
        """The map ``repr`` writes: ``alpha[k]`` = (α0, …, αn) of the k-th live dart (−1:
        no arc), *darts* its index (default 0, 1, …; other slots are free), *names* its
        name (``None``: none), *values* ``{embedding: [(darts, text), …]}`` with the texts
        of :func:`~gmaprewrite.gmap.codecs.value_to_text` (read by the safe
        :func:`~gmaprewrite.gmap.codecs.text_to_value`; unlisted darts are ⊥), *storage*
        ``{embedding: storage}`` as :meth:`add_embedding` takes it (default ``"auto"``).
        The map is built as given, valid or not (:meth:`validate` says).

        Examples
        --------
        >>> M = GMap.from_literal(1, [(5, 0), (3, 3), (0, 5)], darts=[0, 3, 5], names=["a", None, "c"])
        >>> M.darts().tolist(), M.name(3), M.name(M.alpha(0, 0)), M.is_valid()
        ([0, 3, 5], 3, 'c', True)
        """
        ds = list(range(len(alpha))) if darts is None else [int(d) for d in darts]
        if len(ds) != len(alpha) or len(set(ds)) != len(ds) or any(d < 0 for d in ds):
            raise InvalidGraphError(
                f"{len(alpha)} α rows for the darts {ds}: give one row per distinct dart index"
            )
        # slots up to the largest dart or α target (a dangling link may point past the
        # last live dart); those that are not darts are free
        size = max([-1, *ds, *(int(e) for row in alpha for e in row)]) + 1
        M = cls(n, size)
        for e in embeddings:
            M.add_embedding(e, storage=(storage or {}).get(_as_embedding(e).name, "auto"))
        free = sorted(set(range(size)) - set(ds))
        if free:
            M.delete_darts(free)
        for d, row in zip(ds, alpha):
            if len(row) != M._n + 1:
                raise InvalidGraphError(f"dart {d}: {len(row)} α entries for a {M._n}-G-map")
            for i, e in enumerate(row):
                if int(e) < -1:
                    raise InvalidGraphError(f"α{i} of dart {d} is {e}: a slot, or −1 (no arc)")
                M._alpha[i, d] = int(e)
        M._touch()
        if names is not None:
            for d, nm in zip(ds, names):
                if nm is not None:
                    M.set_name(d, nm)
        for name, groups in (values or {}).items():
            for group, text in groups:
                M.set_labels([int(d) for d in group], name, text_to_value(text))
        return M

    def __str__(self) -> str:
        embs = "; ".join(str(e) for e in self.embeddings)
        return f"{self._n}-G-map, {self._count} darts" + (f"; {embs}" if embs else "")

    # -- transactions ---------------------------------------------------------------------------------
    def transaction(self, label: str = "") -> Transaction:
        """Open a :class:`~gmaprewrite.gmap.transaction.Transaction`: the store's writes
        are journalled until it commits (``with`` exits normally) or rolls back (on any
        exception, ``BaseException`` included, which is re-raised); ``tx.undo()`` reverts
        a committed one.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1); before = M.copy()
        >>> with M.transaction() as tx:
        ...     M.link(0, 0, 5); _ = M.add_darts(2); M.delete_darts([7])
        >>> M == before
        False
        >>> tx.undo(); M == before
        True
        """
        return Transaction(self, label)

    @property
    def journal(self) -> Journal | None:
        """The journal of the innermost open transaction (``None``: none is open)."""
        return self._tx

    def lowlevel(self) -> StoreView:
        """The one low-level view of the raw arrays, for generated and vectorised writers
        (:class:`~gmaprewrite.gmap.transaction.StoreView`; writes through it are journalled
        by the writer).

        Examples
        --------
        >>> M = GMap(1, 3)
        >>> V = M.lowlevel()
        >>> V.alpha.shape, V.size, V.count, V.free
        ((2, 8), 3, 3, [])
        """
        v = self._view
        if v is None:
            v = self._view = StoreView(self)
        return v

    def _take(self, k: int, E: list | None, array: bool = False) -> Any:
        """Create *k* darts (free slots first; every αi a loop, every embedding ⊥),
        journalled in *E* when given; their indices, as a list (an int64 array with
        *array*)."""
        free = self._free
        a = self._size
        b = a + k
        if not free and 0 < k <= 16 and b <= self._alpha.shape[1]:
            # a few fresh slots (a local rule's created darts): pristine above the
            # high-water mark (α loops, masks False, objects None, no names: _grow,
            # add_embedding and the "fresh" undo keep them so), only liveness to set;
            # one entry restores the slots, the mark and the count
            if E is not None:
                E.append(("fresh", a, b, self._count))
            self._size = b
            self._colviews()[4][a:b] = b"\x01" * k  # one slice of the liveness bytes
            self._count += k
            self._touch()
            out = list(range(a, b))
            return np.asarray(out, dtype=np.int64) if array else out
        n_free = len(free)
        take = min(k, n_free)
        popped = free[n_free - take :] if take else []
        fresh = k - take
        a = self._size
        b = a + fresh
        if b > self._alpha.shape[1]:
            self._grow(b)
        if E is not None:
            if take:
                E.append(
                    ("sslots", Journal.small_state(self, popped))
                    if take <= 16
                    else ("slots", Journal.slot_state(self, popped))
                )
            if fresh:
                E.append(("fresh", a, b))
            E.append(("size", n_free, popped, a))
        if take:
            del free[n_free - take :]
        self._size = b
        if k > 16:  # many slots: numpy, the fresh ones as slices (no Python list)
            if take:
                arr = np.asarray(popped, dtype=np.int64)
                self._alpha[:, arr] = arr.astype(np.int32)
                self._alive[arr] = True
                for c in self._cols.values():
                    c.mask[arr] = False
                    if c.codec is None:
                        c.data[arr] = None
            if fresh:
                self._alpha[:, a:b] = np.arange(a, b, dtype=np.int32)
                self._alive[a:b] = True
                for c in self._cols.values():
                    c.mask[a:b] = False
                    if c.codec is None:
                        c.data[a:b] = None
            got = np.concatenate([np.asarray(popped, dtype=np.int64), np.arange(a, b)])
            out = got if array else got.tolist()
        elif not take:  # a few fresh slots: pristine above the high-water mark (α loops,
            # masks False, objects None, no names: _grow, add_embedding and the "fresh"
            # undo keep them so), only liveness to set
            out = list(range(a, b))
            self._colviews()[4][a:b] = b"\x01" * k  # one slice of the liveness bytes
        elif k:  # a few: dart by dart through memoryviews
            out = popped + list(range(a, b))
            for row in self._rows_mv():
                for d in out:
                    row[d] = d
            cv = self._colviews()
            alive = cv[2]
            for d in out:
                alive[d] = True
            for _name, mask, _rows, objs in cv[3]:
                for d in out:
                    mask[d] = False
                if objs is not None:
                    for d in out:
                        objs[d] = None
        else:
            out = []
        if E is not None:
            E.append(("count_abs", self._count))
        self._count += k
        self._touch()
        return np.asarray(out, dtype=np.int64) if array and k <= 16 else out

    def _release(self, ds: list[int], E: list | None) -> None:
        """Delete the live darts *ds* (distinct; no checks), journalled in *E* when given."""
        if not ds:
            return
        small = len(ds) <= 16
        if E is not None:
            E.append(
                ("dslots", Journal.deletion_state(self, ds))
                if small
                else ("slots", Journal.slot_state(self, ds))
            )
        names = self._names
        if names is not None:
            index = self._index
            assert index is not None
            for d in ds:
                nm = names[d]
                if nm is not None:
                    del index[nm]
                    names[d] = None
        if small:
            rows = self._rows_mv()
            cv = self._colviews()
            alive = cv[2]
            for d in ds:
                alive[d] = False
                for row in rows:
                    row[d] = d
            for _name, mask, _rows, objs in cv[3]:
                for d in ds:
                    mask[d] = False
                if objs is not None:
                    for d in ds:
                        objs[d] = None
        else:
            arr = np.asarray(ds, dtype=np.int64)
            self._alive[arr] = False
            self._alpha[:, arr] = arr.astype(np.int32)
            for c in self._cols.values():
                c.mask[arr] = False
                if c.codec is None:
                    c.data[arr] = None
        if E is not None:
            E.append(("free_len", len(self._free)))
        self._free.extend(ds)
        if E is not None:
            E.append(("count_abs", self._count))
        self._count -= len(ds)
        self._touch()

    # -- low-level mutation (the engine's API) ------------------------------------------------------------
    def add_darts(self, k: int, *, names: Iterable[Hashable] | None = None) -> np.ndarray:
        """Create *k* isolated darts (every αi a loop, every embedding ⊥); their indices.

        Deleted slots are reused first (O(1) per dart, amortised).  Journalled in an
        open :meth:`transaction`.

        Examples
        --------
        >>> M = GMap(2, 2)
        >>> M.delete_darts([0])
        >>> M.add_darts(3).tolist(), len(M)          # slot 0 is reused first
        ([0, 2, 3], 4)
        >>> M.add_darts(1, names=["z"]).tolist(), M.dart("z")
        ([4], 4)
        """
        k = int(k)
        if k < 0:
            raise InvalidGraphError("cannot add a negative number of darts")
        nl = None
        if names is not None:
            nl = list(names)
            if len(nl) != k:
                raise InvalidGraphError(f"{len(nl)} names for {k} new darts")
        E = self._tx.entries if self._tx is not None else None
        if k > _SMALL_ADD or E is not None or nl is not None:
            ds = np.array(self._take(k, E), dtype=np.int32)
        else:
            return np.array(self._add_darts_list(k), dtype=np.int32)
        if nl is not None:
            for d, nm in zip(ds.tolist(), nl):
                self.set_name(d, nm)
        return ds

    def _add_darts_list(self, k: int) -> list[int]:
        """:meth:`add_darts` without names, for a small *k* (no numpy temporaries): the
        same darts in the same order, as a list of ints (journalled in an open
        transaction).

        Examples
        --------
        >>> M = GMap(2, 3)
        >>> M.delete_darts([1])
        >>> M._add_darts_list(2), len(M)
        ([1, 3], 4)
        """
        return self._take(k, self._tx.entries if self._tx is not None else None)

    def add_dart(self, name: Hashable | None = None) -> int:
        """Create one isolated dart; its index.

        Examples
        --------
        >>> M = GMap(2)
        >>> a, b = M.add_dart("a"), M.add_dart("b")
        >>> M.link(0, a, b); M.name(M.alpha(a, 0))
        'b'
        """
        d = int(self.add_darts(1)[0])
        if name is not None:
            self.set_name(d, name)
        return d

    def delete_darts(self, ds: Iterable[int] | np.ndarray) -> None:
        """Delete darts (no checks: links from other darts to them are left dangling and
        reported by :meth:`validate`); their slots are recycled.  Journalled in an open
        :meth:`transaction`.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> P = polygon(2)
        >>> P.delete_darts([2, 3])
        >>> len(P), [v.condition for v in P.validate()][:1]      # 1 still points to deleted 2
        (2, ['store dangling link'])
        """
        arr = np.unique(
            np.asarray(list(ds) if not isinstance(ds, np.ndarray) else ds, dtype=np.int64)
        )
        if arr.size == 0:
            return
        if arr.min() < 0 or arr.max() >= self._size or not self._alive[arr].all():
            bad = next(int(d) for d in arr.tolist() if not self.is_dart(d))
            raise NotAGMapError(f"cannot delete {bad}: it is not a live dart")
        self._release(arr.tolist(), self._tx.entries if self._tx is not None else None)

    def link(self, i: int, d: int, e: int) -> None:
        """Set αi(d) = e and αi(e) = d (no checks; ``d == e`` makes an i-loop).

        Examples
        --------
        >>> M = GMap(1, 4)
        >>> M.link(0, 0, 1); M.link(0, 2, 3); M.link(1, 1, 2); M.link(1, 3, 0)
        >>> M.cell_counts(), M.is_closed(), M.is_valid()           # a closed 2-gon: 2 vertices, 2 edges
        ((2, 2), True, True)
        """
        A = self._alpha[i]
        if self._tx is not None:
            self._tx.entries.append(("alpha_many", [i, d, int(A[d]), i, e, int(A[e])]))
        A[d] = e
        A[e] = d
        self._touch()

    def link_many(
        self, i: int, ds: np.ndarray | Sequence[int], es: np.ndarray | Sequence[int]
    ) -> None:
        """Vectorised :meth:`link` of the pairs ``(ds[k], es[k])``.

        Examples
        --------
        >>> M = GMap(1, 4)
        >>> M.link_many(0, [0, 2], [1, 3]); M.link_many(1, [1, 3], [2, 0])
        >>> M.alphas().tolist()
        [[1, 0, 3, 2], [3, 2, 1, 0]]
        """
        A = self._alpha[i]
        ds = np.asarray(ds, dtype=np.int64)
        es = np.asarray(es, dtype=np.int64)
        if self._tx is not None:
            both = np.concatenate((ds, es))
            self._tx.entries.append(("alphas", i, both, A[both].copy()))
        A[ds] = es
        A[es] = ds
        self._touch()

    def unlink(self, i: int, d: int) -> None:
        """Make d and its former i-neighbour i-free (i-loops); no checks.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.unlink(2, 2)                    # only the pair 2–15: the α0 α2 α0 α2 cycle breaks
        >>> M.alpha(2, 2), M.alpha(3, 2), M.is_valid()
        (2, 14, False)
        """
        A = self._alpha[i]
        e = int(A[d])
        if self._tx is not None:
            self._tx.entries.append(
                ("alpha_many", [i, d, e] + ([i, e, int(A[e])] if e >= 0 else []))
            )
        A[d] = d
        if e >= 0:
            A[e] = e
        self._touch()

    def set_alpha(self, i: int, d: int, e: int) -> None:
        """Set αi(d) = e only (directed; −1 removes the i-arc).  For partial graphs.

        Examples
        --------
        >>> M = GMap(0, 2)
        >>> M.set_alpha(0, 0, 1)              # directed: α0(1) is still 1
        >>> M.alpha(0, 0), M.alpha(1, 0), [v.condition for v in M.validate()]
        (1, 1, ['Def 4 symmetry'])
        """
        if self._tx is not None:
            self._tx.entries.append(("alpha", i, d, int(self._alpha[i, d])))
        self._alpha[i, d] = e
        self._touch()

    def _sew_pairs(self, i: int, d: int, e: int, *, sewing: bool) -> list[tuple[int, int]]:
        """The pairs (x, y) to i-sew (or, with ``sewing=False``, unsew) with (d, e)."""
        if not 0 <= i <= self._n:
            raise SewingError(f"there is no α{i} in a {self._n}-G-map (dimensions 0..{self._n})")
        d = self._check_dart(d)
        J = [j for j in range(self._n + 1) if abs(j - i) >= 2]
        A = self._alpha
        nm = self._label_of_dart
        if not sewing:
            pairs = []
            seen: set[int] = set()
            for x in self.orbit(d, J).tolist():
                if x in seen:
                    continue
                y = int(A[i, x])
                if y == x or y < 0:
                    raise SewingError(
                        f"cannot {i}-unsew dart {nm(d)}: dart {nm(x)} of its "
                        f"⟨{' '.join(map(str, J))}⟩-orbit is {i}-free"
                    )
                seen.update((x, y))
                pairs.append((x, y))
            return pairs
        e = self._check_dart(e)
        if d == e:
            raise SewingError(f"cannot {i}-sew dart {nm(d)} with itself")
        pair = {d: e, e: d}
        order = [(d, e)]
        k = 0
        while k < len(order):
            x, y = order[k]
            k += 1
            for z in (x, y):
                a = int(A[i, z])
                if a != z:
                    raise SewingError(
                        f"cannot {i}-sew {nm(d)} and {nm(e)}: dart {nm(z)} is already "
                        f"{i}-sewn to {nm(a) if a >= 0 else 'nothing (no α' + str(i) + ')'}; "
                        f"{i}-unsew it first"
                    )
            for j in J:
                x2, y2 = int(A[j, x]), int(A[j, y])
                if x2 < 0 or y2 < 0:
                    raise SewingError(
                        f"cannot {i}-sew {nm(d)} and {nm(e)}: dart {nm(x if x2 < 0 else y)} "
                        f"has no α{j}"
                    )
                px, py = pair.get(x2), pair.get(y2)
                if px is None and py is None:
                    if x2 == y2:
                        raise SewingError(
                            f"cannot {i}-sew {nm(d)} and {nm(e)}: the parallel walk of the "
                            f"⟨{' '.join(map(str, J))}⟩-orbits would sew dart {nm(x2)} "
                            "with itself"
                        )
                    pair[x2] = y2
                    pair[y2] = x2
                    order.append((x2, y2))
                elif px != y2 or py != x2:
                    raise SewingError(
                        f"cannot {i}-sew {nm(d)} and {nm(e)}: their "
                        f"⟨{' '.join(map(str, J))}⟩-orbits are not isomorphic (α{j} leads "
                        f"from the pair {nm(x)}–{nm(y)} to {nm(x2)} and {nm(y2)}, which "
                        "the walk pairs differently); the αi αj αi αj cycles would break"
                    )
        return order

    def can_sew(self, i: int, d: int, e: int) -> bool:
        """True when :meth:`sew` would succeed topologically (embeddings not checked).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import disjoint_union, polygon
        >>> M = disjoint_union(polygon(3, pos=None), polygon(3, pos=None))
        >>> M.can_sew(2, 0, 7)
        True
        >>> pairs = M.sew(2, 0, 7)
        >>> M.can_sew(2, 0, 8), M.can_sew(2, 2, 9)       # 0 is already 2-sewn; 2 and 9 are free
        (False, True)
        """
        try:
            self._sew_pairs(i, d, e, sewing=True)
        except (SewingError, NotAGMapError):
            return False
        return True

    def sew(self, i: int, d: int, e: int, *, embeddings: str = "check") -> list[tuple[int, int]]:
        """i-sew darts *d* and *e*, CGAL style: the ⟨0..i−2, i+2..n⟩-orbits of d and e are
        walked in parallel and every pair is i-linked, so the i j i j cycles hold.

        Parameters
        ----------
        embeddings
            What to do with the embeddings whose orbit contains i (their orbits merge):
            ``"check"`` raises :class:`SewingError` when two merged orbits carry
            different values (⊥ on one side is no clash); ``"first"`` gives each merged orbit the value of d's side
            (or e's when d's is ⊥); ``"ignore"`` leaves values as they are.

        Returns
        -------
        The list of i-linked pairs ``(x, y)``, x on d's side.

        Raises
        ------
        SewingError
            Naming the darts and the reason (already sewn, orbits not isomorphic, values
            clash) — and the map is left unchanged.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> from gmaprewrite.gmap.build import disjoint_union
        >>> M = disjoint_union(polygon(3, pos=None), polygon(3, pos=None))
        >>> M.sew(2, 0, 7)
        [(0, 7), (1, 6)]
        >>> M.cell_counts()
        (4, 5, 2)
        >>> M.sew(2, 0, 8)
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.SewingError: cannot 2-sew 0 and 8: dart 0 is already 2-sewn to 7; 2-unsew it first
        """
        if embeddings not in ("check", "first", "ignore"):
            raise SewingError(
                f"embeddings must be 'check', 'first' or 'ignore', not {embeddings!r}"
            )
        pairs = self._sew_pairs(i, d, e, sewing=True)
        merging = [c for c in self._cols.values() if i in c.emb.orbit.dims]
        if embeddings == "check":
            for c in merging:
                for x, y in pairs:
                    if c.mask[x] and c.mask[y]:
                        vx, vy = c.get(x), c.get(y)
                        if vx != vy:
                            raise SewingError(
                                f"cannot {i}-sew {self._label_of_dart(d)} and "
                                f"{self._label_of_dart(e)}: the {c.emb.name} orbits of "
                                f"{self._label_of_dart(x)} ({vx!r}) and "
                                f"{self._label_of_dart(y)} ({vy!r}) would merge with two "
                                "values (Def 5); use embeddings='first' to keep d's values"
                            )
        A = self._alpha[i]
        if self._tx is not None:
            xs = [z for p in pairs for z in p]
            self._tx.entries.append(("alphas", i, np.asarray(xs, dtype=np.int64), A[xs].copy()))
        for x, y in pairs:
            A[x] = y
            A[y] = x
        self._touch()
        if embeddings == "first":
            for c in merging:
                done: set[int] = set()
                for x, y in pairs:
                    if x in done:
                        continue
                    v = c.get(x) if c.mask[x] else c.get(y)
                    ds = self.orbit(x, c.emb.orbit)
                    done.update(ds.tolist())
                    if v is not None:
                        if self._tx is not None:
                            self._tx.entries.append(Journal.cells_entry(self, c.emb.name, ds))
                        c.set(ds, v)
        return pairs

    def unsew(self, i: int, d: int) -> list[tuple[int, int]]:
        """i-unsew dart *d* (and its whole ⟨0..i−2, i+2..n⟩-orbit); the unlinked pairs.

        Values stay per dart, so split embedding orbits keep their value (consistent).
        Raises :class:`SewingError` when d (or a dart of its orbit) is i-free.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> M = grid_quads(2, 1)
        >>> M.unsew(2, 2)                     # the whole edge: both pairs
        [(2, 15), (3, 14)]
        >>> M.cell_counts(), M.component_count(), M.is_valid()
        ((8, 8, 2), 2, True)
        """
        pairs = self._sew_pairs(i, d, d, sewing=False)
        A = self._alpha[i]
        if self._tx is not None:
            xs = [z for p in pairs for z in p]
            self._tx.entries.append(("alphas", i, np.asarray(xs, dtype=np.int64), A[xs].copy()))
        for x, y in pairs:
            A[x] = x
            A[y] = y
        self._touch()
        return pairs

    # -- isomorphism -----------------------------------------------------------------------------------------
    def is_isomorphic(self, other: GMap) -> bool:
        """See :func:`is_isomorphic`.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import grid_quads, polygon
        >>> M = grid_quads(2, 1)
        >>> M.is_isomorphic(M.copy()), M.is_isomorphic(grid_quads(1, 2)), M.is_isomorphic(polygon(8))
        (True, False, False)
        """
        return is_isomorphic(self, other)

    def _repr_svg_(self) -> str | None:
        """Jupyter display (drawn by :mod:`gmaprewrite.draw`, imported on demand)."""
        from gmaprewrite.draw import repr_svg

        return repr_svg(self)

    def _repr_png_(self) -> bytes | None:
        """Jupyter display as PNG (see :meth:`_repr_svg_`)."""
        from gmaprewrite.draw import repr_png

        return repr_png(self)


def _columns_equal(ca: _Column, xs: np.ndarray, cb: _Column, ys: np.ndarray) -> bool:
    ma, mb = np.take(ca.mask, xs), np.take(cb.mask, ys)
    if not np.array_equal(ma, mb):
        return False
    xs, ys = xs[ma], ys[ma]
    if ca.codec is not None and cb.codec is not None and ca.codec.name == cb.codec.name:
        return bool(np.array_equal(ca.data[:, xs], cb.data[:, ys]))
    return all(ca.get(x) == cb.get(y) for x, y in zip(xs.tolist(), ys.tolist()))


def _invariants(M: GMap) -> np.ndarray:
    """A per-slot integer invariant preserved by isomorphisms (orbit sizes, borders)."""
    N = M.high_water
    key = np.zeros(N, dtype=np.int64)
    idx = np.arange(N, dtype=np.int32)
    rows, _ = M._state()
    for i in range(M.n + 1):
        key = key * 3 + (rows[i] == idx)
    for i in range(M.n + 1):
        for j in range(i + 1, M.n + 1):
            lab = M.orbit_ids((i, j))
            live = lab >= 0
            size = np.bincount(lab[live], minlength=N)
            key = (key * 1_000_003 + np.where(live, size[np.where(live, lab, 0)], 0)) % (2**61 - 1)
    return key


def is_isomorphic(a: GMap, b: GMap) -> bool:
    """True when there is a bijection of darts commuting with every αi and preserving
    every embedding value (names ignored).

    Connected components are matched by rooted walks: the root of a component of *a*
    is fixed, each candidate dart of *b* with the same local invariant is tried, and
    the map is propagated through α (linear per try).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon, grid_quads
    >>> M = polygon(4); N = polygon(4)
    >>> is_isomorphic(M, N), is_isomorphic(M, polygon(5))
    (True, False)
    >>> N.set_orbit_label(0, "pos", N.label(3, "pos")) is not None
    True
    >>> is_isomorphic(M, N)
    False
    """
    if a.n != b.n or len(a) != len(b):
        return False
    if set(a.embeddings) != set(b.embeddings):
        return False
    if a.cell_counts() != b.cell_counts():
        return False
    for k in a._cols:
        if int(np.count_nonzero(a._cols[k].mask[a.darts()])) != int(
            np.count_nonzero(b._cols[k].mask[b.darts()])
        ):
            return False
    ia, ib = _invariants(a), _invariants(b)
    da, db = a.darts(), b.darts()
    if not np.array_equal(np.sort(ia[da]), np.sort(ib[db])):
        return False
    comps_a = a.orbits(None)
    comps_b = b.orbits(None)
    used = [False] * len(comps_b)
    for ca in sorted(comps_a, key=len, reverse=True):
        keys_a = ia[ca]
        vals, counts = np.unique(keys_a, return_counts=True)
        root_key = vals[np.argmin(counts)]
        root = int(ca[np.flatnonzero(keys_a == root_key)[0]])
        sig = np.sort(keys_a)
        found = False
        for k, cb in enumerate(comps_b):
            if used[k] or len(cb) != len(ca):
                continue
            if not np.array_equal(sig, np.sort(ib[cb])):
                continue
            for cand in cb[ib[cb] == root_key].tolist():
                f = _rooted_walk(a, b, root, cand)
                if f is not None and _labels_match(a, b, f):
                    found = True
                    break
            if found:
                used[k] = True
                break
        if not found:
            return False
    return True


def _rooted_walk(a: GMap, b: GMap, ra: int, rb: int) -> dict[int, int] | None:
    mva, mvb = a._rows_mv(), b._rows_mv()
    f = {ra: rb}
    used = {rb}
    queue = [ra]
    k = 0
    dims = range(a.n + 1)
    while k < len(queue):
        x = queue[k]
        k += 1
        y = f[x]
        for i in dims:
            x2 = mva[i][x]
            y2 = mvb[i][y]
            if (x2 < 0) != (y2 < 0):
                return None
            if x2 < 0:
                continue
            fx2 = f.get(x2)
            if fx2 is None:
                if y2 in used:
                    return None
                f[x2] = y2
                used.add(y2)
                queue.append(x2)
            elif fx2 != y2:
                return None
    return f


def _labels_match(a: GMap, b: GMap, f: Mapping[int, int]) -> bool:
    if not a._cols:
        return True
    xs = np.fromiter(f.keys(), dtype=np.int64, count=len(f))
    ys = np.fromiter(f.values(), dtype=np.int64, count=len(f))
    return all(_columns_equal(a._cols[k], xs, b._cols[k], ys) for k in a._cols)

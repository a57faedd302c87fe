"""The store's one undo log, its transactions and its low-level view (SPEC §11).

Every rule application path (the generic and generated appliers of
:mod:`gmaprewrite.engine`, its batches — orbit rules' shape plans included — and the
numpy path of :mod:`gmaprewrite.orbitrules`) writes the store inside a :class:`Transaction`:

- ``with M.transaction() as tx:`` … commits on exit, and on **any** exception
  (``BaseException`` included: ``KeyboardInterrupt``, ``MemoryError``) restores the map
  bit-identically — α, liveness, free list, high-water mark, counts, names, every
  column's mask, data and storage — and re-raises;
- while a transaction is open, the store's own write methods (:meth:`GMap.add_darts`,
  :meth:`~GMap.delete_darts`, :meth:`~GMap.link`, :meth:`~GMap.link_many`,
  :meth:`~GMap.unlink`, :meth:`~GMap.set_alpha`, :meth:`~GMap.set_values`,
  :meth:`~GMap.set_label`, :meth:`~GMap.set_labels`, :meth:`~GMap.set_orbit_label`,
  :meth:`~GMap.set_name`, :meth:`~GMap.add_embedding`, :meth:`~GMap.remove_embedding`)
  journal themselves in its :class:`Journal`;
- writers that need raw speed (the generated appliers) get the arrays from the one
  low-level view :meth:`GMap.lowlevel` (:class:`StoreView`) and append the journal
  entries themselves (the entry formats are listed in :meth:`Journal.undo`) *before*
  each write, through :meth:`StoreView.take_slots`, :meth:`StoreView.release_slots`,
  :meth:`Journal.slot_state` …;
- after a commit, :meth:`Transaction.undo` reverts it (the engine's undo history keeps
  committed transactions).

A nested transaction commits into the enclosing one (whose rollback then undoes it
too); its own rollback undoes only its writes.

Examples
--------
>>> from gmaprewrite.gmap.build import grid_quads
>>> M = grid_quads(2, 1)
>>> before = M.copy()
>>> with M.transaction() as tx:
...     _ = M.unsew(2, 2)
...     _ = M.add_darts(3)
>>> len(M), M.component_count() > 1
(19, True)
>>> tx.undo(); M == before, M.is_valid()
(True, True)
>>> try:
...     with M.transaction():
...         M.delete_darts([0, 1])
...         raise KeyboardInterrupt
... except KeyboardInterrupt:
...     pass
>>> M == before, len(M)
(True, 16)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from operator import itemgetter
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import GmapRewriteError

if TYPE_CHECKING:  # pragma: no cover
    from .store import GMap

__all__ = ["LAYOUT", "Journal", "StoreView", "Transaction", "TransactionError", "bump_layout"]

LAYOUT: list[int] = [0]
"""The layout generation of the stores, one cell shared by all of them: it changes
whenever a store replaces an array that raw views may point into (α and liveness when
the store grows, a column's mask or data when it grows or switches storage, a column
added, removed or put back).  Views read while it held a value stay valid while it
still holds it (:meth:`StoreView.layout`); a change in another map only costs a
re-read."""


def bump_layout() -> None:
    """Record that some store's arrays were replaced (see :data:`LAYOUT`)."""
    LAYOUT[0] += 1


class TransactionError(GmapRewriteError):
    """A transaction used out of order (undo of an open or an undone transaction)."""


def _grown(data: np.ndarray, cap: int) -> np.ndarray:
    """*data* (a column's storage from before the arrays grew) padded to *cap* slots."""
    old = data.shape[-1]
    if old >= cap:
        return data
    if data.dtype == object:
        out = np.full(cap, None, dtype=object)
        out[:old] = data
        return out
    out = np.zeros((*data.shape[:-1], cap), dtype=data.dtype)
    out[..., :old] = data
    return out


def _one(s: int) -> Callable[[Any], tuple]:
    """``itemgetter(s)`` returning a 1-tuple, like ``itemgetter(s, t, …)`` does."""
    return lambda seq: (seq[s],)


class Journal:
    """The one undo log of the store: entries in execution order, undone in reverse.

    Each entry records what a write is about to overwrite; :meth:`undo` lists the
    formats.  :attr:`entries_factory` makes the entry list (the fault-injection tests
    replace it by a list that raises at its k-th append, i.e. before the k-th write).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> M = grid_quads(2, 1)
    >>> j = Journal("unsew by hand")
    >>> j.entries.append(("slots", Journal.slot_state(M, [2, 3, 14, 15])))
    >>> _ = M.unsew(2, 2); M.component_count()
    2
    >>> j.undo(M); M.component_count(), M == grid_quads(2, 1)
    (1, True)
    """

    __slots__ = ("entries", "label")

    entries_factory: Any = list
    """What makes a new entry list (``list``; a hook for fault-injection tests)."""

    def __init__(self, label: str = "") -> None:
        self.entries: list[tuple] = Journal.entries_factory()
        self.label = label

    def __len__(self) -> int:
        return len(self.entries)

    def __repr__(self) -> str:
        return f"<Journal {self.label!r}: {len(self.entries)} entries>"

    # snapshots ---------------------------------------------------------------------------
    @staticmethod
    def slot_state(M: GMap, slots: Sequence[int]) -> tuple:
        """Everything stored at *slots*: α, liveness, names, every column's mask and data
        (entry ``("slots", state)``)."""
        arr = np.asarray(slots, dtype=np.int64)
        alpha = M._alpha[:, arr].copy()
        alive = M._alive[arr].copy()
        cols = {}
        for k, c in M._cols.items():
            cols[k] = (c.mask[arr].copy(), c.data[..., arr].copy(), c.codec, c.data)
        names = [M._names[s] for s in arr.tolist()] if M._names is not None else None
        return (arr.tolist(), alpha, alive, cols, names)

    @staticmethod
    def small_state(M: GMap, slots: Sequence[int]) -> list[tuple]:
        """:meth:`slot_state` for a few slots, read element by element through
        memoryviews (entry ``("sslots", state)``)."""
        A = M._rows_mv()
        cv = M._colviews()
        alive = cv[2]
        views = cv[3]
        names = M._names
        out = []
        for s in slots:
            cs = [
                (name, mask[s], tuple([r[s] for r in rows]) if rows is not None else objs[s])
                for name, mask, rows, objs in views
            ]
            out.append((s, [a[s] for a in A], alive[s], cs, None if names is None else names[s]))
        return out

    @staticmethod
    def deletion_state(M: GMap, slots: Sequence[int]) -> tuple:
        """What deleting the live darts *slots* changes — α, masks, the values of object
        columns, names; a deletion leaves numeric values in place (entry ``("dslots",
        state)``: the slots, then per α row, per column mask and per object column the
        values at the slots, in slot order).  One C-level gather per row (``itemgetter``
        over the store's memoryviews): a few µs would otherwise go to Python loops."""
        get = itemgetter(*slots) if len(slots) > 1 else _one(slots[0])
        cv = M._colviews()
        names = M._names
        return (
            tuple(slots),
            [get(a) for a in M._rows_mv()],
            [get(mk) for _n, mk, _r, _o in cv[3]],
            [(name, get(o)) for name, _m, _r, o in cv[3] if o is not None],
            None if names is None else get(names),
        )

    @classmethod
    def _restore_deletion(cls, M: GMap, state: tuple) -> None:
        slots, rows, masks, objs, names = state
        alpha = M._alpha
        for i, vals in enumerate(rows):
            for s, a in zip(slots, vals):
                alpha[i, s] = a
        for s in slots:
            M._alive[s] = True
        for c, vals in zip(M._cols.values(), masks):
            for s, mk in zip(slots, vals):
                c.mask[s] = mk
        for name, vals in objs:
            data = M._cols[name].data
            for s, v in zip(slots, vals):
                data[s] = v
        if names is not None:
            cls._restore_names(M, slots, names)

    @staticmethod
    def cells_entry(M: GMap, name: str, darts: Any) -> tuple:
        """The entry ``("cells", …)`` saving column *name* at *darts* (mask, data and the
        storage, which a write may convert)."""
        c = M._cols[name]
        arr = np.asarray(darts, dtype=np.int64)
        return ("cells", name, arr, c.mask[arr].copy(), c.data[..., arr].copy(), c.codec, c.data)

    # restoring ----------------------------------------------------------------------------
    @staticmethod
    def _restore_storage(M: GMap, name: str, codec: Any, ref: np.ndarray) -> Any:
        c = M._cols[name]
        if c.codec is not codec:
            # the write converted the column's storage: back to the old array (padded
            # when the store grew since; a growth alone copies, so the current arrays
            # of the same storage hold everything written before)
            c.data, c.codec = _grown(ref, len(c.mask)), codec
            LAYOUT[0] += 1
        return c

    @staticmethod
    def _restore_names(M: GMap, slots: Sequence[int], names: Sequence[Any]) -> None:
        if M._names is None:
            if all(nm is None for nm in names):
                return
            M._names = [None] * M.capacity
            M._index = {}
        assert M._index is not None
        for s, nm in zip(slots, names):
            old = M._names[s]
            if old is not None and M._index.get(old) == s:
                del M._index[old]
            M._names[s] = nm
            if nm is not None:
                M._index[nm] = s

    @classmethod
    def _restore_slots(cls, M: GMap, state: tuple) -> None:
        slots, alpha, alive, cols, names = state
        arr = np.asarray(slots, dtype=np.int64)
        M._alpha[:, arr] = alpha
        M._alive[arr] = alive
        for k, (mask, data, codec, ref) in cols.items():
            c = cls._restore_storage(M, k, codec, ref)
            c.mask[arr] = mask
            c.data[..., arr] = data
        if names is not None:
            cls._restore_names(M, slots, names)

    @classmethod
    def _restore_small(cls, M: GMap, state: list[tuple]) -> None:
        for s, alpha, alive, cols, nm in state:
            for i, a in enumerate(alpha):
                M._alpha[i, s] = a
            M._alive[s] = alive
            for name, mask, val in cols:
                c = M._cols[name]
                c.mask[s] = mask
                if c.codec is not None and type(val) is tuple:
                    c.data[:, s] = val
                else:
                    c.data[s] = val
            if M._names is not None or nm is not None:
                cls._restore_names(M, [s], [nm])

    @staticmethod
    def _restore_buffer(M: GMap, targets: tuple, buf: np.ndarray) -> None:
        n = int(buf[0])
        if n <= 0:
            return
        rec = buf[1 : 1 + 3 * n].reshape(n, 3)
        codes = rec[:, 0].astype(np.int64)
        for code in np.unique(codes).tolist():
            sel = rec[codes == code]
            slots = sel[:, 1].astype(np.int64)
            t = targets[code]
            if t[0] == "alpha":
                M._alpha[t[1], slots] = sel[:, 2].astype(np.int64)
            elif t[0] == "mask":
                M._cols[t[1]].mask[slots] = sel[:, 2] != 0
            else:
                M._cols[t[1]].data[t[2], slots] = sel[:, 2]

    def undo(self, M: GMap) -> None:
        """Restore *M* to its state before the journalled writes.

        Entry formats (each saved *before* its write):

        - ``("alpha", i, d, old)``, ``("alphas", i, darts, olds)``, ``("alpha_many",
          [i, d, old, …])``, ``("row", i, darts, olds)``: α values;
        - ``("raw", name, darts, masks, rows)``: a float column's masks and rows (tuples);
          ``("rawf", name, darts, masks, flat)``: the same, the components of every dart
          one after the other in one flat tuple; ``("rawc", name, darts, masks, (row₀,
          row₁, …))``: the same, one tuple of values per component;
        - ``("rawbuf", targets, buf)``: a compiled writer's undo buffer
          (:mod:`gmaprewrite.engine.jit`), appended before the writer runs: ``buf[0]``
          records ``(target, slot, old value)`` follow as float64 triples, *targets*
          names the arrays by code (``("alpha", i)``, ``("mask", name)``, ``("data",
          name, component)``; resolved at undo time, so a store grown since is fine);
          every old value is read before any write, so the records' order is free;
        - ``("cells", name, darts, masks, data, codec, storage)``: :meth:`cells_entry`;
        - ``("objs", name, [(d, mask, value), …])``: an object column dart by dart;
        - ``("slots", state)`` / ``("sslots", state)`` / ``("dslots", state)``:
          :meth:`slot_state` / :meth:`small_state` of slots about to be reused or
          deleted, :meth:`deletion_state` of a few live darts about to be deleted;
        - ``("fresh", lo, hi)``: slots above the old high-water mark, back to never used;
          ``("fresh", lo, hi, count)`` also sets the high-water mark back to *lo* and the
          number of live darts to *count* (a few fresh slots taken with no free one);
        - ``("free_push", k)`` / ``("free_pop", popped, old_size)``: the free list and
          the high-water mark; ``("count", delta)``: the number of live darts; their
          absolute forms ``("free_len", n)``, ``("size", n_free, popped, old_size)``,
          ``("count_abs", old)`` are safe whether or not the write happened;
        - ``("name", d, old)``: a dart name, ``("names_init",)``: the first one;
          ``("emb_add", name)`` /
          ``("emb_del", name, column, order)``: a declared embedding.
        """
        for e in reversed(self.entries):
            op = e[0]
            if op == "raw":
                _, name, darts, masks, rows = e
                c = M._cols[name]
                if darts:
                    arr = np.asarray(darts, dtype=np.int64)
                    c.mask[arr] = masks
                    c.data[:, arr] = np.asarray(rows, dtype=np.float64).reshape(len(darts), -1).T
            elif op == "rawc":
                _, name, darts, masks, rows = e
                c = M._cols[name]
                for k, d in enumerate(darts):
                    c.mask[d] = masks[k]
                    for comp, row in enumerate(rows):
                        c.data[comp, d] = row[k]
            elif op == "rawf":
                _, name, darts, masks, flat = e
                c = M._cols[name]
                w = len(flat) // len(darts)
                for k, d in enumerate(darts):
                    c.mask[d] = masks[k]
                    c.data[:, d] = flat[k * w : (k + 1) * w]
            elif op == "rawbuf":
                self._restore_buffer(M, e[1], e[2])
            elif op == "cells":
                _, name, arr, masks, data, codec, ref = e
                c = self._restore_storage(M, name, codec, ref)
                c.mask[arr] = masks
                c.data[..., arr] = data
            elif op == "objs":
                c = M._cols[e[1]]
                for d, mk, v in reversed(e[2]):
                    c.mask[d] = mk
                    c.data[d] = v
            elif op == "alpha":
                _, i, d, old = e
                M._alpha[i, d] = old
            elif op == "alpha_many":
                flat = e[1]
                alpha = M._alpha
                for k in range(len(flat) - 3, -1, -3):
                    alpha[flat[k], flat[k + 1]] = flat[k + 2]
            elif op == "row":
                _, i, ds, olds = e
                row = M._rows_mv()[i]
                for d, old in zip(ds, olds):
                    row[d] = old
            elif op == "alphas":
                _, i, arr, old = e
                M._alpha[i, arr] = old
            elif op == "slots":
                self._restore_slots(M, e[1])
            elif op == "sslots":
                self._restore_small(M, e[1])
            elif op == "dslots":
                self._restore_deletion(M, e[1])
            elif op == "fresh":
                lo, hi = e[1], e[2]
                if len(e) == 4:
                    M._size = lo
                    M._count = e[3]
                M._alpha[:, lo:hi] = np.arange(lo, hi, dtype=np.int32)
                M._alive[lo:hi] = False
                for c in M._cols.values():
                    c.mask[lo:hi] = False
                    if c.codec is None:
                        c.data[lo:hi] = None
                if M._names is not None:
                    for s in range(lo, hi):
                        nm = M._names[s]
                        if nm is not None:
                            M._names[s] = None
                            if M._index is not None and M._index.get(nm) == s:
                                del M._index[nm]
            elif op == "free_push":
                k = e[1]
                if k:
                    del M._free[len(M._free) - k :]
            elif op == "free_pop":
                _, popped, old_size = e
                M._free.extend(popped)
                M._size = old_size
            elif op == "count":
                M._count -= e[1]
            elif op == "free_len":
                del M._free[e[1] :]
            elif op == "size":
                _, n_free, popped, old_size = e
                del M._free[n_free - len(popped) :]
                M._free.extend(popped)
                M._size = old_size
            elif op == "count_abs":
                M._count = e[1]
            elif op == "name":
                _, d, old = e
                self._restore_names(M, [d], [old])
            elif op == "names_init":
                M._names = None
                M._index = None
            elif op == "emb_add":
                M._cols.pop(e[1], None)
                LAYOUT[0] += 1
            elif op == "emb_del":
                _, name, col, order = e
                M._cols[name] = col
                for k in order:  # the declaration order
                    if k in M._cols:
                        M._cols[k] = M._cols.pop(k)
                LAYOUT[0] += 1
            else:  # pragma: no cover
                raise AssertionError(op)
        M._mv = None
        M._touch()


class Transaction:
    """An open or finished transaction of one :class:`GMap` (see the module text).

    Made by :meth:`GMap.transaction`; open at once.  Use it as a context manager, or
    call :meth:`commit` / :meth:`rollback` yourself (the engine does).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> P = polygon(3)
    >>> tx = P.transaction("by hand")
    >>> P.unlink(0, 0); tx.state, len(tx.journal) > 0
    ('open', True)
    >>> tx.rollback(); tx.state, P.is_valid()
    ('rolled back', True)
    """

    __slots__ = ("M", "journal", "outer", "state")

    def __init__(self, M: GMap, label: str = "") -> None:
        self.M = M
        self.journal = Journal(label)
        self.outer: Journal | None = M._tx
        self.state = "open"
        M._tx = self.journal

    @property
    def entries(self) -> list[tuple]:
        """The journal's entry list (raw writers append to it, before each write)."""
        return self.journal.entries

    def __enter__(self) -> Transaction:
        return self

    def __exit__(self, et: Any, ev: Any, tb: Any) -> bool:
        if et is None:
            self.commit()
        else:
            self.rollback()
        return False

    def _close(self) -> None:
        if self.state != "open":
            raise TransactionError(f"the transaction is already {self.state}")
        if self.M._tx is not self.journal:
            raise TransactionError("an inner transaction of this map is still open")
        self.M._tx = self.outer

    def commit(self) -> None:
        """Keep the writes (into the enclosing transaction's journal when nested)."""
        self._close()
        self.state = "committed"
        if self.outer is not None:
            self.outer.entries.extend(self.journal.entries)
        self.M._touch()

    def rollback(self) -> None:
        """Undo every write of this transaction; it is closed."""
        self._close()
        self.state = "rolled back"
        if len(self.journal.entries):
            self.journal.undo(self.M)

    def undo(self) -> None:
        """Revert a committed transaction (the map must not have changed since in ways
        the journal does not know; the engine's history undoes in reverse order)."""
        if self.state != "committed":
            raise TransactionError(f"only a committed transaction can be undone, not {self.state}")
        if self.M._tx is not None and self.outer is None:
            raise TransactionError("cannot undo while another transaction of this map is open")
        self.state = "undone"
        self.journal.undo(self.M)

    def __repr__(self) -> str:
        return f"<Transaction {self.journal.label!r} {self.state}: {len(self.journal)} entries>"


class StoreView:
    """The one low-level view of a :class:`GMap` for generated and vectorised writers.

    It hands out the store's raw arrays — ``alpha`` (int32, shape ``(n + 1,
    capacity)``), ``alive`` (bool), ``rows`` (one memoryview per α row), ``columns``
    (``{name: column}`` with ``mask``, ``data`` and ``codec``) — and the journalled
    slot primitives (:meth:`take_slots`, :meth:`release_slots`).  Writes through it
    must be journalled by the writer *before* they happen, in the open transaction's
    journal (:attr:`GMap.journal`); the arrays are replaced when the store grows
    (:meth:`valid`), so views are re-read after :meth:`reserve`.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> P = polygon(3)
    >>> V = P.lowlevel()
    >>> int(V.alpha[0, 0]), V.rows[1][0], V.size, V.count, sorted(V.columns)
    (1, 5, 6, 6, ['pos'])
    >>> with P.transaction() as tx:
    ...     ds = V.take_slots(2, tx.entries)
    >>> ds, V.size, V.count, P.is_valid(total=False)
    ([6, 7], 8, 8, True)
    >>> tx.undo(); len(P), P.high_water
    (6, 6)
    """

    __slots__ = ("M", "state")

    def __init__(self, M: GMap) -> None:
        self.M = M
        self.state: dict[str, Any] = {}
        """Per-map state of application paths, kept with the store and dropped with it
        (the orbit-rule executor keeps its engine here: ``state["engine"]``)."""

    @property
    def alpha(self) -> np.ndarray:
        return self.M._alpha

    @property
    def alive(self) -> np.ndarray:
        return self.M._alive

    @property
    def rows(self) -> list[memoryview]:
        """One memoryview per α row (cached until the arrays grow)."""
        return self.M._rows_mv()

    @property
    def columns(self) -> dict[str, Any]:
        return self.M._cols

    def column(self, name: str) -> Any:
        """The column of embedding *name* (an :class:`~gmaprewrite.errors.EmbeddingError`
        names the declared ones when there is none)."""
        return self.M._col(name)

    @property
    def names(self) -> list[Any] | None:
        """The per-slot dart names (``None`` when no dart has one); read only."""
        return self.M._names

    @property
    def size(self) -> int:
        """The high-water mark (slots ``0 … size−1`` are in use or free)."""
        return self.M._size

    @property
    def count(self) -> int:
        return self.M._count

    @property
    def free(self) -> list[int]:
        """The free slots (read only; :meth:`take_slots` pops them)."""
        return self.M._free

    def valid(self, alpha: np.ndarray) -> bool:
        """Whether *alpha* (read earlier) is still the store's α array."""
        return alpha is self.M._alpha

    @property
    def layout(self) -> list[int]:
        """The layout generation cell :data:`LAYOUT`: views read from this store while
        ``layout[0]`` held a value still point into its arrays while it holds it.

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> P = polygon(3)
        >>> cell = P.lowlevel().layout; g = cell[0]
        >>> P.link(0, 0, 1); cell[0] == g              # a write: same arrays
        True
        >>> _ = P.add_darts(100); cell[0] == g         # the arrays grew
        False
        """
        return LAYOUT

    def reserve(self, extra: int) -> bool:
        """Make room for *extra* more fresh slots; True when the arrays were replaced."""
        M = self.M
        need = M._size + max(0, extra - len(M._free))
        if need > M._alpha.shape[1]:
            M._grow(need)
            return True
        return False

    def take_slots(self, k: int, E: list, *, array: bool = False) -> Any:
        """Create *k* isolated darts like :meth:`GMap.add_darts` (free slots first, the
        arrays grown when needed), journalled in *E*; their indices (a list, or an int64
        array with *array*: no Python list for a large batch)."""
        return self.M._take(k, E, array)

    def release_slots(self, darts: Sequence[int], E: list) -> None:
        """Delete live *darts* like :meth:`GMap.delete_darts` (α loops, ⊥, names
        removed, slots to the free list), journalled in *E*; no checks."""
        self.M._release(list(darts), E)

    def touch(self) -> None:
        """Tell the store its arrays changed (forget cached orbit labellings)."""
        self.M._touch()

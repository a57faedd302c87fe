"""Fault injection at every write position of an application (issue 20 item 1).

A *position* is either a journal entry being appended (just before the write it
protects: the store's undo log takes every entry through one list,
:attr:`gmaprewrite.gmap.transaction.Journal.entries_factory`) or the return of one of
the store's write methods (just after a write).  :func:`check_every_position` runs an
application once to count the positions, then once per position on a fresh map with an
exception raised there — ``KeyboardInterrupt``, ``MemoryError``, ``ValueError`` and a
library error in turn — and checks that the exception comes out, that the map is bit for
bit what it was (:func:`tests.engine._kit.snapshot`), still valid, and that the same
application then succeeds with the same result as on an untouched map (no cache or
journal left half-way).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from gmaprewrite.errors import EmbeddingError
from gmaprewrite.gmap import store as store_mod
from gmaprewrite.gmap.store import GMap
from gmaprewrite.gmap.transaction import Journal

from .engine._kit import same_snapshot, snapshot

#: The exception types injected in turn (BaseException subclasses included).
KINDS: list[type[BaseException]] = [KeyboardInterrupt, MemoryError, ValueError, EmbeddingError]

#: The store's write methods (and the column writer) wrapped to fail after writing.
WRITERS = [
    (GMap, "add_darts"),
    (GMap, "delete_darts"),
    (GMap, "link"),
    (GMap, "link_many"),
    (GMap, "unlink"),
    (GMap, "set_alpha"),
    (GMap, "set_values"),
    (GMap, "set_label"),
    (GMap, "set_labels"),
    (GMap, "set_orbit_label"),
    (GMap, "set_name"),
    (GMap, "_take"),
    (GMap, "_release"),
    (store_mod._Column, "set"),
]


class Injected:
    """Counts positions; raises ``kind`` at position *k* (0: never)."""

    def __init__(self, k: int = 0, kind: type[BaseException] = ValueError) -> None:
        self.k = k
        self.kind = kind
        self.n = 0

    def tick(self) -> None:
        self.n += 1
        if self.n == self.k:
            raise self.kind(f"fault injected at write position {self.k}")


def _entries_factory(inj: Injected) -> Callable[[], list]:
    class Entries(list):
        __slots__ = ()

        def append(self, x: Any) -> None:
            inj.tick()
            super().append(x)

        def extend(self, xs: Any) -> None:
            xs = list(xs)
            for _ in xs:
                inj.tick()
            super().extend(xs)

        def __iadd__(self, xs: Any):
            self.extend(xs)
            return self

    return Entries


def install(monkeypatch: Any, inj: Injected) -> None:
    """Route every journal entry and every store write through *inj*."""
    monkeypatch.setattr(Journal, "entries_factory", _entries_factory(inj))
    for owner, name in WRITERS:
        real = getattr(owner, name)

        def wrapped(*args: Any, __real: Any = real, **kw: Any) -> Any:
            out = __real(*args, **kw)
            inj.tick()
            return out

        monkeypatch.setattr(owner, name, wrapped)


def pristine_above_high_water(M: GMap) -> bool:
    """Whether the slots at and above the high-water mark are as never used (α loops,
    dead, masks False, no object value, no name): the store hands them out setting only
    their liveness."""
    V = M.lowlevel()
    hw = V.size
    return bool(
        (V.alpha[:, hw:] == np.arange(hw, V.alive.shape[0])).all()
        and not V.alive[hw:].any()
        and not any(c.mask[hw:].any() for c in V.columns.values())
        and all(v is None for c in V.columns.values() if c.codec is None for v in c.data[hw:])
        and (V.names is None or all(nm is None for nm in V.names[hw:]))
    )


def check_every_position(
    monkeypatch: Any,
    make: Callable[[], Any],
    run: Callable[[Any], Any],
    *,
    max_positions: int = 400,
) -> int:
    """Inject a fault at every write position of ``run(state)`` (``state = make()``
    returns ``(M, ...)`` with the map first); the number of positions checked.

    *run* is first run once on a fresh state without faults, so that the counted run
    takes the path the injected runs take: what an application leaves for the next one
    (an orbit rule's last shape plan tried first, a rule's compiled tier) is then the
    same for all of them."""
    run(make())
    ref_state = make()
    inj = Injected()
    with monkeypatch.context() as mp:
        install(mp, inj)
        run(ref_state)
    total = inj.n
    assert total > 0, "the application writes nothing: no position to check"
    expected = snapshot(ref_state[0])
    for k in range(1, min(total, max_positions) + 1):
        state = make()
        M = state[0]
        before = snapshot(M)
        valid = M.is_valid()
        kind = KINDS[k % len(KINDS)]
        inj = Injected(k, kind)
        raised: BaseException | None = None
        with monkeypatch.context() as mp:
            install(mp, inj)
            try:
                run(state)
            except BaseException as exc:  # the point of the test
                raised = exc
        assert isinstance(raised, kind), (k, total, raised)
        assert same_snapshot(before, snapshot(M)), f"position {k}/{total} ({kind.__name__})"
        assert M.is_valid() == valid, f"position {k}/{total}: validity changed"
        assert pristine_above_high_water(M), f"position {k}/{total}: a fresh slot kept a write"
        # the same application now succeeds as on an untouched map
        run(state)
        assert same_snapshot(expected, snapshot(M)), f"after the fault at {k}/{total}"
    return total

"""One value per class: the inner loop of ``π⟨o′⟩(d)`` (Def 8) on raw α rows.

:meth:`gmaprewrite.gmap.store.GMap.collect`, the engine's compiled collects
(:mod:`gmaprewrite.engine.terms`) split the darts of an orbit into the classes of a
smaller orbit and read one label per class; this is that loop, once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

__all__ = ["class_values"]


def class_values(
    darts: Sequence[int],
    rows: Sequence[Any],
    mask: Any,
    read: Callable[[int], Any],
    clash: Callable[[int, Any, Any], Any],
) -> list[tuple[int, Any]]:
    """``(first dart, value)`` for each class of *darts* under the α rows *rows*.

    Classes are met in the order of *darts* (a class is the closure of its first dart
    under *rows*; negative entries are free links); its value is ``read(y)`` of its
    labelled darts (``mask[y]``), ``None`` when none is labelled.  Two different values
    in one class call ``clash(y, first, other)``, which is expected to raise.

    Examples
    --------
    >>> a1 = [1, 0, 3, 2]                      # α1 pairs 0–1 and 2–3
    >>> vals = ["p", "p", "q", None]
    >>> class_values([0, 1, 2, 3], [a1], [v is not None for v in vals], vals.__getitem__, None)
    [(0, 'p'), (2, 'q')]
    """
    done: set[int] = set()
    out: list[tuple[int, Any]] = []
    for x in darts:
        if x in done:
            continue
        cls = [x]
        done.add(x)
        j = 0
        while j < len(cls):
            y = cls[j]
            j += 1
            for r in rows:
                z = r[y]
                if z >= 0 and z not in done:
                    done.add(z)
                    cls.append(z)
        val = None
        for y in cls:
            if mask[y]:
                v = read(y)
                if val is None:
                    val = v
                elif v != val:
                    clash(y, val, v)
        out.append((x, val))
    return out

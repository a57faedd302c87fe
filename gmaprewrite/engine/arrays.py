"""The engine's numpy executor: a vectorised write plan applied in one transaction (SPEC §11).

A plan compiler that works on whole arrays matches and evaluates *before* any write and
hands the executor an :class:`ArrayPlan` — pure data: the darts of every rule node
(slot ``r * N + m`` is the m-th dart of the r-th R node), the nodes to create and to
delete, the links to make (an R letter links node a's darts to a permutation of them, an
R arc node a's to node b's), and per embedding the result's classes, their values (read
on the map before the change) and which of them spread to the whole result orbit.
:func:`execute` writes it inside one store transaction (the one journal,
:class:`~gmaprewrite.gmap.transaction.Journal`): creations, isolations of the deleted
darts, the links, every class value, the propagation of the expressed values to the
whole orbit of the result with clash detection (two values meeting in one orbit: the
overlap of Lemma 2, or a rule merging orbits without an expression), the deletions.
Any exception leaves the map bit-identical.

The orbit rules' numpy path (:mod:`gmaprewrite.orbitrules.engine`: orbits above
``orbitrules.plans.LIMIT``, gathers, unsafe rules, ``verify=True``, the batches the
shape plans do not take) is such a compiler; the engine's other paths (generic,
generated, vectorised batches) run compiled rule schemes (:mod:`.plan`).

Examples
--------
>>> import numpy as np
>>> from gmaprewrite.gmap.build import polygon
>>> M = polygon(2)
>>> plan = ArrayPlan(
...     "cut", 2, ("a", "b"), {"a": np.array([0, 2])}, kept=("a",), created=("b",), deleted=(),
...     letters=(), arcs=(("a", "b", 2),), embeddings=())
>>> r = execute(M, plan)
>>> r.added.tolist(), [M.alpha(d, 2) for d in (0, 2)]
([4, 5], [4, 5])
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import EmbeddingError, Violation
from ..gmap.orbit_type import Embedding
from ..gmap.store import GMap
from ..gmap.transaction import Journal

__all__ = ["ArrayEmbedding", "ArrayPlan", "ArrayResult", "execute", "first_occurrences"]


@dataclass(frozen=True, eq=False)
class ArrayEmbedding:
    """One embedding of an :class:`ArrayPlan`: the class label (its least slot) of every
    slot, the class roots (sorted), one value per root (a list, or a float array roots ×
    width), which roots spread their value to the whole result orbit (``expressed``),
    and the R nodes whose orbit leaves the rule (``open_nodes``: preserved nodes with an
    open dimension of the embedding)."""

    emb: Embedding
    cls: np.ndarray
    roots: np.ndarray
    values: Any
    expressed: np.ndarray
    open_nodes: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class ArrayPlan:
    """A vectorised write plan (see the module docstring): *nodes* are the R nodes in
    slot order, *matched* the darts of the L nodes (N each), *kept* the preserved nodes,
    *created* the R nodes to create (N darts each, in this order), *deleted* the L nodes
    to delete; *letters*
    ``(a, i, perm)`` link ``αi(darts of a) = (darts of a)[perm]``, *arcs* ``(a, b, i)``
    link ``αi(darts of a) = darts of b``; *sizes* the number of slots of each match
    (slots match after match, each match's in its hook orbit's breadth-first order)."""

    name: str
    N: int
    nodes: tuple[str, ...]
    matched: Mapping[str, np.ndarray]
    kept: tuple[str, ...]
    created: tuple[str, ...]
    deleted: tuple[str, ...]
    letters: tuple[tuple[str, int, np.ndarray], ...]
    arcs: tuple[tuple[str, str, int], ...]
    embeddings: tuple[ArrayEmbedding, ...]
    sizes: tuple[int, ...] | None = None
    """The matches' slots, match after match (``None``: one match of N slots); created
    darts are numbered by :func:`created_slots`."""


@dataclass(frozen=True, eq=False)
class ArrayResult:
    """What :func:`execute` did: the darts of every R node, the created and deleted
    darts, and how many darts outside the rule got a value by propagation."""

    darts: dict[str, np.ndarray]
    added: np.ndarray
    deleted: np.ndarray
    touched: int


def created_slots(M: GMap, E: list, C: Any, sizes: Any) -> tuple[np.ndarray, np.ndarray]:
    """The slots of the darts a batch creates: the engine's one numbering rule, used by
    every executor that writes a batch (:func:`execute`, the vectorised
    :func:`~gmaprewrite.engine.batch.apply_batch` and
    :func:`~gmaprewrite.engine.batch.apply_groups`), so that they give one map bit for
    bit.

    The batch's matches come in hook order, match i with ``sizes[i]`` slots (a rule
    scheme's match: one slot; an orbit rule's: the darts of its hook orbit, in the
    breadth-first order of :func:`gmaprewrite.orbitrules.plans._shape`); each slot of
    match i has C (or ``C[i]``) created darts, one per created node.  All of them are
    taken as **one block** from the store (journalled in *E*, by
    :meth:`~gmaprewrite.gmap.transaction.StoreView.take_slots`: the free list's last
    slots first, in list order, then fresh ones from the high-water mark — after the
    batch's deleted darts were released, in increasing order), and the block is cut
    **match after match**; inside a match, created node j's darts (one per slot, in
    slot order) come before node j + 1's.  A match's created darts are thus numbered as
    its single application numbers them on a map without free slots.

    Returns ``(darts, block)``: ``darts[j, m]`` the dart of created node j at slot m
    (slots match after match; −1 past a match's own created nodes), and the block in
    the store's order.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> M = polygon(2)                                  # darts 0-3
    >>> darts, block = created_slots(M, [], 2, [1, 1, 1])   # 3 matches, 2 created darts each
    >>> darts.tolist()                                  # node 0 row, node 1 row
    [[4, 6, 8], [5, 7, 9]]
    >>> darts, _ = created_slots(M, [], 2, [2, 1])      # 2 matches of 2 and 1 slots
    >>> darts.tolist()
    [[10, 11, 14], [12, 13, 15]]
    >>> darts, _ = created_slots(M, [], [1, 3], [1, 1])    # 1 and 3 created darts
    >>> darts.tolist()
    [[16, 17], [-1, 18], [-1, 19]]
    """
    sizes = np.asarray(sizes, dtype=np.int64)
    k = len(sizes)
    per = np.broadcast_to(np.asarray(C, dtype=np.int64), (k,))
    N = int(sizes.sum())
    block = M.lowlevel().take_slots(int((per * sizes).sum()), E, array=True)
    width = int(per.max()) if k else 0
    if width == 0 or N == 0:
        return np.zeros((width, N), dtype=np.int64), block
    if bool((sizes == sizes[0]).all() and (per == width).all()):  # one reshape
        s = int(sizes[0])
        return block.reshape(k, width, s).transpose(1, 0, 2).reshape(width, N), block
    start = np.concatenate(([0], np.cumsum(per * sizes)[:-1]))  # each match's part
    off = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    inst = np.repeat(np.arange(k), sizes)
    p = np.arange(N) - off[inst]
    j = np.arange(width)[:, None]
    pos = start[inst][None, :] + j * sizes[inst][None, :] + p[None, :]
    out = block[np.where(j < per[inst][None, :], pos, 0)]
    out[j.repeat(N, axis=1) >= per[inst][None, :]] = -1
    return out, block


def execute(M: GMap, plan: ArrayPlan) -> ArrayResult:
    """Write *plan* on *M* in one store transaction (see the module docstring)."""
    N = plan.N
    V = M.lowlevel()
    # every write inside one store transaction: any exception (BaseException included)
    # restores the map bit-identically and is re-raised
    with M.transaction(plan.name) as tx:
        E = tx.entries
        DR: dict[str, np.ndarray] = {a: plan.matched[a] for a in plan.kept}
        deleted = (
            np.concatenate([plan.matched[a] for a in plan.deleted])
            if plan.deleted
            else np.zeros(0, np.int64)
        )
        if len(deleted):
            # released first (as every engine path does: the created darts may take
            # their slots); what still links to them is made free first (the rule's
            # arcs link it again, Theorem 1), so no link reaches a reused slot
            A = V.alpha
            gone = np.zeros(M.high_water, dtype=bool)
            gone[deleted] = True
            for i in range(M.n + 1):
                p = A[i, deleted].astype(np.int64)
                p = p[(p >= 0) & ~gone[np.where(p >= 0, p, 0)]]
                if len(p):
                    E.append(("alphas", i, p, A[i, p].copy()))
                    A[i, p] = p.astype(np.int32)
            M.delete_darts(deleted)
        new_nodes = plan.created
        sizes = plan.sizes if plan.sizes is not None else (N,)
        made, added = created_slots(M, E, len(new_nodes), sizes)
        for j, a in enumerate(new_nodes):
            DR[a] = made[j]
        for a, x, perm in plan.letters:
            M.link_many(x, DR[a], DR[a][perm])
        for a, b, i in plan.arcs:
            M.link_many(i, DR[a], DR[b])
        touched = 0
        nodes = plan.nodes
        all_slots = np.concatenate([DR[a] for a in nodes]) if nodes else np.zeros(0, np.int64)
        for e in plan.embeddings:
            emb = e.emb
            _remember(M, E, emb.name, all_slots)
            k_of = np.searchsorted(e.roots, e.cls)
            _assign(M, emb.name, all_slots, k_of, e.values)
            # only orbits given a new value are spread: an orbit keeping its old value
            # (no expression, no merge: E4) already holds it outside the rule
            if e.expressed.any():
                touched += _propagate(
                    plan, M, emb, DR, N, e.cls, e.roots, e.values, E, e.open_nodes, e.expressed
                )
        V.touch()
    return ArrayResult(DR, added, deleted, touched)


def first_occurrences(a: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """Indices of the first occurrence of each value of *a* (values index *scratch*),
    in order, without sorting (O(len(a)))."""
    n = len(a)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    idx = np.arange(n, dtype=np.int64)
    scratch[a[::-1]] = idx[::-1]
    return idx[scratch[a] == idx]


def _remember(M: GMap, E: list, name: str, ds: np.ndarray | Iterable[int]) -> None:
    """Journal the column *name* at *ds* (before a raw write) in the open transaction."""
    E.append(Journal.cells_entry(M, name, ds if isinstance(ds, np.ndarray) else list(ds)))


def _assign(M: GMap, name: str, darts: np.ndarray, k_of: np.ndarray, values: Any) -> None:
    col = M.lowlevel().column(name)
    if isinstance(values, np.ndarray):
        col.data[:, darts] = values[k_of].T
        col.mask[darts] = True
        return
    if col.codec is not None:
        enc = [col.codec.try_encode(v) if v is not None else None for v in values]
        if all(r is not None for r in enc):
            arr = np.asarray(enc, dtype=np.float64).reshape(len(values), col.codec.width)
            col.data[:, darts] = arr[k_of].T
            col.mask[darts] = True
            return
    # generic path: group by class
    order = np.argsort(k_of, kind="stable")
    ks = k_of[order]
    cut = np.flatnonzero(ks[1:] != ks[:-1]) + 1
    starts = np.concatenate(([0], cut, [len(ks)]))
    for s, e in itertools.pairwise(starts):
        ds = darts[order[s:e]]
        col.set(ds, values[int(ks[s])])


def _propagate_all(
    P: ArrayPlan,
    M: GMap,
    emb: Embedding,
    DR: Mapping[str, np.ndarray],
    N: int,
    cls: np.ndarray,
    roots: np.ndarray,
    values: Any,
    E: list,
    open_nodes: Sequence[str],
    expressed: np.ndarray | None = None,
) -> int:
    """:func:`_propagate` for many open orbits at once: a vectorised breadth-first
    search of the result along the embedding's dimensions from every open class,
    carrying the class; a dart reached by two classes with different values is the
    clash of Lemma 2; the darts outside the rule get their class's value."""
    nodes = P.nodes
    idx = {a: r for r, a in enumerate(nodes)}
    raw = isinstance(values, np.ndarray)
    A = M.lowlevel().alpha
    dims = sorted(emb.orbit.dims)
    owner = np.full(M.high_water, -1, dtype=np.int64)
    for a in nodes:
        r = idx[a]
        owner[DR[a]] = np.searchsorted(roots, cls[r * N : (r + 1) * N])
    is_rule = owner >= 0
    scratch = np.zeros(M.high_water, dtype=np.int64)
    front = np.concatenate([DR[a] for a in open_nodes])
    if expressed is not None:
        front = front[expressed[owner[front]]]

    def differ(k1: np.ndarray, k2: np.ndarray) -> bool:
        if raw:
            return bool(np.any(values[k1] != values[k2]))
        return any(values[int(x)] != values[int(y)] for x, y in zip(k1.tolist(), k2.tolist()))

    while len(front):
        nxt = []
        kf = owner[front]
        for i in dims:
            nb = A[i, front].astype(np.int64)
            ko = owner[nb]
            seen = ko >= 0
            other = seen & (ko != kf)
            if other.any() and differ(kf[other], ko[other]):
                raise EmbeddingError(
                    f"{P.name!r}: after the rewrite one {emb.name}-orbit holds two values — "
                    "two parts of the rule meet outside it (the overlap of Lemma 2) or the "
                    "rule merges orbits without an expression",
                    [
                        Violation(
                            "Lemma 2 non-overlap", "clash outside the rule", (), clause=emb.name
                        )
                    ],
                )
            fresh = ~seen
            if fresh.any():
                cand = nb[fresh]
                kc = kf[fresh]
                owner[cand] = kc
                # two classes reaching one dart in the same step
                if differ(owner[cand], kc):
                    raise EmbeddingError(
                        f"{P.name!r}: after the rewrite one {emb.name}-orbit holds two values "
                        "(overlap, Lemma 2)",
                        [
                            Violation(
                                "Lemma 2 non-overlap", "clash outside the rule", (), clause=emb.name
                            )
                        ],
                    )
                nxt.append(cand)
        if nxt:
            front = np.concatenate(nxt)
            front = front[first_occurrences(front, scratch)]
        else:
            front = np.zeros(0, np.int64)
    outside = np.flatnonzero((owner >= 0) & ~is_rule)
    if not len(outside):
        return 0
    _remember(M, E, emb.name, outside)
    kk = owner[outside]
    col = M.lowlevel().column(emb.name)
    if raw:
        col.data[:, outside] = values[kk].T
        col.mask[outside] = True
    else:
        _assign(M, emb.name, outside, kk, values)
    return len(outside)


def _propagate(
    P: ArrayPlan,
    M: GMap,
    emb: Embedding,
    DR: Mapping[str, np.ndarray],
    N: int,
    cls: np.ndarray,
    roots: np.ndarray,
    values: list[Any],
    E: list,
    open_nodes: Sequence[str],
    expressed: np.ndarray | None = None,
) -> int:
    """Spread the values of orbits that leave the rule to the whole orbit of the result
    (only those of the *expressed* classes, when given)."""
    e = frozenset(emb.orbit.dims)
    if not open_nodes:
        return 0
    nodes = P.nodes
    n_open = sum(len(DR[a]) for a in open_nodes)
    if n_open > 32:
        return _propagate_all(P, M, emb, DR, N, cls, roots, values, E, open_nodes, expressed)
    raw = isinstance(values, np.ndarray)
    keyed = [tuple(r) for r in values.tolist()] if raw else values

    def same(a: int, b: int) -> bool:
        return a == b or keyed[a] == keyed[b]

    def show(k: int) -> Any:
        if raw:
            codec = M.lowlevel().column(emb.name).codec
            assert codec is not None
            return codec.decode(values[k].tolist())
        return values[k]

    idx = {a: r for r, a in enumerate(nodes)}
    rule_value: dict[int, Any] = {}
    for a in nodes:
        r = idx[a]
        ks = np.searchsorted(roots, cls[r * N : (r + 1) * N])
        for d, k in zip(DR[a].tolist(), ks.tolist()):
            rule_value[d] = k
    col = M.lowlevel().column(emb.name)
    rows = M.lowlevel().rows
    dims = sorted(e)
    assigned: dict[int, int] = {}
    touched = 0
    for a in open_nodes:
        r = idx[a]
        ks = np.searchsorted(roots, cls[r * N : (r + 1) * N]).tolist()
        for d0, k in zip(DR[a].tolist(), ks):
            if d0 in assigned or (expressed is not None and not expressed[k]):
                continue
            stack = [d0]
            assigned[d0] = k
            outside = []
            while stack:
                x = stack.pop()
                for i in dims:
                    y = rows[i][x]
                    if y in assigned:
                        if not same(assigned[y], k):
                            raise EmbeddingError(
                                f"{P.name!r}: after the rewrite one {emb.name}-orbit holds "
                                f"{show(assigned[y])!r} and {show(k)!r} — two parts of the rule "
                                "meet outside it (the overlap of Lemma 2) or the rule merges "
                                "orbits without an expression",
                                [
                                    Violation(
                                        "Lemma 2 non-overlap",
                                        "clash outside the rule",
                                        (int(x), int(y)),
                                        clause=emb.name,
                                    )
                                ],
                            )
                        continue
                    ky = rule_value.get(y)
                    if ky is not None and not same(ky, k):
                        raise EmbeddingError(
                            f"{P.name!r}: after the rewrite one {emb.name}-orbit holds "
                            f"{show(ky)!r} and {show(k)!r} (overlap, Lemma 2)",
                            [
                                Violation(
                                    "Lemma 2 non-overlap",
                                    "clash outside the rule",
                                    (int(x), int(y)),
                                    clause=emb.name,
                                )
                            ],
                        )
                    assigned[y] = k if ky is None else ky
                    if ky is None:
                        outside.append(y)
                    stack.append(y)
            if outside:
                ods = np.asarray(outside, dtype=np.int64)
                _remember(M, E, emb.name, ods)
                if raw:
                    col.data[:, ods] = values[k][:, None]
                    col.mask[ods] = True
                else:
                    col.set(ods, values[k])
                touched += len(outside)
    return touched

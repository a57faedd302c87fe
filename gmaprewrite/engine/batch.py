"""A rule at many hooks: sequential and simultaneous semantics, and a vectorised path.

:func:`apply_batch` applies one rule at every hook of a set (one dart per face, per
edge, per vertex — :meth:`GMap.representatives` gives them).  Two semantics:

``sequential`` (default)
    The hooks are taken **in the given order**; each match is walked again on the
    *current* map (the result of the previous applications) and evaluated there.  A
    hook whose match no longer exists (its dart was deleted, the walk does not close,
    two nodes meet) is **skipped**, and so is one the rule does not apply to
    (``overlap``, ``no-m*``): the reasons in ``skip`` (default
    :data:`DEFAULT_SKIP`) are reported in :attr:`BatchResult.skipped`; any other
    failure (an evaluation error, a propagation clash) rolls the whole batch back and
    is raised.  This is what "apply the stretch-spring rule to all edges" means: each
    force is added to the forces accumulated so far.
``simultaneous``
    Every match is found and every term evaluated on the **initial** map, then all are
    written.  Refused with a :class:`~.errors.ConflictError` (listing the pairs) when
    two matches share a dart, or touch a common embedding orbit that one of them
    rewrites with a new value (adding darts to an orbit with its own value, as the
    triangulations of two neighbouring faces do to a shared vertex, is no conflict).

The **vectorised path** (``vectorise="auto"``) does the same work with numpy on all
hooks at once — the pattern walk as gathers along α, terms by the numpy kernels of
:mod:`.terms` (same floating-point operations, in the same order, as the per-match
path), deletions, allocations (numbered by :func:`.arrays.created_slots`, as every
batch writer numbers created darts) and relinks as scatters, the orbits the matches
touch and the classes' result orbits walked from their darts at once
(:func:`_orbit_owners`: O(those orbits), not O(the map)) — when it provably gives the
result of the chosen semantics:

- the rule passes Theorems 1 and 4 (or, on a safe plan or an engine without the
  non-overlap check, every class is walked with one term and the classes' result
  orbits turn out pairwise distinct — checked after the relinks, which are then undone
  if not), every term has a numpy form (any number of hooks: each hook column starts
  the pattern walk);
- the successful matches are disjoint in darts; for every embedding the rule rewrites,
  the matches touch pairwise distinct map orbits — except *accumulations*
  ``w.π + t`` (t not reading π, nothing else changing), which are summed per orbit
  in hook order with ``np.add.at`` (bit-identical to the sequential additions): one
  mass–spring force pass;
- for ``sequential``, additionally: no match reads (through ``v.αi`` chains, labels or
  failing walks) a dart or an orbit another match changes, so that the order cannot
  matter.

Otherwise it falls back to the per-match path (``BatchResult.vectorised`` says which
ran).  :func:`apply_groups` runs several rules — or several plans of one rule, as the
hook-orbit shapes of an orbit-rule batch — at their hooks simultaneously on the
vectorised path (conflicts checked across the groups too).  Progress is reported
through ``progress(done, total)`` (no printing).

Examples
--------
>>> from gmaprewrite.gmap.build import grid_quads
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.engine import Engine
>>> M = grid_quads(20, 20)
>>> eng = Engine(M, history=4)
>>> hooks = M.representatives("<1 2>")
>>> r = apply_batch(eng, load_library()["translate_vertex"], hooks, {"v": Vector(1, 0)})
>>> r.applied, r.vectorised, M.label(0, "pos")
(441, True, Point(1.0, 0.0))
>>> tri = load_library()["triangulate_bary_4"]
>>> r = apply_batch(eng, tri, M.representatives("<0 1>"), mode="simultaneous")
>>> r.applied, r.vectorised, M.cell_counts(), M.is_valid()
(400, True, (841, 2440, 1600), True)
>>> eng.undo(2), M.cell_counts()
(2, (441, 840, 400))
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..checks.critical_pairs import IndependenceCertificate
from ..errors import GmapRewriteError, Violation
from ..schemes.terms import LabelOf, NodeVar
from .arrays import created_slots
from .core import Application, BoundRule, Engine, Journal, Prepared
from .errors import ConflictError, EngineError

__all__ = ["DEFAULT_SKIP", "BatchResult", "apply_batch", "apply_groups"]

#: Failure reasons that mean "the rule does not apply at this hook" (skipped in batches).
DEFAULT_SKIP = frozenset({"no-match", "non-injective", "dangling", "overlap", "no-m*"})

Progress = Callable[[int, int], None]


@dataclass
class BatchResult:
    """What a batch did.

    Examples
    --------
    >>> from gmaprewrite.data import BLUE
    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> M = grid_quads(3, 1, col=BLUE)
    >>> r = apply_batch(Engine(M), load_library()["remove_edge"], M.darts())   # every dart
    >>> r
    <BatchResult 'remove_edge' sequential: 2/24 applied, 22 skipped, vectorised=False>
    >>> r.skipped[:3], M.cell_counts()
    ([(0, 'non-injective'), (2, 'no-match'), (3, 'no-match')], (8, 8, 1))
    """

    rule: str
    mode: str
    total: int
    applied: int = 0
    skipped: list[tuple[int, str]] = field(default_factory=list)
    """``(hook index, reason)`` of every hook not applied."""
    created: int = 0
    deleted: int = 0
    vectorised: bool = False
    fallback: str = ""
    """Why the vectorised path was not taken (empty when it was, or not asked for)."""
    darts: Any = field(default=None, repr=False)
    """Per applied match (in hook order) its darts in ``plan.names`` order — the match,
    then the created darts: an int64 array (applied × names) on the vectorised path, a
    list of lists on the per-match paths."""

    def __repr__(self) -> str:
        return (
            f"<BatchResult {self.rule!r} {self.mode}: {self.applied}/{self.total} applied, "
            f"{len(self.skipped)} skipped, vectorised={self.vectorised}>"
        )


def _hook_rows(plan, hooks: Any) -> np.ndarray:
    arr = np.asarray(hooks, dtype=np.int64)
    h = len(plan.hooks)
    if arr.ndim == 1:
        if h != 1:
            arr = arr.reshape(-1, h)
        else:
            arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != h:
        raise EngineError(
            f"{plan.name!r} has {h} hook(s); give an array of shape (k,) or (k, {h})",
            rule=plan.name,
        )
    return arr


def apply_batch(
    engine: Engine,
    rule: Any,
    hooks: Iterable[Any] | np.ndarray,
    params: Mapping[str, Any] | None = None,
    *,
    mode: str = "sequential",
    vectorise: str | bool = "auto",
    skip: Iterable[str] = DEFAULT_SKIP,
    progress: Progress | None = None,
    progress_every: int = 1000,
    certificate: IndependenceCertificate | None = None,
) -> BatchResult:
    """Apply *rule* at every hook of *hooks* (see the module docstring).

    Parameters
    ----------
    engine
        The engine owning the map.
    hooks
        One dart per application (shape ``(k,)``), or ``(k, h)`` for a rule with h hooks.
    mode
        ``"sequential"`` or ``"simultaneous"``.
    vectorise
        ``"auto"`` (vectorised when provably equal), ``True`` (raise
        :class:`~.errors.EngineError` if it cannot be), ``False``.
    skip
        Failure reasons that skip a hook instead of aborting the batch.
    progress
        ``progress(done, total)``, called every *progress_every* hooks and at the end.
    certificate
        An :class:`~gmaprewrite.checks.critical_pairs.IndependenceCertificate` of the
        rule (from ``independence_certificate(rule)``): a ``simultaneous`` batch on the
        per-match path then skips its orbit-sharing check for the certified embeddings
        once the dart check has passed (it provably finds nothing; with shared darts
        every check runs, so the error is the same).  A certificate of another rule is
        refused (:class:`~.errors.EngineError`, nothing written).

    The batch is one entry of the engine's undo history.

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> M = grid_quads(2, 1)
    >>> hooks = M.representatives("<1 2>")        # one dart per vertex
    >>> r = apply_batch(Engine(M), load_library()["translate_vertex"], hooks, {"v": Vector(0, 1)})
    >>> r.applied, r.vectorised, sorted({M.label(d, "pos").y for d in M.darts().tolist()})
    (6, True, [1.0, 2.0])
    """
    if mode not in ("sequential", "simultaneous"):
        raise ValueError(f"mode must be 'sequential' or 'simultaneous', not {mode!r}")
    R = engine.reader()
    b = engine.bind(rule, R)
    plan = b.plan
    rows = _hook_rows(plan, hooks)
    trusted: frozenset[str] = frozenset()
    if certificate is not None:
        bad = certificate.violations(rule.scheme if hasattr(rule, "scheme") else rule)
        if bad:
            raise EngineError(f"{plan.name!r}: {bad[0].message}", bad, rule=plan.name)
        trusted = certificate.embeddings
    P = dict(params or {})
    skip = frozenset(skip)
    res = BatchResult(plan.name, mode, len(rows))
    with _all_or_nothing(engine, f"batch {plan.name}") as journal:
        if vectorise:
            why = _vectorised(engine, b, rows, P, mode, skip, res, journal, progress)
            if why is None:
                res.vectorised = True
                return res
            if vectorise is True:
                raise EngineError(f"{plan.name!r}: the vectorised path does not apply: {why}")
            res.fallback = why
        res.darts = []
        if mode == "sequential":
            _sequential(engine, rule, rows, P, skip, res, journal, progress, progress_every)
        else:
            _simultaneous(engine, b, rows, P, skip, res, journal, progress, progress_every, trusted)
    return res


@contextmanager
def _all_or_nothing(engine: Engine, name: str) -> Iterator[Journal]:
    """A journal for many applications: one entry of the undo history when the block
    ends normally, everything reverted when anything escapes it."""
    tx = engine.M.transaction(name)
    try:
        yield tx.journal
    except BaseException:
        engine._rollback(tx)
        raise
    tx.commit()
    engine._record(tx)


def _attempt(
    engine: Engine,
    rule: Any,
    hooks: list[int],
    P: Mapping[str, Any],
    skip: frozenset[str],
    journal: Journal,
) -> Application | str:
    """Apply *rule* at *hooks* on the current map; a failure whose reason is in *skip*
    is returned (nothing written), any other is raised."""
    R = engine.reader()
    b = engine.bind(rule, R)
    fast = b.fast
    if fast is not None:
        app = fast(hooks, P, journal.entries)  # None: declined, nothing written
        if app is not None:
            return app
    try:
        prep = engine.prepare(b, hooks, P, R)
    except EngineError as exc:
        if exc.reason in skip:
            return exc.reason
        raise
    return engine.commit(prep, journal, R)


# -- per-match paths ---------------------------------------------------------------------------------
def _sequential(engine, rule, rows, P, skip, res, journal, progress, every) -> None:
    total = len(rows)
    hooks_list = rows.tolist()
    for n, hl in enumerate(hooks_list):
        app = _attempt(engine, rule, hl, P, skip, journal)
        if isinstance(app, str):
            res.skipped.append((n, app))
            continue
        res.applied += 1
        res.created += len(app.created)
        res.deleted += len(app.deleted)
        res.darts.append(app.darts)
        if progress is not None and (n + 1) % every == 0:
            progress(n + 1, total)
    if progress is not None:
        progress(total, total)


def _footprints(engine: Engine, b: BoundRule, preps: list[tuple[int, Prepared]], trusted=()):
    """Per embedding the rule rewrites (except those in *trusted*): the map-orbit ids
    each match touches."""
    M = engine.M
    plan = b.plan
    rewrites = {c.emb for c in plan.classes if c.mode == "traverse"} - set(trusted)
    out = {}
    for e in plan.embeddings:
        if e.name not in rewrites:
            continue
        ids = M.orbit_ids(e.orbit)
        out[e.name] = [(n, {int(ids[d]) for d in p.m}) for n, p in preps]
    return out


def _simultaneous(engine, b, rows, P, skip, res, journal, progress, every, trusted=()) -> None:
    R = engine.reader()
    preps: list[tuple[int, Prepared]] = []
    total = len(rows)
    for n, hl in enumerate(rows.tolist()):
        try:
            preps.append((n, engine.prepare(b, hl, P, R)))
        except EngineError as exc:
            if exc.reason in skip:
                res.skipped.append((n, exc.reason))
                continue
            raise
    conflicts: list[tuple[int, int, str]] = []
    owner: dict[int, int] = {}
    for n, p in preps:
        for d in p.m:
            o = owner.get(d)
            if o is not None and o != n:
                conflicts.append((o, n, f"dart {engine.M.name(d)!r}"))
            owner[d] = n
    # certified embeddings: dart-disjoint matches touch disjoint orbits (checks.critical_pairs)
    for emb, fp in _footprints(engine, b, preps, () if conflicts else trusted).items():
        seen: dict[int, int] = {}
        for n, orbits in fp:
            for o in orbits:
                k = seen.get(o)
                if k is not None and k != n:
                    conflicts.append((k, n, f"{emb} orbit of dart {engine.M.name(o)!r}"))
                seen[o] = n
    if conflicts:
        raise ConflictError(
            f"{b.plan.name!r}: {len(conflicts)} pair(s) of simultaneous matches overlap (first: "
            f"hooks #{conflicts[0][0]} and #{conflicts[0][1]} share {conflicts[0][2]}); apply "
            "them sequentially or choose disjoint hooks",
            conflicts,
            rule=b.plan.name,
        )
    for k, (_n, p) in enumerate(preps):
        app = engine.commit(p, journal, engine.reader())
        res.applied += 1
        res.created += len(app.created)
        res.deleted += len(app.deleted)
        res.darts.append(app.darts)
        if progress is not None and (k + 1) % every == 0:
            progress(k + 1, total)
    if progress is not None:
        progress(total, total)


# -- the vectorised path ------------------------------------------------------------------------------
class _Fallback(Exception):
    pass


class _Pending:
    """A checked and evaluated vectorised batch whose writes are still to do:
    ``delete()`` (its deletions), ``write(new)`` (the rest; *new*: the created darts,
    created node × match, else taken by :func:`~.arrays.created_slots`), the successful
    matches ``Dg`` (match × L node) and their indices ``good`` among the group's hooks,
    the embeddings it rewrites (with their orbit dimensions), whether it accumulates and
    how many darts a match creates."""

    __slots__ = ("Dg", "delete", "dims", "good", "n_added", "rewritten", "use_acc", "write")

    def __init__(
        self, write, Dg, rewritten, use_acc, dims, delete=None, n_added=0, good=None
    ) -> None:
        self.write = write
        self.Dg = Dg
        self.good = np.arange(len(Dg)) if good is None else good
        self.rewritten = set(rewritten)
        self.use_acc = use_acc
        self.dims = dims
        self.delete = delete if delete is not None else (lambda: None)
        self.n_added = n_added

    @classmethod
    def nothing(cls, nl: int) -> _Pending:
        return cls(lambda new=None: None, np.zeros((0, nl), dtype=np.int64), (), False, {})


def apply_groups(
    engine: Engine,
    groups: Iterable[tuple[Any, Any]],
    params: Mapping[str, Any] | None = None,
    *,
    skip: Iterable[str] = DEFAULT_SKIP,
    order: Iterable[Any] | None = None,
) -> list[BatchResult]:
    """Several rules — or several plans of one rule — each at its hooks, applied
    **simultaneously** by the vectorised path: every group's matches found and terms
    evaluated on the initial map (the checks of :func:`apply_batch`'s vectorised
    ``simultaneous`` mode, group by group), then all written, group after group —
    except the deletions, all first, and the created darts, numbered by the one rule
    (:func:`~.arrays.created_slots`: one block, match after match) in the batch's hook
    order: *order* gives, per group, the position of each of its matches in it (default:
    the groups one after another).

    Across groups the matches must be disjoint in darts and must not touch one orbit
    of an embedding that one of them rewrites (the ``simultaneous`` conflicts); an
    accumulation is summed within one group only.  When any of this fails, or the
    vectorised path does not apply to a group, an :class:`~.errors.EngineError` is
    raised and nothing is written.  One entry of the engine's undo history.

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> M = grid_quads(3, 1)
    >>> quad, move = lib["triangulate_bary_4"], lib["translate_vertex"]
    >>> r = apply_groups(Engine(M), [(quad, [0]), (move, [23])], {"v": Vector(0, 1)})
    >>> [x.applied for x in r], M.cell_counts()
    ([1, 1], (9, 14, 6))
    >>> apply_groups(Engine(M), [(quad, [8]), (move, [8])], {"v": Vector(0, 1)})
    Traceback (most recent call last):
    ...
    gmaprewrite.engine.errors.EngineError: 'triangulate_bary_4+translate_vertex': the vectorised path does not apply to these groups: two matches share a dart
    """
    groups = list(groups)
    P = dict(params or {})
    skip = frozenset(skip)
    R = engine.reader()
    binds = [engine.bind(rule, R) for rule, _h in groups]
    rows = [_hook_rows(b.plan, h) for b, (_r, h) in zip(binds, groups)]
    out = [BatchResult(b.plan.name, "simultaneous", len(r)) for b, r in zip(binds, rows)]
    name = "+".join(dict.fromkeys(b.plan.name for b in binds))
    with _all_or_nothing(engine, f"batch {name}") as journal:
        try:
            pend = [
                _vectorised_impl(engine, b, r, P, "simultaneous", skip, res, journal, None, True)
                for b, r, res in zip(binds, rows, out)
            ]
            _groups_disjoint(engine.M, pend)
            for p in pend:
                p.delete()
            news = _created_in_order(engine.M, journal, pend, order)
            for p, new, res in zip(pend, news, out):
                p.write(new)
                res.vectorised = True
        except _Fallback as exc:
            raise EngineError(
                f"{name!r}: the vectorised path does not apply to these groups: {exc}", rule=name
            ) from None
    return out


def _created_in_order(M, journal: Journal, pend: list[_Pending], order) -> list[Any]:
    """The created darts of every group (created node × match), numbered by the one
    rule in the batch's hook order (*order*: per group its matches' positions)."""
    sizes = [len(p.Dg) for p in pend]
    if not any(p.n_added and n for p, n in zip(pend, sizes)):
        return [None] * len(pend)
    if order is None:
        order = [np.arange(n) + o for n, o in zip(sizes, np.cumsum([0, *sizes])[:-1])]
    # the applied matches' positions (skipped ones left out), ranked
    at = [np.asarray(x, dtype=np.int64)[p.good] for x, p in zip(order, pend)]
    rank = np.argsort(np.argsort(np.concatenate(at), kind="stable"), kind="stable")
    pos = np.split(rank, np.cumsum(sizes)[:-1])
    total = sum(sizes)
    counts = np.zeros(total, dtype=np.int64)
    for p, ps in zip(pend, pos):
        counts[ps] = p.n_added
    darts, _block = created_slots(M, journal.entries, counts, np.ones(total, np.int64))
    return [darts[: p.n_added, ps] if p.n_added else None for p, ps in zip(pend, pos)]


def _groups_disjoint(M, pend: list[_Pending]) -> None:
    """The ``simultaneous`` conflicts across groups (each group checked its own)."""
    if len(pend) < 2:
        return
    if any(p.use_acc for p in pend):
        raise _Fallback("an accumulation across groups")
    flat = np.concatenate([p.Dg.ravel() for p in pend])
    if not len(flat):
        return
    if np.bincount(flat, minlength=M.high_water).max() > 1:
        raise _Fallback("two matches share a dart")
    dims = {}
    for p in pend:
        dims.update(p.dims)
    # a global number per match (groups one after another)
    offsets = np.cumsum([0] + [len(p.Dg) for p in pend])
    mid = np.concatenate(
        [np.repeat(np.arange(len(p.Dg)) + offsets[g], p.Dg.shape[1]) for g, p in enumerate(pend)]
    )
    width = int(offsets[-1])
    for emb in sorted(set().union(*(p.rewritten for p in pend))):
        # an orbit a match rewrites must be touched by no other match
        ids = M.orbit_ids(dims[emb])
        pairs = np.unique(ids[flat] * width + mid)  # distinct (orbit, match)
        matches = np.bincount(pairs // width, minlength=M.high_water)
        rew = np.concatenate([ids[p.Dg.ravel()] for p in pend if emb in p.rewritten])
        if np.any(matches[rew] > 1):
            raise _Fallback(f"two matches touch one {emb} orbit one of them rewrites")


def _vectorised(engine, b, rows, P, mode, skip, res, journal, progress) -> str | None:
    """Run the batch with numpy, or return why it cannot be done exactly (then nothing
    has been written)."""
    n0 = len(journal.entries)
    try:
        return _vectorised_impl(engine, b, rows, P, mode, skip, res, journal, progress)
    except _Fallback as exc:
        if len(journal.entries) > n0:  # only the clash check of unchecked plans follows writes
            part = Journal()
            part.entries = journal.entries[n0:]
            part.undo(engine.M)
            del journal.entries[n0:]
        res.applied = res.created = res.deleted = 0
        res.skipped.clear()
        res.darts = None
        M = engine.M
        M.clear_caches()
        return str(exc)


def _vectorised_impl(engine, b, rows, P, mode, skip, res, journal, progress, defer=False):
    """The vectorised batch; with *defer*, every check and evaluation is done and the
    writes are returned as a :class:`_Pending` (for :func:`apply_groups`)."""
    plan = b.plan
    M = engine.M
    # safe plans and engines without Lemma 2's check walk every class with clash
    # detection: vectorised when every class is walked with one term, and the result
    # orbits of all classes turn out pairwise distinct (checked after the relinks)
    unchecked = plan.safe or not engine.check_overlap
    if unchecked and not all(c.mode == "traverse" and c.uniform for c in plan.classes):
        raise _Fallback("safe mode (Theorem 4 not certified or overlap checks off)")
    for p in b.params:
        if p not in P:
            from .errors import ParameterError

            raise ParameterError(
                f"rule {plan.name!r} needs the parameter ${p}; pass params={{{p!r}: ...}}",
                rule=plan.name,
            )
    k = len(rows)
    N = M.high_water
    if k == 0:
        return None
    alive = M.lowlevel().alive
    out = (rows < 0) | (rows >= N)
    hc = np.where(out, 0, rows)
    bad_hook = out.any(axis=1) | ~alive[hc].all(axis=1)
    nl = plan.n_left
    lay = _layout(plan)
    # column-major: one contiguous column per pattern node (faster gathers); DT is the
    # node-major view, one row per node (gathers along one αi row: a 2-D gather
    # A[dims, rows] measured 3x slower, at 49 matches as at 10 000)
    D = np.empty((k, nl), dtype=np.int64, order="F")
    DT = D.T
    DT[: hc.shape[1]] = hc.T
    A = M.lowlevel().alpha
    for i, src, tgt in lay.walk:  # the walk's steps, per breadth-first level and dimension
        DT[tgt] = A[i][DT[src]]
    ok = ~bad_hook
    reason = np.full(k, "", dtype=object)
    reason[bad_hook] = "no-match"
    if lay.closes:
        bad = np.zeros(k, dtype=bool)
        for i, src, tgt in lay.closes:  # the closing arcs, per dimension
            bad |= (A[i][DT[src]] != DT[tgt]).any(axis=0)
        reason[ok & bad] = "no-match"
        ok &= ~bad
    if nl > 1:
        srt = np.sort(D, axis=1)
        dup = np.any(srt[:, 1:] == srt[:, :-1], axis=1)
        reason[ok & dup] = "non-injective"
        ok &= ~dup
    if plan.dangling:
        reason[ok] = "dangling"
        ok[:] = False
    # overlap (Lemma 2)
    ids_cache: dict[tuple[int, ...], np.ndarray] = {}

    def ids_of(dims: tuple[int, ...]) -> np.ndarray:
        got = ids_cache.get(dims)
        if got is None:
            got = ids_cache[dims] = M.orbit_ids(dims)
        return got

    for dims, classes, _embs in plan.overlap if engine.check_overlap else ():
        ids = ids_of(dims)
        reps = [ids[D[:, cl[0]]] for cl in classes]
        ov = np.zeros(k, dtype=bool)
        for x in range(len(reps)):
            for y in range(x + 1, len(reps)):
                ov |= reps[x] == reps[y]
        if (ok & ov).any():
            # an overlap is refused only when harmful (Engine.prepare decides it as the
            # literal apply_checked does): per match
            raise _Fallback("an overlapping match: harmful or not is decided per match")
    good = np.flatnonzero(ok)
    if len(good) == 0:
        _finish_skips(reason, ok, skip, res, plan)
        return _Pending.nothing(nl) if defer else None
    Dg = D if len(good) == k else np.asfortranarray(D[good])
    DT = Dg.T
    # disjointness of the successful matches
    flat = Dg.ravel()
    mark = np.zeros(N, dtype=bool)
    mark[flat] = True
    if int(np.count_nonzero(mark)) != len(flat):
        raise _Fallback("two matches share a dart")
    if mode == "sequential":
        # failed walks must not read darts of successful matches
        failed = ~ok & ~bad_hook
        if failed.any():
            owner = np.zeros(N, dtype=bool)
            owner[flat] = True
            if owner[D[failed]].any():
                raise _Fallback("a failing hook's walk meets a successful match")
    # evaluation on the map before the change
    needed = {j for _k, _e, j in plan.mstar}
    for c in plan.classes:
        if c.mode != "none":
            needed.update(j for _r, j in c.labelled)
    vals: list[Any] = [None] * len(b.cterms)
    # terms read only to be evaluable (Def 9): their darts must be labelled (one check
    # per embedding)
    only_read: dict[str, list[int]] = {}
    for j, ct in enumerate(b.cterms):
        t = ct.term
        if j not in needed and isinstance(t, LabelOf) and isinstance(t.node, NodeVar):
            only_read.setdefault(t.embedding, []).append(plan.index[t.node.name])
    for emb, nodes in only_read.items():
        if not M.lowlevel().columns[emb].mask.take(DT[nodes]).all():
            raise _Fallback("a term reads an unlabelled dart; locating it per match")
    try:
        with np.errstate(all="ignore"):  # (NaN and ±inf are refused below, not warned)
            for j, ct in enumerate(b.cterms):
                t = ct.term
                if j not in needed and isinstance(t, LabelOf) and isinstance(t.node, NodeVar):
                    continue
                if ct.vector is None:
                    raise _Fallback(f"the term {t} has no numpy form")
                vals[j] = ct.vector(M, Dg, P)
            extra = [ct.vector(M, Dg, P) if ct.vector is not None else None for ct in b.extra]
    except (GmapRewriteError, ArithmeticError, ValueError) as exc:
        raise _Fallback(f"evaluation on arrays failed ({exc}); locating it per match") from None
    # m*
    mfail = np.zeros(len(good), dtype=bool)
    for kk, emb, j in plan.mstar:
        col = M.lowlevel().columns[emb]
        if col.codec is None or emb not in b.raw_cols:
            raise _Fallback(f"m* on the non-float column {emb}")
        d = Dg[:, kk]
        lab = col.data.take(d, axis=1)
        v = np.broadcast_to(
            np.asarray(vals[j], dtype=np.float64).reshape(col.codec.width, -1), lab.shape
        )
        mfail |= ~col.mask[d] | np.any(lab != v, axis=0)
    if mfail.any():
        reason[good[mfail]] = "no-m*"
        ok[good[mfail]] = False
        keep = ~mfail
        good = good[keep]
        Dg = np.asfortranarray(Dg[keep])
        DT = Dg.T
        vals = [_rows(v, keep) for v in vals]
        extra = [None if v is None else _rows(v, keep) for v in extra]
        flat = Dg.ravel()
        if len(good) == 0:
            _finish_skips(reason, ok, skip, res, plan)
            return _Pending.nothing(nl) if defer else None
    kg = len(good)
    # written embeddings, footprints
    traverse = [c for c in plan.classes if c.mode == "traverse"]
    acc_embs = set()
    plain_embs = set()
    for c in traverse:
        (acc_embs if c.accumulate is not None else plain_embs).add(c.emb)
    if acc_embs & plain_embs:
        raise _Fallback("an embedding is both accumulated and rewritten")
    emb_dims = {e.name: e.orbit.dims for e in plan.embeddings}
    use_acc = False
    for emb in sorted(plain_embs | acc_embs):
        if unchecked and emb in lay.grows:
            continue  # decided by the walk of the result orbits (see _Layout.grows)
        # the map orbits each match touches, walked from its darts (O(those orbits))
        match = np.tile(np.arange(kg), nl)
        if _orbit_owners(M, emb_dims[emb], DT.ravel(), match, darts=False) is None:
            if emb in acc_embs and mode == "sequential" and not plan.topological:
                use_acc = True
                continue
            raise _Fallback(f"two matches touch one {emb} orbit the rule rewrites")
    if use_acc:
        # accumulations: nothing read by the increments may be written by the rule
        written = plain_embs | acc_embs
        for c in traverse:
            if c.accumulate is None:
                raise _Fallback("accumulating and rewriting in one rule")
        for ct in b.extra:
            for _k, _path, emb in ct.reads:
                if emb in written:
                    raise _Fallback("an increment reads an accumulated embedding")
        for _kk, emb, _j in plan.mstar:
            if emb in written:
                raise _Fallback("an m* condition reads an accumulated embedding")
        if any(v is None for v in extra):
            raise _Fallback("an increment has no numpy form")
    if mode == "sequential":
        for dims in plan.merging:
            if not _rows_disjoint(ids_of(dims)[flat].reshape(kg, nl)):
                raise _Fallback("the rule merges orbits that two matches share")
        _check_independent(M, b, Dg, flat, plain_embs | acc_embs, use_acc, ids_of, emb_dims)
    xrows: dict[int, np.ndarray] = {}
    for c in plan.classes:
        if c.mode == "none" or (c.accumulate is not None and use_acc):
            continue
        ct = b.cterms[c.term]
        col = M.lowlevel().columns[c.emb]
        if ct.vkind == "X":
            row = None if col.codec is None else col.codec.try_encode(ct.object(None, None, P))
            if row is None:
                raise _Fallback(f"the value written to {c.emb} does not fit its storage")
            xrows[c.term] = np.asarray(row, dtype=np.float64)[:, None]
        elif c.emb not in b.raw_cols:
            raise _Fallback(f"writing computed values to the non-float column {c.emb}")
        elif not np.isfinite(np.asarray(vals[c.term], dtype=np.float64)).all():
            raise _Fallback("a computed value is not finite")
    _finish_skips(reason, ok, skip, res, plan)
    if progress is not None:
        progress(0, k)

    # -- writes (journalled) --------------------------------------------------------------------------
    released: list[bool] = []

    def delete() -> None:
        if plan.deleted and not released:
            dl = np.sort(Dg[:, list(plan.deleted)].ravel())
            _delete_many(M, dl, journal)
            res.deleted = len(dl)
        released.append(True)

    def write(new: np.ndarray | None = None) -> None:
        delete()
        if plan.n_added:
            if new is None:
                # the engine's one numbering of created darts (engine.arrays.created_slots):
                # one block, match after match, each match's in plan order
                new, _block = created_slots(M, journal.entries, plan.n_added, np.ones(kg, np.int64))
            res.created = new.size
        else:
            new = None
        A = M.lowlevel().alpha  # (grown by the allocation, or by an earlier group)
        # one contiguous index row per node (numpy scatters and gathers along a contiguous
        # index are ~4x faster than along a strided column); full = its (match, node) view
        FT = np.empty((nl + (0 if new is None else len(new)), kg), dtype=np.int64)
        FT[:nl] = Dg.T
        if new is not None:
            FT[nl:] = new
        full = FT.T
        if kg * len(plan.relinks) <= GROUP_RELINKS:
            for i, rr, tt, old_rr in lay.relinks:  # one scatter per dimension
                arr = FT[rr].ravel()
                Ai = A[i]
                if old_rr is not None:  # created darts are restored with their slots
                    jr = arr if old_rr is True else FT[old_rr].ravel()
                    journal.entries.append(("alphas", i, jr, Ai[jr]))
                Ai[arr] = FT[tt].ravel() if tt is not None else -1
        else:
            for i, r, t in plan.relinks:  # one scatter per relinked node
                arr = FT[r]
                Ai = A[i]
                if r < nl:  # created darts are restored with their slots
                    journal.entries.append(("alphas", i, arr, Ai[arr]))
                Ai[arr] = FT[t] if t >= 0 else -1
        if plan.topological:
            M.clear_caches()
        sorts = b.sorts
        after_ids: dict[tuple[int, ...], np.ndarray] = {}
        done: set[int] = set()  # classes written by their walk
        mi = np.arange(kg)
        # the result orbits of the classes, walked from their darts at once (an
        # accumulation writes class by class below: then only checked here)
        walks = lay.unchecked if unchecked else [] if use_acc else lay.checked
        for wk in walks:
            got = _orbit_owners(
                M, wk.dims, FT[wk.seeds].ravel(), (wk.seed_rows[:, None] * kg + mi).ravel()
            )
            if got is None:
                if unchecked:
                    # where the per-match path compares the classes' values
                    raise _Fallback(f"two walked classes meet in one {wk.emb} orbit of the result")
                continue  # two classes of one match end in one orbit: class by class
            if not use_acc:
                darts, owner = got
                if _hits(M, darts, FT[wk.others]):
                    continue  # a closed or new class in a walked orbit: class by class
                V = _class_values(
                    M.lowlevel().columns[wk.emb].codec.width,
                    [
                        xrows.get(plan.classes[ci].term, vals[plan.classes[ci].term])
                        for ci in wk.classes
                    ],
                    kg,
                )
                _write_cols(
                    M,
                    journal,
                    wk.emb,
                    darts[None, :],
                    V.take(owner, axis=1),
                    sorts[wk.emb],
                    b,
                    per_dart=True,
                )
                done.update(wk.classes)
        for ci, c in enumerate(plan.classes):
            if c.mode == "none" or ci in done:
                continue
            emb = c.emb
            col = M.lowlevel().columns[emb]
            val = xrows.get(c.term, vals[c.term])
            if c.mode == "new":
                targets = full[:, list(c.added)]
                _write_cols(
                    M, journal, emb, targets, val, sorts[emb], b, old=[False] * len(c.added)
                )
                continue
            if c.accumulate is not None and use_acc:
                continue
            if c.closed:
                targets = full[:, list(c.nodes)]
                _write_cols(
                    M, journal, emb, targets, val, sorts[emb], b, old=[r < nl for r in c.nodes]
                )
                continue
            dims = c.dims
            if dims not in after_ids:
                M.clear_caches()
                after_ids[dims] = M.orbit_ids(dims)
            ids = after_ids[dims]
            N2 = M.high_water
            slot = np.full(N2, -1, dtype=np.int64)
            oid = ids[full[:, c.nodes[0]]]
            slot[oid] = np.arange(kg)
            which = slot[ids[:N2]]
            darts = np.flatnonzero((which >= 0) & M.lowlevel().alive[:N2])
            _write_cols(
                M,
                journal,
                emb,
                darts[None, :],
                _rows(val, which[darts]),
                sorts[emb],
                b,
                per_dart=True,
            )
            del col
        if use_acc:
            _accumulate(M, b, Dg, extra, journal, ids_of)
        M.clear_caches()
        res.applied = kg
        res.darts = full
        if progress is not None:
            progress(k, k)

    if defer:
        return _Pending(
            write, Dg, plain_embs | acc_embs, use_acc, emb_dims, delete, plan.n_added, good
        )
    write()
    return None


@dataclass(frozen=True)
class _Walk:
    """The classes of one embedding whose result orbits a vectorised batch walks:
    ``classes`` (indices in ``plan.classes``), their R nodes ``seeds`` (rows of the
    batch's node × match array), ``seed_rows`` (the position in ``classes`` of each
    seed's class) and ``others`` (the R nodes written by the embedding's closed and
    new classes, which must lie outside the walked orbits)."""

    emb: str
    dims: tuple[int, ...]
    classes: tuple[int, ...]
    seeds: list[int]
    seed_rows: np.ndarray
    others: list[int]


@dataclass(frozen=True)
class _Layout:
    """What a vectorised batch of one plan does, grouped for numpy (:func:`_layout`).

    ``walk``: the pattern walk's steps ``(i, sources, targets)``, one 1-D gather along
    αi per breadth-first level and dimension; ``closes``: the closing arcs, one
    ``(i, sources, targets)`` per dimension; ``relinks``: per dimension (and whether the new αi exists) the relinked R
    nodes, their new neighbours (``None``: unlinked) and the preserved ones among them
    (journalled: ``True`` all, ``None`` none, else a list); ``checked`` / ``unchecked``:
    the :class:`_Walk` of each embedding for a plan with / without Lemma 2's check;
    ``grows``: the embeddings whose orbits a match can only join, never split — no
    dart is deleted, every relinked dimension of the orbit type replaces a loop of L,
    and every L node lies in a class of the embedding.  A match's map orbits then lie
    in its classes' result orbits, so "two matches touch one orbit" implies "two
    classes end in one result orbit": on a plan without Lemma 2's check, where the
    latter is checked after the relinks anyway, the former needs no walk of its own."""

    walk: list[tuple[int, np.ndarray, np.ndarray]]
    closes: list[tuple[int, np.ndarray, np.ndarray]]
    relinks: list[tuple[int, list[int], list[int] | None, Any]]
    checked: list[_Walk]
    unchecked: list[_Walk]
    grows: frozenset[str]


def _pairs(i: int, st: list[tuple[int, int]]) -> tuple[int, np.ndarray, np.ndarray]:
    return (
        i,
        np.asarray([s for s, _t in st], dtype=np.intp),
        np.asarray([t for _s, t in st], dtype=np.intp),
    )


@lru_cache(maxsize=256)
def _layout(plan) -> _Layout:
    """The :class:`_Layout` of *plan* (computed once per plan)."""
    nl = plan.n_left
    level = dict.fromkeys(range(len(plan.hooks)), 0)
    steps: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for s, i, t in plan.walk:
        level[t] = level[s] + 1
        steps.setdefault((level[t], i), []).append((s, t))
    steps_l = [_pairs(i, st) for (_h, i), st in sorted(steps.items())]
    by_dim: dict[int, list[tuple[int, int]]] = {}
    for s, i, t in plan.closes:
        by_dim.setdefault(i, []).append((s, t))
    closes = [_pairs(i, st) for i, st in sorted(by_dim.items())]
    groups: dict[tuple[int, bool], list[tuple[int, int]]] = {}
    for i, r, t in plan.relinks:
        groups.setdefault((i, t >= 0), []).append((r, t))
    relinks = []
    for (i, linked), rt in groups.items():
        rr = [r for r, _t in rt]
        kept = [r for r in rr if r < nl]
        old: Any = True if len(kept) == len(rr) else (kept or None)
        relinks.append((i, rr, [t for _r, t in rt] if linked else None, old))
    loops = {(s, i) for s, i, t in plan.closes if s == t}
    embs = list(dict.fromkeys(c.emb for c in plan.classes))

    def walk(emb: str, idx: list[int], others: list[int]) -> _Walk:
        seeds = [r for ci in idx for r in plan.classes[ci].nodes]
        rows = [q for q, ci in enumerate(idx) for _r in plan.classes[ci].nodes]
        dims = plan.classes[idx[0]].dims
        return _Walk(emb, dims, tuple(idx), seeds, np.asarray(rows, dtype=np.int64), others)

    checked, unchecked, grows = [], [], set()
    for emb in embs:
        mine = [ci for ci, c in enumerate(plan.classes) if c.emb == emb]
        unchecked.append(walk(emb, mine, []))
        walked = [
            ci for ci in mine if plan.classes[ci].mode == "traverse" and not plan.classes[ci].closed
        ]
        others = []
        for ci in mine:
            c = plan.classes[ci]
            if c.mode == "new":
                others.extend(c.added)
            elif c.mode == "traverse" and c.closed:
                others.extend(c.nodes)
        if walked:
            checked.append(walk(emb, walked, others))
        dims = plan.classes[mine[0]].dims
        covered = {r for ci in mine for r in plan.classes[ci].nodes}
        if (
            not plan.deleted
            and covered >= set(range(nl))
            and all(r >= nl or (r, i) in loops for i, r, _t in plan.relinks if i in dims)
        ):
            grows.add(emb)
    return _Layout(steps_l, closes, relinks, checked, unchecked, frozenset(grows))


#: The relinks of a vectorised batch are grouped into one scatter per dimension when
#: matches × relinks is at most this (16 relinks at 49 matches: 6 µs instead of 20; the
#: grouped copies cost more than they save from about 2 000 matches of 16 relinks on).
GROUP_RELINKS = 16384

#: Orbits of at most two dimensions are labelled on the whole map by pointer doubling
#: (``GMap.orbit_ids``: 7–26 ns per dart here), cheaper per dart than the walk's rounds
#: (25–190 ns per dart walked): a walk of such orbits from at least 1/WALK_SHARE of the
#: map's slots, or that has reached half of them, labels the whole map instead (CPU,
#: a 100×100 grid, every face / vertex: labelling 2.1 / 0.7 ms, walking 3.2 / 3.8 ms).
#: Orbits of three dimensions or more are labelled by hook-and-compress, about as
#: costly per dart as the walk (the component of that grid: 4.0 ms vs 4.1 ms; the
#: vertices of 50 sewn cubes, 2 400 darts: 107 µs vs 48 µs): they are always walked.
WALK_SHARE = 8

#: A vectorised walk of orbits (:func:`_orbit_owners`) takes at most this many rounds
#: plus one per 512 darts of the map; a longer one (an orbit of long cycles, such as a
#: face of many sides) labels the whole map instead: a round costs about as much as
#: labelling 512 darts by pointer doubling (~15 µs), so a walk never costs more than
#: about twice the labelling.
WALK_ROUNDS = 8


def _orbit_owners(
    M, dims: tuple[int, ...], seeds: np.ndarray, rows: np.ndarray, darts: bool = True
) -> tuple[np.ndarray, np.ndarray] | None:
    """The ⟨dims⟩-orbits of groups of darts, walked at once from their darts: *seeds*
    (darts) and *rows* (the group of each, ≥ 0) → ``(darts, owner)``, every dart of
    those orbits once with its group, or ``None`` when two groups' orbits meet (with
    ``darts=False`` only whether they meet matters: ``()`` when they do not).

    Costs O(the orbits walked) — one round per step of their breadth-first traversal,
    each a few numpy operations on the current front.  Past ``WALK_ROUNDS`` + N/512
    rounds — and for orbits of at most two dimensions from N/``WALK_SHARE`` seeds on
    or past N/2 darts walked — the whole map is labelled instead (``GMap.orbit_ids``,
    whose cache must be current) and the same answer read from it.  The walk follows α
    forward (links to nowhere are ends), as the per-match paths walk orbits; on a map
    whose α rows are involutions this is Def 3's ≡⟨o⟩ (``GMap.orbit_ids``' symmetric
    closure).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> M = grid_quads(8, 8)                          # faces: darts 0-7, 8-15 …
    >>> darts, owner = _orbit_owners(M, (0, 1), np.array([0, 9]), np.array([0, 1]))
    >>> sorted(darts[owner == 1].tolist()) == list(range(8, 16))
    True
    >>> _orbit_owners(M, (0, 1, 2), np.array([0, 9]), np.array([0, 1])) is None   # one component
    True
    """
    A = M.lowlevel().alpha
    N = M.high_water
    seeds = np.asarray(seeds, dtype=np.int64)
    doubling = len(dims) <= 2  # labelled by pointer doubling: cheap per dart
    if doubling and len(seeds) * WALK_SHARE >= N:
        return _owners_from_labels(M, dims, seeds, rows, darts)
    lab = np.asarray(rows, dtype=np.int32) + 1
    own = np.zeros(N + 1, dtype=np.int32)  # group + 1; 0: not reached; own[-1]: nowhere
    own[N] = -1
    own[seeds] = lab
    if not np.array_equal(own[seeds], lab):
        return None  # a dart in two groups
    pos = np.empty(N, dtype=np.int64)  # (only read where just written: deduplication)
    # α_i(x) for every i of dims at once: one take from the flat α (faster than a 2-D
    # gather), offsets i × capacity
    flat = A.reshape(-1)
    dd = np.asarray(dims, dtype=np.intp)[:, None] * A.shape[1]
    front, flab = seeds, lab
    parts = [seeds]
    walked = len(seeds)
    for _ in range(WALK_ROUNDS + N // 512):
        y = flat.take(dd + front).ravel()
        idx = (own.take(y) == 0).nonzero()[0]
        if not len(idx):
            break
        y = y[idx]
        own[y] = flab[idx % len(front)]
        n = np.arange(len(y))
        pos[y] = n
        y = y[pos[y] == n]  # a dart reached twice in this round: once
        front, flab = y, own[y]
        parts.append(y)
        walked += len(y)
        if doubling and walked * 2 > N:  # most of the map: its labelling is cheaper
            return _owners_from_labels(M, dims, seeds, lab - 1, darts)
    else:
        return _owners_from_labels(M, dims, seeds, lab - 1, darts)
    reached = np.concatenate(parts)
    owner = own[reached]
    # the groups' orbits are apart exactly when every arc leaving a dart reached stays
    # in its group (a dart reached from two groups keeps one: an arc betrays it)
    o = own.take(flat.take(dd + reached))
    if not ((o == owner) | (o == -1)).all():
        return None
    return (reached, owner.astype(np.int64) - 1) if darts else ()


def _owners_from_labels(M, dims, seeds, rows, darts=True):
    """:func:`_orbit_owners` read from the whole map's orbit labelling."""
    ids = M.orbit_ids(dims)
    N = len(ids)
    oid = ids[seeds]
    slot = np.full(N, -1, dtype=np.int64)
    slot[oid] = rows
    if not np.array_equal(slot[oid], rows):
        return None
    if not darts:
        return ()
    which = slot[np.where(ids >= 0, ids, 0)]
    darts = np.flatnonzero((which >= 0) & (ids >= 0))
    return darts, which[darts]


def _hits(M, darts: np.ndarray, targets: np.ndarray) -> bool:
    """Whether any of *targets* is among *darts*."""
    if not targets.size:
        return False
    mark = np.zeros(M.high_water, dtype=bool)
    mark[darts] = True
    return bool(mark[targets].any())


def _class_values(w: int, vals: list[Any], kg: int) -> np.ndarray:
    """The values of several classes at *kg* matches as one (w, classes × kg) array
    (class-major: column q·kg + m is class q at match m)."""
    out = np.empty((w, len(vals) * kg), dtype=np.float64)
    for q, v in enumerate(vals):
        out[:, q * kg : (q + 1) * kg] = np.asarray(v, dtype=np.float64).reshape(w, -1)
    return out


def _rows_disjoint(T: np.ndarray) -> bool:
    """Whether no value occurs in two different rows of *T* (repeats inside a row are
    fine)."""
    srt = np.sort(T, axis=1)
    first = np.ones(srt.shape, dtype=bool)
    first[:, 1:] = srt[:, 1:] != srt[:, :-1]
    vals = np.sort(srt[first])
    return not bool(np.any(vals[1:] == vals[:-1]))


def _rows(v: Any, sel: np.ndarray) -> Any:
    """Select matches (the last axis) of a value array; scalars pass through."""
    if isinstance(v, np.ndarray) and v.ndim >= 1 and v.shape[-1] != 1:
        return v[..., sel]
    return v


def _finish_skips(reason, ok, skip, res, plan) -> None:
    for n in np.flatnonzero(~ok).tolist():
        r = reason[n]
        if r not in skip:
            raise EngineError(
                f"{plan.name!r}: hook #{n} fails ({r}) and {r!r} is not in skip",
                [Violation("batch", f"hook #{n}: {r}")],
                rule=plan.name,
            )
        res.skipped.append((n, r))


def _check_independent(M, b, Dg, flat, written, use_acc, ids_of, emb_dims) -> None:
    """Sequential = simultaneous here: no read of one match is written by another."""
    plan = b.plan
    kg = len(Dg)
    N = M.high_water
    owner = np.full(N, -1, dtype=np.int64)
    owner[flat] = np.repeat(np.arange(kg), Dg.shape[1])
    me = np.arange(kg)
    orbit_owner: dict[str, np.ndarray] = {}
    for emb in written:
        ids = ids_of(emb_dims[emb])
        oo = np.full(N, -1, dtype=np.int64)
        oo[ids[flat]] = owner[flat]
        orbit_owner[emb] = oo
    terms = list(b.cterms) + ([] if not use_acc else list(b.extra))
    for ct in terms:
        for k, path, emb in ct.reads:
            d = Dg[:, k]
            for i in path:
                d = M.lowlevel().alpha[i, d]
                o = owner[d]
                if np.any((o >= 0) & (o != me)):
                    raise _Fallback("a term reads through a dart of another match")
            if emb in written and not (use_acc and not path):
                o = orbit_owner[emb][ids_of(emb_dims[emb])[d]]
                if np.any((o >= 0) & (o != me)):
                    raise _Fallback(f"a term reads a {emb} value another match rewrites")
    del plan


def _write_cols(M, journal, emb, targets, val, sort, b, per_dart=False, old=None) -> None:
    """Write *val* (one value per match, or per dart with *per_dart*) at *targets*
    (shape (k, c): c darts per match); *old* (bool per column) says which columns hold
    pre-existing darts — only those are journalled (default: all)."""
    col = M.lowlevel().columns[emb]
    k, c = targets.shape
    arr = targets.ravel()
    jt = arr if old is None else targets[:, np.asarray(old, dtype=bool)].ravel()
    if jt.size:
        # (gathers copy: the saved masks and values are the old ones)
        journal.entries.append(
            (
                "cells",
                emb,
                jt.copy(),
                col.mask.take(jt),
                col.data.take(jt, axis=-1),  # (4x faster than a [..., jt] gather)
                col.codec,
                col.data,
            )
        )
    if col.codec is not None:
        w = col.codec.width
        v = np.asarray(val, dtype=np.float64)
        if v.ndim == 0:
            v = np.full((w, k), float(v))
        v = v.reshape(w, -1)
        if v.shape[1] == 1 and k != 1:
            v = np.repeat(v, k, axis=1)
        if not np.isfinite(v).all():
            raise _Fallback("a value is not finite")
        data = col.data
        for r in range(w):  # row by row: a 1-D scatter is faster than a 2-D one
            data[r][arr] = v[r] if per_dart or c == 1 else np.repeat(v[r], c)
        col.mask[arr] = True
        return
    raise _Fallback(f"writing to the non-float column {emb}")  # pragma: no cover


def _accumulate(M, b, Dg, extra, journal, ids_of) -> None:
    """Per orbit, initial value + the increments in hook order (np.add.at is sequential)."""
    plan = b.plan
    kg = len(Dg)
    by_emb: dict[str, list] = {}
    for c in plan.classes:
        if c.accumulate is not None:
            by_emb.setdefault(c.emb, []).append(c)
    for emb, classes in by_emb.items():
        col = M.lowlevel().columns[emb]
        dims = classes[0].dims
        ids = ids_of(dims)
        N = M.high_water
        w = col.codec.width
        idx = np.stack([ids[Dg[:, c.accumulate[0]]] for c in classes], axis=1).ravel()
        inc = np.stack(
            [
                np.broadcast_to(
                    np.asarray(extra[c.accumulate[1]], dtype=np.float64).reshape(w, -1), (w, kg)
                )
                for c in classes
            ],
            axis=2,
        ).reshape(w, -1)
        touched = np.zeros(N, dtype=bool)
        touched[idx] = True
        darts = np.flatnonzero(touched[ids[:N]] & M.lowlevel().alive[:N])
        journal.entries.append(
            (
                "cells",
                emb,
                darts.copy(),
                col.mask[darts].copy(),
                col.data[:, darts].copy(),
                col.codec,
                col.data,
            )
        )
        for comp in range(w):
            acc = col.data[comp, :N].copy()
            np.add.at(acc, idx, inc[comp])
            col.data[comp, darts] = acc[ids[darts]]
        col.mask[darts] = True


def _delete_many(M, dl: np.ndarray, journal: Journal) -> None:
    M.lowlevel().release_slots(dl.tolist(), journal.entries)

"""Orbit rules on the one executor: an engine plan per hook-orbit shape (issue 13 item 2).

An orbit rule applied at a match *is* its unfolding there (:mod:`.unfold`): an ordinary
rule scheme whose nodes are the pairs (rule node, dart of the first hook orbit).  That
scheme depends on the match only through the **shape** of the first hook orbit — the
step table of its breadth-first traversal along the orbit's dimensions
(:attr:`~.unfold.HookOrbit.steps`: ``steps[p][m]`` is the index of α_{o_p}(x_m)), a
canonical form of the rooted orbit: two hook orbits have the same table exactly when an
isomorphism of rooted orbits maps one onto the other.  So the unfolding on the shape
(:func:`~.unfold.unfold_shape`, no map needed) is compiled **once per shape** into an
engine plan (:func:`gmaprewrite.engine.compile_rule`, Theorems 1 and 4 checked on it)
and run by the engine that runs rule schemes (:class:`gmaprewrite.engine.Engine`): its
generated straight-line applier (:mod:`gmaprewrite.engine.fast`, declining before any
write), else its generic reference path (:mod:`gmaprewrite.engine.core`), inside one
store transaction.

:func:`apply_planned` is the single application of :func:`.engine.apply`,
:func:`apply_batch_planned` the batch of :func:`.engine.apply_batch` and
:func:`.engine.apply_everywhere` when every match has one shape (the shape plan run by
:func:`gmaprewrite.engine.apply_batch`, ``simultaneous``).  Both return
``None`` — nothing written — whenever the plan does not decide, and the numpy path of
:mod:`.engine` (matching and evaluation with numpy, compiled into a write plan of the
engine's numpy executor :mod:`gmaprewrite.engine.arrays`) then applies the rule or
raises its precise error:

- the rule breaks the orbit-variable conditions or embedding consistency (``unsafe``
  applications), or the unfolding is not a rule scheme Theorem 1 accepts;
- the hook orbit has more than :data:`LIMIT` slots (darts × nodes of the larger side),
  or a gather, which unfolds only at a match (:class:`~.terms.NotExpressible`);
- the engine refuses the match (:class:`~gmaprewrite.engine.EngineError`): no match,
  a missing parameter, an evaluation error, an overlap of Lemma 2 — the orbit
  semantics propagates with clash detection instead of refusing overlaps, so the numpy
  path decides these.  (A plan whose every class is walked anyway — SewA3's — runs on
  an engine without the non-overlap check: the walks find the clashes.)  A batch is
  also refused when two matches share a dart or an orbit one of them rewrites (the
  engine's ``simultaneous`` conflicts), or has another shape;
- a batch of more than :data:`PER_MATCH` matches that the engine's vectorised path
  declines (the numpy pass is cheaper then).

The last shape of a rule is replayed without traversing the hook orbit first when
every hook's L word is the orbit itself (Jerboa's convention): a successful match of
the unfolded L then *proves* the hook orbits have that shape (the pattern holds every
step of the table and is injective); on a failure the orbit is traversed and its own
plan tried.

Results are the unfolding's, bit for bit with the numpy path (created darts in R-node
order, then hook-orbit order, as :meth:`GMap.add_darts` numbers them) — property-tested
in ``tests/orbitrules/test_plans.py`` and ``tests/test_all_paths.py``.

Examples
--------
>>> from gmaprewrite.gmap.build import polygon
>>> from gmaprewrite.orbitrules.library import load_orbit_library
>>> from gmaprewrite.orbitrules.engine import _prepare
>>> tri = load_orbit_library()["triangulate"]
>>> M = polygon(4)
>>> C = _prepare(tri, M, False)
>>> app = apply_planned(C, M, {"n0": 0}, None)
>>> M.cell_counts(), len(app.added), M.is_valid()
((5, 8, 4), 16, True)
>>> P = plans_of(C, M.embeddings)
>>> sp = P.last
>>> sp.N, sp.plan.n_left, sp.plan.n_added, sp.plan.hooks
(8, 8, 16, ('n0__0',))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..engine import Engine, EngineError, compile_rule
from ..engine.batch import apply_batch as batch_executor
from ..engine.batch import apply_groups as groups_executor
from ..engine.plan import CompiledRule
from ..errors import InstantiationError, RuleError, UnsafeRuleError
from ..gmap.store import GMap
from ..gmap.transaction import LAYOUT
from .rule import OrbitRule
from .terms import NotExpressible
from .unfold import HookOrbit, unfold_shape, unfolded_name

__all__ = [
    "LIMIT",
    "MAX_SHAPES",
    "PER_MATCH",
    "OrbitApplication",
    "OrbitPlans",
    "ShapePlan",
    "apply_batch_planned",
    "apply_planned",
    "engine_of",
    "plans_of",
]

#: The plan path is taken when (darts of the hook orbit) × (nodes of the larger side)
#: is at most this; larger matches go to the numpy path.
LIMIT = 512

_SHAPES_PER_RULE = 256


class OrbitApplication:
    """The record of one (batch) application of an orbit rule, whichever path ran it:
    result darts per R node (in hook-orbit order), created and deleted darts (int64
    arrays; the plan path gives lists, converted on first access), the number of
    matched orbits, ``touched``: darts that got a value by propagation (the numpy
    path counts those outside the rule, the plan path every dart the engine
    relabelled), and ``path``: which executor ran it — ``"plan"`` (a single application
    on the engine), ``"engine batch, vectorised"``, ``"engine batch, per match: <why
    not vectorised>"``, ``"engine batch, vectorised, <k> shapes"`` or ``"numpy"``."""

    __slots__ = ("_added", "_darts", "_deleted", "instances", "path", "rule", "touched", "values")

    def __init__(
        self,
        rule: OrbitRule,
        darts: Mapping[str, Any] | Callable[[], Mapping[str, Any]],
        added: Any,
        deleted: Any,
        instances: int,
        touched: int = 0,
        values: dict[str, int] | None = None,
        path: str = "numpy",
    ) -> None:
        self.rule = rule
        self.path = path
        self._darts = darts
        self._added = added
        self._deleted = deleted
        self.instances = instances
        self.touched = touched
        self.values = {} if values is None else values

    @staticmethod
    def _array(x: Any) -> np.ndarray:
        return x if isinstance(x, np.ndarray) else np.asarray(x, dtype=np.int64)

    @property
    def darts(self) -> dict[str, np.ndarray]:
        if callable(self._darts):  # the plan path builds them on first access
            self._darts = self._darts()
        if not all(isinstance(v, np.ndarray) for v in self._darts.values()):
            self._darts = {a: self._array(v) for a, v in self._darts.items()}
        return self._darts  # type: ignore[return-value]

    @property
    def added(self) -> np.ndarray:
        self._added = self._array(self._added)
        return self._added

    @property
    def deleted(self) -> np.ndarray:
        self._deleted = self._array(self._deleted)
        return self._deleted

    def __repr__(self) -> str:
        return (
            f"<OrbitApplication {self.rule.name}: {self.instances} match(es), "
            f"{len(self._added)} created, {len(self._deleted)} deleted>"
        )


class ShapePlan:
    """The engine plan of an orbit rule for one hook-orbit shape, and where each rule
    node's darts sit in the engine's :class:`~gmaprewrite.engine.Application`."""

    __slots__ = ("N", "deleted", "overlap", "plan", "rows")

    def __init__(self, plan: CompiledRule, rule: Any, N: int) -> None:
        self.plan = plan
        self.N = N
        self.overlap = not all(c.mode == "traverse" for c in plan.classes)
        """Whether the engine checks Lemma 2's non-overlap for this plan: not when every
        class is walked anyway — the walks then find the clashes, as the orbit
        semantics does, and overlapping matches without a clash apply."""
        ix = plan.index
        self.rows: dict[str, list[int]] = {
            a: [ix[unfolded_name(a, m)] for m in range(N)] for a in rule.right
        }
        """R node → indices of its darts (hook-orbit order) in ``Application.darts``."""
        self.deleted: list[int] = [ix[unfolded_name(a, m)] for a in rule.deleted for m in range(N)]


class OrbitPlans:
    """The shape plans of one compiled orbit rule (cached on it, :func:`plans_of`)."""

    __slots__ = ("embeddings", "last", "replay", "rule", "shapes", "usable", "width")

    def __init__(self, C: Any, embeddings: tuple[Any, ...]) -> None:
        rule = C.rule
        self.rule = rule
        self.embeddings = embeddings
        self.usable = not C.violations and bool(C.consistent)
        self.width = max(len(rule.left), len(rule.right), 1)
        orbit = tuple(rule.orbit)
        self.replay = all(tuple(rule.left[h]) == orbit for h in rule.hooks)
        self.shapes: dict[tuple[tuple[int, ...], ...], ShapePlan | None] = {}
        self.last: ShapePlan | None = None

    def plan(self, steps: tuple[tuple[int, ...], ...]) -> ShapePlan | None:
        """The plan of the shape *steps* (compiled on first use), ``None`` when the
        unfolding has no engine plan (see the module docstring)."""
        if steps in self.shapes:
            return self.shapes[steps]
        if len(self.shapes) >= _SHAPES_PER_RULE:
            self.shapes.clear()
        N = len(steps[0]) if steps else 1
        sp = None
        try:
            scheme = unfold_shape(self.rule, HookOrbit(tuple(range(N)), steps, ()), self.embeddings)
            try:
                plan = compile_rule(scheme, self.embeddings)
            except UnsafeRuleError as exc:
                if any("Theorem 1" in v.condition for v in exc.violations):
                    raise
                plan = compile_rule(scheme, self.embeddings, checks=False)  # clashes per match
            if not plan.dangling:
                sp = ShapePlan(plan, self.rule, N)
        except (NotExpressible, UnsafeRuleError, InstantiationError, RuleError):
            sp = None
        self.shapes[steps] = sp
        return sp


def plans_of(C: Any, embeddings: tuple[Any, ...]) -> OrbitPlans:
    """The shape plans of the compiled orbit rule *C* for a map with *embeddings*
    (cached on C per embeddings)."""
    key = ("plans", embeddings)
    P = C.cache.get(key)
    if P is None:
        if len(C.cache) >= 16:
            C.cache.clear()
        P = C.cache[key] = OrbitPlans(C, key[1])
    return P


def _plans_here(C: Any, M: GMap) -> OrbitPlans:
    """:func:`plans_of` for *M*'s embeddings, remembered in the map's state while its
    layout (hence its embeddings) does not change."""
    state = M.lowlevel().state
    key = ("plans", id(C))
    hit = state.get(key)
    if hit is not None and hit[0] is C and hit[1] == LAYOUT[0]:
        return hit[2]
    P = plans_of(C, M.embeddings)
    state[key] = (C, LAYOUT[0], P)
    return P


def engine_of(M: GMap, overlap: bool = True) -> Engine:
    """The engine the executor runs plans with on *M* (one per map and *overlap* mode,
    kept with the map)."""
    state = M.lowlevel().state
    key = "engine" if overlap else "engine, no overlap check"
    eng = state.get(key)
    if eng is None:
        eng = state[key] = Engine(M, history=0, check_overlap=overlap)
    return eng


def _shape(M: GMap, d: int, orbit: tuple[int, ...], cap: int) -> tuple | None:
    """The step table of the breadth-first traversal of ⟨orbit⟩(d), or ``None`` past
    *cap* darts."""
    rows = M.lowlevel().rows
    rs = [rows[i] for i in orbit]
    darts = [d]
    index = {d: 0}
    steps: list[list[int]] = [[] for _ in rs]
    k = 0
    while k < len(darts):
        x = darts[k]
        for r, st in zip(rs, steps):
            y = r[x]
            j = index.get(y)
            if j is None:
                j = len(darts)
                if j >= cap:
                    return None
                index[y] = j
                darts.append(y)
            st.append(j)
        k += 1
    return tuple(map(tuple, steps))


def _record(rule: Any, sp: ShapePlan, app: Any) -> OrbitApplication:
    darts = app.darts
    rows = sp.rows

    def per_node() -> dict[str, list[int]]:
        return {a: [darts[i] for i in ix] for a, ix in rows.items()}

    dl = sp.deleted
    return OrbitApplication(
        rule,
        per_node,
        app.created,
        [darts[i] for i in dl] if dl else [],
        1,
        app.relabelled,
        None,
        "plan",
    )


def apply_planned(C: Any, M: GMap, hs: Mapping[str, int], params: Mapping[str, Any] | None) -> Any:
    """Apply the compiled orbit rule *C* at the hooks *hs* through its shape plan and
    the engine: the :class:`~.engine.OrbitApplication`, or ``None`` with nothing
    written when the plan does not decide (see the module docstring)."""
    P = _plans_here(C, M)
    if not P.usable:
        return None
    rule = P.rule
    try:
        hl = [int(hs[h]) for h in rule.hooks]
    except (TypeError, ValueError):
        return None
    pv = params if params is not None else {}
    cap = LIMIT // P.width
    tried = None
    sp = P.last
    if sp is not None and P.replay and cap >= sp.N:
        tried = sp
        try:
            return _record(rule, sp, engine_of(M, sp.overlap).apply(sp.plan, hl, pv))
        except EngineError:
            pass
    d = hl[0]
    if not M.is_dart(d):
        return None
    steps = _shape(M, d, tuple(rule.orbit), cap) if cap > 0 else None
    if steps is None:
        return None
    sp = P.plan(steps)
    if sp is None or sp is tried:
        return None
    P.last = sp
    try:
        return _record(rule, sp, engine_of(M, sp.overlap).apply(sp.plan, hl, pv))
    except EngineError:
        return None


#: Batches up to this many matches may run match by match on the engine when its
#: vectorised path declines; larger ones then go to the numpy path (its fixed cost is
#: repaid).
PER_MATCH = 16


#: At most this many hook-orbit shapes in one batch on the engine; more go to the
#: numpy path.  Each shape's plan is compiled on first use (5–25 ms for a face of 3–12
#: sides), so this bounds the first call's cost; it does not depend on what is cached
#: (the path, hence the numbering of created darts, is the same on every call).
MAX_SHAPES = 4


def apply_batch_planned(
    C: Any,
    M: GMap,
    sets: Mapping[str, np.ndarray] | None,
    params: Mapping[str, Any] | None,
    classify: Callable[[np.ndarray], np.ndarray | None] | None = None,
) -> OrbitApplication | None:
    """A batch of the compiled orbit rule *C* — at the hook arrays *sets*, or at every
    orbit of its orbit type (*sets* ``None``, a single-hook rule: hooked at the smallest
    dart of each orbit) — run by the engine's batch executor on the plans of its
    matches' hook-orbit shapes; ``None`` with nothing written when the plan path does
    not decide (then the numpy batch applies or raises).

    First the plan of the first match's shape runs every match
    (:func:`gmaprewrite.engine.apply_batch`, ``simultaneous``: every match and value
    on the map before the change, vectorised when that provably gives the per-match
    result).  Every match must have that shape: when every hook's L word is the orbit,
    a successful match of the unfolded L proves it; otherwise each hook orbit is
    traversed first.  When that fails and *classify* is given (``classify(rows)``: a
    shape label per match, equal labels ⇔ isomorphic rooted hook orbits, or ``None``),
    the matches are grouped by shape — at most :data:`MAX_SHAPES` — and every group's
    plan runs at once on the vectorised path (:func:`gmaprewrite.engine.batch.apply_groups`:
    all groups evaluated on the map before the change, conflicts checked across
    groups).

    Any refusal of the engine — a match of another shape or none, two matches sharing
    a dart or an orbit one of them rewrites, a clash, an evaluation error — rolls the
    batch back and returns ``None``; so does a batch of more than :data:`PER_MATCH`
    matches (or of several shapes) that the vectorised path declines.

    Created darts are numbered by the engine's one rule
    (:func:`gmaprewrite.engine.arrays.created_slots`: one block, match after match in
    hook order — for several shapes too —, each match's as its single application
    numbers them), as the numpy batch numbers them: the same map bit for bit
    (``tests/engine/test_created_numbering.py``); a batch of one shape is the singles
    applied in hook order, bit for bit, when no match reads what another one writes and
    the store has no free slot (``tests/test_all_paths.py``).  Result darts are listed
    in hook order.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.orbitrules.engine import _prepare
    >>> from gmaprewrite.orbitrules.library import load_orbit_library
    >>> tri = load_orbit_library()["triangulate"]
    >>> M = grid_quads(2, 2)
    >>> app = apply_batch_planned(_prepare(tri, M, False), M, None, None)
    >>> app.path, app.instances, M.cell_counts()
    ('engine batch, vectorised', 4, (13, 28, 16))
    """
    P = _plans_here(C, M)
    if not P.usable:
        return None
    rule = P.rule
    orbit = tuple(rule.orbit)
    cap = LIMIT // P.width
    if sets is None:
        lab = M.orbit_ids(orbit)
        live = M.darts()
        if not len(live) or np.bincount(lab[live]).max() > cap:
            return None  # an orbit too large for a plan: the numpy batch takes them all
        rows = live[lab[live] == live].astype(np.int64)[:, None]
    else:
        rows = np.stack([np.asarray(sets[h], dtype=np.int64) for h in rule.hooks], axis=1)
    n = len(rows)
    if n == 0:
        return None

    def run(sp: ShapePlan) -> OrbitApplication | None:
        try:
            r = batch_executor(
                engine_of(M, sp.overlap),
                sp.plan,
                rows,
                params,
                mode="simultaneous",
                skip=(),
                vectorise="auto" if n <= PER_MATCH else True,
            )
        except EngineError:
            return None
        F = np.asarray(r.darts, dtype=np.int64).reshape(n, -1)
        how = "vectorised" if r.vectorised else f"per match: {r.fallback}"
        return _batch_record(rule, [(sp, np.arange(n), F)], n, f"engine batch, {how}")

    # the last shape first, without traversing a hook orbit, when a successful match of
    # the unfolded L proves the shape (every hook's L word is the orbit)
    tried = P.last if P.replay and P.last is not None and cap >= P.last.N else None
    if tried is not None:
        done = run(tried)
        if done is not None:
            return done
    d0 = int(rows[0, 0])
    if not M.is_dart(d0):
        return None
    steps = _shape(M, d0, orbit, cap) if cap > 0 else None
    sp = P.plan(steps) if steps is not None else None
    if sp is None:
        return None
    one = P.replay or all(
        M.is_dart(d) and _shape(M, d, orbit, cap) == steps for d in rows[1:, 0].tolist()
    )
    if one and sp is not tried:
        P.last = sp
        done = run(sp)
        if done is not None:
            return done
    if classify is None or n < 2:
        return None
    return _apply_shapes(P, M, rows, params, classify(rows), cap)


def _apply_shapes(
    P: OrbitPlans,
    M: GMap,
    rows: np.ndarray,
    params: Mapping[str, Any] | None,
    labels: np.ndarray | None,
    cap: int,
) -> OrbitApplication | None:
    """The matches grouped by their shape *labels*, every group's plan at once
    (:func:`gmaprewrite.engine.batch.apply_groups`), or ``None`` (nothing written)."""
    if labels is None:
        return None
    _u, first, inv = np.unique(labels, return_index=True, return_inverse=True)
    if len(first) < 2 or len(first) > MAX_SHAPES:
        return None
    orbit = tuple(P.rule.orbit)
    groups = []
    for g in np.argsort(first, kind="stable").tolist():  # groups in hook order
        idx = np.flatnonzero(inv == g)
        steps = _shape(M, int(rows[idx[0], 0]), orbit, cap)
        sp = P.plan(steps) if steps is not None else None
        if sp is None:
            return None
        groups.append((sp, idx))
    if len({sp.overlap for sp, _ in groups}) != 1:
        return None
    eng = engine_of(M, groups[0][0].overlap)
    try:
        res = groups_executor(
            eng,
            [(sp.plan, rows[idx]) for sp, idx in groups],
            params,
            skip=(),
            order=[idx for _sp, idx in groups],
        )
    except EngineError:
        return None
    parts = [
        (sp, idx, np.asarray(r.darts, dtype=np.int64).reshape(len(idx), -1))
        for (sp, idx), r in zip(groups, res)
    ]
    return _batch_record(P.rule, parts, len(rows), f"engine batch, vectorised, {len(parts)} shapes")


def _batch_record(
    rule: Any, parts: list[tuple[ShapePlan, np.ndarray, np.ndarray]], n: int, path: str
) -> OrbitApplication:
    """The :class:`OrbitApplication` of a batch from its groups ``(shape plan, match
    indices, darts per match in plan.names order)``: darts per R node, created and
    deleted darts, each listed match after match in hook order."""

    def in_hook_order(chunks: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
        if len(chunks) == 1:
            return chunks[0][1].ravel()
        keys = np.concatenate([np.repeat(idx, ch.shape[1]) for idx, ch in chunks])
        vals = np.concatenate([ch.ravel() for _idx, ch in chunks])
        return vals[np.argsort(keys, kind="stable")]

    def darts() -> dict[str, np.ndarray]:  # (built on first access)
        return {
            a: in_hook_order([(idx, F[:, sp.rows[a]]) for sp, idx, F in parts])
            for a in parts[0][0].rows
        }

    added = in_hook_order([(idx, F[:, sp.plan.n_left :]) for sp, idx, F in parts])
    deleted = in_hook_order([(idx, F[:, sp.deleted]) for sp, idx, F in parts])
    return OrbitApplication(rule, darts, added, deleted, n, 0, path=path)

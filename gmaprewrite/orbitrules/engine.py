"""Orbit rules on the fast store: the plan compilers of the one executor (SPEC §11).

Every orbit-rule application is written by the engine.  This module matches and
evaluates on the arrays of :class:`~gmaprewrite.gmap.store.GMap` with the unfolding's
index arithmetic, without building graphs — the hook orbit is an array X of darts with
one step array per orbit position; every rule node is an array of darts aligned with X;
the embedding classes of the unfolded R are labelled per embedding and valued before any
change — and compiles the result into a vectorised write plan
(:class:`gmaprewrite.engine.arrays.ArrayPlan`: a letter is one ``link_many``, an explicit
arc another) that the engine's numpy executor (:func:`gmaprewrite.engine.arrays.execute`)
writes in one transaction.  The same pipeline on the disjoint union of several hook
orbits is the numpy **batch** path (:func:`apply_batch`, :func:`apply_everywhere`).
Small orbits are compiled by unfolding instead (:mod:`.plans`: the unfolding of the
hook-orbit shape compiled once into an engine plan) and run on the
engine of rule schemes instead (:mod:`.plans`: the unfolding of the hook-orbit shape
compiled once into an engine plan): a single application (:func:`apply`) by
:class:`gmaprewrite.engine.Engine`, a batch or a whole-map application by
:func:`gmaprewrite.engine.apply_batch` when its matches share one shape (vectorised
when provably equal to the per-match result), by
:func:`gmaprewrite.engine.batch.apply_groups` when they have several.  Whatever the
plans do not decide comes back here: orbits above :data:`.plans.LIMIT`, more than
:data:`.plans.MAX_SHAPES` shapes, gathers, unsafe rules, ``verify=True``, and every
refusal of the engine (overlaps, clashes, conflicts).

Semantics (the same as :func:`~gmaprewrite.orbitrules.unfold.apply_unfolded`,
property-tested against it): the match follows the hooks and the explicit L arcs; the
L words and arcs must hold and the match be injective; the embedding orbits of the
unfolded R are computed per embedding (vectorised union of the letter and arc
involutions); each gets the value of its expression, read before any change at its
first expressed dart, or else the old value of its first preserved dart; values of
orbits that leave the rule (open dimensions of preserved nodes) are propagated to the
whole orbit of the result, and a clash there (the overlap of Lemma 2, or an
inconsistent rule) raises.  Every write happens inside one store transaction
(:meth:`GMap.transaction <gmaprewrite.gmap.store.GMap.transaction>`), so any exception —
a clash, ``KeyboardInterrupt``, ``MemoryError`` — leaves the map bit-identical and is
re-raised.

Examples
--------
>>> from gmaprewrite.gmap.build import cube
>>> from gmaprewrite.orbitrules.library import load_orbit_library
>>> lib = load_orbit_library()
>>> M = cube(dim=2)
>>> app = apply(lib["catmull_clark"], M, 0)
>>> M.cell_counts(), M.is_valid()
((26, 48, 24), True)
>>> M = cube(dim=2)
>>> _ = apply_everywhere(lib["triangulate"], M)
>>> M.cell_counts(), M.is_valid()
((14, 36, 24), True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..data.terms import App, Term
from ..engine.arrays import ArrayEmbedding, ArrayPlan, execute, first_occurrences
from ..errors import (
    EmbeddingError,
    EvaluationError,
    GmapRewriteError,
    MatchError,
    UnsafeOrbitRuleError,
    Violation,
    check_dimension,
)
from ..gmap import _store_kernels as K
from ..gmap.codecs import sort_problem
from ..gmap.orbit_type import Embedding
from ..gmap.store import GMap
from ..gmap.transaction import LAYOUT
from ..limits import current as current_limits
from ..schemes.terms import Collect, Param
from .algebra import uses_stock
from .plans import OrbitApplication, apply_batch_planned, apply_planned
from .preconditions import require_preconditions
from .rule import OrbitRule
from .terms import evaluate_expression
from .unfold import hooks_of
from .vector import Unsupported, compile_expression

__all__ = [
    "OrbitApplication",
    "apply",
    "apply_batch",
    "apply_everywhere",
    "compile_rule",
    "for_map",
]


# -- re-typing for the map's embeddings ------------------------------------------------------
def _retype_sort(s: str, old: str, new: str) -> str:
    if old.endswith("2D") and new.endswith("3D") and s.endswith("2D"):
        return s[:-2] + "3D"
    if old.endswith("3D") and new.endswith("2D") and s.endswith("3D"):
        return s[:-2] + "2D"
    return s


@lru_cache(maxsize=256)
def _for_map(rule: OrbitRule, embeddings: tuple[Embedding, ...]) -> OrbitRule:
    by_name = {e.name: e for e in embeddings}
    new_embs = []
    changed = None
    for e in rule.embeddings:
        m = by_name.get(e.name)
        if m is not None and m.orbit == e.orbit and m.sort != e.sort:
            new_embs.append(Embedding(e.name, e.orbit, m.sort))
            changed = (e.sort, m.sort)
        else:
            new_embs.append(e)
    if changed is None:
        return rule
    params = {k: _retype_sort(s, *changed) for k, s in rule.params.items()}

    def retype(t: Term) -> Term:
        if isinstance(t, Param) and t.name in params:
            return Param(t.name, params[t.name])
        return t

    exprs = {
        a: {k: t.map_bottom_up(retype) for k, t in kinds.items()}
        for a, kinds in rule.expressions.items()
    }
    return OrbitRule(
        rule.name,
        rule.dimension,
        rule.orbit,
        left=rule.left,
        right=rule.right,
        left_arcs=rule.left_arcs,
        right_arcs=rule.right_arcs,
        hooks=rule.hooks,
        expressions=exprs,
        embeddings=new_embs,
        algebra=rule.algebra,
        params=params,
        doc=rule.doc,
        requires=rule.requires,
    )


def for_map(rule: OrbitRule, embeddings: Iterable[Embedding]) -> OrbitRule:
    """*rule* re-typed for a map whose embedding of the same name and orbit has another
    sort (point2D ↔ point3D, the parameters' vector sorts following); else *rule*."""
    return _for_map(rule, tuple(embeddings))


# -- compiled rules -----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Compiled:
    """What the engine precomputes once per rule (see :func:`compile_rule`)."""

    rule: OrbitRule
    violations: tuple[Violation, ...]
    consistent: bool
    L_order: tuple[tuple[str, str, int], ...]  # (b, a, i): D_b = alpha_i(D_a)
    L_letters: tuple[tuple[str, int, int], ...]
    L_arcs: tuple[tuple[str, str, int], ...]
    R_nodes: tuple[str, ...]
    R_letters: tuple[tuple[str, int, int], ...]
    R_arcs: tuple[tuple[str, str, int], ...]
    cache: dict[Any, Any] = field(default_factory=dict, repr=False)  # the shape plans (.plans)


@lru_cache(maxsize=256)
def compile_rule(rule: OrbitRule) -> Compiled:
    """Check the rule's conditions and precompute the traversal of L."""
    from .conditions import topological_violations
    from .consistency import embedding_violations

    topo = tuple(topological_violations(rule))
    emb = tuple(embedding_violations(rule))
    order: list[tuple[str, str, int]] = []
    known = set(rule.hooks)
    queue = list(rule.hooks)
    while queue:
        a = queue.pop(0)
        for i, targets in rule.explicit("L", a).items():
            for b in targets:
                if b not in known:
                    known.add(b)
                    order.append((b, a, i))
                    queue.append(b)
    L_letters = tuple(
        (a, p, x) for a, w in rule.left.items() for p, x in enumerate(w) if x is not None
    )
    R_letters = tuple(
        (a, p, x) for a, w in rule.right.items() for p, x in enumerate(w) if x is not None
    )
    return Compiled(
        rule,
        topo,
        not emb,
        tuple(order),
        L_letters,
        rule.left_arcs,
        tuple(rule.right),
        R_letters,
        rule.right_arcs,
    )


# -- matching -----------------------------------------------------------------------------------
def _bfs(
    M: GMap, d: int, orbit: Sequence[int]
) -> tuple[np.ndarray, list[np.ndarray], list[tuple[int, int] | None]]:
    rows = M.lowlevel().rows
    rs = [rows[i] for i in orbit]
    darts = [int(d)]
    index = {int(d): 0}
    parent: list[tuple[int, int] | None] = [None]
    k = 0
    while k < len(darts):
        x = darts[k]
        for p, r in enumerate(rs):
            y = r[x]
            if y not in index:
                index[y] = len(darts)
                darts.append(y)
                parent.append((k, p))
        k += 1
    X = np.array(darts, dtype=np.int64)
    pos = np.full(M.high_water, -1, dtype=np.int64)
    pos[X] = np.arange(len(X))
    steps = [pos[M.lowlevel().alpha[i, X]] for i in orbit]
    return X, steps, parent


def _parallel(
    M: GMap, d: int, parent: list[tuple[int, int] | None], orbit: Sequence[int]
) -> np.ndarray:
    rows = M.lowlevel().rows
    out = [int(d)]
    for m in range(1, len(parent)):
        pm, p = parent[m]  # type: ignore[misc]
        out.append(rows[orbit[p]][out[pm]])
    return np.array(out, dtype=np.int64)


def _instances(
    C: Compiled, M: GMap, hook_sets: Sequence[Mapping[str, int]]
) -> tuple[np.ndarray, list[np.ndarray], dict[str, np.ndarray], list[int]]:
    """X, steps and the L node darts for the disjoint union of the matched orbits."""
    rule = C.rule
    Xs, stepss, hooks_d = [], [], {h: [] for h in rule.hooks}
    sizes = []
    off = 0
    for hs in hook_sets:
        first = rule.hooks[0]
        for h, d in hs.items():
            if not M.is_dart(d):
                raise MatchError(f"hook {h} is given {d!r}, which is not a live dart")
        X, steps, parent = _bfs(M, hs[first], rule.orbit)
        Xs.append(X)
        stepss.append([s + off for s in steps])
        hooks_d[first].append(X)
        for h in rule.hooks[1:]:
            D = _parallel(M, hs[h], parent, rule.orbit)
            for p, i in enumerate(rule.orbit):
                if not np.array_equal(M.lowlevel().alpha[i, D], D[steps[p]]):
                    raise MatchError(
                        f"{rule.name!r}: the orbit of hook {h} at dart {hs[h]} is not isomorphic "
                        f"to that of {first} at {hs[first]} along the traversal"
                    )
            hooks_d[h].append(D)
        sizes.append(len(X))
        off += len(X)
    X = np.concatenate(Xs) if Xs else np.zeros(0, dtype=np.int64)
    steps = [np.concatenate([s[p] for s in stepss]) for p in range(len(rule.orbit))] if Xs else []
    D = {h: np.concatenate(v) for h, v in hooks_d.items()}
    return X, steps, D, sizes


#: Whole-map applications list their orbits in the shape plans' breadth-first order when
#: every orbit has at most this many darts (the default :data:`.plans.LIMIT`: a plan takes
#: no larger orbit), dart by dart otherwise (see :func:`_whole`).
TRAVERSED = 512


def _whole(
    C: Compiled, M: GMap, reps: np.ndarray | None
) -> tuple[np.ndarray, list[np.ndarray], dict[str, np.ndarray], list[int]]:
    """X for single-hook rules at every ⟨o⟩-orbit (or those of *reps*), each hooked at
    its smallest dart and, when every orbit has at most :data:`TRAVERSED` darts,
    traversed as :func:`_aligned` traverses a batch — the order of the shape plans,
    which hook every orbit there too, so that both number created darts alike.  Larger
    orbits, which no shape plan takes, are listed dart by dart (one labelling and a
    stable sort instead of a round per breadth-first level: catmull_clark on a 32×32
    grid's component, 8 192 darts, 11 ms instead of 14–16 ms)."""
    rule = C.rule
    lab = M.orbit_ids(rule.orbit)
    live = M.darts().astype(np.int64)
    if reps is not None:
        keep = np.zeros(M.high_water, dtype=bool)
        keep[lab[np.asarray(reps, dtype=np.int64)]] = True
        live = live[keep[lab[live]]]
    counts = np.bincount(lab[live])
    if not len(live) or counts.max() <= TRAVERSED:
        return _aligned(C, M, {rule.hooks[0]: live[lab[live] == live]})
    order = np.argsort(lab[live], kind="stable")
    X = live[order]
    pos = np.full(M.high_water, -1, dtype=np.int64)
    pos[X] = np.arange(len(X))
    steps = [pos[M.lowlevel().alpha[i, X]] for i in rule.orbit]
    roots = np.unique(lab[X])
    sizes = counts[roots].tolist()
    return X, steps, {rule.hooks[0]: X}, sizes


def _aligned(
    C: Compiled, M: GMap, sets: Mapping[str, np.ndarray]
) -> tuple[np.ndarray, list[np.ndarray], dict[str, np.ndarray], list[int]]:
    """X and the hook darts for many instances at once, vectorised and proportional to
    the matched orbits (not to the map): a breadth-first search from all first hooks
    together, carrying the instance and, for every other hook h, the dart
    ``φ_h(x)`` reached from hook h along the same steps; then ``φ_h`` is checked to be
    an isomorphism of the orbits (``φ_h(x·α_i) = φ_h(x)·α_i``).  Each instance's darts
    come in the order of a first-in-first-out traversal from its first hook along the
    orbit's dimensions in order — the order of the shape plans' hook orbits
    (:func:`.plans._shape`), so that both number created darts alike."""
    rule = C.rule
    first = rule.hooks[0]
    others = rule.hooks[1:]
    n = len(sets[first])
    for h, ds in sets.items():
        ok = (ds >= 0) & (ds < M.high_water)
        if not ok.all() or not M.lowlevel().alive[ds].all():
            bad = int(ds[~ok][0]) if not ok.all() else int(ds[~M.lowlevel().alive[ds]][0])
            raise MatchError(f"hook {h} is given {bad!r}, which is not a live dart")
    A = M.lowlevel().alpha
    reps = sets[first]
    owner = np.full(M.high_water, -1, dtype=np.int64)
    scratch = np.zeros(M.high_water, dtype=np.int64)
    if len(first_occurrences(reps, scratch)) != n:
        raise MatchError(f"{rule.name!r}: two instances share their first hook")
    owner[reps] = np.arange(n)
    xs = [reps]
    inst = [np.arange(n)]
    phis = {h: [sets[h]] for h in others}
    front, f_inst = reps, np.arange(n)
    f_phi = {h: phis[h][0] for h in others}
    dims = np.asarray(rule.orbit, dtype=np.intp)
    nd = len(dims)
    flat = A.reshape(-1)  # α_i(x) = flat[i × capacity + x]
    offs = dims[None, :] * A.shape[1]
    while len(front):
        # every neighbour of the front at once, front dart by front dart and dimension by
        # dimension: the order in which a first-in-first-out traversal meets them
        f = len(front)
        nb = flat.take(front[:, None] + offs).astype(np.int64).ravel()
        finder = np.repeat(np.arange(f), nd)
        o = owner[nb]
        clash = (o >= 0) & (o != f_inst[finder])
        if clash.any():
            raise MatchError(
                f"{rule.name!r}: two hooks are in the same {rule.orbit}-orbit; the "
                "matches of a batch must be disjoint"
            )
        fresh = np.flatnonzero(o < 0)
        if not len(fresh):
            break
        cand = nb[fresh]
        at = first_occurrences(cand, scratch)  # each dart's first finder
        front = cand[at]
        src = finder[fresh[at]]
        owner[front] = f_inst[src]
        if (owner[cand] != f_inst[finder[fresh]]).any():  # two instances reach one dart here
            raise MatchError(
                f"{rule.name!r}: two hooks are in the same {rule.orbit}-orbit; the "
                "matches of a batch must be disjoint"
            )
        step = dims[fresh[at] % nd]
        f_inst = f_inst[src]
        xs.append(front)
        inst.append(f_inst)
        for h in others:
            f_phi[h] = A[step, f_phi[h][src]].astype(np.int64)
            phis[h].append(f_phi[h])
    X_all = np.concatenate(xs)
    I_all = np.concatenate(inst)
    order = np.argsort(I_all, kind="stable")
    X = X_all[order]
    pos = np.full(M.high_water, -1, dtype=np.int64)
    pos[X] = np.arange(len(X))
    steps = [pos[A[i, X]] for i in rule.orbit]
    D = {first: X}
    for h in others:
        phi = np.concatenate(phis[h])[order]
        for p, i in enumerate(rule.orbit):
            if not np.array_equal(A[i, phi], phi[steps[p]]):
                raise MatchError(
                    f"{rule.name!r}: the orbit of hook {h} is not isomorphic to that of {first} "
                    "along the traversal for some instance"
                )
        D[h] = phi
    sizes = np.bincount(I_all, minlength=n).tolist()
    return X, steps, D, sizes


@lru_cache(maxsize=64)
def _weights(k: int) -> np.ndarray:
    """Fixed pseudo-random int64 weights of a row hash (wrapping arithmetic)."""
    return np.random.default_rng(k).integers(1, 2**62, k, dtype=np.int64)


def _shape_labels(C: Compiled, M: GMap, rows: np.ndarray) -> np.ndarray | None:
    """A label per match (a row of hook darts) such that two matches have the same
    label exactly when their first hooks' orbits are isomorphic as rooted orbits: the
    per-instance step tables of :func:`_aligned`'s traversal (deterministic, so a
    canonical form), compared with numpy; ``None`` when the matches are not disjoint
    orbits of live darts (the numpy batch then reports it)."""
    rule = C.rule
    sets = {h: rows[:, j] for j, h in enumerate(rule.hooks)}
    try:
        _X, steps, _D, sizes_l = _aligned(C, M, sets)
    except MatchError:
        return None
    sizes = np.asarray(sizes_l, dtype=np.int64)
    n = len(sizes)
    offs = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    inst = np.repeat(np.arange(n), sizes)
    local = np.stack([s - offs[inst] for s in steps]) if steps else np.zeros((0, len(inst)))
    labels = np.empty(n, dtype=np.int64)
    base = 0
    for size in np.unique(sizes).tolist():
        sel = np.flatnonzero(sizes == size)
        tab = local[:, sizes[inst] == size].reshape(len(steps), len(sel), size)
        tab = np.ascontiguousarray(tab.transpose(1, 0, 2).reshape(len(sel), -1))
        # rows grouped by a hash, then checked equal to their group's first row (exact:
        # on a collision, numpy's row-wise unique)
        _u, first, inv = np.unique(
            tab @ _weights(tab.shape[1]), return_index=True, return_inverse=True
        )
        inv = inv.ravel()
        if not np.array_equal(tab, tab[first[inv]]):
            _u, inv = np.unique(tab, axis=0, return_inverse=True)
            inv = inv.ravel()
        labels[sel] = inv + base
        base += int(inv.max()) + 1
    return labels


def _match(
    C: Compiled, M: GMap, X: np.ndarray, steps: list[np.ndarray], D: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    rule = C.rule
    A = M.lowlevel().alpha
    for b, a, i in C.L_order:
        D[b] = A[i, D[a]].astype(np.int64)
    for a, p, x in C.L_letters:
        if not np.array_equal(A[x, D[a]], D[a][steps[p]]):
            bad = int(np.flatnonzero(A[x, D[a]] != D[a][steps[p]])[0])
            raise MatchError(
                f"{rule.name!r} does not match: node {a} is labelled with {x} at position {p} but "
                f"dart {int(D[a][bad])} has α{x} = {int(A[x, D[a][bad]])}, not "
                f"{int(D[a][steps[p][bad]])}"
            )
    for a, b, i in C.L_arcs:
        if not (np.array_equal(A[i, D[a]], D[b]) and np.array_equal(A[i, D[b]], D[a])):
            raise MatchError(f"{rule.name!r} does not match: the L arc {a}–{i}–{b} has no image")
    allm = np.concatenate([D[a] for a in rule.left])
    if len(allm) < 64:
        dup = len(set(allm.tolist())) != len(allm)
    else:
        dup = bool((np.bincount(allm, minlength=M.high_water) > 1).any())
    if dup:
        raise MatchError(
            f"{rule.name!r} does not match injectively at these hooks: two rule darts would be "
            "one dart of the map (matches are injective)"
        )
    return D


# -- embeddings ----------------------------------------------------------------------------------
def _classes(C: Compiled, N: int, steps: list[np.ndarray], e: frozenset[int]) -> np.ndarray:
    """Class labels (smallest slot) of the unfolded R for an embedding orbit e; slot
    ``r * N + m`` is the copy of x_m in the r-th R node."""
    nodes = C.R_nodes
    idx = {a: r for r, a in enumerate(nodes)}
    S = len(nodes) * N
    base = np.arange(S, dtype=np.int32)
    rows = []
    for a, p, x in C.R_letters:
        if x in e:
            row = base.copy()
            r = idx[a]
            row[r * N : (r + 1) * N] = r * N + steps[p]
            rows.append(row)
    for a, b, i in C.R_arcs:
        if i in e and a != b:
            row = base.copy()
            ra, rb = idx[a], idx[b]
            row[ra * N : (ra + 1) * N] = np.arange(rb * N, (rb + 1) * N)
            row[rb * N : (rb + 1) * N] = np.arange(ra * N, (ra + 1) * N)
            rows.append(row)
    return K.label_orbits(rows, S, involutive=True)


def _first_slots(
    out: np.ndarray, roots: np.ndarray, cls: np.ndarray, nodes: Sequence[int], N: int
) -> None:
    """``out[k]`` = the smallest slot of the given R nodes (by index) in class k, where
    smaller than the current entry."""
    if not nodes:
        return
    slots = np.concatenate([np.arange(r * N, (r + 1) * N) for r in sorted(nodes)])
    ks = np.searchsorted(roots, cls[slots])
    uniq, at = np.unique(ks, return_index=True)
    out[uniq] = np.minimum(out[uniq], slots[at])


def _evaluate(
    C: Compiled,
    M: GMap,
    D: dict[str, np.ndarray],
    N: int,
    steps: list[np.ndarray],
    embs: Sequence[Embedding],
    params: Mapping[str, Any],
    verify: bool,
    vectorise: bool | str = "auto",
) -> dict[str, tuple[np.ndarray, np.ndarray, Any]]:
    """Per embedding: (slot class labels, class roots, values per root — a list, or a
    float array (roots × width) on the vectorised path) before any change."""
    rule = C.rule
    nodes = C.R_nodes
    out: dict[str, tuple[np.ndarray, np.ndarray, list[Any]]] = {}
    L_nodes = list(rule.left)
    for emb in embs:
        cls = _classes(C, N, steps, frozenset(emb.orbit.dims))
        roots = np.flatnonzero(cls == np.arange(len(cls)))  # a class is labelled by its least slot
        values: list[Any] = [None] * len(roots)
        have = np.zeros(len(roots), dtype=bool)
        S = len(nodes) * N
        first = np.full(len(roots), S, dtype=np.int64)
        exprs = [(r, rule.expression(a, emb.name)) for r, a in enumerate(nodes)]
        exprs = [(r, t) for r, t in exprs if t is not None]
        _first_slots(first, roots, cls, [r for r, _t in exprs], N)
        texpr = dict(exprs)

        def value_at(slot: int, texpr: dict = texpr, emb: Embedding = emb) -> Any:
            r, m = divmod(int(slot), N)
            asg = {b: int(D[b][m]) for b in L_nodes}
            try:
                return evaluate_expression(
                    texpr[r], assignment=asg, view=M, algebra=rule.algebra, params=params
                )
            except EvaluationError as exc:  # say which rule and node (issue 20 item 4)
                raise EvaluationError(
                    f"{rule.name!r}: the {emb.name} value of node {nodes[r]} at hook dart "
                    f"{int(D[rule.hooks[0]][m])}: {exc.message}",
                    exc.violations,
                ) from None

        expressed = np.flatnonzero(first < S)
        fast = None
        if len(expressed) and not verify and C.consistent:
            fast = _vectorised(
                C, M, D, N, emb, cls, roots, first, expressed, texpr, params, L_nodes, vectorise
            )
        if fast is not None:
            _refuse_non_values(C, D, N, emb, fast, first, expressed)
            out[emb.name] = (cls, roots, fast)
            continue
        for k in expressed.tolist():
            values[k] = value_at(int(first[k]))
            have[k] = True
        _refuse_non_values(C, D, N, emb, values, first, expressed)
        if verify or not C.consistent:
            for r, _t in exprs:
                ks = np.searchsorted(roots, cls[r * N : (r + 1) * N])
                for m in range(N):
                    k = int(ks[m])
                    v = value_at(r * N + m)
                    if v != values[k]:
                        raise EmbeddingError(
                            f"{rule.name!r}: the {emb.name}-orbit of the result containing the "
                            f"copy of dart {int(D[rule.hooks[0]][m])} in {nodes[r]} gets two "
                            f"values, {values[k]!r} and {v!r}: the rule is not "
                            "embedding-consistent here",
                            [
                                Violation(
                                    "orbit rule consistency",
                                    f"two values {values[k]!r} and {v!r}",
                                    (),
                                    clause="dynamic",
                                )
                            ],
                        )
        # inherit: first preserved slot of each class without a value
        if not have.any():
            raw = _inherit_raw(C, M, D, N, cls, roots, emb)
            if raw is not None:
                out[emb.name] = (cls, roots, raw)
                continue
        missing = np.flatnonzero(~have).tolist()
        if missing:
            col = M.lowlevel().column(emb.name)
            pres = [r for r, a in enumerate(nodes) if a in rule.left]
            need = set(missing)
            for r in pres:
                if not need:
                    break
                a = nodes[r]
                ks_r = np.searchsorted(roots, cls[r * N : (r + 1) * N]).tolist()
                for m in range(N):
                    k = ks_r[m]
                    if k in need:
                        d = int(D[a][m])
                        values[k] = col.get(d) if col.mask[d] else None
                        have[k] = True
                        need.discard(k)
            if need:
                k = min(need)
                raise EmbeddingError(
                    f"{rule.name!r}: an {emb.name}-orbit of new darts gets no value (no expression "
                    "and no preserved dart in it); give the rule an expression for it",
                    [
                        Violation(
                            "orbit rule consistency",
                            f"{emb.name} orbit without value",
                            (),
                            clause="E4 missing expression",
                        )
                    ],
                )
        out[emb.name] = (cls, roots, values)
    return out


def _inherit_raw(
    C: Compiled,
    M: GMap,
    D: Mapping[str, np.ndarray],
    N: int,
    cls: np.ndarray,
    roots: np.ndarray,
    emb: Embedding,
) -> np.ndarray | None:
    """For an embedding without expressions on a numeric column: every class's value
    is the stored row of its first preserved dart (no decoding), or ``None``."""
    col = M.lowlevel().column(emb.name)
    if col.codec is None:
        return None
    rule = C.rule
    nodes = C.R_nodes
    S = len(nodes) * N
    pres = np.full(len(roots), S, dtype=np.int64)
    _first_slots(pres, roots, cls, [r for r, a in enumerate(nodes) if a in rule.left], N)
    if (pres >= S).any():
        return None
    ds = np.empty(len(pres), dtype=np.int64)
    nr = pres // N
    for r in np.unique(nr).tolist():
        sel = nr == r
        ds[sel] = D[nodes[r]][pres[sel] % N]
    if not col.mask[ds].all():
        return None
    return col.data[:, ds].T.copy()


def _refuse_non_values(
    C: Compiled,
    D: Mapping[str, np.ndarray],
    N: int,
    emb: Embedding,
    values: np.ndarray | list[Any],
    first: np.ndarray,
    expressed: np.ndarray,
) -> None:
    """Raise an :class:`~gmaprewrite.errors.EvaluationError` (naming the rule, the node,
    its expression and the hook dart) when an expression's value is no value of its
    sort: NaN / ±inf, or ill-typed (issue 20 item 4); before any write."""
    if current_limits().allow_nonfinite and isinstance(values, np.ndarray):
        return
    bad_k = None
    why = ""
    if isinstance(values, np.ndarray):
        rows = values[expressed]
        bad = ~np.isfinite(rows).all(axis=1)
        if bad.any():
            bad_k = int(expressed[np.flatnonzero(bad)[0]])
            why = "it is not finite"
            shown = repr(values[bad_k].tolist())
    else:
        for k in expressed.tolist():
            p = sort_problem(emb.sort, values[k])
            if p:
                bad_k, why, shown = k, p, repr(values[k])
                break
    if bad_k is None:
        return
    rule = C.rule
    r, m = divmod(int(first[bad_k]), N)
    node = C.R_nodes[r]
    term = rule.expression(node, emb.name)
    dart = int(D[rule.hooks[0]][m])
    raise EvaluationError(
        f"{rule.name!r}: the {emb.name} value of node {node} at hook dart {dart}, {term} = "
        f"{shown}, is not a {emb.sort} value ({why}); nothing was changed "
        "(gmaprewrite.limits.limits(allow_nonfinite=True) allows NaN and ±inf)",
        [Violation("value sort", f"{term} = {shown}", (node,), clause=emb.name)],
    )


def _vectorised(
    C: Compiled,
    M: GMap,
    D: dict[str, np.ndarray],
    N: int,
    emb: Embedding,
    cls: np.ndarray,
    roots: np.ndarray,
    first: np.ndarray,
    expressed: np.ndarray,
    texpr: Mapping[int, Any],
    params: Mapping[str, Any],
    L_nodes: Sequence[str],
    vectorise: bool | str,
) -> np.ndarray | None:
    """Every class value at once (numpy), or ``None`` to evaluate class by class."""
    n_classes = len(roots)
    if vectorise is False:
        return None
    if vectorise == "auto" and (n_classes < 32 or n_classes * 1000 < M.high_water):
        from .terms import Gather as _G

        global_reads = any(
            isinstance(x, (Collect, _G)) for t in texpr.values() for x in t.subterms()
        )
        if global_reads:
            return None
    col = M.lowlevel().column(emb.name)
    if col.codec is None or not col.codec.name.endswith("/float"):
        return None
    rule = C.rule
    # the numpy versions are those of the stock functions: a rule algebra that
    # implements one of them otherwise is evaluated per class
    names = {x.name for t in texpr.values() for x in t.subterms() if isinstance(x, App) and x.args}
    if not all(uses_stock(rule.algebra, n) for n in names):
        return None
    width = col.codec.width
    out = np.empty((n_classes, width), dtype=np.float64)
    done = np.zeros(n_classes, dtype=bool)
    slots = first[expressed]
    node_of = slots // N
    m_of = slots % N
    try:
        for r in np.unique(node_of).tolist():
            sel = node_of == r
            ks = expressed[sel]
            ms = m_of[sel]
            env = {b: D[b][ms] for b in L_nodes}
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                vals = compile_expression(texpr[r])(M, rule.algebra, params, env)
            if vals.shape != (len(ks), width):
                return None
            out[ks] = vals
            done[ks] = True
    except Unsupported:
        return None
    missing = np.flatnonzero(~done)
    if len(missing):
        # classes without an expression: the old value of their first preserved slot
        nodes = C.R_nodes
        S = len(nodes) * N
        pres = np.full(n_classes, S, dtype=np.int64)
        _first_slots(pres, roots, cls, [r for r, a in enumerate(nodes) if a in rule.left], N)
        need = pres[missing]
        if (need >= S).any():
            return None
        ds = np.empty(len(need), dtype=np.int64)
        for r in np.unique(need // N).tolist():
            sel = need // N == r
            ds[sel] = D[nodes[r]][need[sel] % N]
        if not col.mask[ds].all():
            return None
        out[missing] = col.data[:, ds].T
    return out


def _core(
    C: Compiled,
    M: GMap,
    X: np.ndarray,
    steps: list[np.ndarray],
    D: dict[str, np.ndarray],
    n_inst: int,
    params: Mapping[str, Any] | None,
    verify: bool,
    vectorise: bool | str = "auto",
    sizes: Sequence[int] | None = None,
) -> OrbitApplication:
    rule = C.rule
    N = len(X)
    D = _match(C, M, X, steps, D)
    embs = M.embeddings
    missing_params = sorted(set(rule.params) - set(params or {}))
    if missing_params:
        raise GmapRewriteError(
            f"rule {rule.name!r} needs the parameter(s) {', '.join('$' + p for p in missing_params)}"
        )
    vals = _evaluate(C, M, D, N, steps, embs, dict(params or {}), verify, vectorise)
    # the writes: a vectorised plan for the engine's numpy executor (engine.arrays)
    nodes = C.R_nodes
    layers = []
    for emb in embs:
        cls, roots, values = vals[emb.name]
        k_of = np.searchsorted(roots, cls)
        # only orbits given a new value are spread: an orbit keeping its old value
        # (no expression, no merge: E4) already holds it outside the rule
        expressed = np.zeros(len(roots), dtype=bool)
        for r, a in enumerate(nodes):
            if rule.expression(a, emb.name) is not None:
                expressed[k_of[r * N : (r + 1) * N]] = True
        e = frozenset(emb.orbit.dims)
        open_nodes = tuple(a for a in nodes if a in rule.left and rule.open_dims(a) & e)
        layers.append(ArrayEmbedding(emb, cls, roots, values, expressed, open_nodes))
    plan = ArrayPlan(
        rule.name,
        N,
        tuple(nodes),
        D,
        tuple(a for a in rule.left if a in rule.right),
        tuple(a for a in rule.right if a not in rule.left),
        tuple(rule.deleted),
        tuple((a, x, steps[p]) for a, p, x in C.R_letters),
        tuple(C.R_arcs),
        tuple(layers),
        None if sizes is None else tuple(sizes),
    )
    done = execute(M, plan)
    return OrbitApplication(rule, done.darts, done.added, done.deleted, n_inst, done.touched)


# -- public API ---------------------------------------------------------------------------------
def _prepare(rule: OrbitRule, M: GMap, unsafe: bool) -> Compiled:
    """The compiled rule for the map's embeddings, cached on the rule object (the
    rule-level checks run once per rule and embeddings)."""
    state = M.lowlevel().state
    hit = state.get(id(rule))
    if hit is not None and hit[0] is rule and hit[1] == LAYOUT[0]:
        C = hit[2]  # this map's embeddings have not changed since (LAYOUT would have moved)
    else:
        check_dimension(rule.name, rule.dimension, M.n, kind="orbit rule")
        embs = M.embeddings
        cache = rule._engine
        C = cache.get(embs)
        if C is None:
            if len(cache) >= 16:
                cache.clear()
            C = cache[embs] = compile_rule(for_map(rule, embs))
        state[id(rule)] = (rule, LAYOUT[0], C)
    if C.violations and not unsafe:
        raise UnsafeOrbitRuleError(
            f"orbit rule {rule.name!r} breaks the conditions of Theorem 1 for orbit variables; "
            "the engine refuses it (pass unsafe=True to try anyway, or use the literal "
            "unfolding to see what happens)",
            C.violations,
        )
    return C


def apply(
    rule: OrbitRule,
    M: GMap,
    hooks: Mapping[str, int] | Sequence[int] | int,
    params: Mapping[str, Any] | None = None,
    *,
    verify: bool = False,
    unsafe: bool = False,
    vectorise: bool | str = "auto",
) -> OrbitApplication:
    """Apply *rule* in place at the hook darts (one orbit per hook).

    *verify* evaluates every expression at every dart and checks one value per orbit;
    *unsafe* applies a rule that breaks the conditions; *vectorise* (``"auto"``, True,
    False) chooses numpy evaluation of the expressions (:mod:`.vector`) — "auto" when
    there are many orbits to value and the columns are float columns.

    A match of at most :data:`.plans.LIMIT` slots (hook-orbit darts × nodes) is applied
    through its shape plan by the engine (:func:`.plans.apply_planned`; float columns
    are computed by the engine's float kernels, the algebra's floats exactly, whatever
    *vectorise*); the numpy path below decides everything else.
    """
    C = _prepare(rule, M, unsafe)
    names = C.rule.hooks
    if type(hooks) is list and len(hooks) == len(names):
        hs = dict(zip(names, hooks))
    elif type(hooks) is int and len(names) == 1:
        hs = {names[0]: hooks}
    else:
        hs = hooks_of(C.rule, hooks)
    require_preconditions(rule, M, hs)  # before any write (pre-conditions)
    if not verify:
        done = apply_planned(C, M, hs, params)
        if done is not None:
            return done
    X, steps, D, _sizes = _instances(C, M, [hs])
    return _core(C, M, X, steps, D, 1, params, verify, vectorise)


def apply_batch(
    rule: OrbitRule,
    M: GMap,
    hook_sets: Iterable[Mapping[str, int] | Sequence[int] | int],
    params: Mapping[str, Any] | None = None,
    *,
    verify: bool = False,
    unsafe: bool = False,
    vectorise: bool | str = "auto",
) -> OrbitApplication:
    """Apply *rule* at several pairwise disjoint matches at once (every match and value
    read on the map before the change).

    The engine's batch executor runs it on the plans of the matches' hook-orbit shapes
    (:func:`.plans.apply_batch_planned`); what it does not decide, the numpy pass below
    (``OrbitApplication.path`` says which).  Both number the created darts by the
    engine's one rule (:func:`gmaprewrite.engine.arrays.created_slots`: one block, match
    after match in hook order, each match's as its single application numbers them on a
    map without free slots), so that both give the same map bit for bit."""
    C = _prepare(rule, M, unsafe)
    hs = C.rule.hooks
    arr = None
    if isinstance(hook_sets, np.ndarray):
        arr = hook_sets.astype(np.int64).reshape(len(hook_sets), -1)
    else:
        hook_sets = list(hook_sets)
        try:  # darts, or one sequence of darts per match (integers, bools included)
            got = np.asarray(hook_sets) if hook_sets else None
        except ValueError:  # ragged
            got = None
        if got is not None and got.dtype.kind in "iub" and got.ndim in (1, 2):
            arr = got.astype(np.int64).reshape(len(hook_sets), -1)
    if arr is not None:
        if arr.shape[1] != len(hs):
            raise MatchError(
                f"{rule.name!r} has {len(hs)} hook(s); {arr.shape[1]} dart(s) given per match"
            )
        sets = {h: arr[:, j] for j, h in enumerate(hs)}
    else:
        dicts = [hooks_of(C.rule, h) for h in hook_sets]
        sets = {h: np.array([d[h] for d in dicts], dtype=np.int64) for h in hs}
    if not len(sets[hs[0]]):
        return OrbitApplication(C.rule, {}, np.zeros(0, np.int64), np.zeros(0, np.int64), 0)
    require_preconditions(rule, M, sets)  # before any write (pre-conditions)
    if not verify:
        done = apply_batch_planned(C, M, sets, params, lambda rows: _shape_labels(C, M, rows))
        if done is not None:
            return done
    X, steps, D, sizes = _aligned(C, M, sets)
    return _core(C, M, X, steps, D, len(sizes), params, verify, vectorise, sizes)


def apply_everywhere(
    rule: OrbitRule,
    M: GMap,
    params: Mapping[str, Any] | None = None,
    *,
    verify: bool = False,
    unsafe: bool = False,
    vectorise: bool | str = "auto",
) -> OrbitApplication:
    """Apply a single-hook rule at every orbit of its orbit type at once (every face for
    ⟨0 1⟩, every edge for ⟨0 2⟩, the whole map for ⟨0 … n⟩).

    The engine's batch executor runs it on the plans of the orbits' shapes, hooked at
    the smallest dart of each orbit (:func:`.plans.apply_batch_planned`); what it does
    not decide, the numpy pass below (``OrbitApplication.path`` says which)."""
    C = _prepare(rule, M, unsafe)
    if len(C.rule.hooks) != 1:
        raise MatchError(f"{rule.name!r} has {len(C.rule.hooks)} hooks; apply_everywhere needs one")
    require_preconditions(rule, M, None)  # before any write (pre-conditions)
    if not verify:
        done = apply_batch_planned(C, M, None, params, lambda rows: _shape_labels(C, M, rows))
        if done is not None:
            return done
    X, steps, D, sizes = _whole(C, M, None)
    return _core(C, M, X, steps, D, len(sizes), params, verify, vectorise, sizes)

"""One application on a small matched orbit, in plain Python (the engine's local path).

:func:`~gmaprewrite.orbitrules.engine.apply` at one match costs, on the numpy path, a few
hundred numpy calls on arrays of a handful of darts: their fixed cost, not the work,
dominates.  This module does the same application with Python ints and lists, on the
memoryviews of the store's α rows and float columns, and caches everything that depends
only on the rule and on the *shape* of the hook orbit:

- per rule (and the map's embeddings; :class:`Plan`, built once from the engine's
  :class:`~gmaprewrite.orbitrules.engine.Compiled`, which holds the rule-level checks):
  the L checks that the traversal does not already imply, the R relinks that do change
  something (a letter or arc of a preserved node that L already has, alone in its
  dimension at the node, is the map's link already), the open nodes per embedding, the
  expressions compiled for float rows;
- per hook-orbit shape (the breadth-first step table of the hook orbit, a canonical form
  of the rooted orbit, :class:`_Shape`): the traversal of the other hooks, the L check
  tables, the relinks as slot pairs, and per embedding the classes of the unfolded R
  with the slot that values each (first expressed slot, else first preserved slot).
  The last shape of a rule is *replayed* from the hook and checked (every step of its
  table, the darts distinct) before a traversal is tried.

Per application the work is proportional to the matched orbits and to the result orbits
that leave the rule (which get the new values): the traversal, the checks of the match
(hook orbits isomorphic, L letters and arcs, injectivity) every time, one evaluation per
class, the relinks, a walk of every open expressed orbit of the result with its clash
check (Lemma 2), the label writes.  Semantics are those of the numpy path (the module
docstring of :mod:`.engine`), property-tested against it and the literal unfolding.

Values: ``vectorise=False`` or ``verify=True`` evaluate each class's expression with the
rule's algebra (:func:`~gmaprewrite.orbitrules.terms.evaluate_expression`), as the
literal application does.  Otherwise, on float columns, an expression built from labels,
collects under ``bary``, constants, parameters and functions whose implementation in the
rule's algebra has a rows kernel (:meth:`~gmaprewrite.data.algebra.Algebra.rows_kernel`:
the float specialisation defined beside the implementation, the same float operations in
the same order, property-tested equal to it; the stock ``+ - * / vec center mix bary``
… of :data:`~gmaprewrite.orbitrules.algebra.MODELLER_ALGEBRA` have one, a user's
function has none) is computed on the stored floats by those kernels (subterms without
map reads are evaluated by the algebra and converted as Python's mixed arithmetic
converts them; collects are rows in the multiset's canonical order): the same floats as
the algebra.  Anything else (a user's function, a gather, an unlabelled read, a
non-finite result) falls back to the
algebra for that embedding.

Transactional: everything that can fail on the match, the values or a missing value
(E4) fails before the map changes; then the relinks (their old α entries logged), then
every walk — a clash undoes the relinks and deletes the created darts —, then the labels:
objects (logged; a column that a value without an exact row converts is restored from a
snapshot), then rows, which cannot fail.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

import numpy as np

from ..data.terms import App, Const, Term
from ..errors import EmbeddingError, EvaluationError, GmapRewriteError, MatchError, Violation
from ..gmap.classes import class_values
from ..gmap.codecs import sort_problem
from ..gmap.store import GMap
from ..gmap.transaction import Journal
from ..schemes.terms import Collect, LabelOf
from .algebra import uses_stock
from .terms import dart_path, evaluate_expression

__all__ = ["LIMIT", "Plan", "apply_local", "plan_for", "uses_stock"]

#: The local path is taken when (number of darts of the hook orbit) × (number of nodes
#: of the larger side) is at most this; larger matches go to the numpy path.
LIMIT = 1024

_SHAPES_PER_RULE = 256

#: From this many classes to value (the numpy path's "auto" threshold), an embedding
#: without row evaluation sends the application to the numpy path.
_VECTOR_CLASSES = 32


class _Unsupported(Exception):
    """No row evaluation for this expression or these values (use the algebra)."""


# -- rule-level plan ------------------------------------------------------------------------------
class _EmbRule:
    """Per (rule, embedding name, embedding orbit): expressions and open nodes."""

    __slots__ = ("dims", "exprs", "open_dims", "open_nodes", "raw", "raw_ok")

    def __init__(self, P: Plan, name: str, dims: frozenset[int]) -> None:
        rule = P.rule
        self.dims = tuple(sorted(dims))
        self.exprs: dict[int, Term] = {}
        for r, a in enumerate(P.R_nodes):
            t = rule.expression(a, name)
            if t is not None:
                self.exprs[r] = t
        self.open_dims = {
            r: tuple(sorted(rule.open_dims(P.R_nodes[r]) & dims)) for r in P.preserved_r
        }
        self.open_nodes = [r for r in P.preserved_r if self.open_dims[r]]
        self.raw: dict[int, Callable[[_Ctx, int], Any] | None] = {
            r: _compile_raw(t, rule.algebra, P.hooks, P.orbit) for r, t in self.exprs.items()
        }
        self.raw_ok = all(f is not None for f in self.raw.values())


class Plan:
    """What one local application of a compiled rule needs that does not depend on the
    map (built once per compiled rule, :func:`plan_for`)."""

    def __init__(self, C: Any) -> None:
        rule = C.rule
        self.rule = rule
        self.orbit: tuple[int, ...] = tuple(rule.orbit)
        self.hooks: tuple[str, ...] = tuple(rule.hooks)
        self.first = rule.hooks[0]
        self.L_nodes = list(rule.left)
        self.R_nodes = list(C.R_nodes)
        self.idx = {a: r for r, a in enumerate(self.R_nodes)}
        self.preserved_r = [r for r, a in enumerate(self.R_nodes) if a in rule.left]
        self.added = [a for a in self.R_nodes if a not in rule.left]
        self.deleted = list(rule.deleted)
        self.L_order = tuple(C.L_order)
        hooks = set(rule.hooks)
        # a hook's letter equal to the orbit's dimension at its position holds by the
        # traversal (first hook) or by the isomorphism check (other hooks)
        self.L_checks = [
            (a, p, x) for a, p, x in C.L_letters if not (a in hooks and x == self.orbit[p])
        ]
        self.L_arcs = tuple(C.L_arcs)
        L_letters = set(C.L_letters)
        L_arcs = {(frozenset((a, b)), i) for a, b, i in C.L_arcs}

        def alone(a: str, i: int) -> bool:
            return rule.dims("R", a).count(i) == 1

        # R relinks that change something; a letter or arc that L has (checked by the
        # match), alone in its dimension at its nodes, is the map's link already
        self.R_letters = tuple(C.R_letters)
        self.R_arcs = tuple(C.R_arcs)
        self.letter_ops = [
            (a, p, x)
            for a, p, x in C.R_letters
            if not (a in rule.left and (a, p, x) in L_letters and alone(a, x))
        ]
        # (created darts are loops in every dimension: a loop on an added node, alone
        # in its dimension there, is there already)
        self.arc_ops = [
            (a, b, i)
            for a, b, i in C.R_arcs
            if not (
                a in rule.left
                and b in rule.left
                and (frozenset((a, b)), i) in L_arcs
                and alone(a, i)
                and alone(b, i)
            )
            and not (a == b and a not in rule.left and alone(a, i))
        ]
        self.params = sorted(rule.params)
        self.consistent = bool(C.consistent)
        # without violations the relinks are what the classes assume (one arc per
        # dimension at every dart): the spread can skip the rule's own links
        self.safe = not C.violations
        self.width = max(len(self.R_nodes), len(self.L_nodes), 1)
        self.shapes: dict[tuple[tuple[int, ...], ...], _Shape] = {}
        self.last: _Shape | None = None  # the shape of the last application
        self.embs: dict[tuple[str, frozenset[int]], _EmbRule] = {}

    def emb(self, name: str, dims: frozenset[int]) -> _EmbRule:
        key = (name, dims)
        e = self.embs.get(key)
        if e is None:
            e = self.embs[key] = _EmbRule(self, name, dims)
        return e


def plan_for(C: Any) -> Plan:
    """The local plan of a compiled rule (cached on it)."""
    P = C.cache.get("local")
    if P is None:
        P = C.cache["local"] = Plan(C)
    return P


# -- shape-level plan ------------------------------------------------------------------------------
class _EmbShape:
    """The classes of one embedding in the unfolded R, for one hook-orbit shape."""

    __slots__ = (
        "classes",
        "eval_at",
        "eval_rm",
        "exits",
        "expressed",
        "kept",
        "made",
        "open_slots",
        "pres_at",
        "slot_k",
        "uses",
        "values",
        "walk_fns",
        "walk_sig",
        "walks",
    )

    def __init__(self, P: Plan, S: _Shape, E: _EmbRule, dims: frozenset[int]) -> None:
        N = S.N
        steps = S.steps
        nS = len(P.R_nodes) * N
        up = list(range(nS))

        def find(x: int) -> int:
            while up[x] != x:
                up[x] = up[up[x]]
                x = up[x]
            return x

        def union(a: int, b: int) -> None:
            ra, rb = find(a), find(b)
            if ra < rb:
                up[rb] = ra
            elif rb < ra:
                up[ra] = rb

        for a, p, x in P.R_letters:
            if x in dims:
                base = P.idx[a] * N
                st = steps[p]
                for m in range(N):
                    union(base + m, base + st[m])
        for a, b, i in P.R_arcs:
            if i in dims and a != b:
                ba, bb = P.idx[a] * N, P.idx[b] * N
                for m in range(N):
                    union(ba + m, bb + m)
        k_of_root: dict[int, int] = {}
        slot_k = [0] * nS
        classes: list[list[int]] = []
        for s in range(nS):
            r = find(s)
            k = k_of_root.get(r)
            if k is None:
                k = k_of_root[r] = len(classes)
                classes.append([])
            classes[k].append(s)
            slot_k[s] = k
        self.classes = classes
        self.slot_k = slot_k
        exprs = E.exprs
        pres = set(P.preserved_r)
        self.eval_at = [next((s for s in c if s // N in exprs), -1) for c in classes]
        self.pres_at = [next((s for s in c if s // N in pres), -1) for c in classes]
        self.expressed = [k for k, s in enumerate(self.eval_at) if s >= 0]
        # the classes without an expression: (class, node, position) of their first
        # preserved slot (node None: there is none, E4)
        self.kept: list[tuple[int, str | None, int]] = [
            (k, P.R_nodes[sp // N], sp % N) if sp >= 0 else (k, None, 0)
            for k, (s, sp) in enumerate(zip(self.eval_at, self.pres_at))
            if s < 0
        ]
        self.eval_rm = [(k, *divmod(self.eval_at[k], N)) for k in self.expressed]
        opened = set(E.open_nodes)
        self.open_slots = [[s for s in c if s // N in opened] for c in classes]
        # per class: (slot, dimension) of the steps that may leave the rule
        self.exits = [[(s, i) for s in os for i in E.open_dims[s // N]] for os in self.open_slots]
        # the replayed walks (:func:`_walk_safe`)
        self.walks: list[Callable[..., Any]] = []
        self.walk_fns: dict[str, Callable[..., Any]] = {}
        self.walk_sig: Any = None
        self.made = 0
        # the generated row evaluation (_values_source), from the second evaluation
        self.values: tuple[int, Callable[..., Any]] | None = None  # (width, function)
        self.uses = 0


class _Shape:
    """Per hook-orbit shape: traversal, check tables, relinks, embedding classes."""

    __slots__ = (
        "N",
        "_groups",
        "by_name",
        "checks",
        "embs",
        "fast",
        "links",
        "orbit",
        "parent",
        "steps",
        "undo_slots",
        "uses",
    )

    def __init__(self, P: Plan, steps: tuple[tuple[int, ...], ...]) -> None:
        k = len(P.orbit)
        N = len(steps[0]) if k else 1
        self.N = N
        self.steps = steps
        parent: list[tuple[int, int]] = [(0, 0)] * N
        seen = [False] * N
        seen[0] = True
        for m in range(N):
            for p in range(k):
                j = steps[p][m]
                if not seen[j]:
                    seen[j] = True
                    parent[j] = (m, p)
        self.parent = parent[1:]
        self.checks = [(a, p, x, steps[p]) for a, p, x in P.L_checks]
        invol = [all(st[st[m]] == m for m in range(N)) for st in steps]
        links: list[tuple[int, list[int], list[int]]] = []
        for a, p, x in P.letter_ops:
            base = P.idx[a] * N
            st = steps[p]
            ms = [m for m in range(N) if m <= st[m]] if invol[p] else list(range(N))
            links.append((x, [base + m for m in ms], [base + st[m] for m in ms]))
        for a, b, i in P.arc_ops:
            ba, bb = P.idx[a] * N, P.idx[b] * N
            ss = [ba + m for m in range(N)]
            links.append((i, ss, ss if a == b else [bb + m for m in range(N)]))
        self.links = links
        # the α entries of preserved darts the relinks write, per dimension (the undo)
        pres = set(P.preserved_r)
        by_dim: dict[int, dict[int, None]] = {}
        for i, ss, ts in links:
            got = by_dim.setdefault(i, {})
            for s in (*ss, *ts):
                if s // N in pres:
                    got[s] = None
        self.undo_slots = [(i, list(got)) for i, got in by_dim.items() if got]
        self.embs: dict[tuple[str, frozenset[int]], _EmbShape] = {}
        self.by_name: dict[str, tuple[Any, _EmbRule, _EmbShape]] = {}
        self.orbit = P.orbit
        self._groups: dict[Any, list[list[int]]] = {}
        self.uses = 0  # applications with this shape as the last one
        self.fast: Callable[..., Any] | None = None  # the generated match (_match_source)

    def groups(self, e: Any) -> list[list[int]]:
        """The positions of the hook orbit grouped by ⟨orbit ∩ e⟩-classes, in the order
        of their first position."""
        g = self._groups.get(e)
        if g is None:
            N = self.N
            up = list(range(N))

            def find(x: int) -> int:
                while up[x] != x:
                    up[x] = up[up[x]]
                    x = up[x]
                return x

            for p, i in enumerate(self.orbit):
                if i in e:
                    for m, j in enumerate(self.steps[p]):
                        a, b = find(m), find(j)
                        if a != b:
                            up[max(a, b)] = min(a, b)
            by: dict[int, list[int]] = {}
            for m in range(N):
                by.setdefault(find(m), []).append(m)
            g = self._groups[e] = list(by.values())
        return g

    def emb(self, P: Plan, name: str, dims: frozenset[int]) -> _EmbShape:
        key = (name, dims)
        e = self.embs.get(key)
        if e is None:
            e = self.embs[key] = _EmbShape(P, self, P.emb(name, dims), dims)
        return e


# -- columns as memoryviews -------------------------------------------------------------------------
_VIEWS: dict[int, tuple[Any, Any, list[memoryview], memoryview, Any]] = {}


def _views(col: Any) -> tuple[list[memoryview], memoryview, Callable[[int], tuple[float, ...]]]:
    """Memoryviews of a float column's rows and mask, and a reader of one dart's row
    (cached while the arrays live)."""
    hit = _VIEWS.get(id(col))
    if hit is not None and hit[0] is col.data and hit[1] is col.mask:
        return hit[2], hit[3], hit[4]
    if len(_VIEWS) >= 16:
        _VIEWS.clear()
    data, mask = col.data, col.mask
    mvs = [memoryview(data[j]) for j in range(data.shape[0])]
    mk = memoryview(mask)
    rd = _reader(mvs)
    _VIEWS[id(col)] = (data, mask, mvs, mk, rd)
    return mvs, mk, rd


def _reader(mvs: list[memoryview]) -> Callable[[int], tuple[float, ...]]:
    if len(mvs) == 3:
        m0, m1, m2 = mvs
        return lambda d: (m0[d], m1[d], m2[d])
    if len(mvs) == 2:
        m0, m1 = mvs
        return lambda d: (m0[d], m1[d])
    return lambda d: tuple([mv[d] for mv in mvs])


# -- row evaluation of expressions ---------------------------------------------------------------------
class _Cols(dict):
    """name → (row memoryviews, mask memoryview, scalar sort?) of the map's float columns."""

    def __init__(self, M: GMap) -> None:
        super().__init__()
        self.M = M

    def __missing__(self, name: str) -> tuple[Any, memoryview, bool]:
        col = self.M.lowlevel().columns.get(name)
        if col is None or col.codec is None or not col.codec.name.endswith("/float"):
            raise _Unsupported
        mvs, mk, rd = _views(col)
        scalar = col.codec.sort == "real"
        if scalar:
            m0 = mvs[0]
            rd = m0.__getitem__
        c = self[name] = (rd, mk, scalar)
        return c


class _Ctx:
    __slots__ = ("D", "M", "S", "algebra", "cols", "memo", "params", "rows")

    def __init__(
        self,
        M: GMap,
        D: Mapping[str, list[int]],
        params: Mapping[str, Any],
        algebra: Any,
        S: _Shape,
    ) -> None:
        self.M = M
        self.S = S
        self.D = D
        self.rows = M.lowlevel().rows
        self.params = params
        self.algebra = algebra
        self.cols = _Cols(M)
        self.memo: dict[Any, dict[int, Any]] = {}  # collect values per orbit, per dart


class _MS(list):
    """A multiset of float rows, sorted (the canonical order of :class:`Multiset`)."""


def _as_floats(v: Any) -> Any:
    """An exact value (number, point, vector, colour) in floats, as Python's mixed
    arithmetic with a float converts it."""
    if isinstance(v, (int, float, Fraction)) and not isinstance(v, bool):
        return float(v)
    coords = getattr(v, "coords", None)
    if isinstance(coords, tuple):
        return tuple([float(c) for c in coords])
    if all(hasattr(v, c) for c in ("r", "g", "b")):
        return (float(v.r), float(v.g), float(v.b))
    raise _Unsupported


def _exact(t: Term, algebra: Any, params: Mapping[str, Any]) -> Any:
    """A subterm without map reads, evaluated by the algebra."""
    from ..schemes.terms import Param

    if isinstance(t, Const):
        return t.value
    if isinstance(t, Param):
        if t.name not in params:
            raise _Unsupported
        return params[t.name]
    if isinstance(t, App):
        return algebra.apply(t.name, tuple(_exact(a, algebra, params) for a in t.args))
    raise _Unsupported


def _dart_fn(root: str, path: tuple[int, ...]) -> Callable[[_Ctx, int], int]:
    def go(ctx: _Ctx, m: int) -> int:
        d = ctx.D[root][m]
        rows = ctx.rows
        for i in path:
            if d < 0:
                raise _Unsupported
            d = rows[i][d]
        return d

    return go


def _compile_raw(
    t: Term, algebra: Any, hooks: tuple[str, ...] = (), orbit: tuple[int, ...] = ()
) -> Callable[[_Ctx, int], Any] | None:
    """*t* as a function ``(ctx, m) -> value in floats`` (a tuple of floats or a float)
    when its value is computed from float rows (the value the algebra gives, in the
    same float operations), else ``None``.  Subterms without map reads are evaluated
    by the algebra and converted."""
    fn, is_float = _fast(t, algebra, hooks, frozenset(orbit))
    return fn if is_float else None


def _fast(
    t: Term, algebra: Any, hooks: Any = (), orbit: frozenset[int] = frozenset()
) -> tuple[Any, bool]:
    """(function, float-typed?); a function of ``None`` means no row evaluation."""
    from ..schemes.terms import Param

    if isinstance(t, LabelOf):
        root, path = dart_path(t.node)
        name = t.embedding
        if not path:

            def label0(ctx: _Ctx, m: int) -> Any:
                d = ctx.D[root][m]
                rd, mk, _scalar = ctx.cols[name]
                if d < 0 or not mk[d]:
                    raise _Unsupported
                return rd(d)

            return label0, True
        dart = _dart_fn(root, path)

        def label(ctx: _Ctx, m: int) -> Any:
            d = dart(ctx, m)
            rd, mk, _scalar = ctx.cols[name]
            if d < 0 or not mk[d]:
                raise _Unsupported
            return rd(d)

        return label, True
    if isinstance(t, App) and t.name == "bary" and len(t.args) == 1:
        c = t.args[0]
        k_bary = algebra.rows_kernel("bary")
        if not isinstance(c, Collect) or k_bary is None:
            return None, True
        root, path = dart_path(c.node)
        dart = _dart_fn(root, path)
        name = c.embedding
        outer = tuple(sorted(c.orbit.dims))
        if not path and root in hooks and frozenset(outer) == orbit:
            # the collect of a hook's own orbit: its darts and their classes are known
            # from the traversal (the shape)

            def bary_hook(ctx: _Ctx, m: int) -> Any:
                rd, mk, scalar = ctx.cols[name]
                if scalar:
                    raise _Unsupported
                S = ctx.S
                groups = S.groups(ctx.M.lowlevel().column(name).emb.orbit.dims)
                return k_bary(_hook_collect(ctx.D[root], groups, rd, mk))

            return bary_hook, True

        key = (name, outer)

        def bary(ctx: _Ctx, m: int) -> Any:
            d = dart(ctx, m)
            memo = ctx.memo.get(key)
            if memo is None:
                memo = ctx.memo[key] = {}
            else:
                v = memo.get(d)
                if v is not None:
                    return v  # the same orbit was collected for another class
            rd, mk, scalar = ctx.cols[name]
            if d < 0 or scalar:
                raise _Unsupported
            ms, order = _raw_collect(ctx, d, outer, name, rd, mk)
            v = k_bary(ms)
            for x in order:
                memo[x] = v
            return v

        return bary, True
    if isinstance(t, (Const, Param)) or (isinstance(t, App) and not _reads(t)):
        if isinstance(t, Param) or any(isinstance(x, Param) for x in t.subterms()):
            return (lambda ctx, m: _exact(t, ctx.algebra, ctx.params)), False
        try:
            v = _exact(t, algebra, {})
        except Exception:
            return None, False
        return (lambda ctx, m: v), False
    if isinstance(t, App):
        g = algebra.rows_kernel(t.name)
        if g is None:
            return None, True
        parts = [_fast(a, algebra, hooks, orbit) for a in t.args]
        if any(f is None for f, _fl in parts):
            return None, True
        fs = [f if fl else _converted(f) for f, fl in parts]
        if len(fs) == 1:
            (f0,) = fs
            return (lambda ctx, m: g(f0(ctx, m))), True
        if len(fs) == 2:
            f0, f1 = fs
            return (lambda ctx, m: g(f0(ctx, m), f1(ctx, m))), True
        return (lambda ctx, m: g(*[f(ctx, m) for f in fs])), True
    return None, True  # gathers, collects elsewhere, node terms as values, variables


def _reads(t: Term) -> bool:
    from ..schemes.terms import NodeVar

    return any(isinstance(x, (LabelOf, Collect, NodeVar)) for x in t.subterms()) or any(
        type(x).__name__ == "Gather" for x in t.subterms()
    )


def _converted(f: Callable[[_Ctx, int], Any]) -> Callable[[_Ctx, int], Any]:
    return lambda ctx, m: _as_floats(f(ctx, m))


def _hook_collect(darts: list[int], groups: list[list[int]], rd: Any, mk: memoryview) -> _MS:
    """:func:`_raw_collect` of a hook orbit, whose classes are *groups* (positions)."""
    out = _MS()
    for g in groups:
        val = None
        for m in g:
            y = darts[m]
            if mk[y]:
                v = rd(y)
                if val is None:
                    val = v
                elif v != val:
                    raise _Unsupported
        if val is None:
            raise _Unsupported
        out.append(val)
    out.sort()
    return out


def _raise_unsupported(*_: Any) -> None:
    raise _Unsupported


def _raw_collect(
    ctx: _Ctx, d: int, outer: tuple[int, ...], name: str, rd: Any, mk: memoryview
) -> tuple[_MS, list[int]]:
    """``π⟨o′⟩(d)`` on float rows (:meth:`GMap.collect`), sorted, with the darts of the
    orbit; or :class:`_Unsupported`
    (an unlabelled class, two values in a class: the algebra path reports them)."""
    M = ctx.M
    rows = ctx.rows
    orows = [rows[i] for i in outer]
    e = M.lowlevel().column(name).emb.orbit.dims
    irows = [rows[i] for i in outer if i in e]
    order = [d]
    seen = {d}
    k = 0
    while k < len(order):
        x = order[k]
        k += 1
        for r in orows:
            y = r[x]
            if y not in seen:
                if y < 0:
                    raise _Unsupported
                seen.add(y)
                order.append(y)
    out = _MS()
    for _x, val in class_values(order, irows, mk, rd, _raise_unsupported):
        if val is None:
            raise _Unsupported
        out.append(val)
    out.sort()
    return out, order


_isfinite = math.isfinite


# -- the application -----------------------------------------------------------------------------------
def _clash(rule: Any, name: str, a: Any, b: Any, x: int, y: int) -> EmbeddingError:
    return EmbeddingError(
        f"{rule.name!r}: after the rewrite one {name}-orbit holds {a!r} and {b!r} — two parts "
        "of the rule meet outside it (the overlap of Lemma 2) or the rule merges orbits "
        "without an expression",
        [Violation("Lemma 2 non-overlap", "clash outside the rule", (int(x), int(y)), clause=name)],
    )


def _e4(rule: Any, name: str) -> EmbeddingError:
    return EmbeddingError(
        f"{rule.name!r}: an {name}-orbit of new darts gets no value (no expression "
        "and no preserved dart in it); give the rule an expression for it",
        [
            Violation(
                "orbit rule consistency",
                f"{name} orbit without value",
                (),
                clause="E4 missing expression",
            )
        ],
    )


def apply_local(
    P: Plan,
    M: GMap,
    hs: Mapping[str, int],
    params: Mapping[str, Any] | None,
    verify: bool,
    vectorise: bool | str,
) -> tuple[dict[str, list[int]], list[int], list[int], int] | None:
    """Apply at one match, or ``None`` when the hook orbit is too large (or has a
    missing link) for the local path.  Returns (darts per R node, created, deleted,
    number of darts outside the rule given a value)."""
    rule = P.rule
    V = M.lowlevel()
    size, alive = V.size, V.alive
    for h, d in hs.items():
        if not (type(d) is int and 0 <= d < size and alive[d]) and not M.is_dart(d):
            raise MatchError(f"hook {h} is given {d!r}, which is not a live dart")
    rows = M.lowlevel().rows
    rs = [rows[i] for i in P.orbit]
    # -- the hook orbit: breadth-first along the orbit's dimensions in word order ----------
    d0 = int(hs[P.first])
    cap = LIMIT // P.width
    if cap <= 0:
        return None
    S = P.last
    D: dict[str, list[int]] | None = None  # the match, when the generated one holds
    darts: list[int] | None = None
    if S is not None and cap >= S.N:
        # the last shape again: its generated match (from its second use), else replayed
        fast = S.fast
        if fast is None:
            S.uses += 1
            if S.uses == 2 and S.N * len(P.L_nodes) <= _MATCH_DARTS:
                fast = S.fast = _compiled(_match_source(P, S), "match", P.rule.name)
        if fast is not None:
            D = fast(rows, hs)
        darts = D[P.first] if D is not None else _replay(S, rs, d0)
    if darts is None:
        # the traversal itself (the shape differs from the last one's)
        darts = [d0]
        index = {d0: 0}
        steps: list[list[int]] = [[] for _ in rs]
        k = 0
        while k < len(darts):
            x = darts[k]
            for r, st in zip(rs, steps):
                y = r[x]
                j = index.get(y)
                if j is None:
                    if y < 0:
                        return None
                    j = len(darts)
                    if j >= cap:
                        return None
                    index[y] = j
                    darts.append(y)
                st.append(j)
            k += 1
        key = tuple(map(tuple, steps))
        S = P.shapes.get(key)
        if S is None:
            if len(P.shapes) >= _SHAPES_PER_RULE:
                P.shapes.clear()
            S = P.shapes[key] = _Shape(P, key)
        P.last = S
    N = S.N
    if D is None:
        D = _match(P, S, M, hs, rows, rs, darts)
    pv = params or {}
    if P.params:
        missing = [p for p in P.params if p not in pv]
        if missing:
            raise GmapRewriteError(
                f"rule {rule.name!r} needs the parameter(s) {', '.join('$' + p for p in missing)}"
            )
    # -- the values, read before any change -------------------------------------------------
    R_nodes = P.R_nodes
    todo = []
    ctx: _Ctx | None = None
    raw_allowed = vectorise is not False and not verify and P.consistent
    for name, col in V.columns.items():
        dims = col.emb.orbit.dims
        ent = S.by_name.get(name)
        if ent is None or ent[0] != dims:
            fd = frozenset(dims)
            E = P.emb(name, fd)
            ent = S.by_name[name] = (dims, E, S.emb(P, name, fd))
        _dims, E, ES = ent
        codec = col.codec
        vals: list[Any] = [None] * len(ES.classes)
        rows_mode = codec is not None  # values are the column's rows (else objects)
        if ES.expressed:
            done = False
            if raw_allowed and E.raw_ok and rows_mode and codec.name.endswith("/float"):
                if ctx is None:
                    ctx = _Ctx(M, D, pv, rule.algebra, S)
                raw = E.raw
                width = codec.width
                fv = ES.values
                if fv is None:
                    # from the second evaluation, straight-line code (_values_source)
                    ES.uses += 1
                    if ES.uses == 2 and 1 <= width <= 4:
                        got = _values_source(P, E, ES, width)
                        if got is not None:
                            src, ns = got
                            exec(compile(src, f"<local values {rule.name}>", "exec"), ns)
                            ES.values = (width, ns["values"])
                            fv = ES.values
                try:
                    if fv is not None and fv[0] == width:
                        fv[1](ctx, vals)
                    else:
                        for kk, r, m in ES.eval_rm:
                            v = raw[r](ctx, m)  # type: ignore[misc]
                            if type(v) is not tuple:
                                v = (v,)
                            if len(v) != width or not all(map(_isfinite, v)):
                                raise _Unsupported
                            vals[kk] = v
                    done = True
                except (_Unsupported, ArithmeticError, TypeError, ValueError, GmapRewriteError):
                    pass
            if not done:
                if (
                    raw_allowed
                    and not E.raw_ok
                    and len(ES.expressed) >= _VECTOR_CLASSES
                    and rows_mode
                    and codec.name.endswith("/float")
                ):
                    # many classes and no row evaluation (gathers): the numpy path
                    # evaluates them vectorised; nothing has changed yet
                    return None
                _algebra_values(P, M, D, N, E, ES, vals, pv, verify or not P.consistent, name)
                if rows_mode:
                    enc = [codec.try_encode(vals[kk]) for kk in ES.expressed]
                    if all(e is not None for e in enc):
                        for kk, e in zip(ES.expressed, enc):
                            vals[kk] = e
                    else:
                        rows_mode = False  # the column will turn to objects (col.set)
        # classes without an expression: the old value of their first preserved dart
        if ES.kept:
            if rows_mode:
                _mvs, mk, rd = _views(col)
            for kk, a, m in ES.kept:
                if a is None:
                    raise _e4(rule, name)
                d = D[a][m]
                if rows_mode:
                    vals[kk] = rd(d) if mk[d] else None
                else:
                    vals[kk] = col.get(d) if col.mask[d] else None
        todo.append((name, col, E, ES, vals, rows_mode))
    # -- the change: one store transaction (any exception restores the map and re-raises) --
    V = M.lowlevel()
    deleted: list[int] = []
    with M.transaction(rule.name) as tx:
        E = tx.entries
        DR: dict[str, list[int]] = {a: D[a] for a in R_nodes if a in D}
        added: list[int] = []
        if P.added:
            added = V.take_slots(N * len(P.added), E)
            for j, a in enumerate(P.added):
                DR[a] = added[j * N : (j + 1) * N]
            rows = V.rows
        flat: list[int] = []
        for a in R_nodes:
            flat += DR[a]
        for a in P.deleted:
            deleted += D[a]
        if deleted:
            # isolated until they are deleted at the end
            for i, row in enumerate(rows):
                E.append(("row", i, deleted, [row[d] for d in deleted]))
                for d in deleted:
                    row[d] = d
        for i, ss in S.undo_slots:
            row = rows[i]
            ds = [flat[s] for s in ss]
            E.append(("row", i, ds, [row[d] for d in ds]))
        for i, ss, ts in S.links:
            row = rows[i]
            for s, t in zip(ss, ts):
                row[flat[s]] = flat[t]
            if ss is not ts:
                for s, t in zip(ss, ts):
                    row[flat[t]] = flat[s]
        # every walk (and its clash check) before any label is written
        writes = []
        for name, col, E_, ES, vals, rows_mode in todo:
            out_d: list[int] = []
            out_k: list[tuple[int, int, int]] = []  # (class, start, end) in out_d
            if ES.expressed and E_.open_nodes:
                if P.safe:
                    out_d, out_k = _walk_safe(P, M, name, col, E_, ES, vals, rows_mode, flat)
                else:
                    _spread_all(P, M, name, col, E_, ES, vals, rows_mode, flat, N, out_d, out_k)
            writes.append((name, col, ES, vals, rows_mode, out_d, out_k))
        touched = 0
        # columns turning into objects first; then rows
        for name, col, ES, vals, rows_mode, out_d, out_k in writes:
            if not rows_mode:
                _write_objects(M, E, name, col, ES, vals, flat, added, out_d, out_k)
                touched += len(out_d)
        # the darts to journal: created ones are restored with their slots
        if added:
            fresh = set(added)
            old = [d for d in flat if d not in fresh]
        else:
            old = flat
        for name, col, ES, vals, rows_mode, out_d, out_k in writes:
            if rows_mode:
                _write_rows(M, E, name, col, ES, vals, flat, out_d, out_k, old)
                touched += len(out_d)
        if deleted:
            V.release_slots(deleted, E)
        V.touch()
    return DR, added, deleted, touched


#: The largest match (hook-orbit darts × L nodes) whose checks are generated.
_MATCH_DARTS = 256


def _compiled(src: str, fname: str, rule_name: str) -> Callable[..., Any]:
    """The function *fname* defined by the generated *src*."""
    ns: dict[str, Any] = {}
    exec(compile(src, f"<local {fname} {rule_name}>", "exec"), ns)
    return ns[fname]


def _match_source(P: Plan, S: _Shape) -> str:
    """The source of ``match(rows, hs)``: :func:`_replay` of the first hook and
    :func:`_match` in straight-line code for the shape *S* — the same reads and
    comparisons, the darts per L node (the same dict) when all hold, else ``None`` (the
    caller then runs :func:`_replay` / the traversal and :func:`_match`, which raise the
    precise error)."""
    N = S.N
    orbit = P.orbit
    nodes = {a: k for k, a in enumerate(P.L_nodes)}

    def v(a: str, m: int) -> str:
        return f"v{nodes[a]}_{m}"

    dims = set(orbit) | {i for _b, _a, i in P.L_order}
    dims |= {x for _a, _p, x, _st in S.checks} | {i for _a, _b, i in P.L_arcs}
    body = [f"    r{i} = rows[{i}]" for i in sorted(dims)]
    checks: list[str] = []

    def flush() -> None:
        for c in range(0, len(checks), 8):
            body.append(f"    if {' or '.join(checks[c : c + 8])}:")
            body.append("        return None")
        checks.clear()

    order: list[str] = []
    for h in P.hooks:
        order.append(h)
        body.append(f"    {v(h, 0)} = int(hs[{h!r}])")
        for j, (pm, p) in enumerate(S.parent, start=1):
            body.append(f"    {v(h, j)} = r{orbit[p]}[{v(h, pm)}]")
            if h == P.first:
                checks.append(f"{v(h, j)} < 0")
        for p, st in enumerate(S.steps):
            checks += [f"r{orbit[p]}[{v(h, m)}] != {v(h, st[m])}" for m in range(N)]
        if h == P.first:
            every = ", ".join(v(h, m) for m in range(N))
            checks.append(f"len({{{every}}}) != {N}")
        flush()
    for b, a, i in P.L_order:
        order.append(b)
        body += [f"    {v(b, m)} = r{i}[{v(a, m)}]" for m in range(N)]
    for a, _p, x, st in S.checks:
        checks += [f"r{x}[{v(a, m)}] != {v(a, st[m])}" for m in range(N)]
    for a, b, i in P.L_arcs:
        checks += [f"r{i}[{v(a, m)}] != {v(b, m)}" for m in range(N)]
        if a != b:
            checks += [f"r{i}[{v(b, m)}] != {v(a, m)}" for m in range(N)]
    if len(P.L_nodes) > 1:
        every = ", ".join(v(a, m) for a in (P.first, *P.L_nodes[1:]) for m in range(N))
        checks.append(f"len({{{every}}}) != {N * len(P.L_nodes)}")
    flush()
    out = ", ".join(f"{a!r}: [{', '.join(v(a, m) for m in range(N))}]" for a in order)
    body.append(f"    return {{{out}}}")
    return "def match(rows, hs):\n" + "\n".join(body) + "\n"


def _match(
    P: Plan,
    S: _Shape,
    M: GMap,
    hs: Mapping[str, int],
    rows: list[memoryview],
    rs: list[memoryview],
    darts: list[int],
) -> dict[str, list[int]]:
    """The darts of every L node at the hooks (the first hook's orbit is *darts*, of
    shape *S*), checked: the other hooks' orbits have the same shape, L's letters and
    arcs hold, the match is injective; else :class:`MatchError`."""
    rule = P.rule
    N = S.N
    D: dict[str, list[int]] = {P.first: darts}
    for h in P.hooks[1:]:
        Dh = [int(hs[h])]
        for pm, p in S.parent:
            Dh.append(rs[p][Dh[pm]])
        for r, st in zip(rs, S.steps):
            if [r[x] for x in Dh] != [Dh[j] for j in st]:
                raise MatchError(
                    f"{rule.name!r}: the orbit of hook {h} at dart {hs[h]} is not isomorphic "
                    f"to that of {P.first} at {hs[P.first]} along the traversal"
                )
        D[h] = Dh
    for b, a, i in P.L_order:
        row = rows[i]
        D[b] = [row[x] for x in D[a]]
    for a, p, x, st in S.checks:
        row = rows[x]
        Da = D[a]
        if [row[y] for y in Da] != [Da[j] for j in st]:
            m = next(m for m in range(N) if row[Da[m]] != Da[st[m]])
            raise MatchError(
                f"{rule.name!r} does not match: node {a} is labelled with {x} at position "
                f"{p} but dart {Da[m]} has α{x} = {row[Da[m]]}, not {Da[st[m]]}"
            )
    for a, b, i in P.L_arcs:
        row = rows[i]
        Da, Db = D[a], D[b]
        if [row[x] for x in Da] != Db or (a != b and [row[x] for x in Db] != Da):
            raise MatchError(f"{rule.name!r} does not match: the L arc {a}–{i}–{b} has no image")
    if len(P.L_nodes) > 1:
        every = set(darts)
        for a in P.L_nodes[1:]:
            every.update(D[a])
        if len(every) != N * len(P.L_nodes):
            raise MatchError(
                f"{rule.name!r} does not match injectively at these hooks: two rule darts would "
                "be one dart of the map (matches are injective)"
            )
    return D


def _replay(S: _Shape, rs: list[memoryview], d0: int) -> list[int] | None:
    """The breadth-first traversal from *d0* when its orbit has the shape *S*: the darts
    reached along *S*'s tree, if every step of *S*'s table holds and they are distinct
    (then the traversal would meet them in this order); else ``None``."""
    darts = [d0]
    for pm, p in S.parent:
        y = rs[p][darts[pm]]
        if y < 0:
            return None
        darts.append(y)
    for r, st in zip(rs, S.steps):
        if [r[x] for x in darts] != [darts[j] for j in st]:
            return None
    if len(set(darts)) != len(darts):
        return None
    return darts


def _values_source(
    P: Plan, E: _EmbRule, ES: _EmbShape, width: int
) -> tuple[str, dict[str, Any]] | None:
    """The source of ``values(ctx, vals)``: the row evaluation of every expressed
    class (the loop over ``ES.eval_rm`` in :func:`apply_local`) in straight-line code —
    label reads inlined (the reads of :func:`_fast`'s ``label`` functions: the same darts,
    masks and row readers), the stock functions called with the same arguments, every
    other subterm by its :func:`_fast` function —, with its namespace; ``None`` when a
    term has no row evaluation."""
    rule = P.rule
    orbit = frozenset(P.orbit)
    ns: dict[str, Any] = {
        "_U": _Unsupported,
        "_isfinite": _isfinite,
        "_as_floats": _as_floats,
    }
    g_name: dict[str, str] = {}  # function name -> the name of its rows kernel in ns
    head: list[str] = ["    D = ctx.D", "    rows = ctx.rows", "    cols = ctx.cols"]
    seen: dict[str, str] = {}  # hoisted names (node darts, rows, columns)
    body: list[str] = []
    n = [0]

    def fresh() -> str:
        n[0] += 1
        return f"t{n[0]}"

    def hoist(key: str, line: str) -> str:
        if key not in seen:
            seen[key] = f"h{len(seen)}"
            head.append(line.format(seen[key]))
        return seen[key]

    def emit(t: Term, m: int) -> tuple[str, bool] | None:
        if isinstance(t, LabelOf):
            root, path = dart_path(t.node)
            dr = hoist(f"D {root}", f"    {{}} = D[{root!r}]")
            cr = hoist(f"col {t.embedding}", f"    {{}} = cols[{t.embedding!r}]")
            body.append(f"    d = {dr}[{m}]")
            for i in path:
                ri = hoist(f"row {i}", f"    {{}} = rows[{i}]")
                body.append("    if d < 0:\n        raise _U")
                body.append(f"    d = {ri}[d]")
            x = fresh()
            body.append(f"    if d < 0 or not {cr}[1][d]:\n        raise _U")
            body.append(f"    {x} = {cr}[0](d)")
            return x, True
        generic = (isinstance(t, App) and t.name == "bary" and len(t.args) == 1) or (
            isinstance(t, Const) or not isinstance(t, App) or not _reads(t)
        )
        g = None if generic else rule.algebra.rows_kernel(t.name)  # type: ignore[union-attr]
        if g is not None and len(t.args) in (1, 2):  # type: ignore[union-attr]
            if t.name not in g_name:  # type: ignore[union-attr]
                g_name[t.name] = f"_g_{len(g_name)}"  # type: ignore[union-attr]
                ns[g_name[t.name]] = g  # type: ignore[union-attr]
            parts = []
            for a in t.args:  # type: ignore[union-attr]
                got = emit(a, m)
                if got is None:
                    return None
                x, fl = got
                parts.append(x if fl else f"_as_floats({x})")
            x = fresh()
            body.append(f"    {x} = {g_name[t.name]}({', '.join(parts)})")  # type: ignore[union-attr]
            return x, True
        if g is not None:
            return None
        f, fl = _fast(t, rule.algebra, P.hooks, orbit)
        if f is None:
            return None
        fn = f"F{len(ns)}"
        ns[fn] = f
        x = fresh()
        body.append(f"    {x} = {fn}(ctx, {m})")
        return x, fl

    for kk, r, m in ES.eval_rm:
        got = emit(E.exprs[r], m)
        if got is None or not got[1]:
            return None
        x = got[0]
        body.append(f"    v = {x}")
        body.append("    if type(v) is not tuple:\n        v = (v,)")
        # the check of the loop (len(v) == width and every coordinate finite), unrolled
        # for the width of the column at generation (the caller passes the same width)
        fin = " and ".join(f"_isfinite(v[{j}])" for j in range(width))
        body.append(f"    if len(v) != {width} or not ({fin}):\n        raise _U")
        body.append(f"    vals[{kk}] = v")
    return "def values(ctx, vals):\n" + "\n".join(head + body) + "\n", ns


def _algebra_values(
    P: Plan,
    M: GMap,
    D: Mapping[str, list[int]],
    N: int,
    E: _EmbRule,
    ES: _EmbShape,
    vals: list[Any],
    params: Mapping[str, Any],
    check_all: bool,
    name: str,
) -> None:
    """The class values by the algebra (the literal evaluation); with *check_all*, every
    expressed slot is evaluated and must give its class's value."""
    rule = P.rule
    L_nodes = P.L_nodes

    def value_at(s: int) -> Any:
        r, m = divmod(s, N)
        asg = {b: D[b][m] for b in L_nodes}
        try:
            return evaluate_expression(
                E.exprs[r], assignment=asg, view=M, algebra=rule.algebra, params=params
            )
        except EvaluationError as exc:  # say which rule and node (issue 20 item 4)
            raise EvaluationError(
                f"{rule.name!r}: the {name} value of node {P.R_nodes[r]} at hook dart "
                f"{D[P.first][m]}: {exc.message}",
                exc.violations,
            ) from None

    sort = M.embedding(name).sort
    for kk in ES.expressed:
        vals[kk] = value_at(ES.eval_at[kk])
        problem = sort_problem(sort, vals[kk])
        if problem:  # NaN / ±inf or ill-typed: refused before any write (issue 20 item 4)
            r, m = divmod(ES.eval_at[kk], N)
            node = P.R_nodes[r]
            raise EvaluationError(
                f"{rule.name!r}: the {name} value of node {node} at hook dart {D[P.first][m]}, "
                f"{E.exprs[r]} = {vals[kk]!r}, is not a {sort} value ({problem}); nothing was "
                "changed (gmaprewrite.limits.limits(allow_nonfinite=True) allows NaN and ±inf)",
                [Violation("value sort", f"{E.exprs[r]} = {vals[kk]!r}", (node,), clause=name)],
            )
    if not check_all:
        return
    for r in E.exprs:
        for m in range(N):
            s = r * N + m
            kk = ES.slot_k[s]
            v = value_at(s)
            if v != vals[kk]:
                raise EmbeddingError(
                    f"{rule.name!r}: the {name}-orbit of the result containing the copy of "
                    f"dart {D[P.first][m]} in {P.R_nodes[r]} gets two values, {vals[kk]!r} and "
                    f"{v!r}: the rule is not embedding-consistent here",
                    [
                        Violation(
                            "orbit rule consistency",
                            f"two values {vals[kk]!r} and {v!r}",
                            (),
                            clause="dynamic",
                        )
                    ],
                )


def _show(col: Any, v: Any, rows_mode: bool) -> Any:
    if rows_mode and v is not None:
        return col.codec.decode(list(v))
    return v


def _spread_safe(
    P: Plan,
    M: GMap,
    name: str,
    col: Any,
    E: _EmbRule,
    ES: _EmbShape,
    vals: list[Any],
    rows_mode: bool,
    flat: list[int],
    out_d: list[int],
    out_k: list[tuple[int, int, int]],
    entries: list[tuple[int, int]],
) -> None:
    """The darts outside the rule that the expressed open classes reach in the result,
    with their class (appended to *out_d*, *out_k*); a rule dart of another value
    reached is the clash of Lemma 2.  The classes entered from the walk of another
    (whose values were compared) are appended to *entries* as (walk, entered).

    Each result ⟨e⟩-orbit holding an expressed class is walked once: a class is entered
    at its darts of open nodes, which step along their open dimensions only (their other
    dimensions lead, the rule being without violations, to darts of the same class); a
    dart outside the rule steps along every dimension of e; reaching a rule dart enters
    its class, whose value must be the walk's."""
    rows = M.lowlevel().rows
    erows = [rows[i] for i in E.dims]
    # rule darts → their class; outside darts reached → -1
    mark = dict(zip(flat, ES.slot_k))
    get = mark.get
    exits = ES.exits
    entered = [False] * len(vals)
    for k in ES.expressed:
        if entered[k] or not exits[k]:
            continue
        entered[k] = True
        vk = vals[k]
        start = j = len(out_d)
        pend = [k]
        while pend:
            for s, i in exits[pend.pop()]:
                x = flat[s]
                y = rows[i][x]
                ky = get(y)
                if ky is None:
                    mark[y] = -1
                    out_d.append(y)
                elif ky >= 0 and not entered[ky]:
                    if vals[ky] != vk:
                        raise _clash(P.rule, name, _show(col, vals[ky], rows_mode),
                                     _show(col, vk, rows_mode), x, y)  # fmt: skip
                    entered[ky] = True
                    entries.append((k, ky))
                    pend.append(ky)
            # the outside darts found so far, breadth-first (out_d is the queue)
            while j < len(out_d):
                x = out_d[j]
                j += 1
                for row in erows:
                    y = row[x]
                    ky = get(y)
                    if ky is None:
                        mark[y] = -1
                        out_d.append(y)
                    elif ky >= 0 and not entered[ky]:
                        if vals[ky] != vk:
                            raise _clash(P.rule, name, _show(col, vals[ky], rows_mode),
                                         _show(col, vk, rows_mode), x, y)  # fmt: skip
                        entered[ky] = True
                        entries.append((k, ky))
                        pend.append(ky)
        out_k.append((k, start, len(out_d)))


#: Per (shape, embedding): replayed walks kept (most recent first), walks generated,
#: and the largest walk generated (rule and outside darts).
_WALKS_KEPT = 4
_WALKS_MADE = 16
_WALK_DARTS = 256


def _walk_safe(
    P: Plan,
    M: GMap,
    name: str,
    col: Any,
    E: _EmbRule,
    ES: _EmbShape,
    vals: list[Any],
    rows_mode: bool,
    flat: list[int],
) -> tuple[list[int], list[tuple[int, int, int]]]:
    """:func:`_spread_safe`, first by replaying a recent walk of this shape and
    embedding (:func:`_walk_source`): straight-line code that reads every α entry the
    walk would read and declines (``None``) unless each is what it was then, the darts
    reached are distinct and outside the rule, and the compared classes have equal
    values — then the walk would reach the same darts in the same order, with the same
    comparisons, and not clash.  Otherwise the walk runs (and raises a clash); a walk
    met twice in a row (by its counts) is generated for the next applications."""
    rows = M.lowlevel().rows
    walks = ES.walks
    for n, fn in enumerate(walks):
        got = fn(rows, flat, vals)
        if got is not None:
            if n:
                walks.insert(0, walks.pop(n))
            return got
    out_d: list[int] = []
    out_k: list[tuple[int, int, int]] = []
    entries: list[tuple[int, int]] = []
    _spread_safe(P, M, name, col, E, ES, vals, rows_mode, flat, out_d, out_k, entries)
    if ES.made < _WALKS_MADE and len(flat) + len(out_d) <= _WALK_DARTS:
        sig = (len(out_d), tuple(out_k))
        if sig == ES.walk_sig:
            src = _walk_source(ES, E, rows, flat, out_d, out_k, entries)
            fn = ES.walk_fns.get(src)
            if fn is None:
                fn = ES.walk_fns[src] = _compiled(src, "walk", P.rule.name)
                ES.made += 1
            walks.insert(0, fn)
            del walks[_WALKS_KEPT:]
            ES.walk_sig = None
        else:
            ES.walk_sig = sig
    return out_d, out_k


def _walk_source(
    ES: _EmbShape,
    E: _EmbRule,
    rows: list[memoryview],
    flat: list[int],
    out_d: list[int],
    out_k: list[tuple[int, int, int]],
    entries: list[tuple[int, int]],
) -> str:
    """The source of a replay of the walk that gave *out_d* (see :func:`_walk_safe`):
    ``walk(rows, flat, vals)`` returns ``(out_d, out_k)`` or ``None``.

    The reads are those of :func:`_spread_safe`: the exits of every class it walked
    (the expressed classes with exits that it started from and those it entered) and
    every dimension of e at every outside dart.  A read whose dart was not reached
    before names it (``o<j> = …``); every other read is compared with the dart the walk
    found there."""
    nf = len(flat)
    pos = {d: q for q, d in enumerate(flat)}
    for j, d in enumerate(out_d):
        pos[d] = nf + j
    names = [f"f{q}" for q in range(nf)] + [f"o{j}" for j in range(len(out_d))]
    walked = {k for k, _a, _b in out_k} | {ky for _k, ky in entries}
    reads: list[tuple[int, int, int]] = []  # (dimension, source index, target index)
    for k in sorted(walked):
        for s, i in ES.exits[k]:
            reads.append((i, s, pos[rows[i][flat[s]]]))
    body: list[str] = []
    defined = set(range(nf))
    used_dims = sorted({i for i, _s, _t in reads} | set(E.dims))
    body += [f"    r{i} = rows[{i}]" for i in used_dims]
    body.append(f"    {', '.join(names[:nf])}, = flat")
    checks: list[str] = []

    def emit(i: int, q: int, t: int) -> None:
        if t in defined:
            checks.append(f"r{i}[{names[q]}] != {names[t]}")
        else:
            defined.add(t)
            body.append(f"    {names[t]} = r{i}[{names[q]}]")

    def flush() -> None:
        for c in range(0, len(checks), 8):
            body.append(f"    if {' or '.join(checks[c : c + 8])}:")
            body.append("        return None")
        checks.clear()

    for i, s, t in reads:
        emit(i, s, t)
    flush()
    for j, d in enumerate(out_d):
        for i in E.dims:
            emit(i, nf + j, pos[rows[i][d]])
        flush()
    outs = names[nf:]
    if outs:
        every = ", ".join(names)
        body.append(f"    if len({{{every}}}) != {len(names)}:")
        body.append("        return None")
    for k, ky in entries:
        body.append(f"    if vals[{ky}] != vals[{k}]:")
        body.append("        return None")
    body.append(f"    return [{', '.join(outs)}], {list(out_k)!r}")
    return "def walk(rows, flat, vals):\n" + "\n".join(body) + "\n"


def _spread_all(
    P: Plan,
    M: GMap,
    name: str,
    col: Any,
    E: _EmbRule,
    ES: _EmbShape,
    vals: list[Any],
    rows_mode: bool,
    flat: list[int],
    N: int,
    out_d: list[int],
    out_k: list[tuple[int, int, int]],
) -> None:
    """:func:`_spread_safe` for rules with violations: every dart reached steps along
    every dimension of e (the relinks may not be what the classes assume)."""
    slot_k = ES.slot_k
    rule_k = dict(zip(flat, slot_k))
    expressed = set(ES.expressed)
    rows = M.lowlevel().rows
    erows = [rows[i] for i in E.dims]
    assigned: dict[int, int] = {}
    for r in E.open_nodes:
        base = r * N
        for m in range(N):
            s = base + m
            k = slot_k[s]
            if k not in expressed:
                continue
            d0 = flat[s]
            if d0 in assigned:
                continue
            assigned[d0] = k
            start = len(out_d)
            stack = [d0]
            while stack:
                x = stack.pop()
                for row in erows:
                    y = row[x]
                    ka = assigned.get(y)
                    if ka is None:
                        ka = rule_k.get(y)
                        if ka is None:
                            assigned[y] = k
                            out_d.append(y)
                            stack.append(y)
                            continue
                        assigned[y] = ka
                        stack.append(y)
                    if ka != k and vals[ka] != vals[k]:
                        raise _clash(
                            P.rule,
                            name,
                            _show(col, vals[ka], rows_mode),
                            _show(col, vals[k], rows_mode),
                            x,
                            y,
                        )
            out_k.append((k, start, len(out_d)))


_NUMPY_WRITES = 128  # from this many darts, one numpy write is cheaper than memoryviews
_NUMPY_JOURNAL = 24  # above this many darts, the journal copies the old values with numpy


def _write_objects(
    M: GMap,
    E: list,
    name: str,
    col: Any,
    ES: _EmbShape,
    vals: list[Any],
    flat: list[int],
    fresh: list[int],
    out_d: list[int],
    out_k: list[tuple[int, int, int]],
) -> None:
    """Label the R darts and the outside darts reached with Python values (an object
    column, or a column that a value without an exact row turns into one), journalled
    in *E*."""
    darts = flat + out_d
    ks = list(ES.slot_k)
    for k, a, b in out_k:
        ks += [k] * (b - a)
    if col.codec is not None:
        # col.set converts the column; the entry keeps the old storage
        E.append(Journal.cells_entry(M, name, darts))
        by_k: dict[int, list[int]] = {}
        for d, kk in zip(darts, ks):
            by_k.setdefault(kk, []).append(d)
        for kk in sorted(by_k):  # in class order, as the numpy path
            col.set(np.asarray(by_k[kk], dtype=np.int64), vals[kk])
        return
    new = set(fresh)
    obj: list[tuple[int, bool, Any]] = []
    E.append(("objs", name, obj))
    for d, kk in zip(darts, ks):
        v = vals[kk]
        if d not in new:
            obj.append((d, bool(col.mask[d]), col.data[d]))
        col.data[d] = v
        col.mask[d] = v is not None


def _write_rows(
    M: GMap,
    E: list,
    name: str,
    col: Any,
    ES: _EmbShape,
    vals: list[Any],
    flat: list[int],
    out_d: list[int],
    out_k: list[tuple[int, int, int]],
    old: list[int],
) -> None:
    """Label the R darts and the outside darts reached with rows (``None``: unlabelled)
    of a numeric column, journalled in *E* (the darts of *old*, and *out_d*)."""
    groups = [([flat[s] for s in c], vals[k]) for k, c in enumerate(ES.classes)]
    groups += [(out_d[a:b], vals[k]) for k, a, b in out_k]
    n = len(flat) + len(out_d)
    ds = old + out_d if out_d else old
    if len(ds) > _NUMPY_JOURNAL:
        E.append(Journal.cells_entry(M, name, ds))
    elif ds:
        mvs, mk, _rd = _views(col)
        E.append(("raw", name, ds, [mk[d] for d in ds], [tuple([mv[d] for mv in mvs]) for d in ds]))
    if n >= _NUMPY_WRITES and None not in vals:
        ks = list(ES.slot_k)
        for k, a, b in out_k:
            ks += [k] * (b - a)
        idx = np.asarray(flat + out_d, dtype=np.int64)
        table = np.asarray(vals, dtype=np.float64).reshape(len(vals), -1)
        col.data[:, idx] = table[np.asarray(ks, dtype=np.int64)].T
        col.mask[idx] = True
        return
    mvs, mk, _rd = _views(col)
    three = len(mvs) == 3
    if three:
        m0, m1, m2 = mvs
    for ds, v in groups:
        if v is None:
            for d in ds:
                mk[d] = False
        elif three:
            v0, v1, v2 = v
            for d in ds:
                m0[d] = v0
                m1[d] = v1
                m2[d] = v2
                mk[d] = True
        else:
            for d in ds:
                for mv, x in zip(mvs, v):
                    mv[d] = x
                mk[d] = True

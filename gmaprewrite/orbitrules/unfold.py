"""Semantics by instantiation: an orbit rule at a match is an ordinary rule scheme.

For hook darts d_h, the first hook's orbit ⟨o⟩(d_h1) is traversed breadth first along
o_0 … o_{k−1} (:func:`hook_orbit`): darts x_0 = d_h1, x_1, …; with the step table
``steps[p][m]`` = index of α_{o_p}(x_m).  The **unfolding** (:func:`unfold`) is the
rule scheme (Def 7) whose nodes are the pairs (rule node a, index m), named ``a__m``:

- a letter w_a[p] ≠ _ gives the arc ``a__m –w_a[p]– a__steps[p][m]`` (a loop when
  α_{o_p} fixes x_m); ``_`` gives nothing;
- an explicit arc ``a –i– b`` gives ``a__m –i– b__m`` for every m;
- the expression t of R node a for π gives ``a__m`` the term t with every node
  variable b renamed ``b__m``, gathers expanded into ``bag``/``union`` terms read at the
  match (:func:`~gmaprewrite.orbitrules.terms.expand_gathers`) and put in canonical form
  on the unfolded L (:func:`canonical_on`); a node without an expression whose orbit
  has one takes the term of the first expressed node of its orbit;
- the hooks are ``h__0``; K is the common part of L and R, and the labels a modeller
  leaves implicit are added by :func:`~gmaprewrite.schemes.scheme.complete_labels`.

Every check (Theorems 1–4, :mod:`gmaprewrite.checks`), the Z3 layer and the literal
DPO (:func:`~gmaprewrite.schemes.instantiate.apply_scheme`) then apply unchanged:
:func:`apply_unfolded` is the reference semantics the engine (:mod:`.engine`) is
property-tested against.  With several hooks the other hook orbits are traversed along
the same paths and must be isomorphic to the first (Jerboa's convention); the match of
the unfolded L (``match_from_hooks``) checks it.

Examples
--------
Triangulating the triangle of the SPEC §10 object:

>>> from gmaprewrite.examples.objects import two_faces, POS, COL
>>> from gmaprewrite.gmap import GMapGraph
>>> from gmaprewrite.orbitrules.library import load_orbit_library
>>> G = GMapGraph(two_faces(), 2, (POS, COL))
>>> u = unfold(load_orbit_library()["triangulate"], G, "a")
>>> len(u.orbit), len(u.scheme.L.nodes), len(u.scheme.R.nodes)
(6, 6, 18)
>>> H = u.apply().result()
>>> len(H.darts), cell_counts_of(H)
(26, (6, 9, 4))
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..category.graph import Graph
from ..category.unionfind import UnionFind
from ..data.terms import App, Term
from ..errors import MatchError, check_dimension
from ..gmap.constraints import GMapGraph
from ..gmap.orbit_type import Embedding
from ..schemes.instantiate import SchemeApplication, apply_scheme, instantiate
from ..schemes.scheme import RuleScheme, scheme_graph
from ..schemes.terms import Collect, LabelOf, Neighbour, NodeVar
from .algebra import COMMUTATIVE
from .preconditions import require_preconditions
from .rule import OrbitRule
from .terms import (
    Gather,
    NotExpressible,
    build_dart,
    dart_path,
    expand_gathers,
    rename_expression,
)
from .words import coset_word, reduce_word

__all__ = [
    "HookOrbit",
    "Unfolding",
    "apply_unfolded",
    "canonical_on",
    "cell_counts_of",
    "hook_orbit",
    "hooks_of",
    "match_darts",
    "unfold",
    "unfold_shape",
    "unfolded_name",
]

Dart = Hashable


def unfolded_name(node: str, m: int) -> str:
    """The name of the copy of dart x_m in rule node *node*: ``node__m``."""
    return f"{node}__{m}"


@dataclass(frozen=True)
class HookOrbit:
    """The first hook's orbit in traversal order, with its step table.

    ``darts[m]`` is x_m; ``steps[p][m]`` the index of α_{o_p}(x_m); ``parent[m]`` the
    (index, position) that reached x_m first (``None`` for the root).
    """

    darts: tuple[Dart, ...]
    steps: tuple[tuple[int, ...], ...]
    parent: tuple[tuple[int, int] | None, ...]

    def __len__(self) -> int:
        return len(self.darts)


def hook_orbit(view: Any, dart: Dart, orbit: Sequence[int]) -> HookOrbit:
    """Breadth-first traversal of ⟨orbit⟩(dart) along the dimensions in word order."""
    darts = [dart]
    index = {dart: 0}
    parent: list[tuple[int, int] | None] = [None]
    k = 0
    while k < len(darts):
        x = darts[k]
        for p, i in enumerate(orbit):
            y = view.alpha(x, i)
            if y not in index:
                index[y] = len(darts)
                darts.append(y)
                parent.append((k, p))
        k += 1
    steps = tuple(tuple(index[view.alpha(x, i)] for x in darts) for i in orbit)
    return HookOrbit(tuple(darts), steps, tuple(parent))


def hooks_of(rule: OrbitRule, hooks: Mapping[str, Dart] | Sequence[Dart] | Dart) -> dict[str, Dart]:
    """``{hook node: dart}`` from a mapping, a sequence in ``rule.hooks`` order or a dart."""
    if isinstance(hooks, Mapping):
        given = {str(k): v for k, v in hooks.items()}
    elif isinstance(hooks, (list, tuple)):
        if len(hooks) != len(rule.hooks):
            raise MatchError(
                f"{rule.name!r} has {len(rule.hooks)} hook(s) ({', '.join(rule.hooks)}); "
                f"{len(hooks)} dart(s) given"
            )
        given = dict(zip(rule.hooks, hooks))
    else:
        if len(rule.hooks) != 1:
            raise MatchError(f"{rule.name!r} has {len(rule.hooks)} hooks; give one dart per hook")
        given = {rule.hooks[0]: hooks}
    missing = [h for h in rule.hooks if h not in given]
    extra = [h for h in given if h not in rule.hooks]
    if missing or extra:
        raise MatchError(
            f"hooks of {rule.name!r} are {', '.join(rule.hooks)}; "
            + (f"missing {', '.join(missing)}" if missing else f"not hooks: {', '.join(extra)}")
        )
    return {h: given[h] for h in rule.hooks}


def match_darts(
    rule: OrbitRule, view: Any, hooks: Mapping[str, Dart]
) -> tuple[HookOrbit, dict[str, list[Dart]]]:
    """The hook orbit and the darts m(a, x_m) of every L node (following hooks'
    parallel traversals and the explicit arcs of L); raises :class:`MatchError` when
    a hook orbit is not isomorphic to the first along the traversal."""
    first = rule.hooks[0]
    X = hook_orbit(view, hooks[first], rule.orbit)
    darts: dict[str, list[Dart]] = {first: list(X.darts)}
    for h in rule.hooks[1:]:
        D: list[Dart] = [hooks[h]]
        for m in range(1, len(X)):
            par = X.parent[m]
            assert par is not None
            pm, p = par
            D.append(view.alpha(D[pm], rule.orbit[p]))
        for p, i in enumerate(rule.orbit):
            for m in range(len(X)):
                if view.alpha(D[m], i) != D[X.steps[p][m]]:
                    raise MatchError(
                        f"{rule.name!r}: the {rule.orbit}-orbit of hook {h} at {D[0]!r} is not "
                        f"isomorphic to that of {first} at {X.darts[0]!r} along the traversal"
                    )
        darts[h] = D
    queue = list(rule.hooks)
    while queue:
        a = queue.pop()
        for i, targets in rule.explicit("L", a).items():
            for b in targets:
                if b not in darts:
                    darts[b] = [view.alpha(d, i) for d in darts[a]]
                    queue.append(b)
    return X, darts


def _side_graph(
    rule: OrbitRule, side: str, X: HookOrbit, labels: Mapping[str, Any] | None = None
) -> Graph:
    nodes = rule.left if side == "L" else rule.right
    names = [unfolded_name(a, m) for a in nodes for m in range(len(X))]
    arcs: list[tuple[str, str, int]] = []
    for a, w in nodes.items():
        for p, lab in enumerate(w):
            if lab is None:
                continue
            st = X.steps[p]
            for m in range(len(X)):
                t = st[m]
                if m <= t:
                    arcs.append((unfolded_name(a, m), unfolded_name(a, t), lab))
    for u, v, i in rule.arcs(side):
        for m in range(len(X)):
            arcs.append((unfolded_name(u, m), unfolded_name(v, m), i))
    return scheme_graph(rule.dimension, names, arcs, labels)


def canonical_on(
    term: Term, L: Graph, order: Mapping[str, int], embeddings: Mapping[str, tuple[int, ...]]
) -> Term:
    """*term* (over unfolded L node names) in canonical form on the unfolded L: α-steps
    along arcs of L are replaced by the node they reach, the remaining path is reduced,
    and the base node is the first node (in *order*) it may be moved to without changing
    the value (along L arcs of dimensions in the label's orbit that commute with the
    remaining path); arguments of commutative functions are sorted."""
    nbr: dict[tuple[str, int], str] = {}
    for _e, s, t, lab in L.arc_items():
        nbr[(s, lab)] = t

    def settle(root: str, path: tuple[int, ...], dims: tuple[int, ...]) -> Term:
        u = root
        k = 0
        while k < len(path) and (u, path[k]) in nbr:
            u = nbr[(u, path[k])]
            k += 1
        rest = coset_word(path[k:], dims)
        J = {j for j in dims if all(abs(j - x) >= 2 for x in rest)}
        if J:
            best, seen, todo = u, {u}, [u]
            while todo:
                y = todo.pop()
                for j in J:
                    z = nbr.get((y, j))
                    if z is not None and z not in seen:
                        seen.add(z)
                        todo.append(z)
                        if order[z] < order[best]:
                            best = z
            u = best
        return build_dart(u, rest)

    def go(t: Term) -> Term:
        if isinstance(t, LabelOf):
            root, path = dart_path(t.node)
            return LabelOf(settle(root, path, embeddings.get(t.embedding, ())), t.embedding)
        if isinstance(t, Collect):
            root, path = dart_path(t.node)
            return Collect(t.embedding, t.orbit, settle(root, path, t.orbit.dims))
        if isinstance(t, (NodeVar, Neighbour)):
            root, path = dart_path(t)
            return settle(root, reduce_word(path), ())
        kids = t.children()
        if not kids:
            return t
        if isinstance(t, App) and t.name == "union":
            # multiset union is associative and commutative: one canonical nesting
            parts: list[Term] = []
            todo = [t]
            while todo:
                x = todo.pop()
                if isinstance(x, App) and x.name == "union":
                    todo.extend(x.args)
                else:
                    parts.append(go(x))
            parts.sort(key=lambda x: x.to_text())
            out = parts[0]
            for q in parts[1:]:
                out = App("union", (out, q))
            return out
        new = tuple(go(c) for c in kids)
        if isinstance(t, App) and t.name in COMMUTATIVE:
            new = tuple(sorted(new, key=lambda x: x.to_text()))
        return t.with_children(new)

    return go(term)


@dataclass(frozen=True, eq=False)
class Unfolding:
    """An orbit rule unfolded at a match: the rule scheme and how it was built."""

    rule: OrbitRule
    G: GMapGraph
    orbit: HookOrbit
    darts: Mapping[str, Sequence[Dart]]
    scheme: RuleScheme
    hooks: Mapping[str, Dart]
    params: Mapping[str, Any] = field(default_factory=dict)

    def instantiate(self, *, complete: bool = True):
        """The instantiation of the unfolded scheme (Def 12)."""
        return instantiate(self.scheme, self.G, dict(self.hooks), self.params, complete=complete)

    def apply(self, *, complete: bool = True) -> SchemeApplication:
        """The literal application: Def 12 by DPO on the unfolded scheme."""
        return apply_scheme(self.scheme, self.G, dict(self.hooks), self.params, complete=complete)


def unfold(
    rule: OrbitRule,
    G: GMapGraph,
    hooks: Mapping[str, Dart] | Sequence[Dart] | Dart,
    params: Mapping[str, Any] | None = None,
    *,
    embeddings: Sequence[Embedding] | None = None,
) -> Unfolding:
    """The unfolding of *rule* at the hook darts of *G* (see the module).

    Raises
    ------
    MatchError
        When the hook orbits are not isomorphic or a dart is missing.
    """
    from .engine import for_map

    check_dimension(rule.name, rule.dimension, G.dimension, kind="orbit rule")
    rule = for_map(rule, G.embeddings)
    hk = hooks_of(rule, hooks)
    for h, d in hk.items():
        if not G.graph.has_node(d):
            raise MatchError(f"hook {h} is given dart {d!r}, which is not in the map")
    X, darts = match_darts(rule, G, hk)
    embs = list(embeddings) if embeddings is not None else list(G.embeddings)
    pvals = dict(params or {})
    scheme = _build_scheme(rule, X, embs, [*embs, *G.embeddings], (G, darts, pvals))
    return Unfolding(
        rule,
        G,
        X,
        darts,
        scheme,
        {unfolded_name(h, 0): d for h, d in hk.items()},
        pvals,
    )


def _build_scheme(
    rule: OrbitRule,
    X: HookOrbit,
    embs: Sequence[Embedding],
    all_embs: Sequence[Embedding],
    ctx: tuple[GMapGraph, Mapping[str, Sequence[Dart]], Mapping[str, Any]] | None,
) -> RuleScheme:
    L = _side_graph(rule, "L", X)
    order = {v: k for k, v in enumerate(L.nodes)}
    orbits = {e.name: e.orbit.dims for e in all_embs}
    R0 = _side_graph(rule, "R", X)
    labels: dict[str, dict[str, Term]] = {}
    for emb in embs:
        e = set(emb.orbit.dims)
        uf = UnionFind(R0.nodes)
        for _a, s, t, lab in R0.arc_items():
            if lab in e:
                uf.union(s, t)
        terms: dict[str, Term] = {}
        for a in rule.right:
            t = rule.expression(a, emb.name)
            if t is None:
                continue
            has_gather = any(isinstance(s, Gather) for s in t.subterms())
            if has_gather and ctx is None:
                raise NotExpressible(
                    f"{rule.name!r}: the {emb.name} expression of {a} has a gather, which "
                    "unfolds only at a match in a map (use unfold, not unfold_shape)"
                )
            for m in range(len(X)):
                tm = t
                if has_gather:
                    assert ctx is not None
                    G, darts, pvals = ctx
                    asg = {b: darts[b][m] for b in rule.left}
                    tm = expand_gathers(
                        tm, assignment=asg, view=G, algebra=rule.algebra, params=pvals
                    )
                tm = rename_expression(tm, {b: unfolded_name(b, m) for b in rule.left})
                terms[unfolded_name(a, m)] = canonical_on(tm, L, order, orbits)
        if not terms:
            continue
        rep: dict[Hashable, Term] = {}
        for v in R0.nodes:
            if v in terms:
                rep.setdefault(uf.find(v), terms[v])
        for v in R0.nodes:
            t = terms.get(v, rep.get(uf.find(v)))
            if t is not None:
                labels.setdefault(v, {})[emb.name] = t
    R = _side_graph(rule, "R", X, labels)
    return RuleScheme.from_sides(
        f"{rule.name}_unfolded",
        rule.dimension,
        embs,
        L,
        R,
        rule.algebra,
        params=rule.params,
        hooks=[unfolded_name(h, 0) for h in rule.hooks],
        doc=f"{rule.name} unfolded on an orbit of {len(X)} darts",
        complete=True,
    )


def unfold_shape(
    rule: OrbitRule, X: HookOrbit, embeddings: Sequence[Embedding] | None = None
) -> RuleScheme:
    """The unfolding of *rule* on an abstract hook orbit *X* (no map needed: the rule
    scheme every match whose first hook orbit is isomorphic to X instantiates).

    Gathers need a map and raise :class:`~gmaprewrite.orbitrules.terms.NotExpressible`.

    >>> from gmaprewrite.orbitrules.library import load_orbit_library
    >>> from gmaprewrite.orbitrules.bounded import hook_orbit_shapes
    >>> square = [X for X in hook_orbit_shapes((0, 1), 8) if len(X) == 8][0]
    >>> s = unfold_shape(load_orbit_library()["triangulate"], square)
    >>> len(s.L.nodes), len(s.R.nodes), str(s.term("R", "n2__0", "pos"))
    (8, 24, 'bary(pos⟨0 1⟩(n0__0))')
    """
    embs = list(embeddings) if embeddings is not None else list(rule.embeddings)
    return _build_scheme(rule, X, embs, embs, None)


def apply_unfolded(
    rule: OrbitRule,
    G: GMapGraph,
    hooks: Mapping[str, Dart] | Sequence[Dart] | Dart,
    params: Mapping[str, Any] | None = None,
) -> SchemeApplication:
    """Unfold *rule* at the hooks and apply the unfolding literally (Defs 9–12), after
    checking its pre-conditions (:mod:`.preconditions`) there."""
    require_preconditions(rule, G, hooks_of(rule, hooks))
    return unfold(rule, G, hooks, params).apply()


def cell_counts_of(G: GMapGraph) -> tuple[int, ...]:
    """The numbers of i-cells of a literal G-map (i = 0 … n)."""
    from ..gmap.topological import cell_counts

    return cell_counts(G.graph, G.dimension)

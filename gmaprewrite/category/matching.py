"""The reference matcher: every morphism ``L → G`` by backtracking (SPEC §1).

This is the *obviously right* matcher used to test the fast ones (hook matching on
G-maps, the engine): it enumerates all morphisms (injective by default) from a small
pattern into a graph.  Nodes of L are visited in a connected order so that each new
node is constrained by an arc to an already matched one: its candidates are the G
neighbours (along that arc) of the image of that node, not all of G.  Arcs are
assigned last, among the arcs of G with the image ends and a compatible label.

Cost: O(|G|) to index G's arcs, then, per connected component of L, |G| candidates
for its first node (one when a hook fixes it) and, for every other node, at most the
degree Δ of the image it hangs on: O(|G| + c · Δ^(|L|−1)) steps per component start
(c = |G| candidate starts without a hook, 1 with one), each step checking labels and
the back arcs.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> L = Graph.undirected("xy", [("x", "y", 0)])
>>> G = Graph.undirected("abc", [("a", "b", 0), ("b", "c", 0)])
>>> sorted(sorted(m.node_map.items()) for m in find_matches(L, G))
[[('x', 'a'), ('y', 'b')], [('x', 'b'), ('y', 'a')], [('x', 'b'), ('y', 'c')], [('x', 'c'), ('y', 'b')]]
>>> len(find_matches(L, G, limit=1))
1
"""

from __future__ import annotations

from collections.abc import Hashable, Iterator
from itertools import product

from .graph import Graph
from .labels import label_leq
from .morphism import Morphism

__all__ = ["find_matches", "iter_matches"]


def _order(L: Graph) -> list[Hashable]:
    """Nodes of L, each connected component from its most connected node, BFS."""
    remaining = dict.fromkeys(L.nodes)
    order: list[Hashable] = []
    while remaining:
        start = max(remaining, key=lambda v: len(L.incident_arcs(v)))
        queue = [start]
        del remaining[start]
        while queue:
            v = queue.pop(0)
            order.append(v)
            for e in L.incident_arcs(v):
                for w in L.ends(e):
                    if w in remaining:
                        del remaining[w]
                        queue.append(w)
    return order


def iter_matches(
    L: Graph,
    G: Graph,
    *,
    injective: bool = True,
    partial: dict[Hashable, Hashable] | None = None,
) -> Iterator[Morphism]:
    """Yield every morphism ``L → G`` (injective on nodes and arcs by default).

    Parameters
    ----------
    partial
        Node images fixed in advance (e.g. a hook).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> ex = fig7()
    >>> [str(m) for m in iter_matches(ex.rule.L, ex.G)]
    ['{a↦a, b↦b}']
    >>> [str(m) for m in iter_matches(ex.rule.L.unlabelled(), ex.G, partial={"a": "b"})]
    ['{a↦b, b↦a}']
    """
    order = _order(L)
    between: dict[tuple[Hashable, Hashable], list[Hashable]] = {}
    succ: dict[Hashable, list[Hashable]] = {}
    pred: dict[Hashable, list[Hashable]] = {}
    for e, s, t, _ in G.arc_items():
        if (s, t) not in between:
            succ.setdefault(s, []).append(t)
            pred.setdefault(t, []).append(s)
        between.setdefault((s, t), []).append(e)
    # For pruning: arcs of L between v and earlier nodes.
    position = {v: i for i, v in enumerate(order)}
    back_arcs: dict[Hashable, list[Hashable]] = {v: [] for v in order}
    # the anchor of v: an earlier node w and whether v is reached along w → v (True) or
    # v → w (False); v's candidates are then the G neighbours of w's image
    anchor: dict[Hashable, tuple[Hashable, bool]] = {}
    for e, s, t, _ in L.arc_items():
        later = s if position[s] >= position[t] else t
        back_arcs[later].append(e)
        if s != t and later not in anchor:
            anchor[later] = (s, True) if later == t else (t, False)
    fixed = dict(partial or {})
    all_nodes = list(G.nodes)

    def arc_ok(e: Hashable, vm: dict[Hashable, Hashable]) -> bool:
        s, t = L.ends(e)
        lab = L.arc_label(e)
        return any(label_leq(lab, G.arc_label(f)) for f in between.get((vm[s], vm[t]), ()))

    used: set[Hashable] = set()

    def candidates(v: Hashable, vm: dict[Hashable, Hashable]) -> list[Hashable]:
        if v in fixed:
            pool = [fixed[v]] if G.has_node(fixed[v]) else []
        elif v in anchor:
            w, forward = anchor[v]
            pool = (succ if forward else pred).get(vm[w], [])
        else:
            pool = all_nodes
        lab = L.node_label(v)
        return [u for u in pool if u not in used and label_leq(lab, G.node_label(u))]

    def nodes(i: int, vm: dict[Hashable, Hashable]) -> Iterator[dict[Hashable, Hashable]]:
        if i == len(order):
            yield dict(vm)
            return
        v = order[i]
        for u in candidates(v, vm):
            vm[v] = u
            if injective:
                used.add(u)
            if all(arc_ok(e, vm) for e in back_arcs[v]):
                yield from nodes(i + 1, vm)
            del vm[v]
            if injective:
                used.discard(u)

    for vm in nodes(0, {}):
        yield from _arc_assignments(L, G, vm, between, injective)


def _arc_assignments(
    L: Graph,
    G: Graph,
    vm: dict[Hashable, Hashable],
    between: dict[tuple[Hashable, Hashable], list[Hashable]],
    injective: bool,
) -> Iterator[Morphism]:
    arcs = list(L.arcs)
    choices = []
    for e in arcs:
        s, t = L.ends(e)
        lab = L.arc_label(e)
        choices.append(
            [f for f in between.get((vm[s], vm[t]), ()) if label_leq(lab, G.arc_label(f))]
        )
    if any(not c for c in choices):
        return
    for combo in product(*choices):
        if injective and len(set(combo)) != len(combo):
            continue
        yield Morphism(L, G, vm, dict(zip(arcs, combo)), _check=False)


def find_matches(
    L: Graph,
    G: Graph,
    *,
    injective: bool = True,
    limit: int | None = None,
    partial: dict[Hashable, Hashable] | None = None,
) -> list[Morphism]:
    """All morphisms ``L → G`` (or the first *limit*), injective by default.

    Cost (module text): O(|G|) to index G, then the backtracking search from every
    candidate image of each component's first node (all of G without *partial*), the
    other nodes of L ranging over the G neighbours of an already matched node.

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> from gmaprewrite.examples.teaching import fig7
    >>> loop = Graph.undirected("x", [("x", "x", 2)])
    >>> sorted(m.node("x") for m in find_matches(loop, fig7().G))
    ['a', 'b']
    >>> len(find_matches(loop, fig7().G, limit=1))
    1
    """
    out = []
    for m in iter_matches(L, G, injective=injective, partial=partial):
        out.append(m)
        if limit is not None and len(out) >= limit:
            break
    return out

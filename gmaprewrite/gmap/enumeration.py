"""Every small n-G-map around a pattern, up to isomorphism (exhaustive enumeration).

:func:`completions` closes a topological pattern (a partial G-map: an n-topological
graph whose arcs are partial involutions) into every n-G-map of at most N darts that
contains it at the identity and whose every connected component meets it — one map
per isomorphism class fixing the pattern's darts.  This is what "on every map of at
most N darts" means for a local question (a match, two overlapping matches): the
components that do not meet the pattern change nothing there.

The same enumeration backs the exhaustive proofs (``proofs._common.completions``, of
which this is the package copy) and the critical pairs of
:mod:`gmaprewrite.checks.critical_pairs`.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> one = Graph(["x"])
>>> sorted(len(G.nodes) for G in completions(one, 1, 2))   # 1-maps on ≤ 2 darts around x
[1, 2, 2, 2]
>>> edge = Graph.undirected("xy", [("x", "y", 0)])
>>> all(G.has_arc(("x", 0, "y")) for G in completions(edge, 2, 4))
True
"""

from __future__ import annotations

from collections.abc import Iterator

from ..category.graph import Graph
from .constraints import is_gmap
from .topological import gmap_graph

__all__ = ["completions"]


def completions(L: Graph, n: int, max_darts: int, *, limit: int | None = None) -> Iterator[Graph]:
    """Every n-G-map containing the pattern L (same node ids) with at most *max_darts*
    darts and every component meeting L, one per isomorphism class fixing L's darts.

    L's arcs must be labelled by dimensions and form partial involutions (at most one
    i-arc per node and i, symmetric); otherwise nothing is produced.  New darts are
    named ``z0, z1, …`` (skipping names L uses), numbered when first reached in a fixed
    slot order, so each class comes out once.  *limit* stops after that many maps.

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> from gmaprewrite.gmap.constraints import is_gmap
    >>> maps = list(completions(Graph(["d"]), 2, 4))
    >>> len(maps), all(is_gmap(G, 2) for G in maps)
    (60, True)
    >>> len(list(completions(Graph(["d"]), 2, 4, limit=5)))
    5
    """
    order = list(L.nodes)
    idx = {x: k for k, x in enumerate(order)}
    alpha: list[dict[int, int]] = [{} for _ in range(n + 1)]
    for _e, s, t, lab in L.arc_items():
        if not isinstance(lab, int) or isinstance(lab, bool) or not 0 <= lab <= n:
            return
        a, b = idx[s], idx[t]
        for x, y in ((a, b), (b, a)):
            if alpha[lab].get(x, y) != y:
                return
            alpha[lab][x] = y
    count = [len(order)]
    produced = [0]
    taken = {str(x) for x in order}
    fresh: list[str] = []
    k = 0
    while len(fresh) < max(0, max_darts - len(order)):
        if f"z{k}" not in taken:
            fresh.append(f"z{k}")
        k += 1

    def consistent() -> bool:
        for i in range(n + 1):
            for j in range(i + 2, n + 1):
                ai, aj = alpha[i], alpha[j]
                for d, x in ai.items():
                    y = aj.get(x)
                    if y is None:
                        continue
                    z = ai.get(y)
                    if z is None:
                        continue
                    w = aj.get(d)
                    if w is not None and w != z:
                        return False
        return True

    def slot() -> tuple[int, int] | None:
        for d in range(count[0]):
            for i in range(n + 1):
                if d not in alpha[i]:
                    return d, i
        return None

    def go() -> Iterator[Graph]:
        if limit is not None and produced[0] >= limit:
            return
        s = slot()
        if s is None:
            names = [*order, *fresh[: count[0] - len(order)]]
            pairs = {i: [(u, v) for u, v in alpha[i].items() if u <= v] for i in range(n + 1)}
            G = gmap_graph(
                n,
                names,
                {i: [(names[u], names[v]) for u, v in pairs[i]] for i in pairs},
                check=False,
            )
            if is_gmap(G, n):
                produced[0] += 1
                yield G
            return
        d, i = s
        options = [d]
        options += [e for e in range(count[0]) if e != d and e not in alpha[i]]
        if count[0] < max_darts:
            options.append(count[0])
        for e in options:
            new = e == count[0]
            if new:
                count[0] += 1
            alpha[i][d] = e
            alpha[i][e] = d
            if consistent():
                yield from go()
            del alpha[i][d]
            if e != d:
                del alpha[i][e]
            if new:
                count[0] -= 1

    yield from go()

"""Isomorphism of partially labelled graphs (SPEC §1).

An isomorphism is a bijective morphism that preserves undefinedness, i.e. a bijection
of nodes and arcs preserving sources, targets and labels *exactly* (⊥ only onto ⊥).
:func:`find_isomorphism` returns one as a :class:`~gmaprewrite.category.Morphism` or
``None``; networkx's VF2 matcher does the node search, arcs are then paired by label.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> G = Graph.undirected("ab", [("a", "b", 0)], {"a": 1})
>>> H = Graph.undirected("xy", [("y", "x", 0)], {"y": 1})
>>> is_isomorphic(G, H)
True
>>> find_isomorphism(G, H).node("a")
'y'
>>> is_isomorphic(G, H.with_node_labels({"x": 2}))
False
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable
from typing import TYPE_CHECKING

from .graph import Graph
from .morphism import Morphism

if TYPE_CHECKING:
    import networkx as nx

# networkx is imported where it is used: importing it costs ~0.25 s of every command's
# start-up (gmaprewrite verify, check …) that never tests an isomorphism

__all__ = ["find_isomorphism", "is_isomorphic", "to_networkx"]


def to_networkx(G: Graph) -> nx.MultiDiGraph:
    """The graph as a networkx ``MultiDiGraph`` (attribute ``label``; ⊥ is ``None``).

    Arc ids become edge keys.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> nxg = to_networkx(fig7().G)
    >>> nxg.number_of_nodes(), nxg.number_of_edges(), nxg.nodes["c"]["label"]
    (3, 4, 5)
    """
    import networkx as nx

    nxg = nx.MultiDiGraph()
    for v, lab in G.node_items():
        nxg.add_node(v, label=lab)
    for e, s, t, lab in G.arc_items():
        nxg.add_edge(s, t, key=e, label=lab)
    return nxg


def _invariants(G: Graph) -> tuple[int, int, Counter, Counter]:
    return (
        len(G.nodes),
        len(G.arcs),
        Counter(lab for _, lab in G.node_items()),
        Counter(lab for _, _, _, lab in G.arc_items()),
    )


def _edge_match(d1: dict, d2: dict) -> bool:
    return Counter(a["label"] for a in d1.values()) == Counter(a["label"] for a in d2.values())


def find_isomorphism(G: Graph, H: Graph) -> Morphism | None:
    """An isomorphism ``G → H`` (SPEC §1), or ``None`` when the graphs are not isomorphic.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.examples.teaching import fig7
    >>> ex = fig7()
    >>> H = derive(ex.G, ex.rule, ex.match).H
    >>> iso = find_isomorphism(H, ex.expected_H)
    >>> iso.is_isomorphism(), find_isomorphism(H, ex.G) is None
    (True, True)
    """
    try:
        if _invariants(G) != _invariants(H):
            return None
    except TypeError:  # unhashable label values cannot be counted: skip the shortcut
        pass
    from networkx.algorithms.isomorphism import MultiDiGraphMatcher

    matcher = MultiDiGraphMatcher(
        to_networkx(G),
        to_networkx(H),
        node_match=lambda a, b: a["label"] == b["label"],
        edge_match=_edge_match,
    )
    for vmap in matcher.isomorphisms_iter():
        amap = _pair_arcs(G, H, vmap)
        if amap is not None:
            return Morphism(G, H, vmap, amap)
    return None


def _pair_arcs(G: Graph, H: Graph, vmap: dict[Hashable, Hashable]) -> dict | None:
    pool: dict[tuple[Hashable, Hashable, object], list[Hashable]] = {}
    for e, s, t, lab in H.arc_items():
        pool.setdefault((s, t, lab), []).append(e)
    amap = {}
    for e, s, t, lab in G.arc_items():
        cands = pool.get((vmap[s], vmap[t], lab))
        if not cands:
            return None
        amap[e] = cands.pop()
    return amap


def is_isomorphic(G: Graph, H: Graph) -> bool:
    """True when G and H are isomorphic (labels and undefinedness respected).

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> from gmaprewrite.examples.objects import two_faces
    >>> G = Graph.undirected("ab", [("a", "b", 0)], {"a": 1})
    >>> H = Graph.undirected("uv", [("v", "u", 0)], {"v": 1})
    >>> G == H, is_isomorphic(G, H)       # == is literal, isomorphism is up to renaming
    (False, True)
    >>> is_isomorphic(two_faces(), two_faces(("pos",)))   # labels must agree exactly
    False
    """
    return find_isomorphism(G, H) is not None

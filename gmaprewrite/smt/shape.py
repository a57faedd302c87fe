"""Static analysis of a rule ``L ← K → R`` of n-topological graphs, for the encodings.

With the match fixed to darts 0..|L|−1 (L's node order), everything about the result H
that does not depend on the rest of G is decided here, in Python:

- whether *any* direct derivation can exist (:attr:`RuleShape.no_derivation`): the match
  must be an injective morphism (at most one L-arc per node and label — G-maps have one
  arc per dart and label) and the dangling condition must hold, which for G-maps is
  static: a deleted node must have an L-arc of each label, and the reverse of each;
- the arcs leaving each dart of H: for a node x of R, its R-arcs, plus the G-arc of
  label i at m(x) when x is preserved and L has no i-arc at x (that arc is not matched,
  hence kept) — so the adjacent-arc counts of H are static (:attr:`RuleShape.static`);
- unmatched darts keep all their G-arcs.

What remains symbolic (symmetry between preserved darts, ijij cycles, labels) is built
by :mod:`gmaprewrite.smt.topology` and :mod:`gmaprewrite.smt.embedding`.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> L = Graph.undirected("ab", [("a", "b", 2)])
>>> R = Graph.undirected("ab", [("a", "a", 2), ("b", "b", 2)])
>>> s = RuleShape.of(L, L.without(arcs=L.arcs), R, 2)
>>> s.no_derivation is None, s.static
(True, [])
>>> sorted(s.kept)                       # a and b keep their 0- and 1-arcs from G
[('a', 0), ('a', 1), ('b', 0), ('b', 1)]
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass, field
from numbers import Integral

from ..category.graph import Graph
from ..errors import SolverError

__all__ = ["RuleShape", "marker_rule"]

Node = Hashable

#: The node label of the topological view of a rule (a unit label: every node carries
#: it, so that a rule may delete nodes under Def 1 while labels play no role).
MARK = "•"


def _dim(lab: object) -> int | None:
    if isinstance(lab, Integral) and not isinstance(lab, bool):
        return int(lab)
    return None


def marker_rule(L: Graph, K: Graph, R: Graph, name: str | None = None):
    """The topological view of a rule: same arcs, every node labelled :data:`MARK`.

    Def 1 forbids deleting an unlabelled node, so the topological rule of Thm 1 is read
    in the totally labelled setting with one node label.
    """
    from ..category.rule import Rule

    def mark(G: Graph) -> Graph:
        return G.with_node_labels(dict.fromkeys(G.nodes, MARK))

    return Rule(mark(L), mark(K), mark(R), name=name)


@dataclass
class RuleShape:
    """Static facts about ``L ← K → R`` on n-G-maps with the match fixed (module doc)."""

    n: int
    L: Graph
    K: Graph
    R: Graph
    order: list[Node]
    index: dict[Node, int]
    deleted: list[Node]
    preserved: list[Node]
    added: list[Node]
    L_out: dict[tuple[Node, int], Node]
    R_out: dict[tuple[Node, int], list[Node]]
    kept: set[tuple[Node, int]]
    no_derivation: str | None
    static: list[str] = field(default_factory=list)

    @classmethod
    def of(cls, L: Graph, K: Graph, R: Graph, n: int) -> RuleShape:
        order = list(L.nodes)
        index = {x: k for k, x in enumerate(order)}
        deleted = [x for x in order if not K.has_node(x)]
        preserved = [x for x in order if K.has_node(x)]
        added = [x for x in R.nodes if not K.has_node(x)]
        for x in K.nodes:
            if not L.has_node(x) or not R.has_node(x):
                raise SolverError(f"K node {x!r} is not in L and R; not a rule")
        no_derivation: str | None = None
        L_out: dict[tuple[Node, int], Node] = {}
        for e, s, t, lab in L.arc_items():
            if lab is None:
                raise SolverError(
                    f"L arc {e!r} is unlabelled: it matches a G-arc of any dimension; "
                    "check each of its labellings (gmaprewrite.smt.unlabelled.arc_labellings)"
                )
            i = _dim(lab)
            if i is None or not 0 <= i <= n:
                no_derivation = f"L arc {e!r} is labelled {lab!r}: no arc of a {n}-G-map matches it"
                continue
            if (s, i) in L_out:
                no_derivation = (
                    f"L has two {i}-arcs leaving {s!r}: no injective match into a G-map "
                    "(a dart has one i-arc)"
                )
            L_out[(s, i)] = t
        if no_derivation is None:
            for x in deleted:
                for i in range(n + 1):
                    y = L_out.get((x, i))
                    if y is None:
                        no_derivation = (
                            f"deleted node {x!r} has no {i}-arc in L: its {i}-arc in G is "
                            "not matched, so the dangling condition fails for every match"
                        )
                        break
                    if y != x and L_out.get((y, i)) != x:
                        no_derivation = (
                            f"deleted node {x!r} is {i}-linked to {y!r} in L but L has no "
                            f"{i}-arc from {y!r} back to {x!r}: dangling for every match"
                        )
                        break
                if no_derivation:
                    break
        R_out: dict[tuple[Node, int], list[Node]] = {}
        static: list[str] = []
        for e, s, t, lab in R.arc_items():
            i = _dim(lab)
            if i is None or not 0 <= i <= n:
                static.append(f"R arc {e!r} is labelled {lab!r}, not a dimension 0..{n} (Def 3)")
                continue
            R_out.setdefault((s, i), []).append(t)
        kept = {(x, i) for x in preserved for i in range(n + 1) if (x, i) not in L_out}
        for x in R.nodes:
            for i in range(n + 1):
                c = len(R_out.get((x, i), ())) + ((x, i) in kept)
                if c != 1:
                    static.append(
                        f"dart {x!r} of H has {c} {i}-arcs (Def 4 adjacent arcs): "
                        + ("its R arcs and the G arc it keeps" if c > 1 else "none in R")
                    )
        return cls(
            n,
            L,
            K,
            R,
            order,
            index,
            deleted,
            preserved,
            added,
            L_out,
            R_out,
            kept,
            no_derivation,
            static,
        )

    def beta_static(self, x: Node, i: int) -> Node | None:
        """The R-target of the i-arc of x in H, or ``None`` when x keeps its G arc."""
        ts = self.R_out.get((x, i))
        return ts[0] if ts else None

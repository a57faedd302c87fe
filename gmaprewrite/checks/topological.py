"""Theorem 1: syntactic conditions of topological consistency preservation (SPEC §6).

A rule ``L ← K → R`` of n-topological graphs whose three graphs satisfy

- **symmetry** — L, K and R are undirected n-topological graphs;
- **adjacent arcs** — a *preserved* node (of K) is the source of arcs with the same
  labels in L and in R; a *removed* node (L − K) and an *added* node (R − K) is the
  source of exactly one arc of each label 0..n;
- **cycles**, for every 0 ≤ i, i + 2 ≤ j ≤ n — an added node is the source of an
  ijij-cycle in R; a preserved node that starts an ijij-cycle in L starts one in R; a
  preserved node that starts no ijij-cycle in L has the same i-arcs and j-arcs in L
  and in R;

transforms every n-G-map into an n-G-map along every injective match, and the
dangling condition then always holds (the paper's remark after Theorem 1).

Two readings are made precise here, both on the safe side:

- "the same labels" is compared *with multiplicity*: a preserved node with one 0-arc
  in L and two in R has the same *set* of labels but would leave two 0-arcs in H;
- "the same i-arcs" compares the arc *ends* (label and target): deleting the arc
  v –i– w and adding a new arc v –i– w leaves v's i-neighbour unchanged, exactly as
  preserving the arc does.

:func:`theorem1_violations` returns one :class:`~gmaprewrite.errors.Violation` per
failure, naming the condition (``"Thm 1 symmetry"``, ``"Thm 1 adjacent arcs"``,
``"Thm 1 cycle"``), the clause, the rule nodes, the labels or the cycle, and a sentence
with the fix.  It accepts a :class:`~gmaprewrite.category.Rule` of n-topological
graphs (labels, if any, are ignored) or a
:class:`~gmaprewrite.schemes.RuleScheme` (its ``.rule``, read structurally).

Examples
--------
Paper Fig 15(a): a 0-arc added between e and h, which keep their old 0-arcs:

>>> from gmaprewrite.category import Graph, Rule
>>> L = Graph(["e", "h"])
>>> R = Graph.undirected(["e", "h"], [("e", "h", 0)])
>>> vs = theorem1_violations(Rule(L, L, R), 2)
>>> print(vs[0])
[Thm 1 adjacent arcs / preserved node] preserved node e is the source of arcs labelled ∅ in L but 0 in R: its image keeps its own unmatched 0-arc next to the new one; match that arc in L (to delete or keep it) or do not add one in R
>>> satisfies_theorem1(Rule(L, L, L), 2)
True
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

from ..category.graph import Graph
from ..category.rule import Rule
from ..errors import GmapRewriteError, Violation
from ..gmap.constraints import cycle_ends, has_ijij_cycle
from ..gmap.topological import topological_violations
from ._common import cycle_word, fmt, label_counts, names, sorted_nodes, targets

__all__ = [
    "TopologicalRule",
    "adjacent_arcs_violations",
    "cycle_condition_violations",
    "satisfies_theorem1",
    "symmetry_condition_violations",
    "theorem1_violations",
    "topological_rule",
]


@dataclass(frozen=True)
class TopologicalRule:
    """``L ← K → R`` of n-topological graphs read structurally: K ⊆ L and K ⊆ R by node
    and arc ids, node labels ignored.

    The paper's topological rules (§4) leave nodes unlabelled; under Def 1 an unlabelled
    node cannot be deleted or added, so such rules are not :class:`Rule` values.  This
    is what Thm 1 reads: any object with graphs ``L``, ``K``, ``R`` will do.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, is_rule
    >>> from gmaprewrite.gmap import gmap_graph
    >>> L, K, R = gmap_graph(2, "ab", {0: ["ab"]}), Graph(["a"]), gmap_graph(2, "a", {})
    >>> is_rule(L, K, R)                   # Def 1: the unlabelled dart b cannot be deleted
    False
    >>> theorem1_violations(TopologicalRule(L, K, R), 2)      # Thm 1 reads the structure only
    []
    """

    L: Graph
    K: Graph
    R: Graph
    name: str | None = None

    @property
    def deleted_nodes(self) -> frozenset[Any]:
        return frozenset(v for v in self.L.nodes if not self.K.has_node(v))

    @property
    def added_nodes(self) -> frozenset[Any]:
        return frozenset(v for v in self.R.nodes if not self.K.has_node(v))


def _deleted(rule: Any) -> list[Any]:
    return [v for v in rule.L.nodes if not rule.K.has_node(v)]


def _added(rule: Any) -> list[Any]:
    return [v for v in rule.R.nodes if not rule.K.has_node(v)]


def topological_rule(rule: Any, dimension: int | None = None) -> tuple[Any, int]:
    """``(rule of n-topological graphs, n)`` from a Rule (with *dimension*) or a RuleScheme.

    For a scheme this is its rule on terms (:attr:`RuleScheme.rule`); Thm 1 reads only
    its nodes and arcs.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> r, n = topological_rule(load_library()["fold_edge"])
    >>> n, sorted(r.added_nodes)
    (2, ['u', 'v'])
    """
    # The unlabelled L, K, R of a scheme are not a Def 1 rule when the scheme adds
    # nodes (added nodes unlabelled in R but not in K), so the scheme's own rule
    # (labels are terms) is used: Thm 1 reads only nodes and arcs.
    srule = getattr(rule, "rule", None)
    if isinstance(srule, Rule) and hasattr(rule, "dimension"):
        n = rule.dimension if dimension is None else dimension
        return srule, int(n)
    if all(isinstance(getattr(rule, x, None), Graph) for x in ("L", "K", "R")):
        if dimension is None:
            raise GmapRewriteError(
                "Theorem 1 needs the dimension n of a plain rule: pass dimension=n"
            )
        return rule, int(dimension)
    raise GmapRewriteError(
        f"Theorem 1 checks a Rule, a TopologicalRule or a RuleScheme, not {type(rule).__name__}"
    )


def _labels(c: Counter[int]) -> str:
    if not c:
        return "∅"
    return " ".join(" ".join([str(i)] * k) for i, k in sorted(c.items()))


def symmetry_condition_violations(rule: Any, n: int) -> list[Violation]:
    """The symmetry condition of Thm 1: L, K, R are undirected n-topological graphs.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Rule
    >>> G = Graph(["a", "b"], {"ab": ("a", "b")}, arc_labels={"ab": 0})
    >>> [(v.clause, v.elements) for v in symmetry_condition_violations(Rule(G, G, G), 2)]
    [('L', ('a', 'b')), ('K', ('a', 'b')), ('R', ('a', 'b'))]
    """
    out: list[Violation] = []
    for side, G in (("L", rule.L), ("K", rule.K), ("R", rule.R)):
        for v in topological_violations(G, n):
            arc = dict(v.details).get("arc")
            out.append(
                Violation(
                    "Thm 1 symmetry",
                    f"in {side}: {v.message}",
                    v.elements,
                    clause=side,
                    details=(("graph", side), ("arc", arc)),
                )
            )
        for v in G.symmetry_violations():
            (e,) = v.elements
            s, t = G.ends(e)
            lab = G.arc_label(e)
            out.append(
                Violation(
                    "Thm 1 symmetry",
                    f"in {side}: the {fmt(lab)}-arc from {fmt(s)} to {fmt(t)} has no reverse "
                    f"arc; rule graphs are undirected: link {fmt(s)} –{fmt(lab)}– {fmt(t)} "
                    "both ways",
                    (s, t),
                    clause=side,
                    details=(("graph", side), ("arc", e), ("label", lab)),
                )
            )
    return out


def adjacent_arcs_violations(rule: Any, n: int) -> list[Violation]:
    """The adjacent arcs condition of Thm 1 (clauses ``preserved node``, ``removed node``,
    ``added node``).

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> L = Graph.undirected(["e", "f"], [("e", "f", 0)])
    >>> R = Graph.undirected(["e"], [("e", "e", 0)])
    >>> [(v.clause, v.elements) for v in adjacent_arcs_violations(
    ...     TopologicalRule(L, Graph(["e"]), R), 2)]
    [('removed node', ('f',))]
    """
    L, K, R = rule.L, rule.K, rule.R
    out: list[Violation] = []
    for v in K.nodes:
        cl, cr = label_counts(L, v), label_counts(R, v)
        if cl == cr:
            continue
        only_l = cl - cr
        only_r = cr - cl
        if only_r and not only_l:
            lbl = ", ".join(map(str, sorted(only_r)))
            why = (
                f"its image keeps its own unmatched {lbl}-arc next to the new one; match that "
                "arc in L (to delete or keep it) or do not add one in R"
            )
        elif only_l and not only_r:
            lbl = ", ".join(map(str, sorted(only_l)))
            why = (
                f"its image would be left without a {lbl}-arc; a preserved node keeps one arc "
                "of each matched label (link it anew in R, possibly to itself)"
            )
        else:
            why = "give it the same labels on both sides"
        out.append(
            Violation(
                "Thm 1 adjacent arcs",
                f"preserved node {fmt(v)} is the source of arcs labelled {_labels(cl)} in L "
                f"but {_labels(cr)} in R: {why}",
                (v,),
                clause="preserved node",
                details=(
                    ("node", v),
                    ("labels_L", tuple(sorted(cl.elements()))),
                    ("labels_R", tuple(sorted(cr.elements()))),
                ),
            )
        )
    for side, G, nodes, clause, verb in (
        ("L", L, _deleted(rule), "removed node", "removed"),
        ("R", R, _added(rule), "added node", "added"),
    ):
        for v in sorted_nodes(G, nodes):
            c = label_counts(G, v)
            missing = [i for i in range(n + 1) if c[i] == 0]
            several = [i for i in range(n + 1) if c[i] > 1]
            extra = sorted(i for i in c if not 0 <= i <= n)
            if not (missing or several or extra):
                continue
            parts = []
            if missing:
                parts.append(" and ".join(f"no {i}-arc" for i in missing))
            if several:
                parts.append(" and ".join(f"several {i}-arcs" for i in several))
            if extra:
                parts.append(f"arcs labelled {', '.join(map(str, extra))} beyond 0..{n}")
            if verb == "removed":
                fix = (
                    "match all its arcs in L, or the arcs of its image left unmatched would dangle"
                )
            else:
                fix = "link it in R to exactly one node (possibly itself) per dimension"
            out.append(
                Violation(
                    "Thm 1 adjacent arcs",
                    f"{verb} node {fmt(v)} has {' and '.join(parts)} in {side}; "
                    f"{'an' if verb[0] in 'aeiou' else 'a'} {verb} node must be the source of exactly one arc of each label 0..{n}: {fix}",
                    (v,),
                    clause=clause,
                    details=(
                        ("node", v),
                        ("missing", tuple(missing)),
                        ("several", tuple(several)),
                        ("labels", tuple(sorted(c.elements()))),
                    ),
                )
            )
    return out


def _path(G: Graph, v: Any, i: int, j: int) -> str:
    """Where the path i j i j from *v* goes (first arc at each step)."""
    x = v
    for step, k in enumerate((i, j, i, j)):
        nxt = targets(G, x, k)
        if not nxt:
            done = " ".join(map(str, (i, j, i, j)[:step]))
            after = f" after {done}" if done else ""
            return f"the path {i} {j} {i} {j} from {fmt(v)} stops{after} at {fmt(x)}, which has no {k}-arc"
        x = nxt[0]
    ends = cycle_ends(G, v, i, j)
    return f"the path {i} {j} {i} {j} from {fmt(v)} ends at {names(ends)}"


def _arc_change(L: Graph, R: Graph, v: Any, k: int) -> str:
    def side(G: Graph) -> str:
        ts = targets(G, v, k)
        return "none" if not ts else f"to {names(ts)}"

    return f"its {k}-arc changes ({side(L)} in L, {side(R)} in R)"


def cycle_condition_violations(rule: Any, n: int) -> list[Violation]:
    """The cycle condition of Thm 1, for every 0 ≤ i, i + 2 ≤ j ≤ n (clauses
    ``added node``, ``preserved node, cycle in L``, ``preserved node, no cycle in L``).

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Rule
    >>> L = Graph.undirected(["e", "f"], [("e", "f", 0)])
    >>> R = Graph.undirected(["e", "f"], [("e", "e", 0), ("f", "f", 0)])
    >>> [(v.clause, v.elements) for v in cycle_condition_violations(Rule(L, Graph("ef"), R), 2)]
    [('preserved node, no cycle in L', ('e',)), ('preserved node, no cycle in L', ('f',))]
    """
    L, K, R = rule.L, rule.K, rule.R
    out: list[Violation] = []
    added = _added(rule)
    for i in range(n + 1):
        for j in range(i + 2, n + 1):
            word = cycle_word(i, j)
            base = (("i", i), ("j", j), ("cycle", word))
            for v in added:
                if has_ijij_cycle(R, v, i, j):
                    continue
                out.append(
                    Violation(
                        "Thm 1 cycle",
                        f"added node {fmt(v)} is not the source of a {word}-cycle in R "
                        f"({_path(R, v, i, j)}); all its arcs come from R, so add the arcs "
                        f"closing (α{i} α{j})² at {fmt(v)} in R",
                        (v,),
                        clause="added node",
                        details=(("node", v), *base),
                    )
                )
            for v in K.nodes:
                if has_ijij_cycle(L, v, i, j):
                    if has_ijij_cycle(R, v, i, j):
                        continue
                    out.append(
                        Violation(
                            "Thm 1 cycle",
                            f"preserved node {fmt(v)} is the source of a {word}-cycle in L but "
                            f"not in R ({_path(R, v, i, j)}); its {i}- and {j}-arcs are all in "
                            f"the rule, so R must close the {word}-cycle at {fmt(v)} too",
                            (v,),
                            clause="preserved node, cycle in L",
                            details=(("node", v), *base),
                        )
                    )
                    continue
                changed = [k for k in (i, j) if targets(L, v, k) != targets(R, v, k)]
                if not changed:
                    continue
                what = " and ".join(_arc_change(L, R, v, k) for k in changed)
                out.append(
                    Violation(
                        "Thm 1 cycle",
                        f"preserved node {fmt(v)} starts no {word}-cycle in L (the cycle is only "
                        f"partly matched) but {what}; that could break the "
                        f"{word}-cycle of its image: match the whole {word}-cycle in L, or "
                        f"keep its {i}- and {j}-arcs",
                        (v,),
                        clause="preserved node, no cycle in L",
                        details=(("node", v), ("changed", tuple(changed)), *base),
                    )
                )
    return out


def theorem1_violations(rule: Any, dimension: int | None = None) -> list[Violation]:
    """Every failure of the conditions of topological consistency preservation (Thm 1).

    Parameters
    ----------
    rule
        A :class:`~gmaprewrite.category.Rule` of n-topological graphs (node labels are
        ignored), or a :class:`~gmaprewrite.schemes.RuleScheme` (its topology).
    dimension
        n; required for a plain rule, defaults to the scheme's dimension.

    Returns
    -------
    list[Violation]
        In order: symmetry, adjacent arcs, cycles; empty when the rule is safe.  With
        a symmetry failure the other conditions are not evaluated (they read arcs
        as undirected links).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> theorem1_violations(load_library()["loop_subdivision"])
    []
    """
    r, n = topological_rule(rule, dimension)
    out = symmetry_condition_violations(r, n)
    if out:
        return out
    return adjacent_arcs_violations(r, n) + cycle_condition_violations(r, n)


def satisfies_theorem1(rule: Any, dimension: int | None = None) -> bool:
    """True when the rule satisfies the conditions of Thm 1.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> satisfies_theorem1(load_library()["flip_flap"])
    True
    """
    return not theorem1_violations(rule, dimension)

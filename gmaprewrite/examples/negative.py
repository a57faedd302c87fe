"""The paper's negative examples: rules that break Theorems 1, 2 and 4 or Lemma 2.

Each function returns a :class:`NegativeExample`: the rule (or rule scheme), the object
G it is applied to, the match, and the condition the paper names — so a checker can be
tested against the paper and a teacher can show what goes wrong when the rule is
applied anyway.

=========  ===============================================  ===================================
figure     what the rule does                               condition the paper names
=========  ===============================================  ===================================
Fig 15a    adds a 0-arc between e and h                      Thm 1 adjacent arcs (preserved)
Fig 15b    removes f without its 1- and 2-arcs               Thm 1 adjacent arcs (removed)
Fig 16a    adds o and p without their 0202-cycle             Thm 1 cycle (added node)
Fig 16b    removes one 0-arc of a partly matched 0202-cycle  Thm 1 cycle (preserved, no cycle)
Fig 20     relabels one dart of the vertex B                 Thm 2 full match
Fig 22a    adds a vertex with two positions                  Thm 2 embedding consistency
Fig 22b    extends two vertices without matching them        Thm 2 labelling of extended orbits
Fig 35     removes an edge keeping both face colours         Thm 4 embedding consistency
Fig 40     stretches the triangle (face_stretch)             Lemma 2 non-overlap
=========  ===============================================  ===================================

:func:`lemma3_gap` is not in the paper: a scheme that passes the paper's conditions of
Theorem 4 on a non-overlapping match and still has no instance (see
:mod:`gmaprewrite.checks.schemes`).

The figures did not survive text extraction; the rules are rebuilt from the text on
the SPEC §10 object (:func:`~gmaprewrite.examples.objects.two_faces`: its darts e, f, g,
h are the inner edge, e–0–f, g–0–h, e–2–g, f–2–h, as in the figures' fragments).

**Topological examples** (Figs 15, 16) label every node and dart with the flat label
:data:`DART`: under Def 1 an unlabelled node can be neither deleted nor added, and the
paper's topological graphs carry no node information, so one constant label plays
"no information" while keeping every rule a rule and every DPO step defined.

**Consequences.**  In dimension 2 a rule that changes the 0- or 2-arc of a node whose
0202-cycle it does not match also breaks the third cycle clause of Thm 1 at that node.
The paper names the first cause; the checker also reports the consequence, listed in
:attr:`NegativeExample.consequences` with the reason in :attr:`NegativeExample.note`.

Examples
--------
>>> ex = fig15a()
>>> ex.condition, ex.clause, ex.nodes
('Thm 1 adjacent arcs', 'preserved node', ('e', 'h'))
>>> sorted(NEGATIVE_EXAMPLES)
['15a', '15b', '16a', '16b', '20', '22a', '22b', '35', '40']
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..category.graph import Graph
from ..category.labels import Labels
from ..category.rule import Rule
from ..data.paper import Point, Vector
from ..gmap.constraints import GMapGraph
from ..gmap.orbit_type import Embedding
from .objects import COL, POS, TWO_FACES_POINTS, two_faces

__all__ = [
    "DART",
    "NEGATIVE_EXAMPLES",
    "NegativeExample",
    "fig15a",
    "fig15b",
    "fig16a",
    "fig16b",
    "fig20",
    "fig22a",
    "fig22b",
    "fig35",
    "fig40",
    "fig40_square",
    "lemma3_gap",
    "swapped_mix",
]

#: The one flat node label of the topological examples ("a dart, nothing more").
DART = "•"

_B = TWO_FACES_POINTS["B"]
_C = TWO_FACES_POINTS["C"]
#: The new position of Fig 20 (B translated to F) and the two positions F, G of Fig 22.
F = Point(-1, 1)
G_POINT = Point(1, 0)


@dataclass(frozen=True)
class NegativeExample:
    """A rule of the paper that breaks a condition, with where it is applied.

    Attributes
    ----------
    figure
        ``"15a"``, ``"20"``...
    title
        What the rule does.
    rule
        A :class:`~gmaprewrite.category.Rule` (Figs 15–22, labels :data:`DART` or
        ``Labels(pos=...)``) or a :class:`~gmaprewrite.schemes.RuleScheme` (Figs 35, 40).
    dimension, embeddings
        n and the embeddings of the rule and of G.
    G
        The object (a literal G-map).
    match
        ``{rule node: dart}``: the match (Figs 15–22) or the kernel match / hooks
        (Figs 35, 40).
    condition, clause
        The condition the paper names, as the checkers name it.
    nodes
        The rule nodes the paper names.
    consequences
        Further ``(condition, clause)`` pairs the checker reports too (see module doc).
    params
        Rule parameters (Fig 40's vector).
    note
        Why the rule breaks the condition, and what the consequences are.

    Examples
    --------
    >>> ex = NEGATIVE_EXAMPLES["15a"]()
    >>> ex.figure, ex.title
    ('15a', 'adds a 0-arc between e and h without matching their 0-arcs')
    >>> ex.consequences, ex.gmap().dimension
    ((('Thm 1 cycle', 'preserved node, no cycle in L'),), 2)
    """

    figure: str
    title: str
    rule: Any
    dimension: int
    embeddings: tuple[Embedding, ...]
    G: Graph
    match: Mapping[Hashable, Hashable]
    condition: str
    clause: str | None
    nodes: tuple[Hashable, ...]
    consequences: tuple[tuple[str, str | None], ...] = ()
    params: Mapping[str, Any] = field(default_factory=dict)
    note: str = ""

    def gmap(self) -> GMapGraph:
        """G as a validated (embedded) G-map."""
        return GMapGraph(self.G, self.dimension, self.embeddings)


def _dart_object() -> Graph:
    G = two_faces(())
    return G.with_node_labels(dict.fromkeys(G.nodes, DART))


def _topo(nodes: list[str], edges: list[tuple[str, str, int]]) -> Graph:
    return Graph.undirected(nodes, edges, dict.fromkeys(nodes, DART))


def _topo_rule(L: Graph, R: Graph, name: str) -> Rule:
    return Rule.from_sides(L, R, name)


def fig15a() -> NegativeExample:
    """Fig 15(a): a 0-arc added between e and h, which keep their old 0-arcs.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_gmap
    >>> ex = fig15a()
    >>> is_gmap(derive(ex.G, ex.rule, ex.match).H, 2)
    False
    """
    L = _topo(["e", "h"], [])
    R = _topo(["e", "h"], [("e", "h", 0)])
    return NegativeExample(
        "15a",
        "adds a 0-arc between e and h without matching their 0-arcs",
        _topo_rule(L, R, "fig15a"),
        2,
        (),
        _dart_object(),
        {"e": "e", "h": "h"},
        "Thm 1 adjacent arcs",
        "preserved node",
        ("e", "h"),
        consequences=(("Thm 1 cycle", "preserved node, no cycle in L"),),
        note="e and h have no arc in L and a 0-arc in R; in H they keep their 0-arcs to f "
        "and g and get the new one. Changing their 0-arcs without matching their 0202-cycles "
        "also breaks the third cycle clause.",
    )


def fig15b() -> NegativeExample:
    """Fig 15(b): f removed without its 1- and 2-arcs (the DPO step is refused: dangling).

    Examples
    --------
    >>> from gmaprewrite.category import derivation_violations
    >>> ex = fig15b()
    >>> sorted({v.condition for v in derivation_violations(ex.G, ex.rule, ex.match)})
    ['dangling']
    """
    L = _topo(["e", "f"], [("e", "f", 0)])
    R = _topo(["e"], [("e", "e", 0)])
    return NegativeExample(
        "15b",
        "removes f without matching its 1-arc and 2-arc",
        _topo_rule(L, R, "fig15b"),
        2,
        (),
        _dart_object(),
        {"e": "e", "f": "f"},
        "Thm 1 adjacent arcs",
        "removed node",
        ("f",),
        consequences=(("Thm 1 cycle", "preserved node, no cycle in L"),),
        note="f is removed with its 0-arc only: its 1-arc (to d) and 2-arc (to h) would "
        "dangle. e keeps a 0-arc (a loop) so that only f breaks the adjacent arcs condition; "
        "changing e's 0-arc without its 0202-cycle breaks the third cycle clause.",
    )


def fig16a() -> NegativeExample:
    """Fig 16(a): o and p inserted in the 2-link e–g without their 0202-cycle.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_gmap
    >>> ex = fig16a()
    >>> is_gmap(derive(ex.G, ex.rule, ex.match).H, 2)
    False
    """
    L = _topo(["e", "g"], [("e", "g", 2)])
    R = _topo(
        ["e", "g", "o", "p"],
        [("e", "o", 2), ("o", "p", 0), ("p", "g", 2), ("o", "o", 1), ("p", "p", 1)],
    )
    return NegativeExample(
        "16a",
        "adds two nodes o and p without their 0202-cycle",
        _topo_rule(L, R, "fig16a"),
        2,
        (),
        _dart_object(),
        {"e": "e", "g": "g"},
        "Thm 1 cycle",
        "added node",
        ("o", "p"),
        consequences=(("Thm 1 cycle", "preserved node, no cycle in L"),),
        note="o and p get all their arcs but the path 0 2 0 2 from o runs into g, whose "
        "0-arc is not in R. An added node is only linked to nodes whose arcs change, and "
        "those (e, g) start no 0202-cycle in L: the third cycle clause fails at them too.",
    )


def fig16b() -> NegativeExample:
    """Fig 16(b): the 0-arc e–f of a 0202-cycle removed, the cycle only partly matched.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_gmap
    >>> ex = fig16b()
    >>> is_gmap(derive(ex.G, ex.rule, ex.match).H, 2)
    False
    """
    L = _topo(["e", "f"], [("e", "f", 0)])
    R = _topo(["e", "f"], [("e", "e", 0), ("f", "f", 0)])
    return NegativeExample(
        "16b",
        "removes the 0-arc of a partly matched 0202-cycle",
        _topo_rule(L, R, "fig16b"),
        2,
        (),
        _dart_object(),
        {"e": "e", "f": "f"},
        "Thm 1 cycle",
        "preserved node, no cycle in L",
        ("e", "f"),
        note="e and f keep one 0-arc each (loops), so the adjacent arcs condition holds, "
        "but their 0202-cycle through g and h is not in L: in H it is broken.",
    )


def _pos(v: Any) -> Labels:
    return Labels(pos=v)


def fig20() -> NegativeExample:
    """Fig 20: the dart e of vertex B relabelled to F alone.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_embedded_gmap
    >>> ex = fig20()
    >>> is_embedded_gmap(derive(ex.G, ex.rule, ex.match).H, 2, ex.embeddings)
    False
    """
    L = Graph(["e"], node_labels={"e": _pos(_B)})
    R = Graph(["e"], node_labels={"e": _pos(F)})
    return NegativeExample(
        "20",
        "translates one dart of a vertex (e: B → F)",
        Rule.from_sides(L, R, "fig20"),
        2,
        (POS,),
        two_faces(("pos",)),
        {"e": "e"},
        "Thm 2 full match",
        "pos",
        ("e",),
        note="e is relabelled but its vertex orbit is not matched: c, g and i keep B.",
    )


def fig22a() -> NegativeExample:
    """Fig 22(a): the inner edge e–f folded with a new vertex {o, p, q, r} carrying two
    positions F and G.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_embedded_gmap
    >>> ex = fig22a()
    >>> is_embedded_gmap(derive(ex.G, ex.rule, ex.match).H, 2, ex.embeddings)
    False
    """
    inner = {"e": _B, "g": _B, "f": _C, "h": _C}
    L = Graph.undirected(
        ["e", "f", "g", "h"],
        [("e", "f", 0), ("g", "h", 0), ("e", "g", 2), ("f", "h", 2)],
        {v: _pos(p) for v, p in inner.items()},
    )
    new = {"o": F, "q": F, "p": G_POINT, "r": G_POINT}
    R = Graph.undirected(
        ["e", "f", "g", "h", "o", "p", "q", "r"],
        [
            ("e", "o", 0),
            ("o", "p", 1),
            ("p", "f", 0),
            ("g", "q", 0),
            ("q", "r", 1),
            ("r", "h", 0),
            ("e", "g", 2),
            ("f", "h", 2),
            ("o", "q", 2),
            ("p", "r", 2),
        ],
        {**{v: _pos(p) for v, p in inner.items()}, **{v: _pos(p) for v, p in new.items()}},
    )
    return NegativeExample(
        "22a",
        "adds a vertex (o, p, q, r) embedded with two positions F and G",
        Rule.from_sides(L, R, "fig22a"),
        2,
        (POS,),
        two_faces(("pos",)),
        {v: v for v in "efgh"},
        "Thm 2 embedding consistency",
        "R",
        ("o", "p", "q", "r"),
        note="o, p, q, r form one ⟨1 2⟩-orbit of R labelled F (o, q) and G (p, r).",
    )


def fig22b() -> NegativeExample:
    """Fig 22(b): a half-edge u–v sewn by α2 to b–d, u and v positioned F and G while the
    vertices of b and d (A and C) are not matched.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.gmap import is_embedded_gmap
    >>> ex = fig22b()
    >>> is_embedded_gmap(derive(ex.G, ex.rule, ex.match).H, 2, ex.embeddings)
    False
    """
    L = Graph.undirected(["b", "d"], [("b", "d", 0), ("b", "b", 2), ("d", "d", 2)])
    R = Graph.undirected(
        ["b", "d", "u", "v"],
        [
            ("b", "d", 0),
            ("b", "u", 2),
            ("d", "v", 2),
            ("u", "v", 0),
            ("u", "u", 1),
            ("v", "v", 1),
        ],
        {"u": _pos(F), "v": _pos(G_POINT)},
    )
    return NegativeExample(
        "22b",
        "adds a half-edge u–v positioned F, G to the unmatched vertices of b and d",
        Rule.from_sides(L, R, "fig22b"),
        2,
        (POS,),
        two_faces(("pos",)),
        {"b": "b", "d": "d"},
        "Thm 2 labelling of extended orbits",
        "pos",
        ("b", "d"),
        note="u joins the vertex of b (labelled A in G) with F, v the vertex of d (C) "
        "with G; b and d are unlabelled in L, so the old values are never matched.",
    )


def fig35() -> NegativeExample:
    """Fig 35: the edge removal that keeps both face colours (library
    ``remove_edge_inconsistent``), matched on the inner edge of the SPEC object.

    >>> fig35().rule.name
    'remove_edge_inconsistent'

    Examples
    --------
    >>> from gmaprewrite.errors import InstantiationError
    >>> from gmaprewrite.schemes.instantiate import instantiate
    >>> ex = fig35()
    >>> ex.rule.name, ex.condition, ex.nodes
    ('remove_edge_inconsistent', 'Thm 4 embedding consistency', ('c', 'i'))
    >>> try:
    ...     instantiate(ex.rule, ex.gmap(), ex.match)
    ... except InstantiationError as exc:
    ...     print(exc.violations[0].condition, exc.violations[0].elements)
    Def 11 propagation ('c', 'i')
    """
    from ..schemes.library import load_library

    return NegativeExample(
        "35",
        "removes the edge between two faces, keeping e.col on c, d and g.col on i, j",
        load_library()["remove_edge_inconsistent"],
        2,
        (COL,),
        two_faces(("col",)),
        {v: v for v in "cdefghij"},
        "Thm 4 embedding consistency",
        "R",
        ("c", "i"),
        note="in R, c–1–i and d–1–j put c, i (and d, j) in one face labelled e.col and "
        "g.col: the instance has no propagation (Def 11).",
    )


def fig40() -> NegativeExample:
    """Fig 40: face stretching matched on two edges of the triangle, which share the top
    vertex A (kernel match by hooks o ↦ a, q ↦ d, hence r ↦ b in the vertex of a).

    >>> fig40().match
    {'o': 'a', 'q': 'd'}

    Examples
    --------
    >>> from gmaprewrite.errors import InstantiationError
    >>> from gmaprewrite.schemes.instantiate import instantiate
    >>> ex = fig40()
    >>> ex.match, ex.condition
    ({'o': 'a', 'q': 'd'}, 'Lemma 2 non-overlap')
    >>> try:
    ...     instantiate(ex.rule, ex.gmap(), ex.match, ex.params)
    ... except InstantiationError as exc:
    ...     print(exc.violations[0].condition, exc.violations[0].elements)
    Lemma 2 non-overlap ('o', 'r')
    """
    from ..schemes.library import load_library

    return NegativeExample(
        "40",
        "stretches the triangle: both matched edges end at the top vertex A",
        load_library()["face_stretch"],
        2,
        (POS,),
        two_faces(("pos",)),
        {"o": "a", "q": "d"},
        "Lemma 2 non-overlap",
        "pos",
        ("o", "r"),
        params={"v": Vector(1, 0)},
        note="o ↦ a and r ↦ b are in different ⟨1 2⟩-orbits of L but in the vertex A of "
        "G: A would get A − v and A + v.",
    )


def fig40_square() -> NegativeExample:
    """The positive counterpart of Fig 40 (Fig 39): face stretching on the square,
    o ↦ g, q ↦ m — no overlap (``condition`` is empty).

    >>> fig40_square().condition
    ''

    Examples
    --------
    >>> from gmaprewrite.schemes.instantiate import apply_scheme
    >>> ex = fig40_square()
    >>> ex.condition, ex.match
    ('', {'o': 'g', 'q': 'm'})
    >>> H = apply_scheme(ex.rule, ex.gmap(), ex.match, ex.params).H
    >>> H.node_label("g")["pos"], H.node_label("m")["pos"]
    (Point(-1, 1), Point(1, 0))
    """
    ex = fig40()
    return NegativeExample(
        "39",
        "stretches the square: four distinct vertices",
        ex.rule,
        2,
        (POS,),
        ex.G,
        {"o": "g", "q": "m"},
        "",
        None,
        (),
        params=ex.params,
        note="g, h, m, n are in four different vertices of G.",
    )


_SPLIT_COLOURS = """
rule split_colours
  doc "Remove the edge e-f-g-h and colour the two halves of the new face red and blue."
  dimension 2
  embedding col: <0 1> -> color
  L:
    c, d, e, f [col = e.col]
    g, h, i, j [col = g.col]
    c -1- e
    d -1- f
    e -0- f
    e -2- g
    f -2- h
    g -0- h
    g -1- i
    h -1- j
  R:
    c, i [col = red]
    d, j [col = blue]
    c -1- i
    d -1- j
end
"""


def lemma3_gap() -> NegativeExample:
    """Not in the paper: a scheme that satisfies the paper's conditions of Theorem 4, on
    a non-overlapping kernel match, whose instance does not exist.

    The edge removal of Fig 31 with R labelling c, i red and d, j blue: {c, i} and
    {d, j} are different ⟨0 1⟩-orbits of R, so R is consistent, and the labelling of
    extended orbits holds (c and d are labelled in L).  But c and d were one L-face and
    keep their 0-arcs unmatched: in R⊕m the rest of the triangle (a, b) joins them
    again, and the one new face gets red and blue.  Lemma 3 reads the consistency of
    R⊕m off that of R, which only holds for orbits the extension cannot join.

    Examples
    --------
    >>> from gmaprewrite.errors import InstantiationError
    >>> from gmaprewrite.schemes.instantiate import instantiate
    >>> ex = lemma3_gap()
    >>> try:
    ...     instantiate(ex.rule, ex.gmap(), ex.match)
    ... except InstantiationError as exc:
    ...     print(exc.violations[0].message)
    in R⊕m: darts c and d are in one ⟨0 1⟩-orbit {a, b, c, d, i, j, k, l, m, n} but col(c) = red and col(d) = blue; give every dart of the orbit the same col label
    """
    from ..schemes.rulefile import load_rules

    return NegativeExample(
        "gap",
        "an edge removal colouring the two halves of the new face differently",
        load_rules(_SPLIT_COLOURS)["split_colours"],
        2,
        (COL,),
        two_faces(("col",)),
        {v: v for v in "cdefghij"},
        "Thm 4 embedding consistency",
        "R⊕m",
        ("c", "d", "i", "j"),
        note="passes the paper's Theorem 4 and the non-overlap condition, yet R⊕m is "
        "inconsistent: the extension joins the R-faces {c, i} and {d, j} through a and b.",
    )


#: Every negative example by figure.
_SWAPPED_MIX = """
rule remove_edge_swapped
  doc "Edge removal with mix(e.col, g.col) on c, d and mix(g.col, e.col) on i, j."
  dimension 2
  embedding col: <0 1> -> color
  L:
    c, d, e, f [col = e.col]
    g, h, i, j [col = g.col]
    c -1- e
    d -1- f
    e -0- f
    e -2- g
    f -2- h
    g -0- h
    g -1- i
    h -1- j
  R:
    c, d [col = mix(e.col, g.col)]
    i, j [col = mix(g.col, e.col)]
    c -1- i
    d -1- j
end
"""


def swapped_mix() -> Any:
    """Not a negative example of the paper: the edge removal of Fig 31 whose new face is
    labelled ``mix(e.col, g.col)`` on c, d and ``mix(g.col, e.col)`` on i, j.

    Theorem 4's syntactic term equality rejects it (two terms in one R-orbit), though it
    is safe as soon as ``mix`` is commutative — the case of the paper's remark that the
    condition is sufficient, not necessary (decided semantically by
    :func:`gmaprewrite.smt.find_counterexample` with ``laws=[commutative("mix")]``).

    Examples
    --------
    >>> from gmaprewrite.checks import theorem4_violations
    >>> r = swapped_mix()
    >>> r.name, bool(theorem4_violations(r, refine=False, extension=False))
    ('remove_edge_swapped', True)
    """
    from ..schemes.rulefile import load_rules

    return load_rules(_SWAPPED_MIX)["remove_edge_swapped"]


NEGATIVE_EXAMPLES: dict[str, Callable[[], NegativeExample]] = {
    "15a": fig15a,
    "15b": fig15b,
    "16a": fig16a,
    "16b": fig16b,
    "20": fig20,
    "22a": fig22a,
    "22b": fig22b,
    "35": fig35,
    "40": fig40,
}

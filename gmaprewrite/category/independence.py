"""Parallel and sequential independence of direct derivations, Local Church–Rosser
(Habel–Plump category with relabelling; Ehrig et al., *Fundamentals of Algebraic Graph
Transformation*, §3.3 and §5.2).

Two derivations ``G ⇒r1,m1 H1`` and ``G ⇒r2,m2 H2`` are **parallel independent** when
each match factors through the other's context: there are ``i: L1 → D2`` and
``j: L2 → D1`` with ``d2 ∘ i = m1`` and ``d1 ∘ j = m2``.  The contexts D are
subgraphs of G (:func:`~gmaprewrite.category.derive` builds ``d`` as an inclusion), so
``i`` can only be m1 itself, read into D2: it fails exactly where r2

- **deletes** an element that m1 matches (*delete–use*), or
- **relabels** an element (it is unlabelled in K2 and labelled in L2, so D2 forgets the
  label, SPEC §2) whose label L1 requires (*change–use*).

There are no negative application conditions in this framework, so *produce–forbid*
cannot occur.  **Sequential independence** of ``G ⇒r1,m1 H1 ⇒r2,m2 H2`` asks for
``R1 → D2`` through the comatch m1* and ``L2 → D1`` through ``h1: D1 → H1``: the
second step uses nothing the first created or relabelled (*produce–use*,
*change–use*), and deletes or relabels nothing of the first step's right-hand side
(*use–delete*, *use–change*: done first, it would disable the first step).

**Local Church–Rosser** (Thm 5.12 of the book): parallel independent steps can be
done in either order — m2 read through D1 and h1 is a match into H1, and both orders
give isomorphic results.  :func:`church_rosser` builds both orders and compares them.

Examples
--------
Two relabellings (paper Fig 8's rule) at two different nodes commute; at one node they
conflict (each forgets the label the other needs):

>>> from gmaprewrite.category import Graph, Morphism
>>> from gmaprewrite.examples.teaching import fig8
>>> r = fig8().rule                              # b: 7 ↦ 3, next to a:1 along a –2→ b
>>> G = Graph.undirected("abxy", [("a", "b", 2), ("x", "y", 2)],
...                      {"a": 1, "b": 7, "x": 1, "y": 7})
>>> m1 = Morphism.infer(r.L, G, {"a": "a", "b": "b"})
>>> m2 = Morphism.infer(r.L, G, {"a": "x", "b": "y"})
>>> parallel_independence_violations(r, m1, r, m2)
[]
>>> cr = church_rosser(r, m1, r, m2)
>>> cr.isomorphic, print(cr.H12)
V = {a:1, b:3, x:1, y:3}; E = {a –2– b, x –2– y}
(True, None)
>>> [v.clause for v in parallel_independence_violations(r, m1, r, m1)]
['change–use', 'change–use']
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

from ..errors import DerivationError, Violation
from .derivation import Derivation, derivation_violations, derive
from .graph import Graph
from .isomorphism import is_isomorphic
from .labels import label_leq, undefined_kinds
from .morphism import Morphism
from .notation import fmt_element as _fmt
from .notation import fmt_label as _fmt_label
from .rule import Rule

__all__ = [
    "ChurchRosser",
    "church_rosser",
    "church_rosser_violations",
    "factor_through",
    "is_parallel_independent",
    "is_sequential_independent",
    "parallel_independence_violations",
    "residual_match",
    "sequential_independence_violations",
]


def _name(rule: Rule, default: str) -> str:
    return rule.name or default


def factor_through(
    m: Morphism,
    D: Graph,
    back: tuple[dict[Hashable, Hashable], dict[Hashable, Hashable]] | None = None,
) -> tuple[Morphism | None, list[tuple[str, Hashable, Hashable]]]:
    """Read the morphism ``m: L → G`` as a morphism ``L → D``: D is a subgraph of G,
    or *back* gives the preimages ``(nodes, arcs)`` of an injective ``h: D → G``.

    Returns the morphism, or ``None`` with the failures ``(kind, element of L, image)``
    where *kind* is ``"missing"`` (the image is not in D) or ``"label"`` (D does not
    carry the label that L requires).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig8
    >>> from gmaprewrite.category import derive
    >>> ex = fig8()
    >>> der = derive(ex.G, ex.rule, ex.match)
    >>> factor_through(ex.match, der.D)[1]      # D forgets b's label 7 that L needs
    [('label', 'b', 'b')]
    """
    L = m.dom
    vm: dict[Hashable, Hashable] = {}
    am: dict[Hashable, Hashable] = {}
    bad: list[tuple[str, Hashable, Hashable]] = []
    for x, lab in L.node_items():
        y = m.node(x) if back is None else back[0].get(m.node(x))
        if y is None or not D.has_node(y):
            bad.append(("missing", x, m.node(x)))
        elif not label_leq(lab, D.node_label(y)):
            bad.append(("label", x, m.node(x)))
        else:
            vm[x] = y
    for e in L.arcs:
        y = m.arc(e) if back is None else back[1].get(m.arc(e))
        if y is None or not D.has_arc(y):
            bad.append(("missing arc", e, m.arc(e)))
        elif not label_leq(L.arc_label(e), D.arc_label(y)):
            bad.append(("arc label", e, m.arc(e)))
        else:
            am[e] = y
    if bad:
        return None, bad
    return Morphism(L, D, vm, am), []


def _reasons(
    bad: list[tuple[str, Hashable, Hashable]],
    user: str,
    actor: str,
    deleted: str,
    changed: str,
    graph: Graph,
    L: Graph,
) -> list[Violation]:
    out = []
    for kind, x, y in bad:
        arc = kind.endswith("arc") or kind == "arc label"
        what = "arc" if arc else "node"
        if kind.startswith("missing"):
            out.append(
                Violation(
                    "independence",
                    f"{actor} {'deletes' if deleted != 'produce–use' else 'creates'} {what} "
                    f"{_fmt(y)}, which {user} matches with {_fmt(x)}",
                    (x, y),
                    clause=deleted,
                )
            )
        else:
            lab = L.arc_label(x) if arc else L.node_label(x)
            have = graph.arc_label(y) if arc else graph.node_label(y)
            kinds = undefined_kinds(have, lab) if have is not None else ()
            which = f" ({', '.join(map(str, kinds))})" if kinds else ""
            out.append(
                Violation(
                    "independence",
                    f"{actor} relabels {what} {_fmt(y)}{which}, whose label {_fmt_label(lab)} "
                    f"{user} requires at {_fmt(x)}",
                    (x, y),
                    clause=changed,
                )
            )
    return out


def _check_same_host(m1: Morphism, m2: Morphism) -> None:
    if m1.cod != m2.cod:
        raise DerivationError("the two matches must go into the same graph G")


def parallel_independence_violations(
    r1: Rule, m1: Morphism, r2: Rule, m2: Morphism
) -> list[Violation]:
    """Why ``G ⇒r1,m1 H1`` and ``G ⇒r2,m2 H2`` are not parallel independent (empty
    when they are).

    Each violation's clause is ``delete–use`` or ``change–use``; its elements are the
    pattern element and its image in G.  A match that does not derive is reported as
    ``no derivation`` (independence is a property of two *derivations*).

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism, Rule
    >>> L = Graph.undirected("xy", [("x", "y", 0)])
    >>> delete = Rule(L, Graph(["x", "y"]), Graph(["x", "y"]), name="unlink")
    >>> G = Graph.undirected("abc", [("a", "b", 0), ("b", "c", 0)])
    >>> m1 = Morphism.infer(L, G, {"x": "a", "y": "b"})
    >>> m2 = Morphism.infer(L, G, {"x": "b", "y": "c"})
    >>> parallel_independence_violations(delete, m1, delete, m2)     # they share b only
    []
    >>> m3 = Morphism.infer(L, G, {"x": "b", "y": "a"})
    >>> sorted({v.clause for v in parallel_independence_violations(delete, m1, delete, m3)})
    ['delete–use']
    """
    _check_same_host(m1, m2)
    G = m1.cod
    out: list[Violation] = []
    ders = []
    for k, (r, m) in enumerate(((r1, m1), (r2, m2)), 1):
        problems = derivation_violations(G, r, m)
        if problems:
            out.append(
                Violation(
                    "independence",
                    f"{_name(r, f'r{k}')} does not derive at match m{k}: {problems[0].message}",
                    (),
                    clause="no derivation",
                )
            )
        else:
            ders.append(derive(G, r, m))
    if out:
        return out
    d1, d2 = ders
    for user, actor, m, other, L in (
        (_name(r1, "r1"), _name(r2, "r2"), m1, d2, r1.L),
        (_name(r2, "r2"), _name(r1, "r1"), m2, d1, r2.L),
    ):
        _, bad = factor_through(m, other.D)
        out += _reasons(bad, user, actor, "delete–use", "change–use", other.D, L)
    return out


def is_parallel_independent(r1: Rule, m1: Morphism, r2: Rule, m2: Morphism) -> bool:
    """True when :func:`parallel_independence_violations` finds nothing.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig8
    >>> ex = fig8()
    >>> is_parallel_independent(ex.rule, ex.match, ex.rule, ex.match)
    False
    """
    return not parallel_independence_violations(r1, m1, r2, m2)


def residual_match(der1: Derivation, m2: Morphism) -> Morphism:
    """The match ``h1 ∘ j: L2 → H1`` of a second rule after the step *der1*, where
    ``j: L2 → D1`` reads m2 in the context (it exists when the steps are parallel
    independent).

    Raises
    ------
    DerivationError
        When m2 does not factor through D1 (the steps are not parallel independent).

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism, derive
    >>> from gmaprewrite.examples.teaching import fig8
    >>> r = fig8().rule
    >>> G = Graph.undirected("abxy", [("a", "b", 2), ("x", "y", 2)],
    ...                      {"a": 1, "b": 7, "x": 1, "y": 7})
    >>> der = derive(G, r, {"a": "a", "b": "b"})
    >>> str(residual_match(der, Morphism.infer(r.L, G, {"a": "x", "b": "y"})))
    '{a↦x, b↦y}'
    """
    j, bad = factor_through(m2, der1.D)
    if j is None:
        raise DerivationError(
            "the match does not survive the first step (not parallel independent): "
            + ", ".join(f"{k} {_fmt(x)}" for k, x, _ in bad)
        )
    return j.then(der1.h)


def sequential_independence_violations(der1: Derivation, r2: Rule, m2: Morphism) -> list[Violation]:
    """Why ``G ⇒ H1`` (the step *der1*) and ``H1 ⇒r2,m2 H2`` are not sequentially
    independent (empty when they are).

    Clauses: ``produce–use`` (r2 matches an element the first step created),
    ``change–use`` (… a label the first step wrote), ``use–delete`` / ``use–change`` (r2
    deletes or relabels an element of the first step's right-hand side), ``no
    derivation``.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism, Rule, derive
    >>> L = Graph(["x"], node_labels={"x": 1})
    >>> R = Graph(["x", "y"], {"xy": ("x", "y")}, {"x": 1, "y": 2}, {"xy": 0})
    >>> grow = Rule.from_sides(L, R, "grow")                   # x:1 gets a new neighbour y:2
    >>> G = Graph(["a", "b"], node_labels={"a": 1, "b": 1})
    >>> der = derive(G, grow, {"x": "a"})
    >>> sequential_independence_violations(der, grow, Morphism.infer(L, der.H, {"x": "b"}))
    []
    >>> use_new = Rule.from_sides(Graph(["y"], node_labels={"y": 2}),
    ...                           Graph(["y"], node_labels={"y": 3}), "bump")
    >>> y = der.comatch.node("y")
    >>> [v.clause for v in sequential_independence_violations(der, use_new, Morphism.infer(use_new.L, der.H, {"y": y}))]
    ['produce–use', 'use–change']
    """
    H1 = der1.H
    if m2.cod != H1:
        raise DerivationError("the second match must go into the result H1 of the first step")
    problems = derivation_violations(H1, r2, m2)
    n1, n2 = _name(der1.rule, "r1"), _name(r2, "r2")
    if problems:
        return [
            Violation(
                "independence",
                f"{n2} does not derive at its match: {problems[0].message}",
                (),
                clause="no derivation",
            )
        ]
    der2 = derive(H1, r2, m2)
    out: list[Violation] = []
    # L2 → D1 with h1 ∘ j = m2: read m2 back through the injective h1.
    back = (
        {der1.h.node(x): x for x in der1.D.nodes},
        {der1.h.arc(e): e for e in der1.D.arcs},
    )
    _, bad = factor_through(m2, der1.D, back)
    out += _reasons(bad, n2, n1, "produce–use", "change–use", der1.D, r2.L)
    # R1 → D2 with d2 ∘ i = m1*.
    _, bad = factor_through(der1.comatch, der2.D)
    out += _reasons(bad, n1, n2, "use–delete", "use–change", der2.D, der1.rule.R)
    return out


def is_sequential_independent(der1: Derivation, r2: Rule, m2: Morphism) -> bool:
    """True when :func:`sequential_independence_violations` finds nothing."""
    return not sequential_independence_violations(der1, r2, m2)


@dataclass(frozen=True, eq=False)
class ChurchRosser:
    """Both orders of two parallel independent steps (Local Church–Rosser).

    Attributes
    ----------
    first1, then2
        ``G ⇒r1 H1`` and ``H1 ⇒r2 H12`` (r2 at its residual match).
    first2, then1
        ``G ⇒r2 H2`` and ``H2 ⇒r1 H21``.
    isomorphic
        Whether H12 and H21 are isomorphic (the theorem says they are).
    """

    first1: Derivation
    then2: Derivation
    first2: Derivation
    then1: Derivation
    isomorphic: bool

    @property
    def H12(self) -> Graph:
        """The result of r1 then r2."""
        return self.then2.H

    @property
    def H21(self) -> Graph:
        """The result of r2 then r1."""
        return self.then1.H


def church_rosser(r1: Rule, m1: Morphism, r2: Rule, m2: Morphism) -> ChurchRosser:
    """Apply two parallel independent steps in both orders and compare the results.

    Raises
    ------
    DerivationError
        When the steps are not parallel independent (the violations say why).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig8
    >>> ex = fig8()
    >>> church_rosser(ex.rule, ex.match, ex.rule, ex.match)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DerivationError: the steps are not parallel independent; no Local Church–Rosser square
      - [independence / change–use] fig8 relabels node b, whose label 7 fig8 requires at b
      - [independence / change–use] fig8 relabels node b, whose label 7 fig8 requires at b
    """
    problems = parallel_independence_violations(r1, m1, r2, m2)
    if problems:
        raise DerivationError(
            "the steps are not parallel independent; no Local Church–Rosser square", problems
        )
    G = m1.cod
    a = derive(G, r1, m1)
    b = derive(G, r2, m2)
    ab = derive(a.H, r2, residual_match(a, m2))
    ba = derive(b.H, r1, residual_match(b, m1))
    return ChurchRosser(a, ab, b, ba, is_isomorphic(ab.H, ba.H))


def church_rosser_violations(r1: Rule, m1: Morphism, r2: Rule, m2: Morphism) -> list[Violation]:
    """Why the Local Church–Rosser square of two steps does not close (empty when it
    does): not parallel independent, a residual step fails, or the two orders give
    non-isomorphic results.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> ex = fig7()
    >>> [v.clause for v in church_rosser_violations(ex.rule, ex.match, ex.rule, ex.match)]
    ['delete–use', 'delete–use', 'delete–use', 'delete–use']
    """
    problems = parallel_independence_violations(r1, m1, r2, m2)
    if problems:
        return problems
    try:
        cr = church_rosser(r1, m1, r2, m2)
    except DerivationError as exc:
        return [Violation("Local Church–Rosser", exc.message, (), clause="residual")]
    if not cr.isomorphic:
        return [
            Violation(
                "Local Church–Rosser",
                f"the two orders give non-isomorphic results: {cr.H12} and {cr.H21}",
                (),
                clause="results",
            )
        ]
    return []

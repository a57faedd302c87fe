"""Lemma 2 (non-overlap): on a kernel match, and as a rule-level warning (SPEC §8).

**On a kernel match** (:func:`match_overlap_violations`): the topological extension of
a scheme along m: Lα → G overlaps when two nodes of L in different ⟨o⟩-orbits of L
end up in one ⟨o⟩-orbit of the extension; it does not when m satisfies the
non-overlap condition — v ≢L⟨o⟩ w implies m(v) ≢G⟨o⟩ m(w).  Face stretching (Fig 38)
is fine on the square and overlaps on the triangle (Fig 40), whose top vertex would
get two positions.  :func:`extension_overlap_violations` checks the definition itself
on a computed extension (L against L⊕m, K against K⊕m, R against R⊕m).

**On a rule** (:func:`overlap_risks`): *can* the scheme overlap on some map?  For
each embedding π: ⟨o⟩ → τ and each pair of ⟨o⟩-orbits C1, C2 of L:

1. the **deductive closure** of L is computed first: the arcs every G-map containing
   L must have (α_i commutes with α_j for |i − j| ≥ 2, so α_i(x) = α_j α_i α_j(x)
   whenever the right side is defined in L).  If a conflict arises, L matches no
   G-map at all;
2. if C1 and C2 are one orbit of the closure, **every** kernel match overlaps
   (status ``"always"``);
3. if the closure orbit of C1 or of C2 is *full* (each of its nodes has an i-arc for
   every i ∈ o), its image in any G-map is a whole ⟨o⟩-orbit, which the injective
   match keeps apart from the other: they can **never** overlap (``"impossible"``) —
   the cheap sufficient criterion;
4. otherwise a **witness** is built: L plus one link (an i-arc, i ∈ o, between free
   nodes of C1 and C2, or a two-step path through a new dart), completed into an
   n-G-map by a small search that adds loops and new darts while keeping every
   ijij-cycle closed (:func:`complete_partial_gmap`).  The witness is *verified*: it
   must be an n-G-map (Def 4) and the literal non-overlap check must fail on the
   identity kernel match.  Status ``"possible"``, with the map and the match;
5. when no witness is found within the bounds the pair is ``"undecided"``; further
   deciders (e.g. an SMT search, :mod:`gmaprewrite.smt`) can be registered with
   :func:`register_overlap_decider` and are asked about these pairs.

Each risk also says what the overlap would *do*: the π-terms that the merged orbit
would receive in L and in R (normalised with the two orbits merged, see
:class:`~gmaprewrite.checks.schemes.TermNormaliser`) — with two different terms the
instance is inconsistent wherever they evaluate differently (face stretching:
``p.pos − $v`` and ``q.pos + $v``), with one the overlap is harmless.

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.examples.objects import two_faces, POS
>>> from gmaprewrite.gmap import GMapGraph
>>> fs = load_library()["face_stretch"]
>>> G = GMapGraph(two_faces(("pos",)), 2, (POS,))
>>> [v.elements for v in match_overlap_violations(fs, G, {"o": "a", "q": "d"})]
[('o', 'r')]
>>> match_overlap_violations(fs, G, {"o": "g", "q": "m"})
[]
>>> risks = overlap_risks(fs)
>>> [(r.nodes, r.status, r.harmful) for r in risks][:3]
[(('o', 'p'), 'possible', False), (('o', 'q'), 'possible', True), (('o', 'r'), 'possible', True)]
>>> r = next(r for r in risks if r.nodes == ("p", "q"))
>>> print(r.message())
face_stretch can overlap for pos on maps where p and q are in one ⟨1 2⟩-orbit (e.g. p.α1 = q); then R gives that orbit the terms p.pos - $v and q.pos + $v (witness: a 2-G-map of 4 darts)
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from itertools import count
from typing import Any

from ..category.graph import Graph
from ..category.morphism import Morphism
from ..category.rule import Rule
from ..errors import GmapRewriteError, Violation
from ..gmap.constraints import GMapGraph, gmap_violations
from ..gmap.orbit_type import Embedding
from ..gmap.topological import gmap_graph, orbit_representatives, same_orbit
from ..schemes.instantiate import (
    TopologicalExtension,
    kernel_match,
    match_from_hooks,
    overlap_violations,
)
from ..schemes.scheme import RuleScheme
from ._common import as_embedding, fmt, value_of
from .schemes import (
    TermNormaliser,
    completed_scheme,
    labelled_embeddings,
    term_condition_violations,
)

__all__ = [
    "OVERLAP_DECIDERS",
    "OverlapRisk",
    "PartialGMap",
    "as_kernel_match",
    "can_overlap",
    "complete_partial_gmap",
    "extension_overlap_violations",
    "harmful_overlap_violations",
    "is_non_overlapping",
    "match_overlap_violations",
    "overlap_consequences",
    "overlap_is_harmful",
    "overlap_risks",
    "overlap_witness",
    "register_overlap_decider",
    "undecided_note",
]

Node = Hashable


# -- on a kernel match ---------------------------------------------------------------------
def _fresh_names(taken: set[str]) -> Callable[[], Node]:
    """New dart names ``w1, w2, …`` avoiding *taken* (which grows with them)."""
    counter = count(1)

    def fresh() -> Node:
        while True:
            name = f"w{next(counter)}"
            if name not in taken:
                taken.add(name)
                return name

    return fresh


def as_kernel_match(
    scheme: RuleScheme, G: GMapGraph, match: Morphism | Mapping[Hashable, Hashable]
) -> Morphism:
    """The kernel match Lα → G from a morphism, a full node map, or hook darts (as
    :func:`~gmaprewrite.schemes.instantiate.instantiate` reads its *match*).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> fs, G = load_library()["face_stretch"], GMapGraph(two_faces(), 2, (POS, COL))
    >>> fs.hooks, str(as_kernel_match(fs, G, {"o": "g", "q": "m"}))     # hooks: the rest follows
    (('o', 'q'), '{o↦g, q↦m, r↦n, p↦h}')
    """
    if isinstance(match, Morphism):
        return match
    hooks_only = set(match) <= set(scheme.hooks) and len(match) < len(scheme.L.nodes)
    return match_from_hooks(scheme, G, match) if hooks_only else kernel_match(scheme, G, match)


def match_overlap_violations(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Hashable],
    embeddings: Iterable[Embedding | str] | None = None,
) -> list[Violation]:
    """The non-overlap condition of Lemma 2 on a kernel match, per embedding.

    Parameters
    ----------
    embeddings
        Default: the scheme's embeddings and the map's (instantiation propagates both).

    Returns
    -------
    list[Violation]
        ``"Lemma 2 non-overlap"`` (clause = embedding), naming the two L nodes.

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig40
    >>> ex = fig40()
    >>> [str(v) for v in match_overlap_violations(ex.rule, ex.gmap(), ex.match)]
    ['[Lemma 2 non-overlap / pos] nodes o and r are in different ⟨1 2⟩-orbits of L but their images a and b are in one ⟨1 2⟩-orbit of the map: the extension would merge them (pos overlap)']
    """
    m = as_kernel_match(scheme, G, match)
    if embeddings is None:
        embs: dict[str, Embedding] = {e.name: e for e in scheme.embeddings}
        for e in G.embeddings:
            embs.setdefault(e.name, e)
        chosen = list(embs.values())
    else:
        chosen = [as_embedding(e) for e in embeddings]
    return overlap_violations(scheme, G, m, chosen)


def overlap_consequences(
    scheme: RuleScheme,
    embedding: Embedding | str,
    pairs: Iterable[tuple[Node, Node]],
    embeddings: Iterable[Embedding | str] | None = None,
) -> list[Violation]:
    """What an overlap does: the Theorem 4 consistency conditions of the (completed)
    scheme for *embedding*, read with the ⟨o⟩-orbits of each pair of L nodes united —
    as a kernel match that puts them into one orbit of the map makes the extension.

    Empty means the overlap is **harmless**: every orbit of L⊕m, K⊕m and R⊕m that the
    union can form still carries one term (normalised with the union: reads of the two
    orbits are reads of one orbit of the map), so the instance is consistent and,
    with Theorems 1 and 4 for the scheme, the result is an embedded G-map.  Otherwise
    the ``"Thm 4 embedding consistency"`` violations name the terms that would meet in
    one orbit (in the free algebra they differ: the overlap is harmful).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.examples.objects import POS
    >>> lib = load_library()
    >>> [v.clause for v in overlap_consequences(lib["face_stretch"], POS, [("p", "q")])]
    ['R⊕m']
    >>> overlap_consequences(lib["flip_flap"], POS, [("pa", "ra")])   # P = R: one term s
    []
    """
    full, _embs, _ = completed_scheme(scheme, embeddings)
    if isinstance(embedding, str) and ":" not in embedding:
        name = embedding
    else:
        name = as_embedding(embedding).name
    emb = full.embeddings_by_name[name]
    pairs = [tuple(p) for p in pairs]
    norm = TermNormaliser(full.L, full.embeddings_by_name, merge=pairs, merge_orbits=[emb.orbit])
    return term_condition_violations(full, emb, norm, through_extension=True, merge=pairs)


def harmful_overlap_violations(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Hashable],
    embeddings: Iterable[Embedding | str] | None = None,
) -> list[Violation]:
    """The overlaps of this kernel match that can make the instance inconsistent.

    The non-overlap violations of :func:`match_overlap_violations`, per embedding,
    kept only when :func:`overlap_consequences` says the union of the orbits the match
    joins (all of them, at once) brings different terms into one orbit; a harmless
    overlap (the merged orbit keeps one term, e.g. an edge flip whose two opposite
    corners are one vertex) is dropped.  Decided syntactically and exactly in the free
    algebra: two different normalised terms differ for some values.

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig40
    >>> ex = fig40()                         # the triangle: p.pos - $v meets q.pos + $v
    >>> [v.elements for v in harmful_overlap_violations(ex.rule, ex.gmap(), ex.match)]
    [('o', 'r')]
    """
    ov = match_overlap_violations(scheme, G, match, embeddings)
    if not ov:
        return []
    by_emb: dict[str, list[Violation]] = {}
    for v in ov:
        by_emb.setdefault(str(v.clause), []).append(v)
    out: list[Violation] = []
    embs = tuple(G.embeddings)
    for name, vs in by_emb.items():
        if overlap_is_harmful(scheme, name, tuple(tuple(v.elements) for v in vs), embs):
            out += vs
    return out


def overlap_is_harmful(
    scheme: RuleScheme,
    embedding: str,
    pairs: tuple[tuple[Node, Node], ...],
    embeddings: tuple[Embedding, ...],
) -> bool:
    """Whether uniting the L-orbits of *pairs* (Lemma 2's non-overlap violations of one
    match for *embedding*, in their order) brings different terms into one orbit:
    :func:`overlap_consequences` is non-empty.  Cached per scheme, map embeddings,
    embedding and pairs — the one decision :func:`harmful_overlap_violations` (hence
    ``apply_checked`` and the front door) and the engine (``Engine.apply``) take.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.examples.objects import POS
    >>> lib = load_library()
    >>> overlap_is_harmful(lib["face_stretch"], "pos", (("p", "q"),), (POS,))
    True
    >>> overlap_is_harmful(lib["flip_flap"], "pos", (("pa", "ra"),), (POS,))
    False
    """
    from ._cache import cached, scheme_key

    key = ("overlap-consequences", scheme_key(scheme), embeddings, embedding, pairs)
    bad = cached(key, lambda: tuple(overlap_consequences(scheme, embedding, pairs, embeddings)))
    return bool(bad)


def is_non_overlapping(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Hashable],
    embeddings: Iterable[Embedding | str] | None = None,
) -> bool:
    """True when the kernel match satisfies the non-overlap condition of Lemma 2.

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig40, fig40_square
    >>> [is_non_overlapping(ex.rule, ex.gmap(), ex.match) for ex in (fig40(), fig40_square())]
    [False, True]
    """
    return not match_overlap_violations(scheme, G, match, embeddings)


def extension_overlap_violations(
    rule: Rule,
    extension: TopologicalExtension,
    embeddings: Iterable[Embedding | str],
    *,
    sides: Iterable[str] = ("L", "K", "R"),
    joined: bool = False,
) -> list[Violation]:
    """Lemma 2's definition of an overlap, on a computed extension: two nodes of L
    (resp. K, R) of the evaluated *rule* in different ⟨o⟩-orbits whose images are in one
    ⟨o⟩-orbit of L⊕m (resp. K⊕m, R⊕m).

    The images are given by the extension: L → L⊕m is the pushout injection, K → K⊕m
    and R → R⊕m come from the DPO step that builds K⊕m and R⊕m.

    **Lemma 2 holds for L only.**  For K and R the paper's "the proof is similar" is
    wrong: an edge removal (library ``remove_edge``) along a non-overlapping match
    leaves c and d in different K-orbits (their L-links went through the deleted e and
    f) that the rest of the triangle joins again in K⊕m.  With ``joined=True`` two K-
    or R-nodes in one class of :func:`~gmaprewrite.checks.embedding.extension_classes`
    are not reported — the corrected statement, which the debug mode asserts.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.instantiate import evaluate_rule, topological_extension
    >>> from gmaprewrite.schemes.library import load_library
    >>> s, G = load_library()["remove_edge"], GMapGraph(two_faces(), 2, (POS, COL))
    >>> m = as_kernel_match(s, G, {"c": "c"})
    >>> ev = evaluate_rule(s, G, m); ext = topological_extension(ev, G, m, s.embeddings)
    >>> [(v.clause, v.elements) for v in extension_overlap_violations(ev, ext, [COL])][:2]
    [('K', ('c', 'd')), ('K', ('i', 'j'))]
    >>> extension_overlap_violations(ev, ext, [COL], joined=True)     # the corrected Lemma 2
    []
    """
    from .embedding import extension_classes

    der = extension.derivation
    maps = {
        "L": (rule.L, extension.rule.L, extension.pushout.inl.node),
        "K": (rule.K, extension.rule.K, der.k.node),
        "R": (rule.R, extension.rule.R, der.comatch.node),
    }
    out: list[Violation] = []
    wanted = list(sides)
    for raw in embeddings:
        emb = as_embedding(raw)
        allowed = extension_classes(rule, emb.orbit) if joined else {}
        for side, (S, X, image) in maps.items():
            if side not in wanted:
                continue
            rep_s = allowed.get(side) or orbit_representatives(S, emb.orbit)
            rep_x = orbit_representatives(X, emb.orbit)
            seen: dict[Node, Node] = {}
            for v in S.nodes:
                r = rep_x[image(v)]
                w = seen.setdefault(r, v)
                if w is not v and rep_s[w] != rep_s[v]:
                    out.append(
                        Violation(
                            "Lemma 2 overlap",
                            f"{emb.name}: nodes {fmt(w)} and {fmt(v)} are in different "
                            f"{emb.orbit}-orbits of {side} but in one {emb.orbit}-orbit of "
                            f"{side}⊕m",
                            (w, v),
                            clause=side,
                            details=(("embedding", emb.name), ("graph", side)),
                        )
                    )
    return out


# -- partial G-maps and their completion -----------------------------------------------------
class PartialGMap:
    """Partial involutions α0 … αn on a set of darts (a pattern of a G-map).

    ``alpha[i][x] = y`` when x –i– y is known.  :meth:`deduce` adds the arcs every
    G-map containing the pattern must have (α_i α_j = α_j α_i for |i − j| ≥ 2) and
    reports a conflict when none can contain it.

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> P = PartialGMap.from_graph(Graph.undirected("abc", [("a", "b", 0), ("b", "c", 2)]), 2)
    >>> P.deduce(), P.missing()[:3]
    (True, [('a', 1), ('a', 2), ('b', 1)])
    >>> Q = complete_partial_gmap(P)          # a 2-G-map containing the pattern
    >>> len(Q.darts), gmap_violations(Q.to_graph(), 2)
    (4, [])
    """

    def __init__(self, n: int, darts: Iterable[Node] = ()) -> None:
        self.n = n
        self.darts: list[Node] = list(darts)
        self.alpha: list[dict[Node, Node]] = [{} for _ in range(n + 1)]
        self._pairs = [(i, j) for i in range(n + 1) for j in range(n + 1) if abs(i - j) >= 2]

    @classmethod
    def from_graph(cls, G: Graph, n: int) -> PartialGMap | None:
        """The pattern of *G* (arcs read as links), or ``None`` when a node has two
        different i-neighbours (no G-map contains it)."""
        P = cls(n, G.nodes)
        for _e, s, t, lab in G.arc_items():
            if not P.link(int(lab), s, t):
                return None
        return P

    def copy(self) -> PartialGMap:
        P = PartialGMap(self.n)
        P.darts = list(self.darts)
        P.alpha = [dict(a) for a in self.alpha]
        return P

    def link(self, i: int, x: Node, y: Node) -> bool:
        """Set x –i– y; False when x or y already has another i-neighbour."""
        a = self.alpha[i]
        if a.get(x, y) != y or a.get(y, x) != x:
            return False
        a[x] = y
        a[y] = x
        return True

    def deduce(self) -> bool:
        """Close under the forced arcs; False on a conflict (no G-map contains it)."""
        changed = True
        while changed:
            changed = False
            for x in self.darts:
                for i, j in self._pairs:
                    y = self.alpha[j].get(x)
                    if y is None:
                        continue
                    u = self.alpha[i].get(y)
                    if u is None:
                        continue
                    w = self.alpha[j].get(u)
                    if w is None:
                        continue
                    cur = self.alpha[i].get(x)
                    if cur == w:
                        continue
                    if cur is not None or not self.link(i, x, w):
                        return False
                    changed = True
        return True

    def missing(self) -> list[tuple[Node, int]]:
        return [(x, i) for x in self.darts for i in range(self.n + 1) if x not in self.alpha[i]]

    def orbit(self, v: Node, dims: Iterable[int]) -> set[Node]:
        ds = list(dims)
        seen = {v}
        todo = [v]
        while todo:
            x = todo.pop()
            for i in ds:
                y = self.alpha[i].get(x)
                if y is not None and y not in seen:
                    seen.add(y)
                    todo.append(y)
        return seen

    def is_full(self, nodes: Iterable[Node], dims: Iterable[int]) -> bool:
        ds = list(dims)
        return all(x in self.alpha[i] for x in nodes for i in ds)

    def to_graph(self) -> Graph:
        """The literal G-map (every dart must have every αi)."""
        pairs: dict[int, list[tuple[Node, Node]]] = {}
        for i, a in enumerate(self.alpha):
            done: set[Node] = set()
            for x in self.darts:
                y = a[x]
                if x in done:
                    continue
                done.update((x, y))
                pairs.setdefault(i, []).append((x, y))
        return gmap_graph(self.n, self.darts, pairs, check=False)


def complete_partial_gmap(
    P: PartialGMap,
    *,
    max_darts: int | None = None,
    max_steps: int = 4000,
    fresh: Callable[[], Node] | None = None,
) -> PartialGMap | None:
    """An n-G-map containing the pattern *P*, or ``None`` if none is found in the bounds.

    Depth-first: close under the forced arcs, pick the first dart x missing an αi, try
    an i-loop, then a new dart, then a link to another i-free dart; backtrack on a
    conflict.  New darts are named by *fresh* (default ``"w1"``, ``"w2"``… avoiding the
    darts of P).

    Examples
    --------
    >>> P = PartialGMap(2, ["a", "b"])
    >>> P.link(0, "a", "b")
    True
    >>> M = complete_partial_gmap(P)
    >>> from gmaprewrite.gmap import is_gmap
    >>> is_gmap(M.to_graph(), 2)
    True
    """
    limit = max_darts if max_darts is not None else 3 * len(P.darts) + 12
    if fresh is None:
        fresh = _fresh_names({str(d) for d in P.darts})

    steps = [0]

    def go(Q: PartialGMap) -> PartialGMap | None:
        steps[0] += 1
        if steps[0] > max_steps or not Q.deduce():
            return None
        todo = Q.missing()
        if not todo:
            return Q
        x, i = todo[0]
        options: list[Callable[[PartialGMap], bool]] = [lambda R: R.link(i, x, x)]
        if len(Q.darts) < limit:

            def new(R: PartialGMap) -> bool:
                z = fresh()
                R.darts.append(z)
                return R.link(i, x, z)

            options.append(new)
        for y in Q.darts:
            if y != x and y not in Q.alpha[i]:
                options.append(lambda R, y=y: R.link(i, x, y))
        for opt in options:
            R = Q.copy()
            if opt(R):
                got = go(R)
                if got is not None:
                    return got
            if steps[0] > max_steps:
                return None
        return None

    return go(P.copy())


# -- rule-level risks ---------------------------------------------------------------------------
#: Extra deciders for undecided pairs: ``f(scheme, embedding, v, w)`` returning
#: ``(GMapGraph, kernel match)`` for an overlap it found, ``False`` when it proved
#: none exists, or ``None`` when it cannot tell.  The SMT layer registers here (on
#: import of gmaprewrite.smt; ``gr.check`` registers one that imports it on first use).
OVERLAP_DECIDERS: list[Callable[..., Any]] = []


#: The reason of a pair left undecided while no decider is registered: this layer does
#: not import :mod:`gmaprewrite.smt` (it is above it); ``gr.check`` registers the Z3
#: decider, importing :mod:`gmaprewrite.smt` does too.
NO_DECIDER = (
    "no overlap decider registered (gr.check registers the Z3 one; so does importing "
    "gmaprewrite.smt)"
)


def undecided_note(risks: Iterable[OverlapRisk] = ()) -> str:
    """What an ``"undecided"`` pair means in a report: the conservative answer — it is
    counted as a possible overlap, so each match is checked and a harmful overlap
    refused (apply never assumes the pair apart) — and, when the risks were computed
    without any decider, that this is why.

    Examples
    --------
    >>> undecided_note()
    'counted as possible overlaps: each match is checked, a harmful one refused'
    """
    text = "counted as possible overlaps: each match is checked, a harmful one refused"
    if any(NO_DECIDER in r.reason for r in risks):
        text = f"undecided without a decider ({NO_DECIDER}): {text}"
    return text


def register_overlap_decider(decider: Callable[..., Any]) -> Callable[..., Any]:
    """Register *decider* (see :data:`OVERLAP_DECIDERS`); usable as a decorator.

    Examples
    --------
    >>> @register_overlap_decider
    ... def cannot_tell(scheme, embedding, v, w):
    ...     return None        # or (GMapGraph, kernel match) for an overlap, False when proved apart
    >>> register_overlap_decider(cannot_tell) is cannot_tell, OVERLAP_DECIDERS.count(cannot_tell)
    (True, 1)
    >>> OVERLAP_DECIDERS.remove(cannot_tell)
    """
    if decider not in OVERLAP_DECIDERS:
        OVERLAP_DECIDERS.append(decider)
    return decider


@dataclass(frozen=True)
class OverlapRisk:
    """Whether two ⟨o⟩-orbits of L can be one ⟨o⟩-orbit of a map (Lemma 2, rule level).

    Attributes
    ----------
    scheme
        The scheme's name.
    embedding
        π: ⟨o⟩ → τ.
    nodes
        ``(v, w)``: the first node of each of the two L-orbits.
    orbits
        The two ⟨o⟩-orbits of L.
    status
        ``"always"`` (every kernel match overlaps), ``"possible"`` (a verified
        witness exists), ``"undecided"``, or ``"impossible"`` (proved).
    reason
        Why, in words.
    link
        How the witness joins the orbits (``"p.α1 = q"``), when there is one.
    witness, match
        The witness map and its kernel match (identity on the nodes of L).
    terms
        ``{"L": (...), "R": (...)}``: the distinct normalised π-terms the merged orbit
        would carry; two or more in R (or L) make the instance inconsistent.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> r = next(r for r in overlap_risks(load_library()["face_stretch"]) if r.nodes == ("p", "q"))
    >>> r.status, r.link, r.can_overlap, r.harmful
    ('possible', 'p.α1 = q', True, True)
    >>> dict(r.terms)["R"], len(r.witness.graph.nodes), r.to_violation().condition
    (('p.pos - $v', 'q.pos + $v'), 4, 'Lemma 2 overlap risk')
    """

    scheme: str
    embedding: Embedding
    nodes: tuple[Node, Node]
    orbits: tuple[tuple[Node, ...], tuple[Node, ...]]
    status: str
    reason: str
    link: str = ""
    witness: GMapGraph | None = field(default=None, compare=False, repr=False)
    match: Morphism | None = field(default=None, compare=False, repr=False)
    terms: tuple[tuple[str, tuple[str, ...]], ...] = ()
    link_ends: tuple[Node, ...] = ()
    consequences: tuple[Violation, ...] = field(default=(), compare=False, repr=False)

    @property
    def can_overlap(self) -> bool:
        """True for ``"always"`` and ``"possible"``."""
        return self.status in ("always", "possible")

    @property
    def harmful(self) -> bool:
        """True when the merged orbit would carry two different terms (in L or R), or
        the orbits the extension then joins would (:func:`overlap_consequences`) — the
        very test :func:`harmful_overlap_violations` applies to a match."""
        return any(len(ts) > 1 for _, ts in self.terms) or bool(self.consequences)

    def message(self) -> str:
        """The warning: "this scheme can overlap on maps where …".

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library
        >>> risks = overlap_risks(load_library()["remove_edge"])
        >>> print(risks[0].message())
        remove_edge can overlap for col on maps where c and g are in one ⟨0 1⟩-orbit (e.g. c.α0 = i, where i is in the orbit of g); harmless: the merged orbit keeps one term (witness: a 2-G-map of 8 darts)
        """
        v, w = self.nodes
        o, name = self.embedding.orbit, self.embedding.name
        if self.status == "impossible":
            return f"{self.scheme} never overlaps for {name} between {fmt(v)} and {fmt(w)}: {self.reason}"
        if self.status == "undecided":
            return (
                f"{self.scheme} may overlap for {name} between the {o}-orbits of {fmt(v)} and "
                f"{fmt(w)} (undecided: {self.reason}; counted as possible: each match is "
                "checked)"
            )
        where = "on every map" if self.status == "always" else "on maps where"
        head = (
            f"{self.scheme} overlaps for {name} on every match: {fmt(v)} and {fmt(w)} are "
            f"always in one {o}-orbit ({self.reason})"
            if self.status == "always"
            else f"{self.scheme} can overlap for {name} {where} {fmt(v)} and {fmt(w)} are in "
            f"one {o}-orbit (e.g. {self.link}{self._via()})"
        )
        conseq = []
        for side, ts in self.terms:
            if len(ts) > 1:
                conseq.append(f"{side} gives that orbit the terms {' and '.join(ts)}")
        if not conseq and self.consequences:
            first = self.consequences[0].message
            conseq.append(f"then {first[:200]}{'…' if len(first) > 200 else ''}")
            head += "; " + conseq.pop()
        elif conseq:
            head += "; then " + "; ".join(conseq)
        elif self.terms:
            head += "; harmless: the merged orbit keeps one term"
        if self.witness is not None:
            n = self.witness.dimension
            head += f" (witness: a {n}-G-map of {len(self.witness.graph.nodes)} darts)"
        return head

    def _via(self) -> str:
        ends = [x for x in self.link_ends if x not in self.nodes]
        if not ends:
            return ""
        parts = []
        for x in ends:
            owner = self.nodes[0] if x in self.orbits[0] else self.nodes[1]
            parts.append(f"{fmt(x)} is in the orbit of {fmt(owner)}")
        return ", where " + " and ".join(parts)

    def to_violation(self) -> Violation:
        """The risk as a ``"Lemma 2 overlap risk"`` value (clause = status)."""
        return Violation(
            "Lemma 2 overlap risk",
            self.message(),
            self.nodes,
            clause=self.status,
            details=(
                ("embedding", self.embedding.name),
                ("orbits", self.orbits),
                ("link", self.link),
                ("terms", self.terms),
            ),
        )


def _merged_terms(
    scheme: RuleScheme, emb: Embedding, c1: Iterable[Node], c2: Iterable[Node], x: Node, y: Node
) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The distinct π-terms of the merged orbit in L and in R (normalised, merged)."""
    norm = TermNormaliser(
        scheme.L, scheme.embeddings_by_name, merge=[(x, y)], merge_orbits=[emb.orbit]
    )
    L, K, R = scheme.L, scheme.K, scheme.R
    members = set(c1) | set(c2)
    out = []
    lterms: dict[Any, str] = {}
    for v in L.nodes:
        if v in members:
            t = value_of(L.node_label(v), emb.name)
            if t is not None:
                lterms.setdefault(norm(t), str(t))
    out.append(("L", tuple(lterms.values())))
    reps = orbit_representatives(R, emb.orbit)
    kept = {reps[v] for v in members if K.has_node(v)}
    rterms: dict[Any, str] = {}
    for v in R.nodes:
        if reps[v] in kept:
            t = value_of(R.node_label(v), emb.name)
            if t is not None:
                rterms.setdefault(norm(t), str(t))
    out.append(("R", tuple(rterms.values())))
    return tuple(out)


def _effects(
    scheme: RuleScheme, emb: Embedding, c1: Iterable[Node], c2: Iterable[Node], x: Node, y: Node
) -> dict[str, Any]:
    """The ``terms`` and ``consequences`` of an overlap joining the orbits of x and y."""
    c1, c2 = list(c1), list(c2)
    return {
        "terms": _merged_terms(scheme, emb, c1, c2, x, y),
        "consequences": tuple(overlap_consequences(scheme, emb, [(x, y)])),
    }


def _link_text(path: list[tuple[Node, int, Node]]) -> str:
    if len(path) == 1:
        x, i, y = path[0]
        return f"{fmt(x)}.α{i} = {fmt(y)}"
    (x, i, _z), (_z2, j, y) = path
    return f"{fmt(x)}.α{i}.α{j} = {fmt(y)} through a dart outside the pattern"


def overlap_witness(
    scheme: RuleScheme,
    embedding: Embedding | str,
    v: Node,
    w: Node,
    *,
    max_darts: int | None = None,
    max_steps: int = 4000,
) -> tuple[GMapGraph, Morphism, str] | None:
    """A small G-map and kernel match on which the L-orbits of *v* and *w* overlap.

    Returns ``(witness, kernel match, link)`` verified by the literal checks (the
    witness satisfies Def 4, the match violates the non-overlap condition for
    *embedding* at the two orbits), or ``None`` when the search finds none.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> W, m, link = overlap_witness(load_library()["face_stretch"], "pos: <1 2> -> point2D",
    ...                              "p", "q")
    >>> link, sorted(W.darts)
    ('p.α1 = q', ['o', 'p', 'q', 'r'])
    """
    emb = as_embedding(embedding)
    n = scheme.dimension
    base = PartialGMap.from_graph(scheme.L, n)
    if base is None or not base.deduce():
        return None
    o = list(emb.orbit.dims)
    o1 = sorted(base.orbit(v, o), key=repr)
    o2 = sorted(base.orbit(w, o), key=repr)
    if set(o1) & set(o2):
        return None
    fresh = _fresh_names({str(d) for d in base.darts})

    tries: list[list[tuple[Node, int, Node]]] = []
    for i in o:
        for x in o1:
            if x in base.alpha[i]:
                continue
            for y in o2:
                if y not in base.alpha[i]:
                    tries.append([(x, i, y)])
    for i in o:
        for j in o:
            if i == j:
                continue
            for x in o1:
                if x in base.alpha[i]:
                    continue
                for y in o2:
                    if y not in base.alpha[j]:
                        tries.append([(x, i, None), (None, j, y)])
    for path in tries[:64]:
        P = base.copy()
        if len(path) == 1:
            (x, i, y) = path[0]
            ok = P.link(i, x, y)
            shown = path
        else:
            (x, i, _), (_, j, y) = path
            z = fresh()
            P.darts.append(z)
            ok = P.link(i, x, z) and P.link(j, z, y)
            shown = [(x, i, z), (z, j, y)]
        if not ok:
            continue
        M = complete_partial_gmap(P, max_darts=max_darts, max_steps=max_steps, fresh=fresh)
        if M is None:
            continue
        graph = M.to_graph()
        if gmap_violations(graph, n):  # pragma: no cover - the search keeps Def 4
            continue
        W = GMapGraph(graph, n)
        try:
            m = kernel_match(scheme, W, {x: x for x in scheme.L.nodes})
        except GmapRewriteError:  # pragma: no cover - L is a subgraph of the witness
            continue
        # verified by the literal checks: the images are in one orbit of the witness and
        # the non-overlap condition of Lemma 2 fails on this kernel match
        if same_orbit(graph, m.node(v), m.node(w), emb.orbit) and overlap_violations(
            scheme, W, m, [emb]
        ):
            return W, m, _link_text(shown)
    return None


def overlap_risks(
    scheme: RuleScheme,
    embeddings: Iterable[Embedding | str] | None = None,
    *,
    witnesses: bool = True,
    include_impossible: bool = False,
    max_steps: int = 4000,
) -> list[OverlapRisk]:
    """For each embedding and each pair of ⟨o⟩-orbits of L: can they overlap?

    Parameters
    ----------
    embeddings
        Default: the scheme's declared embeddings (with the map's embeddings, the
        completed scheme is examined, as instantiation would use it).  Only embeddings
        the scheme labels somewhere are examined (an overlap cannot make an unlabelled
        embedding inconsistent).
    witnesses
        Build and verify witnesses (else undecided pairs stay ``"undecided"``).
    include_impossible
        Also list the pairs proved never to overlap.

    Returns
    -------
    list[OverlapRisk]
        One per pair (``"always"``, ``"possible"``, ``"undecided"`` and, on request,
        ``"impossible"``), in the order of L's nodes.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> overlap_risks(lib["translate_vertex"])                # one vertex orbit: nothing to merge
    []
    >>> [(r.nodes, r.status) for r in overlap_risks(lib["remove_edge"])]    # the two faces
    [(('c', 'g'), 'possible')]
    """
    full, _, _ = completed_scheme(scheme, embeddings)
    embs = labelled_embeddings(full)
    n = full.dimension
    L = full.L
    base = PartialGMap.from_graph(L, n)
    ok = base is not None and base.deduce()
    out: list[OverlapRisk] = []
    for emb in embs:
        o = list(emb.orbit.dims)
        reps = orbit_representatives(L, emb.orbit)
        groups: dict[Node, list[Node]] = {}
        for v in L.nodes:
            groups.setdefault(reps[v], []).append(v)
        cls = list(groups.values())
        for a in range(len(cls)):
            for b in range(a + 1, len(cls)):
                c1, c2 = cls[a], cls[b]
                v, w = c1[0], c2[0]
                orbits = (tuple(c1), tuple(c2))

                def risk(
                    status: str,
                    reason: str,
                    _e: Embedding = emb,
                    _p: tuple[Node, Node] = (v, w),
                    _o: tuple[tuple[Node, ...], tuple[Node, ...]] = orbits,
                    **kw: Any,
                ) -> OverlapRisk:
                    return OverlapRisk(full.name, _e, _p, _o, status, reason, **kw)

                if not ok:
                    if include_impossible:
                        out.append(risk("impossible", "L matches no G-map (its links conflict)"))
                    continue
                assert base is not None
                k1 = base.orbit(v, o)
                if w in k1:
                    why = "the G-map constraints force the arcs that join them"
                    out.append(risk("always", why, **_effects(full, emb, c1, c2, v, w)))
                    continue
                k2 = base.orbit(w, o)
                full1, full2 = base.is_full(k1, o), base.is_full(k2, o)
                if full1 or full2:
                    if include_impossible:
                        which = fmt(v) if full1 else fmt(w)
                        out.append(
                            risk(
                                "impossible",
                                f"the {emb.orbit}-orbit of {which} is complete in L, so its "
                                "image is a whole orbit of the map",
                            )
                        )
                    continue
                found = overlap_witness(full, emb, v, w, max_steps=max_steps) if witnesses else None
                if found is not None:
                    W, m, link = found
                    x, y = _link_ends(link, c1, c2)
                    out.append(
                        risk(
                            "possible",
                            f"witness found ({link})",
                            link=link,
                            witness=W,
                            match=m,
                            **_effects(full, emb, c1, c2, x, y),
                            link_ends=(x, y),
                        )
                    )
                    continue
                decided = None
                for decider in OVERLAP_DECIDERS:  # live: a decider may register another
                    decided = decider(full, emb, v, w)
                    if decided is not None:
                        break
                if decided is False:
                    if include_impossible:
                        out.append(risk("impossible", "proved by a registered decider"))
                    continue
                if decided:
                    W, m = decided[0], decided[1]
                    out.append(
                        risk(
                            "possible",
                            "witness found by a registered decider",
                            witness=W,
                            match=m,
                            **_effects(full, emb, c1, c2, v, w),
                        )
                    )
                    continue
                why = "both orbits are open in L and no witness was found within the bounds"
                why += "; " + (
                    NO_DECIDER if not OVERLAP_DECIDERS else "the registered deciders cannot tell"
                )
                out.append(risk("undecided", why, **_effects(full, emb, c1, c2, v, w)))
    return out


def _link_ends(link: str, c1: list[Node], c2: list[Node]) -> tuple[Node, Node]:
    by_name = {fmt(x): x for x in (*c1, *c2)}
    first = link.split(".", 1)[0]
    last = link.split("= ", 1)[1].split(" ", 1)[0]
    return by_name.get(first, c1[0]), by_name.get(last, c2[0])


def can_overlap(scheme: RuleScheme, embeddings: Iterable[Embedding | str] | None = None) -> bool:
    """True when some pair of L-orbits overlaps on some map (``"always"`` or a verified
    ``"possible"``); undecided pairs do not count.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> can_overlap(lib["face_stretch"]), can_overlap(lib["translate_vertex"])
    (True, False)
    """
    return any(r.can_overlap for r in overlap_risks(scheme, embeddings))

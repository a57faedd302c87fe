"""Theorem 2: conditions of embedding consistency preservation on embedded rules (SPEC §7).

For an embedding π: ⟨o⟩ → τ and a π-embedded rule ``L ← K → R`` (node labels are
values; several embeddings live in :class:`~gmaprewrite.category.Labels` records and
each is checked on its own) that satisfies Theorem 1, the result of every application
to a π-embedded G-map is a π-embedded G-map when

- **embedding consistency** — L, K and R each satisfy Def 5: two labelled nodes of
  one ⟨o⟩-orbit carry equal labels;
- **full match of transformed embeddings** — if v ∈ K has πL(v) ≠ πR(v), every node
  of R⟨o⟩(v) is labelled and is the source of exactly one i-arc for each i ∈ o;
- **labelling of extended orbits** — if v ∈ K and some w ∈ R⟨o⟩(v) is not in
  L⟨o⟩(v), some v′ ∈ K with v′ ≡L⟨o⟩ v and v′ ≡R⟨o⟩ v has πL(v′) ≠ ⊥.

:func:`theorem2_violations` checks the three conditions for each embedding and returns
:class:`~gmaprewrite.errors.Violation` values (``"Thm 2 embedding consistency"``,
``"Thm 2 full match"``, ``"Thm 2 labelling of extended orbits"``; the clause is the
graph or the embedding).  The same machinery, reading *terms* instead of values, is
used by Theorem 4 (:mod:`gmaprewrite.checks.schemes`).

Examples
--------
Paper Fig 20: one dart of the vertex B relabelled to F, its vertex not fully matched:

>>> from gmaprewrite.category import Graph, Labels, Rule
>>> from gmaprewrite.examples.objects import POS
>>> L = Graph(["e"], node_labels={"e": Labels(pos="B")})
>>> R = Graph(["e"], node_labels={"e": Labels(pos="F")})
>>> vs = theorem2_violations(Rule.from_sides(L, R), [POS])
>>> [(v.condition, v.elements) for v in vs]
[('Thm 2 full match', ('e',))]
>>> print(vs[0].message)
pos: node e is relabelled (B in L, F in R) but its ⟨1 2⟩-orbit {e} in R is not a full orbit (e: no 1-arc, no 2-arc); relabel a whole orbit: match every node of it with all its ⟨1 2⟩-arcs and give them all the new value
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable
from typing import Any

from ..category.graph import Graph
from ..errors import Violation
from ..gmap.orbit_type import Embedding
from ..gmap.topological import as_orbit_type
from ._common import as_embedding, classes, fmt, label_counts, names, sorted_nodes, value_of

__all__ = [
    "embedding_condition_violations",
    "extension_classes",
    "satisfies_theorem2",
    "theorem2_violations",
]

Node = Hashable


def _orbit_set(G: Graph, reps: dict[Node, Node], v: Node) -> list[Node]:
    r = reps[v]
    return [w for w in G.nodes if reps[w] == r]


def _braces(G: Graph, nodes: Iterable[Node]) -> str:
    return "{" + ", ".join(fmt(v) for v in sorted_nodes(G, nodes)) + "}"


def _merged(
    G: Graph, reps: dict[Node, Node], merge: Iterable[tuple[Node, Node]]
) -> dict[Node, Node]:
    """*reps* (``{node: representative}``) with the classes of each pair united (the
    first node in G's order represents a united class)."""
    pairs = [(a, b) for a, b in merge if a in reps and b in reps]
    if not pairs:
        return reps
    order = {v: k for k, v in enumerate(G.nodes)}
    out = dict(reps)
    for a, b in pairs:
        ra, rb = out[a], out[b]
        if ra == rb:
            continue
        keep, drop = sorted((ra, rb), key=order.__getitem__)
        out = {v: (keep if r == drop else r) for v, r in out.items()}
    return out


def extension_classes(
    rule: Any, o: Any, merge: Iterable[tuple[Node, Node]] = ()
) -> dict[str, dict[Node, Node]]:
    """The ⟨o⟩-classes of K and R *as the topological extension can join them*.

    Two R-nodes of different R⟨o⟩-orbits end up in one orbit of R⊕m when a path of the
    map outside the matched pattern joins them.  Such a path leaves the image of a
    preserved node p by an i-arc (i ∈ o) that L does not match at p (p is *open* in L),
    stays in one ⟨o⟩-orbit of the map and so — for a non-overlapping kernel match —
    comes back at an open node of the same L⟨o⟩-orbit.  The classes returned are the
    S⟨o⟩-orbits (S = K, R) further united, for each L⟨o⟩-orbit, over its open preserved
    nodes: every ⟨o⟩-orbit of S⊕m restricted to S lies in one class, on every map.

    This is where the paper's Lemma 3 is too quick: it reads the consistency of K⊕m
    and R⊕m off that of K and R, but an edge removal whose R labels c, i red and d, j
    blue (different R-faces that were one L-face) gets one face of two colours in R⊕m.

    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.examples.objects import COL
    >>> rx = extension_classes(load_library()["remove_edge"], COL.orbit)["R"]
    >>> rx["c"] == rx["d"] == rx["i"] == rx["j"]
    True

    Examples
    --------
    >>> from gmaprewrite.examples.negative import lemma3_gap
    >>> from gmaprewrite.examples.objects import COL
    >>> classes = extension_classes(lemma3_gap().rule, COL.orbit)
    >>> classes["R"]       # {c, i} and {d, j} are two R-faces, but the extension joins them
    {'c': 'c', 'i': 'c', 'd': 'c', 'j': 'c'}

    *merge* — pairs of L nodes whose ⟨o⟩-orbits the kernel match puts into one orbit of
    the map (an overlap, Lemma 2): the L-orbits are united first, and so are their
    open preserved nodes (a path of the map joining two L-orbits leaves and enters the
    pattern at open preserved nodes: removed nodes have all their arcs in L by Thm 1).
    """
    from ..category.unionfind import UnionFind

    L, K, R = rule.L, rule.K, rule.R
    dims = list(as_orbit_type(o).dims)
    lreps = _merged(L, classes(L, o), merge)
    open_by_orbit: dict[Node, list[Node]] = {}
    for v in K.nodes:
        c = label_counts(L, v)
        if any(c[i] == 0 for i in dims):
            open_by_orbit.setdefault(lreps[v], []).append(v)
    out: dict[str, dict[Node, Node]] = {}
    for side, S in (("K", K), ("R", R)):
        uf = UnionFind(S.nodes)
        for _e, s, t, lab in S.arc_items():
            if lab in dims and s != t:
                uf.union(s, t)
        for group in open_by_orbit.values():
            for x in group[1:]:
                uf.union(group[0], x)
        first: dict[Node, Node] = {}
        reps = {}
        for v in S.nodes:
            reps[v] = first.setdefault(uf.find(v), v)
        out[side] = reps
    return out


def embedding_condition_violations(
    rule: Any,
    emb: Embedding,
    *,
    theorem: str,
    value: Callable[[str, Node], Any],
    key: Callable[[Any], Any] = lambda x: x,
    show: Callable[[Any], str] = str,
    full_match: bool = True,
    kind: str = "label",
    hint: Callable[[Node], str] | None = None,
    through_extension: bool = False,
    merge: Iterable[tuple[Node, Node]] = (),
) -> list[Violation]:
    """The conditions of Thm 2 for one embedding, on labels read by *value*.

    Parameters
    ----------
    rule
        Anything with graphs ``L``, ``K``, ``R`` (K ⊆ L, K ⊆ R by ids).
    emb
        π: ⟨o⟩ → τ.
    theorem
        ``"Thm 2"`` or ``"Thm 4"``: the prefix of the conditions' names.
    value
        ``value(side, node)``: the π-label of *node* in graph *side* (``"L"``, ``"K"``,
        ``"R"``), ``None`` for ⊥.
    key
        Labels with equal keys count as equal (Thm 4 compares normalised terms).
    show
        How a label is printed in messages.
    full_match
        Check the full match of transformed embeddings (Thm 2 only; Thm 4 drops it).
    kind
        ``"label"`` or ``"term"``, for the messages.
    hint
        ``hint(node)``: how to label *node* in L (the fix of the last condition).
    through_extension
        Check the consistency of K and R on the classes of :func:`extension_classes`
        (Thm 4: what K⊕m and R⊕m can join), not only on their own orbits.
    merge
        Pairs of L nodes whose ⟨o⟩-orbits a kernel match puts into one orbit of the map
        (an overlap): L's orbits are read united, and so are the classes of K and R the
        extension joins (the consequences of an overlap, used by
        :func:`gmaprewrite.checks.overlap.harmful_overlap_violations`).

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig20
    >>> from gmaprewrite.examples.objects import POS
    >>> r = fig20().rule                  # relabels the dart e of vertex B alone
    >>> def pos(side, v): return (getattr(r, side).node_label(v) or {}).get("pos")
    >>> vs = embedding_condition_violations(r, POS, theorem="Thm 2", value=pos)
    >>> [(v.condition, v.elements) for v in vs]
    [('Thm 2 full match', ('e',))]
    """
    L, K, R = rule.L, rule.K, rule.R
    name, o = emb.name, emb.orbit
    out: list[Violation] = []
    if hint is None:

        def hint(v: Node) -> str:
            return f"label {fmt(v)} in L with the {name} value of its orbit"

    merge = list(merge)
    reps = {side: classes(G, o) for side, G in (("L", L), ("K", K), ("R", R))}
    reps["L"] = _merged(L, reps["L"], merge)

    # -- embedding consistency -------------------------------------------------------------
    def distinct(members: list[Node], side: str) -> tuple[dict[Any, list[Node]], dict[Any, Any]]:
        seen: dict[Any, list[Node]] = {}
        labels: dict[Any, Any] = {}
        for v in members:
            x = value(side, v)
            if x is None:
                continue
            k = key(x)
            seen.setdefault(k, []).append(v)
            labels.setdefault(k, x)
        return seen, labels

    def report(side: str, members: list[Node], where: str, clause: str) -> None:
        seen, labels = distinct(members, side)
        shown = "; ".join(f"{names(vs)}: {name} = {show(labels[k])}" for k, vs in seen.items())
        out.append(
            Violation(
                f"{theorem} embedding consistency",
                f"{name}: {where} carries {len(seen)} different {kind}s ({shown}); every "
                f"node of one {o}-orbit must carry the same {name} {kind} (an instance "
                f"would give one {o}-orbit {len(seen)} values)",
                tuple(sorted_nodes(rule_graph(side), [x for vs in seen.values() for x in vs])),
                clause=clause,
                details=(
                    ("embedding", name),
                    ("graph", clause),
                    ("orbit", tuple(members)),
                    ("labels", tuple((tuple(vs), labels[k]) for k, vs in seen.items())),
                ),
            )
        )

    def rule_graph(side: str) -> Graph:
        return {"L": L, "K": K, "R": R}[side]

    joined = extension_classes(rule, o, merge) if through_extension else {}
    for side, G in (("L", L), ("K", K), ("R", R)):
        groups: dict[Node, list[Node]] = {}
        for v in G.nodes:
            groups.setdefault(reps[side][v], []).append(v)
        broken: set[Node] = set()
        for rep, members in groups.items():
            if len(distinct(members, side)[0]) > 1:
                broken.add(rep)
                report(side, members, f"in {side}, the {o}-orbit {_braces(G, members)}", side)
        if side not in joined:
            continue
        big: dict[Node, list[Node]] = {}
        for v in G.nodes:
            big.setdefault(joined[side][v], []).append(v)
        for members in big.values():
            plain = list(dict.fromkeys(reps[side][v] for v in members))
            if len(plain) == 1 or broken & set(plain):
                continue
            if len(distinct(members, side)[0]) > 1:
                parts = ", ".join(
                    _braces(G, [w for w in members if reps[side][w] == r]) for r in plain
                )
                where = (
                    f"in {side}⊕m, the {o}-orbits {parts} of {side} are joined again through "
                    f"the unmatched rest of the map (their nodes were one {o}-orbit of L and "
                    f"keep an unmatched {o}-arc), so the orbit"
                )
                report(side, members, where, f"{side}⊕m")

    # -- full match of transformed embeddings ------------------------------------------------
    if full_match:
        done: set[Node] = set()
        for v in K.nodes:
            lv, rv = value("L", v), value("R", v)
            same = (lv is None and rv is None) or (
                lv is not None and rv is not None and key(lv) == key(rv)
            )
            if same:
                continue
            rep = reps["R"][v]
            if rep in done:
                continue
            done.add(rep)
            orbit = _orbit_set(R, reps["R"], v)
            problems = []
            bad: list[Node] = []
            for w in orbit:
                c = label_counts(R, w)
                issues = []
                if value("R", w) is None:
                    issues.append("unlabelled")
                for i in o:
                    if c[i] == 0:
                        issues.append(f"no {i}-arc")
                    elif c[i] > 1:
                        issues.append(f"{c[i]} {i}-arcs")
                if issues:
                    bad.append(w)
                    problems.append(f"{fmt(w)}: {', '.join(issues)}")
            if not problems:
                continue
            relabelled = [
                w
                for w in orbit
                if K.has_node(w)
                and not (
                    (value("L", w) is None and value("R", w) is None)
                    or (
                        value("L", w) is not None
                        and value("R", w) is not None
                        and key(value("L", w)) == key(value("R", w))
                    )
                )
            ]
            shown_v = relabelled[0]
            lv, rv = value("L", shown_v), value("R", shown_v)
            before = "⊥" if lv is None else show(lv)
            after = "⊥" if rv is None else show(rv)
            who = (
                f"node {fmt(shown_v)} is relabelled"
                if len(relabelled) == 1
                else f"nodes {names(relabelled)} are relabelled"
            )
            out.append(
                Violation(
                    f"{theorem} full match",
                    f"{name}: {who} ({before} in L, {after} in R) but its {o}-orbit "
                    f"{_braces(R, orbit)} in R is not a full orbit ({'; '.join(problems)}); "
                    f"relabel a whole orbit: match every node of it with all its {o}-arcs "
                    "and give them all the new value",
                    tuple(dict.fromkeys([*relabelled, *bad])),
                    clause=name,
                    details=(
                        ("embedding", name),
                        ("relabelled", tuple(relabelled)),
                        ("orbit_R", tuple(orbit)),
                        ("incomplete", tuple(bad)),
                    ),
                )
            )

    # -- labelling of extended orbits ------------------------------------------------------
    groups2: dict[tuple[Node, Node], list[Node]] = {}
    for v in K.nodes:
        groups2.setdefault((reps["L"][v], reps["R"][v]), []).append(v)
    for (lrep, rrep), kept in groups2.items():
        lorbit = set(_orbit_set(L, reps["L"], lrep))
        rorbit = _orbit_set(R, reps["R"], rrep)
        extension = [w for w in rorbit if w not in lorbit]
        if not extension:
            continue
        if any(value("L", v) is not None for v in kept):
            continue
        new = [w for w in extension if not L.has_node(w)]
        merged = [w for w in extension if L.has_node(w)]
        how = []
        if new:
            how.append(f"adds {names(new)}")
        if merged:
            how.append(f"merges it with {names(merged)}")
        out.append(
            Violation(
                f"{theorem} labelling of extended orbits",
                f"{name}: R extends the {o}-orbit of {names(kept)} (it {' and '.join(how)}) "
                f"but no node of K in that orbit on both sides ({names(kept)}) has a {name} "
                f"{kind} in L, so the existing value of the orbit is never matched; "
                f"{hint(kept[0])} and give the extended orbit a value computed from it in R",
                tuple(dict.fromkeys([*kept, *extension])),
                clause=name,
                details=(
                    ("embedding", name),
                    ("kept", tuple(kept)),
                    ("extension", tuple(extension)),
                ),
            )
        )
    return out


def theorem2_violations(rule: Any, embeddings: Iterable[Embedding | str]) -> list[Violation]:
    """Every failure of the conditions of embedding consistency preservation (Thm 2).

    Parameters
    ----------
    rule
        An embedded rule instance: a :class:`~gmaprewrite.category.Rule` (or anything
        with graphs ``L``, ``K``, ``R``) whose node labels are values — ``Labels``
        records, one kind per embedding, or flat values for a single embedding.
    embeddings
        The embeddings to check, each on its own.

    Notes
    -----
    Theorem 2 assumes the rule satisfies Theorem 1; check it with
    :func:`~gmaprewrite.checks.topological.theorem1_violations`.

    Examples
    --------
    >>> from gmaprewrite.checks.topological import satisfies_theorem1
    >>> from gmaprewrite.examples.negative import fig22b
    >>> ex = fig22b()
    >>> satisfies_theorem1(ex.rule, 2)
    True
    >>> [(v.condition, v.elements) for v in theorem2_violations(ex.rule, ex.embeddings)]
    [('Thm 2 labelling of extended orbits', ('b', 'u')), ('Thm 2 labelling of extended orbits', ('d', 'v'))]
    """
    out: list[Violation] = []
    graphs = {"L": rule.L, "K": rule.K, "R": rule.R}
    for raw in embeddings:
        emb = as_embedding(raw)

        def value(side: str, v: Node, _n: str = emb.name) -> Any:
            return value_of(graphs[side].node_label(v), _n)

        out += embedding_condition_violations(rule, emb, theorem="Thm 2", value=value)
    return out


def satisfies_theorem2(rule: Any, embeddings: Iterable[Embedding | str]) -> bool:
    """True when the embedded rule satisfies the conditions of Thm 2 for each embedding.

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig22a
    >>> satisfies_theorem2(fig22a().rule, fig22a().embeddings)
    False
    """
    return not theorem2_violations(rule, embeddings)

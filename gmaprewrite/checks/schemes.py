"""Theorem 4: embedding consistency preservation of instantiation, on rule schemes (SPEC §8).

A rule scheme that satisfies Theorem 1 and, for an embedding π: ⟨o⟩ → τ,

- **embedding consistency** — in each of L, K, R, the nodes of one ⟨o⟩-orbit that
  carry a π-term carry *equal* terms;
- **labelling of extended orbits** — as in Theorem 2, read on terms (πL(v′) ≠ ⊥ means
  "v′ carries a π-term in L");

can be instantiated along every non-overlapping kernel match (Lemma 2) and the
instance satisfies Theorem 2.  The full match condition of Theorem 2 is *not*
required: the topological extension provides it (Lemma 3).

**A sound refinement of "equal terms".**  The paper compares terms syntactically and
remarks that the conditions are sufficient, not necessary.  Every term is evaluated in
the map G *before* the transformation (Def 9), and the kernel match sends each
⟨o′⟩-orbit of L into one ⟨o′⟩-orbit of G and each arc of L onto the unique arc of G
with that label at the image node.  So on every embedded G-map, for every kernel
match:

1. ``v.αi`` evaluates to m(w) when L has the arc v –i– w (G-maps have one i-arc per
   dart);
2. ``t.αi.π′`` reads the same value as ``t.π′`` when i is in the orbit type of π′
   (an i-step stays in the π′-orbit), and ``π′⟨o′⟩(t.αi)`` equals ``π′⟨o′⟩(t)`` when
   i ∈ o′;
3. ``v.π′`` and ``w.π′`` read the same value when v ≡L⟨o_π′⟩ w (one π′-orbit of G),
   and ``π′⟨o′⟩(v)``, ``π′⟨o′⟩(w)`` collect the same multiset when v ≡L⟨o′⟩ w.

:class:`TermNormaliser` rewrites terms with these three rules (node reads to the first
node of their L-orbit); two terms with the same normal form evaluate to the same
value on every consistent map, so comparing normal forms instead of raw terms keeps
the proof of Theorem 4 intact ("equal terms are evaluated by equal values").  This is
what lets the library's rules pass: the triangulations label the darts of one L-face
``a.col``, ``b.col``, ``e.col``..., and the implicit labels of
:func:`~gmaprewrite.schemes.complete_labels` read ``c.pos`` on deleted darts.  Pass
``refine=False`` for the paper's purely syntactic check.

**A gap in the paper: orbits joined again by the extension.**  Lemma 3 derives the
embedding consistency of K⊕m and R⊕m from that of K and R "as for L" — but the
non-overlap condition only keeps *L*-orbits apart.  Two R-orbits whose nodes were in
one L-orbit and keep an unmatched ⟨o⟩-arc are joined again in R⊕m by the rest of
that orbit in the map.  An edge removal that labels the two new faces' halves
``c, i`` red and ``d, j`` blue satisfies the paper's conditions (and the match is
non-overlapping) yet its extended R has one face with two colours: no instance
exists.  The checker therefore also compares the terms of the K- and R-orbits that
the extension can join (:func:`~gmaprewrite.checks.embedding.extension_classes`;
clause ``"R⊕m"``).  Soundness: a path of R⊕m between R-nodes outside the pattern
leaves an open node p by an arc L does not match at p, stays in one ⟨o⟩-orbit of
the map, hence (non-overlap) returns to an open node of p's L-orbit.

**Several embeddings.**  A scheme is checked for each of its declared embeddings; with
``embeddings=`` (the embeddings of the maps it will be applied to) it is first completed
exactly as :func:`~gmaprewrite.schemes.instantiate.instantiate` completes it
(:func:`~gmaprewrite.schemes.complete_scheme`), and an embedding for which the
completion is not a rule scheme (an added node gets no value, e.g. a triangulation
that only knows colours, applied to a positioned map) is reported as a
``"Def 1 (2)"`` violation for that embedding.

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> theorem4_violations(lib["remove_edge"])
[]
>>> [(v.condition, v.clause, v.elements) for v in theorem4_violations(
...     lib["remove_edge_inconsistent"])]
[('Thm 4 embedding consistency', 'R', ('c', 'i')), ('Thm 4 embedding consistency', 'R', ('d', 'j'))]
>>> from gmaprewrite.examples.objects import POS
>>> sorted({v.condition for v in theorem4_violations(lib["triangulate_color"], [POS])})
['Def 1 (2)']
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from ..category.graph import Graph
from ..data.terms import Term
from ..errors import RuleError, Violation
from ..gmap.orbit_type import Embedding, OrbitType
from ..gmap.topological import orbit_representatives
from ..schemes.scheme import RuleScheme, complete_scheme
from ..schemes.terms import Collect, LabelOf, Neighbour, NodeVar
from ._cache import cached, scheme_key
from ._common import as_embedding, fmt, value_of
from .embedding import embedding_condition_violations

__all__ = [
    "TermNormaliser",
    "completed_scheme",
    "labelled_embeddings",
    "satisfies_theorem4",
    "theorem4_violations",
]

Node = Hashable


class TermNormaliser:
    """Normal forms of node-variable terms read in L (the sound refinement above).

    Parameters
    ----------
    L
        The left-hand side of the scheme (its arcs and orbits justify the rewriting).
    embeddings
        The embeddings by name (their orbit types).
    merge
        Extra pairs ``(v, w)`` of L-nodes to treat as one orbit for the orbit types in
        *merge_orbits* — used to ask "what if these two L-orbits were one orbit of G"
        (the consequences of an overlap, :mod:`gmaprewrite.checks.overlap`).
    merge_orbits
        The orbit types the merge applies to: every orbit type containing one of them.

    Examples
    --------
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> from gmaprewrite.schemes.scheme import scheme_graph
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> L = scheme_graph(2, ["a", "b", "c"], [("a", "b", 1), ("a", "c", 0)])
    >>> N = TermNormaliser(L, {"col": COL, "pos": POS})
    >>> print(N(parse_term("mix(c.col, a.α1.col)")))
    mix(a.col, a.col)
    >>> print(N(parse_term("a.α0.α1.pos")), N(parse_term("b.pos")), N(parse_term("pos<0 1>(c)")))
    c.pos a.pos pos⟨0 1⟩(a)
    """

    def __init__(
        self,
        L: Graph,
        embeddings: Mapping[str, Embedding],
        *,
        merge: Iterable[tuple[Node, Node]] = (),
        merge_orbits: Iterable[OrbitType] = (),
    ) -> None:
        self._L = L
        self._embs = dict(embeddings)
        alpha: dict[tuple[str, int], list[Node]] = {}
        for _e, s, t, lab in L.arc_items():
            alpha.setdefault((str(s), int(lab)), []).append(t)
        self._alpha = {k: str(v[0]) for k, v in alpha.items() if len(set(v)) == 1}
        self._merge = list(merge)
        self._merge_orbits = [frozenset(o.dims) for o in merge_orbits]
        self._reps: dict[tuple[int, ...], dict[str, str]] = {}

    def representative(self, v: str, o: OrbitType) -> str:
        """The first node of the L⟨o⟩-orbit of *v* (with the requested merges)."""
        reps = self._reps.get(o.dims)
        if reps is None:
            raw = orbit_representatives(self._L, o)
            reps = {str(k): str(r) for k, r in raw.items()}
            dims = frozenset(o.dims)
            if self._merge and any(m <= dims for m in self._merge_orbits):
                order = {str(x): k for k, x in enumerate(self._L.nodes)}
                for a, b in self._merge:
                    ra, rb = reps[str(a)], reps[str(b)]
                    if ra == rb:
                        continue
                    keep, drop = sorted((ra, rb), key=order.__getitem__)
                    reps = {k: (keep if r == drop else r) for k, r in reps.items()}
            self._reps[o.dims] = reps
        return reps.get(v, v)

    def _strip(self, node: Term, dims: frozenset[int]) -> Term:
        while isinstance(node, Neighbour) and node.i in dims:
            node = node.node
        return node

    def _rewrite(self, t: Term) -> Term:
        if isinstance(t, Neighbour) and isinstance(t.node, NodeVar):
            w = self._alpha.get((t.node.name, t.i))
            return NodeVar(w) if w is not None else t
        if isinstance(t, LabelOf):
            emb = self._embs.get(t.embedding)
            if emb is None:
                return t
            node = self._strip(t.node, frozenset(emb.orbit.dims))
            if isinstance(node, NodeVar):
                node = NodeVar(self.representative(node.name, emb.orbit))
            return LabelOf(node, t.embedding)
        if isinstance(t, Collect):
            node = self._strip(t.node, frozenset(t.orbit.dims))
            if isinstance(node, NodeVar):
                node = NodeVar(self.representative(node.name, t.orbit))
            return Collect(t.embedding, t.orbit, node)
        return t

    def __call__(self, term: Term) -> Term:
        """The normal form of *term*."""
        return term.map_bottom_up(self._rewrite)


def completed_scheme(
    scheme: RuleScheme, embeddings: Iterable[Embedding | str] | None = None
) -> tuple[RuleScheme, tuple[Embedding, ...], list[Violation]]:
    """``(scheme completed for the embeddings, embeddings to check, completion failures)``.

    Without *embeddings* the scheme is taken as it is, for its declared embeddings.
    With them, the scheme is completed as instantiation completes it on a map with
    those embeddings; when that fails, each extra embedding is tried alone and the ones
    whose completion is not a rule scheme are reported (``"Def 1 (2)"``, clause = the
    embedding) and left out.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> full, embs, failures = completed_scheme(load_library()["fold_edge"], [POS, COL])
    >>> [e.name for e in embs], failures, str(full.term("R", "u", "col"))
    (['pos', 'col'], [], 'i.col')
    """
    declared = tuple(scheme.embeddings)
    if embeddings is None:
        return scheme, declared, []
    embs = [as_embedding(e) for e in embeddings]
    # cached: the overlap decisions ask it once per pattern (smt: every partition of L)
    full, checked, fails = cached(
        ("completed-scheme", scheme_key(scheme), tuple(embs)),
        lambda: _completed_scheme(scheme, declared, embs),
    )
    return full, checked, list(fails)


def _completed_scheme(
    scheme: RuleScheme, declared: tuple[Embedding, ...], embs: list[Embedding]
) -> tuple[RuleScheme, tuple[Embedding, ...], tuple[Violation, ...]]:
    try:
        full = complete_scheme(scheme, embs)
        return full, tuple(full.embeddings), ()
    except RuleError:
        pass
    known = {e.name for e in declared}
    ok: list[Embedding] = []
    fails: list[Violation] = []
    for e in embs:
        if e.name in known:
            continue
        try:
            complete_scheme(scheme, [e])
        except RuleError as exc:
            for v in exc.violations:
                fails.append(
                    Violation(
                        "Def 1 (2)",
                        f"{e.name}: {scheme.name} does not say which {e.name} value its "
                        f"added darts get, and their {e.orbit}-orbit in R holds no preserved "
                        f"node to inherit one from ({v.message}); the rule cannot be used on "
                        f"maps that carry {e.name}: give the added darts a {e.name} term",
                        v.elements,
                        clause=e.name,
                        details=(("embedding", e.name),),
                    )
                )
            continue
        ok.append(e)
    try:
        full = complete_scheme(scheme, ok) if ok else scheme
    except RuleError as exc:  # pragma: no cover - the declared embeddings cannot complete
        fails += list(exc.violations)
        full = scheme
    return full, tuple(full.embeddings), tuple(fails)


def labelled_embeddings(scheme: RuleScheme) -> tuple[Embedding, ...]:
    """The embeddings of *scheme* for which some node of L, K or R carries a term.

    For the others the instance carries no label at all, so the consistency of the
    extended rule is trivial and the non-overlap condition of Lemma 2 is not needed
    (Lemma 3 uses it only to compare two labelled nodes); the enforcement checks
    overlaps for these embeddings only.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> fold = load_library()["fold_edge"]
    >>> full, _, _ = completed_scheme(fold, [POS, COL])        # u and v get i.col
    >>> [e.name for e in labelled_embeddings(fold)], [e.name for e in labelled_embeddings(full)]
    (['pos'], ['pos', 'col'])
    """
    out = []
    for e in scheme.embeddings:
        if any(
            value_of(G.node_label(v), e.name) is not None
            for G in (scheme.L, scheme.K, scheme.R)
            for v in G.nodes
        ):
            out.append(e)
    return tuple(out)


def _unlabelled_added(full: RuleScheme, emb: Embedding) -> list[Violation]:
    added = [v for v in full.R.nodes if not full.K.has_node(v)]
    bad = [v for v in added if value_of(full.R.node_label(v), emb.name) is None]
    if not bad:
        return []
    return [
        Violation(
            "Def 1 (2)",
            f"{emb.name}: the added node(s) {', '.join(fmt(v) for v in bad)} carry no "
            f"{emb.name} term, so the result would leave those darts without a {emb.name} "
            f"value; give them a {emb.name} term in R",
            tuple(bad),
            clause=emb.name,
            details=(("embedding", emb.name),),
        )
    ]


def theorem4_violations(
    scheme: RuleScheme,
    embeddings: Iterable[Embedding | str] | None = None,
    *,
    refine: bool = True,
    extension: bool = True,
) -> list[Violation]:
    """Every failure of the conditions of Theorem 4 on a rule scheme, per embedding.

    Parameters
    ----------
    scheme
        The rule scheme.
    embeddings
        The embeddings of the maps the scheme will be applied to (default: the
        scheme's declared embeddings, scheme taken as it is).
    refine
        Compare normal forms of terms (:class:`TermNormaliser`, sound); ``False`` for
        the paper's syntactic equality.
    extension
        Also compare the terms of K- and R-orbits that the topological extension joins
        again (:func:`~gmaprewrite.checks.embedding.extension_classes`, clause
        ``"K⊕m"``/``"R⊕m"``) — needed for soundness, see the module notes; ``False``
        for the paper's condition alone.

    Returns
    -------
    list[Violation]
        ``"Thm 4 embedding consistency"`` (clause L, K or R), ``"Thm 4 labelling of
        extended orbits"`` (clause the embedding) and ``"Def 1 (2)"`` for embeddings the
        scheme cannot label; every message starts with the embedding name.

    Notes
    -----
    Theorem 4 also requires Theorem 1 (:func:`~gmaprewrite.checks.theorem1_violations`)
    and, at each application, a non-overlapping kernel match (Lemma 2,
    :func:`~gmaprewrite.checks.overlap.match_overlap_violations`).

    Examples
    --------
    >>> from gmaprewrite.examples.negative import lemma3_gap
    >>> from gmaprewrite.schemes.library import load_library
    >>> [(v.clause, v.elements) for v in theorem4_violations(load_library()["remove_edge_inconsistent"])]
    [('R', ('c', 'i')), ('R', ('d', 'j'))]
    >>> gap = lemma3_gap().rule           # passes the paper's condition, not the extension's
    >>> theorem4_violations(gap, extension=False), [v.clause for v in theorem4_violations(gap)]
    ([], ['R⊕m'])
    """
    full, embs, out = completed_scheme(scheme, embeddings)
    by_name = full.embeddings_by_name
    if refine:
        norm: Any = TermNormaliser(full.L, by_name)
    else:

        def norm(t: Term) -> Term:
            return t

    for emb in embs:

        def hint(v: Node, _n: str = emb.name) -> str:
            return f"label {fmt(v)} in L with {fmt(v)}.{_n}"

        out += _unlabelled_added(full, emb)
        out += term_condition_violations(full, emb, norm, hint=hint, through_extension=extension)
    return out


def term_condition_violations(
    full: RuleScheme,
    emb: Embedding,
    key: Any,
    *,
    hint: Any = None,
    through_extension: bool = True,
    merge: Iterable[tuple[Node, Node]] = (),
) -> list[Violation]:
    """Theorem 4's consistency conditions of the completed scheme *full* for *emb*, on
    its terms: the value of a node on a side is the term that side gives it, two
    values compared through *key* (a :class:`TermNormaliser`, possibly with *merge*d
    orbits).  Shared by :func:`theorem4_violations` and
    :func:`~gmaprewrite.checks.overlap.overlap_consequences` (the orbits an overlap
    unites, *merge*).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> full = completed_scheme(load_library()["remove_edge_inconsistent"], [POS, COL])[0]
    >>> col = full.embeddings_by_name["col"]
    >>> sorted({v.condition for v in term_condition_violations(full, col, TermNormaliser(full.L, full.embeddings_by_name))})
    ['Thm 4 embedding consistency']
    """
    graphs = {"L": full.L, "K": full.K, "R": full.R}
    name = emb.name

    def value(side: str, v: Node) -> Any:
        return value_of(graphs[side].node_label(v), name)

    return embedding_condition_violations(
        full,
        emb,
        theorem="Thm 4",
        value=value,
        key=key,
        show=str,
        full_match=False,
        kind="term",
        hint=hint,
        through_extension=through_extension,
        merge=merge,
    )


def satisfies_theorem4(
    scheme: RuleScheme,
    embeddings: Iterable[Embedding | str] | None = None,
    *,
    refine: bool = True,
    extension: bool = True,
) -> bool:
    """True when the scheme satisfies the conditions of Thm 4 for every embedding.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> s = lib["triangulate_bary"]          # completed with col, L reads a.col, b.col, e.col
    >>> satisfies_theorem4(s, [POS, COL]), satisfies_theorem4(s, [POS, COL], refine=False)
    (True, False)
    """
    return not theorem4_violations(scheme, embeddings, refine=refine, extension=extension)

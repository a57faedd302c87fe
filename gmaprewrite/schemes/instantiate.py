"""Instantiation and application of rule schemes, literally (Defs 9–12, paper §7).

Given a rule scheme r, an embedded G-map G and a *kernel match* m: Lα → G (a match of
the topological structure of L, labels ignored):

1. **evaluation** (Def 9) — every term of L, K, R is evaluated in G *before* the
   transformation, node variables standing for their images (:func:`evaluate_rule`);
2. **topological extension** (Def 10) — L⊕m is the pushout of ``Lα → L`` and
   ``m⟨o⟩: Lα → Gα⟨o⟩(m(Lα))`` (the ⟨o⟩-completion of the matched part, structure
   only), and K⊕m, R⊕m are obtained by applying the evaluated rule to L⊕m by DPO
   (:func:`topological_extension`); with several embeddings the completion is the
   union of the completions along each embedding's orbit type;
3. **embedding propagation** (Def 11) — each graph of the extended rule is relabelled
   through its quotient, embedding by embedding (:func:`propagate_rule`); it exists only
   if every graph is embedding-consistent, otherwise the failure names the graph, the
   orbit and the two clashing labels (Figs 35, 40);
4. **application** (Def 12) — the instantiated rule ``rm: Lm ← Km → Rm`` is applied by
   DPO along the extension m* of m, if m* exists (it may not: Fig 37).

Every intermediate is kept in the :class:`Instantiation` / :class:`SchemeApplication`
objects — this is what a teacher shows.  The engine (:mod:`gmaprewrite.engine`) gives
the same results in place, fast.

Examples
--------
Vertex translation of B in the SPEC §10 object, matched at dart e (paper Fig 30/41a):

>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.examples.objects import two_faces, POS, COL
>>> from gmaprewrite.gmap import GMapGraph
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> G = GMapGraph(two_faces(), 2, (POS, COL))
>>> app = apply_scheme(lib["translate_vertex"], G, {"a": "e"}, params={"v": Vector(1, 0)})
>>> sorted(v for v in app.H.nodes if app.H.node_label(v) != G.graph.node_label(v))
['c', 'e', 'g', 'i']
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..category.derivation import Derivation, derive
from ..category.graph import Graph
from ..category.labels import Labels, label_leq
from ..category.matching import find_matches
from ..category.morphism import Morphism
from ..category.notation import fmt_element as _fmt
from ..category.notation import fmt_label as _fmt_label
from ..category.pushout import Pushout, pushout
from ..category.rule import Rule
from ..errors import (
    EvaluationError,
    GmapRewriteError,
    InstantiationError,
    MatchError,
    RuleError,
    Violation,
    check_dimension,
)
from ..gmap.constraints import GMapGraph
from ..gmap.embedding import embedding_violations
from ..gmap.orbit_type import Embedding
from ..gmap.quotient import propagate
from ..gmap.topological import completion
from .scheme import RuleScheme, complete_scheme
from .terms import AlgebraExtension

__all__ = [
    "DEBUG_HOOKS",
    "Instantiation",
    "SchemeApplication",
    "TopologicalExtension",
    "apply_scheme",
    "evaluate_rule",
    "find_kernel_matches",
    "instantiate",
    "kernel_match",
    "match_from_hooks",
    "overlap_violations",
    "propagate_rule",
    "topological_extension",
    "with_map_embeddings",
]

Dart = Hashable

#: Hooks called by :func:`instantiate` and :func:`apply_scheme` with ``debug=True``, as
#: ``hook(stage, **data)`` at the stages ``"extension"``, ``"extension failed"``,
#: ``"propagation failed"``, ``"instantiation"``, ``"application"`` and
#: ``"application failed"``.  :mod:`gmaprewrite.checks` registers the runtime
#: assertions of Lemmas 1–4 and Theorems 1–4 here (this layer never imports it).
DEBUG_HOOKS: list[Callable[..., None]] = []


def _debug_hooks(debug: bool | Callable[..., None]) -> tuple[Callable[..., None], ...]:
    if not debug:
        return ()
    if callable(debug):
        return (debug,)
    if not DEBUG_HOOKS:
        raise InstantiationError(
            "debug=True but no debug hook is registered: import gmaprewrite.checks (it "
            "registers the runtime assertions of Lemmas 1-4) or pass debug=<callable>"
        )
    return tuple(DEBUG_HOOKS)


def _notify(hooks: tuple[Callable[..., None], ...], stage: str, **data: Any) -> None:
    """Call every debug hook with the stage reached and what it produced."""
    for h in hooks:
        h(stage, **data)


# -- kernel matches -------------------------------------------------------------------------------
def kernel_match(scheme: RuleScheme, G: GMapGraph, node_map: Mapping[Hashable, Dart]) -> Morphism:
    """The kernel match ``m: Lα → G`` given by its node map (arcs follow, Def 9).

    Raises
    ------
    MatchError
        When the node map is not a morphism of the topological structure of L into G.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> str(kernel_match(load_library()["fold_edge"], G, {"i": "a", "k": "c"}))
    '{i↦a, k↦c}'
    >>> kernel_match(load_library()["fold_edge"], G, {"i": "a", "k": "b"})
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.MatchError: not a kernel match of 'fold_edge': arc ('i', 0, 'k') from 'i' to 'k' labelled 0 has no image: the codomain has no arc from 'a' to 'b' with that label
    """
    La = scheme.L.unlabelled()
    try:
        return Morphism.infer(La, G.graph, node_map)
    except GmapRewriteError as exc:
        raise MatchError(f"not a kernel match of {scheme.name!r}: {exc.message}") from None


def find_kernel_matches(
    scheme: RuleScheme, G: GMapGraph, *, limit: int | None = None
) -> list[Morphism]:
    """Every injective kernel match ``Lα → G`` (reference matcher, small maps only).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> len(find_kernel_matches(load_library()["red_face"], G))      # one node: any dart
    14
    >>> sorted(str(m) for m in find_kernel_matches(load_library()["fold_edge"], G))[:2]
    ['{i↦a, k↦c}', '{i↦b, k↦d}']
    """
    return find_matches(scheme.L.unlabelled(), G.graph, limit=limit)


def match_from_hooks(
    scheme: RuleScheme,
    G: GMapGraph,
    hooks: Mapping[Hashable, Dart] | Sequence[Dart] | Dart,
) -> Morphism:
    """The kernel match determined by the images of the hook nodes (one per connected
    component of L), following the α-links: O(|L|) and deterministic, as G-map
    regularity allows (every dart has exactly one i-neighbour).

    Parameters
    ----------
    hooks
        ``{hook node: dart}``, or the darts in the order of ``scheme.hooks``, or a single
        dart when L is connected.

    Raises
    ------
    MatchError
        When a hook is missing or unknown, the walk reaches one node of L at two darts,
        two nodes at one dart (non-injective), or an arc of L has no image.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> s = load_library()["remove_edge"]
    >>> s.hooks, str(match_from_hooks(s, GMapGraph(two_faces(), 2, (POS, COL)), "c"))
    (('c',), '{c↦c, e↦e, f↦f, g↦g, h↦h, i↦i, j↦j, d↦d}')
    """
    if isinstance(hooks, Mapping):
        given = dict(hooks)
    elif isinstance(hooks, (list, tuple)):
        if len(hooks) != len(scheme.hooks):
            raise MatchError(
                f"{scheme.name!r} has {len(scheme.hooks)} hook(s) "
                f"({', '.join(map(_fmt, scheme.hooks))}); {len(hooks)} dart(s) given"
            )
        given = dict(zip(scheme.hooks, hooks))
    else:
        if len(scheme.hooks) != 1:
            raise MatchError(
                f"{scheme.name!r} has {len(scheme.hooks)} hooks; give one dart per hook"
            )
        given = {scheme.hooks[0]: hooks}
    for h in given:
        if h not in scheme.hooks:
            raise MatchError(
                f"{_fmt(h)} is not a hook of {scheme.name!r} (hooks: "
                f"{', '.join(map(_fmt, scheme.hooks))})"
            )
    for h in scheme.hooks:
        if h not in given:
            raise MatchError(f"hook {_fmt(h)} of {scheme.name!r} has no dart")
    L = scheme.L
    vm: dict[Hashable, Dart] = {}
    for h, d in given.items():
        if not G.graph.has_node(d):
            raise MatchError(f"hook {_fmt(h)} is given dart {_fmt(d)}, which is not in the map")
        vm[h] = d
    queue = list(given)
    while queue:
        u = queue.pop()
        for e in L.out_arcs(u):
            v = L.target(e)
            d = G.alpha(vm[u], L.arc_label(e))
            if v in vm:
                if vm[v] != d:
                    raise MatchError(
                        f"{scheme.name!r} does not match at these hooks: following "
                        f"{_fmt(u)} –{L.arc_label(e)}– {_fmt(v)} reaches dart {_fmt(d)}, but "
                        f"{_fmt(v)} is already matched to {_fmt(vm[v])}"
                    )
            else:
                vm[v] = d
                queue.append(v)
    seen: dict[Dart, Hashable] = {}
    for v, d in vm.items():
        if d in seen:
            raise MatchError(
                f"{scheme.name!r} does not match at these hooks: nodes {_fmt(seen[d])} and "
                f"{_fmt(v)} would both be dart {_fmt(d)} (matches are injective)"
            )
        seen[d] = v
    return kernel_match(scheme, G, vm)


# -- Def 9 ----------------------------------------------------------------------------------------
def _evaluate_graph(
    S: Graph, A_G: AlgebraExtension, assignment: Mapping[str, Dart], where: str = ""
) -> Graph:
    labels: dict[Hashable, Any] = {}
    for v, lab in S.node_items():
        if lab is None:
            labels[v] = None
            continue
        out = {}
        for k, t in lab.items():
            try:
                out[k] = A_G.evaluate(t, assignment)
            except EvaluationError as exc:  # say which rule, side and node (issue 20.4)
                raise EvaluationError(
                    f"{where}node {v}, {k} = {t}: {exc.message}", exc.violations
                ) from None
        labels[v] = Labels(out)
    return S.with_node_labels(labels)


def evaluate_rule(
    scheme: RuleScheme, G: GMapGraph, m: Morphism, params: Mapping[str, Any] | None = None
) -> Rule:
    """The evaluated rule ``r_mV: L_mV ← K_mV → R_mV`` (Def 9): every term of the
    scheme evaluated in G before the transformation, node variable v read as m(v).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> s, G = load_library()["remove_edge"], GMapGraph(two_faces(), 2, (POS, COL))
    >>> r = evaluate_rule(s, G, match_from_hooks(s, G, "c"))
    >>> str(r.L.node_label("c")["col"]), str(r.R.node_label("c")["col"])     # mix(e.col, g.col)
    ('yellow', 'grey')
    """
    pvals = dict(params or {})
    missing = sorted(set(scheme.params) - set(pvals))
    if missing:
        raise InstantiationError(
            f"rule {scheme.name!r} needs the parameter(s) {', '.join('$' + p for p in missing)}; "
            "pass params={...}"
        )
    assignment = {str(v): m.node(v) for v in scheme.L.nodes}
    A_G = AlgebraExtension(G, scheme.algebra, pvals)  # Def 8
    return Rule(
        _evaluate_graph(scheme.L, A_G, assignment, f"rule {scheme.name!r}, L, "),
        _evaluate_graph(scheme.K, A_G, assignment, f"rule {scheme.name!r}, K, "),
        _evaluate_graph(scheme.R, A_G, assignment, f"rule {scheme.name!r}, R, "),
        name=scheme.name,
    )


# -- Def 10 ---------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TopologicalExtension:
    """The topological extension ``r⊕m`` of an evaluated rule (Def 10).

    Attributes
    ----------
    rule
        ``L⊕m ← K⊕m → R⊕m``.
    completion
        ``Gα⟨o⟩(m(Lα))``: the completed orbits around the matched part (structure only).
    pushout
        The pushout defining L⊕m (``inl = m′: L → L⊕m``, ``inr: completion → L⊕m``).
    derivation
        The DPO step of the evaluated rule on L⊕m giving K⊕m and R⊕m.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> ext = instantiate(load_library()["red_face"], G, {"a": "a"}).extension           # L⊕m: the whole face ⟨0 1⟩ of a, and its vertices ⟨1 2⟩
    >>> sorted(ext.completion.nodes), len(ext.rule.L.nodes), len(ext.rule.R.nodes)
    (['a', 'b', 'c', 'd', 'e', 'f'], 6, 6)
    """

    rule: Rule
    completion: Graph
    pushout: Pushout
    derivation: Derivation


def topological_extension(
    rule: Rule, G: GMapGraph, m: Morphism, embeddings: Iterable[Embedding]
) -> TopologicalExtension:
    """The topological extension of *rule* along the kernel match *m* (Def 10).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> s, G = load_library()["red_face"], GMapGraph(two_faces(), 2, (COL,))
    >>> m = kernel_match(s, G, {"a": "e"})
    >>> ext = topological_extension(evaluate_rule(s, G, m), G, m, s.embeddings)
    >>> len(ext.rule.L.nodes), str(ext.rule.L.node_label("a")["col"])   # L⊕m: the face of e
    (6, 'yellow')
    >>> ext.pushout.inr.node("e"), ext.pushout.inr.node("a")     # e is L's a; G's a is renamed
    ('a', ('a', 1))
    """
    Ga = G.graph.unlabelled()
    image = Ga.subgraph(set(m.node_map.values()), set(m.arc_map.values()))
    nodes: dict[Dart, None] = {}
    arcs: dict[Hashable, None] = dict.fromkeys(image.arcs)
    nodes.update(dict.fromkeys(image.nodes))
    for emb in embeddings:
        C = completion(Ga, image, emb.orbit)
        nodes.update(dict.fromkeys(C.nodes))
        arcs.update(dict.fromkeys(C.arcs))
    comp = Ga.subgraph(nodes, arcs)
    La = rule.L.unlabelled()
    m_o = Morphism(La, comp, m.node_map, m.arc_map)
    incl = Morphism(La, rule.L, {v: v for v in La.nodes}, {e: e for e in La.arcs})
    po = pushout(incl, m_o)
    der = derive(po.apex, rule, po.inl)
    ext = Rule(po.apex, der.D, der.H, name=None if rule.name is None else f"{rule.name}⊕m")
    return TopologicalExtension(ext, comp, po, der)


# -- Def 11 ---------------------------------------------------------------------------------------
def propagate_rule(rule: Rule, embeddings: Iterable[Embedding]) -> Rule:
    """The embedding propagation ``rπ`` of an extended rule (Def 11), embedding by
    embedding.

    Raises
    ------
    InstantiationError
        When a graph of the rule is not embedding-consistent: the violations name the
        graph (L, K or R of the extended rule), the orbit and the clashing labels.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> s, G = load_library()["red_face"], GMapGraph(two_faces(), 2, (COL,))
    >>> m = kernel_match(s, G, {"a": "e"})
    >>> ext = topological_extension(evaluate_rule(s, G, m), G, m, s.embeddings)
    >>> sorted({str(lab["col"]) for _, lab in propagate_rule(ext.rule, s.embeddings).R.node_items()})
    ['red']
    """
    graphs = {"L⊕m": rule.L, "K⊕m": rule.K, "R⊕m": rule.R}
    problems: list[Violation] = []
    for emb in embeddings:
        for side, S in graphs.items():
            for v in embedding_violations(S, emb):
                problems.append(
                    Violation(
                        "Def 11 propagation",
                        f"in {side}: {v.message}",
                        v.elements,
                        clause=emb.name,
                    )
                )
    if problems:
        raise InstantiationError(
            f"rule {rule.name!r} cannot be instantiated: the extended rule is not "
            "embedding-consistent, so the propagation does not exist (Def 11)",
            problems,
        )
    out = dict(graphs)
    for emb in embeddings:
        out = {side: propagate(S, emb) for side, S in out.items()}
    try:
        return Rule(out["L⊕m"], out["K⊕m"], out["R⊕m"], name=rule.name)
    except RuleError as exc:
        raise InstantiationError(
            f"the propagated rule of {rule.name!r} is not a rule (Def 1): this contradicts "
            "Lemma 4 for a scheme that passes Theorem 4 — check the scheme with "
            "gmaprewrite.checks",
            exc.violations,
        ) from None


# -- Lemma 2 --------------------------------------------------------------------------------------
def overlap_violations(
    scheme: RuleScheme, G: GMapGraph, m: Morphism, embeddings: Iterable[Embedding] | None = None
) -> list[Violation]:
    """The non-overlap condition of Lemma 2 on a kernel match: two nodes of L in
    different ⟨o⟩-orbits of L must have images in different ⟨o⟩-orbits of G.

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig40, fig40_square
    >>> ex, ok = fig40(), fig40_square()
    >>> m = match_from_hooks(ex.rule, ex.gmap(), ex.match)
    >>> [v.elements for v in overlap_violations(ex.rule, ex.gmap(), m)]
    [('o', 'r')]
    >>> overlap_violations(ok.rule, ok.gmap(), match_from_hooks(ok.rule, ok.gmap(), ok.match))
    []
    """
    from ..gmap.topological import orbit_representatives

    out = []
    for emb in embeddings if embeddings is not None else scheme.embeddings:
        rep_L = orbit_representatives(scheme.L, emb.orbit)
        rep_G = orbit_representatives(G.graph, emb.orbit)
        seen: dict[Dart, Hashable] = {}
        for v in scheme.L.nodes:
            gv = rep_G[m.node(v)]
            if gv in seen and rep_L[seen[gv]] != rep_L[v]:
                w = seen[gv]
                out.append(
                    Violation(
                        "Lemma 2 non-overlap",
                        f"nodes {_fmt(w)} and {_fmt(v)} are in different {emb.orbit}-orbits of L "
                        f"but their images {_fmt(m.node(w))} and {_fmt(m.node(v))} are in one "
                        f"{emb.orbit}-orbit of the map: the extension would merge them "
                        f"({emb.name} overlap)",
                        (w, v),
                        clause=emb.name,
                    )
                )
            else:
                seen.setdefault(gv, v)
    return out


# -- Def 12 ---------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Instantiation:
    """Every step of the instantiation of a scheme along a kernel match (Def 12).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> inst = instantiate(load_library()["red_face"], G, {"a": "a"})
    >>> inst.has_extended_match(), sorted(inst.extended_match().node_map.values())
    (True, ['a', 'b', 'c', 'd', 'e', 'f'])
    >>> sorted({str(inst.apply().H.node_label(v)["col"]) for v in "abcdef"})
    ['red']
    """

    scheme: RuleScheme
    G: GMapGraph
    kernel_match: Morphism
    params: Mapping[str, Any]
    evaluated: Rule
    extension: TopologicalExtension
    rule: Rule

    def extended_match_violations(self) -> list[Violation]:
        """Why the extension m*: Lm → G of the kernel match does not exist (Fig 37).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> G = GMapGraph(two_faces(), 2, (POS, COL))
        >>> inst = instantiate(load_library()["red_face"], G, {"a": "a"})
        >>> inst.extended_match_violations()
        []
        """
        vm, _ = self._extended_maps()
        Lm, Gg = self.rule.L, self.G.graph
        out = []
        for x, lab in Lm.node_items():
            if not label_leq(lab, Gg.node_label(vm[x])):
                out.append(
                    Violation(
                        "Def 12 m*",
                        f"node {_fmt(x)} is labelled {_fmt_label(lab)} in the instantiated L but "
                        f"its dart {_fmt(vm[x])} is labelled {_fmt_label(Gg.node_label(vm[x]))}; "
                        "the instance does not match the map",
                        (x, vm[x]),
                    )
                )
        return out

    def has_extended_match(self) -> bool:
        """True when m* exists (see :meth:`extended_match_violations`)."""
        return not self.extended_match_violations()

    def _extended_maps(self) -> tuple[dict, dict]:
        po = self.extension.pushout
        m = self.kernel_match
        vm: dict[Hashable, Dart] = {}
        am: dict[Hashable, Hashable] = {}
        for v in po.inl.dom.nodes:
            vm[po.inl.node(v)] = m.node(v)
        for e in po.inl.dom.arcs:
            am[po.inl.arc(e)] = m.arc(e)
        for c in po.inr.dom.nodes:
            vm[po.inr.node(c)] = c
        for e in po.inr.dom.arcs:
            am[po.inr.arc(e)] = e
        return vm, am

    def extended_match(self) -> Morphism:
        """The extension ``m*: Lm → G`` of the kernel match (Def 12).

        Raises
        ------
        InstantiationError
            When it does not exist (the instantiated labels differ from the map's).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> G = GMapGraph(two_faces(), 2, (POS, COL))
        >>> inst = instantiate(load_library()["red_face"], G, {"a": "e"})
        >>> ms = inst.extended_match()           # Lm → G: the face of e and (for pos) its vertex
        >>> ms.dom is inst.rule.L, sorted(ms.node_map.values())
        (True, ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'i'])
        """
        problems = self.extended_match_violations()
        if problems:
            raise InstantiationError(
                f"rule {self.scheme.name!r} is instantiated but cannot be applied: there is no "
                "match m* of the instantiated rule extending the kernel match (Def 12)",
                problems,
            )
        vm, am = self._extended_maps()
        return Morphism(self.rule.L, self.G.graph, vm, am)

    def apply(self) -> SchemeApplication:
        """Apply the instantiated rule along m* by DPO (Def 12)."""
        ms = self.extended_match()
        der = derive(self.G.graph, self.rule, ms)
        return SchemeApplication(self, ms, der)


@dataclass(frozen=True, eq=False)
class SchemeApplication:
    """The application ``G ⇒r,m H`` of a scheme (Def 12) with every intermediate.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> app = apply_scheme(load_library()["remove_edge"], G, "c")
    >>> app.result().graph.node_label("a")["col"], len(app.H.nodes)       # one grey face
    (Color(Fraction(1, 2), Fraction(1, 2), Fraction(1, 2)), 10)
    >>> sorted(app.derivation.rule.deleted_nodes)
    ['e', 'f', 'g', 'h']
    """

    instantiation: Instantiation
    extended_match: Morphism
    derivation: Derivation

    @property
    def H(self) -> Graph:
        """The result graph."""
        return self.derivation.H

    def result(self, *, total: bool = True) -> GMapGraph:
        """H as a validated embedded G-map (raises NotAGMapError / EmbeddingError if not).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> G = GMapGraph(two_faces(), 2, (POS, COL))
        >>> app = apply_scheme(load_library()["red_face"], G, {"a": "e"})
        >>> H = app.result()                                # validated: Def 4 and Def 5
        >>> H.dimension, str(H.label("a", "col")), str(H.label("g", "col"))
        (2, 'red', 'blue')
        """
        G = self.instantiation.G
        return GMapGraph(self.H, G.dimension, G.embeddings, total=total)

    def _repr_svg_(self) -> str | None:
        """Jupyter display (drawn by :mod:`gmaprewrite.draw`, imported on demand)."""
        from gmaprewrite.draw import repr_svg

        return repr_svg(self)

    def _repr_png_(self) -> bytes | None:
        """Jupyter display as PNG (see :meth:`_repr_svg_`)."""
        from gmaprewrite.draw import repr_png

        return repr_png(self)


def with_map_embeddings(scheme: RuleScheme, embeddings: Iterable[Embedding]) -> RuleScheme:
    """The scheme over the map's embeddings, implicit labels added
    (:func:`~gmaprewrite.schemes.scheme.complete_scheme`): a rule written for pos alone
    keeps the colours of the faces it touches consistent.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> s = with_map_embeddings(load_library()["fold_edge"], [POS, COL])
    >>> [e.name for e in s.embeddings], str(s.term("R", "u", "col"))     # u joins the face of i
    (['pos', 'col'], 'i.col')
    """
    return complete_scheme(scheme, embeddings)


def _as_kernel_match(
    scheme: RuleScheme, G: GMapGraph, match: Morphism | Mapping[Hashable, Dart]
) -> Morphism:
    if isinstance(match, Morphism):
        if match.dom != scheme.L.unlabelled() or match.cod != G.graph:
            raise MatchError("the kernel match must be a morphism Lα → G")
        return match
    hooks_only = set(match) <= set(scheme.hooks) and len(match) < len(scheme.L.nodes)
    return match_from_hooks(scheme, G, match) if hooks_only else kernel_match(scheme, G, match)


def instantiate(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Dart],
    params: Mapping[str, Any] | None = None,
    *,
    complete: bool = True,
    debug: bool | Callable[..., None] = False,
) -> Instantiation:
    """The instantiation ``rm = ((r_mV)⊕m)π`` of *scheme* along a kernel match (Def 12).

    Parameters
    ----------
    match
        A kernel match ``Lα → G``, its node map, or the darts of the hooks
        ``{hook: dart}`` (the rest follows the α-links).
    complete
        First extend the scheme to the map's embeddings (:func:`with_map_embeddings`).
    debug
        ``True``: call the registered :data:`DEBUG_HOOKS` at each stage (with
        :mod:`gmaprewrite.checks` imported, the lemmas are asserted); a callable: call
        it instead.

    Raises
    ------
    DimensionError
        The scheme's dimension is not the map's (checked first).
    MatchError, InstantiationError
        With the reason: no kernel match, missing parameter, propagation impossible
        (which orbit, which labels).

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> s, G = load_library()["translate_vertex"], GMapGraph(two_faces(), 2, (POS, COL))
    >>> inst = instantiate(s, G, {"a": "e"}, {"v": Vector(1, 0)})
    >>> len(inst.rule.L.nodes), inst.rule.R.node_label("g")["pos"]     # B = (0, 1) moves
    (8, Point(1, 1))
    >>> instantiate(s, G, {"a": "e"})
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.InstantiationError: rule 'translate_vertex' needs the parameter(s) $v; pass params={...}
    """
    check_dimension(scheme.name, scheme.dimension, G.dimension)
    if complete:
        try:
            scheme = with_map_embeddings(scheme, G.embeddings)
        except RuleError as exc:
            raise InstantiationError(
                f"rule {scheme.name!r} cannot be used on a map with embeddings "
                f"{', '.join(e.name for e in G.embeddings)}: completed with the map's "
                "embeddings it is not a rule scheme (an added dart gets no value for an "
                "embedding the rule does not define)",
                exc.violations,
            ) from None
    hooks = _debug_hooks(debug)
    m = _as_kernel_match(scheme, G, match)
    evaluated = evaluate_rule(scheme, G, m, params)
    stage = dict(scheme=scheme, G=G, match=m, params=dict(params or {}), evaluated=evaluated)
    try:
        ext = topological_extension(evaluated, G, m, scheme.embeddings)
    except GmapRewriteError as exc:
        _notify(hooks, "extension failed", error=exc, **stage)
        raise InstantiationError(
            f"the topological extension of {scheme.name!r} failed (Def 10): {exc.message}",
            exc.violations,
        ) from None
    _notify(hooks, "extension", extension=ext, **stage)
    try:
        rm = propagate_rule(ext.rule, scheme.embeddings)
    except InstantiationError as exc:
        _notify(hooks, "propagation failed", extension=ext, error=exc, **stage)
        overlaps = overlap_violations(scheme, G, m)
        if not overlaps:
            raise
        raise InstantiationError(
            f"rule {scheme.name!r} cannot be instantiated at this match: the kernel match "
            "overlaps (Lemma 2), so the extension merges orbits that the rule labels "
            "differently and the propagation does not exist (Def 11)",
            overlaps + list(exc.violations),
        ) from None
    inst = Instantiation(scheme, G, m, dict(params or {}), evaluated, ext, rm)
    _notify(hooks, "instantiation", instantiation=inst)
    return inst


def apply_scheme(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Dart],
    params: Mapping[str, Any] | None = None,
    *,
    complete: bool = True,
    debug: bool | Callable[..., None] = False,
) -> SchemeApplication:
    """Instantiate *scheme* along *match* and apply it to *G* (Def 12), literally.

    ``debug`` is passed to :func:`instantiate`; the hooks also see the application.

    Raises
    ------
    MatchError, InstantiationError, DerivationError
        With the reason; G is a value and is never modified.

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> app = apply_scheme(load_library()["fold_edge"], G, {"i": "a", "k": "c"}, {"w": Vector(0, 1)})
    >>> len(app.H.nodes), app.result().graph.node_label("u")["pos"], G.graph == two_faces()
    (16, Point(Fraction(1, 2), Fraction(5, 2)), True)
    """
    hooks = _debug_hooks(debug)
    inst = instantiate(scheme, G, match, params, complete=complete, debug=debug)
    try:
        app = inst.apply()
    except GmapRewriteError as exc:
        _notify(hooks, "application failed", instantiation=inst, error=exc)
        raise
    _notify(hooks, "application", application=app)
    return app

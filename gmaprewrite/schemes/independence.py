"""Independence of two applications of G-map rule schemes (Def 12), and both orders.

A scheme application is the DPO step of its *instance* ``rm: Lm ← Km → Rm`` along the
extended match ``m*`` (:func:`~gmaprewrite.schemes.instantiate.apply_scheme`): Lm
holds the matched pattern **and** the embedding orbits the extension completed, every
node labelled after propagation (Def 11).  Two applications at kernel matches m1, m2
of one map G are **independent** when

1. their instances are parallel independent in the Habel–Plump category
   (:mod:`gmaprewrite.category.independence`), read on G-maps:

   - *delete–use*: one deletes a dart or an α-link that the other's extended match
     contains — the other's pattern, or an orbit its extension completed (deleting or
     re-linking an i-link of an ⟨o⟩-orbit with i ∈ o changes that orbit, and with it
     the other's instance);
   - *change–use*: one rewrites an embedding value (the orbit is unlabelled in Km)
     on an orbit the other's extended match labels after propagation — the other
     reads it, guards it (Fig 37) or rewrites it too;

2. neither changes what the other's **terms read outside its instance**: a term
   ``a.α2.col`` or ``pos⟨0 1⟩(a)`` reads darts, α-links and values that the
   extension does not contain (*delete–read*, *change–read*).  The reads are
   recorded while the terms are evaluated (Def 9), not guessed from their syntax.

Then each scheme still applies after the other at the same kernel node map, its
instance is the same up to the other's new darts, and both orders give isomorphic
G-maps: :func:`church_rosser` replays them (property-tested by brute force in
``tests/schemes/test_independence.py``).  The conditions are sufficient, not
necessary: two triangulations of neighbouring faces add darts to a shared vertex
orbit (each deletes a 1-link of it, a *delete–use*), and the orders still commute;
:func:`replay` says which conflicts are real (``disable``, ``diverge``) and which are
not (``commute``).

Examples
--------
Translating vertex B and colouring the triangle red are independent (the instances
touch one vertex orbit and one face orbit, each labelled only for its own embedding);
translating B and removing the edge B–C are not (the removal deletes darts and links
of B, and each rewrites a value of B's vertex orbit that the other's instance labels):

>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.examples.objects import COL, POS, two_faces
>>> from gmaprewrite.gmap import GMapGraph
>>> from gmaprewrite.schemes.library import load_library
>>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
>>> t = scheme_step(lib["translate_vertex"], G, {"a": "e"}, {"v": Vector(1, 0)})
>>> r = scheme_step(lib["red_face"], G, {"a": "a"})
>>> independence_violations(t, r)
[]
>>> replay(t, r).outcome
'commute'
>>> e = scheme_step(lib["remove_edge"], G, "c")
>>> [(v.clause, v.details[0][1]) for v in independence_violations(t, e)]
[('delete–use', 'remove_edge'), ('delete–use', 'remove_edge'), ('change–use', 'remove_edge'), ('change–use', 'translate_vertex')]
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..category.independence import factor_through
from ..category.isomorphism import is_isomorphic
from ..category.labels import label_kinds
from ..category.morphism import Morphism
from ..category.notation import fmt_element as _fmt
from ..data.terms import App, Term, TermVisitor
from ..errors import GmapRewriteError, Violation
from ..gmap.constraints import GMapGraph
from ..gmap.orbit_type import OrbitType
from ..gmap.topological import orbit
from .instantiate import SchemeApplication, _as_kernel_match, apply_scheme, with_map_embeddings
from .scheme import RuleScheme
from .terms import MAP_CASES, AlgebraExtension, Collect, LabelOf, Neighbour, NodeVar

__all__ = [
    "Reads",
    "Replay",
    "SchemeStep",
    "church_rosser",
    "independence_violations",
    "is_independent",
    "read_footprint",
    "recorded_reads",
    "replay",
    "scheme_step",
]

Dart = Hashable


@dataclass(frozen=True)
class Reads:
    """What a scheme's terms read in the map (Def 9): ``labels`` are ``(dart,
    embedding)`` pairs, ``arcs`` the α-links followed or whose orbit was collected."""

    labels: frozenset[tuple[Dart, str]] = frozenset()
    arcs: frozenset[Hashable] = frozenset()


class _Recorder:
    """A MapView (Def 8) over a literal G-map that records every read."""

    def __init__(self, G: GMapGraph) -> None:
        self.G = G
        self.labels: set[tuple[Dart, str]] = set()
        self.arcs: set[Hashable] = set()

    def _arc(self, dart: Dart, i: int) -> None:
        g = self.G.graph
        for e in g.out_arcs(dart):
            if g.arc_label(e) == i:
                self.arcs.add(e)

    def alpha(self, dart: Dart, i: int) -> Dart:
        self._arc(dart, i)
        return self.G.alpha(dart, i)

    def label(self, dart: Dart, embedding: str) -> Any:
        self.labels.add((dart, embedding))
        return self.G.label(dart, embedding)

    def collect(self, dart: Dart, o: OrbitType, embedding: str):
        sub = orbit(self.G.graph, dart, o)
        self.labels.update((d, embedding) for d in sub.nodes)
        self.arcs.update(sub.arcs)
        return self.G.collect(dart, o, embedding)


def recorded_reads(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Dart],
    params: Mapping[str, Any] | None = None,
) -> Reads:
    """Every dart value and α-link the terms of L, K and R read at this kernel match,
    recorded during their evaluation (Def 9) on the scheme completed with the map's
    embeddings.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> rd = recorded_reads(load_library()["propagate_color"], G, {"a": "e"})
    >>> sorted(rd.labels), sorted(rd.arcs)               # e.col and e.α2.col = g.col
    ([('e', 'col'), ('g', 'col')], [('e', 2, 'g')])
    """
    sc = with_map_embeddings(scheme, G.embeddings)
    m = _as_kernel_match(sc, G, match)
    rec = _Recorder(G)
    A = AlgebraExtension(rec, sc.algebra, dict(params or {}))
    assignment = {str(v): m.node(v) for v in sc.L.nodes}
    for S in (sc.L, sc.K, sc.R):
        for _v, lab in S.node_items():
            if lab is not None:
                for t in lab.values():
                    A.evaluate(t, assignment)
    return Reads(frozenset(rec.labels), frozenset(rec.arcs))


def read_footprint(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Dart],
    params: Mapping[str, Any] | None = None,
) -> Reads:
    """The reads of :func:`recorded_reads` found from the terms' shape, without
    evaluating them (the fast path of :mod:`gmaprewrite.checks.critical_pairs`).

    Node terms are strict (an application evaluates every argument, Def 8) and have no
    conditionals, so an evaluation that succeeds reads exactly: for each ``t.π`` the
    π-label of the dart of t, for each ``π⟨o⟩(t)`` the π-labels and α-links of the
    orbit ⟨o⟩ of that dart, and for each ``t.αi`` the i-link of the dart of t — which
    this walk collects without computing a value (no quotient, no algebra).  Equal to
    :func:`recorded_reads` wherever the scheme applies (property-tested).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> s = load_library()["propagate_color"]
    >>> read_footprint(s, G, {"a": "e"}) == recorded_reads(s, G, {"a": "e"})
    True
    """
    sc = with_map_embeddings(scheme, G.embeddings)
    m = _as_kernel_match(sc, G, match)
    rec = _Recorder(G)
    assignment = {str(v): m.node(v) for v in sc.L.nodes}

    walk = _Footprint(G, rec, assignment)
    for S in (sc.L, sc.K, sc.R):
        for _v, lab in S.node_items():
            if lab is None:
                continue
            for t in lab.values():
                walk.visit(t)
    return Reads(frozenset(rec.labels), frozenset(rec.arcs))


class _Footprint(TermVisitor):
    """The walk of :func:`read_footprint`: records what an evaluation of the term reads
    (``t.π``: a label; ``π⟨o⟩(t)``: the orbit's labels and links; ``t.αi``: a link)."""

    cases = MAP_CASES

    def __init__(self, G: GMapGraph, rec: _Recorder, assignment: Mapping[str, Dart]) -> None:
        self.G = G
        self.rec = rec
        self.assignment = assignment

    def visit_node_var(self, t: NodeVar) -> Dart:
        return self.assignment[t.name]

    def visit_neighbour(self, t: Neighbour) -> Dart:
        return self.rec.alpha(self.visit(t.node), t.i)

    def visit_label_of(self, t: LabelOf) -> None:
        self.rec.labels.add((self.visit(t.node), t.embedding))

    def visit_collect(self, t: Collect) -> None:
        sub = orbit(self.G.graph, self.visit(t.node), t.orbit)
        self.rec.labels.update((d, t.embedding) for d in sub.nodes)
        self.rec.arcs.update(sub.arcs)

    def visit_app(self, t: App) -> None:
        for a in t.args:
            self.visit(a)

    def visit_param(self, t: Term) -> None:
        return None  # reads nothing of the map

    visit_const = visit_var = visit_param

    def visit_other(self, t: Term) -> None:  # pragma: no cover - the parser refuses
        raise GmapRewriteError(f"{t} is not a term of Ω_Map (Def 7)")


@dataclass(frozen=True, eq=False)
class SchemeStep:
    """One scheme application on a map, with what it reads (see :func:`scheme_step`)."""

    scheme: RuleScheme
    G: GMapGraph
    node_map: Mapping[Hashable, Dart]
    params: Mapping[str, Any]
    application: SchemeApplication
    reads: Reads
    name: str = field(default="")

    @property
    def H(self) -> GMapGraph:
        """The result, validated (Def 4, Def 5)."""
        return self.application.result()


def scheme_step(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Dart] | Dart,
    params: Mapping[str, Any] | None = None,
    *,
    name: str | None = None,
    reads: str = "recorded",
) -> SchemeStep:
    """Apply *scheme* at *match* (a kernel match, node map, hooks, or one hook dart) on
    G, literally, keeping the application and the reads of its terms: ``"recorded"``
    while evaluating them again (:func:`recorded_reads`, the reference) or ``"static"``
    from their shape (:func:`read_footprint`, equal, faster).

    Raises
    ------
    MatchError, InstantiationError, DerivationError
        When the scheme does not apply there.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> st = scheme_step(load_library()["remove_edge"], GMapGraph(two_faces(), 2, (POS, COL)), "c")
    >>> len(st.H.graph.nodes), st.name
    (10, 'remove_edge')
    """
    if not isinstance(match, (Mapping, Morphism)):
        match = {scheme.hooks[0]: match} if len(scheme.hooks) == 1 else match
    app = apply_scheme(scheme, G, match, params)
    km = app.instantiation.kernel_match
    if reads not in ("recorded", "static"):
        raise GmapRewriteError(f"reads={reads!r}: choose 'recorded' or 'static'")
    rd = (recorded_reads if reads == "recorded" else read_footprint)(scheme, G, km, params)
    return SchemeStep(
        scheme, G, dict(km.node_map), dict(params or {}), app, rd, name or scheme.name
    )


def _orbit_name(G: GMapGraph, emb: str) -> str:
    try:
        return str(G.embedding(emb).orbit)
    except GmapRewriteError:
        return "?"


def _group(
    out: list[Violation],
    clause: str,
    actor: SchemeStep,
    user: SchemeStep,
    xs: list[Hashable],
    kind: str,
) -> None:
    """One violation for the elements *xs* of one clause and one kind (``"darts"``,
    ``"α-links"`` or an embedding name) in one direction."""
    if not xs:
        return
    xs = list(dict.fromkeys(xs))
    shown = ", ".join(_fmt(x) for x in xs[:6]) + (" …" if len(xs) > 6 else "")
    if clause.startswith("delete"):
        msg = f"{actor.name} deletes {kind} {shown}, which {user.name} " + (
            "matches (in its extended pattern)" if clause == "delete–use" else "reads"
        )
    else:
        orb = _orbit_name(actor.G, kind)
        how = (
            "labels in its instance (reads, guards or rewrites it)"
            if clause == "change–use"
            else "reads in a term"
        )
        msg = f"{actor.name} rewrites {kind} on the {orb}-orbit of {shown}, whose value {user.name} {how}"
    details: tuple[tuple[str, Any], ...] = (
        ("by", actor.name),
        ("against", user.name),
        ("elements", tuple(xs)),
    )
    if not clause.startswith("delete"):
        details += (("embedding", kind),)
    out.append(Violation("independence", msg, tuple(xs), clause=clause, details=details))


def independence_violations(first: SchemeStep, second: SchemeStep) -> list[Violation]:
    """Why two scheme applications on one map are not independent (module docstring);
    empty when they are.

    Each violation has a clause (``delete–use``, ``change–use``, ``delete–read``,
    ``change–read``) and details ``by`` (the application that deletes or rewrites),
    ``against`` (the one that needs it), ``elements`` and ``embedding``.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
    >>> p = scheme_step(lib["propagate_color"], G, {"a": "e"})   # the triangle takes the square's colour
    >>> r = scheme_step(lib["red_face"], G, {"a": "g"})          # the square turns red
    >>> for v in independence_violations(p, r): print(v)
    [independence / change–read] red_face rewrites col on the ⟨0 1⟩-orbit of g, whose value propagate_color reads in a term
    """
    if first.G.graph != second.G.graph:
        raise GmapRewriteError("the two applications must be on the same map")
    out: list[Violation] = []
    for actor, user in ((second, first), (first, second)):
        D = actor.application.derivation.D
        ms = user.application.extended_match
        _, bad = factor_through(ms, D)
        darts: list[Hashable] = []
        links: list[Hashable] = []
        chg: dict[str, list[Hashable]] = {}
        Lm = ms.dom
        G = actor.G.graph
        for what, x, y in bad:
            if what == "missing":
                darts.append(y)
            elif what == "missing arc":
                links.append(y)
            elif what == "label":
                have = D.node_label(y)
                for k in label_kinds(Lm.node_label(x)):
                    if have is None or k not in have:
                        chg.setdefault(k, []).append(y)
        rdarts: list[Hashable] = []
        rlinks: list[Hashable] = []
        rchg: dict[str, list[Hashable]] = {}
        for d, k in sorted(user.reads.labels, key=repr):
            if not D.has_node(d):
                if d not in darts:
                    rdarts.append(d)
                continue
            had, now = G.node_label(d), D.node_label(d)
            lost = had is not None and k in had and (now is None or k not in now)
            if lost and d not in chg.get(k, ()):
                rchg.setdefault(k, []).append(d)
        for a in sorted(user.reads.arcs, key=repr):
            if not D.has_arc(a) and a not in links:
                rlinks.append(a)
        _group(out, "delete–use", actor, user, darts, "darts")
        _group(out, "delete–use", actor, user, links, "α-links")
        for k, xs in chg.items():
            _group(out, "change–use", actor, user, xs, k)
        _group(out, "delete–read", actor, user, rdarts, "darts")
        _group(out, "delete–read", actor, user, rlinks, "α-links")
        for k, xs in rchg.items():
            _group(out, "change–read", actor, user, xs, k)
    return out


def is_independent(first: SchemeStep, second: SchemeStep) -> bool:
    """True when :func:`independence_violations` finds nothing.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
    >>> s = scheme_step(lib["red_face"], G, {"a": "a"})
    >>> is_independent(s, s)                     # both rewrite the triangle's colour
    False
    """
    return not independence_violations(first, second)


@dataclass(frozen=True, eq=False)
class Replay:
    """Both orders of two scheme applications, each re-instantiated on the other's
    result at the same kernel node map.

    ``outcome`` is ``"commute"`` (both orders apply, isomorphic results), ``"diverge"``
    (both apply, non-isomorphic results) or ``"disable"`` (in at least one order the
    second application does not exist; ``failures`` says why).
    """

    first: SchemeStep
    second: SchemeStep
    H12: GMapGraph | None
    H21: GMapGraph | None
    outcome: str
    failures: tuple[str, ...] = ()


def _then(step: SchemeStep, other: SchemeStep) -> tuple[SchemeStep | None, str | None]:
    """*other* applied after *step*, at the same kernel node map, on step's result."""
    try:
        H = step.H
        return scheme_step(other.scheme, H, other.node_map, other.params), None
    except GmapRewriteError as exc:
        return None, f"{other.name} after {step.name}: {exc.message}"


def replay(first: SchemeStep, second: SchemeStep) -> Replay:
    """Apply the two applications in both orders and compare the results up to
    isomorphism (the brute-force meaning of a conflict).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
    >>> e = scheme_step(lib["remove_edge"], G, "c")
    >>> rp = replay(e, e)                   # removing one edge twice: the second finds no edge
    >>> rp.outcome, rp.failures[0].split(":")[0]
    ('disable', 'remove_edge after remove_edge')
    """
    a, fa = _then(first, second)
    b, fb = _then(second, first)
    fails = tuple(f for f in (fa, fb) if f)
    H12 = a.H if a is not None else None
    H21 = b.H if b is not None else None
    if H12 is None or H21 is None:
        return Replay(first, second, H12, H21, "disable", fails)
    same = is_isomorphic(H12.graph, H21.graph)
    return Replay(first, second, H12, H21, "commute" if same else "diverge")


def church_rosser(first: SchemeStep, second: SchemeStep) -> Replay:
    """Both orders of two **independent** applications (they commute: the replay's
    outcome is ``"commute"``).

    Raises
    ------
    GmapRewriteError
        When the applications are not independent (the violations say why).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
    >>> a = scheme_step(lib["red_face"], G, {"a": "a"})
    >>> b = scheme_step(lib["red_face"], G, {"a": "g"})
    >>> church_rosser(a, b).outcome
    'commute'
    """
    problems = independence_violations(first, second)
    if problems:
        raise GmapRewriteError(
            "the applications are not independent; no Local Church–Rosser square", problems
        )
    return replay(first, second)

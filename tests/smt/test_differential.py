"""Differential tests: the solver's verdict and the project's concrete derivation agree.

Per (rule, map, match) triple, the map is fixed in the solver (its Bool matrix
asserted), with the match's image as the first darts — exactly the situation the
encodings quantify over.  For topology the two must agree exactly; for schemes the
concrete run uses free generators per orbit and the free algebra, so the direction
checked there is the one proofs rely on: a concrete failure is always a model of the
encoding (the encoding over-approximates).

Per (rule, bound N), every map of at most N darts is enumerated
(``proofs._common.completions``: one per isomorphism class fixing the match) and the
rule run on it concretely; the whole bounded search (``find_counterexample``) must then
say ``Proved`` at N exactly when no enumerated map fails, and otherwise find a
counterexample no larger than the smallest concrete failure.
"""

from __future__ import annotations

import dataclasses

import z3
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from gmaprewrite.category import Graph, Morphism, derive, find_matches
from gmaprewrite.errors import DerivationError, InstantiationError
from gmaprewrite.examples.negative import NEGATIVE_EXAMPLES, lemma3_gap
from gmaprewrite.gmap import GMapGraph, embedded_gmap_violations, is_gmap
from gmaprewrite.schemes.instantiate import apply_scheme
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.scheme import complete_scheme
from gmaprewrite.smt import Counterexample, Proved, find_counterexample
from gmaprewrite.smt.encoding import BoundedGMap
from gmaprewrite.smt.schemes import SchemeEncoding
from gmaprewrite.smt.shape import MARK, RuleShape, marker_rule
from gmaprewrite.smt.topology import TopologyEncoding
from gmaprewrite.strategies import gmaps
from proofs._common import completions, free_algebra, free_labels, generated_rules
from proofs.theorem1 import clause_rules

LIB = load_library()
_BAD = [r for r, n, _ in clause_rules().values() if n == 2] + [
    NEGATIVE_EXAMPLES[f]().rule for f in ("15a", "15b", "16a", "16b")
]
#: unsafe rules weighted up: random maps rarely break a rule
TOPO_RULES = (
    [s for s in LIB.values() if s.dimension == 2 and len(s.L.nodes) <= 6]
    + 3 * _BAD
    + [r for _, r in generated_rules(25, seed=7)]
)
_UNSAFE_SCHEMES = [
    NEGATIVE_EXAMPLES["35"]().rule,
    lemma3_gap().rule,
    LIB["face_stretch"],
    LIB["sew_edges"],
    LIB["remove_edge_inconsistent"],
]
SCHEMES = [
    s
    for k, s in LIB.items()
    if s.dimension == 2 and len(s.L.nodes) <= 8 and {e.name for e in s.embeddings} <= {"pos", "col"}
] + 3 * _UNSAFE_SCHEMES


def _fix(M: BoundedGMap, G: Graph, order: list) -> list[z3.BoolRef]:
    """Assert that M is G, with the darts of *order* first."""
    rest = [d for d in G.nodes if d not in set(order)]
    num = {d: k for k, d in enumerate([*order, *rest])}
    out = []
    for i in range(M.n + 1):
        for u in G.nodes:
            for v in G.nodes:
                if num[u] <= num[v]:
                    linked = any(G.target(e) == v and G.arc_label(e) == i for e in G.out_arcs(u))
                    out.append(M.E(i, num[u], num[v]) == linked)
    return out


def _marked(G: Graph) -> Graph:
    return G.with_node_labels(dict.fromkeys(G.nodes, MARK))


@settings(max_examples=40)
@given(st.sampled_from(TOPO_RULES), gmaps(2, max_darts=8, min_darts=2), st.data())
def test_topology_solver_and_derivation_agree(rule, M0, data) -> None:
    G = _marked(M0.to_graph())
    topo = marker_rule(rule.L.unlabelled(), rule.K.unlabelled(), rule.R.unlabelled())
    matches = find_matches(topo.L, G, limit=30)
    assume(matches)
    m = data.draw(st.sampled_from(matches))
    shape = RuleShape.of(rule.L, rule.K, rule.R, 2)
    try:
        H = derive(G, topo, m).H
    except DerivationError:
        event("no derivation")
        assert shape.no_derivation is not None
        return
    assert shape.no_derivation is None
    order = [m.node(x) for x in shape.order]
    M = BoundedGMap(len(G.nodes), 2, extra=len(shape.added))
    enc = TopologyEncoding(shape, M)
    s = z3.Solver()
    s.add(*M.axioms(), *_fix(M, G, order), *enc.match_constraints(), enc.violation())
    bad = not is_gmap(H, 2)
    event("H is not a G-map" if bad else "H is a G-map")
    assert (s.check() == z3.sat) == bad


def _scheme_fails(free, G: GMapGraph, m: Morphism, params) -> bool:
    """Does the scheme (in the free algebra) fail at this kernel match?  Not applicable
    (Def 12 m*: the match of the instance does not exist) is not a failure."""
    try:
        app = apply_scheme(free, G, m.node_map, params)
    except InstantiationError as exc:
        return not any(v.condition == "Def 12 m*" for v in exc.violations)
    return bool(embedded_gmap_violations(app.H, 2, tuple(G.embeddings)))


def _nth_completion(L: Graph, extra: int, j: int) -> Graph | None:
    from itertools import islice

    got = list(islice(completions(L, 2, len(L.nodes) + extra), j + 1))
    return got[-1] if got else None


@settings(max_examples=40)
@given(st.sampled_from(SCHEMES), st.integers(0, 3), st.integers(0, 60))
def test_scheme_concrete_failures_are_models(scheme, extra, j) -> None:
    embs = tuple(scheme.embeddings)
    Gr = _nth_completion(scheme.L.unlabelled(), extra, j)
    assume(Gr is not None)
    G = GMapGraph(free_labels(Gr, embs), 2, embs)
    m = Morphism.infer(scheme.L.unlabelled(), G.graph, {x: x for x in scheme.L.nodes})
    free = dataclasses.replace(scheme, algebra=free_algebra(scheme.algebra.signature))
    from proofs._common import Free

    params = {k: Free(str(v), f"${k}") for k, v in scheme.params.items()}
    # no other error is expected: any other GmapRewriteError fails the test
    failed = _scheme_fails(free, G, m, params)
    sc = complete_scheme(scheme, embs)
    shape = RuleShape.of(sc.L, sc.K, sc.R, 2)
    assume(shape.no_derivation is None)
    order = [m.node(x) for x in shape.order]
    Mz = BoundedGMap(len(G.graph.nodes), 2, extra=len(shape.added))
    topo = TopologyEncoding(shape, Mz)
    enc = SchemeEncoding(sc, Mz, shape, topo)
    s = z3.Solver()
    s.set("timeout", 20000)
    s.add(
        *Mz.axioms(),
        *_fix(Mz, G.graph, order),
        *topo.match_constraints(),
        *enc.constraints(),
        enc.violation(),
    )
    event("concrete failure" if failed else "concrete success")
    if failed:
        assert s.check() == z3.sat


# -- the other direction: no concrete failure up to N ⇒ Proved at N ---------------------------
#: the exhaustive enumeration stays small: at most this many darts, and two beyond L
_MAX_N = 8


def _topology_failures(rule, N: int) -> list[int]:
    """The dart counts of the maps of at most N darts on which the rule's topology,
    matched at the identity, derives an H that is not a 2-G-map."""
    topo = marker_rule(rule.L.unlabelled(), rule.K.unlabelled(), rule.R.unlabelled())
    out = []
    for Gr in completions(rule.L.unlabelled(), 2, N):
        G = _marked(Gr)
        m = Morphism.infer(topo.L, G, {x: x for x in rule.L.nodes})
        try:
            H = derive(G, topo, m).H
        except DerivationError:
            continue  # no derivation there (dangling): nothing to break
        if not is_gmap(H, 2):
            out.append(len(G.nodes))
    return out


@settings(max_examples=40)
@given(st.sampled_from(TOPO_RULES), st.integers(0, 2))
def test_topology_search_proves_exactly_what_the_enumeration_finds_safe(rule, extra) -> None:
    N = len(rule.L.nodes) + extra
    assume(N <= _MAX_N)
    v = find_counterexample(rule, N, 2, check="topology", method="bounded", timeout=60)
    if RuleShape.of(rule.L, rule.K, rule.R, 2).no_derivation:
        event("never derives")
        assert isinstance(v, Proved) and v.method == "static" and v.bound is None
        return
    fails = _topology_failures(rule, N)
    event("a concrete failure" if fails else "no concrete failure")
    if fails:
        assert isinstance(v, Counterexample), v
        assert v.darts == min(fails)  # exact encoding, minimised: the smallest failure
    else:
        assert isinstance(v, Proved), v
        assert v.bound == N and v.note == ""


_SCHEME_CASES = [
    (s, len(s.L.nodes) + extra)
    for s in {id(s): s for s in SCHEMES}.values()
    for extra in (0, 1, 2)
    if len(s.L.nodes) + extra <= _MAX_N
    # the 8-dart triangulations enumerate slowly (~1 s per map set); one bound each
    and not (s.name.endswith("_4") and extra > 0)
]


@settings(max_examples=20)
@given(st.sampled_from(_SCHEME_CASES))
def test_scheme_search_proves_what_the_enumeration_finds_safe(case) -> None:
    scheme, N = case
    embs = tuple(scheme.embeddings)
    free = dataclasses.replace(scheme, algebra=free_algebra(scheme.algebra.signature))
    from proofs._common import Free

    params = {k: Free(str(v), f"${k}") for k, v in scheme.params.items()}
    fails = []
    for Gr in completions(scheme.L.unlabelled(), 2, N):
        G = GMapGraph(free_labels(Gr, embs), 2, embs)
        m = Morphism.infer(scheme.L.unlabelled(), G.graph, {x: x for x in scheme.L.nodes})
        if _scheme_fails(free, G, m, params):
            fails.append(len(Gr.nodes))
    v = find_counterexample(scheme, N, method="bounded", timeout=60)
    event("a concrete failure" if fails else "no concrete failure")
    if fails:
        assert isinstance(v, Counterexample), v
        assert v.darts <= min(fails)
    else:
        assert isinstance(v, Proved), v
        assert v.bound == N and v.note == ""

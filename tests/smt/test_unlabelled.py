"""Unlabelled pattern arcs (issue 15 item 1): an arc of L labelled ⊥ matches a G-arc of
any label, in every encoding.

The reproducer of the issue (a false "Proved") and differential tests over random
rules with *partially labelled* L, K and R against the enumeration of every map of at
most N darts and every match into it (``category.iter_matches``, which assigns arcs of
any label to unlabelled arcs) — a concrete failure must be found (and be the
smallest), and no failure must give ``Proved`` — for every encoding that takes such
rules: the bounded topology search, the static pre-check (a labelling it declares
underivable derives nowhere), the quantified attempt (its ``Proved`` admits no failure
up to N; a failure is never ``Proved``), ``method="auto"``, and the embedding encoding
of a concretely labelled rule (some nodes unlabelled too; values enumerated from a
domain that provably suffices).  The overlap decider and the scheme embedding checks
take rule schemes only, whose L arcs are labelled by definition (Def 3, refused
otherwise: :func:`test_a_scheme_refuses_unlabelled_arcs`), so they have no partially
labelled case.  Derandomised by the ``ci`` Hypothesis profile; small bounds.
"""

from __future__ import annotations

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from gmaprewrite.category import Graph, Labels, Rule, derive, iter_matches
from gmaprewrite.errors import DerivationError, SolverError
from gmaprewrite.gmap import is_gmap
from gmaprewrite.gmap.constraints import gmap_violations
from gmaprewrite.gmap.embedding import embedded_gmap_violations
from gmaprewrite.gmap.topological import gmap_graph
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import Counterexample, Proved, find_counterexample
from gmaprewrite.smt.shape import MARK, RuleShape, marker_rule
from gmaprewrite.smt.unlabelled import LabelledRule, arc_labellings
from proofs._common import completions, generated_rules


def _issue_rule() -> Rule:
    arcs = {"ab": ("a", "b"), "ba": ("b", "a")}  # an unlabelled arc pair
    L = Graph(["a", "b"], arcs, node_labels={"a": 1, "b": 1})
    R = Graph(
        ["a", "b"], {**arcs, "l": ("a", "a")}, node_labels={"a": 1, "b": 1}, arc_labels={"l": 1}
    )
    return Rule(L, L, R)


@pytest.mark.parametrize("method", ["auto", "bounded"])
def test_issue_reproducer_gives_a_replayed_counterexample(method) -> None:
    r = _issue_rule()
    v = find_counterexample(r, 6, 2, check="topology", timeout=20, method=method)
    assert isinstance(v, Counterexample), v
    assert v.rule is r and v.darts == 2
    # replay independently: the match is a morphism of the rule's own L (unlabelled arcs)
    topo = marker_rule(r.L.unlabelled(), r.K.unlabelled(), r.R.unlabelled())
    assert v.match.dom == topo.L and v.match.cod == v.G
    assert is_gmap(v.G, 2)
    H = derive(v.G, topo, v.match).H
    assert gmap_violations(H, 2) and not is_gmap(H, 2)
    assert "unlabelled arcs matched as" in v.note
    # and the issue's own map breaks it too
    G = gmap_graph(2, ["a", "b"], {0: [("a", "b")]}).with_node_labels({"a": 1, "b": 1})
    assert gmap_violations(derive(G, r, {"a": "a", "b": "b"}).H, 2)


def test_issue_reproducer_is_never_proved_unbounded() -> None:
    v = find_counterexample(_issue_rule(), 6, 2, check="topology", timeout=5, method="unbounded")
    assert not v.proved


def test_issue_reproducer_embedding_check() -> None:
    r0 = _issue_rule()
    lab = {x: Labels(pos=1) for x in "ab"}
    r = Rule(r0.L.with_node_labels(lab), r0.K.with_node_labels(lab), r0.R.with_node_labels(lab))
    embs = ["pos: <1 2> -> int"]
    v = find_counterexample(r, 6, 2, embeddings=embs, timeout=20)
    assert isinstance(v, Counterexample), v
    H = derive(v.G, r, v.match).H
    assert embedded_gmap_violations(H, 2, embs)


def test_a_safe_rule_with_unlabelled_arcs_is_proved() -> None:
    # keep an unlabelled arc pair untouched, swap nothing: the identity is safe
    r = _issue_rule()
    ident = Rule(r.L, r.L, r.L)
    v = find_counterexample(ident, 6, 2, check="topology", timeout=20)
    assert isinstance(v, Proved), v
    assert "every labelling of L's unlabelled arcs" in v.note


def test_rule_shape_refuses_unlabelled_arcs() -> None:
    r = _issue_rule()
    with pytest.raises(SolverError, match="unlabelled"):
        RuleShape.of(r.L, r.K, r.R, 2)


def test_labellings_of_a_deleted_unlabelled_arc_loop() -> None:
    # an unlabelled loop next to a labelled 0-arc can only be matched by a 1- or 2-loop
    L = Graph(
        ["a", "b"],
        {"ab": ("a", "b"), "ba": ("b", "a"), "l": ("a", "a")},
        arc_labels={"ab": 0, "ba": 0},
    )
    assert [lab.describe() for lab in arc_labellings(L, L, L, 2)] == ["l: 1", "l: 2"]


def test_too_many_labellings_are_refused() -> None:
    L = Graph(["a", "b"], {"ab": ("a", "b"), "ba": ("b", "a")})
    with pytest.raises(SolverError, match="labellings"):
        arc_labellings(L, L, L, 2, limit=3)


# -- the differential test over partially labelled rules --------------------------------------
def _pairs(G: Graph) -> list[tuple]:
    """The undirected links of G as (arc, reverse arc) pairs (a loop: (e, e))."""
    out, seen = [], set()
    for e in G.arcs:
        if e in seen:
            continue
        rev = G.reverse_arc(e)
        rev = e if rev is None else rev
        seen |= {e, rev}
        out.append((e, rev))
    return out


def _bases() -> list[Rule]:
    lib = load_library()
    out = [r for _, r in generated_rules(40, seed=15) if len(r.L.nodes) <= 4]
    for name in ("remove_edge", "flip_flap", "translate_vertex", "insert_vertex"):
        s = lib.get(name)
        if s is not None and s.dimension == 2 and len(s.L.nodes) <= 4:
            out.append(marker_rule(s.L.unlabelled(), s.K.unlabelled(), s.R.unlabelled(), name))
    return out


def _preserved(L: Graph, K: Graph, R: Graph) -> list[tuple]:
    return [
        p
        for p in _pairs(L)
        if all(K.has_arc(e) and R.has_arc(e) for e in p)
        and len({G.arc_label(p[0]) for G in (L, K, R)}) == 1
    ]


BASES = [r for r in _bases() if _preserved(r.L, r.K, r.R)]


@st.composite
def partially_labelled_rules(draw) -> Rule:
    """A base rule with one or two preserved links unlabelled in L, K and R (⊥ matches
    any label), maybe one relabelled through an unlabelled K arc, maybe one labelled
    loop added in R at a preserved node (so that the unlabelled arcs decide safety)."""
    base = draw(st.sampled_from(BASES))
    L, K, R = base.L, base.K, base.R
    preserved = _preserved(L, K, R)
    free = draw(st.lists(st.sampled_from(preserved), unique=True, min_size=1, max_size=2))
    for p in free:
        unl = dict.fromkeys(p)
        L, K, R = L.with_arc_labels(unl), K.with_arc_labels(unl), R.with_arc_labels(unl)
    rest = [p for p in preserved if p not in free]
    relab = draw(st.lists(st.sampled_from(rest), unique=True, max_size=1)) if rest else []
    for p in relab:
        K = K.with_arc_labels(dict.fromkeys(p))
    kept = [x for x in L.nodes if K.has_node(x)]
    if kept and draw(st.booleans()):
        x, i = draw(st.sampled_from(kept)), draw(st.integers(0, 2))
        old = [e for e in R.out_arcs(x) if R.arc_label(e) == i and R.target(e) == x]
        if not old:
            arcs = {e: R.ends(e) for e in R.arcs}
            arcs[("new", x, i)] = (x, x)
            R = Graph(list(R.nodes), arcs, R.node_labels, {**R.arc_labels, ("new", x, i): i})
    return Rule(L, K, R, name=f"{base.name}±")


def _failures(rule: Rule, N: int) -> list[int]:
    """Dart counts of the maps of at most N darts with a match (any arc assignment) whose
    derivation leaves a non-G-map; maps enumerated around L's labelled arcs only."""
    topo = marker_rule(rule.L.unlabelled(), rule.K.unlabelled(), rule.R.unlabelled())
    labelled = rule.L.unlabelled().without(
        arcs=[e for e in rule.L.arcs if rule.L.arc_label(e) is None]
    )
    out = []
    for Gr in completions(labelled, 2, N):
        G = Gr.with_node_labels(dict.fromkeys(Gr.nodes, MARK))
        for m in iter_matches(topo.L, G, partial={x: x for x in rule.L.nodes}):
            try:
                H = derive(G, topo, m).H
            except DerivationError:
                continue
            if not is_gmap(H, 2):
                out.append(len(G.nodes))
    return out


@settings(max_examples=60)
@given(partially_labelled_rules(), st.integers(0, 2))
def test_partially_labelled_rules_search_agrees_with_enumeration(rule, extra) -> None:
    N = min(len(rule.L.nodes) + extra, 6)
    v = find_counterexample(rule, N, 2, check="topology", method="bounded", timeout=60)
    fails = _failures(rule, N)
    event("unlabelled arcs" if any(lab is None for *_, lab in rule.L.arc_items()) else "labelled")
    event("a concrete failure" if fails else "no concrete failure")
    event(f"verdict {v.kind} {getattr(v, 'method', '')}")
    if fails:
        assert isinstance(v, Counterexample), v
        assert v.darts == min(fails)
        topo = marker_rule(rule.L.unlabelled(), rule.K.unlabelled(), rule.R.unlabelled())
        assert not is_gmap(derive(v.G, topo, v.match).H, 2)
    else:
        assert isinstance(v, Proved), v


# -- the other encodings that take partially labelled rules ------------------------------------
def _derivations(rule, N: int) -> tuple[int, list[int]]:
    """(how many matches derive, the dart counts of the failing ones) over every map of
    at most N darts, unlabelled arcs matched by arcs of any label — as :func:`_failures`."""
    topo = marker_rule(rule.L.unlabelled(), rule.K.unlabelled(), rule.R.unlabelled())
    labelled = rule.L.unlabelled().without(
        arcs=[e for e in rule.L.arcs if rule.L.arc_label(e) is None]
    )
    derived, fails = 0, []
    for Gr in completions(labelled, 2, N):
        G = Gr.with_node_labels(dict.fromkeys(Gr.nodes, MARK))
        for m in iter_matches(topo.L, G, partial={x: x for x in rule.L.nodes}):
            try:
                H = derive(G, topo, m).H
            except DerivationError:
                continue
            derived += 1
            if not is_gmap(H, 2):
                fails.append(len(G.nodes))
    return derived, fails


@settings(max_examples=15)
@given(partially_labelled_rules(), st.integers(0, 2))
def test_static_and_unbounded_verdicts_agree_with_enumeration(rule, extra) -> None:
    """The static pre-check (no derivation on any map: per arc labelling, then no match
    of that labelling derives), the quantified attempt (``Proved`` for every size: then
    no map of at most N darts fails; a failure: never ``Proved``) and ``method="auto"``
    (static, bounded, unbounded: a failure is found and minimal, none gives ``Proved``)."""
    N = min(len(rule.L.nodes) + extra, 6)
    derived, fails = _derivations(rule, N)
    for lab in arc_labellings(rule.L, rule.K, rule.R, 2):
        lr = LabelledRule(rule, lab)
        if RuleShape.of(lr.L, lr.K, lr.R, 2).no_derivation:
            event("a labelling without derivation (static)")
            assert _derivations(lr, N)[0] == 0, lab.describe()
    # a short budget: Unknown is allowed (every assertion holds whatever the verdict)
    un = find_counterexample(rule, N, 2, check="topology", method="unbounded", timeout=5)
    event(f"unbounded {un.kind}")
    if fails:
        assert not un.proved, un
    if un.proved:
        assert un.bound is None and not fails
    auto = find_counterexample(rule, N, 2, check="topology", method="auto", timeout=60)
    event(f"auto {auto.kind} {getattr(auto, 'method', '')}")
    if fails:
        assert isinstance(auto, Counterexample), auto
        assert auto.darts == min(fails)
    else:
        assert isinstance(auto, Proved), auto
        if auto.method == "static":
            assert derived == 0


def test_static_pre_check_of_a_partially_labelled_rule_that_never_derives() -> None:
    """L cannot be part of a G-map (dart a has two 1-arcs) and has an unlabelled link:
    the static pre-check proves it for every size, and indeed nothing derives."""
    arcs = {"ab": ("a", "b"), "ba": ("b", "a"), "ac": ("a", "c"), "ca": ("c", "a")}
    arcs |= {"bc": ("b", "c"), "cb": ("c", "b")}  # unlabelled
    labels = {"ab": 1, "ba": 1, "ac": 1, "ca": 1}
    L = Graph(["a", "b", "c"], arcs, dict.fromkeys("abc", MARK), labels)
    R = Graph(
        ["a", "b", "c"], {**arcs, "l": ("a", "a")}, dict.fromkeys("abc", MARK), {**labels, "l": 2}
    )
    r = Rule(L, L, R)
    v = find_counterexample(r, 6, 2, check="topology", timeout=20)
    assert isinstance(v, Proved) and v.bound is None and v.method == "static", v
    assert _derivations(r, 6) == (0, [])


EMBEDDINGS = ["pos: <1 2> -> int", "pos: <0 1> -> int"]  # vertices, faces


@st.composite
def embedded_rules(draw) -> Rule:
    """A rule of :func:`partially_labelled_rules` embedded by one constant: every node
    of L, K and R labelled pos = 1, except some preserved nodes left unlabelled on all
    three sides (they match any value and keep it), its arcs as they are."""
    rule = draw(partially_labelled_rules())
    kept = [x for x in rule.L.nodes if rule.K.has_node(x) and rule.R.has_node(x)]
    free = set(draw(st.lists(st.sampled_from(kept), unique=True, max_size=2))) if kept else set()
    lab = Labels(pos=1)

    def relabel(G: Graph) -> Graph:
        return G.with_node_labels({x: None if x in free else lab for x in G.nodes})

    return Rule(relabel(rule.L), relabel(rule.K), relabel(rule.R), name=rule.name)


def _embedded_failures(rule, N: int, embedding: str) -> list[int]:
    """Dart counts of the maps of at most N darts, with pos values from {1, 2, 3} on
    their vertices, and a match whose derivation is not an embedded G-map.  Three
    values suffice: the rule's only value is 1, and any failure with integer values
    stays one when 1 is kept and the other values are sent to 2 and 3 (one of two that
    meet in an orbit of H to 2, every other to 3)."""
    from itertools import product

    from gmaprewrite.gmap.orbit_type import Embedding
    from gmaprewrite.gmap.topological import orbit_representatives

    emb = Embedding.parse(embedding)
    labelled = rule.L.unlabelled().without(
        arcs=[e for e in rule.L.arcs if rule.L.arc_label(e) is None]
    )
    out = []
    for Gr in completions(labelled, 2, N):
        rep = orbit_representatives(Gr, emb.orbit)
        orbits = sorted(set(rep.values()), key=repr)
        for values in product((1, 2, 3), repeat=len(orbits)):
            val = dict(zip(orbits, values))
            G = Gr.with_node_labels({d: Labels(pos=val[rep[d]]) for d in Gr.nodes})
            for m in iter_matches(rule.L, G, partial={x: x for x in rule.L.nodes}):
                try:
                    H = derive(G, rule, m).H
                except DerivationError:
                    continue
                if not is_gmap(H, 2) or embedded_gmap_violations(H, 2, [emb]):
                    out.append(len(G.nodes))
    return out


@pytest.mark.parametrize("embedding", EMBEDDINGS)
@settings(max_examples=30)
@given(r=embedded_rules(), extra=st.integers(0, 1))
def test_embedding_check_of_partially_labelled_rules_agrees_with_enumeration(
    embedding, r, extra
) -> None:
    """The embedding encoding (Theorem 2's conclusion for a rule with concrete labels)
    on the same partially labelled rules, embedded by one constant (some nodes
    unlabelled): the solver against every map of at most N darts with every consistent
    choice of values, both ways.  (On faces the values matter: enumerating the value 1
    alone misses failures the solver finds — checked when this test was written.)"""
    event("unlabelled nodes" if any(lab is None for _x, lab in r.L.node_items()) else "labelled")
    N = min(len(r.L.nodes) + extra, 5)
    v = find_counterexample(r, N, 2, embeddings=[embedding], method="bounded", timeout=60)
    fails = _embedded_failures(r, N, embedding)
    event("a concrete failure" if fails else "no concrete failure")
    if fails:
        assert isinstance(v, Counterexample), v
        assert v.darts == min(fails)
        H = derive(v.G, r, v.match).H
        assert not is_gmap(H, 2) or embedded_gmap_violations(H, 2, [embedding])
    else:
        assert isinstance(v, Proved), v


def test_a_scheme_refuses_unlabelled_arcs() -> None:
    import dataclasses

    from gmaprewrite.errors import RuleError

    s = load_library()["remove_edge"]
    e = next(iter(s.L.arcs))
    pair = {x: None for x in (e, s.L.reverse_arc(e))}
    with pytest.raises(RuleError, match="unlabelled"):
        dataclasses.replace(
            s,
            L=s.L.with_arc_labels(pair),
            K=s.K.with_arc_labels({x: None for x in pair if s.K.has_arc(x)}),
            R=s.R.with_arc_labels({x: None for x in pair if s.R.has_arc(x)}),
        )

"""Unlabelled pattern arcs (issue 15 item 1): an arc of L labelled ⊥ matches a G-arc of
any label, in every encoding.

The reproducer of the issue (a false "Proved") and a differential test over random
rules with *partially labelled* L, K and R: the bounded search against the enumeration
of every map of at most N darts and every match into it (``category.iter_matches``,
which assigns arcs of any label to unlabelled arcs) — a concrete failure must be found
(and be the smallest), and no failure must give ``Proved``.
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
from gmaprewrite.smt.unlabelled import arc_labellings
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

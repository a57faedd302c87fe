"""Lemma 2: the kernel-match check, the extension-level definition, and the rule-level
risks (closure, impossibility criterion, verified witnesses, deciders)."""

from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.checks import (
    OVERLAP_DECIDERS,
    PartialGMap,
    complete_partial_gmap,
    extension_overlap_violations,
    match_overlap_violations,
    overlap_risks,
    overlap_witness,
    register_overlap_decider,
)
from gmaprewrite.data import Vector
from gmaprewrite.examples.objects import POS, two_faces
from gmaprewrite.gmap import GMapGraph, gmap_violations, is_gmap, same_orbit
from gmaprewrite.schemes.instantiate import instantiate
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.rulefile import load_rules
from gmaprewrite.strategies.gmaps import gmaps

LIB = load_library()

FORCED = """
rule forced
  dimension 2
  embedding kb: <2> -> real
  L:
    b [kb = b.kb]
    d [kb = d.kb]
    a -0- b
    a -2- c
    c -0- d
  R:
    b [kb = b.kb + 1]
    d [kb = d.kb + 2]
    a -0- b
    a -2- c
    c -0- d
end
"""

CLOSED = """
rule closed
  dimension 2
  embedding pos: <1 2> -> point2D
  hook a c
  L:
    a, b [pos = a.pos]
    c [pos = c.pos]
    a -1- b
    a -2- a
    b -2- b
  R:
    a, b [pos = c.pos]
    c [pos = a.pos]
    a -1- b
    a -2- a
    b -2- b
end
"""


def test_forced_arcs_make_every_match_overlap():
    s = load_rules(FORCED)["forced"]
    (r,) = [r for r in overlap_risks(s) if set(r.nodes) == {"b", "d"}]
    assert r.status == "always" and r.can_overlap and r.harmful
    # in every G-map b.α2 = b.α0.α2.α0 = d: (α0 α2)² = id
    assert "always in one ⟨2⟩-orbit" in r.message()


def test_a_complete_orbit_never_overlaps():
    s = load_rules(CLOSED)["closed"]
    assert overlap_risks(s) == []
    (r,) = overlap_risks(s, include_impossible=True)
    assert r.status == "impossible" and "complete in L" in r.reason


def test_every_library_witness_is_a_gmap_on_which_the_literal_check_fails():
    for name, s in LIB.items():
        for r in overlap_risks(s):
            assert r.status == "possible", (name, r)
            W, m = r.witness, r.match
            assert is_gmap(W.graph, s.dimension)
            v, w = r.nodes
            assert same_orbit(W.graph, m.node(v), m.node(w), r.embedding.orbit)
            assert match_overlap_violations(s, W, m, [r.embedding])


def test_overlap_witness_function_for_the_smt_layer():
    W, _m, link = overlap_witness(LIB["sew_edges"], POS, "a", "c")
    assert link == "a.α1 = c" and is_gmap(W.graph, 2)
    assert overlap_witness(load_rules(CLOSED)["closed"], POS, "a", "c") is None


def test_registered_deciders_are_asked_about_undecided_pairs():
    s = LIB["face_stretch"]
    asked = []

    def never(scheme, emb, v, w):
        asked.append((v, w))
        return False

    saved = list(OVERLAP_DECIDERS)  # the Z3 decider is there once gmaprewrite.smt is imported
    OVERLAP_DECIDERS.clear()
    try:
        register_overlap_decider(never)
        assert overlap_risks(s, witnesses=False) == []
        assert len(asked) == 6
        OVERLAP_DECIDERS.remove(never)
        assert {r.status for r in overlap_risks(s, witnesses=False)} == {"undecided"}
    finally:
        OVERLAP_DECIDERS[:] = saved


def test_lemma2_holds_for_L_and_the_corrected_statement_for_K_and_R():
    G = GMapGraph(two_faces(), 2)
    from gmaprewrite.examples.objects import COL

    G = GMapGraph(two_faces(), 2, (POS, COL))
    inst = instantiate(LIB["remove_edge"], G, {k: k for k in "cdefghij"})
    ext, ev = inst.extension, inst.evaluated
    assert extension_overlap_violations(ev, ext, [COL], sides=["L"]) == []
    literal = extension_overlap_violations(ev, ext, [COL])
    # the paper's "similar for K and R" fails: c and d are joined again in K⊕m
    assert {v.clause for v in literal} == {"K", "R"}
    assert extension_overlap_violations(ev, ext, [COL], joined=True) == []
    # and on the triangle, face stretching overlaps already in L⊕m
    tri = instantiate(LIB["face_stretch"], G, {"o": "g", "q": "m"}, {"v": Vector(1, 0)})
    assert extension_overlap_violations(tri.evaluated, tri.extension, [POS]) == []


def test_partial_maps_detect_impossible_patterns():
    from gmaprewrite.category import Graph

    two = Graph.undirected("abc", [("a", "b", 0), ("a", "c", 0)])
    assert PartialGMap.from_graph(two, 2) is None
    # a fully given 0202 path that does not close: a-0-b-2-c-0-d-2-e
    P = PartialGMap(2, "abcde")
    for i, x, y in [(0, "a", "b"), (2, "b", "c"), (0, "c", "d"), (2, "d", "e"), (2, "a", "a")]:
        assert P.link(i, x, y)
    assert not P.deduce()


@settings(max_examples=30)
@given(gmaps(dim=st.integers(1, 3), max_darts=8), st.data())
def test_every_pattern_of_a_gmap_is_completed_into_a_gmap(M, data):
    G = M.to_graph()
    keep = data.draw(st.sets(st.sampled_from(sorted(G.nodes)), min_size=1))
    arcs = [e for e in G.arcs if G.ends(e)[0] in keep and G.ends(e)[1] in keep]
    arcs = [e for e in arcs if data.draw(st.booleans())]
    sub = G.subgraph(
        keep, [e for e in arcs if G.reverse_arc(e) in arcs or G.ends(e)[0] == G.ends(e)[1]]
    )
    P = PartialGMap.from_graph(sub, M.n)
    assert P is not None and P.deduce()
    C = complete_partial_gmap(P)
    assert C is not None
    H = C.to_graph()
    assert gmap_violations(H, M.n) == []
    for _e, s, t, lab in sub.arc_items():
        assert C.alpha[int(lab)][s] == t

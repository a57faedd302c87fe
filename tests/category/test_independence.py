"""Parallel / sequential independence and Local Church–Rosser, against brute force."""

from hypothesis import assume, given
from hypothesis import strategies as st

from gmaprewrite.category import Graph, Morphism, Rule, can_derive, derive, find_matches, label_leq
from gmaprewrite.category.independence import (
    church_rosser,
    church_rosser_violations,
    is_parallel_independent,
    is_sequential_independent,
    parallel_independence_violations,
    residual_match,
    sequential_independence_violations,
)
from gmaprewrite.strategies import morphisms_from, rules

from ._brute import all_morphisms


def _factors(m: Morphism, D: Graph, h: Morphism) -> bool:
    """Brute force: some morphism j: dom(m) → D has h ∘ j = m (every morphism tried)."""
    return any(
        all(h.node(j.node(x)) == m.node(x) for x in m.dom.nodes)
        and all(h.arc(j.arc(e)) == m.arc(e) for e in m.dom.arcs)
        for j in all_morphisms(m.dom, D)
    )


@st.composite
def glue(draw, L2: Graph, G: Graph):
    """Extend G with an injective image of L2 that reuses some of G's nodes and arcs
    (so the two matches overlap often); returns the new graph and the match."""
    nodes = {v: G.node_label(v) for v in G.nodes}
    arcs = {e: G.ends(e) for e in G.arcs}
    alabels = {e: G.arc_label(e) for e in G.arcs}
    vm: dict = {}
    for k, x in enumerate(L2.nodes):
        lab = L2.node_label(x)
        free = [v for v in G.nodes if v not in vm.values() and label_leq(lab, G.node_label(v))]
        if free and draw(st.booleans()):
            vm[x] = draw(st.sampled_from(free))
        else:
            vm[x] = f"h{k}"
            nodes[vm[x]] = lab if lab is not None else 1
    am: dict = {}
    for k, e in enumerate(L2.arcs):
        s, t = vm[L2.source(e)], vm[L2.target(e)]
        lab = L2.arc_label(e)
        old = [
            f
            for f in G.arcs
            if G.ends(f) == (s, t) and f not in am.values() and label_leq(lab, G.arc_label(f))
        ]
        if old and draw(st.booleans()):
            am[e] = draw(st.sampled_from(old))
        else:
            am[e] = f"h{k}a"
            arcs[am[e]] = (s, t)
            alabels[am[e]] = lab if lab is not None else 1
    H = Graph(list(nodes), arcs, nodes, alabels)
    return H, Morphism(L2, H, vm, am)


@st.composite
def two_steps(draw):
    """Two rules and two injective matches into one graph that often overlap."""
    r1 = draw(rules(max_interface=2, max_extra=1))
    r2 = draw(rules(max_interface=2, max_extra=1))
    m1 = draw(morphisms_from(r1.L, injective=True, prefix="g"))
    G, m2 = draw(glue(r2.L, m1.cod))
    m1 = Morphism(r1.L, G, m1.node_map, m1.arc_map)
    return r1, m1, r2, m2


@given(two_steps())
def test_parallel_independence_is_the_factorisation(steps):
    r1, m1, r2, m2 = steps
    G = m1.cod
    assume(can_derive(G, r1, m1) and can_derive(G, r2, m2))
    d1, d2 = derive(G, r1, m1), derive(G, r2, m2)
    brute = _factors(m1, d2.D, d2.d) and _factors(m2, d1.D, d1.d)
    assert is_parallel_independent(r1, m1, r2, m2) == brute


@given(two_steps())
def test_local_church_rosser(steps):
    """Independent steps commute: both orders exist and give isomorphic results."""
    r1, m1, r2, m2 = steps
    G = m1.cod
    assume(can_derive(G, r1, m1) and can_derive(G, r2, m2))
    if parallel_independence_violations(r1, m1, r2, m2):
        return
    cr = church_rosser(r1, m1, r2, m2)
    assert cr.isomorphic
    assert church_rosser_violations(r1, m1, r2, m2) == []
    assert cr.then2.match == residual_match(cr.first1, m2)


@st.composite
def sequences(draw):
    r1 = draw(rules(max_interface=2, max_extra=1))
    r2 = draw(rules(max_interface=2, max_extra=1))
    m1 = draw(morphisms_from(r1.L, injective=True, prefix="g"))
    assume(can_derive(m1.cod, r1, m1))
    der1 = derive(m1.cod, r1, m1)
    ms = [m for m in find_matches(r2.L, der1.H) if can_derive(der1.H, r2, m)]
    assume(ms)
    return der1, r2, draw(st.sampled_from(ms))


@given(sequences())
def test_sequential_independence_is_the_factorisation(seq):
    der1, r2, m2 = seq
    der2 = derive(der1.H, r2, m2)
    brute = _factors(m2, der1.D, der1.h) and _factors(der1.comatch, der2.D, der2.d)
    assert is_sequential_independent(der1, r2, m2) == brute


@given(sequences())
def test_sequentially_independent_steps_can_be_swapped(seq):
    """Sequential independence: r2 applies first on G at m2 read back through D1, the two
    steps are then parallel independent, and r2-then-r1 gives the same result."""
    der1, r2, m2 = seq
    if sequential_independence_violations(der1, r2, m2):
        return
    back = {der1.h.node(x): x for x in der1.D.nodes}, {der1.h.arc(e): e for e in der1.D.arcs}
    m2G = Morphism(
        r2.L,
        der1.G,
        {x: back[0][m2.node(x)] for x in r2.L.nodes},
        {e: back[1][m2.arc(e)] for e in r2.L.arcs},
    )
    r1, m1 = der1.rule, der1.match
    assert is_parallel_independent(r1, m1, r2, m2G)
    cr = church_rosser(r1, m1, r2, m2G)
    from gmaprewrite.category import is_isomorphic

    assert is_isomorphic(cr.H21, derive(der1.H, r2, m2).H)


def test_delete_delete_on_one_arc_is_reported_from_both_sides():
    L = Graph.undirected("xy", [("x", "y", 0)])
    unlink = Rule(L, Graph(["x", "y"]), Graph(["x", "y"]), name="unlink")
    G = Graph.undirected("ab", [("a", "b", 0)])
    m = Morphism.infer(L, G, {"x": "a", "y": "b"})
    clauses = [
        (v.clause, v.message.split(",")[0])
        for v in parallel_independence_violations(unlink, m, unlink, m)
    ]
    assert clauses and {c for c, _ in clauses} == {"delete–use"}
    assert len(clauses) == 4  # both arcs of the edge, seen from each side


def test_produce_use_names_the_created_node():
    L = Graph(["x"], node_labels={"x": 1})
    grow = Rule.from_sides(
        L, Graph(["x", "y"], {"xy": ("x", "y")}, {"x": 1, "y": 2}, {"xy": 0}), "grow"
    )
    G = Graph(["a"], node_labels={"a": 1})
    der = derive(G, grow, {"x": "a"})
    y = der.comatch.node("y")
    bump = Rule.from_sides(
        Graph(["y"], node_labels={"y": 2}), Graph(["y"], node_labels={"y": 3}), "bump"
    )
    (v, w) = sequential_independence_violations(der, bump, Morphism.infer(bump.L, der.H, {"y": y}))
    assert v.clause == "produce–use" and "grow creates node" in v.message
    assert w.clause == "use–change"

"""The fast store against the literal layer (SPEC §11): same orbits, cells, verdicts,
quotients and collects on random maps of dimensions 0–3; exact conversions."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.multiset import Multiset
from gmaprewrite.gmap.constraints import gmap_violations, is_gmap
from gmaprewrite.gmap.embedding import embedding_violations, totality_violations
from gmaprewrite.gmap.orbit_type import OrbitType
from gmaprewrite.gmap.quotient import collect, quotient
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.gmap.topological import cell_counts, connected_components, orbit, orbit_classes
from gmaprewrite.strategies.gmaps import broken_gmaps, embedded_gmaps, gmaps, surfaces

from ._kit import unseen_value


def _all_orbit_types(n: int):
    for r in range(n + 2):
        yield from itertools.combinations(range(n + 1), r)


def _named(M: GMap, arrays) -> set[frozenset]:
    return {frozenset(M.name(d) for d in a.tolist()) for a in arrays}


@given(gmaps(max_darts=10))
def test_orbits_cells_components_agree(M):
    G = M.to_graph()
    n = M.n
    for o in _all_orbit_types(n):
        assert _named(M, M.orbits(o)) == set(orbit_classes(G, o)), o
        assert M.orbit_count(o) == len(orbit_classes(G, o))
    assert M.cell_counts() == cell_counts(G, n)
    assert _named(M, M.components()) == set(connected_components(G, n))


@given(gmaps(max_darts=10), st.data())
def test_single_orbit_traversal_agrees(M, data):
    G = M.to_graph()
    d = data.draw(st.sampled_from(M.darts().tolist()))
    o = data.draw(st.sampled_from(list(_all_orbit_types(M.n))))
    sub = orbit(G, M.name(d), o)
    assert {M.name(x) for x in M.orbit(d, o).tolist()} == set(sub.nodes)
    ids = M.orbit_ids(o)
    assert {x for x in M.darts().tolist() if ids[x] == ids[d]} == set(M.orbit(d, o).tolist())


@given(gmaps(max_darts=10))
def test_every_generated_map_is_a_gmap(M):
    assert M.validate() == []
    assert is_gmap(M.to_graph(), M.n)


def _keys(vs):
    return {(v.condition, v.clause, v.elements[0]) for v in vs}


@settings(max_examples=60)
@given(broken_gmaps(gmaps(max_darts=8), max_edits=3))
def test_validation_verdicts_and_reports_agree(M):
    G = M.to_graph()
    lit = gmap_violations(G, M.n)
    fast = M.validate()
    assert (not lit) == (not fast)
    assert _keys(fast) == _keys(lit)


@settings(max_examples=30)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=9), total=False))
def test_partial_embeddings_consistency_and_totality_agree(M):
    G = M.to_graph()
    for e in M.embeddings:
        lit_c = embedding_violations(G, e)
        lit_t = totality_violations(G, e)
        fast = M._embedding_violations(M._col(e.name), True, None)
        assert not [v for v in fast if v.condition == "Def 5 consistency"] and not lit_c
        assert {v.elements for v in fast if v.condition == "Def 5 totality"} == {
            v.elements for v in lit_t
        }


@settings(max_examples=30)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=9)), st.data())
def test_inconsistency_is_found_by_both(M, data):
    e = data.draw(st.sampled_from(M.embeddings))
    big = [r for r in M.representatives(e.orbit).tolist() if len(M.orbit(r, e.orbit)) > 1]
    if not big:
        return
    r = data.draw(st.sampled_from(big))
    M.set_label(r, e.name, unseen_value(e.sort))
    G = M.to_graph()
    lit = embedding_violations(G, e)
    fast = [v for v in M.validate() if v.condition == "Def 5 consistency"]
    assert lit and fast
    orbit_names = {M.name(x) for x in M.orbit(r, e.orbit).tolist()}
    for v in lit + fast:
        assert set(v.elements) <= orbit_names


@settings(max_examples=30)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=9)), st.data())
def test_quotients_and_collects_agree(M, data):
    G = M.to_graph()
    for e in M.embeddings:
        Q = quotient(G, e)
        assert len(Q.graph.nodes) == M.orbit_count(e.orbit)
        lit_vals = Multiset(Q.graph.node_label(v)[e.name] for v in Q.graph.nodes)
        fast_vals = Multiset(M.label(r, e.name) for r in M.representatives(e.orbit).tolist())
        assert lit_vals == fast_vals
        for _ in range(3):
            d = data.draw(st.sampled_from(M.darts().tolist()))
            o = OrbitType(data.draw(st.sampled_from(list(_all_orbit_types(M.n)))))
            assert M.collect(d, o, e.name) == collect(G, M.name(d), o, e)


@settings(max_examples=30)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=9), total=False))
def test_graph_round_trip_is_exact(M):
    G = M.to_graph()
    back = GMap.from_graph(G, M.n, M.embeddings)
    assert back.to_graph() == G
    assert back == M
    assert is_isomorphic(back, M)


def test_two_faces_facts_on_the_store():
    from gmaprewrite.examples.objects import COL, POS, two_faces

    G = two_faces()
    M = GMap.from_graph(G, 2, (POS, COL))
    e = M.dart("e")
    assert {M.name(x) for x in M.orbit(e, "<1 2>")} == set("cegi")
    assert {M.name(x) for x in M.orbit(e, "<0 2>")} == set("efgh")
    assert M.orbit_count(POS.orbit) == 5 and M.orbit_count(COL.orbit) == 2
    assert M.euler_characteristic() == 1
    assert M.collect(M.dart("a"), "<0 1>", "pos") == collect(G, "a", "<0 1>", POS)
    assert len(M.collect(M.dart("a"), "<0 1 2>", "col")) == 2
    assert M.validate() == []
    assert M.to_graph() == G


def _peer_literal_gmaps():
    """The literal layer's own generator (α dictionaries, independent of the store)."""
    from tests.gmap.conftest import gmaps as literal_generator

    return literal_generator(max_darts=9)


@settings(max_examples=40)
@given(st.deferred(_peer_literal_gmaps))
def test_store_of_independently_generated_literal_maps(nG):
    n, G = nG
    M = GMap.from_graph(G, n)
    assert M.validate() == [] and M.to_graph() == G
    for o in _all_orbit_types(n):
        assert _named(M, M.orbits(o)) == set(orbit_classes(G, o))
    assert M.cell_counts() == cell_counts(G, n)


@settings(max_examples=40)
@given(broken_gmaps(gmaps(max_darts=8), max_edits=4))
def test_orbit_labelling_of_broken_maps_is_the_symmetric_closure(M):
    G = M.to_graph()
    for o in _all_orbit_types(M.n):
        ids = M.orbit_ids(o)
        classes: dict[int, set] = {}
        for d in M.darts().tolist():
            classes.setdefault(int(ids[d]), set()).add(M.name(d))
        assert {frozenset(c) for c in classes.values()} == set(orbit_classes(G, o))


def _two_colourable(M: GMap) -> bool:
    colour: dict[int, int] = {}
    for s in M.darts().tolist():
        if s in colour:
            continue
        colour[s] = 0
        todo = [s]
        while todo:
            x = todo.pop()
            for i in range(M.n + 1):
                y = M.alpha(x, i)
                if y == x:
                    continue
                if y not in colour:
                    colour[y] = 1 - colour[x]
                    todo.append(y)
                elif colour[y] == colour[x]:
                    return False
    return True


@given(st.one_of(gmaps(max_darts=12), surfaces()))
def test_orientability_is_two_colourability(M):
    assert M.is_orientable() == _two_colourable(M)

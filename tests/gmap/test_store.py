"""The fast store: storage, mutation, sewing, validation, embeddings, isomorphism."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.paper import BLUE, PAPER_ALGEBRA, RED, YELLOW, Color, Point, mix
from gmaprewrite.errors import EmbeddingError, InvalidGraphError, NotAGMapError, SewingError
from gmaprewrite.gmap.build import disjoint_union, from_faces, grid_quads, polygon, torus
from gmaprewrite.gmap.codecs import choose_codec
from gmaprewrite.gmap.orbit_type import Embedding, OrbitType
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.strategies.gmaps import embedded_gmaps, gmaps

from ._kit import unseen_value

# -- storage ---------------------------------------------------------------------------------


def test_isolated_darts_form_a_valid_map_in_every_dimension():
    for n in range(4):
        M = GMap(n, 5)
        assert M.validate() == [] and M.cell_counts() == (5,) * (n + 1)
        assert all(M.alpha(d, i) == d for d in range(5) for i in range(n + 1))


def test_add_and_delete_darts_recycle_slots():
    M = GMap(2, 3)
    M.delete_darts([1])
    assert len(M) == 2 and not M.is_dart(1) and M.darts().tolist() == [0, 2]
    (d,) = M.add_darts(1).tolist()
    assert d == 1 and len(M) == 3
    new = M.add_darts(100)
    assert len(M) == 103 and M.capacity >= 103 and new.tolist() == list(range(3, 103))
    assert M.validate() == []


def test_deleting_a_linked_dart_leaves_a_reported_dangling_link():
    M = polygon(3, pos=None)
    M.delete_darts([0])
    conds = {v.condition for v in M.validate()}
    assert "store dangling link" in conds
    assert M.orbit_count("<0 1>") == 1  # the rest of the face stays one orbit


def test_names_round_trip_and_are_unique():
    M = GMap(1, names=["a", "b"])
    assert M.dart("b") == 1 and M.name(0) == "a"
    with pytest.raises(Exception, match="already used"):
        M.set_name(1, "a")
    M.set_name(1, None)
    assert M.name(1) == 1 and M.dart(1) == 1


def test_labels_are_refused_on_slots_that_are_not_live_darts():
    """set_labels / set_values refuse a deleted slot and one above the high-water mark,
    as set_label does: such a slot must stay unlabelled (a dart created there used to
    come with the value written to it)."""
    M = polygon(3)  # 6 darts, capacity 8
    M.delete_darts([0])
    before = M.copy()
    for d in (0, 6, 7, 8, -1):
        with pytest.raises(NotAGMapError, match=f"dart {d} is not a live dart"):
            M.set_labels([1, d], "pos", Point(0.5, 0.5))
        with pytest.raises(NotAGMapError, match=f"dart {d} is not a live dart"):
            M.set_values([1, d], "pos", np.array([[0.5, 0.5], [1.0, 2.0]]))
        with pytest.raises(NotAGMapError, match=f"dart {d} is not a live dart"):
            M.set_values([1, d], "pos", [Point(0.5, 0.5), Point(1, 2)])
    assert before == M  # nothing written
    assert M.add_darts(3).tolist() == [0, 6, 7]
    assert all(M.label(d, "pos") is None for d in (0, 6, 7))  # created darts are unlabelled


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(max_darts=10)), st.data())
def test_slots_that_are_not_live_darts_carry_no_label(M, data):
    """The invariant the generated appliers rely on to skip a hook's liveness test when
    they test its label: after deletions, creations, labelling and undo, no deleted slot
    is labelled."""

    def check():
        live = np.zeros(M.high_water, dtype=bool)
        live[M.darts()] = True
        for e in M.embeddings:
            _values, defined = M.values(e.name)
            assert not (defined & ~live).any(), e.name

    with M.transaction() as tx:
        for _ in range(data.draw(st.integers(1, 4))):
            darts = M.darts().tolist()
            acts = ["delete", "add", "label"] if darts and M.embeddings else ["delete", "add"]
            act = data.draw(st.sampled_from(acts if darts else ["add"]))
            if act == "delete":
                M.delete_darts(data.draw(st.lists(st.sampled_from(darts), max_size=3, unique=True)))
            elif act == "add":
                M.add_darts(data.draw(st.integers(1, 20)))
            else:
                e = data.draw(st.sampled_from(M.embeddings))
                d = data.draw(st.sampled_from(darts))
                M.set_orbit_label(d, e.name, M.label(d, e.name))
            check()
    tx.undo()
    check()


def test_alpha_errors_are_typed():
    M = GMap(1, 2)
    with pytest.raises(NotAGMapError, match=r"dimensions of this G-map are 0\.\.1"):
        M.alpha(0, 2)
    M.set_alpha(0, 0, -1)
    with pytest.raises(NotAGMapError, match="has no 0-arc"):
        M.alpha(0, 0)
    assert M.alpha_or_none(0, 0) is None


def test_bytes_per_dart_of_a_positioned_coloured_2_gmap():
    M = grid_quads(20, 20, col=YELLOW)
    assert M.storage() == {"pos": "point2D/float", "col": "color/int"}
    assert M.nbytes(per_dart=True) <= 64


# -- embeddings --------------------------------------------------------------------------------


def test_set_orbit_label_updates_exactly_the_orbit():
    M = grid_quads(2, 2)
    ds = M.set_orbit_label(0, "pos", Point(5.0, 5.0))
    assert sorted(ds.tolist()) == sorted(M.orbit(0, "<1 2>").tolist())
    assert all(M.label(d, "pos") == Point(5.0, 5.0) for d in ds.tolist())
    assert M.validate() == []


def test_numeric_columns_are_exact_and_fall_back_to_objects():
    M = grid_quads(1, 1)
    assert M.storage()["pos"] == "point2D/float"
    M.set_orbit_label(0, "pos", Point(Fraction(1, 3), 0))
    assert M.storage()["pos"] == "object"
    assert M.label(0, "pos") == Point(Fraction(1, 3), 0)
    assert repr(M.label(2, "pos")) == "Point(1.0, 0.0)"  # untouched darts keep their value
    assert M.validate() == []


def test_int_and_float_codecs_keep_types():
    assert choose_codec("point2D", [Point(1, 2)]).name == "point2D/int"
    assert choose_codec("point2D", [Point(1.0, 2.0)]).name == "point2D/float"
    assert choose_codec("point2D", [Point(1, 2), Point(1.0, 2.0)]) is None
    assert choose_codec("color", [mix(YELLOW, BLUE)]) is None  # Fractions: objects


def test_unknown_embedding_and_orbit_beyond_dimension():
    M = GMap(1, 1)
    with pytest.raises(EmbeddingError, match="unknown embedding 'pos'"):
        M.label(0, "pos")
    with pytest.raises(EmbeddingError, match="uses α2"):
        M.add_embedding("pos: <1 2> -> point2D")


def test_collect_counts_pi_classes_inside_the_orbit():
    # a one-square torus: its only vertex is met 4 times by the face
    M = torus(1, 1)
    assert M.cell_counts() == (1, 2, 1)
    assert len(M.collect(0, "<0 1>", "pos")) == 4
    assert len(M.collect(0, "<0 1 2>", "pos")) == 1


def test_collect_refuses_unlabelled_classes_unless_partial():
    M = polygon(3)
    M.set_orbit_label(0, "pos", None)
    with pytest.raises(EmbeddingError, match="has no pos label"):
        M.collect(0, "<0 1>", "pos")
    assert len(M.collect(0, "<0 1>", "pos", partial=True)) == 2


def test_the_store_is_a_mapview_for_term_evaluation():
    from gmaprewrite.examples.objects import COL, POS, two_faces
    from gmaprewrite.gmap.constraints import GMapGraph
    from gmaprewrite.schemes.terms import (
        App,
        Collect,
        LabelOf,
        MapView,
        Neighbour,
        NodeVar,
        evaluate_node_term,
    )

    G = two_faces()
    M = GMap.from_graph(G, 2, (POS, COL))
    L = GMapGraph(G, 2, (POS, COL))
    assert isinstance(M, MapView)
    e = NodeVar("e")
    terms = [
        App("mix", (LabelOf(e, "col"), LabelOf(Neighbour(e, 2), "col"))),
        App("bary", (Collect("pos", OrbitType((0, 1)), e),)),
        LabelOf(Neighbour(Neighbour(e, 2), 1), "pos"),
    ]
    for t in terms:
        fast = evaluate_node_term(t, assignment={"e": M.dart("e")}, view=M, algebra=PAPER_ALGEBRA)
        lit = evaluate_node_term(t, assignment={"e": "e"}, view=L, algebra=PAPER_ALGEBRA)
        assert fast == lit


# -- sewing -------------------------------------------------------------------------------------


def test_sewing_two_triangles_along_an_edge():
    M = disjoint_union(polygon(3, pos=None), polygon(3, pos=None))
    assert M.sew(2, 0, 7) == [(0, 7), (1, 6)]
    assert M.cell_counts() == (4, 5, 2) and M.validate() == []


def test_sewing_errors_name_darts_and_reason():
    M = disjoint_union(polygon(3, pos=None), polygon(3, pos=None))
    M.sew(2, 0, 7)
    with pytest.raises(SewingError, match="dart 0 is already 2-sewn to 7"):
        M.sew(2, 0, 8)
    with pytest.raises(SewingError, match="with itself"):
        M.sew(1, 2, 2)
    with pytest.raises(SewingError, match="there is no α3"):
        M.sew(3, 2, 3)
    # 0-sewing two darts whose ⟨2⟩-orbits differ in size cannot keep 0202 cycles
    N = GMap(2, 4)
    N.link(2, 0, 1)
    with pytest.raises(SewingError, match=r"would sew dart|not isomorphic|already"):
        N.sew(0, 0, 2)
    assert N.validate() == []


def test_sewing_checks_embeddings():
    A, B = polygon(3), polygon(3)
    M = disjoint_union(A, B)
    with pytest.raises(SewingError, match="would merge with two values"):
        M.sew(2, 0, 7)
    assert M.validate() == [] and M.alpha(0, 2) == 0  # unchanged
    M.sew(2, 0, 7, embeddings="first")
    assert M.validate() == []
    assert M.label(7, "pos") == M.label(0, "pos")


@settings(max_examples=60)
@given(gmaps(max_darts=10), st.data())
def test_unsew_then_sew_restores_the_map(M, data):
    before = M.copy()
    sewn = [(i, d) for i in range(M.n + 1) for d in M.darts().tolist() if M.alpha(d, i) != d]
    if not sewn:
        return
    i, d = data.draw(st.sampled_from(sewn))
    e = M.alpha(d, i)
    pairs = M.unsew(i, d)
    assert M.validate() == []
    assert (d, e) in pairs or (e, d) in pairs
    M.sew(i, d, e)
    assert before == M


@settings(max_examples=60)
@given(gmaps(max_darts=10), st.data())
def test_legal_sewing_keeps_the_map_valid_and_unsew_undoes_it(M, data):
    i = data.draw(st.integers(0, M.n))
    free = M.border_darts(i).tolist()
    if len(free) < 2:
        return
    d, e = data.draw(st.lists(st.sampled_from(free), min_size=2, max_size=2, unique=True))
    before = M.copy()
    if not M.can_sew(i, d, e):
        with pytest.raises(SewingError):
            M.sew(i, d, e)
        assert before == M
        return
    M.sew(i, d, e)
    assert M.validate() == []
    M.unsew(i, d)
    assert before == M


# -- validation -------------------------------------------------------------------------------------


def test_validation_names_each_violation():
    M = GMap(2, 4)
    M.set_alpha(0, 0, 1)  # 0 → 1 without 1 → 0
    M.set_alpha(1, 2, -1)  # no α1 at 2
    found = {(v.condition, v.clause, v.elements[0]) for v in M.validate()}
    assert ("Def 4 symmetry", None, 0) in found
    assert ("Def 4 adjacent arcs", "no 1-arc", 2) in found
    msg = next(str(v) for v in M.validate() if v.condition == "Def 4 symmetry")
    assert "involution" in msg


def test_validation_of_embeddings():
    M = polygon(4)
    M.set_label(0, "pos", Point(9.0, 9.0))
    bad = [v for v in M.validate() if v.condition == "Def 5 consistency"]
    assert bad and {0, 7} >= set(bad[0].elements)
    M.set_label(0, "pos", None)
    assert [v.condition for v in M.validate()] == ["Def 5 totality"]
    assert M.validate(total=False) == []


def test_validation_limit_caps_reports():
    M = GMap(1, 50)
    for d in range(50):
        M.set_alpha(0, d, -1)
    assert len(M.validate()) == 50 and len(M.validate(limit=3)) == 3


# -- topology queries --------------------------------------------------------------------------------


def test_orientability():
    assert grid_quads(3, 2).is_orientable() and torus(3, 3).is_orientable()
    mobius = from_faces([[0, 1, 4, 3], [1, 2, 5, 4], [2, 3, 0, 5]], orientable=False)
    assert not mobius.is_orientable() and mobius.euler_characteristic() == 0
    assert mobius.orientation() is None
    ori = grid_quads(2, 2).orientation()
    A = grid_quads(2, 2).alphas()
    for i in range(3):
        linked = A[i] != np.arange(A.shape[1])
        assert np.all(ori[linked] != ori[A[i][linked]])


def test_borders_and_components():
    M = disjoint_union(polygon(3), grid_quads(2, 1))
    assert M.component_count() == 2
    assert M.border_darts(2).size == len(M) - 4
    assert not M.is_closed() and torus(2, 3).is_closed()


def test_orbit_groups_partition_the_darts():
    M = grid_quads(3, 3)
    darts, starts = M.orbit_groups("<1 2>")
    assert sorted(darts.tolist()) == list(range(len(M)))
    assert len(starts) - 1 == M.cell_counts()[0] == 16


# -- copies, equality, isomorphism -----------------------------------------------------------------------


def test_copy_is_independent_and_equal():
    M = grid_quads(2, 2, col=RED)
    C = M.copy()
    assert C == M
    C.set_orbit_label(0, "col", BLUE)
    assert C != M and M.label(0, "col") == RED


def _permuted(M: GMap, perm: list[int]) -> GMap:
    G = M.to_graph()
    from gmaprewrite.category import Graph

    order = [list(G.nodes)[k] for k in perm]
    H = Graph(order, {e: G.ends(e) for e in G.arcs}, G.node_labels, G.arc_labels)
    P = GMap.from_graph(H, M.n, M.embeddings)
    return P.compacted()[0]


def _same_map_renumbered(M: GMap, C: GMap, new: np.ndarray) -> None:
    """C is M with live dart d renumbered new[d]: α, values and names travel with it."""
    live = M.darts()
    assert C.darts().tolist() == list(range(len(live))) and C.capacity >= len(live)
    assert sorted(new[live].tolist()) == list(range(len(live)))
    assert all(new[d] == -1 for d in range(M.high_water) if not M.is_dart(d))
    for d in live.tolist():
        for i in range(M.n + 1):
            a = M.alpha_or_none(d, i)  # a link to a deleted dart is dropped (None)
            want = None if a is None or not M.is_dart(a) else int(new[a])
            assert C.alpha_or_none(int(new[d]), i) == want
        assert C.labels(int(new[d])) == M.labels(d)
        if M.named:  # an unnamed dart's name is its index
            assert C.name(int(new[d])) == M.name(d)
    assert C.named == M.named
    assert C.embeddings == M.embeddings and C.storage() == M.storage()
    if M.validate() == []:  # no dangling link (a deleted dart's neighbour keeps one)
        assert C.validate() == [] and is_isomorphic(C, M)


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(max_darts=10)), st.data())
def test_compacted_in_a_given_order_renumbers_darts_with_everything_they_carry(M, data):
    gone = data.draw(st.lists(st.sampled_from(M.darts().tolist()), max_size=3, unique=True))
    if gone:
        M.delete_darts(gone)
    perm = data.draw(st.permutations(M.darts().tolist()))
    C, new = M.compacted(order=perm)
    _same_map_renumbered(M, C, new)
    assert [int(new[d]) for d in perm] == list(range(len(perm)))  # the given order
    D, _ = C.compacted(order=new[M.darts()])
    assert M.compacted()[0] == D  # renumbering back gives the index-order compaction


@settings(max_examples=40)
@given(
    embedded_gmaps(maps=gmaps(max_darts=10)), st.sampled_from(["<1 2>", "<0 1>", "<0 2>", "<0>"])
)
def test_compacted_by_orbit_puts_each_orbit_on_consecutive_darts(M, o):
    o = o if all(int(c) <= M.n for c in o[1:-1].split()) else "<0>"
    C, new = M.compacted(order=o)
    _same_map_renumbered(M, C, new)
    darts, starts = C.orbit_groups(o)
    for k in range(len(starts) - 1):
        orbit = darts[starts[k] : starts[k + 1]].tolist()
        assert sorted(orbit) == list(range(starts[k], starts[k + 1]))  # consecutive
    # orbits by their smallest dart, darts of one orbit in index order
    old = [sorted(x.tolist()) for x in M.orbits(o)]
    assert [int(new[d]) for x in old for d in x] == list(range(len(M)))
    assert M.compacted(order=OrbitType.parse(o))[0] == C


def test_compacted_refuses_an_order_that_is_not_a_permutation_of_the_live_darts():
    M = polygon(3)
    M.delete_darts([5])
    for bad in ([0, 1, 2, 3], [0, 1, 2, 3, 3], [0, 1, 2, 3, 5], [0, 1, 2, 3, 4, 5]):
        with pytest.raises(InvalidGraphError, match="each of the 5 live darts once"):
            M.compacted(order=bad)
    assert M.compacted(order=[4, 3, 2, 1, 0])[0].is_valid(total=False) == M.is_valid(total=False)


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(max_darts=10)), st.data())
def test_isomorphism_survives_renumbering(M, data):
    perm = data.draw(st.permutations(range(len(M))))
    P = _permuted(M, list(perm))
    assert is_isomorphic(M, P) and is_isomorphic(P, M)


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(max_darts=10)), st.data())
def test_isomorphism_sees_value_changes(M, data):
    e = data.draw(st.sampled_from(M.embeddings))
    P = M.copy()
    P.set_orbit_label(0, e.name, unseen_value(e.sort))
    assert not is_isomorphic(M, P)


def test_store_refuses_values_of_another_sort():
    """Issue 19: a value of an exact sort is a value of that sort, finite (the Python API
    as the readers: set_label, set_labels, set_values)."""
    from gmaprewrite.data.paper import Point
    from gmaprewrite.errors import EmbeddingError
    from gmaprewrite.limits import limits

    P = polygon(3)
    before = P.copy()
    nan, inf = float("nan"), float("inf")
    for bad in ("hello", Point(nan, 0), Point(0, inf), -inf, Point(1, 2, 3), (1.0, 2.0)):
        with pytest.raises(EmbeddingError, match="pos"):
            P.set_label(0, "pos", bad)
        with pytest.raises(EmbeddingError, match="pos"):
            P.set_labels([0, 1], "pos", bad)
        with pytest.raises(EmbeddingError, match="value 1"):
            P.set_values([0, 1], "pos", [Point(0, 0), bad])
    with pytest.raises(EmbeddingError, match="not finite"):
        P.set_values([0, 1], "pos", np.array([[0.0, 1.0], [nan, 1.0]]))
    assert before == P and P.validate() == []
    with limits(allow_nonfinite=True):
        P.set_orbit_label(0, "pos", Point(nan, 0.0))
        assert P.validate() == []
    assert [v.condition for v in P.validate()] == ["value sort"] * 2


def test_validate_reports_nonfinite_values_written_behind_the_api():
    """Issue 20.4: a non-finite value that reached a numeric column directly (as an
    engine write would) is a violation of validate()."""
    P = polygon(3)
    P._col("pos").data[0, 2] = float("inf")
    found = [v for v in P.validate() if v.condition == "value sort"]
    assert len(found) == 1 and "not finite" in found[0].message
    assert found[0].elements == (P.name(2),)


def test_isomorphism_distinguishes_topology():
    assert is_isomorphic(grid_quads(2, 3, pos=False), grid_quads(3, 2, pos=False))
    assert not is_isomorphic(grid_quads(2, 3), grid_quads(3, 2))  # positions differ
    assert not is_isomorphic(grid_quads(2, 3, pos=False), grid_quads(6, 1, pos=False))
    assert not is_isomorphic(polygon(4), polygon(4, dim=3))


def test_from_graph_refuses_what_the_store_cannot_hold():
    from gmaprewrite.category import Graph

    G = Graph.undirected("abc", [("a", "b", 0), ("a", "c", 0)])
    with pytest.raises(NotAGMapError, match="two 0-arcs"):
        GMap.from_graph(G, 1)
    H = Graph.undirected("ab", [("a", "b", 5)])
    with pytest.raises(NotAGMapError, match="Def 3"):
        GMap.from_graph(H, 1)
    from gmaprewrite.category import Labels

    K = Graph.undirected("a", [("a", "a", 0)], {"a": Labels(pos=1)})
    with pytest.raises(EmbeddingError, match="no embedding 'pos' is declared"):
        GMap.from_graph(K, 0)
    assert GMap.from_graph(K, 0, [Embedding("pos", OrbitType(()), "real")]).label(0, "pos") == 1


def test_colour_values_decode_to_paper_classes():
    M = grid_quads(1, 1, col=Color(0.5, 0.25, 1.0))
    assert M.storage()["col"] == "color/float"
    assert M.label(3, "col") == Color(0.5, 0.25, 1.0)

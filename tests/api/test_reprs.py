"""Reprs of the front door's objects: a G-map's repr evaluates back to an equal map
(up to ``gmap.store.REPR_DARTS`` darts; a summary beyond), rules' reprs evaluate back,
reports and verdicts are dataclasses whose reprs evaluate back among their classes, and
an Application's repr is an informative summary (it holds a live map and an undo)."""

from __future__ import annotations

import contextlib
from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

import gmaprewrite as gr
from gmaprewrite.checks.overlap import OverlapRisk
from gmaprewrite.checks.report import Report, RuleReport, Verdict
from gmaprewrite.data.paper import BLUE, Color, Point
from gmaprewrite.errors import GmapRewriteError, Violation
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.gmap.orbit_type import Embedding, OrbitType
from gmaprewrite.gmap.store import REPR_DARTS
from gmaprewrite.schemes.terms import LabelOf, NodeVar
from gmaprewrite.smt import Proved
from gmaprewrite.strategies import broken_gmaps, embedded_gmaps, gmaps, surfaces

#: the names a user has after ``import gmaprewrite as gr``: gr's own
NS = {name: getattr(gr, name) for name in gr.__all__}


def _back(M):
    return eval(repr(M), dict(NS))


def _assert_round_trip(M):
    assert len(M) <= REPR_DARTS
    text = repr(M)
    assert text.startswith("GMap.from_literal(")
    back = _back(M)
    assert back == M
    assert repr(back) == text
    assert back.storage() == M.storage()


MAPS = st.one_of(
    gmaps(max_darts=16),
    embedded_gmaps(maps=gmaps(max_darts=12)),
    embedded_gmaps(maps=gmaps(max_darts=12), total=False),
    broken_gmaps(gmaps(max_darts=10)),
    surfaces(max_size=2),
)


@given(M=MAPS)
def test_small_maps_round_trip(M):
    if len(M) <= REPR_DARTS:
        _assert_round_trip(M)


@given(M=MAPS, data=st.data())
def test_maps_with_free_slots_and_names_round_trip(M, data):
    live = M.darts().tolist()
    gone = data.draw(st.lists(st.sampled_from(live), max_size=len(live) - 1, unique=True))
    M.delete_darts(gone)  # dangling links included: repr keeps the map as it is
    for d in M.darts().tolist():
        name = data.draw(
            st.one_of(
                st.none(),
                st.text("abc_é ", max_size=3),
                st.integers(-5, 99),
                st.tuples(st.integers(0, 3), st.sampled_from("xy")),
            )
        )
        if name is not None and name not in {M.name(x) for x in M.darts().tolist() if x != d}:
            with contextlib.suppress(GmapRewriteError):
                M.set_name(d, name)
    if len(M) <= REPR_DARTS:
        _assert_round_trip(M)


def test_exact_and_named_values_round_trip():
    M = gr.example("two_faces")
    _assert_round_trip(M)
    P = polygon(3)
    P.set_label(0, "pos", Point(Fraction(1, 3), 2))
    P.add_embedding("col: <0 1> -> color")
    P.set_orbit_label(0, "col", BLUE)
    P.set_label(1, "col", Color(Fraction(1, 2), 0, 1))
    _assert_round_trip(P)


@given(k=st.integers(REPR_DARTS // 2 + 1, REPR_DARTS // 2 + 40))
def test_large_maps_have_a_summary_that_is_not_evaluable(k):
    M = polygon(k)
    assert len(M) > REPR_DARTS
    assert repr(M) == f"<GMap n=2 darts={len(M)} embeddings=['pos: ⟨1 2⟩ → point2D']>"
    try:
        eval(repr(M), dict(NS))
    except SyntaxError:
        pass
    else:  # pragma: no cover - the point of the test
        raise AssertionError("a summary repr must not evaluate")


def test_the_threshold_is_the_number_of_live_darts():
    M = polygon(REPR_DARTS // 2)  # exactly REPR_DARTS darts
    _assert_round_trip(M)
    M = polygon(REPR_DARTS // 2 + 1)
    assert repr(M).startswith("<GMap ")
    M.delete_darts([0, 1])  # back to REPR_DARTS live darts (dangling)
    _assert_round_trip(M)


def test_a_name_that_is_not_a_literal_gives_the_summary():
    M = polygon(2)
    M.set_name(0, frozenset({1}))
    assert repr(M).startswith("<GMap n=2 darts=4")


def test_reports_and_verdicts_round_trip_among_their_classes():
    """Their details hold terms, embeddings and overlap risks: those classes too."""
    ns = {
        c.__name__: c
        for c in (Report, RuleReport, Verdict, Violation, OverlapRisk, Embedding, OrbitType)
    }
    ns |= {"LabelOf": LabelOf, "NodeVar": NodeVar}
    for rules in (gr.load_rules("library"), gr.load_rules("orbit-library")):
        rep = gr.check(rules)
        assert eval(repr(rep), ns) == rep
    v = gr.verify(gr.load_rules("paper")["red_face"], 6, timeout=30)
    assert eval(repr(v), {"Proved": Proved}) == v


def test_application_repr_is_an_informative_summary():
    M = grid_quads(2, 1)
    app = gr.apply(gr.load_rules("modeller2d")["triangulate"], M, 0)
    assert repr(app) == "<Application triangulate at {'n0': 0}: 16 created, 0 deleted>"
    assert "not evaluable" in gr.Application.__doc__
    batch = gr.apply_everywhere(gr.load_rules("modeller2d")["triangulate"], M)  # 1 quad, 4 triangles
    assert repr(batch).startswith("<Application triangulate, 5 applied: ")


def test_a_counterexample_repr_is_a_summary_that_does_not_evaluate():
    from gmaprewrite.smt import Counterexample

    rule = gr.load_rules("paper")["remove_edge_inconsistent"]
    cex = gr.verify(rule, 12, timeout=60)
    assert isinstance(cex, Counterexample)
    text = repr(cex)
    assert text.startswith("<Counterexample to remove_edge_inconsistent (")
    assert f"{cex.darts} darts" in text and f"{len(cex.violations)} violation(s)" in text
    assert "not evaluable" in Counterexample.__doc__
    try:
        eval(text, {})
    except SyntaxError:
        pass
    else:  # pragma: no cover - the point of the test
        raise AssertionError("a summary repr must not evaluate")

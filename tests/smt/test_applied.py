"""The rule as applied (issue 15): ``verify`` counts no counterexample at a match that
application refuses (a harmful Lemma 2 overlap), ``check`` lists that overlap risk, and
the refusal is the one every application path takes — for rule schemes and orbit
rules alike.  Assertions hold whatever the solver's verdict (each branch is checked)."""

from __future__ import annotations

import pytest

import gmaprewrite as gr
from gmaprewrite.category import Labels
from gmaprewrite.checks.overlap import harmful_overlap_violations
from gmaprewrite.errors import GmapRewriteError, SolverError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.orbitrules.bounded import verify_consistency
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import Counterexample, Proved, find_counterexample

LIB = load_library()
SMALL = [n for n, s in LIB.items() if s.dimension == 2 and len(s.L.nodes) <= 8]


def _refused(scheme, cex) -> bool:
    G = GMapGraph(cex.G, cex.dimension, cex.embeddings)
    return bool(harmful_overlap_violations(scheme, G, cex.match))


@pytest.mark.parametrize("name", SMALL)
def test_applied_counterexamples_are_accepted_matches_and_the_rest_are_refused(name) -> None:
    s = LIB[name]
    every = find_counterexample(s, 8, timeout=120)
    applied = find_counterexample(s, 8, timeout=120, applied=True)
    if isinstance(applied, Counterexample):
        assert not _refused(s, applied)  # a real failure: apply accepts this match
        assert applied.violations
    if isinstance(every, Counterexample) and isinstance(applied, Proved):
        assert _refused(s, every)  # the only failures are at matches apply refuses
        assert "that apply refuses" in applied.note
        rep = gr.check(s)[name]  # check says so
        assert any(v.theorem == "Lemma 2" and v.status == "warn" for v in rep.verdicts)
        assert any(r.harmful for r in rep.overlap)
    if isinstance(every, Proved):
        assert applied.kind in ("proved", "unknown")  # fewer matches: never worse


def test_sew_edges_is_proved_as_applied_and_its_overlap_refused_everywhere() -> None:
    s = LIB["sew_edges"]
    cex = find_counterexample(s, 6, timeout=120)
    assert isinstance(cex, Counterexample) and _refused(s, cex)
    syms = sorted({lab["pos"] for _d, lab in cex.G.node_items()}, key=repr)
    point = {x: gr.Point(i, i * i) for i, x in enumerate(syms)}  # distinct values
    G = cex.G.with_node_labels({d: Labels(pos=point[lab["pos"]]) for d, lab in cex.G.node_items()})
    M = gr.GMap.from_graph(G, 2, cex.embeddings)
    with pytest.raises(GmapRewriteError, match="overlap"):
        gr.apply(s, M, {h: cex.match.node(h) for h in s.hooks})
    v = gr.verify(s, 6, timeout=120)
    assert isinstance(v, Proved) and "overlap patterns that apply refuses" in v.note
    assert str(gr.check(s)).splitlines()[2].startswith("sew_edges: safe, may overlap")


def test_applied_refuses_to_be_combined_with_a_choice_of_matches() -> None:
    with pytest.raises(SolverError, match="applied=True"):
        find_counterexample(LIB["sew_edges"], 6, applied=True, nonoverlap=True)


def test_orbit_sew_a2_check_and_verify_agree_with_apply() -> None:
    rule = gr.load_rules("modeller2d")["sew_a2"]
    rep = gr.check(rule)["sew_a2"]
    assert rep.safe and rep.status("Lemma 2", "pos") == "warn"
    assert any(r.harmful for r in rep.overlap)
    every = verify_consistency(rule, 2, smt=True, max_darts=6, timeout=120)
    cex = next(r.verdict for r in every.results if isinstance(r.verdict, Counterexample))
    assert _refused(cex.rule, cex)  # at a harmful overlap of the unfolding
    applied = verify_consistency(rule, 2, smt=True, max_darts=6, timeout=120, applied=True)
    assert not any(isinstance(r.verdict, Counterexample) for r in applied.results)
    assert gr.verify(rule, 6, timeout=120, max_orbit=2).kind in ("proved", "unknown")


@pytest.mark.parametrize("name", ["sew_edges", "face_stretch", "remove_edge_inconsistent"])
def test_the_lazy_exclusion_agrees_with_the_listing(name, monkeypatch) -> None:
    """Beyond PARTITION_CLASSES the refused patterns are excluded only as the replay
    finds them: the same verdicts as the patterns listed up front."""
    import gmaprewrite.smt.schemes as smt_schemes

    listed = find_counterexample(LIB[name], 6, timeout=120, applied=True)
    monkeypatch.setattr(smt_schemes, "PARTITION_CLASSES", 0)
    lazy = find_counterexample(LIB[name], 6, timeout=120, applied=True)
    assert lazy.kind == listed.kind
    if isinstance(lazy, Counterexample):
        assert lazy.darts == listed.darts and not _refused(LIB[name], lazy)
    else:
        assert ("that apply refuses" in lazy.note) == ("that apply refuses" in listed.note)


def test_an_every_match_counterexample_at_a_refused_match_says_so() -> None:
    from gmaprewrite.smt.schemes import REFUSED_MATCH

    cex = find_counterexample(LIB["sew_edges"], 6, timeout=120)  # every kernel match
    assert isinstance(cex, Counterexample) and REFUSED_MATCH in cex.note
    assert "apply refuses this match" in str(cex)
    real = find_counterexample(LIB["remove_edge_inconsistent"], 8, timeout=120)
    assert isinstance(real, Counterexample) and REFUSED_MATCH not in real.note

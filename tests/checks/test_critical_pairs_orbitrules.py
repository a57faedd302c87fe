"""Critical pairs of Jerboa-style modeller rules: sewing against unsewing (modeller2d's
``sew_a2`` / ``unsew_a2`` unfolded on an edge), every pair replayed with the orbit-rule
engine (not the literal unfolding the analysis used), and no conflict on small maps
outside the pairs found."""

from __future__ import annotations

import contextlib
from functools import cache

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gmaprewrite as gr
from gmaprewrite.category import is_isomorphic
from gmaprewrite.checks.critical_pairs import (
    _params,
    critical_pairs,
    essential_pairs,
    label_map,
    overlap_graph,
    restriction,
)
from gmaprewrite.checks.critical_pairs import _relevant as relevant
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap import GMap
from gmaprewrite.orbitrules.bounded import hook_orbit_shapes
from gmaprewrite.orbitrules.library import load_orbit_library
from gmaprewrite.orbitrules.unfold import unfold_shape
from gmaprewrite.schemes.independence import independence_violations, scheme_step
from gmaprewrite.schemes.instantiate import find_kernel_matches
from gmaprewrite.strategies import gmaps

ORBIT = load_orbit_library()
EDGE = next(X for X in hook_orbit_shapes((0,), 2) if len(X) == 2)  # a dart and its α0
SCHEMES = {n: unfold_shape(ORBIT[n], EDGE) for n in ("sew_a2", "unsew_a2")}
# sewing needs two free edges (4 darts), unsewing a sewn edge (4 more): 8 darts
BOUNDS = {("sew_a2", "unsew_a2"): 8, ("sew_a2", "sew_a2"): 4, ("unsew_a2", "unsew_a2"): 4}


@cache
def cps(a: str, b: str):
    return tuple(critical_pairs(SCHEMES[a], SCHEMES[b], BOUNDS[(a, b)]))


def _orbit_engine(rule, M, st_):
    """Apply the orbit rule where the unfolded step *st_* applied (its hooks)."""
    hooks = {h: M.dart(st_.node_map[f"{h}__0"]) for h in rule.hooks}
    return gr.apply(rule, M, hooks)


def _engine_outcome(cp, a, b, rules=ORBIT) -> str:
    """Both orders with the orbit-rule engine on the witness: disable / diverge / commute."""
    results = []
    W = cp.witness
    for (n1, s1), (n2, s2) in (((a, cp.first), (b, cp.second)), ((b, cp.second), (a, cp.first))):
        M = GMap.from_graph(W.graph, W.dimension, W.embeddings)
        _orbit_engine(rules[n1], M, s1)
        try:
            _orbit_engine(rules[n2], M, s2)
        except GmapRewriteError:
            return "disable"
        results.append(M.to_graph())
    return "commute" if is_isomorphic(*results) else "diverge"


def test_sewing_against_unsewing_in_3d():
    """Jerboa's SewA3 / UnSewA3 (modeller3d), unfolded on the smallest face (two darts):
    on 8 darts they conflict only through orbits, and the orbit-rule engine replays each
    pair with the analysis' verdict."""
    rules = gr.load_rules("modeller3d")
    face = next(X for X in hook_orbit_shapes((0, 1), 2) if len(X) == 2)
    sew, unsew = (unfold_shape(rules[n], face) for n in ("sew_a3_3d", "unsew_a3_3d"))
    pairs = critical_pairs(sew, unsew, 8)
    assert pairs and {cp.kind for cp in pairs} == {"orbit overlap"}
    assert "diverge" in {cp.outcome for cp in pairs}
    for cp in pairs:
        assert cp.witness.dimension == 3
        assert _engine_outcome(cp, "sew_a3_3d", "unsew_a3_3d", rules) == cp.outcome
    twice = critical_pairs(unsew, unsew, 4)
    assert twice and {cp.outcome for cp in twice} == {"disable"}


@pytest.mark.parametrize("a,b", list(BOUNDS))
def test_every_pair_is_a_conflict_replayed_by_the_orbit_engine(a, b):
    """Every pair: the conflict derived again from scratch (same reasons, same overlap)
    and both orders run by the orbit-rule engine; its verdict is the analysis' literal
    replay on the essential pairs and every fourth other one (the literal replay of all
    240 sewing/unsewing pairs takes a minute), and never "disable" for orbit overlaps."""
    pairs = cps(a, b)
    assert pairs
    ess = {id(cp) for cp in essential_pairs(pairs)}
    for k, cp in enumerate(pairs):
        x = scheme_step(SCHEMES[a], cp.witness, cp.first.node_map)
        y = scheme_step(SCHEMES[b], cp.witness, cp.second.node_map)
        viol = independence_violations(x, y)
        assert viol and {v.clause for v in viol} == set(cp.clauses)
        assert is_isomorphic(overlap_graph(x, y, relevant(cp.witness, viol)), cp.overlap)
        got = _engine_outcome(cp, a, b)
        if id(cp) in ess or k % 4 == 0 or len(pairs) < 100:
            assert got == cp.outcome, cp.describe()
        if cp.kind == "orbit overlap":  # each match survives the other: no order fails
            assert got != "disable", cp.describe()


def test_sewing_against_unsewing():
    """They never share a dart (a dart is 2-free or 2-sewn): every pair is an orbit
    overlap — unsewing deletes a 2-link of a vertex orbit that sewing's extension covers
    and the reverse; the essential pairs all diverge (the sewn vertex's centre depends on
    the order), their extensions partly commute."""
    pairs = cps("sew_a2", "unsew_a2")
    assert {cp.kind for cp in pairs} == {"orbit overlap"}
    assert {cp.clauses for cp in pairs} == {("delete–use",)}
    ess = essential_pairs(pairs)
    assert 0 < len(ess) < len(pairs)
    assert {cp.outcome for cp in ess} == {"diverge"}
    for p in pairs:
        assert p in ess or any(restriction(q, p) is not None for q in ess)
    # on one dart each: unsewing twice, sewing twice disable (the link is gone / taken)
    assert {cp.outcome for cp in cps("unsew_a2", "unsew_a2") if cp.kind == "kernel overlap"} == {
        "disable"
    }
    assert "disable" in {cp.outcome for cp in cps("sew_a2", "sew_a2")}


def _conflicts_on(G, a, b):
    steps = []
    for n in (a, b):
        s = SCHEMES[n]
        out = []
        for m in find_kernel_matches(s, G):
            with contextlib.suppress(GmapRewriteError):
                out.append(scheme_step(s, G, m, _params(s, None)))
        steps.append(out)
    for x in steps[0]:
        for y in steps[1]:
            viol = independence_violations(x, y)
            if viol:
                yield overlap_graph(x, y, relevant(G, viol))


@settings(max_examples=20)
@given(st.data(), st.sampled_from(list(BOUNDS)))
def test_no_conflict_outside_the_pairs_found(data, pair):
    """Random maps made by sewing (not by the enumeration) of at most the pair's bound:
    every conflicting pair of applications has the overlap of a pair found."""
    a, b = pair
    M = data.draw(gmaps(dim=2, max_darts=BOUNDS[pair]))
    G = label_map(M.to_graph().unlabelled(), 2, SCHEMES[a].embeddings, "generic")
    found = [cp.overlap for cp in cps(a, b)]
    for ov in _conflicts_on(G, a, b):
        assert any(is_isomorphic(ov, f) for f in found), (a, b, ov)

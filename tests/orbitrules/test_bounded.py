"""Bounded checks on all hook orbits up to a size; Z3 counterexamples replayed through
the literal unfolding and drawn (issue 9, must-show 4)."""

import pytest

from gmaprewrite.gmap.constraints import gmap_violations
from gmaprewrite.orbitrules import load_orbit_library, load_orules, topological_violations
from gmaprewrite.orbitrules.bounded import (
    bounded_check,
    exhaustive_counterexample,
    find_orbit_counterexample,
    hook_orbit_shapes,
    rooted_gmaps,
)

LIB = load_orbit_library()

HALF_SEW = next(
    iter(
        load_orules("""
rule sew_a2_one_pair
  doc "2-sew two single darts: the orbit <> is too small for alpha 2 (it must be <0>)."
  dimension 2
  orbit <>
  hook n0 n1
  L:
    n0 <>
    n1 <>
    n0 -2- n0
    n1 -2- n1
  R:
    n0 <>
    n1 <>
    n0 -2- n1
end
""").values()
    )
)

BAD_TRIANGULATE = next(
    iter(
        load_orules("""
rule triangulate_forgot_a2
  dimension 2
  orbit <0 1>
  L:
    n0 <0 1>
  R:
    n0 <0 _>
    n1 <_ 2>
    n2 <1 _>
    n0 -1- n1 -0- n2
end
""").values()
    )
)


def test_shapes_are_every_rooted_orbit_once():
    faces = hook_orbit_shapes((0, 1), 4)
    assert sorted(len(X) for X in faces) == [1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 4, 4]
    edges = hook_orbit_shapes((0, 2), 6)
    assert sorted(len(X) for X in edges) == [1, 2, 2, 2, 4]  # (α0 α2)² = 1 caps edges at 4
    sizes = [len(G.darts) for G in rooted_gmaps(1, 3)]
    assert sizes.count(1) == 1 and max(sizes) == 3


@pytest.mark.parametrize(
    "name", ["triangulate", "insert_vertex", "sew_a2", "unsew_a2", "collapse_edge"]
)
def test_library_rules_pass_the_bounded_z3_check(name):
    rep = bounded_check(LIB[name], 3, smt=True, timeout=20)
    assert rep.ok, str(rep)
    assert all(r.verdict.proved for r in rep.results)


def test_whole_map_rule_bounded_without_solver():
    rep = bounded_check(LIB["catmull_clark"], 4, smt=False)
    assert rep.ok and rep.shapes > 30


@pytest.mark.parametrize("rule", [HALF_SEW, BAD_TRIANGULATE], ids=lambda r: r.name)
def test_rules_breaking_the_conditions_get_replayed_z3_counterexamples(rule, tmp_path):
    assert topological_violations(rule)
    cex = find_orbit_counterexample(rule, 3, method="z3", timeout=20)
    assert cex is not None and cex.source == "z3"
    # replayed through the literal unfolding: the result is not a G-map
    assert gmap_violations(cex.H, rule.dimension) == list(cex.violations)
    assert cex.violations
    assert cex.verdict.kind == "counterexample"
    picture = cex.draw(tmp_path / f"{rule.name}.svg")
    assert picture.read_text().startswith("<?xml")
    assert "counterexample" in str(cex)


def test_half_sewing_counterexample_breaks_0202():
    cex = find_orbit_counterexample(HALF_SEW, 2, method="z3", timeout=20)
    assert {v.clause for v in cex.violations} == {"0202"}


def test_exhaustive_search_finds_the_same_kind_of_failure():
    cex = exhaustive_counterexample(HALF_SEW, 5)
    assert cex is not None and cex.source == "exhaustive"
    assert {v.clause for v in cex.violations} == {"0202"}
    assert exhaustive_counterexample(LIB["sew_a2"], 4) is None


def test_largest_hook_orbit_is_the_largest_shape_there_is():
    """`check` says "every hook orbit" exactly when the shapes it examines are all of
    them: the bound agrees with the enumeration of shapes on every orbit of ≤ 3 dims."""
    import itertools

    from gmaprewrite.orbitrules.bounded import hook_orbit_shapes, largest_hook_orbit

    for k in range(4):
        for orbit in itertools.combinations(range(4), k):
            largest = largest_hook_orbit(orbit)
            sizes = {len(X) for X in hook_orbit_shapes(orbit, 9)}
            if largest is None:
                assert max(sizes) == 9, orbit  # cycles of every length
            else:
                assert max(sizes) == largest, orbit

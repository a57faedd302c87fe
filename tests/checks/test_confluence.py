"""Local confluence by joining critical pairs: verdicts replayed by hand."""

from gmaprewrite.category import is_isomorphic
from gmaprewrite.checks.confluence import join, local_confluence
from gmaprewrite.checks.critical_pairs import critical_pairs
from gmaprewrite.schemes.independence import scheme_step
from gmaprewrite.schemes.library import load_library


def _replay(start, steps, rules):
    G = start
    for name, m in steps:
        G = scheme_step(rules[name], G, m, {}).H
    return G


def test_joinable_pairs_really_join():
    """Each joining derivation, replayed step by step, ends in isomorphic maps."""
    lib = load_library()
    rules = {k: lib[k] for k in ("red_face", "propagate_color")}
    rep = local_confluence(rules, max_darts=2, depth=1)
    joined = [j for j in rep.joinings if j.verdict == "joinable"]
    assert joined
    for j in joined:
        a = _replay(j.pair.first.H, j.left, rules)
        b = _replay(j.pair.second.H, j.right, rules)
        assert is_isomorphic(a.graph, b.graph)
        assert is_isomorphic(a.graph, j.common.graph)


def test_strictly_confluent_pair_joins_in_zero_steps():
    lib = load_library()
    rules = {k: lib[k] for k in ("red_face",)}
    cp = critical_pairs(lib["red_face"], lib["red_face"], 1)[0]
    j = join(cp, rules, depth=0)
    assert j.verdict == "joinable" and j.left == j.right == ()


def test_not_joinable_when_both_sides_are_exhausted():
    """With a rule that never applies on the results both sides are explored
    completely: fold_edge twice on one edge gives mirror images (joinable at once);
    translating an end of the edge before or after folding it gives two different maps
    (not joinable)."""
    lib = load_library()
    cp = critical_pairs(lib["fold_edge"], lib["fold_edge"], 2)[0]
    j = join(cp, {"remove_edge": lib["remove_edge"]}, depth=2)
    assert j.verdict == "joinable"
    cp2 = critical_pairs(lib["translate_vertex"], lib["fold_edge"], 2)[0]
    j2 = join(cp2, {"remove_edge": lib["remove_edge"]}, depth=2)
    assert j2.verdict == "not joinable" and j2.explored == 2
    rep = local_confluence(
        {"translate_vertex": lib["translate_vertex"], "fold_edge": lib["fold_edge"]},
        max_darts=2,
        depth=0,
    )
    assert rep.verdict == "unknown"  # depth 0 explores nothing: no verdict beyond it

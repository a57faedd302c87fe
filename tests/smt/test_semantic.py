"""Semantic term equality under laws; the commutative-mix edge removal both ways."""

from __future__ import annotations

import pytest

from gmaprewrite.checks import theorem4_violations
from gmaprewrite.data import PAPER_ALGEBRA
from gmaprewrite.examples.negative import swapped_mix
from gmaprewrite.schemes import parse_term
from gmaprewrite.smt import (
    Counterexample,
    arithmetic,
    associative,
    commutative,
    equation,
    find_counterexample,
    semantic_consistency_violations,
    terms_equal,
)

SIG = PAPER_ALGEBRA.signature
COL = ["col: <0 1> -> color"]


@pytest.fixture(scope="module")
def swapped():
    return swapped_mix()


def test_syntactic_check_rejects_swapped_mix(swapped) -> None:
    assert theorem4_violations(swapped, refine=False, extension=False)


def test_commutative_mix_is_accepted_with_a_proof(swapped) -> None:
    v = find_counterexample(swapped, 16, laws=[commutative("mix")])
    assert v.proved and v.bound == 16
    assert semantic_consistency_violations(swapped, [commutative("mix")]) == []


def test_without_the_law_a_distinguishing_model_is_replayed(swapped) -> None:
    v = find_counterexample(swapped, 16)
    assert isinstance(v, Counterexample) and v.stage == "instantiation"
    e, g = v.G.node_label("e")["col"], v.G.node_label("g")["col"]
    assert v.algebra.apply("mix", (e, g)) != v.algebra.apply("mix", (g, e))
    assert len(semantic_consistency_violations(swapped)) == 2


def test_terms_equal_both_ways() -> None:
    a, b = parse_term("mix(e.col, g.col)"), parse_term("mix(g.col, e.col)")
    assert terms_equal(a, b, SIG, COL).kind == "distinguished"
    assert terms_equal(a, b, SIG, COL, laws=[commutative("mix")]).proved


def test_map_facts_make_node_terms_equal() -> None:
    # e and its 0-neighbour are in one face: their colours are equal in every map
    a, b = parse_term("e.col"), parse_term("e.α0.col")
    assert terms_equal(a, b, SIG, COL).proved
    c = parse_term("e.α2.col")
    assert terms_equal(a, c, SIG, COL).kind == "distinguished"


def test_associativity_and_equations() -> None:
    a = parse_term("mix(mix(a.col, b.col), c.col)")
    b = parse_term("mix(a.col, mix(b.col, c.col))")
    assert terms_equal(a, b, SIG, COL).kind == "distinguished"
    assert terms_equal(a, b, SIG, COL, laws=[associative("mix")]).proved
    idem = equation("mix(x, x) = x", {"x": "color"})
    assert terms_equal(
        parse_term("mix(a.col, a.col)"), parse_term("a.col"), SIG, COL, laws=[idem]
    ).proved


def test_arithmetic_with_sympy() -> None:
    embs = ["m: <1 2> -> real"]
    a, b = parse_term("a.m + b.m * 2"), parse_term("b.m + a.m + b.m")
    assert terms_equal(a, b, SIG, embs).kind == "distinguished"
    r = terms_equal(a, b, SIG, embs, laws=[arithmetic("real")])
    assert r.proved and r.method == "sympy"

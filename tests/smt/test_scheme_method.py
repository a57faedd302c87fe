"""``method`` is never ignored (issue 15 item 5): a scheme's embedding check is bounded
only, so ``method="unbounded"`` is refused; unknown methods are refused everywhere."""

from __future__ import annotations

import pytest

from gmaprewrite.errors import SolverError
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import Proved, find_counterexample
from gmaprewrite.smt.schemes import scheme_counterexample

LIB = load_library()


def test_unbounded_is_refused_for_a_schemes_embeddings() -> None:
    with pytest.raises(SolverError, match="bounded only"):
        find_counterexample(LIB["red_face"], 8, method="unbounded")
    with pytest.raises(SolverError, match="bounded only"):
        scheme_counterexample(LIB["red_face"], 8, method="unbounded")


def test_bounded_and_auto_are_the_bounded_search_for_schemes() -> None:
    for method in ("auto", "bounded"):
        v = find_counterexample(LIB["red_face"], 8, method=method)
        assert isinstance(v, Proved) and v.method.startswith("bounded") and v.bound == 8


def test_the_topology_of_a_scheme_keeps_its_unbounded_attempt() -> None:
    v = find_counterexample(LIB["remove_edge"], 8, check="topology", method="unbounded")
    assert isinstance(v, Proved) and v.bound is None


@pytest.mark.parametrize("check", ["topology", "embedding"])
def test_an_unknown_method_is_refused(check) -> None:
    with pytest.raises(SolverError, match="unknown method"):
        find_counterexample(LIB["red_face"], 8, check=check, method="quantified")

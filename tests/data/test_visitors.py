"""One term traversal: every evaluator of terms is a ``TermVisitor`` that covers its cases.

The term constructors register their visitor case (``Term.case``); each visitor has one
``visit_<case>`` method per constructor it handles (all of them, or the ones of its
``cases`` plus ``visit_other``).  The first test walks every module of the package and
fails on a visitor that lacks a case — which is what adding a constructor without
teaching every backend does.
"""

from __future__ import annotations

import importlib
import pkgutil
from typing import Any

import pytest

import gmaprewrite
from gmaprewrite.data.terms import (
    DATA_CASES,
    App,
    Const,
    Term,
    TermVisitor,
    Var,
    term_constructors,
)
from gmaprewrite.errors import TermError
from gmaprewrite.orbitrules.terms import Gather
from gmaprewrite.schemes.terms import MAP_CASES, Collect, LabelOf, Neighbour, NodeVar, Param


def _import_everything() -> None:
    for m in pkgutil.walk_packages(gmaprewrite.__path__, "gmaprewrite."):
        if not m.name.endswith("__main__"):
            importlib.import_module(m.name)


def _visitors() -> list[type[TermVisitor]]:
    out: list[type[TermVisitor]] = []
    todo = list(TermVisitor.__subclasses__())
    while todo:
        c = todo.pop()
        if c.__module__.startswith("gmaprewrite.") and c not in out:
            out.append(c)
        todo += c.__subclasses__()
    return out


def test_every_visitor_of_the_package_covers_every_case_it_must() -> None:
    _import_everything()
    found = {
        f"{v.__module__}.{v.__qualname__}": v.missing_cases()
        for v in _visitors()
        if not v.__dict__.get("abstract", False)
    }
    # the traversals are there (the test is not vacuous) …
    for name in (
        "gmaprewrite.data.terms.SortOf",
        "gmaprewrite.data.algebra._Evaluate",
        "gmaprewrite.schemes.terms.LiteralEvaluation",
        "gmaprewrite.schemes.terms.TermChecker",
        "gmaprewrite.orbitrules.terms.ExpressionChecker",
        "gmaprewrite.orbitrules.terms.ExpressionEvaluation",
        "gmaprewrite.smt.semantic._Arithmetic",
        "gmaprewrite.engine.terms._ObjectCompiler",
        "gmaprewrite.engine.terms._RawCompiler",
        "gmaprewrite.engine.terms._VectorCompiler",
        "gmaprewrite.orbitrules.vector._Vectorise",
        "gmaprewrite.smt.terms._Encode",
        "gmaprewrite.engine.fast._Inline",
    ):
        assert name in found
    # … and none lacks a case
    assert {k: v for k, v in found.items() if v} == {}


def test_the_constructors_are_registered_by_case() -> None:
    _import_everything()
    cons = term_constructors()
    want = {
        "var": Var,
        "const": Const,
        "app": App,
        "node_var": NodeVar,
        "neighbour": Neighbour,
        "label_of": LabelOf,
        "collect": Collect,
        "param": Param,
        "gather": Gather,
    }
    for case, cls in want.items():
        assert cons[case] is cls  # the slots dataclass, the class users construct
    assert set(cons) == set(want), "a new constructor: add it here and to every visitor"
    assert {"var", "const", "app"} == DATA_CASES
    assert DATA_CASES | {"node_var", "neighbour", "label_of", "collect", "param"} == MAP_CASES


class _Partial(TermVisitor):
    """Handles every constructor but Collect (as a backend that forgot one would)."""

    def visit_var(self, t: Any) -> str:
        return "var"

    visit_const = visit_app = visit_node_var = visit_neighbour = visit_var
    visit_label_of = visit_param = visit_gather = visit_var


def test_a_visitor_missing_a_case_is_detected() -> None:
    _import_everything()
    assert _Partial.missing_cases() == ["visit_collect"]
    c = Collect("pos", (0, 1), NodeVar("a"))
    with pytest.raises(
        TermError,
        match=r"_Partial has no case for Collect terms .*: define _Partial\.visit_collect",
    ):
        _Partial().visit(c)
    assert _Partial().visit(NodeVar("a")) == "var"


def test_a_partial_visitor_sends_the_other_cases_to_visit_other() -> None:
    class Data(TermVisitor):
        cases = DATA_CASES

        def visit_var(self, t: Any) -> str:
            return "data"

        visit_const = visit_app = visit_var

        def visit_other(self, t: Any) -> str:
            return "other"

    assert Data.missing_cases() == []
    assert Data().visit(Const(1, "real")) == "data"
    assert Data().visit(NodeVar("a")) == "other"

    class NoOther(TermVisitor):
        cases = DATA_CASES

        def visit_var(self, t: Any) -> str:
            return "data"

        visit_const = visit_app = visit_var

    assert NoOther.missing_cases() == ["visit_other"]


def test_two_constructors_cannot_share_a_case() -> None:
    with pytest.raises(TermError, match="both take the visitor case 'app'"):

        class Clash(Term):
            case = "app"

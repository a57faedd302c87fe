"""One term traversal: every evaluator of terms is a ``TermVisitor`` that covers its cases.

The term constructors register their visitor case (``Term.case``); each visitor has one
``visit_<case>`` method per constructor it handles (all of them, or the ones of its
``cases`` plus ``visit_other``).  The first test walks every module of the package and
fails on a visitor that lacks a case — which is what adding a constructor without
teaching every backend does.
"""

from __future__ import annotations

import importlib
import json
import pkgutil
import subprocess
import sys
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
from gmaprewrite.orbitrules.terms import EXPRESSION_CASES, Gather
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
        "gmaprewrite.schemes.independence._Footprint",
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
    assert MAP_CASES | {"gather"} == EXPRESSION_CASES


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


_NEW_CONSTRUCTOR = r"""
import dataclasses, importlib, json, pkgutil
from typing import ClassVar
from gmaprewrite.data.terms import Term, TermVisitor

@dataclasses.dataclass(frozen=True, slots=True)
class Degree(Term):        # a new node-term constructor, as if written in schemes/terms.py
    node: Term
    case: ClassVar[str] = "degree"
    def _format(self, style): return f"deg({self.node._format(style)})"

Degree.__module__ = "gmaprewrite.schemes.terms"
import gmaprewrite
for m in pkgutil.walk_packages(gmaprewrite.__path__, "gmaprewrite."):
    if not m.name.endswith("__main__"):
        importlib.import_module(m.name)
todo, out = list(TermVisitor.__subclasses__()), {}
while todo:
    c = todo.pop()
    todo += c.__subclasses__()
    if c.__module__.startswith("gmaprewrite.") and not c.__dict__.get("abstract", False):
        if "visit_degree" in c.missing_cases():
            out[c.__module__ + "." + c.__qualname__] = True
print(json.dumps(sorted(out)))
"""


def test_a_new_constructor_is_reported_in_every_backend() -> None:
    """A constructor added to the node terms (a fresh interpreter: the registry is
    global) is missing from every evaluator of Ω_Map terms, and the coverage test above
    would name each of them."""
    out = subprocess.run(
        [sys.executable, "-c", _NEW_CONSTRUCTOR], capture_output=True, text=True, check=True
    ).stdout
    missing = set(json.loads(out))
    assert missing >= {
        "gmaprewrite.schemes.terms.LiteralEvaluation",
        "gmaprewrite.schemes.terms.TermChecker",
        "gmaprewrite.engine.terms._ObjectCompiler",
        "gmaprewrite.engine.terms._RawCompiler",
        "gmaprewrite.engine.terms._VectorCompiler",
        "gmaprewrite.engine.fast._Inline",
        "gmaprewrite.orbitrules.terms.ExpressionEvaluation",
        "gmaprewrite.orbitrules.terms.ExpressionChecker",
        "gmaprewrite.orbitrules.vector._Vectorise",
        "gmaprewrite.smt.terms._Sorts",
        "gmaprewrite.smt.terms._Encode",
        "gmaprewrite.smt.semantic._Arithmetic",
        "gmaprewrite.schemes.independence._Footprint",
    }
    # the data-level visitors send it to their visit_other (not a data term)
    assert not any(m.startswith("gmaprewrite.data.") for m in missing)

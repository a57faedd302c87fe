"""Non-finite values are never written (issue 20 item 4): an application whose result
has NaN or ±inf in an exact sort fails before any write, naming the rule, the node and
the term, on every application path; ``limits(allow_nonfinite=True)`` lets them in."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from gmaprewrite.data.paper import Point, Vector, paper_algebra
from gmaprewrite.engine import Engine
from gmaprewrite.errors import EvaluationError, FileFormatError
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.limits import limits
from gmaprewrite.orbitrules import engine as orbit_engine
from gmaprewrite.orbitrules.library import load_orbit_library
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.rulefile import load_rules

HUGE = Vector(1e308, 0.0)


@pytest.mark.parametrize("fast", [True, False], ids=["generated", "generic"])
def test_engine_refuses_an_overflowing_translation(fast):
    M = grid_quads(2, 1)
    eng = Engine(M, fast=fast)
    move = load_library()["translate_vertex"]
    eng.apply(move, [0], {"v": HUGE})  # 1e308 + x: still finite
    before = M.copy()
    with pytest.raises(EvaluationError) as info:
        eng.apply(move, [0], {"v": HUGE})  # 2e308: inf
    msg = str(info.value)
    assert "'translate_vertex'" in msg and "node a" in msg and "a.pos + $v" in msg
    assert "not finite" in msg
    assert before == M and M.validate() == []


def test_engine_allows_nonfinite_when_asked():
    M = grid_quads(2, 1)
    move = load_library()["translate_vertex"]
    with limits(allow_nonfinite=True):
        Engine(M).apply(move, [0], {"v": Vector(math.inf, 0.0)})
        assert M.validate() == []
    assert math.isinf(M.label(0, "pos").x)
    assert [v.condition for v in M.validate()][:1] == ["value sort"]


def test_a_user_function_returning_nan_is_refused_on_both_paths():
    alg = paper_algebra(
        symbols=["spoil : point2D → point2D"],
        functions={"spoil": lambda p: Point(math.nan, 0.0)},
    )
    text = (
        "rule spoiled\n  dimension 2\n  embedding pos: <1 2> -> point2D\n"
        "  L:\n    a [pos = a.pos]\n  R:\n    a [pos = spoil(a.pos)]\nend\n"
    )
    scheme = load_rules(text, algebra=alg)["spoiled"]
    for fast in (True, False):
        M = grid_quads(2, 1)
        before = M.copy()
        with pytest.raises(EvaluationError, match="spoil"):
            Engine(M, fast=fast).apply(scheme, [0])
        assert before == M
    from gmaprewrite.checks import apply_checked
    from gmaprewrite.cli import literal_map

    G = literal_map(grid_quads(2, 1))
    with pytest.raises(EvaluationError, match=r"rule 'spoiled', R, node a, pos = spoil\(a.pos\)"):
        apply_checked(scheme, G, {"a": 0})


_GROW = """rule grow
  dimension 2
  embedding pos: <1 2> -> point2D
  param v: vector2D
  orbit <1 2>
  L:
    n0 <1 2>
  R:
    n0 <1 2> [pos = n0.pos + $v * 1e308]
end
"""


@pytest.mark.parametrize("vectorise", [True, False], ids=["numpy", "per-class"])
def test_orbit_rules_refuse_an_overflow_everywhere(vectorise):
    from gmaprewrite.orbitrules.text import load_orules

    grow = load_orules(_GROW)["grow"]
    M = grid_quads(12, 12)
    before = M.copy()
    with pytest.raises(EvaluationError) as info:
        orbit_engine.apply_everywhere(grow, M, params={"v": Vector(10.0, 0.0)}, vectorise=vectorise)
    msg = str(info.value)
    assert "'grow'" in msg and "node n0" in msg and "n0.pos + $v * 1e+308" in msg
    assert "finite" in msg
    assert before == M and M.validate() == []


def test_orbit_rule_plan_path_refuses_an_overflow():
    from gmaprewrite.orbitrules.text import load_orules

    grow = load_orules(_GROW)["grow"]
    M = grid_quads(1, 1)
    before = M.copy()
    with pytest.raises(EvaluationError, match=r"'grow'.*node n0.*finite"):
        orbit_engine.apply(grow, M, 0, params={"v": Vector(10.0, 0.0)})
    assert before == M


def test_a_nonfinite_parameter_is_refused():
    cone = load_orbit_library()["cone_face"]
    M = grid_quads(1, 1)
    before = M.copy()
    with pytest.raises(EvaluationError, match=r"'cone_face'.*node n2.*Vector\(inf, 0.0\)"):
        orbit_engine.apply(cone, M, 0, params={"v": Vector(math.inf, 0.0)})
    assert before == M


def test_rule_constant_1e999_is_refused_at_its_place():
    text = (
        "rule r\n  dimension 2\n  embedding pos: <1 2> -> point2D\n  param v: vector2D\n"
        "  L:\n    a [pos = a.pos]\n  R:\n    a [pos = a.pos + $v * 1e999]\nend\n"
    )
    with pytest.raises(FileFormatError) as info:
        load_rules(text, source="inf.rules")
    assert (info.value.line, info.value.column) == (8, 27)
    assert "not a finite float" in info.value.message
    with limits(allow_nonfinite=True):
        assert "r" in load_rules(text)


def test_cli_apply_overflow_is_refused_and_writes_nothing(tmp_path):
    """Issue 20.4 as reported: the CLI wrote ``inf nan 0.0`` into the OFF and exited 0."""
    (tmp_path / "big.rules").write_text(
        "rule grow\n  dimension 2\n  embedding pos: <1 2> -> point2D\n  param v: vector2D\n"
        "  L:\n    a [pos = a.pos]\n  R:\n    a [pos = a.pos + $v * 1e308]\nend\n",
        encoding="utf-8",
    )
    argv = [
        *("apply", "big.rules", "grow", "example:two_faces"),
        *("--at", "a", "--param", "v=10,0", "-o", "o.off"),
    ]
    out = subprocess.run(
        [sys.executable, "-m", "gmaprewrite", *argv],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode in (1, 2), out.stderr  # refused: "cannot be applied" (exit 1)
    assert "grow" in out.stderr and "a.pos + $v * 1e+308" in out.stderr, out.stderr
    assert "Vector(inf, 0.0)" in out.stderr
    assert "internal error" not in out.stderr
    assert not (tmp_path / "o.off").exists()

"""The front door (``import gmaprewrite as gr``): every verb on both kinds of rules,
against the layers' own functions (the reference)."""

from __future__ import annotations

import subprocess
import sys

import pytest

import gmaprewrite as gr
from gmaprewrite.data import Vector
from gmaprewrite.errors import GmapRewriteError, MatchError, NotAGMapError, UnsafeRuleError
from gmaprewrite.gmap.build import grid_quads

PAPER = gr.load_rules("paper")
ORBIT = gr.load_rules("modeller2d")
SCHEME_CASES = [
    ("red_face", "h", {}),
    ("translate_vertex", "e", {"v": Vector(1, 0)}),
    ("remove_edge", "c", {}),
]
ORBIT_CASES = [
    ("triangulate", "a", {}),
    ("insert_vertex", "c", {}),
    ("cone_face", "a", {"v": Vector(0, 1)}),
    ("catmull_clark", "a", {}),
]


def _same(A, B) -> bool:
    return A.is_isomorphic(B)


def test_import_is_light():
    code = "import gmaprewrite, sys; print(sorted(k for k in ('numpy', 'sympy', 'matplotlib', 'z3') if k in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_introspection_is_light():
    # hasattr(gr, "draw") used to import matplotlib (the draw package imported every
    # picture module); the names stay lazy for hasattr, dir, help and the package itself
    code = (
        "import sys, contextlib, io, inspect\n"
        "import gmaprewrite as gr\n"
        "assert hasattr(gr, 'draw') and callable(gr.draw) and 'draw' in dir(gr)\n"
        "import gmaprewrite.draw as d\n"
        "assert 'save' in dir(d) and d is gr.draw\n"
        "with contextlib.redirect_stdout(io.StringIO()): help(gr)\n"
        "inspect.getmembers(gr)\n"
        "print(sorted(k for k in ('sympy', 'matplotlib', 'z3') if k in sys.modules))\n"
        "gr.draw(gr.example('two_faces'))\n"  # the first picture loads matplotlib
        "print('matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["[]", "True"], out.stdout


def test_help_is_light():
    code = (
        "import sys; from gmaprewrite.cli import main\n"
        "import contextlib, io\n"
        "with contextlib.redirect_stdout(io.StringIO()): main(['--help'])\n"
        "print(sorted(k for k in ('sympy', 'matplotlib', 'z3') if k in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_verb_is_exported():
    for name in [
        "read",
        "write",
        "load_rules",
        "apply",
        "apply_batch",
        "apply_everywhere",
        "check",
        "verify",
        "find_counterexample",
        "find_overlap",
        "draw",
        "example",
        "Application",
    ]:
        assert callable(getattr(gr, name)), name
    assert "apply" in dir(gr)
    with pytest.raises(AttributeError):
        gr.no_such_verb  # noqa: B018


@pytest.mark.parametrize(("name", "at", "params"), SCHEME_CASES)
def test_apply_scheme_fast_equals_literal(name, at, params):
    M = gr.example("two_faces")
    before = M.copy()
    lit = gr.apply(PAPER[name], M, at, params, literal=True)
    assert before == M  # literal: the map given is not changed
    app = gr.apply(PAPER[name], M, at, params)
    assert app.result is M and app.applied == 1
    assert _same(M, lit.result)
    assert len(app.created) == len(lit.created) and len(app.deleted) == len(lit.deleted)
    app.undo()
    assert before == M
    with pytest.raises(GmapRewriteError, match="cannot be undone"):
        app.undo()


@pytest.mark.parametrize(("name", "at", "params"), ORBIT_CASES)
def test_apply_orbit_rule_fast_equals_literal(name, at, params):
    M = gr.example("two_faces")
    before = M.copy()
    lit = gr.apply(ORBIT[name], M, at, params, literal=True)
    assert before == M
    app = gr.apply(ORBIT[name], M, at, params)
    assert _same(M, lit.result)
    assert len(app.created) == len(lit.created) and len(app.deleted) == len(lit.deleted)
    app.undo()
    assert before == M and M.is_valid()
    M.validate()
    gr.apply(ORBIT[name], M, at, params)  # the map works after an undo
    assert _same(M, lit.result)


def test_where_spellings_agree():
    from gmaprewrite.api import hooks_at

    rule = PAPER["translate_vertex"]
    results = []
    for at in ("e", ["e"], {"a": "e"}, 4):
        M = gr.example("two_faces")
        assert M.dart("e") == 4
        gr.apply(rule, M, at, {"v": Vector(1, 0)})
        results.append(M)
    assert all(r == results[0] for r in results)
    M = gr.example("two_faces")
    two = PAPER["face_stretch"]
    assert hooks_at(two, M, ["g", "m"]) == hooks_at(two, M, {"q": "m", "o": 6})


def test_no_match_is_a_match_error_for_both_kinds():
    M = gr.example("two_faces")
    with pytest.raises(MatchError):
        gr.apply(PAPER["red_face"], M, "zz")
    with pytest.raises(MatchError):
        gr.apply(ORBIT["triangulate"], M, 999)
    with pytest.raises(MatchError, match="2 darts given"):
        gr.apply(ORBIT["triangulate"], M, ["a", "b"])


def test_check_flag_refuses_unsafe_rules_of_both_kinds():
    M = gr.example("two_faces")
    before = M.copy()
    bad = PAPER["remove_edge_inconsistent"]
    with pytest.raises(GmapRewriteError):
        gr.apply(bad, M, "c")
    assert before == M
    from gmaprewrite.orbitrules import load_orules

    rule = load_orules(
        "dimension 2\nembedding pos: <1 2> -> point2D\n"
        "rule r\n orbit <0 2>\n L:\n  n0 <0 2>\n R:\n  n0 <_ 2> [pos = n0.pos]\n  n1 <1 2>\n"
        "  n0 -0- n1\nend"
    )["r"]
    assert not gr.check(rule).safe
    P = grid_quads(2, 2)
    saved = P.copy()
    with pytest.raises(UnsafeRuleError, match="applied unchecked"):
        gr.apply(rule, P, 2)
    assert saved == P
    with pytest.raises((NotAGMapError, GmapRewriteError)):
        gr.apply(rule, P, 2, check=False)  # applied, the result validated, refused
    assert saved == P


def test_apply_batch_both_kinds():
    M = grid_quads(3, 2)
    faces = M.representatives("<0 1>")
    app = gr.apply_batch(ORBIT["triangulate"], M, faces)
    assert app.applied == 6 and M.is_valid()
    ref = grid_quads(3, 2)
    for f in faces.tolist():
        gr.apply(ORBIT["triangulate"], ref, f)
    assert _same(M, ref)
    app.undo()
    assert grid_quads(3, 2) == M

    N = grid_quads(2, 1)
    vertices = N.representatives("<1 2>")
    app = gr.apply_batch(PAPER["translate_vertex"], N, vertices, {"v": Vector(0, 1)})
    assert app.applied == 6 and not app.skipped
    assert {N.label(d, "pos").y for d in N.darts().tolist()} == {1.0, 2.0}
    app.undo()
    assert grid_quads(2, 1) == N


def test_apply_everywhere_both_kinds():
    M = grid_quads(2, 2)
    app = gr.apply_everywhere(ORBIT["triangulate"], M)
    assert app.applied == 4 and M.cell_counts() == (13, 28, 16)
    N = grid_quads(2, 1)
    app = gr.apply_everywhere(PAPER["translate_vertex"], N, {"v": Vector(1, 1)}, orbit="<1 2>")
    assert app.applied == 6
    with pytest.raises(GmapRewriteError, match="orbit= is for rule schemes"):
        gr.apply_everywhere(ORBIT["triangulate"], M, orbit="<0 1>")


def test_check_both_kinds_and_mixed():
    rep = gr.check({"red_face": PAPER["red_face"], "triangulate": ORBIT["triangulate"]})
    assert [r.name for r in rep] == ["red_face", "triangulate"]
    assert rep.safe
    assert not gr.check(PAPER["remove_edge_inconsistent"]).safe
    app = gr.apply(ORBIT["triangulate"], gr.example("two_faces"), "a")
    assert app.report.safe and app.report.name == "triangulate"


def test_verify_both_kinds():
    assert gr.verify(PAPER["red_face"], 6, timeout=30).kind == "proved"
    v = gr.verify(PAPER["remove_edge_inconsistent"], 8, timeout=30)
    assert v.kind == "counterexample" and not v
    assert gr.verify(ORBIT["triangulate"], 8, timeout=30, max_orbit=3).kind == "proved"
    assert gr.find_counterexample(ORBIT["triangulate"], 8, timeout=30, max_orbit=3)


def test_find_overlap_both_kinds():
    assert gr.find_overlap(PAPER["translate_vertex"], 8, timeout=30).kind == "proved"
    with pytest.raises(GmapRewriteError, match="orbit rule"):
        gr.find_overlap(ORBIT["triangulate"])


def test_draw_both_kinds(tmp_path):
    M = gr.example("two_faces")
    assert gr.draw(PAPER["red_face"], tmp_path / "r.svg").exists()
    assert gr.draw(ORBIT["triangulate"], tmp_path / "t.png", on=M, at="a").exists()
    app = gr.apply(ORBIT["triangulate"], M, "a")
    assert gr.draw(app, tmp_path / "a.svg").read_text().lstrip().startswith("<?xml")
    assert gr.draw.save is not None  # the package stays a package


def test_every_draw_module_is_an_attribute_in_a_fresh_interpreter(tmp_path):
    # the package's names are lazy; its modules must be attributes too, loaded or not
    # (cli uses draw._common and draw.display: `gmaprewrite draw` failed with exit 3)
    code = (
        "import pkgutil, gmaprewrite as gr\n"
        "from gmaprewrite.cli import main\n"
        "print(main(['draw', 'example:two_faces', '-o', 'x.svg', '--size', '3']))\n"
        "for info in pkgutil.iter_modules(gr.draw.__path__):\n"
        "    assert getattr(gr.draw, info.name).__name__ == 'gmaprewrite.draw.' + info.name"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[-1] == "0", out.stdout + out.stderr
    assert (tmp_path / "x.svg").read_text().lstrip().startswith("<?xml")


def test_read_write_round_trip(tmp_path):
    M = gr.example("two_faces")
    for ext in (".gmap", ".off", ".obj", ".jba"):
        p = gr.write(M, tmp_path / f"m{ext}")
        back = gr.read(p)
        assert back.cell_counts() == M.cell_counts(), ext
    with pytest.raises(GmapRewriteError, match="empty"):
        gr.write(M, "")


def test_reprs_round_trip():
    from gmaprewrite.orbitrules import load_orules  # noqa: F401  (used by eval)
    from gmaprewrite.schemes.rulefile import load_rules  # noqa: F401

    for rule in (*PAPER.values(), *ORBIT.values()):
        assert eval(repr(rule)) == rule

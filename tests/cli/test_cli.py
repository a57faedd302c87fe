"""Every subcommand, its bad-input paths and its exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from gmaprewrite import cli
from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_VIOLATION, parse_param
from gmaprewrite.data import BLUE, Color, Point, Vector

PNG = b"\x89PNG\r\n\x1a\n"
SAFE_RULES = """\
dimension 2
embedding col: <0 1> -> color

rule paint
  doc "Colour the face of a in blue."
  L:
    a [col = a.col]
  R:
    a [col = blue]
end
"""


# -- help -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["", "tour", "check", "apply", "verify", "draw", "info"])
def test_help_everywhere_with_examples(run, command):
    argv = [command, "--help"] if command else ["--help"]
    code, out, _ = run(*argv)
    assert code == EXIT_OK
    assert "examples:" in out and "exit codes" in out


def test_usage_errors_exit_2(run):
    assert run()[0] == EXIT_BAD_INPUT
    assert run("frobnicate")[0] == EXIT_BAD_INPUT
    code, _, err = run("verify", "paper.rules")  # --max-darts is required
    assert code == EXIT_BAD_INPUT and "--max-darts" in err


def test_python_dash_m_runs_the_command_line():
    p = subprocess.run(
        [sys.executable, "-m", "gmaprewrite", "--version"], capture_output=True, text=True
    )
    assert p.returncode == 0 and p.stdout.startswith("gmaprewrite ")


# -- check ------------------------------------------------------------------------------------------
def test_check_library_file_text_and_json(run):
    code, out, _ = run("check", "paper.rules")
    assert code == EXIT_VIOLATION  # remove_edge_inconsistent is unsafe (Fig 35)
    assert "remove_edge_inconsistent: UNSAFE" in out and "translate_vertex: safe" in out
    code, out, _ = run("check", "paper.rules", "--json")
    data = json.loads(out)
    names = [r["name"] for r in data["rules"]]
    assert code == EXIT_VIOLATION and "face_stretch" in names


def test_check_a_safe_file_and_one_rule(run, tmp_path):
    f = tmp_path / "safe.rules"
    f.write_text(SAFE_RULES)
    code, out, _ = run("check", f)
    assert code == EXIT_OK and "paint" in out
    code, out, _ = run("check", "paper.rules", "--rule", "red_face")
    assert code == EXIT_OK and "red_face" in out and "face_stretch" not in out


def test_check_bad_inputs_name_file_line_column(run, tmp_path):
    bad = tmp_path / "bad.rules"
    bad.write_text("rule x\n  L:\n    a -7 b\nend\n")
    code, out, err = run("check", bad)
    assert code == EXIT_BAD_INPUT and f"{bad}:3:5:" in err and out == ""
    code, _, err = run("check", "missing.rules")
    assert code == EXIT_BAD_INPUT and "missing.rules" in err
    code, _, err = run("check", "paper.rules", "--rule", "red_fac")
    assert code == EXIT_BAD_INPUT and "did you mean red_face" in err


def test_check_a_safe_rule_exits_0(run):
    code, out, _ = run("check", "paper.rules", "--rule", "red_face")
    assert code == EXIT_OK and "red_face" in out


# -- apply ------------------------------------------------------------------------------------------
def test_apply_translation_and_info_on_the_result(run, tmp_path):
    code, out, _ = run(
        "apply",
        "paper.rules",
        "translate_vertex",
        "example:two_faces",
        "--at",
        "e",
        "--param",
        "v=1,0",
        "-o",
        "moved.gmap",
    )
    assert code == EXIT_OK and "4 darts relabelled" in out
    assert (tmp_path / "moved.gmap").exists()
    code, out, _ = run("info", "moved.gmap")
    assert code == EXIT_OK and "5 vertices, 6 edges, 2 faces" in out
    from gmaprewrite.gmap import io as gio

    M = gio.read(tmp_path / "moved.gmap")
    assert M.label(M.dart("c"), "pos") == Point(1, 1)  # B (0, 1) + (1, 0)


def test_apply_with_named_hooks_pictures_and_mesh_output(run, tmp_path):
    code, _out, _ = run(
        "apply",
        "paper.rules",
        "face_stretch",
        "example:two_faces",
        "--at",
        "o=g",
        "--at",
        "q=m",
        "--param",
        "v=1/2,0",
        "-o",
        "stretched.off",
    )
    assert code == EXIT_OK and (tmp_path / "stretched.off").exists()
    code, _, _ = run(
        "apply",
        "paper.rules",
        "remove_edge",
        "example:two_faces",
        "--at",
        "c",
        "-o",
        "squares.png",
        "--squares",
    )
    assert code == EXIT_OK and (tmp_path / "squares.png").read_bytes().startswith(PNG)
    code, _, _ = run(
        "apply", "paper.rules", "remove_edge", "example:two_faces", "--at", "c", "-o", "h.svg"
    )
    assert code == EXIT_OK and (tmp_path / "h.svg").read_text().lstrip().startswith("<?xml")


def test_apply_refused_where_the_paper_refuses(run):
    code, _out, err = run(
        "apply", "paper.rules", "remove_edge_same_color", "example:two_faces", "--at", "c"
    )
    assert code == EXIT_VIOLATION and "cannot be applied" in err and "Def 12" in err
    code, _, err = run(
        "apply",
        "paper.rules",
        "face_stretch",
        "example:two_faces",
        "--at",
        "o=a",
        "--at",
        "q=d",
        "--param",
        "v=1,0",
    )
    assert code == EXIT_VIOLATION


@pytest.mark.parametrize(
    "argv, message",
    [
        (["translate_vertex", "example:two_faces", "--at", "e"], "needs v: vector2D"),
        (
            ["translate_vertex", "example:two_faces", "--at", "zz", "--param", "v=1,0"],
            "no dart 'zz'",
        ),
        (
            ["translate_vertex", "example:two_faces", "--at", "e", "--param", "v=1"],
            "not a vector2D",
        ),
        (
            ["translate_vertex", "example:two_faces", "--at", "e", "--param", "w=1,0"],
            "no parameter 'w'",
        ),
        (["translate_vertex", "example:two_faces", "--at", "e", "--param", "v"], "NAME=VALUE"),
        (["translat", "example:two_faces", "--at", "e"], "did you mean translate_vertex"),
        (["red_face", "example:nothing", "--at", "e"], "no built-in object"),
        (["red_face", "nothing.off", "--at", "e"], "nothing.off: no such file"),
        (["red_face", "example:two_faces"], "--at DART"),
        (
            ["face_stretch", "example:two_faces", "--at", "g", "--param", "v=1,0"],
            "one dart per hook",
        ),
        (["red_face", "example:two_faces", "--at", "h", "-o", "out"], "no extension; accepted"),
        (
            ["red_face", "example:two_faces", "--at", "h", "-o", "x.weird"],
            "unknown output format '.weird'; accepted: .gmap .off .obj .jba (objects), "
            ".svg .png .pdf (pictures)",
        ),
        (
            [
                "translate_vertex",
                "example:two_faces",
                "--at",
                "e",
                "--param",
                "v=1,0",
                "--param",
                "v=2,0",
            ],
            "--param v is given twice",
        ),
    ],
)
def test_apply_bad_input(run, argv, message):
    code, out, err = run("apply", "paper.rules", *argv)
    assert code == EXIT_BAD_INPUT, err
    assert message in err
    assert "applied" not in out  # refused before any work


def test_apply_mesh_formats_are_listed_when_meshio_is_there(run):
    pytest.importorskip("meshio")
    code, _, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "h", "-o", "x.weird"
    )
    assert code == EXIT_BAD_INPUT and ".vtu" in err and "(meshes, via meshio)" in err
    assert "meshio cannot write" not in err  # not meshio's own error


def test_apply_on_a_file_with_a_syntax_error(run, tmp_path):
    f = tmp_path / "m.gmap"
    f.write_text("gmap 1\ndarts 2\n0 1 0\n1 0 7\n")
    code, _, err = run("apply", "paper.rules", "red_face", f, "--at", "0")
    assert code == EXIT_BAD_INPUT and "m.gmap:4:5" in err


def test_parse_param_by_sort():
    assert parse_param("1,0", "vector2D") == Vector(1, 0)
    assert parse_param("(1/2, 3)", "point2D") == Point(Vector(1, 0).x / 2, 3)
    assert parse_param("1,2,3", "point3D") == Point(1, 2, 3)
    assert parse_param("blue", "color") == BLUE
    assert parse_param("#ff0000", "color") == Color(1, 0, 0)
    assert parse_param("0,1/2,1", "color") == Color(0, 0.5, 1)
    assert parse_param("0.5", "real") == 0.5 and parse_param("3", "real") == 3
    with pytest.raises(ValueError):
        parse_param("x", "real")
    with pytest.raises(ValueError):
        parse_param("1,2,3", "vector2D")
    with pytest.raises(ValueError):
        parse_param("mauve", "color")


# -- draw ---------------------------------------------------------------------------------------------
def test_draw_objects_rules_and_quotients(run, tmp_path):
    assert run("draw", "example:two_faces", "-o", "two.svg")[0] == EXIT_OK
    assert (tmp_path / "two.svg").read_text().lstrip().startswith("<?xml")
    assert run("draw", "paper.rules", "remove_edge", "-o", "rule.png")[0] == EXIT_OK
    assert (tmp_path / "rule.png").read_bytes().startswith(PNG)
    assert run("draw", "example:four_faces", "--quotient", "col", "-o", "q.png")[0] == EXIT_OK
    assert run("draw", "example:two_faces", "--style", "graph", "--no-names", "-o", "g.png")[0] == 0
    f = tmp_path / "safe.rules"
    f.write_text(SAFE_RULES)
    assert run("draw", f, "-o", "one.png")[0] == EXIT_OK  # the file's only rule


def _png_width(path) -> int:
    import matplotlib.image

    return matplotlib.image.imread(path).shape[1]


def test_draw_and_apply_pictures_take_dpi_and_size(run, tmp_path):
    """--dpi sets pixels per inch, --size the width in inches (texts keep their size)."""
    assert run("draw", "example:two_faces", "-o", "a.png", "--dpi", "50")[0] == EXIT_OK
    assert run("draw", "example:two_faces", "-o", "b.png", "--dpi", "100")[0] == EXIT_OK
    assert run("draw", "example:two_faces", "-o", "c.png", "--dpi", "50", "--size", "9")[0] == 0
    a, b, c = (_png_width(tmp_path / f"{x}.png") for x in "abc")
    assert 1.8 < b / a < 2.2  # twice the pixels per inch
    assert c > 1.5 * a  # a wider picture
    argv = ["apply", "paper.rules", "red_face", "example:two_faces", "--at", "a"]
    assert run(*argv, "-o", "h.png", "--dpi", "40", "--size", "5")[0] == EXIT_OK
    assert 150 < _png_width(tmp_path / "h.png") <= 5 * 40 + 2
    code, _, err = run("draw", "example:two_faces", "-o", "x.png", "--dpi", "0")
    assert code == EXIT_BAD_INPUT and "positive" in err
    code, _, err = run("draw", "example:two_faces", "-o", "x.png", "--size", "-3")
    assert code == EXIT_BAD_INPUT and "positive" in err


def test_draw_bad_input(run):
    code, _, err = run("draw", "example:two_faces", "-o", "x.jpg")
    assert code == EXIT_BAD_INPUT and ".jpg" in err
    code, _, err = run("draw", "paper.rules", "-o", "x.png")
    assert code == EXIT_BAD_INPUT and "name one" in err
    code, _, err = run("draw", "example:two_faces", "red_face", "-o", "x.png")
    assert code == EXIT_BAD_INPUT
    code, _, err = run("draw", "example:two_faces", "--quotient", "mass", "-o", "x.png")
    assert code == EXIT_BAD_INPUT and "no such embedding" in err


# -- info ---------------------------------------------------------------------------------------------
def test_info_text_and_json(run, tmp_path):
    code, out, _ = run("info", "example:four_faces")
    assert code == EXIT_OK
    assert "30 darts" in out and "8 vertices, 11 edges, 4 faces" in out
    assert "Euler characteristic: 1" in out and "valid: yes" in out
    code, out, _ = run("info", "example:springs3d", "--json")
    data = json.loads(out)
    assert data["dimension"] == 3 and data["cells"]["volumes"] == 1 and data["valid"]
    assert {e["name"] for e in data["embeddings"]} >= {"pos", "m", "F", "k"}


def test_info_reports_an_invalid_map(run, tmp_path):
    f = tmp_path / "broken.gmap"
    f.write_text("gmap 2\ndarts 2\n0 1 0 0\n1 0 0 1\n")  # α1 of 1 points back to 0
    code, out, _ = run("info", f)
    assert code == EXIT_VIOLATION and "valid: no" in out and "Def 4" in out


def test_info_bad_files(run, tmp_path):
    f = tmp_path / "bad.off"
    f.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    code, _, err = run("info", f)
    assert code == EXIT_BAD_INPUT and "bad.off:5" in err
    code, _, err = run("info", tmp_path)
    assert code == EXIT_BAD_INPUT


def test_info_on_a_mesh_format_via_meshio(run, tmp_path):
    pytest.importorskip("meshio")
    from gmaprewrite.gmap.build import grid_quads
    from gmaprewrite.interop import write_mesh

    write_mesh(grid_quads(2, 2), tmp_path / "g.vtu")
    code, out, _ = run("info", "g.vtu")
    assert code == EXIT_OK and "9 vertices, 12 edges, 4 faces" in out
    (tmp_path / "bad.vtk").write_text(
        "# vtk DataFile Version 4.2\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\n"
        "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 7\nCELL_TYPES 1\n5\n"
    )
    code, _, err = run("info", "bad.vtk")  # a known format with bad content
    assert code == EXIT_BAD_INPUT and "unknown object format" not in err, err
    assert "uses vertex 7" in err and "cell 0 of the file" in err, err
    (tmp_path / "x.foo").write_text("x")
    code, _, err = run("info", "x.foo")
    assert code == EXIT_BAD_INPUT and "unknown object format '.foo'" in err, err


# -- verify ---------------------------------------------------------------------------------------------
def test_verify_proves_a_safe_rule(run):
    code, out, err = run("verify", "paper.rules", "red_face", "--max-darts", "8", "--timeout", "20")
    assert code == EXIT_OK, err
    assert out.startswith("red_face: Proved")


def test_verify_writes_a_replayed_counterexample(run, tmp_path):
    code, out, err = run(
        "verify",
        "paper.rules",
        "remove_edge_inconsistent",
        "--max-darts",
        "12",
        "--out",
        "cex",
        "--timeout",
        "20",
    )
    assert code == EXIT_VIOLATION, err
    assert "Counterexample" in out and "Def 11 propagation" in out
    files = sorted(p.name for p in (tmp_path / "cex").iterdir())
    assert "remove_edge_inconsistent-counterexample.gmap" in files
    png = tmp_path / "cex" / "remove_edge_inconsistent-counterexample-G.png"
    assert png.read_bytes().startswith(PNG)
    # the written map reads back as a G-map of the counterexample's size
    code, out, err = run(
        "info", str(tmp_path / "cex" / "remove_edge_inconsistent-counterexample.gmap")
    )
    assert code == EXIT_OK, err


def test_verify_with_a_dimension(run):
    code, out, err = run(
        "verify", "paper.rules", "red_face", "--max-darts", "6", "--dim", "2", "--timeout", "20"
    )
    assert code == EXIT_OK and "Proved" in out, err


def test_verify_bad_input(run):
    code, _, err = run("verify", "paper.rules", "nope", "--max-darts", "8")
    assert code == EXIT_BAD_INPUT and "no rule 'nope'" in err


def test_verify_refuses_a_dimension_other_than_the_schemes(run):
    # remove_edge is a scheme of dimension 2: "--dim 1" used to be dropped ("Proved")
    code, out, err = run("verify", "paper.rules", "remove_edge", "--max-darts", "8", "--dim", "1")
    assert code == EXIT_BAD_INPUT and "Proved" not in out
    assert "rule 'remove_edge' has dimension 2" in err and "use --dim 2 or omit --dim" in err
    # a whole file: every rule that does not fit is named, with the fix
    code, out, err = run("verify", "springs3d", "--max-darts", "8", "--dim", "2")
    assert code == EXIT_BAD_INPUT and out == ""
    assert "'stretch_spring_3d'" in err and "dimension 3" in err and "--dim 3" in err
    code, out, err = run("verify", "library", "--max-darts", "8", "--dim", "2")
    assert code == EXIT_BAD_INPUT and "omit --dim" in err


@pytest.mark.parametrize("bound", ["0", "-3"])
def test_verify_refuses_a_non_positive_bound(run, bound):
    code, out, err = run("verify", "paper.rules", "remove_edge", "--max-darts", bound)
    assert code == EXIT_BAD_INPUT and "Proved" not in out
    assert f"--max-darts {bound}" in err and "positive" in err


@pytest.mark.parametrize("seconds", ["0", "-1"])
def test_verify_refuses_a_non_positive_timeout(run, seconds):
    code, out, err = run(
        "verify", "paper.rules", "red_face", "--max-darts", "8", "--timeout", seconds
    )
    assert code == EXIT_BAD_INPUT and out == "" and "--timeout" in err and "positive" in err


def test_verify_below_the_darts_of_L_raises_the_bound_and_says_so(run):
    # flip_flap's L has 12 darts: at --max-darts 8 nothing would be checked
    code, out, err = run("verify", "paper.rules", "flip_flap", "--max-darts", "8")
    assert code == EXIT_OK, err
    assert "Proved up to 12 darts" in out or "Proved for maps of every size" in out
    assert "bound raised from 8 to 12 darts: L has 12 darts" in out
    assert "Proved up to 8 darts" not in out


def test_verify_counterexample_file_keeps_the_embeddings_and_the_clash(run, tmp_path):
    code, out, err = run(
        "verify", "paper.rules", "remove_edge_inconsistent", "--max-darts", "8", "--out", "cex"
    )
    assert code == EXIT_VIOLATION and "cannot be written" not in err
    path = tmp_path / "cex" / "remove_edge_inconsistent-counterexample.gmap"
    from gmaprewrite.gmap import io as gio

    M = gio.read(path)
    assert [e.name for e in M.embeddings] == ["col"]
    G = M.to_graph()
    cols = {d: lab["col"] for d, lab in G.node_items()}
    assert len(cols) == 8 and None not in cols.values()
    # Fig 35: the two faces beside the removed edge carry different colours, so the
    # merged face would have two — and the file says so, re-applied
    assert len(set(cols.values())) == 2
    code, out, err = run("info", str(path))
    assert code == EXIT_OK and "col: ⟨0 1⟩ → color (total, 2 distinct values" in out
    assert "embeddings: none" not in out
    code, _, err = run(
        "apply", "paper.rules", "remove_edge_inconsistent", str(path), "--at", "c", "--unchecked"
    )
    assert code == EXIT_VIOLATION and "Def 11 propagation / col" in err


def test_save_counterexample_says_which_values_cannot_be_written(tmp_path, capsys):
    import dataclasses

    from gmaprewrite.category import Labels
    from gmaprewrite.schemes.library import load_library
    from gmaprewrite.smt import find_counterexample

    v = find_counterexample(load_library()["remove_edge_inconsistent"], 8)

    class Opaque:  # a value with no text form
        pass

    odd = Opaque()
    G = v.G.with_node_labels({d: Labels(col=odd) for d in v.G.nodes})
    files = cli.save_counterexample(dataclasses.replace(v, G=G), tmp_path, "x")
    err = capsys.readouterr().err
    assert "the counterexample's col values cannot be written" in err
    assert "the file keeps the topology only" in err
    from gmaprewrite.gmap import io as gio

    M = gio.read(files[0])
    assert len(M) == 8 and not M.embeddings


def test_examples_in_help_are_valid_commands(run):
    """The apply examples of ``apply --help`` run as written."""
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    epilog = sub.choices["apply"].epilog
    lines = [ln.strip() for ln in epilog.splitlines() if ln.strip().startswith("gmaprewrite apply")]
    assert len(lines) == 4  # three rule schemes, one orbit rule
    import shlex

    for line in lines:
        code, _, err = run(*shlex.split(line)[1:])
        assert code == EXIT_OK, (line, err)
    assert Path("merged.gmap").exists() and Path("stretched.png").exists()


def test_apply_refuses_unsafe_rules_unless_unchecked(run):
    code, _, err = run(
        "apply", "paper.rules", "remove_edge_inconsistent", "example:two_faces", "--at", "c"
    )
    assert code == EXIT_VIOLATION and "Thm 4" in err and "--unchecked" in err
    # the command line names its option, not the Python keyword of the library
    assert "unchecked=True" not in err
    assert err.rstrip().endswith("(use --unchecked to apply it anyway)")
    code, _, err = run(
        "apply",
        "paper.rules",
        "remove_edge_inconsistent",
        "example:two_faces",
        "--at",
        "c",
        "--unchecked",
    )
    assert code == EXIT_VIOLATION and "Def 11" in err  # applied anyway: the instantiation fails


def test_internal_errors_are_reported_without_a_traceback(run, monkeypatch):
    def boom(M):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(cli, "map_info", boom)
    code, _, err = run("info", "example:two_faces")
    assert code == cli.EXIT_INTERNAL
    assert "internal error: RuntimeError: kaboom" in err and "Traceback" not in err

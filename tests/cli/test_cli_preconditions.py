"""``gmaprewrite apply`` refuses a rule whose pre-condition fails (exit 1, the reason
on stderr, no output file written)."""

from __future__ import annotations

from gmaprewrite.cli import EXIT_OK, EXIT_VIOLATION
from gmaprewrite.gmap.build import grid_quads, grid_triangles
from gmaprewrite.gmap.io import write_off


def test_the_cli_refuses_with_exit_1(run, tmp_path):
    write_off(grid_quads(2, 1), tmp_path / "quads.off")
    code, _out, err = run(
        "apply", "modeller2d", "loop_subdivision", "quads.off", "--at", "0", "-o", "x.off"
    )
    assert code == EXIT_VIOLATION
    assert "requires triangles" in err and "the face of dart 0 has 4 sides, not 3" in err
    assert not (tmp_path / "x.off").exists()
    write_off(grid_triangles(2, 1), tmp_path / "tris.off")
    code, _out, err = run("apply", "modeller2d", "loop_subdivision", "tris.off", "--at", "0")
    assert code == EXIT_OK, err


def test_the_cli_refuses_before_drawing_the_squares(run, tmp_path):
    write_off(grid_quads(1, 1), tmp_path / "quad.off")
    code, _out, err = run(
        "apply",
        "modeller2d",
        "loop_subdivision",
        "quad.off",
        "--at",
        "0",
        "-o",
        "x.png",
        "--squares",
    )
    assert code == EXIT_VIOLATION
    assert "requires triangles" in err
    assert not (tmp_path / "x.png").exists()

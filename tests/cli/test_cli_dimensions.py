"""``apply`` refuses a rule of another dimension than the object's, first, in one
message naming both (issue 15 item 2)."""

from __future__ import annotations

from gmaprewrite.cli import EXIT_BAD_INPUT
from gmaprewrite.gmap import io as gio
from gmaprewrite.gmap.build import cube


def test_cli_apply_refuses_another_dimension_in_one_message(run, tmp_path) -> None:
    gio.write(cube(), tmp_path / "cube.gmap")
    code, _, err = run("apply", "paper.rules", "red_face", "cube.gmap", "--at", "0")
    assert code == EXIT_BAD_INPUT
    assert "dimension 2" in err and "dimension 3" in err and "added darts" not in err
    assert err.count("dimension 2") == 1
    code, _, err = run("apply", "modeller2d", "triangulate", "cube.gmap", "--at", "0")
    assert code == EXIT_BAD_INPUT and "orbit rule 'triangulate' has dimension 2" in err
    assert "3-G-map (dimension 3)" in err

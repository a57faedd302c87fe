"""``-o`` onto a symbolic link writes *through* the link (as ``cp`` and shell redirection
do): the link's target gets the new contents, atomically beside it, and the link stays a
link.  It used to be replaced by a regular file (the target left stale)."""

from __future__ import annotations

import os

import pytest

import gmaprewrite as gr
from gmaprewrite._files import check_output_path, write_target, write_text_atomic
from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_OK
from gmaprewrite.errors import GmapRewriteError

pytestmark = pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links")


def test_apply_o_onto_a_link_writes_its_target(run, tmp_path):
    (tmp_path / "real").mkdir()
    target = tmp_path / "real" / "out.gmap"
    target.write_text("old\n", encoding="utf-8")
    os.chmod(target, 0o640)
    os.symlink(os.path.join("real", "out.gmap"), tmp_path / "link.gmap")
    code, _out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "h", "-o", "link.gmap"
    )
    assert code == EXIT_OK, err
    assert (tmp_path / "link.gmap").is_symlink()  # still a link
    assert os.readlink(tmp_path / "link.gmap") == os.path.join("real", "out.gmap")
    text = target.read_text(encoding="utf-8")
    assert text != "old\n" and gr.read(target).cell_counts() == (5, 6, 2)
    assert target.stat().st_mode & 0o777 == 0o640  # the target keeps its permissions
    # no temporary file left in either folder
    assert sorted(os.listdir(tmp_path / "real")) == ["out.gmap"]
    assert sorted(os.listdir(tmp_path)) == ["link.gmap", "real"]


def test_a_dangling_link_creates_its_target_and_a_loop_is_refused(run, tmp_path):
    os.symlink("made.off", tmp_path / "dangling.off")
    code, _out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "h", "-o", "dangling.off"
    )
    assert code == EXIT_OK, err
    assert (tmp_path / "dangling.off").is_symlink() and (tmp_path / "made.off").is_file()
    os.symlink("b.off", tmp_path / "a.off")
    os.symlink("a.off", tmp_path / "b.off")
    code, out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "h", "-o", "a.off"
    )
    assert code == EXIT_BAD_INPUT and out == ""  # refused before the work
    assert "a.off: a symbolic link that leads to no file" in err
    os.symlink(os.path.join("no", "such", "x.off"), tmp_path / "lost.off")
    code, _out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "h", "-o", "lost.off"
    )
    assert code == EXIT_BAD_INPUT
    assert "lost.off (a symbolic link to " in err and "does not exist" in err


def test_pictures_and_the_front_door_write_through_links(tmp_path):
    M = gr.example("two_faces")
    real = tmp_path / "m.off"
    real.write_text("old\n", encoding="utf-8")
    os.symlink("m.off", tmp_path / "l.off")
    gr.write(M, tmp_path / "l.off")
    assert (tmp_path / "l.off").is_symlink() and gr.read(real).cell_counts() == M.cell_counts()
    pic = tmp_path / "p.svg"
    pic.write_text("old\n", encoding="utf-8")
    os.symlink("p.svg", tmp_path / "q.svg")
    from gmaprewrite.cli import main

    assert main(["draw", "example:two_faces", "-o", str(tmp_path / "q.svg")]) == EXIT_OK
    assert (tmp_path / "q.svg").is_symlink() and pic.read_text().lstrip().startswith("<?xml")


def test_the_helpers(tmp_path):
    os.symlink("t.txt", tmp_path / "l.txt")
    assert write_target(tmp_path / "l.txt") == tmp_path.resolve() / "t.txt"
    assert check_output_path(tmp_path / "l.txt") == tmp_path / "l.txt"  # the name as given
    write_text_atomic(tmp_path / "l.txt", "new\n")
    assert (tmp_path / "t.txt").read_text() == "new\n" and (tmp_path / "l.txt").is_symlink()
    os.symlink(".", tmp_path / "here")
    with pytest.raises(GmapRewriteError, match="is a folder"):
        check_output_path(tmp_path / "here")  # a link to a folder

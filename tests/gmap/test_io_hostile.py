"""OFF and OBJ readers on hostile and malformed input (issues 19 and 20): located
errors, ASCII numbers only, counts checked before allocating, bounded messages and
time; writers atomic under a file-size limit."""

from __future__ import annotations

import io
import math
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from gmaprewrite.errors import FileFormatError
from gmaprewrite.gmap.io import read_obj, read_off
from gmaprewrite.limits import limits

SQUARE = "OFF\n4 1 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"
TRI_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


def _err(reader, text, **kw) -> FileFormatError:
    with pytest.raises(FileFormatError) as ei:
        reader(io.StringIO(text), **kw)
    return ei.value


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("4 0 1 2 3", "4 0 1_0 2 3", (7, 5)),  # Python's int() takes '1_0'
        ("4 0 1 2 3", "4 0 \u0661 2 3", (7, 5)),  # an Arabic-Indic digit
        ("1 1 0", "1 1_0 0", (5, 3)),  # float('1_0') too
        ("1 1 0", "1 \u0661 0", (5, 3)),
        ("4 1 4", "\u0664 1 4", (2, 1)),  # a count
        ("1 1 0", "1 nan 0", (5, 3)),
        ("1 1 0", "1 1e999 0", (5, 3)),
    ],
)
def test_off_only_ascii_finite_numbers(old, new, where):
    e = _err(read_off, SQUARE.replace(old, new, 1))
    assert (e.line, e.column) == where, e


def test_off_declared_counts_are_checked_before_allocating():
    t0 = time.process_time()  # CPU time: the work done, whatever the machine's load
    e = _err(read_off, "OFF\n1000000000000 1 0\n0 0 0\n")
    assert time.process_time() - t0 < 2
    assert e.line == 2 and "declares 1000000000000 vertices" in e.message
    e = _err(read_off, "OFF\n3 99999999999 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    assert e.line == 2 and "declares" in e.message
    e = _err(read_off, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")  # one short
    assert e.line == 8 and "ends before face 1" in e.message


def test_off_long_bad_tokens_are_cut_in_messages():
    bad = "x" * 10_000_000
    text = SQUARE.replace("1 1 0", f"1 {bad} 0", 1)
    e = _err(read_off, text)  # the line is refused first (limits.max_line_chars)
    assert (e.line, e.column) == (5, 100_001) and "max_line_chars" in str(e)
    with limits(max_line_chars=10**8):  # then the token, cut in the message
        e = _err(read_off, text)
    assert (e.line, e.column) == (5, 3)
    assert len(str(e)) < 400 and "10000000 characters" in str(e)


def test_off_comments_and_colours_still_read():
    text = "OFF # a square\n4 1 4\n0 0 0 # here\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 1 0 0\n"
    assert read_off(io.StringIO(text)).cell_counts() == (4, 4, 1)
    e = _err(read_off, text.replace("1 0 0\n", "1 0 0 7\n", 1))
    assert e.line == 4 and "3 coordinates" in e.message
    e = _err(read_off, text.replace("4 0 1 2 3 1 0 0", "4 0 1 2 3 1 red 0"))
    assert (e.line, e.column) == (7, 13) and "colour" in e.message


def test_off_face_index_errors_are_located():
    e = _err(read_off, SQUARE.replace("4 0 1 2 3", "4 0 1 2 9"))
    assert (e.line, e.column) == (7, 9) and "uses vertex 9" in e.message
    e = _err(read_off, SQUARE.replace("4 0 1 2 3", "4 0 -1 2 3"))
    assert (e.line, e.column) == (7, 5)
    e = _err(read_off, SQUARE.replace("4 0 1 2 3", "4 0 1 2 3x"))
    assert (e.line, e.column) == (7, 9)


@pytest.mark.parametrize(
    ("face", "where", "what"),
    [
        ("f 1/9/9 2 3", (4, 5), "texture reference 9"),
        ("f 1 2/x/ 3", (4, 7), "'x' is not an integer"),
        ("f 1 2 3//zz", (4, 10), "'zz' is not an integer"),
        ("f 1 2 3//4", (4, 10), "normal reference 4"),
        ("vt 0 0\nf 1 2/1/ 3", (5, 9), "empty normal reference"),
        ("f 1 2 3/1/2/4", (4, 7), "not a reference"),
        ("f 1 2 \u0663", (4, 7), "ASCII digits"),
        ("f 1 2 1_0", (4, 7), "ASCII digits"),
    ],
)
def test_obj_references_are_checked(face, where, what):
    e = _err(read_obj, TRI_OBJ + face + "\n")
    assert (e.line, e.column) == where and what in e.message, e


def test_obj_texture_and_normal_references_in_range_are_read():
    text = TRI_OBJ + "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 -1/-1/1\n"
    assert read_obj(io.StringIO(text)).cell_counts() == (3, 3, 1)
    text = TRI_OBJ + "vn 0 0 1\nf 1//1 2//1 3//1\n"
    assert read_obj(io.StringIO(text)).cell_counts() == (3, 3, 1)


def test_obj_huge_unknown_statement_is_refused_fast():
    text = TRI_OBJ + "curv " + " ".join(["1"] * 6_000_000) + "\n"
    t0 = time.process_time()  # CPU time: the work done, whatever the machine's load
    e = _err(read_obj, text)
    assert time.process_time() - t0 < 3
    assert (e.line, e.column) == (4, 1) and "unsupported OBJ statement 'curv'" in e.message


def test_obj_long_bad_tokens_are_cut():
    e = _err(read_obj, TRI_OBJ + "v 1 " + "y" * 5_000_000 + " 0\n")
    assert e.line == 4 and len(str(e)) < 400


def test_non_utf8_bytes_are_located(tmp_path):
    p = tmp_path / "bad.obj"
    p.write_bytes(TRI_OBJ.encode() + b"f 1 2 \xff\n")
    with pytest.raises(FileFormatError) as ei:
        read_obj(p)
    assert (ei.value.line, ei.value.column) == (4, 7) and "0xff" in ei.value.message
    p = tmp_path / "bad.off"
    p.write_bytes(SQUARE.replace("4 0 1 2 3", "4 0 1 2 \xff").encode("latin-1"))
    with pytest.raises(FileFormatError) as ei:
        read_off(p)
    assert (ei.value.line, ei.value.column) == (7, 9)


def test_moebius_is_read_by_default_and_refused_on_request():
    mobius = (
        "OFF\n6 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3\n4 1 2 5 4\n4 2 3 0 5\n"
    )
    M = read_off(io.StringIO(mobius))
    assert not M.is_orientable() and M.euler_characteristic() == 0
    e = _err(read_off, mobius, orientable=True)
    assert e.line == 9


# -- atomic outputs ----------------------------------------------------------------------------
_LIMITED = textwrap.dedent(
    """
    import resource, signal, sys
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # a write past the limit raises EFBIG
    import gmaprewrite as gr
    from gmaprewrite.gmap.build import grid_quads
    M = grid_quads(30, 30)
    target = sys.argv[1]
    if target.endswith((".svg", ".png")):
        gr.draw(gr.example("two_faces"))   # matplotlib loaded (and its font cache) first
    resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))
    try:
        if target.endswith((".svg", ".png")):
            gr.draw(gr.example("two_faces"), target)   # over 2 KB, quick to draw
        else:
            gr.write(M, target)
    except OSError as exc:
        print("refused", exc.errno)
        sys.exit(1)
    except Exception as exc:
        print("refused", type(exc).__name__, exc)
        sys.exit(1)
    print("written")
    """
)


@pytest.mark.skipif(sys.platform == "win32", reason="RLIMIT_FSIZE is POSIX")
@pytest.mark.parametrize("ext", [".gmap", ".off", ".obj", ".jba", ".vtk", ".svg", ".png"])
def test_a_file_size_limit_leaves_the_previous_file_intact(tmp_path, ext):
    target = tmp_path / f"good{ext}"
    previous = b"previous complete file\n"
    target.write_bytes(previous)
    out = subprocess.run(
        [sys.executable, "-c", _LIMITED, str(target)], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 1 and "refused" in out.stdout, (out.stdout, out.stderr)
    assert target.read_bytes() == previous
    assert sorted(os.listdir(tmp_path)) == [target.name]  # no temporary file left


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("4 0 1 2 3", "4 0 " + "9" * 5000 + " 2 3", (7, 5)),  # a face index
        ("4 1 4", "9" * 5000 + " 1 4", (2, 1)),  # a count
    ],
)
def test_off_integers_with_too_many_digits_are_located(old, new, where):
    """Python's int() refuses > 4300 digits with a ValueError: the reader refuses above
    the digit limit first, at the culprit (found by the fuzz suite)."""
    e = _err(read_off, SQUARE.replace(old, new))
    assert (e.line, e.column) == where
    assert "digits, above the limit" in str(e)


@pytest.mark.parametrize("token", ["nan", "-inf", "Infinity", "1e999"])  # 1e999: the numpy path
@pytest.mark.parametrize("reader", [read_off, read_obj])
def test_nonfinite_coordinates_only_with_allow_nonfinite(reader, token):
    if reader is read_off:
        text = SQUARE.replace("1 1 0", f"1 {token} 0", 1)
    else:
        text = TRI_OBJ.replace("v 1 0 0", f"v 1 {token} 0", 1) + "f 1 2 3\n"
    e = _err(reader, text)
    assert "is not a finite number" in e.message, e
    with limits(allow_nonfinite=True):
        M = reader(io.StringIO(text))
    data, defined = M.values("pos")
    assert bool(defined.all())
    assert not all(math.isfinite(float(c)) for c in np.asarray(data, dtype=np.float64).ravel())
    assert _err(reader, text).message == e.message  # the default refuses again


def test_cli_allow_nonfinite_reaches_off_and_obj(tmp_path):
    off = tmp_path / "nan.off"
    off.write_text(SQUARE.replace("1 1 0", "1 nan 0", 1))
    obj = tmp_path / "inf.obj"
    obj.write_text(TRI_OBJ.replace("v 1 0 0", "v 1 inf 0", 1) + "f 1 2 3\n")
    for f in (off, obj):
        cmd = [sys.executable, "-m", "gmaprewrite", "info", str(f)]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and "is not a finite number" in r.stderr, r
        r = subprocess.run([*cmd, "--allow-nonfinite"], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r

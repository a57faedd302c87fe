"""Hostile and malformed input (issue 19, issue 20 items 4-5): each row of the issues'
tables as a regression test.

Each file is small; the command runs in a subprocess under an address-space limit
(``RLIMIT_AS``), and the command itself (after the imports, which the commands do lazily)
must finish in under 2 s of user CPU time (load-independent, and not the system time of
the machine's page faults; 6 s for the whole-file limits, which read up to 160 MB first;
a hang is caught by the subprocess time-out) with exit 2 and a message located at
``file:line:column``.
"""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

#: address-space limit of the subprocess (numpy and the library need ~0.5 GB virtual)
MEMORY = 1 << 30
SECONDS = 2.0
#: the bound of the whole-file limits' rows, which read up to 160 MB before refusing
#: (0.6 s of user time measured; the hang they guard against tokenised for minutes)
BIG_SECONDS = 6.0

_RUNNER = textwrap.dedent(
    """
    import contextlib, io, json, resource, sys, time
    resource.setrlimit(resource.RLIMIT_AS, ({mem}, {mem}))
    import gmaprewrite.cli as cli
    # what the commands import lazily (z3 with the counterexample values) is not timed
    import gmaprewrite.gmap.io, gmaprewrite.smt.model, gmaprewrite.checks.report
    import gmaprewrite.schemes.rulefile, gmaprewrite.orbitrules.text
    out = []
    for argv in {argvs!r}:
        err = io.StringIO()
        # user CPU time: the work done, whatever the machine's load; the system time of
        # reading a large file (page faults, zeroing, compaction on a fragmented machine:
        # 0.03-1.7 s for the same 160 MB read) measures the machine, not the command
        t0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = cli.main(argv)
        t1 = resource.getrusage(resource.RUSAGE_SELF).ru_utime
        out.append({{"code": code, "seconds": t1 - t0, "stderr": err.getvalue()}})
    print(json.dumps(out))
    """
)


def run_bounded(argvs: list[list[str]], cwd: Path) -> list[dict]:
    """Run ``gmaprewrite argv`` for each *argv* in one memory-bounded subprocess; for
    each, its exit code, time and stderr."""
    code = _RUNNER.format(mem=MEMORY, argvs=argvs)
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def _write(tmp: Path, name: str, data: str | bytes) -> Path:
    p = tmp / name
    if isinstance(data, bytes):
        p.write_bytes(data)
    else:
        p.write_text(data, encoding="utf-8")
    return p


_RULE = "rule r\n  dimension 2\n  embedding pos: <1 2> -> point2D\n  L:\n    a [pos = a.pos]\n"
_MOVE = (
    "rule move\n  dimension 2\n  embedding pos: <1 2> -> point2D\n  param v: vector2D\n"
    "  L:\n    a [pos = a.pos]\n  R:\n    a [pos = a.pos + $v]\nend\n"
)
_GMAP2 = "gmap 2\nembedding pos: <1 2> -> point2D\ndarts 2\n0 1 0 0\n1 0 1 1\nvalues pos\n"

# (name, file name, contents, command, expected "line:col" or "line", words in the message)
ROWS = [
    ("gmap dimension", "big.gmap", "gmap 100000000\ndarts 0\nend\n", "info", "1:6", "limit 32"),
    (
        "rule dimension",
        "dim.rules",
        "rule r\n  dimension 10000\n  L:\n    a\n  R:\n    a\nend\n",
        "check",
        "2:13",
        "limit 32",
    ),
    (
        "huge Fraction",
        "frac.gmap",
        _GMAP2 + '0 1 : Point(Fraction("1e50000000"), 0)\nend\n',
        "info",
        "7:6",
        "exponent",
    ),
    (
        "jba 10^12 darts",
        "huge.jba",
        "Jerboa JBA Generic Format\nversion 1\nname x\ndimension 2\nnbebd 0\n1000000000000 1\n",
        "info",
        "6:1",
        "darts declared",
    ),
    (
        "non-UTF-8 .rules",
        "bad.rules",
        _RULE.encode() + b"  R:\n    a [pos = a.pos\xff]\nend\n",
        "check",
        "7:19",
        "0xff is not UTF-8",
    ),
    (
        "non-UTF-8 .orules",
        "bad.orules",
        b"rule r\n  dimension 2\n  orbit <0 1>\n  L:\n    n0 <0 1>\n  R:\n    n0 <0 1>\xe9\nend\n",
        "check",
        "7:13",
        "0xe9 is not UTF-8",
    ),
    (
        "400 unary minus",
        "minus.rules",
        _RULE + "  R:\n    a [pos = " + "-" * 400 + "a.pos]\nend\n",
        "check",
        "7:",
        "nests deeper than 100",
    ),
    (
        "1000 parentheses",
        "paren.rules",
        _RULE + "  R:\n    a [pos = " + "(" * 1000 + "a.pos" + ")" * 1000 + "]\nend\n",
        "check",
        "7:",
        "nests deeper than 100",
    ),
    (
        "Unicode digit dimension",
        "sup.rules",
        "rule r\n  dimension ²\n  L:\n    a\n  R:\n    a\nend\n",
        "check",
        "2:13",
        "ASCII digits",
    ),
    (
        "Unicode digit dart count",
        "sup.gmap",
        "gmap 2\ndarts ²\nend\n",
        "info",
        "2:1",
        "darts COUNT",
    ),
    (
        "Arabic-Indic dimension",
        "arabic.gmap",
        "gmap ٢\ndarts 0\nend\n",
        "info",
        "1:1",
        "gmap N",
    ),
    (
        "string as a point",
        "hello.gmap",
        _GMAP2 + "0 1 : 'hello'\nend\n",
        "info",
        "7:6",
        "not a point2D",
    ),
    ("-inf as a point", "ninf.gmap", _GMAP2 + "0 1 : -inf\nend\n", "info", "7:6", "not a point2D"),
    (
        "Point(nan, inf)",
        "nan.gmap",
        _GMAP2 + "0 1 : Point(nan, inf)\nend\n",
        "info",
        "7:6",
        "nan is not finite",
    ),
    (
        "jba non-finite point",
        "nan.jba",
        "Jerboa JBA Generic Format\nversion 1\nname x\ndimension 0\nnbebd 1\n"
        "ebdid 0 pos <> gmaprewrite.point2D\n1 1\n0 0\npos 1\n0\n1e999 1\n",
        "info",
        "11:1",
        "not a finite number",
    ),
    (
        "rule constant 1e999 (issue 20.4)",
        "inf.rules",
        "rule r\n  dimension 2\n  embedding pos: <1 2> -> point2D\n  param v: vector2D\n"
        "  L:\n    a [pos = a.pos]\n  R:\n    a [pos = a.pos + $v * 1e999]\nend\n",
        "check",
        "8:27",
        "not a finite float",
    ),
    (
        "9 MB line (issue 20.5; now above the rule-file limit)",
        "line.rules",
        _RULE + "    a" + " -0- a" * 1_500_000 + "\n  R:\n    a [pos = a.pos]\nend\n",
        "check",
        " the rule file has 9000115 bytes",
        "max_rule_file_bytes",
    ),
    (
        "900 kB line (issue 20.5)",
        "line9.rules",
        _RULE + "    a" + " -0- a" * 150_000 + "\n  R:\n    a [pos = a.pos]\nend\n",
        "check",
        "6:100001",
        "max_line_chars",
    ),
    (
        "900 kB line of hooks (fuzz: a 1.6 MB one hung)",
        "hooks.orules",
        "rule r\n  dimension 2\n  orbit <0 1>\n" + "  hook n0" * 100_000 + "\n  L:\n    n0 <0 1>\n"
        "  R:\n    n0 <0 1>\nend\n",
        "check",
        "4:100001",
        "max_line_chars",
    ),
    (
        "a rule of 1 200 nodes",
        "huge.rules",
        _RULE + "".join(f"    n{k} -0- n{k + 1}\n" for k in range(600)) + "  R:\n    a\nend\n",
        "check",
        "505:5",
        "max_rule_size",
    ),
    (
        "10 MB bad token echoed (issue 20.5)",
        "token.gmap",
        "gmap 1\ndarts 1\n0 " + "x" * 10_000_000 + " 0\nend\n",
        "info",
        "3:",
        "max_line_chars",
    ),
]


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """Every row run once, in one bounded subprocess: ``{row name: result}``."""
    tmp = tmp_path_factory.mktemp("hostile")
    for _name, fname, data, *_ in ROWS:
        _write(tmp, fname, data)
    results = run_bounded([[cmd, fname] for _n, fname, _d, cmd, *_ in ROWS], tmp)
    return {row[0]: res for row, res in zip(ROWS, results)}


@pytest.mark.parametrize("row", ROWS, ids=[r[0] for r in ROWS])
def test_hostile_file_is_refused_quickly_at_its_place(table, row):
    name, fname, _data, _cmd, where, words = row
    res = table[name]
    err = res["stderr"]
    assert res["code"] == 2, err
    assert f"{fname}:{where}" in err, err[:500]
    assert words in err, err[:500]
    assert "internal error" not in err
    assert len(err) < 2000, "the culprit must not be echoed whole"
    assert res["seconds"] < SECONDS, res


def test_8000_repeated_links_allow_nonfinite_and_max_darts(tmp_path):
    """Issue 20.5: 8 000 repeated links ``a -0- a`` took 8.4 s (a counter loop in
    ``Graph.undirected``); ``--allow-nonfinite`` lets NaN in; ``--max-darts`` and
    ``--max-memory`` refuse a file before reading its darts; a parameter
    ``1e50000000`` is refused (``Fraction`` would compute 10^50000000)."""
    _write(
        tmp_path, "links.rules", _RULE + "    a -0- a\n" * 8000 + "  R:\n    a [pos = a.pos]\nend\n"
    )
    _write(tmp_path, "nan.gmap", _GMAP2 + "0 1 : Point(nan, inf)\nend\n")
    darts = "".join(f"{d} {d ^ 1} {d}\n" for d in range(1000))
    _write(tmp_path, "m.gmap", "gmap 1\ndarts 1000\n" + darts + "end\n")
    _write(tmp_path, "move.rules", _MOVE)
    links, nan, few, small, default, param = run_bounded(
        [
            ["check", "links.rules"],
            ["info", "--allow-nonfinite", "nan.gmap"],
            ["info", "--max-darts", "999", "m.gmap"],
            ["info", "--max-memory", "0", "m.gmap"],
            ["info", "m.gmap"],
            [
                *("apply", "move.rules", "move", "example:two_faces"),
                *("--at", "a", "--param", "v=1e50000000,0"),
            ],
        ],
        tmp_path,
    )
    assert param["code"] == 2 and "exponent 50000000" in param["stderr"], param
    assert param["seconds"] < SECONDS, param
    assert links["code"] in (0, 1, 2) and links["seconds"] < SECONDS, links
    assert "internal error" not in links["stderr"]
    assert nan["code"] == 0, nan
    assert few["code"] == 2 and "m.gmap:2:7" in few["stderr"] and "--max-darts" in few["stderr"]
    assert small["code"] == 2 and "--max-memory" in small["stderr"], small
    assert default["code"] == 0, default


def test_graph_undirected_repeated_edges_are_linear():
    import time

    from gmaprewrite.category.graph import Graph

    t0 = time.process_time()
    G = Graph.undirected(["a", "b"], [("a", "b", 0)] * 8000 + [("a", "a", 1)] * 8000)
    assert time.process_time() - t0 < SECONDS
    assert len(G.arcs) == 24_000
    assert ("a", 0, "b", 7999) in G.arcs and ("b", 0, "a", 7999) in G.arcs
    assert ("a", 1, "a", 7999) in G.arcs


def _sparse(path: Path, head: bytes, size: int) -> Path:
    """A file of *size* bytes starting with *head*, the rest a hole (nothing written)."""
    with open(path, "wb") as f:
        f.write(head)
        f.truncate(size)
    return path


def test_whole_file_limit_on_every_command(tmp_path):
    """The closing 10-minute campaign's hangs (seed 7): a 1.6 GB rule file on ``check``
    and a 160 MB OBJ on ``apply`` (multi-MB lines duplicated) are refused before they
    are read or tokenised (``max_file_bytes``, 256 MB, ``--max-file-size MB``; rule
    files ``max_rule_file_bytes``, 1 MB, ``--max-rule-file-size MB``); the big files
    here are sparse."""
    _sparse(tmp_path / "big.rules", b"rule fold_edge\n", 1_601_618_103)
    _sparse(tmp_path / "big.obj", b"# written by gmaprewrite\nv 0 0 0\nv ", 160_174_072)
    _write(tmp_path, "move.rules", _MOVE * 9_000)  # 1.2 MB
    big, obj, info, small, rules, raised = run_bounded(
        [
            ["check", "big.rules"],
            ["apply", "paper.rules", "red_face", "big.obj", "--at", "0"],
            ["info", "--max-file-size", "100", "big.obj"],
            ["check", "--max-file-size", "1", "--max-rule-file-size", "5", "move.rules"],
            ["check", "move.rules"],  # rule files: 1 MB (checks cost ~5 µs per byte)
            ["check", "--max-rule-file-size", "2", "move.rules"],
        ],
        tmp_path,
    )
    assert big["code"] == 2 and "big.rules: the rule file has 1601618103 bytes" in big["stderr"]
    assert "above the limit of 1000000 bytes" in big["stderr"], big
    assert obj["code"] == 2 and "big.obj:3:100001: line 3" in obj["stderr"], obj
    assert info["code"] == 2 and "above the limit of 100000000 bytes" in info["stderr"], info
    assert small["code"] == 2 and "move.rules: the rule file has 1233000" in small["stderr"]
    assert "--max-file-size raises it" in small["stderr"]
    assert rules["code"] == 2 and "above the limit of 1000000 bytes" in rules["stderr"], rules
    assert "--max-rule-file-size raises it" in rules["stderr"]
    assert "raises it" not in raised["stderr"], raised  # read (duplicate names refused)
    for res in (big, obj, info, small, rules):
        assert res["seconds"] < BIG_SECONDS, res
        assert "internal error" not in res["stderr"]


def test_draw_refuses_non_finite_positions_and_scales_huge_ones(tmp_path):
    """Found by the campaign (tests/fuzz/regressions/fuzz-draw-inf.gmap): a flipped byte
    made the sort ``poinT2D`` (not an exact sort, so ``-0.1e50000000`` read as -inf) and
    ``draw`` ended in matplotlib's "Axis limits cannot be NaN or Inf" (exit 3); a finite
    1.7e308 did the same (the page transform overflowed)."""
    tri = "darts 6\n0 1 5 0\n1 0 2 1\n2 3 1 2\n3 2 4 3\n4 5 3 4\n5 4 0 5\nvalues pos\n"
    for name, sort, x in (("inf", "poinT2D", "-0.1e50000000"), ("huge", "point2D", "-1.7e308")):
        _write(
            tmp_path,
            f"{name}.gmap",
            f"gmap 2\nembedding pos: <1 2> -> {sort}\n{tri}0 5 : Point(1.0, 0.0)\n"
            f"1 2 : Point({x}, 0.8)\n3 4 : Point(-0.5, -0.8)\nend\n",
        )
    _write(
        tmp_path,
        "huge3.gmap",
        f"gmap 2\nembedding pos: <1 2> -> point3D\n{tri}0 5 : Point(1.0, 0.0, 0.0)\n"
        "1 2 : Point(1.7e308, 0.8, 1.7e308)\n3 4 : Point(-0.5, -0.8, 0.0)\nend\n",
    )
    _write(
        tmp_path,
        "bigint.gmap",
        f"gmap 2\nembedding pos: <1 2> -> point2D\n{tri}0 5 : Point(1, 0)\n"
        f"1 2 : Point({10**400}, 1)\n3 4 : Point(0, 1)\nend\n",
    )
    inf, huge, huge3, bigint = run_bounded(
        [["draw", f"{k}.gmap", "-o", f"{k}.svg"] for k in ("inf", "huge", "huge3", "bigint")],
        tmp_path,
    )
    assert inf["code"] == 2, inf
    assert "cannot draw dart 1: its position (-inf, 0.8) is not a finite point" in inf["stderr"]
    assert huge["code"] == 0, huge
    assert (tmp_path / "huge.svg").stat().st_size > 1000
    assert huge3["code"] == 2 and "oblique projection" in huge3["stderr"], huge3
    assert bigint["code"] == 2 and "beyond the floating-point range" in bigint["stderr"], bigint
    for res in (inf, huge3, bigint):
        assert "internal error" not in res["stderr"] and len(res["stderr"]) < 1000, res


def test_non_utf8_file_names_and_ascii_terminals(tmp_path):
    """A file name that is not UTF-8 (``\\xff\\xfe.gmap``) and an ASCII terminal
    (``PYTHONIOENCODING=ascii``: ``check`` prints ⟨0 1⟩) ended in UnicodeEncodeError,
    exit 3; the streams now escape what they cannot encode."""
    import os

    from gmaprewrite.gmap.build import polygon
    from gmaprewrite.gmap.io import write_gmap

    name = os.fsdecode(b"\xff\xfe.gmap")  # a lone surrogate pair in Python's view
    write_gmap(polygon(3), tmp_path / name)
    _write(tmp_path, "move.rules", _MOVE)
    env = {**os.environ}
    for enc, argv in (
        ("ascii", ["check", "move.rules"]),
        ("ascii", ["info", name]),
        ("utf-8", ["info", name]),
        ("ascii", ["info", os.fsdecode(b"\xff\xe9.gmap")]),  # missing: the error message
    ):
        env["PYTHONIOENCODING"] = enc
        out = subprocess.run(
            [sys.executable, "-m", "gmaprewrite", *argv],
            cwd=tmp_path,
            capture_output=True,
            env=env,
            timeout=120,
        )
        err = out.stderr.decode("ascii", "replace")
        assert out.returncode in (0, 1, 2) and b"internal error" not in out.stderr, (argv, err)
        if argv[0] == "info" and out.returncode == 0:
            assert out.stdout.startswith(b"\\udcff\\udcfe.gmap: 2-G-map"), out.stdout[:80]
        if out.returncode == 2:
            assert "\\udcff\\udce9.gmap: no such file" in err, err


@pytest.mark.parametrize(
    "argv, words",
    [
        (["info", "--max-darts", "-5", "example:two_faces"], "'-5' is not a natural number"),
        (["info", "--max-memory", "²", "example:two_faces"], "'²' is not a natural number"),
        (["check", "--max-file-size", "-1", "paper.rules"], "'-1' is not a natural number"),
        (["verify", "paper.rules", "red_face", "--max-darts", "4", "--timeout", "inf"], "at most"),
        (
            ["verify", "paper.rules", "red_face", "--max-darts", "4", "--timeout", "1e308"],
            "at most",
        ),
    ],
)
def test_odd_limits_on_the_command_line_are_usage_errors(argv, words, capsys):
    """Negative limits refused every file with a puzzling message ("above the limit of
    -5 darts"); ``verify --timeout inf`` overflowed the process pool's wait (exit 3)."""
    from gmaprewrite.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert words in err and "internal error" not in err, err


def test_output_paths_in_missing_or_odd_folders_are_said_plainly(tmp_path):
    """``-o no/such/x.svg`` reported the temporary file's OSError
    (``…/.x.svg.040lty6v.part.svg: No such file or directory``)."""
    from gmaprewrite.cli import main

    (tmp_path / "f.gmap").write_text("x", encoding="utf-8")
    for out, words in (
        (tmp_path / "no" / "such" / "x.svg", "the folder " + str(tmp_path / "no" / "such")),
        (tmp_path / "f.gmap" / "x.svg", "f.gmap is not a folder"),
    ):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["draw", "example:two_faces", "-o", str(out)])
        assert code == 2 and words in err.getvalue() and ".part" not in err.getvalue(), err


def test_devices_symlinks_and_folders_as_input_paths(tmp_path, capsys):
    """Endless devices behind a symlink are read up to the file limit and no further;
    a folder, a dangling link are bad input (exit 2), never a hang or an exit 3."""
    import os

    from gmaprewrite.cli import main

    os.symlink("/dev/zero", tmp_path / "zero.rules")
    os.symlink("/dev/urandom", tmp_path / "random.gmap")
    os.symlink(tmp_path / "missing.gmap", tmp_path / "dangling.gmap")
    (tmp_path / "folder.gmap").mkdir()
    cases = [
        (["check", str(tmp_path / "zero.rules")], "zero.rules:1:1000001: the rule file has more"),
        (["info", "--max-file-size", "1", str(tmp_path / "random.gmap")], "more than 1000000"),
        (["info", str(tmp_path / "dangling.gmap")], "dangling.gmap"),
        (["info", str(tmp_path / "folder.gmap")], "folder.gmap"),
        (["check", str(tmp_path / "folder.gmap")], "is a folder"),
    ]
    for argv, words in cases:
        t0 = time.process_time()
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert words in err and "internal error" not in err, (argv, err)
        assert time.process_time() - t0 < SECONDS, argv


def test_draw_huge_docs_rule_names_and_dart_names_quickly(tmp_path, capsys, monkeypatch):
    """Found from a slow case of the seed-8 campaign (a doc grown by deep_nesting, 2.4 s):
    a 90 000-character doc without spaces took 15 s of CPU to lay out in the picture's
    title; the title is cut at ``draw.rule.TITLE_CHARS`` and says the length; dart names
    at ``draw._common.NODE_CHARS``."""
    monkeypatch.chdir(tmp_path)
    from gmaprewrite.cli import main

    main(["draw", "example:two_faces", "-o", str(tmp_path / "warm.svg")])  # imports
    body = "\n  dimension 2\n  L:\n    a\n  R:\n    a\nend\n"
    _write(tmp_path, "doc.rules", 'rule r\n  doc "' + "x" * 90_000 + '"' + body)
    _write(tmp_path, "name.rules", "rule r" + "x" * 90_000 + body)
    long = "x" * 45_000  # dart names: 8.8 s (map style), 12 s (graph style)
    _write(
        tmp_path, "darts.gmap", f"gmap 0\ndarts 2 named\na{long} a{long}\nb{long} b{long}\nend\n"
    )
    for name, style in (("doc.rules", []), ("name.rules", []), ("darts.gmap", [])):
        t0 = time.process_time()
        assert main(["draw", str(tmp_path / name), *style, "-o", str(tmp_path / "d.svg")]) == 0
        assert time.process_time() - t0 < SECONDS, name
    t0 = time.process_time()
    assert main(["draw", str(tmp_path / "darts.gmap"), "--style", "graph", "-o", "g.svg"]) == 0
    assert time.process_time() - t0 < SECONDS
    assert "internal error" not in capsys.readouterr().err

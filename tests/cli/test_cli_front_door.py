"""The command line on the front door: --json everywhere, quiet broken pipes, meshes as
users have them (non-orientable, bordered), atomic -o."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from gmaprewrite.checks.report import check_rule
from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_VIOLATION
from gmaprewrite.gmap.build import mobius
from gmaprewrite.gmap.io import read_obj, read_off, write_off
from gmaprewrite.schemes.library import load_library


@pytest.fixture
def moebius_off(tmp_path) -> Path:
    p = tmp_path / "moebius.off"
    write_off(mobius(5), p)
    return p


def test_info_json_on_a_moebius_strip(run, moebius_off):
    code, out, err = run("info", moebius_off, "--json")
    assert code == EXIT_OK, err
    info = json.loads(out)
    assert info["euler characteristic"] == 0
    assert info["orientable"] is False
    assert info["border edges"] == 10
    assert info["valid"] is True and info["darts"] == 40
    code, out, _ = run("info", moebius_off)
    assert "orientable: no" in out and "border edges: 10" in out
    code, _, err = run("info", moebius_off, "--orientable")
    assert code == EXIT_VIOLATION and "not orientable" in err


def test_moebius_round_trips_off_gmap_obj_off(run, moebius_off, tmp_path):
    for src, dst in (
        (moebius_off, "m.gmap"),
        ("m.gmap", "m.obj"),
        ("m.obj", "back.off"),
    ):
        code, _, err = run("apply", "modeller2d", "triangulate", src, "--at", "0", "-o", dst)
        assert code == EXIT_OK, err
    # the same object through the three formats, unchanged: info agrees
    code, out, _ = run("info", "back.off", "--json")
    info = json.loads(out)
    assert info["orientable"] is False and info["euler characteristic"] == 0
    a = read_off(moebius_off)
    b = read_obj(tmp_path / "m.obj")
    assert a.cell_counts() != b.cell_counts()  # triangulated twice on the way
    assert info["border edges"] == 10


def test_moebius_plain_round_trip(tmp_path, moebius_off):
    import gmaprewrite as gr

    M = gr.read(moebius_off)
    gr.write(M, tmp_path / "m.gmap")
    gr.write(gr.read(tmp_path / "m.gmap"), tmp_path / "m.obj")
    gr.write(gr.read(tmp_path / "m.obj"), tmp_path / "back.off")
    back = gr.read(tmp_path / "back.off")
    assert back.is_isomorphic(M)
    assert back.cell_counts() == M.cell_counts() and not back.is_orientable()


def test_every_json_output_parses_and_holds_the_text_numbers(run):
    code, out, _ = run("info", "example:two_faces", "--json")
    info = json.loads(out)
    code, text, _ = run("info", "example:two_faces")
    assert f"{info['darts']} darts" in text and info["cells"] == {
        "vertices": 5,
        "edges": 6,
        "faces": 2,
    }
    argv = ["apply", "paper.rules", "red_face", "example:two_faces", "--at", "h"]
    code, out, _ = run(*argv, "--json")
    facts = json.loads(out)
    code, text, _ = run(*argv)
    assert code == EXIT_OK
    assert facts["darts"] == 14 and facts["relabelled"] == 8 and facts["cells"] == [5, 6, 2]
    assert f"{facts['relabelled']} darts relabelled" in text and facts["at"] == {"a": "h"}
    code, out, _ = run("check", "paper.rules", "--json")
    assert isinstance(json.loads(out), (dict, list))
    code, draw, _ = run("draw", "example:two_faces", "-o", "x.svg", "--json")
    assert json.loads(draw) == {"written": "x.svg", "replaced": False}
    code, draw, _ = run("draw", "example:two_faces", "-o", "x.svg", "--json")
    assert json.loads(draw)["replaced"] is True


def _violations(report: dict, theorem: str) -> list[dict]:
    (rule,) = report["rules"]
    return [v for d in rule["verdicts"] if d["theorem"] == theorem for v in d["violations"]]


def test_check_json_holds_the_dart_names_not_their_reprs(run):
    """The elements of a violation in ``check --json`` are the violation's own dart
    names (JSON strings ``"c"``, not ``"'c'"``), the ones the text output names."""
    argv = ["check", "paper.rules", "--rule", "remove_edge_inconsistent"]
    code, out, _ = run(*argv, "--json")
    code_text, text, _ = run(*argv)
    assert code == code_text == EXIT_VIOLATION
    real = check_rule(load_library()["remove_edge_inconsistent"], overlap=False)
    expected = [list(v.elements) for v in real.verdict("Thm 4", "col").violations]
    got = _violations(json.loads(out), "Thm 4")
    assert [v["elements"] for v in got] == expected == [["c", "i"], ["d", "j"]]
    for v in got:
        assert v["details"]["orbit"] == v["elements"] and v["details"]["embedding"] == "col"
        assert "{" + ", ".join(v["elements"]) + "}" in text


def test_conflicts_json_details_are_json_values(run):
    _, out, _ = run("conflicts", "paper.rules", "translate_vertex", "red_face", "--json")
    details = [
        v["details"]
        for p in json.loads(out)["pairs"]
        for cp in p["critical_pairs"]
        for v in cp["violations"]
    ]
    assert details and all(d["by"] in {"translate_vertex", "red_face"} for d in details)
    text = json.dumps(details)
    assert "\"'" not in text and "('" not in text  # no repr of a str or a tuple
    assert all(isinstance(d["elements"], list) for d in details if "elements" in d)


def test_output_name_and_replacement(run):
    argv = ["apply", "paper.rules", "red_face", "example:two_faces", "--at", "h"]
    code, _, err = run(*argv, "-o", "")
    assert code == EXIT_BAD_INPUT and "empty" in err
    code, out, _ = run(*argv, "-o", "r.gmap")
    assert code == EXIT_OK and "written to r.gmap\n" in out
    code, out, _ = run(*argv, "-o", "r.gmap")
    assert "replaced the previous file" in out


def test_no_match_says_why_with_exit_1(run):
    code, _, err = run("apply", "paper.rules", "remove_edge", "example:two_faces", "--at", "a")
    assert code == EXIT_VIOLATION and "does not match at a" in err and "injective" in err


@pytest.mark.parametrize(
    "argv",
    [
        ["check", "library", "--json"],  # 445 kB: the pipe breaks while writing
        ["check", "library"],
    ],
)
def test_broken_pipe_ends_quietly(argv):
    cmd = [sys.executable, "-m", "gmaprewrite", *argv]
    p = subprocess.run(
        f"{' '.join(cmd)} | head -c 10",
        shell=True,
        capture_output=True,
        text=True,
        timeout=300,
        executable="/bin/bash",
    )
    # the pipeline's status is head's; gmaprewrite's own status and stderr:
    q = subprocess.run(
        ["/bin/bash", "-c", f"set -o pipefail; {' '.join(cmd)} | head -1 >/dev/null"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0
    assert q.returncode in (0, 1) and "Traceback" not in q.stderr and "Broken" not in q.stderr
    assert q.stderr == ""


def test_meshio_formats_read_non_orientable_meshes_by_default(run, tmp_path):
    pytest.importorskip("meshio")
    from gmaprewrite.interop import write_mesh

    write_mesh(mobius(5), tmp_path / "m.vtk")
    code, out, err = run("info", "m.vtk", "--json")
    assert code == EXIT_OK, err
    info = json.loads(out)
    assert info["orientable"] is False and info["border edges"] == 10

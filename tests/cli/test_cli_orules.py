"""The command line on orbit-rule files (``.orules``): check, apply, verify, draw."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_VIOLATION

# two deliberately broken rules: bad_tri's n2 reads one dart's position for a whole
# vertex orbit (E2), half_sew sews single darts along α2 (Thm 1: the 0202 cycle breaks)
BROKEN = """\
dimension 2
embedding pos: <1 2> -> point2D

rule bad_tri
  orbit <0 1>
  L:
    n0 <0 1>
  R:
    n0 <0 _>
    n1 <_ 2> [pos = n0.pos]
    n2 <1 2> [pos = n0.pos]
    n0 -1- n1 -0- n2
end

rule half_sew
  orbit <>
  hook n0 n1
  L:
    n0 <>
    n1 <>
    n0 -2- n0
    n1 -2- n1
  R:
    n0 <>
    n1 <>
    n0 -2- n1
end
"""


@pytest.fixture
def broken(tmp_path):
    f = tmp_path / "broken.orules"
    f.write_text(BROKEN)
    return f


@pytest.fixture
def malformed(tmp_path):
    f = tmp_path / "malformed.orules"
    f.write_text(BROKEN.replace("n2 <1 2> [pos = n0.pos]", "n2 <1 7> [pos = n0.pos]"))
    return f


# -- check ------------------------------------------------------------------------------------------
def test_check_library_orules_by_name_text_and_json(run):
    code, out, _ = run("check", "modeller2d.orules")
    assert code == EXIT_OK
    assert "triangulate: safe, may overlap (each match is checked) (dimension 2; pos, col)" in out
    assert "Thm 1 orbit words" in out and "E1-E4 pos" in out and "Lemma 2 pos" in out
    assert "unsew_a2: safe (dimension 2; pos, col)" in out  # nothing can overlap
    code, out, _ = run("check", "modeller2d", "--json", "--rule", "sew_a2")
    data = json.loads(out)
    assert code == EXIT_OK and [r["name"] for r in data["rules"]] == ["sew_a2"]
    assert data["rules"][0]["kind"] == "orbit rule" and data["safe"]
    code, out, _ = run("check", "orbit-library")
    assert code == EXIT_OK and "33 rules: 33 safe" in out


def test_check_says_which_hook_orbits_its_lemma2_listing_covers(run):
    """The Lemma 2 risks of an orbit rule are listed from hook orbits of at most 4
    darts; a rule whose hook orbits can be larger (faces, vertices) was reported "no two
    orbits of L can overlap" as if that covered every match — now the line says larger
    hook orbits are not listed, and a rule whose orbits are all that small says so."""
    code, out, _ = run("check", "modeller2d.orules")
    assert code == EXIT_OK
    lines = [line for line in out.splitlines() if line.lstrip().startswith("Lemma 2")]
    assert lines
    partial = "hook orbits of at most 4 darts (larger hook orbits not listed; each match "
    for line in lines:
        assert ("every hook orbit (at most " in line) != (partial in line), line
    block = out.split("\ntriangulate: ", 1)[1].split("\n\n", 1)[0]  # a ⟨0 1⟩ face hook
    assert "Lemma 2 col           pass  " + partial + "is still checked when applied)" in block
    block = out.split("\ninsert_vertex: ", 1)[1].split("\n\n", 1)[0]  # a ⟨0 2⟩ edge hook
    assert "Lemma 2 pos           warn  every hook orbit (at most 4 darts): " in block


def test_check_reports_every_violation(run, broken):
    code, out, _ = run("check", broken)
    assert code == EXIT_VIOLATION
    assert "bad_tri: UNSAFE" in out and "half_sew: UNSAFE" in out
    assert "[orbit rule consistency / E2 invariance] pos-class {n2}" in out
    assert "[Thm 1 cycles / 0202] preserved node n0" in out
    assert "[Thm 1 cycles / 0202] preserved node n1" in out
    assert "E4 merge without expression" in out
    code, out, _ = run("check", broken, "--json")
    data = json.loads(out)
    half = next(r for r in data["rules"] if r["name"] == "half_sew")
    top = next(v for v in half["verdicts"] if v["theorem"] == "Thm 1 orbit words")
    assert code == EXIT_VIOLATION and top["status"] == "fail" and len(top["violations"]) == 2
    assert top["violations"][0]["elements"] == ["n0"]


def test_check_bad_input_names_file_line_column(run, malformed):
    code, out, err = run("check", malformed)
    assert code == EXIT_BAD_INPUT and out == ""
    assert f"{malformed}:11:11:" in err and "letters are dimensions 0..2" in err
    code, _, err = run("check", "nosuch.orules")
    assert code == EXIT_BAD_INPUT and "nosuch.orules: no such orbit-rule file" in err
    assert "modeller2d.orules" in err
    code, _, err = run("check", "modeller2d", "--rule", "triangulat")
    assert code == EXIT_BAD_INPUT and "did you mean triangulate" in err


# -- apply ------------------------------------------------------------------------------------------
def test_apply_orbit_rule_writes_the_result(run):
    code, out, err = run(
        "apply", "modeller2d.orules", "triangulate", "example:two_faces", "--at", "a",
        "-o", "tri.gmap",
    )  # fmt: skip
    assert code == EXIT_OK, err
    assert "triangulate applied at a: 26 darts, cells (6, 9, 4), 12 added" in out
    assert "written to tri.gmap" in out
    code, out, _ = run("info", "tri.gmap")
    assert code == EXIT_OK and "6 vertices, 9 edges, 4 faces" in out
    code, out, err = run(
        "apply", "modeller2d", "extrude_face", "example:two_faces", "--at", "a",
        "--param", "v=1,0", "--squares", "-o", "squares.png",
    )  # fmt: skip
    assert code == EXIT_OK, err
    assert Path("squares.png").read_bytes().startswith(b"\x89PNG")


def test_apply_refuses_a_broken_orbit_rule_unless_unchecked(run, broken):
    argv = ["apply", broken, "half_sew", "example:two_faces", "--at", "a", "--at", "b"]
    code, out, err = run(*argv, "-o", "out.gmap")
    assert code == EXIT_VIOLATION and out == ""
    assert "half_sew cannot be applied at n0=a, n1=b" in err
    assert "[Thm 1 cycles / 0202]" in err and "use --unchecked" in err
    assert "unsafe=True" not in err  # the option, not the Python keyword
    assert not Path("out.gmap").exists()
    code, out, err = run(*argv, "--unchecked", "-o", "out.gmap")
    assert code == EXIT_VIOLATION and "unchecked application of half_sew does not give" in err
    assert "[Def 4 cycle / 0202]" in err and not Path("out.gmap").exists()


def test_apply_orbit_rule_bad_inputs(run):
    base = ["apply", "modeller2d", "triangulate", "example:two_faces"]
    code, _, err = run(*base, "--at", "zz")
    assert code == EXIT_BAD_INPUT and "--at zz: the object has no dart 'zz'" in err
    code, _, err = run(*base)
    assert code == EXIT_BAD_INPUT and "say where to apply 'triangulate'" in err
    code, _, err = run(*base, "--at", "a", "--param", "v=1,0")
    assert code == EXIT_BAD_INPUT and "has no parameter 'v'" in err
    code, _, err = run("apply", "modeller2d", "extrude_face", "example:two_faces", "--at", "a")
    assert code == EXIT_BAD_INPUT and "needs v: vector2D" in err
    code, _, err = run("apply", "modeller2d", "sew_a2", "example:two_faces", "--at", "a,a")
    # no match at those darts: exit 1 (a condition), with the reason
    assert code == EXIT_VIOLATION and "does not match at n0=a, n1=a" in err
    code, _, err = run("apply", "modeller3d", "sew_a3_3d", "example:two_faces", "--at", "a,b")
    assert code == EXIT_BAD_INPUT and "has dimension 3" in err
    code, _, err = run(*base, "--at", "a", "-o", "x.weird")
    assert code == EXIT_BAD_INPUT and "unknown output format" in err


# -- verify -----------------------------------------------------------------------------------------
def test_verify_orbit_rule_topology_then_consistency(run):
    code, out, err = run("verify", "modeller2d", "sew_a2", "--max-darts", "8", "--max-orbit", "2")
    assert "sew_a2: topology on 2 hook orbit(s) of at most 2 darts — ok" in out
    # sewing two edges of one vertex overlaps (Lemma 2) with two terms in one orbit: apply
    # refuses such matches, so the rule as applied is proved and the overlap is a warning
    # with its witness, as for sew_edges in paper.rules (and check lists it)
    assert "sew_a2: embedding consistency on 2 hook orbit(s) of at most 2 darts — ok" in out
    assert "the matches apply refuses (harmful Lemma 2 overlaps) were excluded" in out
    assert "  Lemma 2 pos: 4 of 7 pair(s) of orbits can overlap harmfully" in out
    assert code == EXIT_OK, out + err
    code, out, _ = run("check", "modeller2d", "--rule", "sew_a2")
    assert "sew_a2: safe, may overlap (each match is checked)" in out
    assert "Lemma 2 pos           warn" in out and "4 with conflicting terms" in out
    code, out, err = run(
        "verify", "modeller2d", "triangulate", "--max-darts", "8", "--max-orbit", "2"
    )
    assert code == EXIT_OK, out + err
    assert "triangulate: embedding consistency on 4 hook orbit(s) of at most 2 darts — ok" in out


def test_verify_orbit_rule_embedding_counterexample_written(run, broken):
    code, out, _ = run(
        "verify", broken, "bad_tri", "--max-darts", "8", "--max-orbit", "3", "--out", "cex"
    )
    assert code == EXIT_VIOLATION
    assert "bad_tri: topology on" in out and "— ok" in out.split("\n")[0]
    assert "bad_tri: embedding consistency on" in out and "failing" in out
    assert "[Def 11 propagation / pos]" in out
    (gm,) = Path("cex").glob("bad_tri-embedding-*-counterexample.gmap")
    code, info, _ = run("info", gm)
    assert "pos" in info and "embeddings: none" not in info


def test_verify_orbit_rule_counterexample_written(run, broken):
    code, out, _ = run("verify", broken, "half_sew", "--max-darts", "6", "--out", "cex")
    assert code == EXIT_VIOLATION
    assert "counterexample to half_sew (z3)" in out and "[Def 4 cycle / 0202]" in out
    for name in ("", "-G.png", "-H.png", "-hooks.txt", "-derivation.png"):
        f = Path("cex") / f"half_sew-counterexample{name or '.gmap'}"
        assert f.exists() and f"written {f}" in out
    code, out, _ = run("info", "cex/half_sew-counterexample.gmap")
    assert "3 darts" in out
    hooks = Path("cex/half_sew-counterexample-hooks.txt").read_text().split()
    assert hooks[0] == "n0" and hooks[2] == "n1"


def test_verify_orbit_rule_bad_inputs(run, malformed):
    code, _, err = run("verify", malformed, "--max-darts", "6")
    assert code == EXIT_BAD_INPUT and f"{malformed}:11:11:" in err
    code, _, err = run("verify", "modeller2d", "sew_a2", "--max-darts", "6", "--dim", "3")
    assert code == EXIT_BAD_INPUT and "--dim 3" in err and "dimension 2" in err
    code, _, err = run("verify", "modeller2d", "sew_a2", "--max-darts", "6", "--max-orbit", "0")
    assert code == EXIT_BAD_INPUT and "--max-orbit 0" in err
    code, _, err = run("verify", "paper.rules", "red_face", "--max-darts", "6", "--max-orbit", "2")
    assert code == EXIT_BAD_INPUT and "only for orbit-rule files" in err


# -- draw -------------------------------------------------------------------------------------------
def test_draw_orbit_rule_unfolded_on_an_object(run):
    code, out, err = run(
        "draw", "modeller2d.orules", "triangulate", "--on", "example:two_faces", "--at", "a",
        "-o", "tri.svg",
    )  # fmt: skip
    assert code == EXIT_OK, err
    assert "written to tri.svg" in out and "n2__0" in Path("tri.svg").read_text()


def test_draw_orbit_rule_needs_a_match(run, broken):
    code, _, err = run("draw", broken, "bad_tri", "-o", "x.svg")
    assert code == EXIT_BAD_INPUT and "'bad_tri' is an orbit rule" in err
    assert "--on OBJECT_FILE --at DART" in err and not Path("x.svg").exists()
    code, _, err = run(
        "draw", "paper.rules", "red_face", "--on", "example:two_faces", "-o", "x.svg"
    )
    assert code == EXIT_BAD_INPUT and "only go with an orbit-rule file" in err
    code, _, err = run("draw", "modeller2d", "triangulate", "--on", "example:two_faces", "--at",
                       "zz", "-o", "x.svg")  # fmt: skip
    assert code == EXIT_BAD_INPUT and "no dart 'zz'" in err

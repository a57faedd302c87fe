"""With ``--json`` a failing command prints one JSON document on stdout too (issue 14:
``--json`` on every subcommand): a script reading stdout gets a document for every exit
code, with the same message as stderr and the violations as JSON values."""

from __future__ import annotations

import json

from gmaprewrite.cli import EXIT_BAD_INPUT, EXIT_VIOLATION
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.io import write_off


def _doc(out: str) -> dict:
    lines = [ln for ln in out.splitlines() if ln.strip()]
    assert len(lines) == 1, out  # one document, nothing else on stdout
    return json.loads(lines[0])


def test_bad_input_exit_2_has_a_json_document(run):
    code, out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "z", "--json"
    )
    assert code == EXIT_BAD_INPUT
    doc = _doc(out)
    assert doc["command"] == "apply" and doc["exit"] == EXIT_BAD_INPUT
    assert doc["error"]["internal"] is False
    assert doc["error"]["message"] in err and "no dart 'z'" in doc["error"]["message"]


def test_a_refusal_exit_1_has_a_json_document_with_its_violations(run, tmp_path):
    write_off(grid_quads(2, 1), tmp_path / "quads.off")
    code, out, err = run(
        "apply", "modeller2d", "loop_subdivision", "quads.off", "--at", "0", "--json"
    )
    assert code == EXIT_VIOLATION
    doc = _doc(out)
    assert doc["exit"] == EXIT_VIOLATION and "requires triangles" in doc["error"]["message"]
    assert "requires triangles" in err
    # one violation per face that is not a triangle, as JSON values (no Python reprs)
    vs = doc["error"]["violations"]
    assert len(vs) == 2 and all(isinstance(v["condition"], str) for v in vs)
    assert all("'" not in json.dumps(v["elements"]) for v in vs)


def test_a_missing_file_and_a_bad_rule_file_have_json_documents(run, tmp_path):
    code, out, _err = run("info", "nosuch.gmap", "--json")
    assert code == EXIT_BAD_INPUT and _doc(out)["exit"] == EXIT_BAD_INPUT
    (tmp_path / "bad.rules").write_text("rule r\n  L: a -0- \n", encoding="utf-8")
    code, out, _err = run("check", "bad.rules", "--json")
    assert code == EXIT_BAD_INPUT
    doc = _doc(out)
    assert doc["command"] == "check" and "bad.rules" in doc["error"]["message"]


def test_without_json_a_failure_prints_nothing_on_stdout(run):
    code, out, err = run("apply", "paper.rules", "red_face", "example:two_faces", "--at", "z")
    assert code == EXIT_BAD_INPUT and out == "" and "no dart 'z'" in err


def test_an_output_in_a_missing_folder_is_refused_before_any_work(run):
    code, out, err = run(
        "apply", "paper.rules", "red_face", "example:two_faces", "--at", "a", "-o", "no/such/x.gmap"
    )
    assert code == EXIT_BAD_INPUT and out == ""  # nothing applied, nothing said on stdout
    assert "the folder no/such does not exist" in err


def _strings(x):
    if isinstance(x, str):
        yield x
    elif isinstance(x, list):
        for y in x:
            yield from _strings(y)
    elif isinstance(x, dict):
        for k, y in x.items():
            yield k
            yield from _strings(y)


def test_check_json_holds_no_python_reprs(run):
    # the Lemma 2 overlap section wrote node and dart ids as reprs ("'i'") inside strings
    for rules in ("paper.rules", "modeller2d"):
        code, out, err = run("check", rules, "--json")
        assert code in (0, 1), err
        doc = json.loads(out)
        risks = [r for rule in doc["rules"] for r in rule.get("overlap", [])]
        assert risks, rules  # the files have rules that may overlap
        for r in risks:
            ids = [*r["nodes"], *(x for o in r["orbits"] for x in o)]
            if "witness" in r:
                ids += r["witness"]["darts"]
                ids += [x for links in r["witness"]["alpha"].values() for ab in links for x in ab]
            assert ids and all(not str(x).startswith(("'", '"')) for x in ids), (rules, ids[:5])
        reprs = [s for s in _strings(doc) if len(s) > 1 and s[0] == s[-1] == "'"]
        assert reprs == [], (rules, reprs[:5])

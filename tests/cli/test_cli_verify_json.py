"""``verify --json`` (real JSON values, the same facts as the text) and ``check --out``
(the Lemma 2 witness maps written as verify writes them) — issue 15."""

from __future__ import annotations

import json
import re
from importlib.resources import files

from gmaprewrite.gmap import io as gio

RULES = ("red_face", "sew_edges", "remove_edge_inconsistent", "remove_edge")


def _three_rules(tmp_path) -> str:
    """A rules file with four rules of paper.rules (a proof, a proof of the rule as
    applied with harmful Lemma 2 overlaps refused, a counterexample, a proof with a
    harmless Lemma 2 warning): a whole-file run stays short in CI."""
    text = (files("gmaprewrite.schemes.library") / "paper.rules").read_text(encoding="utf-8")
    head, *blocks = re.split(r"(?m)^(?=rule )", text)
    keep = [b for b in blocks if b.split()[1] in RULES]
    path = tmp_path / "three.rules"
    path.write_text(head + "".join(keep), encoding="utf-8")
    return path.name


def _verify(run, *extra: str) -> tuple[int, str]:
    code, out, _err = run("verify", *extra, "--max-darts", "8", "--out", "w")
    return code, out


def test_verify_json_parses_with_real_values(run, tmp_path) -> None:
    codes = {}
    for name in RULES:
        code, out = _verify(run, "paper.rules", name, "--json")
        doc = json.loads(out)  # the whole of stdout is one document
        codes[name] = code
        assert doc["exit"] == code and doc["max_darts"] == 8 and doc["total"]["rules"] == 1
        (rec,) = doc["rules"]
        assert rec["rule"] == name and rec["exit"] == code
        for key in ("seconds", "checking_seconds", "wall_seconds"):
            assert isinstance(rec[key], float) and rec[key] >= 0
        if rec["verdict"] == "proved":  # the text's verdict line, with the same seconds
            assert rec["bound"] == 8 and f"{rec['seconds']:.2f} s" in rec["summary"]
        assert doc["total"]["checking_seconds"] == rec["checking_seconds"]
        assert doc["total"]["wall_seconds"] == rec["wall_seconds"]
        if rec["verdict"] == "counterexample":
            G = rec["G"]
            assert rec["darts"] == len(G["darts"]) == 8
            assert all(isinstance(i, int) and u in G["darts"] for i, u, _v in G["links"])
            assert rec["match"] == {d: d for d in "cdefghij"}
            assert rec["violations"] and all(
                isinstance(e, str) for v in rec["violations"] for e in v["elements"]
            )
            for f in rec["files"]:
                assert (tmp_path / f).is_file(), f
            M = gio.read(tmp_path / rec["files"][0])
            assert len(M) == rec["darts"]
        for lem in rec["lemma2"]:
            assert isinstance(lem["pairs"], int) and 0 <= lem["harmful"] <= lem["pairs"]
            assert all((tmp_path / f).is_file() for f in lem["files"])
        if name == "sew_edges":  # the overlaps apply refuses: warned, not counted
            assert "that apply refuses" in rec["summary"]
            assert sum(lem["harmful"] for lem in rec["lemma2"]) > 0
    assert codes == {
        "red_face": 0,
        "sew_edges": 0,
        "remove_edge_inconsistent": 1,
        "remove_edge": 0,
    }


def test_verify_json_agrees_with_the_text(run, tmp_path) -> None:
    """Everything but the timings (two runs) is the same in both outputs."""
    rules = _three_rules(tmp_path)
    code_t, text = _verify(run, rules)
    code_j, out = _verify(run, rules, "--json")
    doc = json.loads(out)
    assert code_t == code_j == doc["exit"]

    def untimed(line: str) -> str:
        return re.sub(r"\d+\.\d\d s", "T s", line)

    lines = text.splitlines()
    for rec in doc["rules"]:
        head = f"{rec['rule']}: {rec['summary']}"
        assert untimed(head) in map(untimed, lines)
        for f in rec.get("files", []):
            assert f"  written {f}" in lines
        for lem in rec["lemma2"]:
            assert any(
                line.startswith(f"  Lemma 2 {lem['embedding']}: ")
                and f"{lem['pairs']} pair(s)" in line
                and (lem["harmful"] == 0) == ("all harmless" in line)
                for line in lines
            )
    # the totals line of the text and the JSON totals: the same rules, the same sums
    total = re.search(r"^(\d+) rules verified in ([\d.]+) s wall \(([\d.]+) s checking", text, re.M)
    assert total and int(total.group(1)) == doc["total"]["rules"] == len(doc["rules"])
    times = re.findall(r"^  time: ([\d.]+) s checking, ([\d.]+) s wall$", text, re.M)
    assert len(times) == len(doc["rules"])
    assert float(total.group(3)) == round(sum(float(c) for c, _w in times), 2)
    assert doc["total"]["checking_seconds"] == round(
        sum(r["checking_seconds"] for r in doc["rules"]), 2
    )


def test_check_out_writes_the_lemma2_witness(run, tmp_path) -> None:
    code, out, _ = run("check", "paper.rules", "--rule", "sew_edges", "--out", "wit")
    assert code == 0
    written = [line.split(" ", 1)[1] for line in out.splitlines() if line.startswith("written ")]
    assert sorted(p.rsplit(".", 1)[1] for p in written) == ["gmap", "png"]
    gm = next(p for p in written if p.endswith(".gmap"))
    assert "sew_edges-overlap-pos-" in gm
    M = gio.read(tmp_path / gm)
    assert M.n == 2 and len(M) == 4
    # the same files as verify writes for the same rule
    run("verify", "paper.rules", "sew_edges", "--max-darts", "4", "--out", "ver")
    assert sorted(p.name for p in (tmp_path / "wit").iterdir()) == sorted(
        p.name for p in (tmp_path / "ver").iterdir() if "overlap" in p.name
    )


def test_check_without_out_writes_nothing_and_says_how(run, tmp_path) -> None:
    code, out, _ = run("check", "paper.rules", "--rule", "sew_edges")
    assert code == 0 and "check --out DIR writes them" in out
    assert list(tmp_path.iterdir()) == []
    code, out, _ = run("check", "paper.rules", "--rule", "red_face")
    assert "--out" not in out


def test_check_json_lists_the_witnesses(run, tmp_path) -> None:
    _code, out, _ = run("check", "paper.rules", "--rule", "face_stretch", "--json", "--out", "w")
    doc = json.loads(out)
    (rec,) = doc["lemma2_witnesses"]["face_stretch"]
    assert rec["embedding"] == "pos" and rec["harmful"] == 4 and rec["pairs"] == 6
    assert all((tmp_path / f).is_file() for f in rec["files"]) and len(rec["files"]) == 2


def test_verify_json_of_an_orbit_rule(run) -> None:
    code, out, _ = run(
        "verify", "modeller2d.orules", "triangulate", "--max-darts", "4", "--max-orbit", "2",
        "--json", "--out", "w",
    )  # fmt: skip
    doc = json.loads(out)
    (rec,) = doc["rules"]
    assert code == rec["exit"] == doc["exit"] == 0
    assert rec["verdict"] == "proved" and rec["undecided"] == 0 and rec["shapes"] > 0
    assert rec["summary"].startswith("triangulate: ") and rec["embedding"] == "proved"


def test_verify_json_of_an_orbit_rule_lists_its_refused_overlaps(run, tmp_path) -> None:
    """sew_a2: proved as applied, its harmful Lemma 2 overlaps listed (with a witness
    file) — the same facts as ``check`` gives."""
    code, out, _ = run(
        "verify", "modeller2d", "sew_a2", "--max-darts", "6", "--max-orbit", "2",
        "--json", "--out", "w", "--no-pictures",
    )  # fmt: skip
    (rec,) = json.loads(out)["rules"]
    assert code == rec["exit"] == 0 and rec["embedding"] == "proved"
    (lem,) = [x for x in rec["lemma2"] if x["embedding"] == "pos"]
    assert lem["harmful"] == 4 and lem["pairs"] == 7 and lem["files"]
    assert all((tmp_path / f).is_file() for f in lem["files"])
    _code, text, _ = run("check", "modeller2d", "--rule", "sew_a2", "--json")
    (crule,) = json.loads(text)["rules"]
    risks = [r for r in crule["overlap"] if r["embedding"] == "pos"]
    # sew_a2's hook orbit <0> has shapes of 1 and 2 darts only: check's 4 darts = verify's 2
    assert len(risks) == lem["pairs"] and sum(r["harmful"] for r in risks) == lem["harmful"]

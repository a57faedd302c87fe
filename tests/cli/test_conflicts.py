"""`gmaprewrite conflicts`: the conflict matrix of a rule file (text, JSON, pictures)."""

import json

from gmaprewrite.cli import main


def test_matrix_text(capsys):
    code = main(["conflicts", "paper.rules", "translate_vertex", "red_face", "--max-darts", "2"])
    out = capsys.readouterr().out
    assert code == 0
    assert "1 = translate_vertex" in out and "2 = red_face" in out
    row1 = next(line for line in out.splitlines() if line.startswith("1 "))
    assert row1.split()[1:] == ["2C", "·"]  # two translations commute; no pair with red_face
    assert "#1 translate_vertex × translate_vertex: kernel overlap" in out


def test_matrix_json_and_pictures(tmp_path, capsys):
    out = tmp_path / "m.svg"
    code = main(
        [
            "conflicts",
            "paper.rules",
            "translate_vertex",
            "fold_edge",
            "--max-darts",
            "2",
            "--json",
            "-o",
            str(out),
        ]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["names"] == ["translate_vertex", "fold_edge"]
    tf = next(
        p for p in data["pairs"] if p["first"] == "translate_vertex" and p["second"] == "fold_edge"
    )
    assert tf["critical_pairs"] and {cp["outcome"] for cp in tf["critical_pairs"]} == {"diverge"}
    assert out.read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "m-translate_vertex-fold_edge-1.svg").exists()


def test_unknown_rule_is_a_bad_input(capsys):
    assert main(["conflicts", "paper.rules", "translate_vertex", "nosuch"]) == 2
    assert "has no rule 'nosuch'" in capsys.readouterr().err


def test_essential(capsys):
    code = main(["conflicts", "paper.rules", "translate_vertex", "--max-darts", "2", "--essential"])
    out = capsys.readouterr().out
    assert code == 0
    row1 = next(line for line in out.splitlines() if line.startswith("1 "))
    assert row1.split()[1:] == ["1C"]  # the orbit overlap; sharing the dart only adds to it
    assert "essential critical pairs by outcome" in out
    assert "#1 translate_vertex × translate_vertex: orbit overlap" in out and "#2" not in out


def test_orbit_rules_are_refused_with_the_way_to_analyse_them(capsys):
    # an orbit-rule file used to reach exit 3 (AttributeError: 'OrbitRule' object has no 'L')
    for argv in (["modeller2d", "sew_a2", "unsew_a2"], ["modeller2d.orules"]):
        code = main(["conflicts", *argv])
        err = capsys.readouterr().err
        assert code == 2, err
        assert "internal error" not in err
        assert "orbit rules are analysed on an unfolding" in err and "unfold_shape" in err


def test_progress_is_silent_when_stderr_is_not_a_terminal(capsys):
    code = main(["conflicts", "paper.rules", "translate_vertex", "red_face", "--max-darts", "2"])
    captured = capsys.readouterr()
    assert code == 0
    assert captured.err == ""  # no "  translate_vertex × red_face" lines in a log or a pipe
    assert "1 = translate_vertex" in captured.out


def _no_enumeration(monkeypatch):
    import gmaprewrite.checks.critical_pairs as cp

    def refuse(*args, **kwargs):
        raise AssertionError("the maps were enumerated before the bound was checked")

    monkeypatch.setattr(cp, "completions", refuse)


def test_an_absurd_bound_is_refused_before_any_work(monkeypatch, capsys):
    # `conflicts FILE --max-darts 100000` used to enumerate forever
    _no_enumeration(monkeypatch)
    code = main(["conflicts", "paper.rules", "--max-darts", "100000"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "internal error" not in err
    line = err.strip()
    assert "--max-darts 100000: above the limit of 9 darts for " in line  # option, limit
    assert "grows about 3–5 times per dart" in line  # why
    assert "give --max-darts 9 or less, or omit it" in line  # the fix
    # the pair named is one whose larger pattern has a single dart (limit 1 + 8)
    assert " × " in line.split("for ", 1)[1]


def test_the_limit_is_the_larger_pattern_plus_the_margin(monkeypatch, capsys):
    from gmaprewrite.checks.critical_pairs import MAX_EXTRA_DARTS

    _no_enumeration(monkeypatch)
    # fold_edge has 2 darts: 2 + 8 = 10 is the limit of the pair
    assert main(["conflicts", "paper.rules", "fold_edge", "--max-darts", "11"]) == 2
    assert f"above the limit of {2 + MAX_EXTRA_DARTS} darts for fold_edge × fold_edge" in (
        capsys.readouterr().err
    )


def test_the_command_words_the_librarys_refusal_and_decides_no_limit_of_its_own(
    monkeypatch, capsys
):
    """One place decides the limit: the command line computed its own refusal beside
    ``check_max_darts``; now it translates the library's LimitError (bound, limit, pair,
    reason) into the option's words."""
    import gmaprewrite.checks.critical_pairs as cp
    from gmaprewrite.errors import LimitError

    def stricter(s1, s2, max_darts, max_extra=cp.MAX_EXTRA_DARTS):
        if max_darts is not None and max_darts > 3:
            raise LimitError(
                "library words", bound=max_darts, limit=3, subject="p × q", reason="a reason"
            )

    _no_enumeration(monkeypatch)
    monkeypatch.setattr(cp, "check_max_darts", stricter)
    code = main(["conflicts", "paper.rules", "translate_vertex", "--max-darts", "5"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.strip() == (
        "gmaprewrite conflicts: error: --max-darts 5: above the limit of 3 darts for p × q: "
        "a reason; give --max-darts 3 or less, or omit it (default: the larger pattern + 2)"
    )


def test_the_library_names_the_pair_of_the_lowest_limit(monkeypatch, capsys):
    # fold_edge × fold_edge is first (limit 10), translate_vertex × translate_vertex the
    # tightest (9): the fix the refusal gives must be one the whole matrix accepts
    _no_enumeration(monkeypatch)
    assert (
        main(["conflicts", "paper.rules", "fold_edge", "translate_vertex", "--max-darts", "11"])
        == 2
    )
    err = capsys.readouterr().err
    assert "limit of 9 darts for translate_vertex × translate_vertex" in err
    assert "give --max-darts 9 or less" in err


def test_ctrl_c_ends_with_one_line_and_exit_130(monkeypatch, capsys):
    import gmaprewrite.checks.critical_pairs as cp

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cp, "conflict_matrix", interrupted)
    for extra in ([], ["--json"]):
        code = main(["conflicts", "paper.rules", "translate_vertex", *extra])
        captured = capsys.readouterr()
        assert code == 130
        assert captured.err == "gmaprewrite conflicts: error: interrupted\n"
        if extra:
            assert json.loads(captured.out)["exit"] == 130


def test_a_file_without_rules_is_no_internal_error(tmp_path, capsys):
    # the up-front bound check took the min of no pairs (exit 3)
    empty = tmp_path / "empty.rules"
    empty.write_text("# no rules\n", encoding="utf-8")
    assert main(["conflicts", str(empty), "--max-darts", "5"]) == 0
    assert "internal error" not in capsys.readouterr().err


def test_a_bad_output_name_is_refused_before_the_matrix_is_computed(tmp_path, capsys, monkeypatch):
    """``-o`` was checked only when the picture was written, after the whole matrix."""
    import gmaprewrite.checks.critical_pairs as cp

    def never(*args, **kwargs):
        raise AssertionError("the matrix was computed before -o was checked")

    monkeypatch.setattr(cp, "conflict_matrix", never)
    for bad, says in (
        ("m.xyz", "unknown output format '.xyz'"),
        ("m.gmap", "conflicts draws the matrix as a picture; give a .pdf .png .svg file name"),
        (str(tmp_path / "missing" / "m.svg"), "does not exist"),
    ):
        code = main(["conflicts", "paper.rules", "translate_vertex", "-o", bad])
        assert code == 2 and says in capsys.readouterr().err, bad


MIXED = """\
rule red2
  dimension 2
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = red]
end

rule blue2
  dimension 2
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = blue]
end

rule red3
  dimension 3
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = red]
end
"""


def test_a_file_mixing_dimensions_is_refused_at_once_with_its_groups(monkeypatch, capsys):
    """`conflicts library` enumerated the 2D pairs for minutes, then failed at the first
    pair across dimensions; now it is refused before any work, naming the groups and
    the option that selects one."""
    _no_enumeration(monkeypatch)
    for extra in ([], ["--json"]):
        code = main(["conflicts", "library", *extra])
        captured = capsys.readouterr()
        assert code == 2, captured.err
        err = captured.err.strip()
        assert "internal error" not in err
        assert "library mixes dimensions: 28 rules of dimension 2 (translate_vertex," in err
        assert "4 rules of dimension 3 (stretch_spring_3d," in err
        assert "never run on one map" in err  # why
        assert "--dim 2 (28 rules, 406 pairs) or --dim 3 (4 rules, 10 pairs)" in err  # fix
        if extra:
            assert json.loads(captured.out)["error"]["type"] == "CommandError"


def test_dim_selects_one_group(tmp_path, capsys):
    f = tmp_path / "mixed.rules"
    f.write_text(MIXED, encoding="utf-8")
    assert main(["conflicts", str(f), "--max-darts", "2"]) == 2
    assert "--dim 2 (2 rules, 3 pairs) or --dim 3 (1 rule, 1 pair)" in capsys.readouterr().err
    assert main(["conflicts", str(f), "--dim", "2", "--max-darts", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["names"] == ["red2", "blue2"] and len(doc["pairs"]) == 3
    assert main(["conflicts", str(f), "--dim", "3", "--max-darts", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["names"] == ["red3"]
    assert [p["critical_pairs"] != [] for p in doc["pairs"]] == [True]  # red3 × red3


def test_dim_and_names_across_groups_are_bad_input(tmp_path, monkeypatch, capsys):
    _no_enumeration(monkeypatch)
    f = tmp_path / "mixed.rules"
    f.write_text(MIXED, encoding="utf-8")
    for argv, says in (
        (["red2", "red3"], "the rules named mix dimensions: 1 rule of dimension 2 (red2); "),
        (["red2", "--dim", "3"], "--dim 3: red2 is a rule of another dimension (2)"),
        (
            ["--dim", "4"],
            "--dim 4: " + str(f) + " has no rule of dimension 4 (its dimensions: "
            "2 (2 rules), 3 (1 rule))",
        ),
    ):
        code = main(["conflicts", str(f), *argv])
        err = capsys.readouterr().err
        assert code == 2 and says in err, err


def test_the_library_refuses_a_matrix_across_dimensions_before_any_work(monkeypatch):
    import pytest

    import gmaprewrite.checks.critical_pairs as cp
    from gmaprewrite.errors import MixedDimensionsError
    from gmaprewrite.schemes.library import load_library

    _no_enumeration(monkeypatch)
    lib = load_library()
    with pytest.raises(MixedDimensionsError, match="dimension 3: stretch_spring_3d") as e:
        cp.conflict_matrix(lib, 2)
    assert e.value.groups == cp.dimension_groups(lib)
    assert set(e.value.groups) == {2, 3}


def _stopped_clock(monkeypatch):
    """Every reading of the conflicts clock is one second after the previous one: each
    pair is past a time-out of 0.5 s at its first map (no real time involved)."""
    import itertools

    import gmaprewrite.checks.critical_pairs as cp

    ticks = itertools.count()
    monkeypatch.setattr(cp, "_clock", lambda: float(next(ticks)))


def test_timeout_leaves_pairs_undecided_and_exits_1(monkeypatch, capsys):
    _stopped_clock(monkeypatch)
    argv = ["conflicts", "paper.rules", "translate_vertex", "red_face", "--max-darts", "2"]
    code = main([*argv, "--timeout", "0.5"])
    captured = capsys.readouterr()
    assert code == 1, captured.err
    row1 = next(line for line in captured.out.splitlines() if line.startswith("1 "))
    assert row1.split()[1:] == ["?", "?"]  # never "·": that would say independent
    assert "? undecided: 3 of 3 pair(s) stopped at the time-out of 0.5 s per pair" in (captured.out)
    assert captured.err.startswith("3 of 3 pair(s) undecided (stopped at --timeout): ")
    code = main([*argv, "--budget", "0.5", "--json"])
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert code == 1 and doc["budget"] == 0.5 and len(doc["undecided"]) == 3
    assert "stopped at --budget" in captured.err


def test_a_generous_timeout_changes_nothing(capsys):
    argv = ["conflicts", "paper.rules", "translate_vertex", "red_face", "--max-darts", "2"]
    assert main(argv) == 0
    plain = capsys.readouterr().out
    assert main([*argv, "--timeout", "600", "--budget", "3600"]) == 0
    assert capsys.readouterr().out == plain


def test_bad_time_limits_are_bad_input(monkeypatch, capsys):
    _no_enumeration(monkeypatch)
    for option in ("--timeout", "--budget"):
        for bad in ("0", "-2", "nan", "inf"):
            code = main(["conflicts", "paper.rules", "translate_vertex", option, bad])
            err = capsys.readouterr().err
            assert code == 2, err
            assert f"error: {option} {float(bad):g}: give a positive finite number" in err

"""Every proof module at a small bound (the CI profile); the full runs are
``python -m proofs.<result> --max-darts N``."""

from __future__ import annotations

import pytest

from proofs import lemma1, lemma2, lemma3, lemma4, theorem1, theorem2, theorem3, theorem4

#: A few schemes that cover every finding of the exhaustive runs (the Lemma 2 and
#: Lemma 3 failures appear on remove_edge and split_colours within 20 maps).
SOME = (
    "translate_vertex",
    "fold_edge",
    "remove_edge",
    "sew_edges",
    "face_stretch",
    "gap:split_colours",
)


def _check(rep) -> None:
    assert rep.ok, rep.table()


def test_theorem1() -> None:
    _check(theorem1.run(8, generated=12))


def test_theorem2() -> None:
    _check(
        theorem2.run(
            8,
            generated=10,
            per_scheme=1,
            names=("translate_vertex", "fold_edge", "remove_edge", "red_face"),
        )
    )


@pytest.mark.parametrize("module", [lemma1, lemma3, lemma4, theorem3])
def test_exhaustive_results(module) -> None:
    _check(module.run(4, limit=20, names=SOME))


def test_lemma2() -> None:
    _check(
        lemma2.run(
            4,
            limit=20,
            names=SOME,
            solver_bound=10,
            solver_names=("translate_vertex", "face_stretch", "sew_edges"),
        )
    )


def test_theorem4() -> None:
    _check(
        theorem4.run(
            10,
            names=(
                "translate_vertex",
                "remove_edge",
                "face_stretch",
                "enlarge_triangle",
                "sew_edges",
            ),
            limit=10,
        )
    )


def test_an_exhaustive_run_out_of_time_fails_and_says_which_schemes() -> None:
    rep = lemma1.run(4, budget=0.0, names=("remove_edge", "fold_edge"))
    assert not rep.ok
    (line,) = rep.failures()
    assert line.got == "budget reached"
    assert "remove_edge" in line.detail and "fold_edge" in line.detail


def test_a_limited_run_calls_itself_a_sample() -> None:
    rep = lemma4.run(4, limit=2, names=("fold_edge",))
    assert "a sample of at most 2 maps" in rep.title
    assert "exhaustive" not in rep.title


def test_progress_reports_every_scheme() -> None:
    seen: list[str] = []
    theorem3.run(4, limit=3, names=("fold_edge", "remove_edge"), progress=seen.append)
    assert [s.split("]")[0] for s in seen] == ["[1/2", "[2/2"]


def test_unknown_scheme_names_are_refused() -> None:
    from gmaprewrite.errors import UnknownNameError

    with pytest.raises(UnknownNameError, match="no_such_rule"):
        lemma3.run(4, names=("no_such_rule",))


def test_the_command_line_refuses_a_bound_below_one(capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        lemma1.main(["--max-darts", "0"])
    assert exc.value.code == 2
    assert "--max-darts must be at least 1" in capsys.readouterr().err


def test_every_case_counts_for_the_extension_existing() -> None:
    rep = lemma1.run(4, limit=3, names=("fold_edge",))
    line = next(x for x in rep.lines if x.subject == "Def 10 (extension exists)")
    assert line.detail.startswith("3 cases in 1 schemes")


def test_an_exhaustive_module_on_the_campaign_runner_equals_the_plain_run(tmp_path) -> None:
    from gmaprewrite.smt.store import ResultStore

    names = ("translate_vertex", "gap:split_colours")
    plain = lemma3.run(4, limit=20, names=names)
    runner = {"scheduler": "serial", "store": tmp_path / "p.sqlite"}
    ran = lemma3.run(4, limit=20, names=names, runner=runner)
    again = lemma3.run(4, limit=20, names=names, runner=runner)  # read from the store
    assert ran.table() == plain.table() == again.table()
    with ResultStore(tmp_path / "p.sqlite") as st:
        assert len(st.rows()) == 2 and [r[3] for r in st.runs()] == [0, 2]


def test_the_proof_command_line_takes_the_runner_options(tmp_path, capsys) -> None:
    db = tmp_path / "p.sqlite"
    argv = ["--max-darts", "4", "--limit", "5", "--names", "translate_vertex"]
    assert lemma1.main([*argv, "--scheduler", "serial", "--store", str(db)]) == 0
    assert "Lemma 1" in capsys.readouterr().out
    from gmaprewrite.smt.store import ResultStore

    with ResultStore(db) as st:
        assert [r.rule for r in st.rows()] == ["py:proofs._exhaustive:tally_job"]

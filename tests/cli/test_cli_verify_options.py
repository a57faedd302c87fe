"""``verify``'s cluster and output options are checked before any work: a missing
``dask.distributed``, an unknown ``--scheduler``, a ``--workers`` that is not a positive
integer and an ``--out`` that is an existing file are bad input (exit 2), not internal
errors (exit 3), hangs or a search that fails at its end."""

from __future__ import annotations

import sys

import pytest

from gmaprewrite.cli import EXIT_BAD_INPUT
from gmaprewrite.errors import OptionalDependencyError, UnknownOptionError
from gmaprewrite.smt.campaign import Job, _client, run_campaign

VERIFY = ("verify", "paper.rules", "red_face", "--max-darts", "4")


@pytest.fixture
def no_distributed(monkeypatch):
    """As if dask.distributed were not installed: importing it fails."""
    monkeypatch.setitem(sys.modules, "distributed", None)


def test_workers_without_distributed_says_what_to_install(run, no_distributed) -> None:
    code, out, err = run(*VERIFY, "--workers", "2")
    assert code == EXIT_BAD_INPUT, err
    assert "internal error" not in err and out == ""
    assert "install gmaprewrite[campaign] (dask.distributed)" in err


def test_scheduler_address_without_distributed_says_what_to_install(run, no_distributed) -> None:
    code, _, err = run(*VERIFY, "--scheduler", "tcp://127.0.0.1:1")
    assert code == EXIT_BAD_INPUT and "install gmaprewrite[campaign]" in err, err


def test_the_campaign_runner_raises_typed_errors(no_distributed) -> None:
    with pytest.raises(OptionalDependencyError, match=r"gmaprewrite\[campaign\]"):
        _client(None, 2)
    with pytest.raises(UnknownOptionError, match="'threads'") as info:
        run_campaign([Job("lib:red_face", "topology", 4)], scheduler="nonsense")
    assert isinstance(info.value, ValueError)  # as before it had a type of its own


def test_census_workers_without_distributed_exits_2(capsys, no_distributed) -> None:
    from proofs.census import main as census

    with pytest.raises(SystemExit) as info:
        census(["--max-nodes", "1", "--workers", "2"])
    assert info.value.code == EXIT_BAD_INPUT
    assert "install gmaprewrite[campaign]" in capsys.readouterr().err


def test_an_unknown_scheduler_names_the_accepted_values(run) -> None:
    code, out, err = run(*VERIFY, "--scheduler", "nonsense")
    assert code == EXIT_BAD_INPUT, err
    assert "internal error" not in err and out == ""
    assert "--scheduler nonsense" in err and "'threads'" in err and "tcp://host:8786" in err


@pytest.mark.parametrize("n", ["0", "-3", "two"])
def test_workers_must_be_a_positive_integer(run, n) -> None:
    # -3 used to hang (a local cluster of -3 workers), 0 to run serially without a word
    code, out, err = run(*VERIFY, "--workers", n)
    assert code == EXIT_BAD_INPUT, err
    assert "--workers" in err and out == ""


def test_out_an_existing_file_is_refused_before_the_search(run, tmp_path) -> None:
    (tmp_path / "afile").write_text("not a folder\n")
    code, out, err = run(*VERIFY, "--out", "afile")
    assert code == EXIT_BAD_INPUT, err
    assert out == ""  # no verdict: refused before the search, as check --out
    assert "--out afile: give a folder" in err


@pytest.mark.parametrize(
    ("args", "said"),
    [
        (("modeller2d", "sew_a2", "--max-orbit", "1000000000"), ("--max-orbit 1000000000", "16")),
        (("modeller2d", "sew_a2", "--max-orbit", "17"), ("--max-orbit 17", "at most 16")),
        (("paper.rules", "red_face", "--max-memory", "1e300"), ("--max-memory 1e+300", "1e+07")),
        (("paper.rules", "red_face", "--max-memory", "-1"), ("--max-memory -1", "positive")),
        (("paper.rules", "red_face", "--max-memory", "nan"), ("--max-memory nan", "positive")),
        (("paper.rules", "red_face", "--workers", "1000000000"), ("--workers 1000000000", "64")),
    ],
)
def test_absurd_bounds_are_refused_up_front(run, tmp_path, args, said) -> None:
    """The option, its limit and the fix, before anything is built (they used to run out
    of memory, overflow the worker's memory limit, or start a billion workers)."""
    code, out, err = run("verify", *args, "--max-darts", "8", "--out", "o")
    assert code == EXIT_BAD_INPUT, err
    assert out == "" and "internal error" not in err
    assert all(s in err for s in said), err
    assert "give" in err or "omit" in err  # the fix
    assert not (tmp_path / "o").exists()


def test_the_orbit_bound_is_the_library_s() -> None:
    import gmaprewrite as gr
    from gmaprewrite.cli import VERIFY_MAX_ORBIT
    from gmaprewrite.errors import ArgumentTypeError
    from gmaprewrite.orbitrules.bounded import MAX_ORBIT

    assert VERIFY_MAX_ORBIT == MAX_ORBIT
    rule = gr.load_rules("modeller2d")["sew_a2"]
    for bad in (MAX_ORBIT + 1, 10**9, 0, 2.5, True):
        with pytest.raises(ArgumentTypeError, match="max_orbit"):
            gr.verify(rule, 8, max_orbit=bad)

"""Every command line of the runner (``python -m gmaprewrite.smt.campaign``, ``python -m
proofs.census``, the ``proofs/`` modules with ``--workers``) answers a missing
``dask.distributed``, an unknown ``--scheduler`` and an address where no scheduler
listens with one line on stderr naming the fix and exit status 2 — not a traceback
(exit 1).  One handler, :func:`gmaprewrite.smt.campaign.runner_errors`, serves them all."""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import pytest

from gmaprewrite.errors import ClusterError, OptionalDependencyError, UnknownOptionError
from gmaprewrite.smt.campaign import Job, _client, run_campaign, runner_errors

ROOT = Path(__file__).resolve().parents[2]


def _campaign(argv):
    from gmaprewrite.smt.campaign import main

    return main(argv)


def _census(argv):
    from proofs.census import main

    return main(["--max-nodes", "1", "--max-darts", "4", *argv])


def _proof(name):
    def run(argv):
        module = __import__(f"proofs.{name}", fromlist=["main"])
        return module.main(["--max-darts", "2", *argv])

    return run


#: every command line that takes --workers/--scheduler, but verify (tests/cli)
ENTRY_POINTS = {
    "smt.campaign": lambda argv: _campaign(["--rules", "red_face", "--bounds", "4", *argv]),
    "proofs.census": _census,
    **{f"proofs.{m}": _proof(m) for m in ("lemma1", "lemma3", "lemma4", "theorem3")},
}


@pytest.fixture
def no_distributed(monkeypatch):
    """As if dask.distributed were not installed: importing it fails."""
    monkeypatch.setitem(sys.modules, "distributed", None)


def _exit_2_one_line(capsys, entry, argv, *needles):
    with pytest.raises(SystemExit) as info:
        ENTRY_POINTS[entry](argv)
    out, err = capsys.readouterr()
    assert info.value.code == 2, err
    assert "Traceback" not in err and out == ""
    assert len(err.strip().splitlines()) == 1, err
    for needle in needles:
        assert needle in err, err
    return err


@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
def test_without_distributed_each_entry_point_says_what_to_install(
    capsys, no_distributed, entry
) -> None:
    _exit_2_one_line(capsys, entry, ["--workers", "2"], "error: install gmaprewrite[campaign]")


@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
def test_an_unknown_scheduler_names_the_accepted_ones_at_each_entry_point(capsys, entry) -> None:
    _exit_2_one_line(
        capsys, entry, ["--scheduler", "nonsense"], "unknown scheduler 'nonsense'", "tcp://"
    )


@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
def test_an_address_without_scheduler_is_one_line_at_each_entry_point(capsys, entry) -> None:
    pytest.importorskip("distributed")
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        _exit_2_one_line(
            capsys,
            entry,
            ["--scheduler", "tcp://127.0.0.1:1"],
            "no Dask scheduler reached at tcp://127.0.0.1:1",
            "dask scheduler",
        )


def test_the_runner_raises_a_typed_cluster_error_for_a_dead_address() -> None:
    pytest.importorskip("distributed")
    import dask

    with (
        dask.config.set({"distributed.comm.timeouts.connect": "1s"}),
        pytest.raises(ClusterError) as info,
    ):
        _client("tcp://127.0.0.1:1", None)
    assert isinstance(info.value, OSError)  # the connection failure it replaces


def test_runner_errors_passes_other_errors_through() -> None:
    # only the runner's input errors are exit 2: a bug stays a traceback
    ap = argparse.ArgumentParser(prog="demo")
    with pytest.raises(ZeroDivisionError), runner_errors(ap):
        _ = 1 / 0
    with pytest.raises(SystemExit), runner_errors(ap):
        raise UnknownOptionError("bad\nscheduler")
    with pytest.raises(SystemExit), runner_errors(ap):
        raise OptionalDependencyError("install it")


def test_a_blocked_import_in_a_fresh_interpreter_gives_exit_2_not_a_traceback() -> None:
    # the module run as a program, dask.distributed blocked before anything imports it
    code = (
        "import sys, runpy; sys.modules['distributed'] = None; "
        "sys.argv = ['campaign', '--rules', 'red_face', '--bounds', '4', '--workers', '2']; "
        "runpy.run_module('gmaprewrite.smt.campaign', run_name='__main__')"
    )
    p = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 2, p.stderr
    assert p.stdout == "" and "Traceback" not in p.stderr
    assert p.stderr.strip().splitlines() == [
        "campaign: error: install gmaprewrite[campaign] (dask.distributed) to use "
        "--workers/--scheduler"
    ]


def test_serial_runs_need_no_distributed(no_distributed) -> None:
    rows = run_campaign([Job("lib:red_face", "topology", 4)], scheduler="serial")
    assert rows[0].verdict == "proved"

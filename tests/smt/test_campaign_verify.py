"""``gmaprewrite verify --workers/--scheduler``: the same verdicts and files as the
one-worker path, the rules run as tasks of the campaign runner's Dask cluster."""

from __future__ import annotations

import os
import re

import pytest

from gmaprewrite.cli import main

if not os.environ.get("CI"):  # a development venv made before dask joined the test extra
    pytest.importorskip("distributed", reason="pip install -e '.[test]'")


def _without_times(text: str) -> str:
    return "\n".join(x for x in text.splitlines() if not re.search(r"\d s\b|time:", x))


@pytest.mark.parametrize("rule,code", [("red_face", 0), ("remove_edge_inconsistent", 1)])
def test_verify_on_dask_says_what_the_plain_run_says(rule, code, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = ["verify", "paper.rules", rule, "--max-darts", "8"]
    assert main([*argv, "--out", "plain"]) == code
    plain = capsys.readouterr().out
    assert main([*argv, "--out", "dask", "--scheduler", "threads", "--workers", "1"]) == code
    dask = capsys.readouterr().out
    assert _without_times(dask.replace("dask", "plain")) == _without_times(plain)
    if code:
        assert sorted(os.listdir("plain")) == sorted(os.listdir("dask")) != []

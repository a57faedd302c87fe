"""The results store: rows appended at once, a killed campaign resumes without losing a
row or redoing a finished job."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from gmaprewrite.smt.campaign import Job, run_campaign
from gmaprewrite.smt.store import ResultStore, StoredRow

ROOT = Path(__file__).resolve().parents[2]


def _jobs(n: int, sleep: float, log: str) -> list[Job]:
    return [
        Job(
            "py:tests.smt._campaign_jobs:slow",
            "call",
            0,
            10.0,
            (("k", k), ("sleep", sleep), ("log", log)),
        )
        for k in range(n)
    ]


def test_serial_campaign_stores_each_row_and_a_rerun_skips_them(tmp_path):
    db = tmp_path / "c.sqlite"
    log = tmp_path / "log"
    jobs = _jobs(4, 0.0, str(log))
    first = run_campaign(jobs, scheduler="serial", store=db)
    assert [r.data()["k"] for r in first] == [0, 1, 2, 3]
    again = run_campaign(jobs, scheduler="serial", store=db)
    assert [r.outcome() for r in again] == [r.outcome() for r in first]
    assert log.read_text().split() == ["0", "1", "2", "3"]  # nothing ran twice
    with ResultStore(db) as st:
        assert len(st.rows()) == 4 and [r[3] for r in st.runs()] == [0, 4]
        assert {r.worker for r in st.rows()} == {"serial"}


def test_a_topology_counterexample_is_written_beside_the_store(tmp_path):
    db = tmp_path / "c.sqlite"
    (row,) = run_campaign([Job("neg:15a", "topology", 8)], scheduler="serial", store=db)
    assert row.verdict == "counterexample"
    text = Path(row.counterexample).read_text()
    assert text.startswith("# counterexample: neg:15a") and "G = " in text
    with ResultStore(db) as st:
        assert st.rows()[0].counterexample == row.counterexample


_SCRIPT = """
import sys
from tests.smt.test_campaign_store import _jobs
from gmaprewrite.smt.campaign import run_campaign
run_campaign(_jobs(20, float(sys.argv[5]), sys.argv[2]), scheduler=sys.argv[3], workers=1,
             store=sys.argv[1], batch=int(sys.argv[4]))
"""


def _rows(db: Path) -> int:
    try:
        with sqlite3.connect(db) as c:
            return c.execute("SELECT count(*) FROM rows").fetchone()[0]
    except sqlite3.OperationalError:  # not created yet
        return 0


def _kill_when(cmd: list[str], env: dict, ready, poll: float = 0.02) -> None:
    """Run *cmd* and SIGKILL it as soon as *ready()* holds (or it ended, or 180 s)."""
    p = subprocess.Popen(cmd, cwd=ROOT, env=env)
    deadline = time.time() + 180
    while not ready() and time.time() < deadline and p.poll() is None:
        time.sleep(poll)
    p.send_signal(signal.SIGKILL)
    p.wait()


@pytest.mark.parametrize(("scheduler", "batch"), [("serial", 1), ("threads", 1), ("threads", 20)])
def test_kill_and_resume_loses_no_row_and_redoes_no_finished_job(scheduler, batch, tmp_path):
    # batch=20: every job in one Dask task, killed half-way; the rows of its finished
    # jobs were sent at once (events), so they are not redone either
    if scheduler != "serial" and not os.environ.get("CI"):
        pytest.importorskip("distributed", reason="pip install -e '.[test]'")
    db = tmp_path / "c.sqlite"
    log = tmp_path / "log"
    # a batch's rows travel as events: its jobs last 0.5 s so that at most one finished
    # job's event can still be in flight at the kill on a loaded machine (0.15 s was
    # short against the event latency under load; the audit of stop 23)
    seconds = 0.15 if batch == 1 else 0.5
    cmd = [sys.executable, "-c", _SCRIPT, str(db), str(log), scheduler, str(batch), str(seconds)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    _kill_when(cmd, env, lambda: _rows(db) >= 10, poll=0.05)
    before = {r.key: r for r in ResultStore(db).rows()}
    assert 10 <= len(before) < 20, "the campaign was not killed half-way"
    subprocess.run(cmd, cwd=ROOT, env=env, check=True, timeout=180)
    with ResultStore(db) as st:
        after = {r.key: r for r in st.rows()}
        assert len(after) == 20  # no row lost
        assert [
            (r, after[k]) for k, r in before.items() if after[k] != r
        ] == []  # finished rows untouched
        run2 = st.runs()[-1][0]
        redone = {k for k, _w, run, _t in st.attempts() if run == run2}
    assert not redone & set(before)  # no finished job started again
    runs = Counter(log.read_text().split())
    assert set(runs) == {str(k) for k in range(20)}
    # only the jobs in flight at the kill ran twice: the one running, and on Dask one
    # whose result had not reached the client yet
    assert sum(c - 1 for c in runs.values()) <= (1 if scheduler == "serial" else 2)


def test_an_error_row_is_redone_by_the_next_run_and_replaced(tmp_path):
    db = tmp_path / "c.sqlite"
    marker = tmp_path / "fixed"
    job = Job(
        "py:tests.smt._campaign_jobs:fails_until", "call", 0, 10.0, (("marker", str(marker)),)
    )
    (first,) = run_campaign([job], scheduler="serial", store=db)
    assert first.verdict == "error" and "not yet" in first.detail
    marker.write_text("")
    (second,) = run_campaign([job], scheduler="serial", store=db)
    (third,) = run_campaign([job], scheduler="serial", store=db)
    assert second.verdict == third.verdict == "proved"
    with ResultStore(db) as st:
        assert [r.verdict for r in st.rows()] == ["proved"] and st.finished_keys() == {job.key}
        assert [r[3] for r in st.runs()] == [0, 0, 1]


def test_a_rule_of_a_rules_file_travels_by_reference(tmp_path):
    from gmaprewrite.schemes.library import load_library
    from gmaprewrite.schemes.rulefile import dump_rules

    path = tmp_path / "mine.rules"
    path.write_text(dump_rules([load_library()["red_face"]]), encoding="utf-8")
    (row,) = run_campaign([Job(f"file:{path}:red_face", "topology", 8)], scheduler="serial")
    (lib,) = run_campaign([Job("lib:red_face", "topology", 8)], scheduler="serial")
    assert row.verdict == lib.verdict == "proved" and row.rule_hash == lib.rule_hash


_LONG = """
import sys
from gmaprewrite.smt.campaign import Job, run_campaign
job = Job("py:tests.smt._campaign_jobs:units", "call", 0, 60.0,
          (("n", 40), ("sleep", 0.1), ("log", sys.argv[2])))
run_campaign([job], scheduler=sys.argv[3], workers=1, store=sys.argv[1],
             checkpoint_every=float(sys.argv[4]))
"""


def _units_done(log: Path) -> list[int]:
    return [int(x) for x in log.read_text().split()] if log.exists() else []


def _saved(db: Path) -> int:
    """The next unit of the job's last checkpoint in the store (0: none yet)."""
    try:
        with sqlite3.connect(db) as c:
            got = c.execute("SELECT state FROM checkpoints").fetchone()
    except sqlite3.OperationalError:  # not created yet
        return 0
    return json.loads(got[0])["next"] if got else 0


@pytest.mark.parametrize("scheduler", ["serial", "threads"])
def test_a_job_killed_mid_way_continues_from_its_last_checkpoint(scheduler, tmp_path):
    if scheduler != "serial" and not os.environ.get("CI"):
        pytest.importorskip("distributed", reason="pip install -e '.[test]'")
    db = tmp_path / "c.sqlite"
    log = tmp_path / "log"
    cmd = [sys.executable, "-c", _LONG, str(db), str(log), scheduler, "0"]  # save each unit
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    _kill_when(cmd, env, lambda: _saved(db) >= 10)
    killed = _units_done(log)
    with ResultStore(db) as st:
        assert st.rows() == [], "the job finished before the kill"
        ((state, seconds),) = st.checkpoints().values()
    saved = json.loads(state)["next"]
    assert 10 <= saved <= len(killed) < 40 and seconds > 0
    if scheduler == "serial":  # saved at once after each unit: only the one running is lost
        assert len(killed) - saved <= 1
    subprocess.run(cmd, cwd=ROOT, env=env, check=True, timeout=180)
    # the rerun continued from the checkpoint: the units before it did not run again
    assert _units_done(log)[len(killed) :] == list(range(saved, 40))
    with ResultStore(db) as st:
        (row,) = st.rows()
        assert st.checkpoints() == {}  # the row replaced it
        assert json.loads(row.payload) == {"total": sum(i * i for i in range(40))}
        assert row.seconds >= seconds  # the work before the kill is counted
        assert [r for _k, _w, r, _t in st.attempts()] == [1, 2]


def test_without_checkpoints_the_job_is_redone_whole(tmp_path):
    # the same job with checkpoint_every larger than the job: nothing saved, redone whole
    db = tmp_path / "c.sqlite"
    log = tmp_path / "log"
    cmd = [sys.executable, "-c", _LONG, str(db), str(log), "serial", "1e9"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    _kill_when(cmd, env, lambda: len(_units_done(log)) >= 10)
    killed = len(_units_done(log))
    with ResultStore(db) as st:
        assert st.checkpoints() == {}
    subprocess.run(cmd, cwd=ROOT, env=env, check=True, timeout=180)
    assert _units_done(log)[killed:] == list(range(40))


def test_a_checkpoint_of_a_finished_job_is_not_kept(tmp_path):
    with ResultStore(tmp_path / "c.sqlite") as st:
        st.save_checkpoint("k", 1, '{"next": 3}', 1.0)
        assert st.checkpoints() == {"k": ('{"next": 3}', 1.0)}
        st.record(StoredRow("k", "py:m:f", "", "call", 0, "error", 0.5, run=1))
        assert "k" in st.checkpoints()  # an error row is redone: it may resume
        st.record(StoredRow("k", "py:m:f", "", "call", 0, "proved", 2.0, run=2))
        st.save_checkpoint("k", 2, '{"next": 9}', 3.0)  # late, after the row
        assert st.checkpoints() == {}

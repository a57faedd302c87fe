"""Campaigns on a local Dask cluster: the rows equal the serial run's, and a worker
killed under a job is retried on another worker and recorded."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from gmaprewrite.smt.campaign import (
    CHECKPOINT_METADATA,
    Job,
    library_jobs,
    run_campaign,
    run_job,
)
from gmaprewrite.smt.store import ResultStore

if os.environ.get("CI"):  # CI installs the test extra: dask must be there
    import distributed
else:  # a development venv made before dask joined the test extra
    distributed = pytest.importorskip("distributed", reason="pip install -e '.[test]'")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def _jobs() -> list[Job]:
    opts = (("method", "bounded"),)  # no time-dependent unbounded attempt
    jobs = [Job(j.ref, j.check, j.bound, 30.0, opts) for j in library_jobs(("topology",), (6,))]
    jobs += [Job(f"neg:{f}", "topology", 8, 30.0, opts) for f in ("15a", "16a", "16b")]
    jobs.append(Job("lib:no_such_rule", "topology", 6))  # an error row, the same in both
    return jobs


@pytest.mark.parametrize("batch", [1, 3])
def test_local_cluster_campaign_equals_the_serial_run(batch, client, tmp_path):
    jobs = _jobs()
    serial = run_campaign(jobs, scheduler="serial")
    ticks: list[str] = []
    dask = run_campaign(
        jobs, scheduler=client, store=tmp_path / "c.sqlite", progress=ticks.append, batch=batch
    )
    assert [r.outcome() for r in dask] == [r.outcome() for r in serial]
    assert {r.verdict for r in serial} >= {"proved", "counterexample", "error"}
    assert all(r.worker.startswith("tcp://") for r in dask)
    assert len(ticks) == len(jobs) and ticks[-1].done == ticks[-1].total == len(jobs)
    with ResultStore(tmp_path / "c.sqlite") as st:
        assert len(st.rows()) == len(jobs)
        assert len(st.attempts()) == len(jobs)  # one start each: nothing died
    # counterexamples come back as text and are written by the client beside its store
    cex = [r for r in dask if r.verdict == "counterexample"]
    assert cex and all(r.counterexample_text == "" for r in cex)
    for r in cex:
        path = Path(r.counterexample)
        assert path.parent == tmp_path / "c.sqlite.counterexamples"
        assert path.read_text().startswith(f"# counterexample: {r.rule}")


def test_a_task_keeps_its_counterexample_as_text_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    row = run_job(Job("neg:15a", "topology", 8), None, keep_text=True)
    assert row.verdict == "counterexample" and row.counterexample == ""
    assert row.counterexample_text.startswith("# counterexample: neg:15a")
    assert list(tmp_path.iterdir()) == []


def test_a_worker_killed_mid_job_is_retried_and_recorded(client, tmp_path):
    marker = tmp_path / "died"
    job = Job("py:tests.smt._campaign_jobs:die_once", "call", 0, 10.0, (("marker", str(marker)),))
    others = [
        Job("py:tests.smt._campaign_jobs:slow", "call", 0, 10.0, (("k", k), ("sleep", 0.2)))
        for k in range(4)
    ]
    db = tmp_path / "c.sqlite"
    # the others first: the dying worker has finished some of them when it dies
    rows = run_campaign([*others, job], scheduler=client, store=db)
    assert marker.exists()  # the first start did kill its worker
    assert [r.verdict for r in rows] == ["proved"] * 5  # no gap
    assert rows[-1].attempt == 2 and rows[-1].detail == "second start"
    with ResultStore(db) as st:
        starts = st.attempts(job.key)
        assert len(starts) == 2 and starts[0][1] != starts[1][1]  # two workers
        assert {r.key: r for r in st.rows()}[job.key].attempt == 2
        # results already read are not recomputed when their worker dies
        assert all(len(st.attempts(o.key)) == 1 for o in others)
    client.wait_for_workers(2, timeout=60)  # the nanny restarted it


def test_a_job_retried_after_its_worker_died_starts_from_its_latest_checkpoint(client, tmp_path):
    """The retry of a task whose worker died began again from the checkpoint its run
    began with (none here: unit 0); now it asks the scheduler for the latest one its
    first start published (unit 7), so only the work after it is done again."""
    marker = tmp_path / "starts"
    job = Job(
        "py:tests.smt._campaign_jobs:units_dying_once",
        "call",
        0,
        30.0,
        (("n", 12), ("marker", str(marker)), ("die_at", 7)),
    )
    db = tmp_path / "c.sqlite"
    (row,) = run_campaign([job], scheduler=client, store=db, checkpoint_every=0.0)
    assert row.verdict == "proved" and row.attempt == 2
    assert marker.read_text().split() == ["0", "7"]  # the second start began at unit 7
    assert json.loads(row.payload) == {"total": sum(i * i for i in range(12))}
    with ResultStore(db) as st:
        assert st.checkpoints() == {}  # the row replaced the checkpoint
    # the campaign's checkpoints on the scheduler are dropped at its end
    folder = client.get_metadata([CHECKPOINT_METADATA], default={})
    assert folder and all(v is None for v in folder.values())
    client.wait_for_workers(2, timeout=60)  # the nanny restarted it


def test_a_lost_cluster_gives_lost_rows_not_an_exception(tmp_path):
    import threading

    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None, silence_logs=50
    )
    c = distributed.Client(cluster)
    jobs = [
        Job("py:tests.smt._campaign_jobs:slow", "call", 0, 10.0, (("k", k), ("sleep", 0.3)))
        for k in range(12)
    ]
    threading.Timer(1.5, cluster.close).start()
    try:
        rows = run_campaign(jobs, scheduler=c, store=tmp_path / "c.sqlite")
    finally:
        c.close()
    verdicts = {r.verdict for r in rows}
    assert "lost" in verdicts and verdicts <= {"proved", "lost"}
    with ResultStore(tmp_path / "c.sqlite") as st:  # the finished ones are kept
        assert len(st.rows()) == sum(r.verdict == "proved" for r in rows)

"""Campaigns: many rules × checks × bounds on Dask, resumable, with a summary table.

A :class:`Job` names its rule by a *reference* string, resolved in the worker process
(rules hold algebras of Python callables, which need not pickle):

- ``"lib:<name>"`` — a rule of the shipped library (:func:`~gmaprewrite.schemes.library.load_library`);
- ``"neg:<figure>"`` — a negative example (:data:`~gmaprewrite.examples.negative.NEGATIVE_EXAMPLES`),
  ``"neg:gap"`` the Lemma 3 gap;
- ``"file:<path>:<name>"`` — the scheme *name* of a ``.rules`` file (read by each
  worker: the path must be valid there);
- ``"py:<module>:<function>"`` — any zero-argument function returning a rule, a scheme,
  or a :class:`~gmaprewrite.examples.negative.NegativeExample`.

Checks: ``"topology"`` (Thm 1's conclusion), ``"embedding"`` (Thm 2's / Thm 4's),
``"nonoverlap"`` (Thm 4's, on non-overlapping kernel matches only), ``"overlap"``
(:func:`~gmaprewrite.smt.overlap.find_overlap`), and ``"call"``: the reference
``"py:<module>:<function>"`` is called with the job's options as keyword arguments
and returns a mapping with ``verdict``, ``detail`` and ``payload`` (any JSON value) —
how the census (:mod:`proofs.census`) runs batches of rules as jobs.

Where the jobs run (``scheduler`` of :func:`run_campaign`):

- ``None`` or ``"processes"`` — a Dask ``LocalCluster`` of one single-threaded worker
  process per core (``workers=`` to choose);
- ``"threads"`` — a ``LocalCluster`` of workers in this process (one thread each);
- ``"serial"`` — no Dask, one job after the other in this process;
- an address such as ``"tcp://host:8786"`` — an existing Dask cluster (``dask
  scheduler`` / ``dask worker``, or any deployment of ``dask.distributed``); its
  workers need gmaprewrite installed;
- a ``distributed.Client`` — used as it is.

With ``store=`` (a path or a :class:`~gmaprewrite.smt.store.ResultStore`) each finished
job is appended at once, the starts of jobs on workers are recorded (a worker that
dies under a job leaves two starts; Dask reruns the job on another worker), and a
restarted campaign skips what the store has.  Progress goes to a ``progress``
callable, one line per finished job (a :class:`Tick`, a ``str`` that also carries
``done``, ``total`` and the ``row``); the library prints nothing.  From the command
line progress is a bar on a terminal (:mod:`gmaprewrite.smt.progress`)::

    python -m gmaprewrite.smt.campaign --bounds 8 16 32 --checks topology embedding \\
        --workers 2 --store campaign.sqlite

Examples
--------
>>> rows = run_campaign([Job("lib:red_face", "topology", 8)], scheduler="serial")
>>> rows[0].verdict
'proved'
>>> print(summary_table(rows).splitlines()[0])
rule      check     bound  verdict  seconds  detail
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import importlib
import inspect
import json
import os
import time
import uuid
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ClusterError, OptionalDependencyError, UnknownOptionError
from .report import plot_campaign
from .store import ResultStore, StoredRow, job_key, read_rows

__all__ = [
    "Checkpoint",
    "Job",
    "Row",
    "Tick",
    "library_jobs",
    "main",
    "resolve",
    "run_campaign",
    "run_job",
    "runner_errors",
    "summary_table",
]

#: the Dask event topic of job starts
START_TOPIC = "gmaprewrite-campaign-start"
#: the Dask event topic of the checkpoints of running jobs
CHECKPOINT_TOPIC = "gmaprewrite-campaign-checkpoint"
#: the Dask event topic of the rows of jobs finished inside a batch (``batch=``)
ROW_TOPIC = "gmaprewrite-campaign-row"
#: seconds between two saved checkpoints of a job (the most of its work a kill loses)
CHECKPOINT_EVERY = 1.0


@dataclass(frozen=True)
class Job:
    """One check of one rule at one bound.

    ``timeout`` is the solver's budget; the campaign gives the task as a whole
    ``2 × timeout + 30`` seconds before it records it as timed out."""

    ref: str
    check: str = "topology"
    bound: int = 16
    timeout: float = 120.0
    options: tuple[tuple[str, Any], ...] = field(default=())

    @property
    def key(self) -> str:
        """Its identity in a results store (:func:`~gmaprewrite.smt.store.job_key`)."""
        return job_key(self.ref, self.check, self.bound, self.options)


@dataclass(frozen=True)
class Row:
    """The outcome of a :class:`Job` (``verdict`` is ``proved``, ``counterexample``,
    ``unknown``, ``error``, or ``lost`` when every worker that ran it died).

    ``bound`` is the job's; a bound below the darts of the rule's L is raised to
    ``|L|`` by the search (below it no map matches and nothing would be checked) and
    ``detail`` then starts with ``N raised to …``.  A non-positive bound is an
    ``error`` row.  ``worker`` and ``attempt`` say where it finished and how many starts
    it took; ``counterexample`` is the path of the written counterexample (campaigns
    with a store); ``payload`` the JSON text of a ``"call"`` job's payload.
    """

    rule: str
    check: str
    bound: int
    verdict: str
    seconds: float
    detail: str = ""
    rule_hash: str = ""
    counterexample: str = ""
    worker: str = ""
    attempt: int = 1
    payload: str = ""
    #: a Dask task's counterexample, written by the client beside its store
    counterexample_text: str = field(default="", repr=False)

    def outcome(self) -> tuple[str, str, int, str, str, str]:
        """What two runs of the same job must agree on (not times, not workers)."""
        return (self.rule, self.check, self.bound, self.verdict, self.detail, self.payload)

    def data(self) -> Any:
        """The decoded payload (``None`` if empty)."""
        return json.loads(self.payload) if self.payload else None


class Tick(str):
    """A progress line that also carries ``done``, ``total`` and the finished ``row``."""

    done: int
    total: int
    row: Row | None

    def __new__(cls, text: str, done: int, total: int, row: Row | None = None) -> Tick:
        t = super().__new__(cls, text)
        t.done, t.total, t.row = done, total, row
        return t


class Checkpoint:
    """The ``checkpoint`` argument of a ``call`` job whose function has a parameter of
    that name: how a long job saves its progress, so that a killed campaign, restarted,
    continues the job from there instead of redoing it whole.

    ``state`` is what an earlier start of the job saved last (``None`` on its first
    start, or when nothing was saved): the function continues from it.  The function
    calls ``checkpoint(make_state)`` after each unit of its work (as often as it likes);
    at most once every ``every`` seconds :meth:`__call__` saves ``make_state()``, a JSON
    value that must let the function continue exactly where it was (the counts so far
    and the next unit).  So a kill loses at most ``every`` seconds of the job, plus its
    unit in progress.  ``seconds`` is the job's work before this start (its row's
    seconds count it).  The campaign's store keeps the last state of each unfinished
    job (table ``checkpoints``, :class:`~gmaprewrite.smt.store.ResultStore`); on a
    Dask worker the state travels to the client as an event, like a job's start, and
    is kept on the scheduler too, so that a retry after the worker died starts from the
    latest state rather than from the one the run began with.

    Examples
    --------
    >>> saved = []
    >>> def count_to(n, checkpoint):
    ...     i = checkpoint.state or 0
    ...     while i < n:
    ...         i += 1                      # one unit of work
    ...         checkpoint(lambda: i)
    ...     return i
    >>> count_to(3, Checkpoint(None, lambda st, sec: saved.append(st), every=0.0)), saved
    (3, [1, 2, 3])
    >>> count_to(5, Checkpoint(2, lambda st, sec: saved.append(st), every=0.0)), saved[3:]
    (5, [3, 4, 5])
    """

    def __init__(
        self,
        state: Any = None,
        sink: Callable[[Any, float], None] | None = None,
        *,
        seconds: float = 0.0,
        every: float = CHECKPOINT_EVERY,
    ) -> None:
        self.state = state
        self.seconds = seconds
        self.every = every
        self.saves = 0
        self._sink = sink
        self._t0 = self._last = time.perf_counter()

    def __call__(self, make_state: Callable[[], Any]) -> None:
        """Save ``make_state()`` if the last save is ``every`` seconds old."""
        now = time.perf_counter()
        if self._sink is None or now - self._last < self.every:
            return
        self._last = now
        self.saves += 1
        self._sink(make_state(), self.seconds + now - self._t0)


def _takes_checkpoint(fn: Callable[..., Any]) -> bool:
    try:
        return "checkpoint" in inspect.signature(fn).parameters
    except (TypeError, ValueError):  # a builtin without a signature
        return False


def resolve(ref: str) -> tuple[Any, int | None, tuple[Any, ...]]:
    """The rule (or scheme), its dimension and embeddings for a reference string."""
    kind, _, rest = ref.partition(":")
    if kind == "lib":
        from ..schemes.library import load_library

        s = load_library()[rest]
        return s, s.dimension, tuple(s.embeddings)
    if kind == "neg":
        from ..examples import negative

        ex = negative.lemma3_gap() if rest == "gap" else negative.NEGATIVE_EXAMPLES[rest]()
        return ex.rule, ex.dimension, tuple(ex.embeddings)
    if kind == "file":
        from ..schemes.rulefile import load_rules_file

        path, _, name = rest.rpartition(":")
        s = load_rules_file(path)[name]
        return s, s.dimension, tuple(s.embeddings)
    if kind == "py":
        obj = _function(rest)()
        if hasattr(obj, "rule") and hasattr(obj, "dimension"):
            return obj.rule, obj.dimension, tuple(obj.embeddings)
        return obj, getattr(obj, "dimension", None), tuple(getattr(obj, "embeddings", ()))
    raise ValueError(f"unknown rule reference {ref!r}: use lib:, neg:, file: or py:")


def _function(rest: str) -> Callable[..., Any]:
    mod, _, fn = rest.rpartition(":")
    return getattr(importlib.import_module(mod), fn)


def _rule_hash(rule: Any) -> str:
    try:
        text = repr(getattr(rule, "rule", rule))
    except Exception:  # a rule without a usable repr: hash its type
        text = type(rule).__qualname__
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def run_job(
    job: Job,
    cex_dir: str | Path | None = None,
    *,
    keep_text: bool = False,
    checkpoint: Checkpoint | None = None,
) -> Row:
    """Run one job (in the current process); a counterexample is written to
    ``cex_dir/<key>.txt`` if *cex_dir* is given, or kept in the row's
    ``counterexample_text`` with *keep_text* (a Dask task: the client writes it, so
    that a remote worker needs no access to the store's directory).

    A ``call`` job whose function takes a ``checkpoint`` gets *checkpoint* (or one
    that saves nothing); the row's seconds then count its work before this start."""
    from .overlap import find_overlap
    from .search import find_counterexample

    t0 = time.perf_counter()
    try:
        if job.check == "call":
            kind, _, rest = job.ref.partition(":")
            if kind != "py":
                raise ValueError(
                    f"a 'call' job needs a py:<module>:<function> reference, not {job.ref!r}"
                )
            fn = _function(rest)
            kw = dict(job.options)
            before = 0.0
            if _takes_checkpoint(fn):
                kw["checkpoint"] = checkpoint if checkpoint is not None else Checkpoint()
                before = kw["checkpoint"].seconds
            out = fn(**kw)
            return Row(
                job.ref,
                job.check,
                job.bound,
                str(out["verdict"]),
                before + time.perf_counter() - t0,
                str(out.get("detail", "")),
                payload=json.dumps(out.get("payload"), sort_keys=True),
            )
        rule, dim, embs = resolve(job.ref)
        opts = dict(job.options)
        if job.check == "overlap":
            v = find_overlap(rule, job.bound, timeout=job.timeout, **opts)
        elif job.check == "nonoverlap":
            v = find_counterexample(
                rule,
                job.bound,
                dim,
                check="embedding",
                nonoverlap=True,
                timeout=job.timeout,
                **opts,
            )
        else:
            v = find_counterexample(
                rule,
                job.bound,
                dim,
                check=job.check,
                embeddings=embs or None,
                timeout=job.timeout,
                **opts,
            )
        detail = ""
        path = text = ""
        if v.kind == "counterexample":
            detail = f"{v.darts} darts; {v.violations[0].condition}" if v.violations else ""
            if cex_dir is not None:
                path = _write_counterexample(Path(cex_dir) / f"{job.key}.txt", job, v)
            elif keep_text:
                text = _counterexample_text(job, v)
        elif v.kind == "proved":
            detail = v.method + ("" if v.bound is not None else " (every size)")
        else:
            detail = v.reason[:60]
        searched = getattr(v, "bound", None)
        if searched is not None and searched != job.bound:
            # the bound was below |L| (nothing would be checked): raised to |L|
            detail = f"N raised to {searched} = |L|; {detail}"
        return Row(
            job.ref,
            job.check,
            job.bound,
            v.kind,
            time.perf_counter() - t0,
            detail,
            rule_hash=_rule_hash(rule),
            counterexample=path,
            counterexample_text=text,
        )
    except Exception as exc:  # a campaign reports, it does not stop
        return Row(
            job.ref,
            job.check,
            job.bound,
            "error",
            time.perf_counter() - t0,
            f"{type(exc).__name__}: {exc}"[:80],
        )


def _counterexample_text(job: Job, v: Any) -> str:
    lines = [
        f"# counterexample: {job.ref} {job.check} N={job.bound}",
        *(f"# {x}" for x in v.violations),
        f"G = {v.G!r}",
        f"match = {dict(v.match.node_map) if hasattr(v.match, 'node_map') else v.match!r}",
    ]
    return "\n".join(lines) + "\n"


def _write_text(path: Path, text: str) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return str(path)


def _write_counterexample(path: Path, job: Job, v: Any) -> str:
    return _write_text(path, _counterexample_text(job, v))


#: a checkpoint handed to a task: ``(state as JSON text, seconds)``, or ``None``
Resume = tuple[str, float] | None

#: the scheduler's metadata folder of the checkpoints of running jobs,
#: ``[CHECKPOINT_METADATA, tag, key] = (state as JSON text, seconds)``: a task retried
#: after its worker died starts from there (the latest), not from the checkpoint its
#: run began with; the campaign drops its folder at its end
CHECKPOINT_METADATA = "gmaprewrite-campaign-checkpoints"


def _latest_checkpoint(worker: Any, tag: str, job: Job, resume: Resume) -> Resume:
    """The newest checkpoint of *job* in this campaign (*tag*): the one an earlier start
    published on the scheduler before its worker died, else *resume*.  One round trip
    to the scheduler (about 0.6 ms median, 4 ms p90 at load 3.5), asked only by jobs
    that take a checkpoint (a job without one has nothing to resume)."""
    if not _job_takes_checkpoint(job):
        return resume
    from distributed.utils import sync

    try:
        got = sync(
            worker.loop,
            worker.scheduler.get_metadata,
            keys=[CHECKPOINT_METADATA, tag, job.key],
            default=None,
        )
    except Exception:  # the scheduler cannot say (gone, or an old one): as before
        return resume
    if got is None or (resume is not None and float(got[1]) < resume[1]):
        return resume
    return (str(got[0]), float(got[1]))


def _publish_checkpoint(worker: Any, tag: str, key: str, text: str, seconds: float) -> None:
    """Keep *key*'s latest checkpoint on the scheduler for a retry (at most once every
    ``every`` seconds per running job: one small message)."""
    from distributed.utils import sync

    with contextlib.suppress(Exception):  # a retry then starts from an older checkpoint
        sync(
            worker.loop,
            worker.scheduler.set_metadata,
            keys=[CHECKPOINT_METADATA, tag, key],
            value=[text, seconds],
        )


def _job_takes_checkpoint(job: Job) -> bool:
    kind, _, rest = job.ref.partition(":")
    if job.check != "call" or kind != "py":
        return False
    try:
        return _takes_checkpoint(_function(rest))
    except Exception:  # run_job reports the bad reference in the job's row
        return False


def _task(
    job: Job,
    resume: Resume,
    run: int,
    cex_dir: str | None,
    tag: str = "",
    every: float = CHECKPOINT_EVERY,
) -> Row:
    """A job as a Dask task: its start is logged on the scheduler (so a retry after a
    worker died is visible; *tag* names the campaign: several may share a cluster),
    its checkpoints too, as events for the store and as the scheduler's metadata for a
    retry: *resume* is the checkpoint the run began with, and a start after a worker
    died takes the latest one instead (:func:`_latest_checkpoint`); its row says which
    worker finished it."""
    from distributed import get_worker

    w = get_worker()
    msg = {"key": job.key, "run": run, "tag": tag, "worker": w.address, "t": time.time()}
    w.log_event(START_TOPIC, msg)
    resume = _latest_checkpoint(w, tag, job, resume)

    def save(state: Any, seconds: float) -> None:
        text = json.dumps(state)
        w.log_event(
            CHECKPOINT_TOPIC,
            {"key": job.key, "run": run, "tag": tag, "state": text, "seconds": seconds},
        )
        _publish_checkpoint(w, tag, job.key, text, seconds)

    cp = _checkpoint(resume, save, every)
    row = run_job(job, None, keep_text=cex_dir is not None, checkpoint=cp)
    return _with(row, worker=w.address)


def _checkpoint(resume: Resume, sink: Callable[[Any, float], None], every: float) -> Checkpoint:
    state, seconds = (None, 0.0) if resume is None else (json.loads(resume[0]), resume[1])
    return Checkpoint(state, sink, seconds=seconds, every=every)


def _batch_task(
    jobs: list[Job],
    resumes: list[Resume],
    run: int,
    cex_dir: str | None,
    tag: str = "",
    every: float = CHECKPOINT_EVERY,
) -> list[Row]:
    """Several jobs as one Dask task (``batch=``): fewer messages per job when jobs
    are short and the scheduler is slow to hand tasks out (a loaded machine).  Each
    job's row is also sent to the client as an event the moment the job ends, so that
    the store keeps it even if the task dies before its end (its later jobs)."""
    from dataclasses import asdict

    from distributed import get_worker

    rows = []
    for job, r in zip(jobs, resumes):
        row = _task(job, r, run, cex_dir, tag, every)
        rows.append(row)
        if len(rows) < len(jobs):  # the last row comes with the task's result anyway
            get_worker().log_event(ROW_TOPIC, {"key": job.key, "tag": tag, "row": asdict(row)})
    return rows


def _with(row: Row, **kw: Any) -> Row:
    from dataclasses import replace

    return replace(row, **kw)


def _stored(job: Job, row: Row, run: int) -> StoredRow:
    return StoredRow(
        job.key,
        row.rule,
        row.rule_hash,
        row.check,
        row.bound,
        row.verdict,
        row.seconds,
        row.detail,
        row.counterexample,
        row.worker,
        row.attempt,
        run,
        0.0,
        row.payload,
    )


def _row(s: StoredRow) -> Row:
    return Row(
        s.rule,
        s.check,
        s.bound,
        s.verdict,
        s.seconds,
        s.detail,
        s.rule_hash,
        s.counterexample,
        s.worker,
        s.attempt,
        s.payload,
    )


def run_campaign(
    jobs: Sequence[Job],
    *,
    scheduler: Any = None,
    workers: int | None = None,
    store: str | Path | ResultStore | None = None,
    progress: Callable[[str], None] | None = None,
    processes: int | None = None,
    batch: int = 1,
    checkpoint_every: float = CHECKPOINT_EVERY,
) -> list[Row]:
    """Run *jobs* (module docstring: where, how the store and progress work); rows in
    job order, those the store already had included.

    Resume granularity: with a store, a killed campaign loses the jobs that were
    running, whole — unless a job saves checkpoints (a ``call`` job whose function takes
    a ``checkpoint``: :class:`Checkpoint`, e.g. the census's): its last state, at most
    *checkpoint_every* seconds old, is kept in the store and the rerun continues the
    job from it.

    ``batch=k`` runs k jobs per Dask task (each row is sent to the client as an event
    when its job ends and stored at once, as without batches; a time-out covers the
    whole task): for many short jobs on a loaded machine, where handing out a task
    costs more than the job.

    ``processes=1`` is the old spelling of ``scheduler="serial"`` (``processes=k``
    of ``workers=k``).  A job whose workers all died is a ``lost`` row, not stored (the
    next run redoes it); a task past its time (``2 × timeout + 30`` s from its start)
    is an ``unknown`` row, stored.
    """
    jobs = list(jobs)
    if processes is not None:
        if processes <= 1 and scheduler is None:
            scheduler = "serial"
        workers = workers or processes
    st = store if isinstance(store, ResultStore) or store is None else ResultStore(store)
    own_store = st is not None and not isinstance(store, ResultStore)
    try:
        return _run(jobs, scheduler, workers, st, progress, max(1, int(batch)), checkpoint_every)
    finally:
        if own_store and st is not None:
            st.close()


def _run(
    jobs: list[Job],
    scheduler: Any,
    workers: int | None,
    st: ResultStore | None,
    progress: Callable[[str], None] | None,
    batch: int = 1,
    every: float = CHECKPOINT_EVERY,
) -> list[Row]:
    rows: list[Row | None] = [None] * len(jobs)
    index: dict[str, list[int]] = {}
    for k, job in enumerate(jobs):
        index.setdefault(job.key, []).append(k)
    done_before: dict[str, StoredRow] = {}
    if st is not None:
        done_before = {r.key: r for r in st.rows() if r.key in index and r.verdict != "error"}
    todo = [key for key in index if key not in done_before]
    resumes: dict[str, tuple[str, float]] = {}
    if st is not None and todo:
        resumes = st.checkpoints()
    for key, s in done_before.items():
        for k in index[key]:
            rows[k] = _row(s)
    run = st.begin_run(jobs=len(index), skipped=len(done_before)) if st is not None else 0
    cex_dir = None if st is None or st.path == ":memory:" else st.path + ".counterexamples"
    t0 = time.perf_counter()
    done = [len(done_before)]
    total = len(index)

    def finish(key: str, row: Row, *, keep: bool = True) -> None:
        job = jobs[index[key][0]]
        if st is not None and keep:
            st.record(_stored(job, row, run))
        for k in index[key]:
            rows[k] = row
        done[0] += 1
        if progress is not None:
            progress(
                Tick(
                    f"[{done[0]}/{total} {time.perf_counter() - t0:6.1f} s] {row.rule} "
                    f"{row.check} N={row.bound}: {row.verdict} ({row.seconds:.2f} s)",
                    done[0],
                    total,
                    row,
                )
            )

    if not todo:
        return rows  # type: ignore[return-value]
    if scheduler == "serial":
        for key in todo:
            job = jobs[index[key][0]]
            sink = None
            if st is not None:
                st.record_start(key, "serial", run, time.time())

                def sink(state: Any, seconds: float, key: str = key) -> None:
                    st.save_checkpoint(key, run, json.dumps(state), seconds)

            cp = _checkpoint(resumes.get(key), sink or (lambda _s, _t: None), every)
            finish(key, _with(run_job(job, cex_dir, checkpoint=cp), worker="serial"))
        return rows  # type: ignore[return-value]
    _run_dask(
        [(key, jobs[index[key][0]]) for key in todo],
        scheduler,
        workers,
        st,
        run,
        cex_dir,
        finish,
        batch,
        resumes,
        every,
    )
    return rows  # type: ignore[return-value]


def _client(scheduler: Any, workers: int | None) -> tuple[Any, Callable[[], None]]:
    """A Dask client for *scheduler* and how to close what was opened for it.

    An unknown *scheduler* raises :class:`~gmaprewrite.errors.UnknownOptionError`, a
    missing ``dask.distributed`` :class:`~gmaprewrite.errors.OptionalDependencyError`
    (both before a cluster starts), an address where no scheduler answers
    :class:`~gmaprewrite.errors.ClusterError`."""
    if (
        isinstance(scheduler, str)
        and scheduler not in ("processes", "threads")
        and ("://" not in scheduler)
    ):
        raise UnknownOptionError(
            f"unknown scheduler {scheduler!r}: use None, 'processes', 'threads', 'serial', "
            "an address such as 'tcp://host:8786', or a distributed.Client"
        )
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise OptionalDependencyError(
            "install gmaprewrite[campaign] (dask.distributed) to use --workers/--scheduler"
        ) from None

    if isinstance(scheduler, Client):
        return scheduler, lambda: None
    if scheduler in (None, "processes", "threads"):
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=scheduler != "threads",
            dashboard_address=None,
            silence_logs=50,
        )
        client = Client(cluster)

        def close() -> None:
            client.close()
            cluster.close()

        return client, close
    if isinstance(scheduler, str) and "://" in scheduler:
        try:
            client = Client(scheduler)
        except OSError as exc:  # nothing listens there, or not a Dask scheduler
            raise ClusterError(
                f"no Dask scheduler reached at {scheduler} ({exc}): start one "
                "(dask scheduler; dask worker ADDRESS) or fix --scheduler"
            ) from None
        return client, client.close
    raise UnknownOptionError(
        f"unknown scheduler {scheduler!r}: use None, 'processes', 'threads', 'serial', "
        "an address such as 'tcp://host:8786', or a distributed.Client"
    )


def _run_dask(
    todo: list[tuple[str, Job]],
    scheduler: Any,
    workers: int | None,
    st: ResultStore | None,
    run: int,
    cex_dir: str | None,
    finish: Callable[..., None],
    batch: int = 1,
    resumes: dict[str, tuple[str, float]] | None = None,
    every: float = CHECKPOINT_EVERY,
) -> None:
    """The jobs as Dask tasks, submitted in one graph; each finished result is read in
    batches (one round trip for all the results finished meanwhile) and the job starts
    arrive as pushed events: the client's work per job is constant, whatever the
    number of jobs (a ``wait`` over every pending future and a fetch of every event
    per result were quadratic)."""
    import queue
    from collections import deque
    from concurrent.futures import CancelledError

    client, close = _client(scheduler, workers)
    tag = uuid.uuid4().hex  # this call's events, whatever else runs on the cluster
    keyed = {key: job for key, job in todo}
    starts: dict[str, list[tuple[str, float]]] = {}
    seen: set[tuple[str, str, float]] = set()
    events: deque[Any] = deque()  # appended by the client's event thread
    done_q: queue.SimpleQueue[Any] = queue.SimpleQueue()
    pending = set(keyed)  # the jobs without a row yet: their checkpoints are kept

    def finished_job(key: str, row: Row, *, keep: bool = True) -> None:
        pending.discard(key)
        finish(key, row, keep=keep)

    def record_start(msg: dict) -> None:
        mark = (msg["key"], msg["worker"], msg["t"])
        if msg.get("tag") != tag or msg["key"] not in keyed or mark in seen:
            return
        seen.add(mark)
        starts.setdefault(msg["key"], []).append((msg["worker"], msg["t"]))
        if st is not None:
            st.record_start(msg["key"], msg["worker"], run, msg["t"])

    def record_checkpoint(msg: dict) -> None:
        if msg.get("tag") == tag and msg["key"] in pending and st is not None:
            st.save_checkpoint(msg["key"], run, msg["state"], msg["seconds"])

    def record_row(msg: dict) -> None:
        """A job finished inside a batch whose task is still running."""
        if msg.get("tag") == tag and msg["key"] in pending:
            got_row(msg["key"], Row(**msg["row"]))

    def drain_events() -> None:
        while events:
            topic, msg = events.popleft()
            if topic == CHECKPOINT_TOPIC:
                record_checkpoint(msg)
            elif topic == ROW_TOPIC:
                record_row(msg)
            else:
                record_start(msg)

    def lost(key: str, why: str, attempt: int = 1) -> None:
        job = keyed[key]
        finished_job(
            key,
            Row(job.ref, job.check, job.bound, "lost", 0.0, why[:80], attempt=attempt),
            keep=False,
        )

    def got_row(key: str, row: Row) -> None:
        attempt = max(1, len(starts.get(key, ())))
        if row.counterexample_text and cex_dir is not None:
            path = _write_text(Path(cex_dir) / f"{key}.txt", row.counterexample_text)
            row = _with(row, counterexample=path, counterexample_text="")
        finished_job(key, _with(row, attempt=attempt))

    def done_one(fut: Any, key: str, row: Row | None) -> None:
        """The row of one job of a finished (or failed) task."""
        if key not in pending:
            return  # its row came as an event, from inside its batch
        job = keyed[key]
        attempt = max(1, len(starts.get(key, ())))
        if row is not None:
            got_row(key, row)
        elif fut.status in ("cancelled", "finished"):
            lost(key, "not finished: the cluster was lost", attempt)
        else:
            exc = fut.exception()
            if exc is None or isinstance(exc, CancelledError):
                lost(key, "not finished: the cluster was lost", attempt)
            elif type(exc).__name__ == "KilledWorker":
                lost(key, f"every worker that ran it died ({attempt} starts)", attempt)
            else:
                why = f"{type(exc).__name__}: {exc}"[:80]
                finished_job(
                    key, Row(job.ref, job.check, job.bound, "error", 0.0, why, attempt=attempt)
                )

    resumes = resumes or {}
    subscribed = False
    try:
        try:
            client.subscribe_topic(START_TOPIC, lambda ev: events.append((START_TOPIC, ev[1])))
            if st is not None:
                client.subscribe_topic(
                    CHECKPOINT_TOPIC, lambda ev: events.append((CHECKPOINT_TOPIC, ev[1]))
                )
            if batch > 1:
                client.subscribe_topic(ROW_TOPIC, lambda ev: events.append((ROW_TOPIC, ev[1])))
            subscribed = True
        except Exception:  # an old scheduler: the starts are fetched at the end
            pass
        groups = [todo[i : i + batch] for i in range(0, len(todo), batch)]
        futs = client.map(
            _batch_task if batch > 1 else _task,
            [[job for _k, job in g] if batch > 1 else g[0][1] for g in groups],
            [
                [resumes.get(k) for k, _j in g] if batch > 1 else resumes.get(g[0][0])
                for g in groups
            ],
            run=run,
            cex_dir=cex_dir,
            tag=tag,
            every=every,
            key=[
                f"campaign-{tag[:8]}-{g[0][0]}" + (f"+{len(g)}" if batch > 1 else "")
                for g in groups
            ],
            pure=False,
        )
        futures = {fut: [key for key, _job in g] for fut, g in zip(futs, groups)}
        for fut in futs:
            fut.add_done_callback(done_q.put)
        del futs, groups
        last_scan = time.time()
        while futures:
            try:
                finished = {done_q.get(timeout=1.0)}
            except queue.Empty:
                finished = set()
            while True:
                try:
                    finished.add(done_q.get_nowait())
                except queue.Empty:
                    break
            finished &= futures.keys()
            drain_events()
            now = time.time()
            scan = now - last_scan > 1.0 or not finished  # at most once a second
            if scan:
                last_scan = now
                # cancelled futures (the cluster went away) may not call back
                finished |= {f for f in futures if f.status == "cancelled"}
            ok = [fut for fut in finished if fut.status == "finished"]
            try:
                got = dict(zip(ok, client.gather(ok))) if ok else {}
            except Exception:  # the cluster went away while gathering
                got = {}
            for fut in finished:
                # forget the future once read: a result still referenced would be
                # recomputed by Dask if the worker holding it died later
                keys = futures.pop(fut)
                result = got.get(fut)
                rows = result if isinstance(result, list) else [result] * len(keys)
                for key, row in zip(keys, rows):
                    done_one(fut, key, row if fut in got else None)
                fut.release()
            for fut in list(futures) if scan else ():
                keys = futures[fut]
                begun = [starts[k][-1] for k in keys if k in starts]
                limit = sum(2 * keyed[k].timeout + 30 for k in keys)
                if begun and now - min(t for _w, t in begun) > limit:
                    futures.pop(fut)
                    fut.cancel()
                    worker = begun[-1][0]
                    for key in [k for k in keys if k in pending]:  # not those already in
                        job = keyed[key]
                        finished_job(
                            key,
                            Row(
                                job.ref,
                                job.check,
                                job.bound,
                                "unknown",
                                now - min(t for _w, t in begun),
                                f"task time-out: over {limit:g} s on {worker}",
                                worker=worker,
                                attempt=max(1, len(starts.get(key, ()))),
                            ),
                        )
        drain_events()
        try:  # the starts not pushed yet (or not at all: an old scheduler), once
            for _t, msg in client.get_events(START_TOPIC):
                record_start(msg)
        except Exception:  # the scheduler is gone: the starts seen so far stay recorded
            pass
    finally:
        if subscribed:
            for topic in (START_TOPIC, CHECKPOINT_TOPIC, ROW_TOPIC):
                with contextlib.suppress(Exception):
                    client.unsubscribe_topic(topic)
        with contextlib.suppress(Exception):  # this campaign's checkpoints on the scheduler
            client.set_metadata([CHECKPOINT_METADATA, tag], None)
        close()


def summary_table(rows: Iterable[Row]) -> str:
    """A plain-text table: rule, check, bound, verdict, seconds, detail."""
    rows = list(rows)
    head = ("rule", "check", "bound", "verdict", "seconds", "detail")
    body = [
        (r.rule.split(":", 1)[-1], r.check, str(r.bound), r.verdict, f"{r.seconds:.2f}", r.detail)
        for r in rows
    ]
    widths = [max(len(x[c]) for x in [head, *body]) for c in range(len(head))]
    lines = [
        "  ".join(x[c].ljust(widths[c]) for c in range(len(head))).rstrip() for x in [head, *body]
    ]
    return "\n".join(lines)


def library_jobs(
    checks: Iterable[str] = ("topology", "embedding"),
    bounds: Iterable[int] = (16,),
    names: Iterable[str] | None = None,
    timeout: float = 120.0,
) -> list[Job]:
    """Every library rule × *checks* × *bounds*."""
    from ..schemes.library import load_library

    lib = load_library()
    names = list(names) if names is not None else list(lib)
    return [Job(f"lib:{nm}", c, b, timeout) for nm in names for c in checks for b in bounds]


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, not {text}")
    return value


def add_runner_arguments(ap: argparse.ArgumentParser) -> None:
    """``--workers N``, ``--scheduler ADDR`` and ``--store PATH`` (shared by the
    campaign, the proofs modules and the census)."""
    ap.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        help="local Dask workers (default: one per core)",
    )
    ap.add_argument(
        "--scheduler",
        default=None,
        help="'serial', 'threads', 'processes' or the address of a Dask cluster (tcp://host:8786)",
    )
    ap.add_argument(
        "--store", default=None, help="SQLite results store: a rerun skips what is done"
    )
    ap.add_argument(
        "--batch",
        type=int,
        default=1,
        help="jobs per Dask task (default 1; more for many short jobs on a loaded machine)",
    )


#: the errors of the runner that are the command line's input, not a bug (exit 2)
RUNNER_ERRORS = (UnknownOptionError, OptionalDependencyError, ClusterError)


@contextlib.contextmanager
def runner_errors(ap: argparse.ArgumentParser) -> Iterator[None]:
    """Inside, a runner error (:data:`RUNNER_ERRORS`: no ``dask.distributed``, an
    unknown ``--scheduler``, no scheduler at its address) ends the command line of *ap*
    with one line on stderr, ``PROG: error: MESSAGE`` naming the fix, and exit status 2
    (argparse's for bad input), not a traceback.  The one handler of the campaign, the
    census and the ``proofs/`` modules.

    Examples
    --------
    >>> ap = argparse.ArgumentParser(prog="demo")
    >>> with runner_errors(ap):  # stderr: demo: error: unknown scheduler 'nonsense': use …
    ...     run_campaign([Job("lib:red_face")], scheduler="nonsense")
    Traceback (most recent call last):
    SystemExit: 2
    """
    try:
        yield
    except RUNNER_ERRORS as exc:
        msg = " ".join(str(exc).split())  # one line
        ap.exit(2, f"{ap.prog}: error: {msg}\n")


def main(argv: Sequence[str] | None = None) -> int:
    from .progress import progress_printer

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bounds", type=int, nargs="+", default=[16])
    ap.add_argument("--checks", nargs="+", default=["topology", "embedding"])
    ap.add_argument(
        "--rules",
        nargs="*",
        default=None,
        help="library rule names, or references lib:/neg:/file:/py:",
    )
    ap.add_argument("--negatives", action="store_true", help="add the paper's negative examples")
    ap.add_argument("--processes", type=int, default=None, help="old spelling of --workers")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--plot", default=None, help="draw verdicts and seconds × bound here (PNG/SVG)")
    ap.add_argument(
        "--report-only", action="store_true", help="read the jobs' rows from --store, run nothing"
    )
    add_runner_arguments(ap)
    args = ap.parse_args(argv)
    if args.report_only and not args.store:
        ap.error("--report-only reads a --store")
    if args.report_only and not Path(args.store).exists():
        ap.error(f"--store {args.store}: no such file")
    if args.store and args.store.endswith(".xz") and not args.report_only:
        ap.error(f"--store {args.store}: run on the plain store (xz -dk {args.store})")
    if args.rules and any(":" in r for r in args.rules):
        refs = [r if ":" in r else f"lib:{r}" for r in args.rules]  # a plain name: the library's
        jobs = [Job(r, c, b, args.timeout) for r in refs for c in args.checks for b in args.bounds]
    else:
        jobs = library_jobs(args.checks, args.bounds, args.rules, args.timeout)
    if args.negatives:
        from ..examples.negative import NEGATIVE_EXAMPLES

        for fig in [*NEGATIVE_EXAMPLES, "gap"]:
            check = "overlap" if fig == "40" else "auto"
            jobs += [Job(f"neg:{fig}", check, b, args.timeout) for b in args.bounds]
    if args.report_only:  # also of a committed .xz store
        keys = {j.key for j in jobs}
        rows = [_row(s) for s in read_rows(args.store) if s.key in keys]
    else:
        with runner_errors(ap), progress_printer("campaign") as bar:
            rows = run_campaign(
                jobs,
                scheduler=args.scheduler,
                workers=args.workers or args.processes,
                store=args.store,
                progress=bar,
                batch=args.batch,
            )
    print(summary_table(rows))
    if args.plot:
        plot_campaign(rows, args.plot)
    bad = [r for r in rows if r.verdict in ("unknown", "error", "lost")]
    return 1 if bad else 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

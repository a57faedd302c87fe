"""Limits that hold: time-outs that bound the whole check and memory refused up front.

A bounded check has three costs: building the encoding (Python, O(N²) terms for N
darts), Z3's solving, and the replay.  Z3's own time-out bounds only the second, so

- :func:`encoding_deadline` gives the encodings a clock: the O(N²) loops
  (:mod:`gmaprewrite.smt.encoding`'s axioms, the label and orbit constraints) call
  :func:`check_clock` and stop with :class:`EncodingTimeout` once the deadline of the
  check has passed (:func:`~gmaprewrite.smt.find_counterexample` turns it into
  :class:`~gmaprewrite.smt.Unknown`);
- :func:`estimate_memory` says, before anything is built, how much memory a bound
  needs (a conservative fit of measurements on this project: about 3 kB per N² and per
  "unit" — one per dimension 0..n, two per commuting pair i + 2 ≤ j, two per
  embedding — plus 100 MB), and :func:`check_memory` refuses a bound above the limit
  (:data:`DEFAULT_MAX_MEMORY_MB` unless told otherwise) with the figure;
- :func:`run_each` runs checks one after another in a worker process and *stops* one
  that overruns its time-out (the worker is killed and a fresh one continues with the
  next check): the command line's ``verify --timeout`` is a limit whatever the check
  is doing.  The worker is forked, so the checks share what the parent built (the
  cached axioms) and need not be picklable; their results must be.

Examples
--------
>>> estimate_memory(32, 2) // 2**20, estimate_memory(400, 2) // 2**20
(115, 2443)
>>> check_memory(10_000, 2)
Traceback (most recent call last):
...
gmaprewrite.errors.SolverError: a bound of 10000 darts in dimension 2 needs about 1.46e+06 MB (estimated before building anything), more than the limit of 4096 MB; lower the bound or raise the limit (--max-memory / max_memory_mb)
"""

from __future__ import annotations

import contextlib
import multiprocessing
import time
from collections.abc import Callable, Iterator, Sequence
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

from ..errors import SolverError

__all__ = [
    "DEFAULT_MAX_MEMORY_MB",
    "EncodingTimeout",
    "Stopped",
    "check_clock",
    "check_memory",
    "encoding_deadline",
    "estimate_memory",
    "run_each",
]

#: The memory a bounded check may use unless told otherwise (MB).
DEFAULT_MAX_MEMORY_MB = 4096

_BASE = 100 * 2**20
_PER_UNIT = 3 * 1024

_DEADLINE: ContextVar[float | None] = ContextVar("gmaprewrite_smt_deadline", default=None)


class EncodingTimeout(SolverError):
    """The deadline of a check passed while its encoding was being built."""


@contextlib.contextmanager
def encoding_deadline(timeout: float | None, start: float | None = None) -> Iterator[None]:
    """Within the block, :func:`check_clock` raises :class:`EncodingTimeout` once
    *timeout* seconds have passed since *start* (``time.perf_counter()``; default now).
    ``None`` sets no deadline; an enclosing earlier deadline is kept."""
    if timeout is None:
        yield
        return
    t = (time.perf_counter() if start is None else start) + timeout
    outer = _DEADLINE.get()
    token = _DEADLINE.set(t if outer is None else min(t, outer))
    try:
        yield
    finally:
        _DEADLINE.reset(token)


def check_clock() -> None:
    """Raise :class:`EncodingTimeout` when the current deadline has passed."""
    t = _DEADLINE.get()
    if t is not None and time.perf_counter() > t:
        raise EncodingTimeout("the time-out passed while the encoding was being built")


def estimate_memory(max_darts: int, n: int, embeddings: int = 0) -> int:
    """Bytes a bounded check on maps of *max_darts* darts in dimension *n* is expected
    to need (conservative; see the module docstring)."""
    N = int(max_darts)
    units = (n + 1) + 2 * max(0, (n - 1) * n // 2) + 2 * int(embeddings)
    return _BASE + _PER_UNIT * units * N * N


def check_memory(max_darts: int, n: int, embeddings: int = 0, limit_mb: float | None = None) -> int:
    """The estimate of :func:`estimate_memory`, or :class:`SolverError` when it exceeds
    *limit_mb* (default :data:`DEFAULT_MAX_MEMORY_MB`), naming both figures."""
    limit = DEFAULT_MAX_MEMORY_MB if limit_mb is None else limit_mb
    need = estimate_memory(max_darts, n, embeddings)
    if need > limit * 2**20:
        mb = need / 2**20
        shown = f"{mb:.3g}" if mb >= 1e5 else f"{mb:.0f}"
        raise SolverError(
            f"a bound of {max_darts} darts in dimension {n} needs about {shown} MB "
            f"(estimated before building anything), more than the limit of {limit:g} MB; "
            "lower the bound or raise the limit (--max-memory / max_memory_mb)"
        )
    return need


@dataclass(frozen=True)
class Stopped:
    """A check :func:`run_each` stopped: ``"time-out"`` or ``"died"`` (the worker
    ended without an answer, e.g. at the memory limit)."""

    reason: str
    seconds: float
    detail: str = ""

    def __str__(self) -> str:
        if self.reason == "time-out":
            return (
                f"Unknown (stopped at the time-out after {self.seconds:.1f} s, encoding included)"
            )
        return f"Unknown (the check stopped after {self.seconds:.1f} s: {self.detail})"


def _vm_size() -> int:
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmSize:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def _worker(
    jobs: Sequence[Callable[[], Any]], start: int, conn: Any, memory_mb: float | None
) -> None:
    if memory_mb is not None:
        import resource

        with contextlib.suppress(ValueError, OSError):
            cap = _vm_size() + int(memory_mb * 2**20)
            resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    for k in range(start, len(jobs)):
        conn.send(("start", k, None))
        try:
            result = ("done", k, jobs[k]())
        except BaseException as exc:  # sent back and re-raised in the parent
            result = ("error", k, exc)
        try:
            conn.send(result)
        except Exception as exc:  # an unpicklable result or exception
            conn.send(("error", k, SolverError(f"the check's result cannot be sent back: {exc}")))
    conn.close()


def run_each(
    jobs: Sequence[Callable[[], Any]],
    *,
    timeout: float | None,
    memory_mb: float | None = None,
    grace: float = 0.3,
) -> Iterator[tuple[int, Any, float]]:
    """Yield ``(index, result, wall seconds)`` for each job, run in order in a forked
    worker process; a job running longer than *timeout* (+ *grace*) seconds is stopped
    and yields a :class:`Stopped` (so does a worker that dies, e.g. past the address
    space limit *memory_mb* above its size at the fork).  An exception raised by a
    job is re-raised here.

    Examples
    --------
    >>> import time
    >>> [(k, r) for k, r, _ in run_each([lambda: 1, lambda: time.sleep(5), lambda: 3], timeout=0.5)]
    [(0, 1), (1, Stopped(reason='time-out', seconds=0.5, detail='')), (2, 3)]
    """
    try:
        ctx = multiprocessing.get_context("fork")
    except ValueError:  # no fork (Windows): in this process, the encodings' clock only
        for k, job in enumerate(jobs):
            t0 = time.perf_counter()
            with encoding_deadline(timeout):
                value = job()
            yield k, value, time.perf_counter() - t0
        return
    k = 0
    while k < len(jobs):
        recv, send = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_worker, args=(jobs, k, send, memory_mb), daemon=True)
        proc.start()
        send.close()
        try:
            while k < len(jobs):
                t0 = time.perf_counter()
                got = _receive(recv, None)  # "start k"
                if got is None:
                    yield k, Stopped("died", 0.0, _exit_text(proc)), 0.0
                    k += 1
                    break
                t0 = time.perf_counter()
                limit = None if timeout is None else timeout + grace
                got = _receive(recv, limit)
                took = time.perf_counter() - t0
                if got is None:
                    if proc.is_alive():
                        proc.kill()
                        proc.join()
                        yield k, Stopped("time-out", round(timeout or 0.0, 3)), took
                    else:
                        proc.join()
                        yield k, Stopped("died", took, _exit_text(proc)), took
                    k += 1
                    break
                kind, _k, value = got
                if kind == "error":
                    raise value
                yield k, value, took
                k += 1
        finally:
            if proc.is_alive():
                proc.kill()
            proc.join()
            recv.close()


def _receive(conn: Any, limit: float | None) -> Any:
    try:
        if limit is not None and not conn.poll(limit):
            return None
        return conn.recv()
    except (EOFError, OSError):
        return None


def _exit_text(proc: Any) -> str:
    proc.join(timeout=1)
    code = proc.exitcode
    if code is not None and code < 0:
        return f"the worker was killed by signal {-code} (out of memory?)"
    return f"the worker ended with exit code {code} without an answer (out of memory?)"

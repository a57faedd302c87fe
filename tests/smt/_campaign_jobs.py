"""Jobs for the campaign tests (``check="call"`` references; importable by workers)."""

from __future__ import annotations

import os
import time
from pathlib import Path


def slow(k: int, sleep: float, log: str = "") -> dict:
    """Sleep, note the execution in *log* (one line per run of job k), return k."""
    time.sleep(sleep)
    if log:
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"{k}\n")
    return {"verdict": "proved", "detail": f"job {k}", "payload": {"k": k, "square": k * k}}


def die_once(marker: str) -> dict:
    """Kill the worker process running it the first time (the marker file says), then
    succeed: the retry must be recorded."""
    p = Path(marker)
    if not p.exists():
        p.write_text(str(os.getpid()), encoding="utf-8")
        # the start event reaches the scheduler, and the other jobs' results the client,
        # first (1 s was short on a loaded machine: an event or a result still in flight)
        time.sleep(3.0)
        os._exit(1)
    return {"verdict": "proved", "detail": "second start", "payload": {"pid": p.read_text()}}


def fails_until(marker: str) -> dict:
    """Raise until the marker file exists (a broken worker install, then fixed)."""
    if not Path(marker).exists():
        raise RuntimeError("not yet")
    return {"verdict": "proved", "detail": "fixed", "payload": None}


def units(n: int, sleep: float, log: str, checkpoint=None) -> dict:
    """A long job of *n* units of *sleep* seconds, each noted in *log* as it finishes;
    after each unit it offers ``{"next": i, "total": …}`` to its checkpoint and, given
    a saved one, continues from there (the runner's resume granularity)."""
    state = (checkpoint.state if checkpoint is not None else None) or {"next": 0, "total": 0}
    i, total = state["next"], state["total"]
    while i < n:
        time.sleep(sleep)
        total += i * i
        i += 1
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"{i - 1}\n")
        if checkpoint is not None:
            checkpoint(lambda i=i, total=total: {"next": i, "total": total})
    return {"verdict": "proved", "detail": f"{n} units", "payload": {"total": total}}


def units_dying_once(n: int, marker: str, die_at: int, checkpoint=None) -> dict:
    """:func:`units` without sleeps that kills its worker process after unit *die_at*
    on its first start (the marker file says), its checkpoint of that unit saved; the
    payload says which unit each start began from."""
    state = (checkpoint.state if checkpoint is not None else None) or {"next": 0, "total": 0}
    p = Path(marker)
    starts = p.read_text(encoding="utf-8").split() if p.exists() else []
    p.write_text(" ".join([*starts, str(state["next"])]), encoding="utf-8")
    i, total = state["next"], state["total"]
    while i < n:
        total += i * i
        i += 1
        if checkpoint is not None:
            checkpoint(lambda i=i, total=total: {"next": i, "total": total})
        if not starts and i == die_at:
            # the start event reaches the scheduler first (as in die_once)
            time.sleep(3.0)
            os._exit(1)
    return {"verdict": "proved", "detail": f"{n} units", "payload": {"total": total}}

"""Campaigns: many rules × checks × bounds, in parallel processes, with a summary table.

A :class:`Job` names its rule by a *reference* string, resolved in the worker process
(rules hold algebras of Python callables, which need not pickle):

- ``"lib:<name>"`` — a rule of the shipped library (:func:`~gmaprewrite.schemes.library.load_library`);
- ``"neg:<figure>"`` — a negative example (:data:`~gmaprewrite.examples.negative.NEGATIVE_EXAMPLES`),
  ``"neg:gap"`` the Lemma 3 gap;
- ``"py:<module>:<function>"`` — any zero-argument function returning a rule, a scheme,
  or a :class:`~gmaprewrite.examples.negative.NegativeExample`.

Checks: ``"topology"`` (Thm 1's conclusion), ``"embedding"`` (Thm 2's / Thm 4's),
``"nonoverlap"`` (Thm 4's, on non-overlapping kernel matches only), ``"overlap"``
(:func:`~gmaprewrite.smt.overlap.find_overlap`).

From the command line progress goes to stderr, one line per finished job (the library
function takes a ``progress`` callable and prints nothing itself).  Run from
the command line::

    python -m gmaprewrite.smt.campaign --bounds 8 16 32 --checks topology embedding

Examples
--------
>>> rows = run_campaign([Job("lib:red_face", "topology", 8)], processes=1)
>>> rows[0].verdict
'proved'
>>> print(summary_table(rows).splitlines()[0])
rule      check     bound  verdict  seconds  detail
"""

from __future__ import annotations

import argparse
import importlib
import multiprocessing
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Job", "Row", "library_jobs", "main", "resolve", "run_campaign", "summary_table"]


@dataclass(frozen=True)
class Job:
    """One check of one rule at one bound."""

    ref: str
    check: str = "topology"
    bound: int = 16
    timeout: float = 120.0
    options: tuple[tuple[str, Any], ...] = field(default=())


@dataclass(frozen=True)
class Row:
    """The outcome of a :class:`Job` (``verdict`` is ``proved``, ``counterexample``,
    ``unknown`` or ``error``).

    ``bound`` is the job's; a bound below the darts of the rule's L is raised to
    ``|L|`` by the search (below it no map matches and nothing would be checked) and
    ``detail`` then starts with ``N raised to …``.  A non-positive bound is an
    ``error`` row.
    """

    rule: str
    check: str
    bound: int
    verdict: str
    seconds: float
    detail: str = ""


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
    if kind == "py":
        mod, _, fn = rest.rpartition(":")
        obj = getattr(importlib.import_module(mod), fn)()
        if hasattr(obj, "rule") and hasattr(obj, "dimension"):
            return obj.rule, obj.dimension, tuple(obj.embeddings)
        return obj, getattr(obj, "dimension", None), tuple(getattr(obj, "embeddings", ()))
    raise ValueError(f"unknown rule reference {ref!r}: use lib:, neg: or py:")


def run_job(job: Job) -> Row:
    """Run one job (in the current process)."""
    from .overlap import find_overlap
    from .search import find_counterexample

    t0 = time.perf_counter()
    try:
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
        if v.kind == "counterexample":
            detail = f"{v.darts} darts; {v.violations[0].condition}" if v.violations else ""
        elif v.kind == "proved":
            detail = v.method + ("" if v.bound is not None else " (every size)")
        else:
            detail = v.reason[:60]
        searched = getattr(v, "bound", None)
        if searched is not None and searched != job.bound:
            # the bound was below |L| (nothing would be checked): raised to |L|
            detail = f"N raised to {searched} = |L|; {detail}"
        return Row(job.ref, job.check, job.bound, v.kind, time.perf_counter() - t0, detail)
    except Exception as exc:  # a campaign reports, it does not stop
        return Row(
            job.ref,
            job.check,
            job.bound,
            "error",
            time.perf_counter() - t0,
            f"{type(exc).__name__}: {exc}"[:80],
        )


def run_campaign(
    jobs: Sequence[Job],
    *,
    processes: int | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[Row]:
    """Run *jobs* in parallel processes (default: one per core); rows in job order.

    *progress*, if given, receives one line per finished job (the command line passes a
    printer to stderr; the library itself prints nothing)."""
    jobs = list(jobs)
    n = processes or multiprocessing.cpu_count() or 1
    rows: list[Row | None] = [None] * len(jobs)
    t0 = time.perf_counter()

    def report(k: int, row: Row, done: int) -> None:
        if progress is not None:
            progress(
                f"[{done}/{len(jobs)} {time.perf_counter() - t0:6.1f} s] {row.rule} "
                f"{row.check} N={row.bound}: {row.verdict} ({row.seconds:.2f} s)"
            )

    if n <= 1 or len(jobs) <= 1:
        for k, job in enumerate(jobs):
            rows[k] = run_job(job)
            report(k, rows[k], k + 1)  # type: ignore[arg-type]
        return rows  # type: ignore[return-value]
    ctx = multiprocessing.get_context("spawn" if sys.platform == "darwin" else "fork")
    with ctx.Pool(n) as pool:
        results = pool.imap_unordered(_indexed, list(enumerate(jobs)))
        for done, (k, row) in enumerate(results, start=1):
            rows[k] = row
            report(k, row, done)
    return rows  # type: ignore[return-value]


def _indexed(item: tuple[int, Job]) -> tuple[int, Row]:
    k, job = item
    return k, run_job(job)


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


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bounds", type=int, nargs="+", default=[16])
    ap.add_argument("--checks", nargs="+", default=["topology", "embedding"])
    ap.add_argument(
        "--rules", nargs="*", default=None, help="library rule names, or references lib:/neg:/py:"
    )
    ap.add_argument("--negatives", action="store_true", help="add the paper's negative examples")
    ap.add_argument("--processes", type=int, default=None)
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args(argv)
    if args.rules and any(":" in r for r in args.rules):
        jobs = [
            Job(r, c, b, args.timeout) for r in args.rules for c in args.checks for b in args.bounds
        ]
    else:
        jobs = library_jobs(args.checks, args.bounds, args.rules, args.timeout)
    if args.negatives:
        from ..examples.negative import NEGATIVE_EXAMPLES

        for fig in [*NEGATIVE_EXAMPLES, "gap"]:
            check = "overlap" if fig == "40" else "auto"
            jobs += [Job(f"neg:{fig}", check, b, args.timeout) for b in args.bounds]
    rows = run_campaign(
        jobs,
        processes=args.processes,
        progress=lambda line: print(line, file=sys.stderr, flush=True),
    )
    print(summary_table(rows))
    bad = [r for r in rows if r.verdict in ("unknown", "error")]
    return 1 if bad else 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

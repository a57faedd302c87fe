"""Exhaustive enumeration behind Lemmas 1–4 and Theorem 3.

**Method: exhaustive enumeration, not the solver**, because these results are about the
*intermediate rules* the library computes (the extension r⊕m, Def 10; the propagated
rule, Def 11), not about an outcome a short formula describes: encoding pushouts,
completions and propagation in SMT would check a second implementation of them,
whereas enumeration runs the project's literal code (``evaluate_rule``,
``topological_extension``, ``propagate_rule``) on every case and checks its output with
the project's checkers.  It is complete up to the bound:

- every kernel match into every G-map of at most N darts, up to isomorphism, is one
  of :func:`proofs._common.completions` (components not meeting the match change
  nothing; darts renamed so that the match is the identity);
- labels are one **free** generator per orbit and the algebra is the free term
  algebra (:func:`proofs._common.free_algebra`): an equation between values that holds
  there holds in every algebra, and labelledness does not depend on the algebra, so
  the consistency conclusions of Lemmas 3–4 checked here hold for every data type.

The bound is ``max(N, |L| + 2)`` darts per scheme, so that every rule meets maps larger
than its own pattern.  ``limit`` caps the number of maps per scheme (the report then
says it was reached and the run is not exhaustive); the command-line runs have no cap
(N = 6: about 37 000 cases, 5 minutes per module; ``--budget S`` bounds the time and a run that reaches it fails), the pytest runs cap at 20.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from gmaprewrite.checks import theorem1_violations, theorem2_violations, theorem4_violations
from gmaprewrite.checks.embedding import embedding_condition_violations
from gmaprewrite.checks.lemmas import weak_full_match_violations
from gmaprewrite.checks.overlap import extension_overlap_violations
from gmaprewrite.checks.topological import TopologicalRule
from gmaprewrite.errors import GmapRewriteError, UnknownNameError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.embedding import label_of
from gmaprewrite.schemes.instantiate import (
    evaluate_rule,
    kernel_match,
    overlap_violations,
    propagate_rule,
    topological_extension,
)
from gmaprewrite.schemes.scheme import complete_scheme

from ._common import Free, completions, free_algebra, free_labels

__all__ = ["Tally", "enumerate_lemmas", "schemes_for_lemmas", "tally_job"]


@dataclass
class Tally:
    """Per scheme and result: cases where the hypotheses held, and the failures."""

    scheme: str
    maps: int = 0
    limited: bool = False
    #: ``"limit"`` (the caller's sample size) or ``"budget"`` (time ran out), if stopped early
    stopped: str | None = None
    checked: dict[str, int] = field(default_factory=dict)
    failures: dict[str, list[str]] = field(default_factory=dict)

    def hit(self, result: str, problems: list[Any], where: str) -> None:
        self.checked[result] = self.checked.get(result, 0) + 1
        if problems:
            self.failures.setdefault(result, []).append(f"{where}: {problems[0]}")


def schemes_for_lemmas() -> dict[str, Any]:
    """The library's 2D schemes plus the Lemma 3 gap and the paper's Figs 35 and 40."""
    from gmaprewrite.examples.negative import fig35, fig40, lemma3_gap
    from gmaprewrite.schemes.library import load_library

    out = {k: s for k, s in load_library().items()}
    out["gap:split_colours"] = lemma3_gap().rule
    out["fig35:" + fig35().rule.name] = fig35().rule
    out["fig40:" + fig40().rule.name] = fig40().rule
    return out


def _value(rule: Any, emb: Any):
    graphs = {"L": rule.L, "K": rule.K, "R": rule.R}

    def value(side: str, v: Any) -> Any:
        return label_of(graphs[side], v, emb)

    return value


def _lemma3_conclusion(er: Any, embs: Iterable[Any]) -> list[Any]:
    out: list[Any] = []
    for emb in embs:
        out += embedding_condition_violations(
            er, emb, theorem="Thm 2", value=_value(er, emb), full_match=False
        )
    out += weak_full_match_violations(er, list(embs))
    return out


def enumerate_lemmas(
    max_darts: int,
    limit: int | None = None,
    names: tuple[str, ...] | None = None,
    *,
    budget: float | None = None,
    progress: Callable[[str], None] | None = None,
    runner: dict[str, Any] | None = None,
) -> tuple[Tally, ...]:
    """Run every scheme on every kernel match into every small map (module docstring).

    *budget* is a wall-clock allowance in seconds for the whole enumeration: the schemes
    not finished when it runs out are marked ``stopped="budget"`` (the report then fails:
    a run that did not finish is not a proof).  *progress* receives one line per scheme.
    Runs without budget or progress are cached (several proof modules share one run).

    *runner* (``scheduler``, ``workers``, ``store``: the arguments of
    :func:`gmaprewrite.smt.campaign.run_campaign`) runs one job per scheme on Dask,
    resumable from the store; *budget* then becomes each scheme's allowance."""
    if runner is not None:
        return _enumerate_jobs(max_darts, limit, names, budget, progress, runner)
    if budget is None and progress is None:
        return _enumerate_cached(max_darts, limit, names)
    return _enumerate(max_darts, limit, names, budget, progress)


def tally_job(
    name: str, max_darts: int, limit: int | None = None, budget: float | None = None
) -> dict[str, Any]:
    """One scheme's enumeration as a campaign ``call`` job (payload: its :class:`Tally`)."""
    scheme = schemes_for_lemmas()[name]
    deadline = None if budget is None else time.perf_counter() + budget
    tally = _one(name, scheme, max_darts, limit, deadline)
    return {
        "verdict": "proved" if not tally.failures else "counterexample",
        "detail": f"{tally.maps} maps" + (f", stopped: {tally.stopped}" if tally.stopped else ""),
        "payload": dataclasses.asdict(tally),
    }


def _enumerate_jobs(
    max_darts: int,
    limit: int | None,
    names: tuple[str, ...] | None,
    budget: float | None,
    progress: Callable[[str], None] | None,
    runner: dict[str, Any],
) -> tuple[Tally, ...]:
    from gmaprewrite.smt.campaign import Job, run_campaign

    known = schemes_for_lemmas()
    chosen = list(known) if names is None else list(names)
    unknown = sorted(set(chosen) - set(known))
    if unknown:
        raise UnknownNameError(
            f"unknown scheme(s) {', '.join(unknown)} for the exhaustive enumeration; "
            f"known: {', '.join(known)}"
        )
    jobs = [
        Job(
            "py:proofs._exhaustive:tally_job",
            "call",
            max_darts,
            budget or 3600.0,
            (("name", nm), ("max_darts", max_darts), ("limit", limit), ("budget", budget)),
        )
        for nm in chosen
    ]
    rows = run_campaign(jobs, progress=progress, **runner)
    out = []
    for nm, row in zip(chosen, rows):
        data = row.data()
        if not data:  # lost or failed: not a proof
            out.append(Tally(nm, stopped=f"job {row.verdict}: {row.detail}", limited=True))
            continue
        out.append(Tally(**data))
    return tuple(out)


@lru_cache(maxsize=8)
def _enumerate_cached(
    max_darts: int, limit: int | None, names: tuple[str, ...] | None
) -> tuple[Tally, ...]:
    return _enumerate(max_darts, limit, names, None, None)


def _enumerate(
    max_darts: int,
    limit: int | None,
    names: tuple[str, ...] | None,
    budget: float | None,
    progress: Callable[[str], None] | None,
) -> tuple[Tally, ...]:
    schemes = schemes_for_lemmas()
    if names is not None:
        unknown = sorted(set(names) - set(schemes))
        if unknown:
            raise UnknownNameError(
                f"unknown scheme(s) {', '.join(unknown)} for the exhaustive enumeration; "
                f"known: {', '.join(schemes)}"
            )
        schemes = {k: v for k, v in schemes.items() if k in names}
    deadline = None if budget is None else time.perf_counter() + budget
    out = []
    for i, (name, scheme) in enumerate(schemes.items(), 1):
        t = time.perf_counter()
        tally = _one(name, scheme, max_darts, limit, deadline)
        out.append(tally)
        if progress is not None:
            stop = f", stopped: {tally.stopped}" if tally.stopped else ""
            progress(
                f"[{i}/{len(schemes)}] {name}: {tally.maps} maps, "
                f"{time.perf_counter() - t:.1f} s{stop}"
            )
    return tuple(out)


def _one(
    name: str, scheme: Any, max_darts: int, limit: int | None, deadline: float | None = None
) -> Tally:
    tally = Tally(name)
    n = scheme.dimension
    embs = tuple(scheme.embeddings)
    alg = free_algebra(scheme.algebra.signature)
    sc = complete_scheme(dataclasses.replace(scheme, algebra=alg), embs)
    t1 = not theorem1_violations(scheme, n)
    t4_paper = not theorem4_violations(scheme, refine=False, extension=False)
    t4 = not theorem4_violations(scheme)
    params = {k: Free(str(s), f"${k}") for k, s in scheme.params.items()}
    bound = max(max_darts, len(scheme.L.nodes) + 2)
    La = sc.L.unlabelled()
    for Gr in completions(La, n, bound, limit=None if limit is None else limit + 1):
        if limit is not None and tally.maps >= limit:
            tally.limited = True
            tally.stopped = "limit"
            break
        if deadline is not None and time.perf_counter() > deadline:
            tally.limited = True
            tally.stopped = "budget"
            break
        tally.maps += 1
        G = GMapGraph(free_labels(Gr, embs), n, embs)
        where = f"{len(Gr.nodes)} darts"
        try:
            m = kernel_match(sc, G, {x: x for x in sc.L.nodes})
            ev = evaluate_rule(sc, G, m, params)
            ext = topological_extension(ev, G, m, embs)
        except GmapRewriteError as exc:
            tally.hit("Def 10 (extension exists)", [exc.message], where)
            continue
        tally.hit("Def 10 (extension exists)", [], where)
        er = ext.rule
        apart = [e for e in embs if not overlap_violations(sc, G, m, [e])]
        non_overlap = len(apart) == len(embs)
        if t1:
            tally.hit("Lemma 1", theorem1_violations(TopologicalRule(er.L, er.K, er.R), n), where)
        if apart:
            tally.hit(
                "Lemma 2 (L⊕m)", extension_overlap_violations(ev, ext, apart, sides=("L",)), where
            )
            tally.hit(
                "Lemma 2 (K⊕m, R⊕m as stated)",
                extension_overlap_violations(ev, ext, apart, sides=("K", "R")),
                where,
            )
            tally.hit(
                "Lemma 2 (K⊕m, R⊕m corrected)",
                extension_overlap_violations(ev, ext, apart, sides=("K", "R"), joined=True),
                where,
            )
        l3 = _lemma3_conclusion(er, embs)
        if t1 and t4_paper and non_overlap:
            tally.hit("Lemma 3 (paper's hypotheses)", l3, where)
        if t1 and t4 and non_overlap:
            tally.hit("Lemma 3 (corrected hypotheses)", l3, where)
        try:
            rm = propagate_rule(er, embs)
        except GmapRewriteError as exc:
            rm = None
            if t1 and not l3 and not theorem1_violations(TopologicalRule(er.L, er.K, er.R), n):
                tally.hit("Lemma 4", [f"no propagation: {exc.message}"], where)
            if t1 and t4 and non_overlap:
                tally.hit("Thm 4 (instance exists)", [exc.message], where)
        if rm is None:
            continue
        if t1 and t4 and non_overlap:
            tally.hit("Thm 4 (instance exists)", [], where)
        if t1:
            tally.hit("Thm 3", theorem1_violations(TopologicalRule(rm.L, rm.K, rm.R), n), where)
        if t1 and not l3 and not theorem1_violations(TopologicalRule(er.L, er.K, er.R), n):
            tally.hit(
                "Lemma 4",
                theorem1_violations(TopologicalRule(rm.L, rm.K, rm.R), n)
                + theorem2_violations(rm, embs),
                where,
            )
    return tally


def exhaustive_report(
    title: str,
    results: dict[str, str],
    max_darts: int,
    *,
    limit: int | None = None,
    names: tuple[str, ...] | None = None,
    budget: float | None = None,
    progress: Callable[[str], None] | None = None,
    runner: dict[str, Any] | None = None,
):
    """A report over :func:`enumerate_lemmas`: for each result, ``"holds"`` (no failure
    wherever the hypotheses held) or ``"fails"`` (a failure is expected: a finding).

    A run stopped by *limit* is a sample (said in the title and a note); a run stopped by
    *budget* fails with a line saying which schemes were not finished."""
    from ._common import Report

    tallies = enumerate_lemmas(
        max_darts, limit, names, budget=budget, progress=progress, runner=runner
    )
    sampled = any(t.stopped == "limit" for t in tallies)
    kind = f"a sample of at most {limit} maps per scheme" if sampled else "exhaustive"
    rep = Report(f"{title} (maps of at most max(N, |L|+2) darts, N = {max_darts}; {kind})")
    for result, expect in results.items():
        total = sum(t.checked.get(result, 0) for t in tallies)
        failing = [t for t in tallies if t.failures.get(result)]
        got = "holds" if not failing else "fails"
        detail = (
            f"{total} cases in {sum(1 for t in tallies if t.checked.get(result))} schemes"
            if not failing
            else f"{failing[0].scheme}: {failing[0].failures[result][0]}"
        )
        rep.add(result, "over every kernel match", expect, got, got == expect, 0.0, detail)
    limited = [t.scheme for t in tallies if t.stopped == "limit"]
    if limited:
        rep.notes.append(f"map limit {limit} reached for: {', '.join(limited)}")
    unfinished = [t.scheme for t in tallies if t.stopped and t.stopped != "limit"]
    if unfinished:
        rep.add(
            "enumeration",
            f"finished within the budget of {budget:g} s",
            "finished",
            "budget reached",
            False,
            0.0,
            f"not finished: {', '.join(unfinished)} (raise --budget, or choose --names)",
        )
    rep.notes.append(
        f"{sum(t.maps for t in tallies)} (scheme, map, kernel match) cases, free algebra"
    )
    return rep


def exhaustive_proof(
    title: str, results: dict[str, str], doc: str, default: int = 6
) -> tuple[Callable[..., Any], Callable[[Sequence[str] | None], int]]:
    """``(run, main)`` of a proof module that is one :func:`exhaustive_report`."""
    from ._common import Report, main_for

    def run(
        max_darts: int = default,
        *,
        budget: float | None = None,
        limit: int | None = None,
        names: tuple[str, ...] | None = None,
        progress: Callable[[str], None] | None = None,
        runner: dict[str, Any] | None = None,
    ) -> Report:
        return exhaustive_report(
            title,
            results,
            max_darts,
            limit=limit,
            names=names,
            budget=budget,
            progress=progress,
            runner=runner,
        )

    return run, main_for(run, doc, default)

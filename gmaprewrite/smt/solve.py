"""Solving, minimising and naming: the machinery shared by every bounded check.

:func:`solve_bounded` asks one question of the form "is there a G-map on at most N
darts (match fixed to the first darts) satisfying *constraints*?" and, when there is,
minimises the number of darts with assumption literals "darts ≥ k are isolated"
(monotone: see :mod:`gmaprewrite.smt.encoding`), by binary search in the same solver.
"""

from __future__ import annotations

import numbers
import time
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass

import z3

from ..errors import SolverError
from .encoding import BoundedGMap

__all__ = [
    "Outcome",
    "check_bound",
    "check_timeout",
    "dart_namer",
    "matchable_bound",
    "solve_bounded",
]


def check_bound(max_darts: object) -> int:
    """*max_darts* as a positive int, or :class:`~gmaprewrite.errors.SolverError`.

    A bound of 0 or less would "prove" a property about no map at all.

    Examples
    --------
    >>> check_bound(8)
    8
    >>> check_bound(0)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.SolverError: max_darts=0: the bound on the darts of G must be a positive integer (at least the darts of the rule's L), e.g. max_darts=16
    """
    if (
        isinstance(max_darts, bool)
        or not isinstance(max_darts, numbers.Integral)
        or int(max_darts) < 1
    ):
        raise SolverError(
            f"max_darts={max_darts!r}: the bound on the darts of G must be a positive "
            "integer (at least the darts of the rule's L), e.g. max_darts=16"
        )
    return int(max_darts)


def check_timeout(timeout: object) -> float | None:
    """*timeout* as positive seconds or ``None`` (no limit); else a
    :class:`~gmaprewrite.errors.SolverError` (0 would leave the solver no time at all).

    Examples
    --------
    >>> check_timeout(None), check_timeout(2)
    (None, 2.0)
    >>> check_timeout(0)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.SolverError: timeout=0: give a positive number of seconds, or None for no limit
    """
    if timeout is None:
        return None
    if isinstance(timeout, bool) or not isinstance(timeout, numbers.Real) or not float(timeout) > 0:
        raise SolverError(
            f"timeout={timeout!r}: give a positive number of seconds, or None for no limit"
        )
    return float(timeout)


def matchable_bound(max_darts: int, darts_of_L: int) -> tuple[int, str]:
    """The bound actually searched, and a note when it differs from *max_darts*.

    A match is injective, so no map of fewer darts than L has nodes can match the rule:
    below ``|L|`` the search would check nothing and a "Proved" would be empty.  The
    bound is then raised to ``|L|`` — the smallest bound at which something is checked —
    and the verdict says so (its ``note``).

    Examples
    --------
    >>> matchable_bound(16, 8)
    (16, '')
    >>> matchable_bound(8, 12)
    (12, 'bound raised from 8 to 12 darts: L has 12 darts and no smaller map can match the rule')
    """
    if max_darts >= darts_of_L:
        return max_darts, ""
    return darts_of_L, (
        f"bound raised from {max_darts} to {darts_of_L} darts: L has {darts_of_L} darts "
        "and no smaller map can match the rule"
    )


@dataclass
class Outcome:
    """The raw result of a bounded solve."""

    status: str  # "sat", "unsat", "unknown"
    model: z3.ModelRef | None = None
    darts: int | None = None  # the minimal prefix size when sat
    reason: str = ""
    seconds: float = 0.0
    solver: z3.Solver | None = None


def _new_solver(timeout: float | None) -> z3.Solver:
    s = z3.Solver()
    if timeout is not None:
        s.set("timeout", max(1, int(timeout * 1000)))
    return s


def solve_bounded(
    M: BoundedGMap,
    constraints: Sequence[z3.BoolRef],
    *,
    fixed: int,
    timeout: float | None = 30.0,
    minimise: bool = True,
    prefer: Sequence[z3.BoolRef] = (),
    probe: bool = True,
) -> Outcome:
    """Solve ``axioms(M) ∧ constraints``; minimise the darts when sat.

    Parameters
    ----------
    fixed
        The number of darts that may not be padded away (the matched ones).
    probe
        First try maps of fixed + 1, + 2, + 4, … darts (below N/2) as assumptions:
        counterexamples are small and found faster there; a proof pays a few small
        extra solves.
    prefer
        Soft constraints tried first as assumptions, strongest first (e.g. "separate
        polygons", then "non-degenerate faces"); the first is dropped while the problem
        is unsat, so they never turn a sat problem into unsat.
    """
    t0 = time.perf_counter()
    deadline = None if timeout is None else t0 + timeout
    s = _new_solver(timeout)
    s.add(M.axioms())
    s.add(list(constraints))
    pads = {k: z3.Bool(f"__pad_{k}") for k in range(fixed, M.N)}
    for k, b in pads.items():
        s.add(z3.Implies(b, M.isolated(k)))

    def left() -> float | None:
        if deadline is None:
            return None
        return max(0.05, deadline - time.perf_counter())

    def check(extra: Iterable[z3.BoolRef]) -> z3.CheckSatResult:
        tl = left()
        if tl is not None:
            s.set("timeout", max(1, int(tl * 1000)))
        return s.check(*list(extra))

    # for each preference level (strongest first, then weaker, then none): probe small
    # maps first — counterexamples are small and a random model of a large map is slow
    # to build — then the full bound.  A preference beats a smaller map.
    r = z3.unsat
    lo = fixed
    soft: list[z3.BoolRef] = []
    for level in range(len(prefer) + 1):
        soft = list(prefer[level:])
        r = z3.unsat
        lo = fixed
        if probe:
            k = fixed + 1
            while k < M.N // 2:
                r = check(soft + [pads[j] for j in range(k, M.N)])
                if r != z3.unsat:
                    break
                lo = k + 1
                k = fixed + 2 * (k - fixed)
        if r != z3.sat:
            if r == z3.unknown:
                lo = fixed
            r = check(soft)
        if r != z3.unsat:
            break
    if r == z3.unknown:
        return Outcome("unknown", reason=s.reason_unknown(), seconds=time.perf_counter() - t0)
    if r == z3.unsat:
        return Outcome("unsat", seconds=time.perf_counter() - t0, solver=s)
    model = s.model()
    used = _used(M, model, fixed)
    best = used
    if minimise and used > lo:
        hi = used  # sat(hi) known, unsat below lo
        while lo < hi:
            mid = (lo + hi) // 2
            assume = soft + [pads[k] for k in range(mid, M.N)]
            r = check(assume)
            if r == z3.sat:
                model = s.model()
                hi = min(mid, _used(M, model, fixed))
            elif r == z3.unsat:
                lo = mid + 1
            else:
                break
        best = hi
        if best != used:
            r = check(soft + [pads[k] for k in range(best, M.N)])
            if r == z3.sat:
                model = s.model()
            else:  # pragma: no cover - the solver found it a moment ago
                best = used
    return Outcome("sat", model, best, seconds=time.perf_counter() - t0, solver=s)


def _used(M: BoundedGMap, model: z3.ModelRef, fixed: int) -> int:
    """One past the last non-isolated dart (at least *fixed*)."""
    last = fixed
    for u in range(fixed, M.N):
        if any(model.eval(M.P(i, u), model_completion=True).as_long() != u for i in range(M.n + 1)):
            last = u + 1
    return last


def dart_namer(order: Sequence[Hashable], taken: Iterable[Hashable]) -> Callable[[int], Hashable]:
    """Names for G's darts: the L node names for the matched darts 0..|L|−1, then
    ``d0, d1, …`` avoiding every name in *taken*."""
    taken_set = set(taken) | set(order)
    cache: dict[int, Hashable] = {}
    counter = [0]

    def name(u: int) -> Hashable:
        if u < len(order):
            return order[u]
        if u not in cache:
            while True:
                cand = f"d{counter[0]}"
                counter[0] += 1
                if cand not in taken_set:
                    break
            cache[u] = cand
        return cache[u]

    return name

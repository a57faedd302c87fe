"""Counterexample search for rules and rule schemes (Theorems 1, 2 and 4, by Z3).

:func:`find_counterexample` is the entry point:

- ``check="topology"`` — Thm 1's conclusion: is there an n-G-map G (at most
  ``max_darts`` darts) and a match m such that ``G ⇒ H`` exists and H is not an
  n-G-map?  On a :class:`~gmaprewrite.category.Rule` or on the topology of a
  :class:`~gmaprewrite.schemes.RuleScheme`; replayed with ``category.derive``.
- ``check="embedding"`` — Thm 2's conclusion on a π-embedded rule (concrete labels,
  ``embeddings`` given): H is not an embedded G-map; replayed with ``category.derive``.
  On a scheme — Thm 4's conclusion: the instantiation fails or the application's
  result is not an embedded G-map; replayed with ``schemes.instantiate.apply_scheme``
  in the algebra found by the solver.
- ``check="auto"`` (default) — ``"embedding"`` for schemes and for rules given
  ``embeddings``, ``"topology"`` otherwise.

Beside the bounded search an unbounded (quantified) attempt runs
(:mod:`gmaprewrite.smt.unbounded`): with ``method="auto"`` the bounded search decides
first (it alone finds counterexamples), and when it says ``unsat`` the unbounded
attempt gets :data:`UNBOUNDED_BUDGET` seconds; if it proves the property the verdict
is ``Proved(None, ..., "unbounded")`` (maps of every size), otherwise
``Proved(N, ..., "bounded")``.  ``method="unbounded"`` runs only the quantified
attempt (``Proved`` or ``Unknown``), ``method="bounded"`` only the bounded search.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> L = Graph.undirected("ab", [("a", "b", 2)], {"a": 1, "b": 1})
>>> K = Graph(["a", "b"], node_labels={"a": 1, "b": 1})
>>> R = Graph.undirected("ab", [("a", "a", 2), ("b", "b", 2)], {"a": 1, "b": 1})
>>> from gmaprewrite.category import Rule
>>> cex = find_counterexample(Rule(L, K, R, name="unsew one pair"), 12, 2)
>>> cex.kind, cex.darts
('counterexample', 4)
>>> print(cex.violations[0].condition)
Def 4 cycle
"""

from __future__ import annotations

import numbers
import time
from collections.abc import Iterable
from typing import Any

from ..category.derivation import derive
from ..category.graph import Graph
from ..category.morphism import Morphism
from ..errors import GmapRewriteError, SolverError
from ..gmap.constraints import gmap_violations
from ..gmap.orbit_type import Embedding
from .encoding import BoundedGMap
from .limits import DEFAULT_MAX_MEMORY_MB, EncodingTimeout, check_memory, encoding_deadline
from .results import Counterexample, Proved, Unknown, Verdict, with_note
from .shape import MARK, RuleShape, marker_rule
from .solve import check_bound, check_timeout, dart_namer, matchable_bound, solve_bounded
from .topology import TopologyEncoding
from .unlabelled import (
    ArcLabelling,
    LabelledRule,
    arc_labellings,
    over_labellings,
    replay_lifted,
)

__all__ = ["UNBOUNDED_BUDGET", "find_counterexample", "topology_counterexample"]

#: Seconds given to the unbounded attempt after a bounded proof in ``method="auto"``
#: (it proves the library rules in < 0.1 s; on an unsafe rule it can only time out).
UNBOUNDED_BUDGET = 0.5


def _graphs(rule: Any) -> tuple[Graph, Graph, Graph]:
    return rule.L, rule.K, rule.R


def _is_scheme(rule: Any) -> bool:
    from ..schemes.scheme import RuleScheme

    return isinstance(rule, RuleScheme)


def find_counterexample(
    rule: Any,
    max_darts: int = 16,
    dim: int | None = None,
    *,
    check: str = "auto",
    embeddings: Iterable[Embedding | str] | None = None,
    laws: Iterable[Any] = (),
    timeout: float | None = 60.0,
    minimise: bool = True,
    method: str = "auto",
    nonoverlap: bool = False,
    overlap: bool = False,
    max_memory_mb: float | None = DEFAULT_MAX_MEMORY_MB,
    applied: bool = False,
) -> Verdict:
    """Search a counterexample to the conclusion of Thm 1 / Thm 2 / Thm 4 for *rule*.

    Parameters
    ----------
    rule
        A :class:`~gmaprewrite.category.Rule` of n-topological graphs (node labels are
        embedding values, or ignored for ``check="topology"``) or a
        :class:`~gmaprewrite.schemes.RuleScheme`.
    max_darts
        The bound N ≥ 1 on the darts of G.  ``Proved(N)`` covers every map of at most N
        darts (monotone bound).  A bound below the darts of L (a match is injective:
        no smaller map matches, nothing would be checked) is raised to ``|L|`` and the
        verdict's note says so.
    dim
        n, for a :class:`~gmaprewrite.category.Rule` (default 2).  A scheme applies to
        G-maps of its own dimension: ``dim`` may be omitted or equal to it; any other
        value is refused.
    check
        ``"topology"``, ``"embedding"`` or ``"auto"`` (see the module docstring).
    embeddings
        The embeddings of the map (for concrete rules; schemes use their own).
    laws
        Algebraic laws of the user functions (:mod:`gmaprewrite.smt.laws`), schemes only.
    timeout
        Seconds for the whole check, the building of the encoding included (its
        O(N²) loops watch the clock, :mod:`gmaprewrite.smt.limits`); a time-out gives
        :class:`Unknown`.
    minimise
        Minimise the number of darts of a counterexample.
    method
        ``"auto"`` (bounded, then an unbounded attempt to cover every size),
        ``"bounded"`` or ``"unbounded"`` (see the module docstring).  Schemes: the
        embedding check is bounded only (orbits are not first-order): ``"auto"`` is
        the bounded search and ``"unbounded"`` is refused (a
        :class:`~gmaprewrite.errors.SolverError`), not ignored.
    nonoverlap
        Schemes: only kernel matches satisfying Lemma 2's non-overlap condition (the
        hypothesis of Thm 4).
    overlap
        Schemes: only kernel matches *violating* the non-overlap condition
        (:func:`gmaprewrite.smt.overlap.find_overlap`).
    applied
        Schemes: the rule *as applied* — only kernel matches that application
        accepts (non-overlapping ones and harmless overlaps); a match the library
        refuses (a harmful Lemma 2 overlap) is not a failure and its overlap pattern is
        excluded (:func:`gmaprewrite.smt.schemes.scheme_counterexample`).  What
        ``gr.verify`` and ``gmaprewrite verify`` check.  A DPO rule applies at every
        match: no effect there.
    max_memory_mb
        Refuse (before building anything) a bound whose estimated memory
        (:func:`gmaprewrite.smt.limits.estimate_memory`) exceeds this many MB; default
        :data:`~gmaprewrite.smt.limits.DEFAULT_MAX_MEMORY_MB`, ``None`` for no limit.

    Returns
    -------
    Proved | Counterexample | Unknown

    Raises
    ------
    SolverError
        ``max_darts`` not a positive integer, ``timeout`` not positive (``None`` is no
        limit), ``dim`` negative or, for a scheme, not its dimension; the bound's
        estimated memory above ``max_memory_mb`` (the message gives both figures).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> find_counterexample(load_library()["remove_edge"], 8, dim=1)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.SolverError: rule 'remove_edge' is a rule scheme of dimension 2 (it applies to 2-G-maps), not 1: pass dim=2 or omit dim
    >>> v = find_counterexample(load_library()["flip_flap"], 8, check="topology", method="bounded")
    >>> v.bound
    12
    >>> print(v.note)
    bound raised from 8 to 12 darts: L has 12 darts and no smaller map can match the rule
    """
    max_darts = check_bound(max_darts)
    timeout = check_timeout(timeout)
    if method not in ("auto", "bounded", "unbounded"):
        raise SolverError(f"unknown method {method!r}: use 'auto', 'bounded' or 'unbounded'")
    n = _dimension(rule, dim)
    if check == "auto":
        check = "embedding" if (_is_scheme(rule) or embeddings) else "topology"
    if max_memory_mb is not None:
        embs = list(rule.embeddings) if _is_scheme(rule) else list(embeddings or ())
        size = max(max_darts, len(rule.L.nodes))
        check_memory(size, n, len(embs) if check == "embedding" else 0, max_memory_mb)
    t0 = time.perf_counter()
    try:
        with encoding_deadline(timeout, t0):
            return _find(
                rule,
                max_darts,
                n,
                check,
                embeddings,
                laws,
                timeout,
                minimise,
                method,
                nonoverlap,
                overlap,
                applied,
            )
    except EncodingTimeout:
        return Unknown(
            f"time-out ({timeout:g} s) while building the encoding",
            time.perf_counter() - t0,
        )


def _find(
    rule: Any,
    max_darts: int,
    n: int,
    check: str,
    embeddings: Iterable[Embedding | str] | None,
    laws: Iterable[Any],
    timeout: float | None,
    minimise: bool,
    method: str,
    nonoverlap: bool,
    overlap: bool,
    applied: bool = False,
) -> Verdict:
    if check == "topology":
        return topology_counterexample(
            rule, max_darts, n, timeout=timeout, minimise=minimise, method=method
        )
    if check == "embedding":
        if _is_scheme(rule):
            from .schemes import scheme_counterexample

            return scheme_counterexample(
                rule,
                max_darts,
                timeout=timeout,
                minimise=minimise,
                laws=laws,
                nonoverlap=nonoverlap,
                overlap=overlap,
                method=method,
                applied=applied,
            )
        from .embedding import embedding_counterexample

        if not embeddings:
            raise SolverError(
                "check='embedding' on a rule needs the map's embeddings, e.g. "
                "embeddings=['pos: <1 2> -> point2D']"
            )
        return embedding_counterexample(
            rule, max_darts, n, embeddings, timeout=timeout, minimise=minimise, method=method
        )
    raise SolverError(f"unknown check {check!r}: use 'topology', 'embedding' or 'auto'")


def _dimension(rule: Any, dim: int | None) -> int:
    """The dimension to check *rule* in (see :func:`find_counterexample`'s ``dim``)."""
    if dim is not None and (
        isinstance(dim, bool) or not isinstance(dim, numbers.Integral) or dim < 0
    ):
        raise SolverError(f"dim={dim!r}: the dimension of the maps is an integer n ≥ 0")
    if _is_scheme(rule):
        if dim is not None and dim != rule.dimension:
            d = rule.dimension
            raise SolverError(
                f"rule {rule.name!r} is a rule scheme of dimension {d} (it applies to "
                f"{d}-G-maps), not {dim}: pass dim={d} or omit dim"
            )
        return int(rule.dimension)
    return int(dim) if dim is not None else int(getattr(rule, "dimension", 2))


def topology_counterexample(
    rule: Any,
    max_darts: int,
    n: int,
    *,
    timeout: float | None = 60.0,
    minimise: bool = True,
    method: str = "auto",
) -> Verdict:
    """Thm 1's conclusion for *rule* (a Rule or the topology of a scheme).

    An unlabelled arc of L matches a G-arc of any dimension: the rule is checked as
    each of its arc labellings (:mod:`gmaprewrite.smt.unlabelled`), a counterexample
    replayed through the rule itself.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Rule
    >>> arcs = {"ab": ("a", "b"), "ba": ("b", "a")}            # unlabelled
    >>> L = Graph(["a", "b"], arcs, node_labels={"a": 1, "b": 1})
    >>> R = Graph(["a", "b"], {**arcs, "l": ("a", "a")}, {"a": 1, "b": 1}, {"l": 1})
    >>> cex = topology_counterexample(Rule(L, L, R), 6, 2)
    >>> cex.darts, cex.violations[0].condition
    (2, 'Def 4 adjacent arcs')
    """
    t0 = time.perf_counter()
    max_darts = check_bound(max_darts)
    timeout = check_timeout(timeout)
    L, K, R = _graphs(rule)
    labellings = arc_labellings(L, K, R, n)
    if len(labellings) != 1 or labellings[0].labels:

        def run(lab: ArcLabelling, bound: int, left: float | None) -> Verdict:
            return topology_counterexample(
                LabelledRule(rule, lab), bound, n, timeout=left, minimise=minimise, method=method
            )

        def lift(cex: Counterexample, lab: ArcLabelling) -> Verdict:
            return _lift_topology(rule, cex, lab, n, t0)

        return over_labellings(
            labellings, max_darts, len(L.nodes), t0, timeout, minimise, run, lift
        )
    shape = RuleShape.of(L, K, R, n)
    if shape.no_derivation:
        return Proved(None, time.perf_counter() - t0, "static", shape.no_derivation)
    max_darts, raised = matchable_bound(max_darts, len(shape.order))
    if method == "unbounded":
        raised = ""  # the quantified attempt has no bound
    return with_note(_topology(rule, shape, max_darts, n, t0, timeout, minimise, method), raised)


def _topology(
    rule: Any,
    shape: RuleShape,
    max_darts: int,
    n: int,
    t0: float,
    timeout: float | None,
    minimise: bool,
    method: str,
) -> Verdict:
    from .unbounded import unbounded_topology

    R = shape.R
    L = shape.L

    if method == "unbounded":
        r = unbounded_topology(shape, timeout=timeout)
        if r == "unsat":
            return Proved(None, time.perf_counter() - t0, "unbounded")
        return Unknown(f"unbounded attempt: {r}", time.perf_counter() - t0)
    M = BoundedGMap(max_darts, n, extra=len(shape.added))
    enc = TopologyEncoding(shape, M)
    left = None if timeout is None else max(0.1, timeout - (time.perf_counter() - t0))
    out = solve_bounded(
        M,
        [*enc.match_constraints(), enc.violation()],
        fixed=len(shape.order),
        timeout=left,
        minimise=minimise,
    )
    if out.status == "unknown":
        return Unknown(f"solver: {out.reason}", time.perf_counter() - t0)
    if out.status == "unsat":
        if method == "auto" and not shape.static:
            r = unbounded_topology(shape, timeout=UNBOUNDED_BUDGET)
            if r == "unsat":
                return Proved(
                    None,
                    time.perf_counter() - t0,
                    "unbounded",
                    f"the bounded search up to {max_darts} darts agrees",
                )
        return Proved(max_darts, time.perf_counter() - t0, "bounded")
    names = dart_namer(shape.order, list(R.nodes) + list(L.nodes))
    G = M.decode(out.model, keep=range(len(shape.order)), names=names, labels=lambda u: MARK)
    return replay_topology(rule, shape, G, n, t0, max_darts)


def _lift_topology(rule: Any, cex: Counterexample, lab: ArcLabelling, n: int, t0: float) -> Verdict:
    """Replay a counterexample of one arc labelling through the original rule."""
    import dataclasses

    L, K, R = _graphs(rule)
    try:
        topo = marker_rule(
            L.unlabelled(), K.unlabelled(), R.unlabelled(), getattr(rule, "name", None)
        )
    except GmapRewriteError:
        # not a Def 1 rule (a structural TopologicalRule): the labelled replay stands
        note = f"L's unlabelled arcs matched as {lab.describe()}"
        return with_note(dataclasses.replace(cex, rule=rule), note)
    return replay_lifted(cex, lab, topo, rule, lambda H: gmap_violations(H, n), "a G-map", t0)


def replay_topology(
    rule: Any, shape: RuleShape, G: Graph, n: int, t0: float, bound: int | None
) -> Verdict:
    """Replay a decoded model through ``category.derive`` and the literal checker."""
    topo = marker_rule(
        shape.L.unlabelled(),
        shape.K.unlabelled(),
        shape.R.unlabelled(),
        getattr(rule, "name", None),
    )
    Lm = topo.L
    try:
        match = Morphism.infer(Lm, G, {x: x for x in shape.order})
        der = derive(G, topo, match)
    except GmapRewriteError as exc:
        return Unknown(
            f"model not confirmed by the replay (no derivation: {exc.message}); "
            "this is an encoding bug, please report it",
            time.perf_counter() - t0,
        )
    if gmap_violations(G, n):
        return Unknown(
            "model not confirmed: the decoded G is not a G-map (encoding bug)",
            time.perf_counter() - t0,
        )
    viol = gmap_violations(der.H, n)
    if not viol:
        return Unknown(
            "model not confirmed by the replay: H is a G-map (encoding bug, please report)",
            time.perf_counter() - t0,
        )
    return Counterexample(
        G,
        match,
        der.H,
        tuple(viol),
        time.perf_counter() - t0,
        rule=rule,
        check="topology",
        dimension=n,
        bound=bound,
    )

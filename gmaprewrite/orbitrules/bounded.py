"""Bounded verification of orbit rules, and replayed counterexamples.

The conditions of :mod:`.conditions` and :mod:`.consistency` are meant to hold for
*every* hook orbit.  This module checks that on all hook orbits up to a size, through
the unfoldings (:func:`~gmaprewrite.orbitrules.unfold.unfold_shape`):

- :func:`hook_orbit_shapes` enumerates every connected ⟨o⟩-orbit of at most k darts,
  rooted at its hook dart, once each (darts numbered in the traversal order of
  :func:`~gmaprewrite.orbitrules.unfold.hook_orbit`, commutation (α_iα_j)² = 1 for
  |i − j| ≥ 2 enforced);
- :func:`bounded_check` — topological consistency: for each shape, the unfolded rule
  is checked with the literal Theorem 1 checker (:func:`gmaprewrite.checks.theorem1_violations`)
  and, with ``smt=True``, its *conclusion* is searched by Z3 on maps of up to N darts
  (:func:`gmaprewrite.smt.find_counterexample`, ``check="topology"``);
- :func:`verify_consistency` — embedding consistency: for each shape the unfolded
  scheme is checked against Theorem 4 (:func:`gmaprewrite.checks.theorem4_violations`)
  and, with ``smt=True``, Theorem 4's conclusion is searched by Z3 with uninterpreted
  data (``check="embedding"``);
- :func:`find_orbit_counterexample` — for a rule breaking the conditions: a G-map and
  hook darts where the application gives something that is not a G-map, found by Z3
  on the unfoldings (or, with ``method="exhaustive"``, by enumerating every small
  connected map and hook), **replayed** through the literal unfolding and DPO
  (:func:`~gmaprewrite.orbitrules.unfold.apply_unfolded`) and drawable
  (:meth:`OrbitCounterexample.draw`, :mod:`gmaprewrite.draw`).

Examples
--------
>>> [len(X) for X in hook_orbit_shapes((0,), 2)]
[1, 2]
>>> sorted(len(X) for X in hook_orbit_shapes((0, 1), 4))
[1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 4, 4]
>>> from gmaprewrite.orbitrules.library import load_orbit_library
>>> bounded_check(load_orbit_library()["triangulate"], 4, smt=False).ok
True
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..category.rule import Rule
from ..checks.overlap import overlap_risks
from ..errors import GmapRewriteError, Violation
from ..gmap.constraints import GMapGraph, gmap_violations
from .rule import OrbitRule
from .terms import NotExpressible
from .unfold import HookOrbit, apply_unfolded, hook_orbit, unfold_shape, unfolded_name

__all__ = [
    "MAX_ORBIT",
    "BoundedReport",
    "OrbitCounterexample",
    "ShapeResult",
    "bounded_check",
    "exhaustive_counterexample",
    "find_orbit_counterexample",
    "hook_orbit_shapes",
    "largest_hook_orbit",
    "marked",
    "orbit_overlap_risks",
    "rooted_gmaps",
    "unfolded_topology",
    "verify_consistency",
]


#: The largest hook-orbit bound ``gr.verify`` and ``gmaprewrite verify --max-orbit``
#: accept: the shapes grow exponentially (a ⟨0 1 2⟩ hook has 2 796 shapes of at most 8
#: darts, a ⟨0 1 2 3⟩ hook 3 183 of at most 7) and each unfolding has K darts per rule
#: node; beyond this nothing would finish.
MAX_ORBIT = 16


# -- enumeration -------------------------------------------------------------------------------
def _enumerate(dims: Sequence[int], max_darts: int) -> Iterator[tuple[int, list[list[int]]]]:
    k = len(dims)
    comm = [(p, q) for p in range(k) for q in range(p + 1, k) if abs(dims[p] - dims[q]) >= 2]
    alpha = [[-1] * max_darts for _ in range(k)]

    def ok(count: int) -> bool:
        for p, q in comm:
            A, B = alpha[p], alpha[q]
            for x in range(count):
                if A[B[A[B[x]]]] != x:
                    return False
        return True

    def rec(count: int, slot: int) -> Iterator[tuple[int, list[list[int]]]]:
        while True:
            x, p = divmod(slot, k) if k else (count, 0)
            if x >= count:
                if ok(count):
                    yield count, [row[:count] for row in alpha]
                return
            if alpha[p][x] == -1:
                break
            slot += 1
        cand = [x] + [y for y in range(x + 1, count) if alpha[p][y] == -1]
        if count < max_darts:
            cand.append(count)
        for y in cand:
            alpha[p][x] = y
            alpha[p][y] = x
            yield from rec(max(count, y + 1), slot + 1)
            alpha[p][x] = -1
            alpha[p][y] = -1

    if k == 0:
        yield 1, []
        return
    yield from rec(1, 0)


def hook_orbit_shapes(orbit: Sequence[int], max_darts: int) -> list[HookOrbit]:
    """Every connected ⟨orbit⟩-orbit of at most *max_darts* darts, rooted at its hook."""
    dims = list(orbit)
    out = []
    for count, rows in _enumerate(dims, max_darts):

        class _View:
            @staticmethod
            def alpha(x: int, i: int, rows: list[list[int]] = rows) -> int:
                return rows[dims.index(i)][x]

        X = hook_orbit(_View, 0, dims)
        assert len(X) == count
        out.append(X)
    return out


def largest_hook_orbit(orbit: Sequence[int]) -> int | None:
    """The most darts an ⟨orbit⟩-orbit has on any G-map, or ``None`` when it has no
    bound: two adjacent dimensions i, i+1 close cycles of any length; pairwise
    non-adjacent ones give at most 2^k darts (αi αj is an involution when |i − j| ≥ 2,
    so the orbit is an image of (ℤ/2)^k).  So :func:`hook_orbit_shapes` up to this
    many darts lists every shape.

    Examples
    --------
    >>> largest_hook_orbit((0, 2)), largest_hook_orbit((0, 1)), largest_hook_orbit(())
    (4, None, 1)
    >>> max(len(X) for X in hook_orbit_shapes((0, 2), 16))
    4
    """
    dims = sorted(set(orbit))
    if any(b - a == 1 for a, b in itertools.pairwise(dims)):
        return None
    return 2 ** len(dims)


def rooted_gmaps(n: int, max_darts: int) -> list[GMapGraph]:
    """Every connected n-G-map of at most *max_darts* darts, rooted at dart 0 (darts in
    traversal order), as literal G-maps (no embedding): the exhaustive search space."""
    from ..gmap.topological import gmap_graph

    out = []
    for count, rows in _enumerate(list(range(n + 1)), max_darts):
        pairs = {
            i: [(x, rows[i][x]) for x in range(count) if x <= rows[i][x]] for i in range(n + 1)
        }
        G = gmap_graph(n, list(range(count)), pairs)
        out.append(GMapGraph(G, n))
    return out


# -- unfoldings -----------------------------------------------------------------------------------
def unfolded_topology(rule: OrbitRule, X: HookOrbit) -> Rule:
    """The topological rule of the unfolding on the shape *X*: its L, K, R with every
    node labelled by one mark ``"•"`` (a Def 1 rule that adds nodes needs labels on
    them; Theorem 1 reads only nodes and arcs).

    >>> from gmaprewrite.orbitrules.library import load_orbit_library
    >>> X = hook_orbit_shapes((0, 2), 4)[-1]
    >>> r = unfolded_topology(load_orbit_library()["insert_vertex"], X)
    >>> len(X), sorted(r.added_nodes)
    (4, ['n1__0', 'n1__1', 'n1__2', 'n1__3'])
    """
    from .unfold import _side_graph

    L = _side_graph(rule, "L", X)
    R = _side_graph(rule, "R", X)
    L = L.with_node_labels(dict.fromkeys(L.nodes, "•"))
    R = R.with_node_labels(dict.fromkeys(R.nodes, "•"))
    return Rule.from_sides(L, R, name=f"{rule.name}_unfolded")


@dataclass(frozen=True)
class ShapeResult:
    """The verdict on one hook-orbit shape."""

    size: int
    theorem: tuple[Violation, ...]
    verdict: Any = None

    @property
    def ok(self) -> bool:
        bad_smt = self.verdict is not None and getattr(self.verdict, "kind", "") == "counterexample"
        return not self.theorem and not bad_smt


@dataclass
class BoundedReport:
    """The result of :func:`bounded_check` / :func:`verify_consistency`."""

    rule: OrbitRule
    max_orbit: int
    results: list[ShapeResult] = field(default_factory=list)
    counterexample: OrbitCounterexample | None = None
    seconds: float = 0.0
    what: str = "topology"

    @property
    def ok(self) -> bool:
        return all(r.ok for r in self.results) and self.counterexample is None

    @property
    def shapes(self) -> int:
        return len(self.results)

    def __str__(self) -> str:
        bad = [r for r in self.results if not r.ok]
        head = (
            f"{self.rule.name}: {self.what} on {self.shapes} hook orbit(s) of at most "
            f"{self.max_orbit} darts — {'ok' if self.ok else f'{len(bad)} failing'} "
            f"({self.seconds:.2f} s)"
        )
        lines = [head]
        refused = [
            r for r in self.results if "that apply refuses" in str(getattr(r.verdict, "note", ""))
        ]
        if refused:
            lines.append(
                f"  on {len(refused)} hook orbit(s) the matches apply refuses (harmful Lemma 2 "
                "overlaps) were excluded: the rule as applied"
            )
        for r in bad[:3]:
            why = "; ".join(str(v) for v in r.theorem[:2]) or "Z3 found a counterexample"
            lines.append(f"  orbit of {r.size} darts: {why}")
        if self.counterexample is not None:
            lines.append("  " + str(self.counterexample).replace("\n", "\n  "))
        return "\n".join(lines)


def bounded_check(
    rule: OrbitRule,
    max_orbit: int = 6,
    *,
    smt: bool = True,
    max_darts: int | None = None,
    timeout: float = 30.0,
    stop: bool = True,
) -> BoundedReport:
    """Topological consistency on every hook orbit of at most *max_orbit* darts.

    For each shape: Theorem 1's conditions on the unfolding (literal checker) and, with
    *smt*, a Z3 search for a map of at most *max_darts* darts (default: the unfolded
    L plus 4) on which the unfolding's application is not a G-map; a model is replayed
    (:class:`OrbitCounterexample`) and, with *stop*, ends the check.
    """
    from ..checks import theorem1_violations

    t0 = time.perf_counter()
    rep = BoundedReport(rule, max_orbit)
    for X in hook_orbit_shapes(rule.orbit, max_orbit):
        top = unfolded_topology(rule, X)
        th = tuple(theorem1_violations(top, rule.dimension))
        verdict = None
        if smt:
            from ..smt import find_counterexample

            N = max_darts if max_darts is not None else len(top.L.nodes) + 4
            verdict = find_counterexample(top, N, rule.dimension, check="topology", timeout=timeout)
            if getattr(verdict, "kind", "") == "counterexample" and rep.counterexample is None:
                rep.counterexample = _from_smt(rule, verdict)
        rep.results.append(ShapeResult(len(X), th, verdict))
        if stop and rep.counterexample is not None:
            break
    rep.seconds = time.perf_counter() - t0
    return rep


def verify_consistency(
    rule: OrbitRule,
    max_orbit: int = 4,
    *,
    smt: bool = False,
    max_darts: int | None = None,
    timeout: float = 30.0,
    applied: bool = False,
) -> BoundedReport:
    """Embedding consistency on every hook orbit of at most *max_orbit* darts: the
    unfolded scheme against Theorem 4 (literal checker, sound term normalisation) and,
    with *smt*, Theorem 4's conclusion searched by Z3 with uninterpreted data.
    Rules with gathers unfold only at a match: they are reported as not checked.

    ``applied=True`` (what ``gr.verify`` and ``gmaprewrite verify`` ask): Z3 searches
    the matches application accepts (``find_counterexample(..., applied=True)``): a
    harmful Lemma 2 overlap of the unfolding is refused by every application path (the
    engine's plan decides it syntactically, as for schemes; the numpy path refuses a
    clash of values in one orbit, and applies only where the values agree, which gives
    a consistent map), so it is not a counterexample to the rule as applied — it is the
    overlap risk that ``check`` reports (:func:`orbit_overlap_risks`)."""
    from ..checks import theorem4_violations

    t0 = time.perf_counter()
    rep = BoundedReport(rule, max_orbit, what="embedding consistency")
    for X in hook_orbit_shapes(rule.orbit, max_orbit):
        try:
            scheme = unfold_shape(rule, X)
        except NotExpressible as exc:
            from ..smt import Unknown

            rep.results.append(ShapeResult(len(X), (), Unknown(exc.message)))
            continue
        th = tuple(theorem4_violations(scheme))
        verdict = None
        if smt:
            from ..smt import find_counterexample

            N = max_darts if max_darts is not None else len(scheme.L.nodes) + 2
            verdict = find_counterexample(
                scheme, N, check="embedding", timeout=timeout, applied=applied
            )
        rep.results.append(ShapeResult(len(X), th, verdict))
    rep.seconds = time.perf_counter() - t0
    return rep


def orbit_overlap_risks(rule: OrbitRule, max_orbit: int = 4) -> list[Any]:
    """Lemma 2 at the rule level for an orbit rule: the overlap risks
    (:func:`gmaprewrite.checks.overlap_risks`) of the unfolding of every hook-orbit
    shape of at most *max_orbit* darts, in shape order.  An application unfolds the
    rule on its hook orbit and refuses a match whose overlap is harmful (two terms in
    one orbit), as for rule schemes; these are the risks ``check`` lists and ``verify``
    does not count as failures.  Shapes that unfold only at a match (gathers) are
    skipped.  Without a registered overlap decider (``gr.check`` registers the Z3 one),
    a pair the witness search cannot settle stays ``"undecided"``: counted as a
    possible overlap, and each match is checked.

    Examples
    --------
    >>> from gmaprewrite.orbitrules.library import load_orbit_library
    >>> lib = load_orbit_library()
    >>> risks = orbit_overlap_risks(lib["sew_a2"], 2)
    >>> len(risks), sum(r.harmful for r in risks)
    (7, 4)
    >>> orbit_overlap_risks(lib["unsew_a2"], 4)
    []
    """
    out: list[Any] = []
    for X in hook_orbit_shapes(rule.orbit, max_orbit):
        try:
            scheme = unfold_shape(rule, X)
        except (NotExpressible, GmapRewriteError):
            continue  # unfolds only at a match, or malformed (E1-E4 / Thm 1 say why)
        out += overlap_risks(scheme)
    return out


# -- counterexamples ---------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class OrbitCounterexample:
    """A map and hook darts on which the orbit rule's application is not a G-map,
    replayed through the literal unfolding and DPO."""

    rule: OrbitRule
    G: GMapGraph
    hooks: Mapping[str, Any]
    application: Any
    violations: tuple[Violation, ...]
    source: str
    verdict: Any = None

    @property
    def H(self) -> Any:
        return self.application.H

    def __str__(self) -> str:
        hooks = ", ".join(f"{h} ↦ {d!r}" for h, d in self.hooks.items())
        lines = [
            f"counterexample to {self.rule.name} ({self.source}): a {self.G.dimension}-G-map of "
            f"{len(self.G.darts)} darts, hooks {hooks}; the result is not a G-map:"
        ]
        lines += [f"  - {v}" for v in self.violations[:6]]
        return "\n".join(lines)

    def draw(self, path: str | Path | None = None, **options: Any) -> Any:
        """The picture of the replayed derivation (the two DPO squares of the
        unfolding): saved to *path* (``.svg``/``.png``) or returned as a Figure."""
        from .. import draw

        if path is None:
            return draw.draw_derivation(self.application.derivation, **options)
        return draw.save(self.application.derivation, path, **options)


def _replay(
    rule: OrbitRule, G: GMapGraph, hooks: Mapping[str, Any], source: str, verdict: Any = None
) -> OrbitCounterexample | None:
    try:
        app = apply_unfolded(rule, G, hooks)
    except GmapRewriteError:
        return None
    bad = gmap_violations(app.H, G.dimension)
    if not bad:
        return None
    return OrbitCounterexample(rule, G, dict(hooks), app, tuple(bad), source, verdict)


def marked(G: Any, n: int) -> GMapGraph:
    """*G* (a literal graph) as a G-map embedded by one constant mark on ⟨0 … n⟩: the
    labels a Def 1 rule needs to add darts when the map has no data."""
    from ..category.labels import Labels
    from ..gmap.orbit_type import Embedding, OrbitType

    mark = Embedding("mark", OrbitType(range(n + 1)), "real")
    graph = G.with_node_labels({v: Labels(mark=0) for v in G.nodes})
    return GMapGraph(graph, n, (mark,))


def _from_smt(rule: OrbitRule, verdict: Any) -> OrbitCounterexample | None:
    G = marked(verdict.G, rule.dimension)
    hooks = {h: verdict.match.node(unfolded_name(h, 0)) for h in rule.hooks}
    return _replay(rule, G, hooks, "z3", verdict)


def exhaustive_counterexample(rule: OrbitRule, max_darts: int = 6) -> OrbitCounterexample | None:
    """Search every connected n-G-map of at most *max_darts* darts and every choice of
    hook darts for a replayed counterexample (no solver)."""
    import itertools

    for G0 in rooted_gmaps(rule.dimension, max_darts):
        G = marked(G0.graph, rule.dimension)
        darts = list(G.darts)
        for hs in itertools.permutations(darts, len(rule.hooks)):
            cex = _replay(rule, G, dict(zip(rule.hooks, hs)), "exhaustive")
            if cex is not None:
                return cex
    return None


def find_orbit_counterexample(
    rule: OrbitRule,
    max_orbit: int = 4,
    *,
    method: str = "auto",
    max_darts: int | None = None,
    timeout: float = 30.0,
) -> OrbitCounterexample | None:
    """A replayed counterexample to the topological consistency of *rule*, or ``None``.

    ``method="z3"``: :func:`bounded_check` with the SMT layer on the unfoldings;
    ``"exhaustive"``: :func:`exhaustive_counterexample`; ``"auto"``: Z3 when
    :mod:`gmaprewrite.smt` imports, else exhaustive.
    """
    if method == "auto":
        try:
            import gmaprewrite.smt  # noqa: F401

            method = "z3"
        except ImportError:  # pragma: no cover - z3 is a dependency
            method = "exhaustive"
    if method == "z3":
        return bounded_check(
            rule, max_orbit, smt=True, max_darts=max_darts, timeout=timeout
        ).counterexample
    if method == "exhaustive":
        return exhaustive_counterexample(rule, max_darts or 6)
    raise GmapRewriteError(f"unknown method {method!r}: use 'auto', 'z3' or 'exhaustive'")

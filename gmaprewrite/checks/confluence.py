"""Local confluence of a small set of G-map rule schemes, by joining critical pairs.

A rule set is **locally confluent** when every divergence ``H1 ⇐ G ⇒ H2`` (one step
each) can be joined: ``H1 ⇒* K ⇐* H2`` with K the same G-map up to isomorphism.  By
the Critical Pair Lemma it suffices to join the critical pairs (Ehrig et al.,
Thm 6.28; for rules with attributes the pairs must be joined for every value, here
they are joined for the generic values of the witness, see
:mod:`gmaprewrite.checks.critical_pairs`).  For each critical pair of every two rules
of the set, :func:`join` rewrites both results with every rule at every match, breadth
first, up to depth k, and reports

- ``joinable``, with the two joining derivations (each a list of ``(rule, kernel
  match)`` steps) and the common map;
- ``not joinable`` when both sides were explored completely (no new map within the
  depth and the state budget) and met nowhere;
- ``unknown`` otherwise (the depth or the state budget was reached first).

Everything is literal (:func:`gmaprewrite.schemes.independence.scheme_step`), for small
maps.

Examples
--------
Two recolourings of one face are strictly confluent (joined in zero steps); some
pairs of colour propagation and recolouring are not joined within one step, and as
the rules keep producing maps the search cannot say more (``unknown``):

>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> rules = {k: lib[k] for k in ("red_face", "propagate_color")}
>>> rep = local_confluence(rules, max_darts=2, depth=1)
>>> sorted({(j.pair.first.name, j.pair.second.name, j.verdict) for j in rep.joinings})
[('propagate_color', 'propagate_color', 'joinable'), ('propagate_color', 'propagate_color', 'unknown'), ('red_face', 'propagate_color', 'joinable'), ('red_face', 'propagate_color', 'unknown'), ('red_face', 'red_face', 'joinable')]
>>> rep.verdict
'unknown'
"""

from __future__ import annotations

import contextlib
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..category.isomorphism import is_isomorphic
from ..errors import GmapRewriteError
from ..gmap.constraints import GMapGraph
from ..schemes.independence import scheme_step
from ..schemes.instantiate import find_kernel_matches
from ..schemes.scheme import RuleScheme
from .critical_pairs import CriticalPair, _params, critical_pairs

__all__ = ["Joining", "LocalConfluence", "join", "local_confluence"]

Step = tuple[str, Mapping[Hashable, Hashable]]


@dataclass(frozen=True, eq=False)
class Joining:
    """The attempt to join one critical pair (see the module docstring)."""

    pair: CriticalPair
    verdict: str
    left: tuple[Step, ...] = ()
    right: tuple[Step, ...] = ()
    common: GMapGraph | None = None
    explored: int = 0

    def describe(self) -> str:
        """One line and, when joinable, the two derivations."""
        head = (
            f"{self.pair.first.name} × {self.pair.second.name} ({self.pair.kind}, "
            f"{self.pair.outcome}): {self.verdict}"
        )
        if self.verdict != "joinable":
            return f"{head} ({self.explored} maps explored)"

        def path(steps: tuple[Step, ...]) -> str:
            return " ⇒ ".join(f"{r} at {dict(m)}" for r, m in steps) or "(no step)"

        return f"{head}\n  H1 ⇒ {path(self.left)}\n  H2 ⇒ {path(self.right)}"


def _key(G: GMapGraph) -> tuple:
    return (len(G.graph.nodes), tuple(sorted(map(repr, G.graph.node_labels.values()))))


class _States:
    """Maps seen, up to isomorphism, each with the derivation that reached it."""

    def __init__(self) -> None:
        self.buckets: dict[tuple, list[tuple[GMapGraph, tuple[Step, ...]]]] = {}
        self.count = 0

    def find(self, G: GMapGraph) -> tuple[Step, ...] | None:
        for H, path in self.buckets.get(_key(G), ()):
            if is_isomorphic(H.graph, G.graph):
                return path
        return None

    def add(self, G: GMapGraph, path: tuple[Step, ...]) -> bool:
        if self.find(G) is not None:
            return False
        self.buckets.setdefault(_key(G), []).append((G, path))
        self.count += 1
        return True


def _successors(
    G: GMapGraph, rules: Mapping[str, RuleScheme], params: Mapping[str, Any] | None
) -> list[tuple[Step, GMapGraph]]:
    out = []
    for name, s in rules.items():
        if s.dimension != G.dimension:
            continue
        p = _params(s, params)
        for m in find_kernel_matches(s, G):
            with contextlib.suppress(GmapRewriteError):  # the rule does not apply there
                st = scheme_step(s, G, m, p)
                out.append(((name, dict(st.node_map)), st.H))
    return out


def join(
    cp: CriticalPair,
    rules: Mapping[str, RuleScheme],
    depth: int = 2,
    *,
    params: Mapping[str, Any] | None = None,
    max_states: int = 500,
) -> Joining:
    """Try to join the two results of a critical pair with *rules*, up to *depth* steps
    on each side (module docstring).

    Examples
    --------
    >>> from gmaprewrite.checks.critical_pairs import critical_pairs
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> cp = critical_pairs(lib["fold_edge"], lib["fold_edge"], 2)[0]   # one edge split twice
    >>> j = join(cp, {"fold_edge": lib["fold_edge"]}, depth=1)
    >>> j.verdict                    # the two splits are mirror images: isomorphic at once
    'joinable'
    >>> (j.left, j.right)
    ((), ())
    """
    try:
        H1, H2 = cp.first.H, cp.second.H
    except GmapRewriteError:
        return Joining(cp, "unknown")
    sides = [_States(), _States()]
    sides[0].add(H1, ())
    sides[1].add(H2, ())
    frontier: list[list[tuple[GMapGraph, tuple[Step, ...]]]] = [[(H1, ())], [(H2, ())]]

    def meet() -> Joining | None:
        for bucket in sides[0].buckets.values():
            for G, p in bucket:
                q = sides[1].find(G)
                if q is not None:
                    return Joining(cp, "joinable", p, q, G, sides[0].count + sides[1].count)
        return None

    found = meet()
    if found is not None:
        return found
    complete = True
    for _level in range(depth):
        for k in (0, 1):
            nxt = []
            for G, path in frontier[k]:
                for step, H in _successors(G, rules, params):
                    if sides[k].count >= max_states:
                        complete = False
                        break
                    if sides[k].add(H, (*path, step)):
                        nxt.append((H, (*path, step)))
            frontier[k] = nxt
        found = meet()
        if found is not None:
            return found
        if not frontier[0] and not frontier[1]:
            break
    explored = sides[0].count + sides[1].count
    exhausted = complete and not frontier[0] and not frontier[1]
    return Joining(cp, "not joinable" if exhausted else "unknown", explored=explored)


@dataclass(frozen=True, eq=False)
class LocalConfluence:
    """Every critical pair of a rule set and the attempt to join it."""

    names: tuple[str, ...]
    joinings: tuple[Joining, ...]

    @property
    def verdict(self) -> str:
        """``locally confluent`` (every pair joinable), ``not locally confluent`` (some
        pair not joinable) or ``unknown`` — at the bound of the critical pairs."""
        vs = {j.verdict for j in self.joinings}
        if "not joinable" in vs:
            return "not locally confluent"
        if "unknown" in vs:
            return "unknown"
        return "locally confluent"

    def text(self) -> str:
        """The verdict and one entry per critical pair."""
        lines = [f"{', '.join(self.names)}: {self.verdict}"]
        lines += [j.describe() for j in self.joinings]
        return "\n".join(lines)


def local_confluence(
    rules: Mapping[str, RuleScheme],
    *,
    max_darts: int | None = None,
    margin: int = 0,
    depth: int = 2,
    names: Sequence[str] | None = None,
    params: Mapping[str, Any] | None = None,
    max_states: int = 500,
) -> LocalConfluence:
    """Join every critical pair of every two rules of *rules* (or of *names*) with those
    rules, up to *depth* (module docstring)."""
    chosen = list(names) if names is not None else list(rules)
    sub = {k: rules[k] for k in chosen}
    out = []
    for i, a in enumerate(chosen):
        for b in chosen[i:]:
            for cp in critical_pairs(sub[a], sub[b], max_darts, params=params, margin=margin):
                out.append(join(cp, sub, depth, params=params, max_states=max_states))
    return LocalConfluence(tuple(chosen), tuple(out))

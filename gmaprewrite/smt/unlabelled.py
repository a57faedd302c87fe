"""Unlabelled pattern arcs: an arc of L without a label matches a G-arc of *any* label.

A morphism preserves only the labels that are defined (SPEC §1), so an arc of L
labelled ⊥ is matched by an arc of G of any dimension 0..n; under Def 1 it lies in K
and R, unlabelled there too, and H keeps the G-arc with its label (SPEC §2).  The
encodings of :mod:`gmaprewrite.smt` reason about labelled rules (the match fixes the
G-arc of each label at each matched dart), so a rule with unlabelled L arcs is checked
as the set of its **arc labellings**: one fully labelled rule per choice of a dimension
for each unlabelled arc of L (the same dimension given to that arc in K and R).  A
match of the original rule *is* a match of exactly one labelling (the labels of the
G-arcs it picks), with the same D and H, so

- a counterexample exists for the rule iff one exists for some labelling (and it is
  replayed through the *original* rule, :func:`lift_match`);
- the rule is proved iff every labelling is.

Labellings that give two L arcs from one node the same label are dropped (no injective
match into a G-map: a dart has one i-arc); so are, for rules that break Def 1, the
labellings contradicting a label that R gives an arc unlabelled in L (the pushout would
clash).  More than :data:`MAX_LABELLINGS` labellings is refused.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> L = Graph(["a", "b"], {"ab": ("a", "b"), "ba": ("b", "a")})
>>> labs = arc_labellings(L, L, L, 1)
>>> [lab.describe() for lab in labs]
['ab: 0, ba: 0', 'ab: 0, ba: 1', 'ab: 1, ba: 0', 'ab: 1, ba: 1']
>>> labs[1].R.arc_label("ba")
1
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Hashable
from dataclasses import dataclass
from numbers import Integral
from typing import Any

from ..category.derivation import derive
from ..category.graph import Graph
from ..category.morphism import Morphism
from ..errors import GmapRewriteError, SolverError
from .results import Counterexample, Proved, Unknown, Verdict, with_note

__all__ = [
    "MAX_LABELLINGS",
    "ArcLabelling",
    "LabelledRule",
    "arc_labellings",
    "lift_match",
    "over_labellings",
    "replay_lifted",
    "unlabelled_arcs",
]

Arc = Hashable

#: The most arc labellings checked one by one (3⁶ = 729: six unlabelled arcs in 2D).
MAX_LABELLINGS = 729


@dataclass(frozen=True)
class ArcLabelling:
    """One choice of a dimension for each unlabelled arc of L, and the labelled rule."""

    labels: tuple[tuple[Arc, int], ...]
    L: Graph
    K: Graph
    R: Graph

    def describe(self) -> str:
        """``"ab: 0, ba: 1"`` (arcs in L's order)."""
        return ", ".join(f"{_fmt(e)}: {i}" for e, i in self.labels)


def _fmt(x: object) -> str:
    return x if isinstance(x, str) else repr(x)


def unlabelled_arcs(L: Graph) -> list[Arc]:
    """The arcs of L labelled ⊥, in L's order."""
    return [e for e, _s, _t, lab in L.arc_items() if lab is None]


def _dim(lab: object) -> int | None:
    if isinstance(lab, Integral) and not isinstance(lab, bool):
        return int(lab)
    return None


def arc_labellings(
    L: Graph, K: Graph, R: Graph, n: int, *, limit: int = MAX_LABELLINGS
) -> list[ArcLabelling]:
    """Every labelling of the unlabelled arcs of L that an injective match into an
    n-G-map can realise (see the module docstring); ``[ArcLabelling((), L, K, R)]``
    when L has no unlabelled arc.

    Raises
    ------
    SolverError
        More than *limit* labellings.

    Examples
    --------
    >>> from gmaprewrite.category import Graph
    >>> L = Graph(["a", "b"], {"ab": ("a", "b"), "ba": ("b", "a"), "l": ("a", "a")},
    ...           arc_labels={"ab": 0, "ba": 0})
    >>> [lab.describe() for lab in arc_labellings(L, L, L, 2)]   # a has its 0-arc already
    ['l: 1', 'l: 2']
    """
    free = unlabelled_arcs(L)
    if not free:
        return [ArcLabelling((), L, K, R)]
    used: dict[Hashable, set[int]] = {}
    for _e, s, _t, lab in L.arc_items():
        i = _dim(lab)
        if i is not None:
            used.setdefault(s, set()).add(i)
    choices: list[list[int]] = []
    for e in free:
        r = R.arc_label(e) if R.has_arc(e) else None
        dims = [i for i in range(n + 1) if r is None or _dim(r) == i]
        choices.append(dims)
    out: list[tuple[int, ...]] = []
    pick: list[int] = []

    def go(k: int) -> None:
        if k == len(free):
            out.append(tuple(pick))
            if len(out) > limit:
                raise SolverError(
                    f"L has {len(free)} unlabelled arcs: more than {limit} labellings "
                    "(each matches a G-arc of any dimension) to check one by one; label "
                    "some of them"
                )
            return
        s = L.source(free[k])
        taken = used.setdefault(s, set())
        for i in choices[k]:
            if i in taken:
                continue  # two arcs of one label from s: no injective match
            taken.add(i)
            pick.append(i)
            go(k + 1)
            pick.pop()
            taken.discard(i)

    go(0)
    result = []
    for combo in out:
        labels = dict(zip(free, combo))
        result.append(
            ArcLabelling(
                tuple(labels.items()),
                L.with_arc_labels(labels),
                K.with_arc_labels({e: i for e, i in labels.items() if K.has_arc(e)}),
                R.with_arc_labels({e: i for e, i in labels.items() if R.has_arc(e)}),
            )
        )
    return result


def lift_match(L: Graph, match: Morphism) -> Morphism:
    """The match of the original L (unlabelled arcs) that a match of one of its arc
    labellings is: same node and arc images (arc names are shared)."""
    return Morphism(L, match.cod, match.node_map, {e: match.arc(e) for e in L.arcs})


def replay_lifted(
    cex: Counterexample,
    lab: ArcLabelling,
    replayed: Any,
    rule: object,
    violations: Callable[[Graph], list],
    what: str,
    t0: float,
) -> Verdict:
    """A counterexample of one arc labelling, replayed through the original rule: the
    lifted match (:func:`lift_match`) on *replayed* (the original rule, or its marker
    form), ``derive``, then the literal *violations* of H; an
    :class:`~gmaprewrite.smt.Unknown` when the replay does not confirm it (H is *what*:
    "a G-map", "an embedded G-map").  The counterexample keeps *rule* and notes the
    labelling."""
    note = f"L's unlabelled arcs matched as {lab.describe()}"
    try:
        m = lift_match(replayed.L, cex.match)
        der = derive(cex.G, replayed, m)
    except GmapRewriteError as exc:
        return Unknown(
            f"model not confirmed by the replay on the rule itself ({note}; no derivation: "
            f"{exc.message}); this is an encoding bug, please report it",
            time.perf_counter() - t0,
        )
    viol = violations(der.H)
    if not viol:
        return Unknown(
            f"model not confirmed by the replay on the rule itself ({note}): H is {what} "
            "(encoding bug, please report)",
            time.perf_counter() - t0,
        )
    return with_note(
        dataclasses.replace(cex, match=m, H=der.H, violations=tuple(viol), rule=rule), note
    )


class LabelledRule:
    """One arc labelling of a rule, as the encodings read it (``L``, ``K``, ``R``,
    ``name``; a :class:`~gmaprewrite.category.Rule` when the original is one)."""

    def __new__(cls, rule: object, lab: ArcLabelling):  # type: ignore[misc]
        from ..category.rule import Rule
        from ..errors import RuleError

        name = getattr(rule, "name", None)
        if isinstance(rule, Rule):
            try:
                return Rule(lab.L, lab.K, lab.R, name=name)
            except RuleError:
                pass
        self = object.__new__(cls)
        self.L, self.K, self.R, self.name = lab.L, lab.K, lab.R, name
        return self


def over_labellings(
    labellings: list[ArcLabelling],
    max_darts: int,
    darts_of_L: int,
    t0: float,
    timeout: float | None,
    minimise: bool,
    run: Callable[[ArcLabelling, int, float | None], Verdict],
    lift: Callable[[Counterexample, ArcLabelling], Verdict],
) -> Verdict:
    """Check every labelling with *run* and combine the verdicts (module docstring).

    A counterexample of one labelling is replayed on the original rule by *lift*; with
    *minimise* the later labellings are searched below its size, so the one returned
    is the smallest.  Any undecided labelling (and no counterexample) gives
    :class:`Unknown`; ``Proved`` needs every labelling proved.
    """
    k = len(labellings)
    free = ", ".join(_fmt(e) for e, _ in labellings[0].labels) if labellings else ""
    if not labellings:
        return Proved(
            None,
            time.perf_counter() - t0,
            "static",
            "no labelling of L's unlabelled arcs gives an injective match into a G-map",
        )
    best: Verdict | None = None
    unknown: list[tuple[ArcLabelling, Unknown]] = []
    proved: list[Proved] = []
    bound = max_darts
    for lab in labellings:
        left = None if timeout is None else timeout - (time.perf_counter() - t0)
        if left is not None and left <= 0:
            unknown.append((lab, Unknown("time-out before this labelling was checked")))
            continue
        v = run(lab, bound, left)
        if isinstance(v, Counterexample):
            lifted = lift(v, lab)
            if not isinstance(lifted, Counterexample):
                unknown.append((lab, lifted))  # type: ignore[arg-type]
                continue
            if best is None or lifted.darts < best.darts:  # type: ignore[union-attr]
                best = lifted
            if not minimise or best.darts <= darts_of_L:  # type: ignore[union-attr]
                break
            bound = best.darts - 1  # type: ignore[union-attr]
        elif isinstance(v, Unknown):
            unknown.append((lab, v))
        else:
            proved.append(v)
    took = time.perf_counter() - t0
    if best is not None:
        return dataclasses.replace(best, seconds=took, bound=max_darts)  # type: ignore[arg-type]
    if unknown:
        lab, u = unknown[0]
        return Unknown(
            f"{len(unknown)} of the {k} labellings of L's unlabelled arcs ({free}) "
            f"undecided, e.g. {lab.describe()}: {u.reason}",
            took,
        )
    every = f"every labelling of L's unlabelled arcs {free} ({k}; each matches a G-arc of any dimension)"
    if all(p.method == "static" for p in proved):
        why = sorted({p.note for p in proved})
        return Proved(None, took, "static", f"{every}: no derivation ({'; '.join(why[:3])})")
    if all(p.bound is None for p in proved):
        return Proved(None, took, "unbounded", every)
    return Proved(max_darts, took, "bounded", every)

"""Verdicts of the SMT layer: :class:`Proved`, :class:`Counterexample`, :class:`Unknown`.

Every check of :mod:`gmaprewrite.smt` returns one of these values; nothing is raised for
a failed property.  A :class:`Counterexample` is always *replayed*: ``G`` is a literal
(embedded) G-map, ``match`` a :class:`~gmaprewrite.category.Morphism`, ``H`` the result
of the project's own literal derivation (``category.derive`` for rules,
``schemes.instantiate.apply_scheme`` for schemes) and ``violations`` what the project's
literal checkers say about it.  A time-out or a model the replay does not confirm is an
:class:`Unknown` — never a pass.

Examples
--------
>>> p = Proved(16, 0.05, "bounded")
>>> print(p)
Proved up to 16 darts (bounded, 0.05 s)
>>> bool(p), p.proved, Unknown("timeout").proved
(True, True, False)
>>> print(Proved(None, 0.01, "unbounded"))
Proved for maps of every size (unbounded, 0.01 s)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..category.graph import Graph
from ..category.morphism import Morphism
from ..errors import Violation

__all__ = ["Counterexample", "Proved", "Unknown", "Verdict", "with_note"]


@dataclass(frozen=True)
class Proved:
    """No counterexample exists.

    Attributes
    ----------
    bound
        The number of darts up to which the property holds (every map of at most
        ``bound`` darts — the search is monotone, see :mod:`gmaprewrite.smt.encoding`);
        ``None`` when the unbounded (quantified) encoding settled it: maps of every size.
    seconds
        Wall-clock time of the whole check.
    method
        ``"bounded"``, ``"unbounded"``, ``"static"`` (decided without the solver: no
        direct derivation exists on any G-map, so ``bound`` is ``None``),
        ``"exhaustive"`` (enumeration), possibly with a qualifier such as
        ``"bounded (collect abstracted)"``.
    note
        Anything else the reader must know, e.g. that the bound was raised to the
        darts of L (:func:`gmaprewrite.smt.solve.matchable_bound`).
    """

    bound: int | None
    seconds: float
    method: str = "bounded"
    note: str = ""

    proved = True
    kind = "proved"

    def __bool__(self) -> bool:
        return True

    def __str__(self) -> str:
        where = "for maps of every size" if self.bound is None else f"up to {self.bound} darts"
        extra = f"; {self.note}" if self.note else ""
        return f"Proved {where} ({self.method}, {self.seconds:.2f} s{extra})"


@dataclass(frozen=True)
class Unknown:
    """The question was not settled (solver time-out, unsupported feature, model not
    confirmed by the replay).  Never a pass."""

    reason: str
    seconds: float = 0.0

    proved = False
    kind = "unknown"

    def __bool__(self) -> bool:
        return False

    def __str__(self) -> str:
        return f"Unknown ({self.reason}; {self.seconds:.2f} s)"


@dataclass(frozen=True, eq=False)
class Counterexample:
    """A concrete, replayed failure.

    Attributes
    ----------
    G
        The literal G-map (a :class:`~gmaprewrite.category.Graph`: darts as nodes,
        arcs labelled 0..n; embedded checks label darts with
        :class:`~gmaprewrite.category.Labels` records).
    match
        The match ``L → G`` (for schemes: the kernel match ``Lα → G``).
    H
        The result of the replayed literal derivation, or ``None`` when the scheme's
        instantiation itself failed (the failure is then in ``violations``).
    violations
        The literal checkers' verdict on H (``gmap_violations`` /
        ``embedded_gmap_violations``), or the instantiation failure.
    seconds
        Wall-clock time of the whole check (search, minimisation, replay).
    rule
        The rule or scheme checked.
    check
        ``"topology"`` (Thm 1's conclusion), ``"embedding"`` (Thm 2's / Thm 4's),
        ``"overlap"`` (Lemma 2 / Thm 4).
    dimension, embeddings
        Of the map.
    algebra
        For schemes: the algebra the counterexample lives in (values of uninterpreted
        sorts, functions as found by the solver), with which the replay was done.
    params
        Rule parameter values used by the replay.
    bound
        The dart bound of the search that found it.
    note
        E.g. that the bound was raised to the darts of L.
    stage
        ``"derivation"`` (H is not a G-map / embedded G-map) or ``"instantiation"``
        (the scheme could not be instantiated: Def 11 propagation or Def 1).

    Its ``repr`` is a summary, ``<Counterexample …>``, and is not evaluable: a
    counterexample holds the algebra the solver found (values of uninterpreted
    sorts, interpretations of functions) and the rule it refutes, which have no text
    form to evaluate back.  Its files are its serialisation: ``verify --out`` writes
    G as a ``.gmap`` (read back by :func:`gmaprewrite.read`), and ``str`` prints G,
    the match, H and the violations.
    """

    G: Graph
    match: Morphism
    H: Graph | None
    violations: tuple[Violation, ...]
    seconds: float
    rule: Any = None
    check: str = "topology"
    dimension: int = 2
    embeddings: tuple[Any, ...] = ()
    algebra: Any = None
    params: Mapping[str, Any] = field(default_factory=dict)
    bound: int | None = None
    stage: str = "derivation"
    method: str = "bounded"
    note: str = ""

    proved = False
    kind = "counterexample"

    def __bool__(self) -> bool:
        return False

    @property
    def darts(self) -> int:
        """Number of darts of G."""
        return len(self.G.nodes)

    def __repr__(self) -> str:
        name = getattr(self.rule, "name", None) or "rule"
        bound = "" if self.bound is None else f" (bound {self.bound})"
        return (
            f"<Counterexample to {name} ({self.check}, {self.stage}): {self.darts} darts"
            f"{bound}, match {_fmt_map(self.match.node_map)}, "
            f"{len(self.violations)} violation(s)>"
        )

    def __str__(self) -> str:
        name = getattr(self.rule, "name", None) or "rule"
        head = (
            f"Counterexample to {name} ({self.check}): a {self.dimension}-G-map of "
            f"{self.darts} darts, match {_fmt_map(self.match.node_map)}"
        )
        lines = [head]
        if self.note:
            lines.append(f"  ({self.note})")
        lines.append(f"  G: {self.G}")
        if self.H is not None:
            lines.append(f"  H: {self.H}")
        lines += [f"  - {v}" for v in self.violations[:8]]
        if len(self.violations) > 8:
            lines.append(f"  ... {len(self.violations) - 8} more")
        return "\n".join(lines)


def with_note(verdict: Verdict, note: str) -> Verdict:
    """*verdict* with *note* added (to ``note``, or to an :class:`Unknown`'s reason).

    Examples
    --------
    >>> print(with_note(Proved(12, 0.5), "bound raised from 8 to 12 darts"))
    Proved up to 12 darts (bounded, 0.50 s; bound raised from 8 to 12 darts)
    >>> print(with_note(Unknown("solver: timeout", 1.0), "bound raised from 8 to 12 darts"))
    Unknown (solver: timeout; bound raised from 8 to 12 darts; 1.00 s)
    """
    if not note:
        return verdict
    if isinstance(verdict, Unknown):
        return dataclasses.replace(verdict, reason=f"{verdict.reason}; {note}")
    both = f"{verdict.note}; {note}" if verdict.note else note
    return dataclasses.replace(verdict, note=both)


def _fmt_map(m: Mapping[Any, Any]) -> str:
    return "{" + ", ".join(f"{k}↦{v}" for k, v in m.items()) + "}"


Verdict = Proved | Counterexample | Unknown

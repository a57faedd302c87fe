"""Critical pairs of G-map rule schemes, by exhaustive enumeration up to a bound.

A **critical pair** of two schemes s1, s2 is a minimal situation where an application
of s1 and one of s2 on the same G-map are not independent
(:func:`gmaprewrite.schemes.independence.independence_violations`: delete–use,
change–use after propagation, delete–read, change–read).  For plain graphs the
minimal situations are the jointly surjective pairs of matches ``L1 → O ← L2``
(Ehrig et al., ch. 6).  On G-maps two things change:

- the overlap O must extend to a **valid G-map** (most gluings of two patterns do not:
  a dart has one i-neighbour);
- applications interact through the **embedding orbits** their extensions complete and
  the values their terms read (Def 10, Def 11), which lie outside the kernel patterns:
  two translations of darts a ≠ b of one vertex conflict although their kernel
  matches are disjoint.

So the overlap of a pair is taken **after extension**: the sub-pattern of the map
spanned by both extended matches and the darts their terms read, its darts marked
with the kernel nodes of L1 and L2 they carry.  It is the jointly surjective image of
the two instances, and two conflicting pairs of applications are the same critical
pair when their overlaps are isomorphic (marks included).

**Method: enumeration decides**, not Z3: every n-G-map of at most N darts around
L1 (:func:`gmaprewrite.gmap.enumeration.completions`, one per isomorphism class), every
kernel match of L2 into it, both schemes applied literally.  Each critical pair keeps
its smallest witness map, both applications on it, the violations and the replay of
both orders (:func:`~gmaprewrite.schemes.independence.replay`): ``disable`` and
``diverge`` are real conflicts, ``commute`` a conservative verdict (the pair is
strictly confluent, e.g. two triangulations growing one vertex).

Values: each map is labelled **generic** (every orbit its own value, so no equation
holds by accident) and, when some application is refused with generic values,
**uniform** too (one value per embedding, so guards like Fig 37's equal colours hold).  Parameters get fixed generic values.  Limits: the
bound is N darts for the whole witness; the parts of L2 that meet nothing of L1's
map are matched inside it too (a component of L2 alone in its own component of the
map cannot conflict, but its darts count towards N).  The pairs listed are all
overlaps up to isomorphism, each with the elements its violations name (its conflict
reason); ``essential=True`` keeps the **essential** ones only (:func:`essential_pairs`:
those no other pair restricts, after Lambers, Ehrig and Orejas).

**Bounded work**: the number of maps around a pattern grows about 3–5 times per dart
(around one dart of a 2-G-map: 17 maps of at most 3 darts, 6 333 of at most 9, about
45 s of CPU for one pair), so a bound more than :data:`MAX_EXTRA_DARTS` darts beyond
the larger pattern (:func:`max_darts_limit`) would run for hours or forever; it is
refused before any work with :class:`~gmaprewrite.errors.LimitError` (``max_extra=``
raises the limit).

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> cps = critical_pairs(lib["red_face"], lib["translate_vertex"], 3)
>>> cps
[]
>>> cps = critical_pairs(lib["translate_vertex"], lib["translate_vertex"], 2)
>>> [(cp.kind, cp.clauses, cp.outcome) for cp in cps]      # vector addition commutes
[('kernel overlap', ('change–use',), 'commute'), ('orbit overlap', ('change–use',), 'commute')]
>>> print(critical_pairs(lib["translate_vertex"], lib["fold_edge"], 3)[0].describe())
translate_vertex × fold_edge: kernel overlap, 2-dart witness, diverge
  translate_vertex at {a↦i}; fold_edge at {i↦i, k↦k}
  [independence / change–read] translate_vertex rewrites pos on the ⟨1 2⟩-orbit of i, whose value fold_edge reads in a term
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from numbers import Integral
from typing import Any

from ..category.graph import Graph
from ..category.isomorphism import is_isomorphic
from ..category.labels import Labels
from ..category.notation import fmt_element as _fmt
from ..data.paper import Color, Point, Vector
from ..errors import GmapRewriteError, LimitError, MixedDimensionsError, Violation
from ..gmap.constraints import GMapGraph
from ..gmap.enumeration import completions
from ..gmap.orbit_type import Embedding
from ..gmap.topological import orbit_classes
from ..schemes.independence import (
    Replay,
    SchemeStep,
    independence_violations,
    replay,
    scheme_step,
)
from ..schemes.instantiate import find_kernel_matches
from ..schemes.scheme import RuleScheme, complete_scheme

__all__ = [
    "MAX_EXTRA_DARTS",
    "ConflictMatrix",
    "CriticalPair",
    "IndependenceCertificate",
    "check_max_darts",
    "conflict_matrix",
    "critical_pairs",
    "dimension_groups",
    "essential_pairs",
    "generic_value",
    "independence_certificate",
    "label_map",
    "max_darts_limit",
    "orbit_closed",
    "overlap_graph",
    "overlap_key",
    "restriction",
]

Dart = Hashable

MAX_EXTRA_DARTS = 8
"""How many darts beyond the larger pattern a witness map may have (module docstring:
bounded work); ``max_extra=`` of :func:`critical_pairs` overrides it."""


def max_darts_limit(s1: RuleScheme, s2: RuleScheme, max_extra: int = MAX_EXTRA_DARTS) -> int:
    """The largest *max_darts* :func:`critical_pairs` accepts for *s1* and *s2*: the
    larger pattern plus *max_extra* darts.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> max_darts_limit(lib["translate_vertex"], lib["fold_edge"])   # |L| = 1 and 2
    10
    """
    return max(len(s1.L.nodes), len(s2.L.nodes)) + max_extra


def check_max_darts(
    s1: RuleScheme, s2: RuleScheme, max_darts: int | None, max_extra: int = MAX_EXTRA_DARTS
) -> None:
    """Refuse a bound the enumeration cannot finish: :class:`~gmaprewrite.errors.LimitError`
    when *max_darts* is above :func:`max_darts_limit` or not a positive integer
    (``None``, the default bound, is always accepted).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> check_max_darts(lib["red_face"], lib["red_face"], 9)
    >>> check_max_darts(lib["red_face"], lib["red_face"], 100000)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.LimitError: max_darts 100000 is above the limit of 9 darts for red_face × red_face: the larger pattern has 1 dart and a witness map may have at most 8 more; every map of at most N darts around the pair is enumerated and their number grows about 3–5 times per dart (about 45 s of CPU at 9 darts around one dart), so a larger bound would run for hours (gmaprewrite.checks.critical_pairs.MAX_EXTRA_DARTS); give max_darts ≤ 9 (default: the larger pattern + 2), or raise the limit with max_extra=

    The error carries its parts, for a front end to word with its own option names
    (the command line's ``--max-darts``):

    >>> from gmaprewrite.errors import LimitError
    >>> try:
    ...     check_max_darts(lib["red_face"], lib["fold_edge"], 11)
    ... except LimitError as err:
    ...     print(err.bound, err.limit, err.subject)
    11 10 red_face × fold_edge
    """
    if max_darts is None:
        return
    if isinstance(max_darts, bool) or not isinstance(max_darts, Integral) or max_darts < 1:
        raise LimitError(
            f"max_darts {max_darts!r}: the bound on the witness maps must be a positive "
            "integer, e.g. 4"
        )
    limit = max_darts_limit(s1, s2, max_extra)
    if max_darts > limit:
        big = max(len(s1.L.nodes), len(s2.L.nodes))
        reason = (
            f"the larger pattern has {big} dart{'s' if big != 1 else ''} and a witness map "
            f"may have at most {max_extra} more; every map of at most N darts around the "
            "pair is enumerated and their number grows about 3–5 times per dart (about "
            "45 s of CPU at 9 darts around one dart), so a larger bound would run for hours"
        )
        raise LimitError(
            f"max_darts {max_darts} is above the limit of {limit} darts for {s1.name} × "
            f"{s2.name}: {reason} (gmaprewrite.checks.critical_pairs.MAX_EXTRA_DARTS); "
            f"give max_darts ≤ {limit} (default: the larger pattern + 2), or raise the "
            "limit with max_extra=",
            bound=max_darts,
            limit=limit,
            subject=f"{s1.name} × {s2.name}",
            reason=reason,
        )


def dimension_groups(
    schemes: Mapping[str, RuleScheme], names: Sequence[str] | None = None
) -> dict[int, tuple[str, ...]]:
    """The names of *schemes* (or of *names*) by dimension, in increasing dimension and
    in the order given within each: the groups a conflict matrix can be computed on
    (rules of different dimensions never run on one map).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> groups = dimension_groups(load_library())
    >>> {n: len(g) for n, g in groups.items()}, groups[3][0]
    ({2: 28, 3: 4}, 'stretch_spring_3d')
    """
    out: dict[int, list[str]] = {}
    for name in names if names is not None else list(schemes):
        out.setdefault(schemes[name].dimension, []).append(name)
    return {n: tuple(out[n]) for n in sorted(out)}


def _groups_text(groups: Mapping[int, Sequence[str]], shown: int = 3) -> str:
    parts = []
    for n, g in groups.items():
        some = ", ".join(g[:shown]) + (f", … ({len(g)} rules)" if len(g) > shown else "")
        parts.append(f"dimension {n}: {some}")
    return "; ".join(parts)


def generic_value(sort: str, k: int) -> Any:
    """The k-th generic value of a sort of the paper's signature (distinct for distinct
    k ≥ 1): points ``(k, k² mod 7)``, vectors ``(k, 1)``, colours with components k/(k+1)
    and 1/(k+1), reals k; any other sort: k.

    Examples
    --------
    >>> generic_value("point2D", 2), generic_value("color", 1), generic_value("real", 3)
    (Point(2, 4), Color(Fraction(1, 2), Fraction(1, 2), 0), 3)
    """
    if sort in ("point2D", "point3D"):
        return Point(k, k * k % 7) if sort == "point2D" else Point(k, k * k % 7, 1)
    if sort in ("vector2D", "vector3D"):
        return Vector(k, 1) if sort == "vector2D" else Vector(k, 1, 0)
    if sort == "color":
        return Color(Fraction(k, k + 1), Fraction(1, k + 1), 0)
    return k


def label_map(G: Graph, n: int, embeddings: Sequence[Embedding], mode: str) -> GMapGraph:
    """G labelled with one value per orbit and embedding: ``"generic"`` (orbit k of an
    embedding gets :func:`generic_value` k + 1) or ``"uniform"`` (every orbit the
    first value).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, two_faces
    >>> M = label_map(two_faces().unlabelled(), 2, [COL], "generic")
    >>> sorted({str(M.label(d, "col")) for d in M.darts})
    ['color(1/2, 1/2, 0)', 'color(2/3, 1/3, 0)']
    """
    if mode not in ("generic", "uniform"):
        raise GmapRewriteError(f"labelling {mode!r}: choose 'generic' or 'uniform'")
    recs: dict[Dart, dict[str, Any]] = {v: {} for v in G.nodes}
    for e in embeddings:
        for k, cls in enumerate(orbit_classes(G, e.orbit)):
            val = generic_value(e.sort, k + 1 if mode == "generic" else 1)
            for v in cls:
                recs[v][e.name] = val
    return GMapGraph(G.with_node_labels({v: Labels(r) for v, r in recs.items()}), n, embeddings)


def _params(scheme: RuleScheme, params: Mapping[str, Any] | None) -> dict[str, Any]:
    out = {}
    for k, sort in scheme.params.items():
        out[k] = (params or {}).get(k, generic_value(str(sort), 7))
    return out


def _footprint(st: SchemeStep) -> set[Dart]:
    ms = st.application.extended_match
    return set(ms.node_map.values()) | {d for d, _ in st.reads.labels}


def overlap_graph(
    first: SchemeStep,
    second: SchemeStep,
    embeddings: Iterable[str] | None = None,
    *,
    orbit_ids: Callable[[str], Mapping[Dart, int]] | None = None,
) -> Graph:
    """The overlap of two applications on one map: the jointly surjective image of the
    two kernel patterns (darts and α-links), each dart labelled with the kernel nodes
    ``(L1 nodes, L2 nodes)`` it carries, plus, for each embedding of *embeddings*
    (default: all of the map's), an arc ``("≡", name)`` from each dart of the first
    pattern to each other dart of the second in the same orbit of the map — what the
    two extensions share (Def 10).  The orbits inside one pattern are context: they
    do not make two critical pairs different.  *orbit_ids* (``name ↦ {dart: orbit
    number}`` of the map, for the fast path) replaces computing each dart's orbit.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> r, t = (scheme_step(load_library()["red_face"], G, {"a": d}) for d in "ab")
    >>> O = overlap_graph(r, t, ["col"])         # a and b: one face, not one dart
    >>> sorted(O.nodes), O.node_label("a"), sorted(O.arc_labels.values(), key=str)
    (['a', 'b'], (('a',), ()), [('≡', 'col')])
    """
    G = first.G.graph
    k1: dict[Dart, list[str]] = {}
    k2: dict[Dart, list[str]] = {}
    for x, d in first.node_map.items():
        k1.setdefault(d, []).append(str(x))
    for x, d in second.node_map.items():
        k2.setdefault(d, []).append(str(x))
    darts = [d for d in G.nodes if d in k1 or d in k2]
    arcs: dict[Hashable, tuple[Dart, Dart]] = {}
    labels: dict[Hashable, Any] = {}
    for st in (first, second):
        km = st.application.instantiation.kernel_match
        for e in km.dom.arcs:
            a = km.arc(e)
            arcs[a] = G.ends(a)
            labels[a] = G.arc_label(a)
    names = [e.name for e in first.G.embeddings] if embeddings is None else list(embeddings)
    for name in names:
        emb = first.G.embedding(name)
        classes: dict[Any, list[Dart]] = {}
        ids = orbit_ids(name) if orbit_ids is not None else None
        for d in darts:
            key = ids[d] if ids is not None else min(map(repr, first.G.orbit(d, emb.orbit)))
            classes.setdefault(key, []).append(d)
        for cls in classes.values():
            for u in cls:
                for v in cls:
                    if u != v and u in k1 and v in k2:
                        arcs[("≡", name, u, v)] = (u, v)
                        labels[("≡", name, u, v)] = ("≡", name)
    return Graph(
        darts,
        arcs,
        {d: (tuple(sorted(k1.get(d, ()))), tuple(sorted(k2.get(d, ())))) for d in darts},
        labels,
    )


def _relevant(G: GMapGraph, violations: Iterable[Violation]) -> list[str]:
    """Embeddings a conflict is about: those its change violations name; all when a
    delete violation is among them (a deleted link may cut any extended orbit)."""
    names: list[str] = []
    for v in violations:
        if str(v.clause).startswith("delete"):
            return [e.name for e in G.embeddings]
        k = dict(v.details).get("embedding")
        if k is not None and k not in names:
            names.append(k)
    return sorted(names)


@dataclass(frozen=True, eq=False)
class CriticalPair:
    """One minimal conflicting situation of two schemes, with its smallest witness.

    Attributes
    ----------
    first, second
        The two applications on the witness map.
    violations
        Why they are not independent.
    overlap
        :func:`overlap_graph` of the two applications, on the embeddings the conflict
        is about (the key: two conflicts with isomorphic overlaps are one pair).
    labelling
        ``"generic"`` or ``"uniform"`` (how the witness is labelled).
    """

    first: SchemeStep
    second: SchemeStep
    violations: tuple[Violation, ...]
    overlap: Graph
    labelling: str
    _replay: list[Replay] = field(default_factory=list, repr=False)
    _full: list[Graph] = field(default_factory=list, repr=False)
    _extension_cache: list[tuple] = field(default_factory=list, repr=False)

    def __repr__(self) -> str:
        """A summary, not an expression: a critical pair holds two applications on a
        witness map (their graphs, matches and reads), which its ``to_dict()`` and the
        pictures of ``draw`` show in full; the dataclass repr was a dump of tens of kB."""
        darts = len(self.witness.graph.nodes)
        return (
            f"<CriticalPair {self.first.scheme.name} × {self.second.scheme.name}: "
            f"{self.kind} on a map of {darts} darts ({', '.join(self.clauses) or 'no clause'})>"
        )

    @property
    def witness(self) -> GMapGraph:
        """The G-map on which the two applications conflict."""
        return self.first.G

    @property
    def shared(self) -> tuple[tuple[str, str], ...]:
        """Pairs ``(node of L1, node of L2)`` matched to one dart."""
        inv = {d: x for x, d in self.first.node_map.items()}
        return tuple(
            sorted((str(inv[d]), str(y)) for y, d in self.second.node_map.items() if d in inv)
        )

    @property
    def kind(self) -> str:
        """``"kernel overlap"`` (the kernel matches share a dart) or ``"orbit overlap"``
        (they meet only through extended orbits or reads)."""
        return "kernel overlap" if self.shared else "orbit overlap"

    @property
    def clauses(self) -> tuple[str, ...]:
        """The kinds of violation, sorted."""
        return tuple(sorted({str(v.clause) for v in self.violations}))

    @property
    def full_overlap(self) -> Graph:
        """:func:`overlap_graph` on every embedding of the map (computed once)."""
        if not self._full:
            self._full.append(overlap_graph(self.first, self.second))
        return self._full[0]

    @property
    def replay(self) -> Replay:
        """Both orders on the witness (computed once)."""
        if not self._replay:
            self._replay.append(replay(self.first, self.second))
        return self._replay[0]

    @property
    def outcome(self) -> str:
        """``"disable"``, ``"diverge"`` (real conflicts) or ``"commute"``."""
        return self.replay.outcome

    def describe(self) -> str:
        """A few lines: the pair, the kind, the witness, the outcome and the reasons."""
        a, b = self.first, self.second
        head = (
            f"{a.name} × {b.name}: {self.kind}, {len(self.witness.graph.nodes)}-dart witness, "
            f"{self.outcome}"
        )
        if self.labelling != "generic":
            head += f" ({self.labelling} values)"
        at = f"  {a.name} at {_nm(a.node_map)}; {b.name} at {_nm(b.node_map)}"
        return "\n".join([head, at, *(f"  {v}" for v in self.violations)])

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly summary (the witness as α-pairs)."""
        G = self.witness.graph
        pairs: dict[str, list[list[str]]] = {}
        for _e, s, t, lab in G.arc_items():
            if repr(s) <= repr(t):
                pairs.setdefault(str(lab), []).append([str(s), str(t)])
        return {
            "first": self.first.name,
            "second": self.second.name,
            "kind": self.kind,
            "outcome": self.outcome,
            "clauses": list(self.clauses),
            "labelling": self.labelling,
            "first_match": {str(k): str(v) for k, v in self.first.node_map.items()},
            "second_match": {str(k): str(v) for k, v in self.second.node_map.items()},
            "witness": {"darts": [str(d) for d in G.nodes], "alpha": pairs},
            "violations": [v.to_dict() for v in self.violations],
        }

    def _repr_svg_(self) -> str | None:
        """Jupyter display: the witness with both applications (imported on demand)."""
        from gmaprewrite.draw import repr_svg

        return repr_svg(self.first.application)


def _nm(m: Mapping[Hashable, Dart]) -> str:
    return "{" + ", ".join(f"{_fmt(k)}↦{_fmt(v)}" for k, v in m.items()) + "}"


def overlap_key(ov: Graph) -> tuple | None:
    """A key equal for two overlaps exactly when they are isomorphic, or ``None``.

    Every dart of an overlap carries kernel nodes of L1 or L2, and a kernel node sits on
    one dart, so no two darts have the same label and an isomorphism must send each dart
    to the dart with the same label: the overlaps are isomorphic iff they have the same
    labels and the same multiset of arcs ``(label of source, label of target, arc
    label)``.  ``None`` when two darts share a label (then only a search decides).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> t = load_library()["translate_vertex"]
    >>> a, b = critical_pairs(t, t, 2)
    >>> overlap_key(a.overlap) == overlap_key(a.overlap), overlap_key(a.overlap) == overlap_key(b.overlap)
    (True, False)
    """
    labels = ov.node_labels
    if len(set(labels.values())) != len(labels):
        return None
    arcs: dict[tuple, int] = {}
    for _e, s, t, lab in ov.arc_items():
        k = (labels[s], labels[t], lab)
        arcs[k] = arcs.get(k, 0) + 1
    return (frozenset(labels.values()), frozenset(arcs.items()))


def _bucket(ov: Graph) -> tuple:
    return (len(ov.nodes), len(ov.arcs), tuple(sorted(map(repr, ov.node_labels.values()))))


def _embeddings(s1: RuleScheme, s2: RuleScheme) -> tuple[Embedding, ...]:
    out: dict[str, Embedding] = {}
    for e in (*s1.embeddings, *s2.embeddings):
        if e.name in out and out[e.name] != e:
            raise GmapRewriteError(
                f"{s1.name!r} and {s2.name!r} declare the embedding {e.name!r} differently "
                f"({out[e.name]} and {e}); they cannot run on one map"
            )
        out.setdefault(e.name, e)
    return tuple(out.values())


def critical_pairs(
    s1: RuleScheme,
    s2: RuleScheme,
    max_darts: int | None = None,
    *,
    params: Mapping[str, Any] | None = None,
    labellings: Iterable[str] = ("generic", "uniform"),
    embeddings: Sequence[Embedding] | None = None,
    margin: int = 2,
    progress: Callable[[int], None] | None = None,
    essential: bool = False,
    method: str = "fast",
    max_extra: int = MAX_EXTRA_DARTS,
) -> list[CriticalPair]:
    """The critical pairs of *s1* and *s2* on maps of at most *max_darts* darts (module
    docstring), one per isomorphism class of overlap, each with its smallest witness
    (with *essential*, only the essential ones: :func:`essential_pairs`).

    Parameters
    ----------
    max_darts
        The bound on the witness maps (default: ``max(|L1|, |L2|) + margin``; kernel
        matches that share no dart and meet only through orbits may need up to
        ``|L1| + |L2|``).
    margin
        Darts beyond the larger pattern when *max_darts* is not given (default 2).
    params
        Values for the schemes' parameters (default: generic values).
    labellings
        Which labellings of each map to try (``"generic"``, ``"uniform"``).
    embeddings
        The map's embeddings (default: those of both schemes).
    progress
        Called with the number of maps done, every 100 maps.
    method
        ``"literal"`` (the reference: each overlap compared by an isomorphism search
        with those found, each dart's orbit computed, the terms' reads recorded by
        evaluating them again) or ``"fast"`` (default: overlaps keyed by
        :func:`overlap_key`, orbit numbers computed once per map, reads from the terms'
        shape, :func:`~gmaprewrite.schemes.independence.read_footprint`, a scheme's
        application at the identity reused as the second of a self-pair); the same
        pairs with the same witnesses (property-tested).
    max_extra
        How many darts beyond the larger pattern *max_darts* may allow (default
        :data:`MAX_EXTRA_DARTS`; :func:`check_max_darts`).

    Raises
    ------
    LimitError
        Before any work, when *max_darts* is above :func:`max_darts_limit`.
    GmapRewriteError
        When the schemes have different dimensions or incompatible embeddings.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> [cp.outcome for cp in critical_pairs(lib["red_face"], lib["red_face"], 2)]
    ['commute', 'commute']
    """
    out, _ = _pairs_within(
        s1,
        s2,
        max_darts,
        params=params,
        labellings=labellings,
        embeddings=embeddings,
        margin=margin,
        progress=progress,
        essential=essential,
        method=method,
        max_extra=max_extra,
        deadline=None,
    )
    return out


_clock = time.monotonic
"""The clock of the time-outs (:func:`conflict_matrix`); tests replace it."""


def _pairs_within(
    s1: RuleScheme,
    s2: RuleScheme,
    max_darts: int | None,
    *,
    params: Mapping[str, Any] | None,
    labellings: Iterable[str],
    embeddings: Sequence[Embedding] | None,
    margin: int,
    progress: Callable[[int], None] | None,
    essential: bool,
    method: str,
    max_extra: int,
    deadline: float | None,
) -> tuple[list[CriticalPair], bool]:
    """:func:`critical_pairs`, stopped between two maps once :data:`_clock` reaches
    *deadline*: ``(pairs, complete)``, the pairs found until then when not complete."""
    if method not in ("fast", "literal"):
        raise GmapRewriteError(f"method {method!r}: choose 'fast' or 'literal'")
    if s1.dimension != s2.dimension:
        raise GmapRewriteError(
            f"{s1.name!r} is a rule of dimension {s1.dimension} and {s2.name!r} of "
            f"dimension {s2.dimension}; they do not run on one map"
        )
    check_max_darts(s1, s2, max_darts, max_extra)
    if max_darts is None and margin > max_extra:
        raise LimitError(
            f"margin {margin} is above the limit of {max_extra} darts beyond the larger "
            "pattern (gmaprewrite.checks.critical_pairs.MAX_EXTRA_DARTS; max_extra= raises it)"
        )
    embs = tuple(embeddings) if embeddings is not None else _embeddings(s1, s2)
    N = max_darts if max_darts is not None else max(len(s1.L.nodes), len(s2.L.nodes)) + margin
    modes = tuple(labellings)
    if len(s2.L.nodes) > len(s1.L.nodes):
        # enumerate around the larger pattern (fewer maps); report in the caller's order
        out, complete = _critical_pairs(s2, s1, N, params, modes, embs, progress, method, deadline)
        out = [
            CriticalPair(
                cp.second,
                cp.first,
                cp.violations,
                overlap_graph(cp.second, cp.first, _relevant(cp.witness, cp.violations)),
                cp.labelling,
            )
            for cp in out
        ]
    else:
        out, complete = _critical_pairs(s1, s2, N, params, modes, embs, progress, method, deadline)
    out.sort(key=lambda cp: (cp.kind != "kernel overlap", len(cp.witness.graph.nodes), cp.clauses))
    return (essential_pairs(out) if essential else out), complete


def restriction(q: CriticalPair, p: CriticalPair) -> dict[Dart, Dart] | None:
    """How *p* extends *q*, or ``None``: the map from the darts of q's overlap to those
    of p's that sends each dart to the dart of p carrying the same kernel nodes (it must
    be one dart), keeps every α-arc and every orbit arc ``≡`` of q's overlap (an orbit
    arc may also collapse onto one dart), and is not an isomorphism (p identifies more
    darts or shares more orbits) — for the same two schemes, with q's reasons among
    p's (``q.clauses ⊆ p.clauses``).  Then p is q with more identified: q *restricts* p.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> t = load_library()["translate_vertex"]
    >>> same_dart, same_vertex = critical_pairs(t, t, 2)   # kernel overlap, orbit overlap
    >>> restriction(same_vertex, same_dart)                 # two darts of a vertex → one dart
    {'a': 'a', 'z0': 'a'}
    >>> restriction(same_dart, same_vertex) is None
    True
    """
    if (q.first.name, q.second.name) != (p.first.name, p.second.name):
        return None
    if not set(q.clauses) <= set(p.clauses):
        return None
    where, arcs, n_arcs = _extension_index(p)
    f: dict[Dart, Dart] = {}
    for d, (xs, ys) in q.overlap.node_labels.items():
        targets = {where.get((1, x)) for x in xs} | {where.get((2, y)) for y in ys}
        if len(targets) != 1 or None in targets:
            return None
        f[d] = targets.pop()
    image = set()
    for _e, s, t, lab in q.overlap.arc_items():
        is_orbit = isinstance(lab, tuple) and lab[:1] == ("≡",)
        if is_orbit and f[s] == f[t]:
            continue
        if (f[s], f[t], lab) not in arcs:
            return None
        image.add((f[s], f[t], lab))
    strict = len(set(f.values())) < len(f) or len(image) < n_arcs
    return f if strict else None


def _extension_index(p: CriticalPair) -> tuple[dict, set, int]:
    """For :func:`restriction`: the dart of p carrying each kernel node, the arcs of p's
    overlap on every embedding, the number of distinct arcs of p's overlap (once)."""
    if not p._extension_cache:
        full = p.full_overlap
        where: dict[tuple[int, str], Dart] = {}
        for d, (xs, ys) in full.node_labels.items():
            where.update({(1, x): d for x in xs})
            where.update({(2, y): d for y in ys})
        arcs = {(s, t, lab) for _e, s, t, lab in full.arc_items()}
        n = len({(s, t, lab) for _e, s, t, lab in p.overlap.arc_items()})
        p._extension_cache.append((where, arcs, n))
    return p._extension_cache[0]


def essential_pairs(cps: Sequence[CriticalPair]) -> list[CriticalPair]:
    """The **essential** critical pairs of *cps* (one pair of schemes): those no other
    pair of *cps* restricts (:func:`restriction`), and any pair that only non-essential
    pairs restrict — so every pair of *cps* extends an essential one.

    Lambers, Ehrig and Orejas (*Efficient conflict detection in graph transformation
    systems by essential critical pairs*, 2008) show for plain graphs (adhesive, injective
    matches, no application conditions) that every conflict extends an essential critical
    pair, whose overlap glues the two left-hand sides along the conflict reason only (what
    one rule deletes and the other uses); the extension may identify more.  For G-map
    schemes the same reduction is sound under three readings, which the tests check on
    small maps (every conflict found by enumeration extends an essential pair):

    - *valid overlaps*: an overlap is kept only when it extends to a G-map of at most N
      darts, and a dart has one i-neighbour, so identifications forced by α are part of
      every overlap; a restriction whose witness needs more than N darts is not found and
      then the pair it would restrict stays (the reduction never loses a pair found at the
      bound);
    - *embeddings*: the conflicts through orbits (change–use, change–read after
      propagation, Def 10) are monotone under identification — identifying darts only
      merges orbits, so a value one application rewrites and the other reads stays
      shared, as a deleted dart stays used — which is why q's reasons must be among p's;
      identification may add a reason (a merged orbit), never remove one;
    - *applicability*: there are no negative conditions, but guards, m* and Def 11's
      overlap refusals depend on values and identifications; a pair is a conflict only
      where both applications exist, which each pair's witness shows.

    For two translations the essential pair is the *orbit overlap* (two darts of one
    vertex): sharing the dart itself only identifies more.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> t = load_library()["translate_vertex"]
    >>> [cp.kind for cp in essential_pairs(critical_pairs(t, t, 2))]
    ['orbit overlap']
    """
    cps = list(cps)
    size = [len(cp.overlap.nodes) for cp in cps]
    below = {
        i: [
            j
            for j, q in enumerate(cps)
            if j != i and size[j] >= size[i] and restriction(q, p) is not None
        ]
        for i, p in enumerate(cps)
    }
    minimal = {i for i, b in below.items() if not b}
    keep = set(minimal)
    for i, b in below.items():
        if i not in minimal and not any(j in minimal for j in b):
            keep.add(i)
    return [cp for i, cp in enumerate(cps) if i in keep]


def _critical_pairs(
    s1: RuleScheme,
    s2: RuleScheme,
    N: int,
    params: Mapping[str, Any] | None,
    modes: tuple[str, ...],
    embs: tuple[Embedding, ...],
    progress: Callable[[int], None] | None,
    method: str = "fast",
    deadline: float | None = None,
) -> tuple[list[CriticalPair], bool]:
    fast = method == "fast"
    rd = "static" if fast else "recorded"
    n = s1.dimension
    p1, p2 = _params(s1, params), _params(s2, params)
    found: dict[tuple, list[CriticalPair]] = {}
    keyed: dict[tuple, tuple[tuple, int]] = {}  # fast path: overlap key → (bucket, index)
    ident = {x: x for x in s1.L.nodes}
    for count, G0 in enumerate(completions(s1.L.unlabelled(), n, N), 1):
        if deadline is not None and _clock() >= deadline:
            return [cp for b in found.values() for cp in b], False
        if progress is not None and count % 100 == 0:
            progress(count)
        for k, mode in enumerate(modes):
            G = label_map(G0, n, embs, mode)
            refused = False
            try:
                x = scheme_step(s1, G, ident, p1, reads=rd)
            except GmapRewriteError:
                refused = True
                x = None
            ys: list[SchemeStep] = []
            if x is not None:
                fx = _footprint(x)
                for m in find_kernel_matches(s2, G):
                    if fast and s2 is s1 and p2 == p1 and dict(m.node_map) == x.node_map:
                        y = x  # the same application: literal steps are deterministic
                    else:
                        try:
                            y = scheme_step(s2, G, m, p2, reads=rd)
                        except GmapRewriteError:
                            refused = True
                            continue
                    if fx & _footprint(y):
                        ys.append(y)  # otherwise nothing in common: independent
            ids_cache: dict[str, dict[Dart, int]] = {}

            def ids(name: str, G: GMapGraph = G, cache: dict = ids_cache) -> dict[Dart, int]:
                if name not in cache:
                    emb = G.embedding(name)
                    cache[name] = {
                        d: k for k, c in enumerate(orbit_classes(G.graph, emb.orbit)) for d in c
                    }
                return cache[name]

            for y in ys:
                assert x is not None
                viol = independence_violations(x, y)
                if not viol:
                    continue
                ov = overlap_graph(x, y, _relevant(G, viol), orbit_ids=ids if fast else None)
                bkey = _bucket(ov)
                bucket = found.setdefault(bkey, [])
                key = overlap_key(ov) if fast else None
                if key is not None:
                    hit = keyed.get(key)
                    j = hit[1] if hit is not None else None
                else:
                    j = next(
                        (j for j, cp in enumerate(bucket) if is_isomorphic(cp.overlap, ov)), None
                    )
                if j is not None:
                    if len(G.graph.nodes) < len(bucket[j].witness.graph.nodes):
                        bucket[j] = CriticalPair(x, y, tuple(viol), ov, mode)
                else:
                    if key is not None:
                        keyed[key] = (bkey, len(bucket))
                    bucket.append(CriticalPair(x, y, tuple(viol), ov, mode))
            if not refused and k == 0:
                break  # every application exists with generic values: other labellings only add equations
    return [cp for b in found.values() for cp in b], True


@dataclass(frozen=True, eq=False)
class ConflictMatrix:
    """The critical pairs of every pair of a set of schemes (:func:`conflict_matrix`)."""

    names: tuple[str, ...]
    max_darts: int | None
    pairs: Mapping[tuple[str, str], tuple[CriticalPair, ...]]
    margin: int = 2
    essential: bool = False
    """Whether the pairs are the essential ones only (:func:`essential_pairs`)."""
    undecided: frozenset[tuple[str, str]] = frozenset()
    """The pairs stopped at their time-out (*timeout*, *budget* of :func:`conflict_matrix`)
    before every map was enumerated: their critical pairs are those found until then, and
    such a pair is never reported independent."""
    timeout: float | None = None
    budget: float | None = None

    def __repr__(self) -> str:
        """A summary (the pairs are shown by ``text()``, ``to_json()`` and the picture)."""
        conflicting = sum(1 for cps in self.pairs.values() if cps)
        bound = (
            f"at most {self.max_darts} darts"
            if self.max_darts
            else f"at most max(|L1|, |L2|) + {self.margin} darts"
        )
        left = f", {len(self.undecided)} undecided (time-out)" if self.undecided else ""
        return (
            f"<ConflictMatrix of {len(self.names)} scheme(s) {', '.join(self.names)}: "
            f"{conflicting} of {len(self.pairs)} pair(s) with "
            f"{'essential ' if self.essential else ''}critical pairs on maps of {bound}{left}>"
        )

    def decided(self, a: str, b: str) -> bool:
        """Whether every map of the pair (a, b) was enumerated (not stopped at a time-out).

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library
        >>> cm = conflict_matrix(load_library(), 2, names=["translate_vertex", "red_face"])
        >>> cm.decided("translate_vertex", "red_face"), sorted(cm.undecided)
        (True, [])
        """
        return (a, b) not in self.undecided and (b, a) not in self.undecided

    def entry(self, a: str, b: str) -> tuple[CriticalPair, ...]:
        """The critical pairs of (a, b) (computed once per unordered pair)."""
        return self.pairs[(a, b)] if (a, b) in self.pairs else self.pairs[(b, a)]

    def cell(self, a: str, b: str) -> str:
        """``·`` when independent at the bound, else the count by outcome: ``D`` disable,
        ``V`` diverge, ``C`` commute (e.g. ``2D1C``); a pair stopped at its time-out ends
        in ``?`` (``?`` alone: none found before it stopped — undecided, not independent)."""
        cps = self.entry(a, b)
        more = "" if self.decided(a, b) else "?"
        if not cps:
            return more or "·"
        counts = {"disable": 0, "diverge": 0, "commute": 0}
        for cp in cps:
            counts[cp.outcome] += 1
        return "".join(f"{c}{k}" for c, k in zip(counts.values(), "DVC") if c) + more

    def text(self) -> str:
        """The matrix as an aligned table, with its legend."""
        short = [f"{i + 1}" for i in range(len(self.names))]
        rows = [["", *short]]
        for i, a in enumerate(self.names):
            rows.append([short[i]] + [self.cell(a, b) for b in self.names])
        w = [max(len(r[c]) for r in rows) for c in range(len(rows[0]))]
        lines = ["  ".join(r[c].rjust(w[c]) for c in range(len(r))).rstrip() for r in rows]
        lines.append("")
        lines += [f"{short[i]:>{w[0]}} = {a}" for i, a in enumerate(self.names)]
        bound = (
            f"maps of at most {self.max_darts} darts"
            if self.max_darts
            else f"maps of at most max(|L1|, |L2|) + {self.margin} darts"
        )
        lines.append(
            f"· independent on {bound}; otherwise {'essential ' if self.essential else ''}"
            "critical pairs by outcome: kD = k disable, kV = k diverge, kC = k commute"
        )
        if self.undecided:
            lines.append(
                f"? undecided: {len(self.undecided)} of {len(self.pairs)} pair(s) stopped at "
                f"{self._limits()} before every map was enumerated (the critical pairs "
                "found until then are counted before the ?; not independent): raise the "
                "time-out or name fewer rules"
            )
        return "\n".join(lines)

    def _limits(self) -> str:
        parts = []
        if self.timeout is not None:
            parts.append(f"the time-out of {self.timeout:g} s per pair")
        if self.budget is not None:
            parts.append(f"the budget of {self.budget:g} s for the matrix")
        return " or ".join(parts) or "a time-out"

    def to_json(self) -> str:
        """The matrix and every critical pair as JSON."""
        return json.dumps(
            {
                "names": list(self.names),
                "max_darts": self.max_darts,
                "essential": self.essential,
                "timeout": self.timeout,
                "budget": self.budget,
                "undecided": [[a, b] for a, b in self.pairs if not self.decided(a, b)],
                "pairs": [
                    {
                        "first": a,
                        "second": b,
                        "decided": self.decided(a, b),
                        "critical_pairs": [cp.to_dict() for cp in cps],
                    }
                    for (a, b), cps in self.pairs.items()
                ],
            },
            indent=2,
        )

    def independent_pairs(self) -> list[tuple[str, str]]:
        """The unordered pairs with no critical pair at the bound (every map enumerated:
        an undecided pair is never among them)."""
        return [k for k, v in self.pairs.items() if not v and self.decided(*k)]


def conflict_matrix(
    schemes: Mapping[str, RuleScheme],
    max_darts: int | None = None,
    *,
    names: Sequence[str] | None = None,
    params: Mapping[str, Any] | None = None,
    labellings: Iterable[str] = ("generic", "uniform"),
    margin: int = 2,
    progress: Callable[[str], None] | None = None,
    essential: bool = False,
    max_extra: int = MAX_EXTRA_DARTS,
    timeout: float | None = None,
    budget: float | None = None,
) -> ConflictMatrix:
    """The critical pairs of every unordered pair of *schemes* (or of *names*); with
    *essential*, the essential ones only (:func:`essential_pairs`).

    The work grows with the square of the number of schemes; *timeout* (seconds per
    pair) and *budget* (seconds for the whole matrix, wall clock) bound it: a pair is
    stopped between two maps when either is reached, and it is **undecided**
    (:attr:`ConflictMatrix.undecided`; ``?`` in its cell, never independent), with the
    critical pairs found until then (each a real one; the smallest witnesses may be
    missing).  The pairs after the budget is spent are undecided without work.

    Schemes of several dimensions are refused before any work
    (:class:`~gmaprewrite.errors.MixedDimensionsError`, with the groups of
    :func:`dimension_groups`: pass one group as *names*).  Every pair's bound is checked
    before any enumeration (:func:`check_max_darts`:
    :class:`~gmaprewrite.errors.LimitError` names the pair of the lowest limit, whose
    limit is the largest *max_darts* the whole matrix accepts).
    *progress* is told ``[k/n] a × b`` as the pair a × b starts (k pairs done out of
    n) and ``[k/n] a × b: m maps`` every 100 maps of it (what
    :func:`gmaprewrite.smt.progress.progress_printer` shows as a bar with ETA).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> cm = conflict_matrix(lib, 2, names=["translate_vertex", "red_face"])
    >>> print(cm.text())
        1   2
    1  2C   ·
    2   ·  2C
    <BLANKLINE>
    1 = translate_vertex
    2 = red_face
    · independent on maps of at most 2 darts; otherwise critical pairs by outcome: kD = k disable, kV = k diverge, kC = k commute
    """
    chosen = list(names) if names is not None else list(schemes)
    missing = [x for x in chosen if x not in schemes]
    if missing:
        raise GmapRewriteError(
            f"no rule {', '.join(map(repr, missing))}; the rules are {', '.join(schemes)}"
        )
    groups = dimension_groups(schemes, chosen)
    if len(groups) > 1:  # before any work (it failed at the first pair across groups)
        raise MixedDimensionsError(
            f"the schemes mix dimensions ({_groups_text(groups)}): a rule of dimension n "
            "applies to n-G-maps only, so rules of different dimensions never run on one "
            "map; compute the matrix of one group: names=dimension_groups(schemes)[n] "
            "(gmaprewrite.checks.critical_pairs.dimension_groups)",
            groups=groups,
        )
    for what, value in (("timeout", timeout), ("budget", budget)):
        if value is not None and (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not 0 < value < math.inf
        ):
            raise LimitError(
                f"{what} {value!r}: give a positive finite number of seconds, or None for "
                "no time limit",
                bound=value,
                subject=what,
            )
    modes = tuple(labellings)
    todo = [(a, b) for i, a in enumerate(chosen) for b in chosen[i:]]
    # every bound before any work, the tightest pair first: its limit is the one bound
    # that the whole matrix accepts, so the refusal names it
    for a, b in sorted(
        todo, key=lambda ab: max_darts_limit(schemes[ab[0]], schemes[ab[1]], max_extra)
    ):
        check_max_darts(schemes[a], schemes[b], max_darts, max_extra)
    pairs: dict[tuple[str, str], tuple[CriticalPair, ...]] = {}
    undecided: set[tuple[str, str]] = set()
    start = _clock()
    for k, (a, b) in enumerate(todo):
        step = f"[{k}/{len(todo)}] {a} × {b}"
        tick = None
        if progress is not None:
            progress(step)

            def tick(m: int, step: str = step, bar: Callable[[str], None] = progress) -> None:
                bar(f"{step}: {m} maps")

        ends = [start + budget] if budget is not None else []
        if timeout is not None:
            ends.append(_clock() + timeout)
        found, complete = _pairs_within(
            schemes[a],
            schemes[b],
            max_darts,
            params=params,
            labellings=modes,
            embeddings=None,
            margin=margin,
            progress=tick,
            essential=essential,
            method="fast",
            max_extra=max_extra,
            deadline=min(ends) if ends else None,
        )
        pairs[(a, b)] = tuple(found)
        if not complete:
            undecided.add((a, b))
    if progress is not None and todo:
        progress(f"[{len(todo)}/{len(todo)}] {todo[-1][0]} × {todo[-1][1]}")
    return ConflictMatrix(
        tuple(chosen),
        max_darts,
        pairs,
        margin,
        essential,
        frozenset(undecided),
        timeout,
        budget,
    )


# -- certificates for the batch engine ---------------------------------------------------------------
_TOKEN = object()


def orbit_closed(L: Graph, dims: Iterable[int]) -> bool:
    """Whether every node of the pattern *L* has an i-arc (or i-loop) for every i of
    *dims*: then the ⟨dims⟩-orbit of a matched dart in any map is the image of its orbit
    in L (a match preserves α-arcs), so it lies inside the match.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library_file
    >>> tri = load_library_file("triangulation.rules")["triangulate_color"]
    >>> orbit_closed(tri.L, (0, 1)), orbit_closed(tri.L, (1, 2))   # a whole face, not its vertices
    (True, False)
    """
    o = set(dims)
    return all(o <= {L.arc_label(a) for a in L.out_arcs(x)} for x in L.nodes)


@dataclass(frozen=True, eq=False)
class IndependenceCertificate:
    """What the critical-pair analysis proves about two applications of one scheme at
    kernel matches that **share no dart**: for each embedding of :attr:`embeddings` they
    never touch one orbit of that embedding, on **every** map (not only up to the bound),
    so the batch engine's run-time orbit-sharing check of simultaneous batches cannot
    fire after its dart check passed and may be skipped
    (:func:`gmaprewrite.engine.apply_batch`, ``certificate=``).

    Made only by :func:`independence_certificate` (constructing one directly raises), so
    a claim cannot be passed by hand; the engine refuses a certificate made for another
    scheme (:meth:`violations`).

    Attributes
    ----------
    scheme
        The scheme it is about (compared with ``==``: literal structure).
    embeddings
        The embeddings whose orbit check is redundant (each orbit closed in L:
        :func:`orbit_closed`).
    max_darts
        The bound of the enumeration that confirmed it.
    critical_pairs
        The critical pairs of the scheme with itself at that bound: every one is a
        *kernel overlap* as far as these embeddings go (the dart check sees them).
    """

    scheme: RuleScheme
    embeddings: frozenset[str]
    max_darts: int
    critical_pairs: tuple[CriticalPair, ...]
    _token: object = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self._token is not _TOKEN:
            raise GmapRewriteError(
                "an IndependenceCertificate is made by independence_certificate(scheme), "
                "which proves it; it cannot be constructed by hand"
            )

    def violations(self, scheme: RuleScheme) -> list[Violation]:
        """Empty when the certificate is about *scheme* (or *scheme* is its completion
        to more embeddings, as the engine compiles it: the proof reads L's arcs only);
        else why not.

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library_file
        >>> lib = load_library_file("triangulation.rules")
        >>> cert = independence_certificate(lib["triangulate_color"])
        >>> cert.violations(lib["triangulate_color"])
        []
        >>> print(cert.violations(lib["triangulate_color_4"])[0])
        [certificate] the certificate is about 'triangulate_color', not 'triangulate_color_4'
        """
        if scheme is self.scheme or scheme == self.scheme:
            return []
        if scheme.name == self.scheme.name:
            try:
                if complete_scheme(self.scheme, scheme.embeddings) == scheme:
                    return []
            except GmapRewriteError:
                pass
        what = (
            f"{self.scheme.name!r}, not {scheme.name!r}"
            if scheme.name != self.scheme.name
            else f"another scheme named {scheme.name!r}"
        )
        return [Violation("certificate", f"the certificate is about {what}")]

    def __repr__(self) -> str:
        return (
            f"<IndependenceCertificate {self.scheme.name!r}: orbits of "
            f"{', '.join(sorted(self.embeddings)) or 'no embedding'} never shared by "
            f"dart-disjoint matches (enumeration up to {self.max_darts} darts agrees)>"
        )


def independence_certificate(
    scheme: RuleScheme,
    max_darts: int | None = None,
    *,
    margin: int = 0,
    params: Mapping[str, Any] | None = None,
) -> IndependenceCertificate:
    """Prove, for each embedding of *scheme*, that two of its applications at kernel
    matches sharing no dart never touch one orbit of that embedding, and confirm it with
    the critical pairs of the scheme with itself (maps of at most *max_darts* darts,
    default ``|L| + margin``).

    The proof is structural and holds on maps of every size: when every node of L has
    an i-arc for each i of the embedding's orbit (:func:`orbit_closed`), a match maps
    the L-orbit of each dart onto its map orbit, so the orbits a match touches lie inside
    its darts and two dart-disjoint matches touch disjoint orbits.  The enumeration is
    the cross-check: a critical pair of kind ``"orbit overlap"`` whose violations name
    a proved embedding would contradict the proof (then :class:`GmapRewriteError`,
    a bug).  Embeddings not closed in L are left out (their orbits reach outside the
    match: two translations of one vertex, two recolourings of one face), even when
    the enumeration finds no orbit conflict at the bound — a bound is not a proof.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library, load_library_file
    >>> cert = independence_certificate(load_library_file("triangulation.rules")["triangulate_color"])
    >>> sorted(cert.embeddings), cert.max_darts, {cp.kind for cp in cert.critical_pairs}
    (['col'], 6, {'kernel overlap'})
    >>> independence_certificate(load_library()["red_face"]).embeddings   # a face from one dart
    frozenset()
    """
    N = max_darts if max_darts is not None else len(scheme.L.nodes) + margin
    cps = tuple(critical_pairs(scheme, scheme, N, params=params))
    closed = {e.name for e in scheme.embeddings if orbit_closed(scheme.L, e.orbit.dims)}
    for cp in cps:
        if cp.kind != "orbit overlap":
            continue
        named = {dict(v.details).get("embedding") for v in cp.violations}
        bad = sorted(closed & named)
        if bad:  # pragma: no cover - the structural argument excludes it
            raise GmapRewriteError(
                f"{scheme.name!r}: the {', '.join(bad)} orbits are closed in L, yet two "
                f"dart-disjoint applications conflict through them:\n{cp.describe()}",
                list(cp.violations),
            )
    return IndependenceCertificate(scheme, frozenset(closed), N, cps, _TOKEN)

"""Checked application: the rule is checked once, the match every time (issue 5, item 6).

:func:`apply_checked` applies a rule scheme to an embedded G-map only when

- the scheme, completed with the map's embeddings exactly as instantiation completes it,
  satisfies Theorem 1 and Theorem 4 for every embedding (checked once per scheme and
  set of embeddings, then cached — :func:`rule_report_for`);
- the kernel match satisfies the dangling condition and makes no *harmful* overlap
  (checked at every call — :func:`match_violations`): an overlap (Lemma 2: two
  L-orbits matched into one orbit of the map) is refused only when it brings
  different terms into one orbit (:func:`~gmaprewrite.checks.overlap.overlap_consequences`,
  Theorem 4's conditions read with the orbits united); a harmless one — the merged
  orbit keeps one term — is applied, with the guarantee of Theorem 4.

Otherwise it raises :class:`~gmaprewrite.errors.UnsafeRuleError` carrying the report
(``.report``) and the match's violations (``.match_violations``).  With
``unchecked=True`` the rule is applied anyway; the result is then validated (Def 4 and
Def 5: :func:`~gmaprewrite.gmap.embedding.embedded_gmap_violations`) and returned with
what broke (``.broken``).  By the theorems a checked application never breaks anything
(run with ``debug=True`` to assert the lemmas on the way).

Examples
--------
>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.examples.objects import two_faces, POS, COL
>>> from gmaprewrite.gmap import GMapGraph
>>> lib = load_library()
>>> G = GMapGraph(two_faces(), 2, (POS, COL))
>>> ok = apply_checked(lib["face_stretch"], G, {"o": "g", "q": "m"}, {"v": Vector(1, 0)})
>>> ok.checked, ok.broken
(True, ())
>>> apply_checked(lib["face_stretch"], G, {"o": "a", "q": "d"}, {"v": Vector(1, 0)})
Traceback (most recent call last):
...
gmaprewrite.errors.UnsafeRuleError: face_stretch was not applied: the match overlaps (Lemma 2); pass unchecked=True to apply it anyway
  - [Lemma 2 non-overlap / pos] nodes o and r are in different ⟨1 2⟩-orbits of L but their images a and b are in one ⟨1 2⟩-orbit of the map: the extension would merge them (pos overlap)
>>> apply_checked(lib["remove_edge_inconsistent"], G, {k: k for k in "cdefghij"})
Traceback (most recent call last):
...
gmaprewrite.errors.UnsafeRuleError: remove_edge_inconsistent was not applied: the rule fails Thm 4 col; pass unchecked=True to apply it anyway
...
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass
from typing import Any

from ..category.graph import Graph
from ..category.morphism import Morphism
from ..errors import GmapRewriteError, UnsafeRuleError, Violation, check_dimension
from ..gmap.constraints import GMapGraph, gmap_violations
from ..gmap.embedding import embedded_gmap_violations, embedding_violations
from ..gmap.orbit_type import Embedding
from ..schemes.instantiate import SchemeApplication, apply_scheme
from ..schemes.scheme import RuleScheme
from ._cache import cached, scheme_key
from .overlap import as_kernel_match, harmful_overlap_violations, overlap_is_harmful
from .report import RuleReport, check_rule
from .schemes import completed_scheme, labelled_embeddings

__all__ = [
    "CheckedApplication",
    "apply_checked",
    "engine_overlap_is_harmful",
    "is_safe_match",
    "match_violations",
    "result_violations",
    "rule_report_for",
]


def rule_report_for(scheme: RuleScheme, G: GMapGraph | None = None) -> RuleReport:
    """The (cached) report on *scheme* for maps with the embeddings of *G*: Theorem 1
    and Theorem 4 per embedding of the completed scheme (no overlap search).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> rep = rule_report_for(load_library()["fold_edge"], GMapGraph(two_faces(), 2, (POS, COL)))
    >>> rep.safe, [v.label for v in rep.verdicts]
    (True, ['Thm 1', 'Thm 4 pos', 'Thm 4 col'])
    >>> rep is rule_report_for(load_library()["fold_edge"], GMapGraph(two_faces(), 2, (POS, COL)))
    True
    """
    embs = None if G is None else tuple(G.embeddings)
    key = ("rule-report", scheme_key(scheme), embs)
    return cached(key, lambda: check_rule(scheme, embeddings=embs, overlap=False))


def match_violations(
    scheme: RuleScheme, G: GMapGraph, match: Morphism | Mapping[Hashable, Hashable]
) -> list[Violation]:
    """Why this kernel match is unsafe: a harmful overlap (Lemma 2's non-overlap
    violations whose consequences break Theorem 4's consistency,
    :func:`~gmaprewrite.checks.overlap.harmful_overlap_violations`) and the dangling
    condition of the topological rule.

    Non-overlap is checked for the embeddings that the scheme, completed with the map's
    embeddings, labels somewhere (:func:`~gmaprewrite.checks.schemes.labelled_embeddings`):
    an embedding the instance never labels cannot become inconsistent by an overlap.

    Raises :class:`~gmaprewrite.errors.MatchError` when *match* is not a kernel match.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> fs, G = load_library()["face_stretch"], GMapGraph(two_faces(("pos",)), 2, (POS,))
    >>> match_violations(fs, G, {"o": "g", "q": "m"})
    []
    >>> [(v.condition, v.elements) for v in match_violations(fs, G, {"o": "a", "q": "d"})]
    [('Lemma 2 non-overlap', ('o', 'r'))]
    """
    from ..category.complement import dangling_violations

    m = as_kernel_match(scheme, G, match)
    embs = cached(
        ("labelled-embeddings", scheme_key(scheme), tuple(G.embeddings)),
        lambda: labelled_embeddings(completed_scheme(scheme, G.embeddings)[0]),
    )
    out = harmful_overlap_violations(scheme, G, m, embs)
    out += dangling_violations(scheme.rule.l, m)
    return out


def engine_overlap_is_harmful(
    scheme: RuleScheme,
    embeddings: tuple[Embedding, ...],
    names: tuple[str, ...],
    pairs: tuple[tuple[Hashable, Hashable], ...],
) -> bool:
    """The decision :func:`match_violations` takes on an overlap, for a caller that has
    found the pairs itself (the engine, on its store): *pairs* are Lemma 2's
    non-overlap pairs of one match for the embeddings *names* sharing one orbit type,
    in the order :func:`~gmaprewrite.schemes.instantiate.overlap_violations` lists
    them; True when one of those embeddings that the completed scheme labels
    (:func:`~gmaprewrite.checks.schemes.labelled_embeddings`) gets different terms in
    one orbit (:func:`~gmaprewrite.checks.overlap.overlap_is_harmful`).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> engine_overlap_is_harmful(lib["face_stretch"], (POS,), ("pos",), (("p", "q"),))
    True
    >>> engine_overlap_is_harmful(lib["flip_flap"], (POS,), ("pos",), (("pa", "ra"),))
    False
    """
    labelled = cached(
        ("labelled-embeddings", scheme_key(scheme), embeddings),
        lambda: labelled_embeddings(completed_scheme(scheme, embeddings)[0]),
    )
    mine = {e.name for e in labelled}
    return any(overlap_is_harmful(scheme, n, pairs, embeddings) for n in names if n in mine)


def is_safe_match(
    scheme: RuleScheme, G: GMapGraph, match: Morphism | Mapping[Hashable, Hashable]
) -> bool:
    """True when the kernel match is non-overlapping and dangling-free
    (:func:`match_violations` says why not).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> fs, G = load_library()["face_stretch"], GMapGraph(two_faces(("pos",)), 2, (POS,))
    >>> is_safe_match(fs, G, {"o": "g", "q": "m"}), is_safe_match(fs, G, {"o": "a", "q": "d"})
    (True, False)
    """
    return not match_violations(scheme, G, match)


def result_violations(H: Graph, G: GMapGraph) -> list[Violation]:
    """Why *H* is not an (embedded) G-map like *G*: Def 4, then per embedding Def 5
    consistency (and totality when G is total).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> result_violations(two_faces(), G)
    []
    >>> H = two_faces().with_node_labels({"a": None})          # a loses its labels
    >>> sorted({v.condition for v in result_violations(H, G)})
    ['Def 5 totality']
    """
    if G.total:
        return embedded_gmap_violations(H, G.dimension, G.embeddings)
    out = gmap_violations(H, G.dimension)
    for e in G.embeddings:
        out += embedding_violations(H, e)
    return out


@dataclass(frozen=True, eq=False)
class CheckedApplication:
    """The result of :func:`apply_checked`.

    Attributes
    ----------
    application
        The literal application (every intermediate, Def 12).
    report
        The verdicts on the rule (cached).
    match_violations
        What is wrong with the match (empty for a checked application).
    broken
        What is wrong with the result (validated only for unchecked applications;
        empty means H is an embedded G-map).
    checked
        False when the caller asked for an unchecked application.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> ca = apply_checked(load_library()["remove_edge"], G, "c")
    >>> ca.checked, ca.ok, ca.match_violations, ca.report.safe
    (True, True, (), True)
    >>> len(ca.H.nodes), str(ca.result().graph.node_label("a")["col"])      # one grey face
    (10, 'grey')
    """

    application: SchemeApplication
    report: RuleReport
    match_violations: tuple[Violation, ...]
    broken: tuple[Violation, ...]
    checked: bool

    @property
    def H(self) -> Graph:
        """The result graph."""
        return self.application.H

    @property
    def ok(self) -> bool:
        """True when the result is an embedded G-map."""
        return not self.broken

    def result(self) -> GMapGraph:
        """H as a validated G-map (raises when it is not one)."""
        G = self.application.instantiation.G
        return GMapGraph(self.H, G.dimension, G.embeddings, total=G.total)


def apply_checked(
    scheme: RuleScheme,
    G: GMapGraph,
    match: Morphism | Mapping[Hashable, Hashable],
    params: Mapping[str, Any] | None = None,
    *,
    unchecked: bool = False,
    debug: bool | Callable[..., None] = False,
) -> CheckedApplication:
    """Apply *scheme* to *G* along *match*, refusing unsafe rules and matches.

    Parameters
    ----------
    scheme, G, match, params
        As for :func:`~gmaprewrite.schemes.instantiate.apply_scheme` (*match*: a kernel
        match, its node map, or hook darts).
    unchecked
        Apply even an unsafe rule or an overlapping match; the result is validated
        and what broke is returned in ``.broken``.
    debug
        Assert the lemmas at run time (see :mod:`gmaprewrite.checks.lemmas`).

    Raises
    ------
    UnsafeRuleError
        The rule fails Theorem 1 or 4, or the match overlaps or dangles; ``.report`` is
        the rule's :class:`~gmaprewrite.checks.report.RuleReport`, ``.match_violations``
        the match's problems.
    MatchError, InstantiationError, DerivationError
        As :func:`~gmaprewrite.schemes.instantiate.apply_scheme` (e.g. no m*, Fig 37;
        in unchecked mode also the failures the checks would have prevented); the
        error carries ``.report`` too.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.schemes.library import load_library
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> ca = apply_checked(load_library()["red_face"], G, {"a": "a"})
    >>> ca.checked, ca.ok, str(ca.result().graph.node_label("f")["col"])
    (True, True, 'red')
    """
    check_dimension(scheme.name, scheme.dimension, G.dimension)
    report = rule_report_for(scheme, G)
    m = as_kernel_match(scheme, G, match)
    mv = tuple(match_violations(scheme, G, m))
    if not unchecked and (not report.safe or mv):
        reasons = []
        failed = [v.label for v in report.verdicts if not v.ok]
        if failed:
            reasons.append(f"the rule fails {', '.join(failed)}")
        if any(v.condition == "Lemma 2 non-overlap" for v in mv):
            reasons.append("the match overlaps (Lemma 2)")
        if any(v.condition == "dangling" for v in mv):
            reasons.append("the match dangles")
        err = UnsafeRuleError(
            f"{scheme.name} was not applied: {' and '.join(reasons)}; pass unchecked=True "
            "to apply it anyway",
            [*report.violations, *mv],
        )
        err.report = report  # type: ignore[attr-defined]
        err.match_violations = mv  # type: ignore[attr-defined]
        raise err
    try:
        app = apply_scheme(scheme, G, m, params, debug=debug)
    except GmapRewriteError as exc:
        exc.report = report  # type: ignore[attr-defined]
        exc.match_violations = mv  # type: ignore[attr-defined]
        raise
    safe = report.safe and not mv
    broken: tuple[Violation, ...] = ()
    if unchecked:
        broken = tuple(result_violations(app.H, G))
    return CheckedApplication(app, report, mv, broken, checked=not unchecked or safe)

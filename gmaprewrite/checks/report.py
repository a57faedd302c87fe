"""The consistency report: every rule of a file, its verdict per theorem, every violation.

:func:`check_rule` examines one rule — a :class:`~gmaprewrite.schemes.RuleScheme`
(Theorem 1, Theorem 4 per embedding, the Lemma 2 overlap warning per embedding) or an
embedded :class:`~gmaprewrite.category.Rule` instance (Theorem 1, Theorem 2 per
embedding) — and returns a :class:`RuleReport`; :func:`check_rules` and
:func:`check_file` gather them into a :class:`Report`.  ``str()`` renders a report as
text for people, :meth:`Report.to_json` as JSON for programs (the ``check`` command of
the CLI prints one or the other).

Verdict statuses: ``"pass"``, ``"fail"``, ``"warn"`` (Lemma 2: some orbits can overlap
on some maps — each application's match is then checked) and ``"skip"`` (not
applicable, e.g. Theorem 2 without embeddings).

Examples
--------
>>> from gmaprewrite.schemes.library import load_library_file
>>> rep = check_rules(load_library_file("paper.rules"), overlap=False)
>>> rep.safe, [r.name for r in rep if not r.safe]
(False, ['remove_edge_inconsistent'])
>>> print(rep["remove_edge_inconsistent"])
remove_edge_inconsistent: UNSAFE (dimension 2; col)
  Thm 1                 pass
  Thm 4 col             FAIL  2 violations
    - [Thm 4 embedding consistency / R] col: in R, the ⟨0 1⟩-orbit {c, i} carries 2 different terms (c: col = e.col; i: col = g.col); every node of one ⟨0 1⟩-orbit must carry the same col term (an instance would give one ⟨0 1⟩-orbit 2 values)
    - [Thm 4 embedding consistency / R] col: in R, the ⟨0 1⟩-orbit {d, j} carries 2 different terms (d: col = e.col; j: col = g.col); every node of one ⟨0 1⟩-orbit must carry the same col term (an instance would give one ⟨0 1⟩-orbit 2 values)
>>> import json
>>> json.loads(rep.to_json())["rules"][0]["verdicts"][0]["status"]
'pass'
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import GmapRewriteError, UnknownNameError, Violation, json_value
from ..gmap.orbit_type import Embedding
from ..schemes.scheme import RuleScheme
from ._common import as_embedding
from .embedding import theorem2_violations
from .overlap import OverlapRisk, overlap_risks, undecided_note
from .schemes import completed_scheme, labelled_embeddings, theorem4_violations
from .topological import theorem1_violations

__all__ = [
    "Report",
    "RuleReport",
    "Verdict",
    "check_file",
    "check_rule",
    "check_rules",
    "lemma2_verdict",
]

#: How many overlap risks the text lists per rule and embedding.
SHOWN_RISKS = 3


@dataclass(frozen=True)
class Verdict:
    """The verdict of one theorem (for one embedding) on one rule.

    Attributes
    ----------
    theorem
        ``"Thm 1"``, ``"Thm 2"``, ``"Thm 4"`` or ``"Lemma 2"``.
    embedding
        The embedding's name, or ``None`` for Theorem 1.
    status
        ``"pass"``, ``"fail"``, ``"warn"`` or ``"skip"``.
    violations
        Why it fails (or, for ``"warn"``, the overlap risks as violations).
    note
        A short comment.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> rep = check_rule(load_library()["remove_edge_inconsistent"], overlap=False)
    >>> v = rep.verdict("Thm 4", "col")
    >>> v.label, v.status, v.ok, len(v.violations)
    ('Thm 4 col', 'fail', False, 2)
    >>> v.to_dict()["violations"][0]["elements"]
    ['c', 'i']
    """

    theorem: str
    embedding: str | None
    status: str
    violations: tuple[Violation, ...] = ()
    note: str = ""

    @property
    def ok(self) -> bool:
        """True unless the status is ``"fail"``."""
        return self.status != "fail"

    @property
    def label(self) -> str:
        """``"Thm 4 col"``."""
        return self.theorem if self.embedding is None else f"{self.theorem} {self.embedding}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "theorem": self.theorem,
            "embedding": self.embedding,
            "status": self.status,
            "note": self.note,
            "violations": [v.to_dict() for v in self.violations],
        }


def _risk_dict(r: OverlapRisk) -> dict[str, Any]:
    """The risk as JSON values: node and dart ids as they are (``"i"``, not ``"'i'"``)."""
    out: dict[str, Any] = {
        "embedding": r.embedding.name,
        "nodes": [json_value(x) for x in r.nodes],
        "orbits": [[json_value(x) for x in o] for o in r.orbits],
        "status": r.status,
        "harmful": r.harmful,
        "link": r.link,
        "terms": {side: list(ts) for side, ts in r.terms},
        "message": r.message(),
    }
    if r.witness is not None:
        g = r.witness.graph
        alpha: dict[str, list[list[Any]]] = {}
        for _e, s, t, lab in g.arc_items():
            if repr(s) <= repr(t):  # each i-link once
                alpha.setdefault(str(lab), []).append([json_value(s), json_value(t)])
        out["witness"] = {
            "dimension": r.witness.dimension,
            "darts": [json_value(d) for d in g.nodes],
            "alpha": alpha,
        }
    return out


@dataclass(frozen=True)
class RuleReport:
    """Every verdict on one rule.

    Attributes
    ----------
    name
        The rule's name.
    kind
        ``"scheme"`` (Thms 1, 4, Lemma 2) or ``"rule"`` (Thms 1, 2).
    dimension
        n.
    embeddings
        The embeddings checked.
    verdicts
        Theorem 1 first, then per embedding.
    overlap
        The Lemma 2 risks found (schemes, when requested).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> rep = check_rule(load_library()["face_stretch"])
    >>> rep.safe, rep.kind, rep.status("Thm 1"), rep.status("Lemma 2", "pos"), rep.status("Thm 2")
    (True, 'scheme', 'pass', 'warn', 'absent')
    >>> print(str(rep).splitlines()[0])
    face_stretch: safe, may overlap (each match is checked) (dimension 2; pos)
    """

    name: str
    kind: str
    dimension: int
    embeddings: tuple[str, ...]
    verdicts: tuple[Verdict, ...]
    overlap: tuple[OverlapRisk, ...] = field(default=(), compare=False)

    @property
    def safe(self) -> bool:
        """No verdict fails: every application along a non-overlapping kernel match
        gives an embedded G-map (Theorems 1, 2/4)."""
        return all(v.ok for v in self.verdicts)

    @property
    def violations(self) -> tuple[Violation, ...]:
        """The violations of the failed verdicts."""
        return tuple(x for v in self.verdicts if not v.ok for x in v.violations)

    def verdict(self, theorem: str, embedding: str | None = None) -> Verdict:
        """The verdict of *theorem* (for *embedding*); raises KeyError if absent.

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library
        >>> rep = check_rule(load_library()["red_face"], overlap=False)
        >>> rep.verdict("Thm 4", "col").status
        'pass'
        >>> rep.verdict("Thm 2")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.UnknownNameError: red_face has no verdict for Thm 2
        """
        for v in self.verdicts:
            if v.theorem == theorem and v.embedding == embedding:
                return v
        raise UnknownNameError(
            f"{self.name} has no verdict for {theorem} {embedding or ''}".strip()
        )

    def status(self, theorem: str, embedding: str | None = None) -> str:
        """The status of a verdict, ``"absent"`` when there is none.

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library
        >>> rep = check_rule(load_library()["remove_edge_inconsistent"], overlap=False)
        >>> rep.status("Thm 1"), rep.status("Thm 4", "col"), rep.status("Thm 2")
        ('pass', 'fail', 'absent')
        """
        try:
            return self.verdict(theorem, embedding).status
        except KeyError:
            return "absent"

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind,
            "dimension": self.dimension,
            "embeddings": list(self.embeddings),
            "safe": self.safe,
            "verdicts": [v.to_dict() for v in self.verdicts],
            "overlap": [_risk_dict(r) for r in self.overlap],
        }

    def __str__(self) -> str:
        warn = any(v.status == "warn" and v.theorem == "Lemma 2" for v in self.verdicts)
        head = "safe" if self.safe else "UNSAFE"
        if self.safe and warn:
            head += ", may overlap (each match is checked)"
        embs = ", ".join(self.embeddings) or "no embedding"
        lines = [f"{self.name}: {head} (dimension {self.dimension}; {embs})"]
        for v in self.verdicts:
            status = {"fail": "FAIL", "warn": "warn"}.get(v.status, v.status)
            extra = ""
            if v.status == "fail":
                k = len(v.violations)
                extra = f"  {k} violation{'s' if k != 1 else ''}"
            elif v.note:
                extra = f"  {v.note}"
            lines.append(f"  {v.label:<21} {status}{extra}".rstrip())
            if v.status == "fail":
                lines += [f"    - {x}" for x in v.violations]
            elif v.status == "warn":
                shown = list(v.violations)[:SHOWN_RISKS]
                lines += [f"    - {x.message}" for x in shown]
                if len(v.violations) > SHOWN_RISKS:
                    lines.append(f"    … and {len(v.violations) - SHOWN_RISKS} more")
        return "\n".join(lines)


@dataclass(frozen=True)
class Report:
    """The verdicts on every rule of a file (or any collection of rules).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library_file
    >>> rep = check_rules(load_library_file("springs.rules"), overlap=False, source="springs.rules")
    >>> len(rep), rep.safe, rep.summary()
    (4, True, '4 rules in springs.rules: 4 safe, 0 unsafe')
    >>> [r.name for r in rep][:2], rep["bending_spring"].safe
    (['stretch_spring', 'shear_spring_isotropic'], True)
    """

    rules: tuple[RuleReport, ...]
    source: str | None = None

    @property
    def safe(self) -> bool:
        """True when every rule is safe."""
        return all(r.safe for r in self.rules)

    def __iter__(self) -> Iterator[RuleReport]:
        return iter(self.rules)

    def __len__(self) -> int:
        return len(self.rules)

    def __getitem__(self, name: str) -> RuleReport:
        for r in self.rules:
            if r.name == name:
                return r
        raise UnknownNameError(f"no rule named {name!r} in the report")

    def summary(self) -> str:
        """One line: how many rules, how many safe, unsafe, possibly overlapping.

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library_file
        >>> check_rules(load_library_file("paper.rules"), overlap=False).summary()
        '12 rules: 11 safe, 1 unsafe'
        """
        k = len(self.rules)
        bad = sum(not r.safe for r in self.rules)
        warn = sum(r.safe and any(v.status == "warn" for v in r.verdicts) for r in self.rules)
        where = f" in {self.source}" if self.source else ""
        return f"{k} rule{'s' if k != 1 else ''}{where}: {k - bad} safe, {bad} unsafe" + (
            f"; {warn} may overlap on some maps (their matches are checked)" if warn else ""
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "safe": self.safe,
            "summary": self.summary(),
            "rules": [r.to_dict() for r in self.rules],
        }

    def to_json(self, indent: int | None = 2) -> str:
        """The report as JSON (elements and values rendered with ``repr``).

        Examples
        --------
        >>> import json
        >>> from gmaprewrite.schemes.library import load_library
        >>> rep = check_rules([load_library()["red_face"]], overlap=False)
        >>> data = json.loads(rep.to_json())
        >>> data["safe"], [(v["theorem"], v["status"]) for v in data["rules"][0]["verdicts"]]
        (True, [('Thm 1', 'pass'), ('Thm 4', 'pass')])
        """
        return json.dumps(self.to_dict(), indent=indent, ensure_ascii=False)

    def __str__(self) -> str:
        return "\n\n".join([self.summary(), *(str(r) for r in self.rules)])


def _verdict(theorem: str, emb: str | None, vs: list[Violation], note: str = "") -> Verdict:
    return Verdict(theorem, emb, "fail" if vs else "pass", tuple(vs), note)


def lemma2_verdict(risks: Iterable[OverlapRisk], emb: str, scope: str = "") -> Verdict:
    """The ``"Lemma 2"`` verdict for embedding *emb* from the rule's overlap risks
    (:func:`~gmaprewrite.checks.overlap.overlap_risks`): ``"pass"`` when no two
    L-orbits can overlap, ``"fail"`` when every kernel match overlaps, else ``"warn"``
    (harmful risks first; each match is checked and a harmful overlap refused).  A pair
    left ``"undecided"`` counts as a possible overlap — the conservative answer — and
    the note says so, and that no decider was registered when none was (see
    :data:`~gmaprewrite.checks.overlap.OVERLAP_DECIDERS`).  *scope* prefixes the note
    (orbit rules: the hook orbits examined).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.checks.overlap import overlap_risks
    >>> v = lemma2_verdict(overlap_risks(load_library()["face_stretch"]), "pos")
    >>> v.status, v.note
    ('warn', '6 pairs of orbits can overlap (4 with conflicting terms)')
    """
    mine = [r for r in risks if r.embedding.name == emb]
    pre = f"{scope}: " if scope else ""
    if not mine:
        return Verdict("Lemma 2", emb, "pass", (), f"{pre}no two orbits of L can overlap")
    always = [r for r in mine if r.status == "always"]
    if always:
        return Verdict(
            "Lemma 2",
            emb,
            "fail",
            tuple(r.to_violation() for r in always),
            f"{pre}every kernel match overlaps",
        )
    ordered = sorted(mine, key=lambda r: (not r.harmful, r.status != "possible"))
    harmful = sum(r.harmful for r in mine)
    undecided = sum(r.status == "undecided" for r in mine)
    note = f"{len(mine)} pair{'s' if len(mine) != 1 else ''} of orbits can overlap"
    if undecided:
        note = (
            f"{len(mine) - undecided} pairs can overlap, {undecided} undecided "
            f"({undecided_note(r for r in mine if r.status == 'undecided')})"
        )
    if harmful:
        note += f" ({harmful} with conflicting terms)"
    return Verdict("Lemma 2", emb, "warn", tuple(r.to_violation() for r in ordered), pre + note)


def check_rule(
    rule: Any,
    *,
    dimension: int | None = None,
    embeddings: Iterable[Embedding | str] | None = None,
    overlap: bool = True,
    refine: bool = True,
) -> RuleReport:
    """Every verdict on one rule.

    Parameters
    ----------
    rule
        A :class:`~gmaprewrite.schemes.RuleScheme`, or an embedded rule instance (a
        :class:`~gmaprewrite.category.Rule`, or any object with graphs L, K, R).
    dimension
        n, for a plain rule.
    embeddings
        For a scheme: the embeddings of the maps it will be applied to (default: its
        declared ones); for a plain rule: the embeddings to check (Theorem 2).
    overlap
        Look for Lemma 2 overlap risks (schemes only).  A pair of orbits the witness
        search cannot settle is asked of the registered deciders
        (:data:`~gmaprewrite.checks.overlap.OVERLAP_DECIDERS`); this layer registers
        none (the Z3 one lives above it: ``gr.check`` registers it, importing
        :mod:`gmaprewrite.smt` does too).  Without one such a pair is reported
        ``"undecided"`` and its note says so: the conservative answer — counted as a
        possible overlap, each match checked and a harmful one refused.
    refine
        Theorem 4 compares normalised terms (see :mod:`gmaprewrite.checks.schemes`).

    Examples
    --------
    >>> from gmaprewrite.examples.negative import fig22a
    >>> from gmaprewrite.schemes.library import load_library
    >>> print(check_rule(load_library()["fold_edge"], overlap=False))
    fold_edge: safe (dimension 2; pos)
      Thm 1                 pass
      Thm 4 pos             pass
    >>> ex = fig22a()                               # a plain rule instance: Thm 1 and Thm 2
    >>> rep = check_rule(ex.rule, dimension=2, embeddings=ex.embeddings)
    >>> [(v.label, v.status) for v in rep.verdicts]
    [('Thm 1', 'pass'), ('Thm 2 pos', 'fail')]
    """
    if isinstance(rule, RuleScheme):
        full, embs, fails = completed_scheme(rule, embeddings)
        labelled = {e.name for e in labelled_embeddings(full)}
        verdicts = [_verdict("Thm 1", None, theorem1_violations(rule))]
        names = [e.name for e in embs] + sorted({v.clause for v in fails if v.clause})
        t4 = theorem4_violations(rule, embeddings, refine=refine)
        risks = overlap_risks(rule, embeddings) if overlap else []
        for name in dict.fromkeys(names):
            mine = [v for v in t4 if v.clause == name or dict(v.details).get("embedding") == name]
            verdicts.append(_verdict("Thm 4", name, mine))
            if overlap and name in {e.name for e in embs}:
                if name in labelled:
                    verdicts.append(lemma2_verdict(risks, name))
                else:
                    note = (
                        f"the rule has no {name} term: an overlap cannot make {name} inconsistent"
                    )
                    verdicts.append(Verdict("Lemma 2", name, "pass", (), note))
        return RuleReport(
            rule.name,
            "scheme",
            rule.dimension,
            tuple(dict.fromkeys(names)),
            tuple(verdicts),
            tuple(risks),
        )
    if dimension is None:
        dimension = getattr(rule, "dimension", None)
    if dimension is None:
        raise GmapRewriteError("check_rule needs dimension=n for a plain rule")
    embs2 = [as_embedding(e) for e in (embeddings or ())]
    verdicts = [_verdict("Thm 1", None, theorem1_violations(rule, dimension))]
    for emb in embs2:
        verdicts.append(_verdict("Thm 2", emb.name, theorem2_violations(rule, [emb])))
    if not embs2:
        verdicts.append(Verdict("Thm 2", None, "skip", (), "no embedding given"))
    name = getattr(rule, "name", None) or "rule"
    return RuleReport(name, "rule", int(dimension), tuple(e.name for e in embs2), tuple(verdicts))


def check_rules(
    rules: Mapping[str, Any] | Iterable[Any],
    *,
    embeddings: Iterable[Embedding | str] | None = None,
    dimension: int | None = None,
    overlap: bool = True,
    refine: bool = True,
    source: str | None = None,
) -> Report:
    """A :class:`Report` on every rule (a mapping name → rule, or an iterable).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library_file
    >>> print(check_rules(load_library_file("paper.rules")).summary())
    12 rules: 11 safe, 1 unsafe; 8 may overlap on some maps (their matches are checked)
    """
    items = list(rules.values()) if isinstance(rules, Mapping) else list(rules)
    embs = None if embeddings is None else [as_embedding(e) for e in embeddings]
    out = [
        check_rule(r, dimension=dimension, embeddings=embs, overlap=overlap, refine=refine)
        for r in items
    ]
    return Report(tuple(out), source)


def check_file(
    path: str | Path,
    *,
    embeddings: Iterable[Embedding | str] | None = None,
    overlap: bool = True,
    refine: bool = True,
    algebra: Any = None,
) -> Report:
    """The report on every rule of a ``.rules`` file.

    Raises
    ------
    FileFormatError
        When the file cannot be read or a rule in it is not a valid scheme (Def 7).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import library_files
    >>> print(check_file(library_files()["springs.rules"], overlap=False).summary())
    4 rules in ...springs.rules: 4 safe, 0 unsafe
    >>> check_file("missing.rules")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: missing.rules: cannot read the rule file: ...
    """
    from ..schemes.rulefile import load_rules_file

    schemes = load_rules_file(path, algebra=algebra)
    return check_rules(
        schemes, embeddings=embeddings, overlap=overlap, refine=refine, source=str(path)
    )

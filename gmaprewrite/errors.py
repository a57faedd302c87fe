"""The one exception hierarchy of gmaprewrite, and the :class:`Violation` value.

Every error the library raises on bad input derives from :class:`GmapRewriteError`.
Errors that come from a failed condition carry the list of :class:`Violation` values
that explain it (which element, which condition, why), so that code can inspect them
and a person can read them.

Examples
--------
>>> v = Violation("Def 1 (1)", "node 'b' is unlabelled in L but not in K", ("b",))
>>> str(v)
"[Def 1 (1)] node 'b' is unlabelled in L but not in K"
>>> err = RuleError("not a rule", [v])
>>> isinstance(err, GmapRewriteError), err.violations[0].elements
(True, ('b',))
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "ApplicationError",
    "ArgumentTypeError",
    "ClusterError",
    "DataError",
    "DerivationError",
    "DimensionError",
    "EmbeddingError",
    "EvaluationError",
    "FileFormatError",
    "GmapRewriteError",
    "InstantiationError",
    "InvalidGraphError",
    "LimitError",
    "MatchError",
    "MixedDimensionsError",
    "NoMediatingMorphismError",
    "NoPushoutError",
    "NotAGMapError",
    "NotAMorphismError",
    "OptionalDependencyError",
    "ParseError",
    "PreconditionError",
    "PushoutComplementError",
    "RuleError",
    "SewingError",
    "SolverError",
    "TermError",
    "TypeCheckError",
    "UnknownNameError",
    "UnknownOptionError",
    "UnsafeOrbitRuleError",
    "UnsafeRuleError",
    "Violation",
    "check_dimension",
    "json_value",
]


@dataclass(frozen=True)
class Violation:
    """One failed condition: which condition, which elements, and why.

    Parameters
    ----------
    condition
        The condition's name as the paper writes it, e.g. ``"Def 1 (1)"``,
        ``"dangling"``, ``"Thm 1 adjacent arcs"``.
    message
        A sentence a person understands, naming the elements and the fix when
        there is one.
    elements
        The nodes, arcs, darts ... involved (ids as they appear in the graphs).
    clause
        An optional sub-clause (``"removed node"``, ``"cycle 0202"``...).
    details
        Extra machine-readable facts as ``(key, value)`` pairs.
    """

    condition: str
    message: str
    elements: tuple[Any, ...] = ()
    clause: str | None = None
    details: tuple[tuple[str, Any], ...] = field(default=())

    def __str__(self) -> str:
        head = self.condition if self.clause is None else f"{self.condition} / {self.clause}"
        return f"[{head}] {self.message}"

    def to_dict(self) -> dict[str, Any]:
        """A dictionary of JSON values (:func:`json_value`): element ids and details as
        they are (dart names, numbers, lists), never their ``repr``.

        Examples
        --------
        >>> v = Violation("Thm 2", "arc ('a', 'b')", (("a", "b"), 3), details=(("by", "r"),))
        >>> v.to_dict()["elements"], v.to_dict()["details"]
        ([['a', 'b'], 3], {'by': 'r'})
        """
        return {
            "condition": self.condition,
            "clause": self.clause,
            "message": self.message,
            "elements": [json_value(e) for e in self.elements],
            "details": {k: json_value(v) for k, v in self.details},
        }


def json_value(x: Any) -> Any:
    """``x`` as a JSON value: ``str``, ``int``, ``float``, ``bool`` and ``None`` as they
    are, tuples and lists as lists (recursively), sets as lists sorted by ``repr``,
    dictionaries with their keys as text, anything else as its ``str``.

    Examples
    --------
    >>> json_value(("a", 1, [2.5, None, True]))
    ['a', 1, [2.5, None, True]]
    >>> json_value({("a", "b"): frozenset({"y", "x"})}), json_value(object) == str(object)
    ({"('a', 'b')": ['x', 'y']}, True)
    """
    if x is None or isinstance(x, (bool, int, float, str)):
        return x
    if isinstance(x, (tuple, list)):
        return [json_value(y) for y in x]
    if isinstance(x, (set, frozenset)):
        return [json_value(y) for y in sorted(x, key=repr)]
    if isinstance(x, dict):
        return {k if isinstance(k, str) else str(k): json_value(v) for k, v in x.items()}
    return str(x)


class GmapRewriteError(Exception):
    """Root of every error raised by gmaprewrite.

    Parameters
    ----------
    message
        What went wrong, naming the element, the condition and the fix.
    violations
        The violations behind the error, when it comes from a failed check.
    """

    def __init__(self, message: str, violations: Iterable[Violation] = ()) -> None:
        super().__init__(message)
        self.message = message
        self.violations: tuple[Violation, ...] = tuple(violations)

    def __str__(self) -> str:
        if not self.violations:
            return self.message
        lines = [self.message] + [f"  - {v}" for v in self.violations]
        return "\n".join(lines)


class ArgumentTypeError(GmapRewriteError, TypeError):
    """A front-door verb (``gr.apply`` …) was given an argument of the wrong type; the
    message names the argument, what it got and the fix (``argument``: its name).

    Examples
    --------
    >>> err = ArgumentTypeError("gr.apply: M must be a G-map, not str 'x.off'", argument="M")
    >>> err.argument, isinstance(err, TypeError)
    ('M', True)
    """

    def __init__(self, message: str, *, argument: str | None = None) -> None:
        super().__init__(message)
        self.argument = argument


class InvalidGraphError(GmapRewriteError, ValueError):
    """A graph could not be built: an arc end that is not a node, a label on a missing element."""


class NotAMorphismError(GmapRewriteError, ValueError):
    """A map between graphs does not preserve sources, targets or defined labels."""


class NoPushoutError(GmapRewriteError):
    """The span has no pushout: an equivalence class carries two different labels (SPEC §2)."""


class NoMediatingMorphismError(GmapRewriteError):
    """A competing cocone (cone) admits no mediating morphism, with the reason."""


class PushoutComplementError(GmapRewriteError):
    """No pushout complement: the match is not injective or violates the dangling condition."""


class RuleError(GmapRewriteError, ValueError):
    """A rule is malformed: K is not included in L or R, or Def 1 (1)/(2) fails."""


class MatchError(GmapRewriteError, ValueError):
    """A match is not a morphism, not injective, or does not start at the given hooks."""


class DerivationError(GmapRewriteError):
    """A direct derivation (Def 2) does not exist for this rule and match."""


class NotAGMapError(GmapRewriteError, ValueError):
    """A graph violates Def 3 or Def 4 (topological graph / generalized map constraints)."""


class EmbeddingError(GmapRewriteError, ValueError):
    """An embedding is inconsistent (Def 5) or unknown, or a quotient cannot be formed (Def 6)."""


class SewingError(GmapRewriteError, ValueError):
    """Two darts cannot be i-sewn (or unsewn) without breaking the G-map constraints."""


#: violations a FileFormatError shows in its text (all stay in ``violations``)
_SHOWN = 50


class FileFormatError(GmapRewriteError, ValueError):
    """A file could not be read; carries the path, line and column when known."""

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
        violations: Iterable[Violation] = (),
    ) -> None:
        where = ""
        if path is not None:
            where = str(path)
        if line is not None:
            where += f":{line}" if where else f"line {line}"
            if column is not None:
                where += f":{column}"
        super().__init__(f"{where}: {message}" if where else message, violations)
        self.path = path
        self.line = line
        self.column = column

    def __str__(self) -> str:
        """The message, then one line per violation; a violation whose ``details`` hold a
        ``line`` (and ``column``) is prefixed with its own ``path:line:column``."""
        if not self.violations:
            return self.message
        lines = [self.message]
        shown = self.violations[:_SHOWN]
        for v in shown:
            d = dict(v.details)
            if isinstance(d.get("line"), int):
                where = f"{self.path}:" if self.path is not None else "line "
                where += str(d["line"])
                if isinstance(d.get("column"), int):
                    where += f":{d['column']}"
                lines.append(f"  - {where}: {v}")
            else:
                lines.append(f"  - {v}")
        if len(self.violations) > len(shown):
            lines.append(f"  … and {len(self.violations) - len(shown)} more")
        return "\n".join(lines)


class DataError(GmapRewriteError, ValueError):
    """A signature, algebra or data value is malformed (SPEC §5).

    E.g. a profile naming an undeclared sort, an algebra missing the implementation of
    a declared function, a colour component outside [0, 1].
    """


class TermError(GmapRewriteError, ValueError):
    """A term is malformed or refers to something that does not exist."""


class ParseError(TermError):
    """Text could not be parsed; carries the line and column (1-based).

    Parameters
    ----------
    message
        What is wrong and the fix.  With ``related``, ``{0}``, ``{1}`` … in it stand
        for those positions (written ``line:column``; other braces doubled).
    line, column
        Where the problem is (1-based).
    source
        The file name or label shown before the position.
    snippet
        The offending text with a caret under the column, shown after the message.
    related
        Other positions the message names (``(line, column)``), e.g. where an
        unclosed bracket was opened.

    Attributes
    ----------
    reason
        The message with its positions filled in, without position prefix or snippet.

    Examples
    --------
    >>> e = ParseError("'(' opened at {0} is not closed", line=1, column=9, related=[(1, 4)])
    >>> str(e), e.reason
    ("1:9: '(' opened at 1:4 is not closed", "'(' opened at 1:4 is not closed")
    >>> print(e.relocated(7, 12, source="t.rules"))
    t.rules:7:20: '(' opened at 7:15 is not closed
    """

    def __init__(
        self,
        message: str,
        *,
        line: int,
        column: int,
        source: str | None = None,
        snippet: str | None = None,
        related: Iterable[tuple[int, int]] = (),
    ):
        self.related: tuple[tuple[int, int], ...] = tuple(related)
        self.template = message
        self.reason = (
            message.format(*(f"{ln}:{cn}" for ln, cn in self.related)) if self.related else message
        )
        where = f"{source}:" if source else ""
        tail = f"\n{snippet}" if snippet else ""
        super().__init__(f"{where}{line}:{column}: {self.reason}{tail}")
        self.line = line
        self.column = column
        self.source = source
        self.snippet = snippet

    def relocated(
        self, line: int, column: int, *, source: str | None = None, snippet: str | None = None
    ) -> ParseError:
        """The same error for text that starts at ``line:column`` of ``source``: every
        position (this one and the related ones) moved there; ``snippet`` replaces the
        old one (which shows the text alone)."""

        def move(ln: int, cn: int) -> tuple[int, int]:
            return (line + ln - 1, column + cn - 1 if ln == 1 else cn)

        ln, cn = move(self.line, self.column)
        return ParseError(
            self.template,
            line=ln,
            column=cn,
            source=source,
            snippet=snippet,
            related=[move(*p) for p in self.related],
        )


class TypeCheckError(TermError):
    """A term is ill-typed against its signature and embeddings.

    ``term`` is the checked term and ``subterm`` the offending subterm, when known
    (``None``: the term as a whole, or not known).
    """

    def __init__(
        self,
        message: str,
        violations: Iterable[Violation] = (),
        *,
        term: Any = None,
        subterm: Any = None,
    ) -> None:
        super().__init__(message, violations)
        self.term = term
        self.subterm = subterm


class EvaluationError(GmapRewriteError):
    """A term could not be evaluated (unlabelled node, user function failure...)."""


class InstantiationError(GmapRewriteError):
    """A rule scheme cannot be instantiated along a kernel match (Defs 9–12)."""


class ApplicationError(GmapRewriteError):
    """A rule (scheme) cannot be applied; the map is left untouched."""


class DimensionError(ApplicationError, ValueError):
    """A rule of dimension n was given a map of another dimension; nothing was done.

    Every application path (literal, engine, orbit rules, command line) compares the
    two dimensions first (:func:`check_dimension`).

    Examples
    --------
    >>> err = DimensionError("red_face", 2, 3)
    >>> print(err)
    rule 'red_face' has dimension 2 (it applies to 2-G-maps) but the map is a 3-G-map (dimension 3): a rule applies only to maps of its own dimension
    >>> err.rule_dimension, err.map_dimension
    (2, 3)
    """

    def __init__(
        self, rule: object, rule_dimension: int, map_dimension: int, *, kind: str = "rule"
    ):
        r, m = int(rule_dimension), int(map_dimension)
        super().__init__(
            f"{kind} {rule!r} has dimension {r} (it applies to {r}-G-maps) but the map is "
            f"a {m}-G-map (dimension {m}): a rule applies only to maps of its own dimension"
        )
        self.rule = rule
        self.rule_dimension = r
        self.map_dimension = m


class PreconditionError(ApplicationError):
    """A rule's stated pre-condition (``requires triangles`` …) fails where it was to be
    applied; nothing was done.  Names the rule and the condition; one violation per
    offending face or dart (:mod:`gmaprewrite.orbitrules.preconditions`).

    Examples
    --------
    >>> err = PreconditionError("no", [], rule="loop_subdivision", condition="triangles")
    >>> err.rule, err.condition, isinstance(err, ApplicationError)
    ('loop_subdivision', 'triangles', True)
    """

    def __init__(
        self,
        message: str,
        violations: Iterable[Violation] = (),
        *,
        rule: str | None = None,
        condition: str | None = None,
    ) -> None:
        super().__init__(message, violations)
        self.rule = rule
        self.condition = condition


def check_dimension(
    rule: object, rule_dimension: int, map_dimension: int, *, kind: str = "rule"
) -> None:
    """Raise :class:`DimensionError` unless the two dimensions are equal.

    Examples
    --------
    >>> check_dimension("sew", 2, 2)
    >>> check_dimension("sew", 3, 2, kind="orbit rule")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.DimensionError: orbit rule 'sew' has dimension 3 (it applies to 3-G-maps) but the map is a 2-G-map (dimension 2): a rule applies only to maps of its own dimension
    """
    if int(rule_dimension) != int(map_dimension):
        raise DimensionError(rule, rule_dimension, map_dimension, kind=kind)


class UnsafeRuleError(GmapRewriteError):
    """A rule fails the conditions of Theorems 1, 2 or 4 and was not applied."""


class UnsafeOrbitRuleError(UnsafeRuleError, RuleError):
    """An orbit rule breaks the orbit-variable conditions implying Theorem 1
    (:func:`gmaprewrite.orbitrules.topological_violations`) and the orbit-rule engine
    refuses it (``unsafe=True`` tries anyway); nothing was applied.

    An :class:`UnsafeRuleError` and, as before it had a type of its own, a
    :class:`RuleError`; carries the violations.
    """


class LimitError(GmapRewriteError, ValueError):
    """A bound asked of an exhaustive computation is above its documented limit (the
    work would not end in reasonable time or memory); refused before any work, the
    message names the bound, the limit, why, and how to lower the bound or raise the
    limit.

    The parts of the message are attributes too, so that a front end (the command line)
    words the refusal with its own option names without deciding the limit again:
    ``bound`` (the value asked), ``limit`` (the largest accepted), ``subject`` (what it
    bounds, e.g. ``"red_face × red_face"``) and ``reason`` (why the limit exists);
    each is ``None`` when it does not apply.

    Examples
    --------
    >>> err = LimitError("max_darts 12 is above 9", bound=12, limit=9, subject="r × r")
    >>> err.bound, err.limit, err.subject, err.reason, isinstance(err, ValueError)
    (12, 9, 'r × r', None, True)
    """

    def __init__(
        self,
        message: str,
        violations: Iterable[Violation] = (),
        *,
        bound: Any = None,
        limit: Any = None,
        subject: str | None = None,
        reason: str | None = None,
    ) -> None:
        super().__init__(message, violations)
        self.bound = bound
        self.limit = limit
        self.subject = subject
        self.reason = reason


class MixedDimensionsError(GmapRewriteError, ValueError):
    """Rules of several dimensions were given to a computation over pairs of rules on
    one map (a conflict matrix): a rule of dimension n applies to n-G-maps only, so
    rules of different dimensions never meet; refused before any work.  ``groups``
    maps each dimension to its rules' names, in the order given, for the caller to
    choose one group.

    Examples
    --------
    >>> err = MixedDimensionsError("mixed", groups={2: ("a", "b"), 3: ("c",)})
    >>> err.groups[3], isinstance(err, ValueError)
    (('c',), True)
    """

    def __init__(
        self,
        message: str,
        violations: Iterable[Violation] = (),
        *,
        groups: dict[int, tuple[str, ...]] | None = None,
    ) -> None:
        super().__init__(message, violations)
        self.groups: dict[int, tuple[str, ...]] = dict(groups or {})


class SolverError(GmapRewriteError):
    """The SMT layer was asked something it cannot encode."""


class UnknownNameError(GmapRewriteError, KeyError):
    """A lookup by name (a rule, a library file, an embedding, a verdict) found nothing."""

    def __str__(self) -> str:  # KeyError would quote the message
        return GmapRewriteError.__str__(self)


class UnknownOptionError(GmapRewriteError, ValueError):
    """An option outside its accepted values (e.g. a campaign's scheduler); the message
    names the accepted ones."""


class OptionalDependencyError(GmapRewriteError, ImportError):
    """An optional dependency is not installed; the message names the extra to install
    (e.g. ``gmaprewrite[campaign]`` for ``dask.distributed``)."""


class ClusterError(GmapRewriteError, OSError):
    """A Dask cluster given by its address could not be reached; the message names the
    address and what to check (an ``OSError``, as the connection failure it replaces)."""

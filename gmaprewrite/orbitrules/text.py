r"""The ``.orules`` text format: rules with orbit variables, one file per library.

It extends the ``.rules`` format of :mod:`gmaprewrite.schemes.rulefile` (same
comments, defaults, ``rule … end`` blocks, ``param``, ``hook``, ``doc``, link chains)
with an ``orbit`` directive and orbit words on nodes::

    dimension 2
    embedding pos: <1 2> -> point2D

    rule triangulate
      doc "Triangulate a face of any size around its barycentre."
      orbit <0 1>                      # the orbit type of the hooks
      L:
        n0 <0 1>                       # the hook: labelled by the orbit type
      R:
        n0 <0 _>                       # '_' deletes the arcs of that position
        n1 <_ 2>
        n2 <1 2> [pos = bary(pos<0 1>(n0))]
        n0 -1- n1 -0- n2               # explicit arcs, dart by dart
    end

Grammar (one item per line)::

    rule      := "rule" NAME NL directive* "end"
    directive := "dimension" INT | "embedding" NAME ":" ORBIT "->" SORT
               | "orbit" WORD | "requires" CONDITION | "param" NAME ":" SORT
               | "hook" NAME+ | "doc" STRING | "L:" | "R:" | item
    item      := NAME ("," NAME)* [WORD] ["[" label (";" label)* "]"]
               | NAME ("-" INT "-" NAME)+
    WORD      := "<" (INT | "_")* ">"       (Jerboa's -1 is accepted for _)
    label     := NAME "=" EXPRESSION        (R only; parse_expression, with gathers)
    CONDITION := "triangles" | "quads" | "faces" INT | "closed" INT*

``requires`` states a pre-condition on the matched map (one per line, any number):
``triangles`` / ``quads`` / ``faces K`` — every face meeting the matched orbits is a
closed triangle / quad / K-gon; ``closed`` — no dart of the matched orbits is free
(``closed 2``: not 2-free).  Every application checks it before any write and refuses
with :class:`~gmaprewrite.errors.PreconditionError` (:mod:`.preconditions`).

A node is declared once per side with its word; a later item without a word adds
labels (one per embedding).  Expressions belong to R.  Errors are
:class:`~gmaprewrite.errors.FileFormatError` at the file, line and column of the
culprit: the letter of a word or of the orbit type, the node of an arc, the label of an
arc, the hook, the embedding name of a label; a term's syntax error at its file column
(gathers are parsed in place, so columns after and inside them are the file's).  A rule
that parses but is malformed (:class:`~.rule.OrbitRule` refuses it) is reported with
every violation, each located at its culprit (``line`` and ``column`` in its
``details``; an ill-typed expression at the offending subterm, as in ``.rules``).

Examples
--------
>>> rules = load_orules('''
... rule dual
...   dimension 2
...   orbit <0 1 2>
...   L:
...     n0 <0 1 2>
...   R:
...     n0 <2 1 0>
... end
... ''')
>>> print(rules["dual"].to_text())
rule dual
  dimension 2
  orbit <0 1 2>
  hook n0
  L:
    n0 <0 1 2>
  R:
    n0 <2 1 0>
end
<BLANKLINE>
>>> load_orules("rule x\n  orbit <0>\n  L:\n    a <0> [pos = a.pos]\nend\n", source="x.orules")
Traceback (most recent call last):
...
gmaprewrite.errors.FileFormatError: x.orules:4:11: expressions label R nodes (the result); move [pos = a.pos] to R
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..data.algebra import Algebra
from ..data.terms import App, Position, Term
from ..errors import GmapRewriteError, ParseError, RuleError, Violation
from ..gmap.orbit_type import Embedding, OrbitType
from ..limits import clip, natural
from ..schemes.parser import _parse_located
from ..schemes.rulefile import (
    _NAME,
    _Located,
    _read_rule_file,
    _RuleBlock,
    _RuleLexer,
    _term_at,
    _text_head,
)
from ..schemes.terms import NodeVar, Param, _hint
from .preconditions import Precondition
from .rule import OrbitRule
from .terms import Gather, scan_gather
from .words import Word, format_word

__all__ = ["dump_orules", "load_orules", "load_orules_file", "rule_to_text"]

_ITEM_RE = re.compile(
    rf"^(?P<names>{_NAME}(\s*,\s*{_NAME})*)\s*(?P<word>[<⟨][^>⟩\[]*[>⟩])?\s*(?P<labels>\[(?P<inner>.*)\])?$"
)


#: the letters of a word as written: ``(letter, (line, column))`` (``None`` for ``_``)
_Letters = list[tuple[int | None, tuple[int, int]]]


@dataclass
class _Side:
    nodes: dict[str, Word] = field(default_factory=dict)
    links: list[tuple[str, str, int]] = field(default_factory=list)
    labels: dict[str, dict[str, tuple[str, int, int]]] = field(default_factory=dict)
    node_at: dict[str, tuple[int, int]] = field(default_factory=dict)  # the declaration
    #: where each node's word is written: its brackets and its letters
    word_at: dict[str, tuple[tuple[int, int], tuple[int, int], _Letters]] = field(
        default_factory=dict
    )
    link_at: list[tuple[int, int]] = field(default_factory=list)  # of each arc's label
    key_at: dict[tuple[str, str], tuple[int, int]] = field(default_factory=dict)


@dataclass
class _RuleText(_RuleBlock):
    orbit: Word | None = None
    #: where the orbit type is written: its start and its letters
    orbit_at: tuple[tuple[int, int], _Letters] | None = None
    #: the pre-conditions (``requires`` lines) and where each is written
    requires: list[Precondition] = field(default_factory=list)
    requires_at: list[tuple[int, int]] = field(default_factory=list)


def _read_word(
    text: str, line: int, col: int, lexer: _RuleLexer, what: str
) -> tuple[Word, tuple[int, int], _Letters]:
    """The word ``text`` written at ``line:col`` (as :func:`~.words.parse_word` reads it),
    where its closing bracket is (after its last letter when it has none) and where each
    letter is; an unreadable letter is an error at that letter."""
    inner, start = text, 0
    stripped = text.strip()
    lead = len(text) - len(text.lstrip())
    if stripped[:1] in "<⟨" and stripped[-1:] in ">⟩":
        inner, start = stripped[1:-1], lead + 1
    letters: _Letters = []
    for m in re.finditer(r"[^\s,]+", inner):
        at = (line, col + start + m.start())
        p = m.group()
        if p in ("_", "-1"):
            letters.append((None, at))
        elif natural(p) is not None and len(p) <= 6:
            letters.append((int(p), at))
        else:
            raise lexer.error(
                f"cannot read {clip(p, 60)!r} in the {what} {clip(stripped, 80)}: its letters "
                "are dimensions or "
                "'_' (e.g. <0 _ 2>)",
                *at,
            )
    close = (line, col + len(text.rstrip()) - 1)
    return tuple(x for x, _ in letters), close, letters


class _ORulesLexer(_RuleLexer):
    """The ``.orules`` format: sides L and R only, the ``orbit`` directive, nodes with
    orbit words, arcs between declared nodes, expressions on R."""

    rule_type = _RuleText
    side_type = _Side
    sides = "LR"
    refused_sides = {"K": "orbit rules have no K side: the interface is the nodes of both L and R"}
    expected = "dimension, embedding, orbit, requires, param, hook, doc, 'L:' or 'R:'"

    def directive(
        self, rule: _RuleText, word: str, rest: str, body: str, line: int, col: int
    ) -> bool:
        if word not in ("orbit", "requires"):
            return False
        rest_col = col + body.index(rest, len(word)) if rest else col + len(body) + 1
        if word == "requires":
            if not rest:
                raise self.error(
                    "write what the rule requires of the map, e.g. 'requires triangles'",
                    line,
                    col,
                )
            try:
                rule.requires.append(Precondition.parse(rest))
            except RuleError as exc:
                raise self.error(exc.message, line, rest_col) from None
            rule.requires_at.append((line, rest_col))
            return True
        if rule.orbit_at is not None:
            raise self.error(
                f"rule {rule.name!r} has two orbit types (first at line "
                f"{rule.orbit_at[0][0]}); keep one 'orbit' line",
                line,
                rest_col,
            )
        if not rest:
            raise self.error("write the orbit type of the hooks, e.g. 'orbit <0 1>'", line, col)
        word_, _, letters = _read_word(rest, line, rest_col, self, "orbit type")
        for x, at in letters:
            if x is None:
                raise self.error(
                    f"the orbit type {rest} may not contain '_' (it is the orbit of the hooks); "
                    "write the dimensions it spans, e.g. 'orbit <0 1>'",
                    *at,
                )
        rule.orbit = word_
        rule.orbit_at = ((line, rest_col), letters)
        return True

    def item(self, rule: _RuleText, side: str, body: str, line: int, col: int) -> None:
        err = self.error
        sd: _Side = rule.sides[side]
        links = self.located_links(body, col)
        if links is not None:
            for u, v, i, ucol, icol, vcol in links:
                for x, xcol in ((u, ucol), (v, vcol)):
                    if x not in sd.nodes:
                        raise err(
                            f"arc {u} -{i}- {v}: node {x} is not declared in {side}; declare "
                            f"it first with its word, e.g. '{x} <0 _>'",
                            line,
                            xcol,
                        )
                sd.links.append((u, v, i))
                sd.link_at.append((line, icol))
            return
        m = _ITEM_RE.match(body)
        if not m:
            opened = re.search(r"[<⟨]", body)
            if opened and not re.search(r"[>⟩]", body[opened.start() :]):
                raise err(
                    f"the orbit word opened here is not closed; end it with "
                    f"{'>' if opened.group() == '<' else '⟩'}",
                    line,
                    col + opened.start(),
                )
            raise err(
                f"cannot read {clip(body)!r}: write a node 'n0 <0 _ 2> [pos = term]' or arcs 'a -0- b'",
                line,
                col,
            )
        names = [(w.group(), col + w.start()) for w in re.finditer(_NAME, m.group("names"))]
        w = m.group("word")
        if w is not None:
            wcol = col + m.start("word")
            word_, close, letters = _read_word(w, line, wcol, self, "orbit word")
        for n, ncol in names:
            if w is not None:
                if n in sd.nodes:
                    raise err(
                        f"node {n} is declared twice in {side} (first at line "
                        f"{sd.node_at[n][0]}); declare it once with its word (a later item "
                        f"without a word adds labels: '{n} [pos = term]')",
                        line,
                        ncol,
                    )
                sd.nodes[n] = word_
                sd.node_at[n] = (line, ncol)
                sd.word_at[n] = ((line, wcol), close, letters)
            elif n not in sd.nodes:
                raise err(
                    f"node {n} of {side} has no orbit word; write it after the name, e.g. "
                    f"'{n} <0 _>'",
                    line,
                    ncol,
                )
        if m.group("labels") is None:
            return
        start = col + m.start("labels")
        if side != "R":
            raise err(
                f"expressions label R nodes (the result); move {m.group('labels')} to R",
                line,
                start,
            )
        self.labels(
            sd,
            [n for n, _ in names],
            m.group("inner"),
            start,
            line,
            what="expression",
            nested=True,
            keys=sd.key_at,
        )


def _expression_located(
    text: str, params: Mapping[str, str] | None = None, offset: int = 0
) -> _Located:
    """:func:`~.terms.parse_expression` of ``text``, with where each position of the term
    is written (``(1, column)``; ``text`` starts at column ``offset + 1``) and where it
    starts.  A gather is parsed in place: it is replaced by a parameter of its own length
    (so the columns of what follows it stay right), its node and its template are parsed
    at their own columns; a ``ParseError`` names columns of ``text`` (plus ``offset``)."""

    def fail(msg: str, k: int) -> ParseError:
        return ParseError(msg, line=1, column=offset + k + 1)

    def moved(exc: ParseError, k: int) -> ParseError:
        return exc.relocated(1, offset + k + 1)

    found: dict[str, tuple[Gather, dict[Position, tuple[int, int]], int]] = {}
    out = list(text)
    n = len(text)
    k = 0
    while k < n:
        span = scan_gather(text, k, fail)
        if span is not None:
            j, o_txt, s_txt = span.orbit_at, span.orbit, span.classes
            p, comma, q = span.open, span.comma, span.close
            try:
                node, node_at, _ = _parse_located(text[p + 1 : comma], params=params)
            except ParseError as exc:
                raise moved(exc, p + 1) from None
            if isinstance(node, App) and not node.args:
                node = NodeVar(node.name)
            template, t_at, _ = _expression_located(text[comma + 1 : q], params, offset + comma + 1)
            try:
                g = Gather(OrbitType.parse(o_txt), OrbitType.parse(s_txt), node, template)
            except GmapRewriteError as exc:
                raise fail(f"{exc.message}", j) from None
            where = {(0, *pp): (1, offset + p + 1 + c) for pp, (_, c) in node_at.items()}
            where.update({(1, *pp): at for pp, at in t_at.items()})
            name = (f"__gather{len(found)}" + "_" * n)[: q - k]
            found[name] = (g, where, offset + k + 1)
            out[k : q + 1] = [f"${name}"] + [""] * (q - k)
            k = q + 1
            continue
        k += 1
    try:
        raw, at, start = _parse_located("".join(out), params=params)
    except ParseError as exc:
        raise moved(exc, 0) from None
    where = {pp: (1, offset + c) for pp, (_, c) in at.items()}
    term: Term = raw
    if found:
        for pp in raw.positions():
            sub = raw.at(pp)
            if isinstance(sub, Param) and sub.name in found:
                g, g_at, g_col = found[sub.name]
                where[pp] = (1, g_col)
                where.update({(*pp, *qq): w for qq, w in g_at.items()})
        term = raw.substitute({Param(name): g for name, (g, _, _) in found.items()})
    return term, where, (1, offset + start[1])


def _gathers(t: Term) -> list[Gather]:
    """The gathers of ``t`` in the order :func:`~.terms.check_expression` names them
    (``$__g0``, ``$__g1`` …: a gather's template before the gather)."""
    if isinstance(t, Gather):
        return [*_gathers(t.template), t]
    return [g for c in t.children() for g in _gathers(c)]


def _build(
    rt: _RuleText,
    default_dim: int | None,
    default_embs: list[Embedding],
    algebra: Algebra | None,
    lexer: _RuleLexer,
) -> OrbitRule:
    err = lexer.error
    dim = lexer.dimension(rt, default_dim)
    if rt.orbit is None:
        raise err(
            f"rule {rt.name!r} has no orbit type; write e.g. 'orbit <0 1>' (the orbit of its "
            "hooks) before its sides",
            *lexer.rule_at(rt),
        )
    lexer.require_sides(rt)
    if algebra is None:
        from .algebra import MODELLER_ALGEBRA

        algebra = MODELLER_ALGEBRA
    sig = algebra.signature
    for p, sort in rt.params.items():
        if not sig.has_sort(sort):
            raise err(
                f"parameter ${p} has the sort {sort!r}, which the algebra does not declare"
                f"{_hint(sort, sig.sorts)}; use one of its sorts ({', '.join(sig.sorts)})",
                *rt.at[("param sort", p)],
            )
    embs = rt.embeddings or list(default_embs)
    for e in embs:
        if not sig.has_sort(e.sort):
            raise err(
                f"embedding {e} has the sort {e.sort!r}, which the algebra does not declare"
                f"{_hint(e.sort, sig.sorts)}; use one of its sorts ({', '.join(sig.sorts)})",
                *(lexer.embedding_at(rt, e.name) or lexer.rule_at(rt)),
            )
    exprs: dict[str, dict[str, Any]] = {}
    written: dict[tuple[str, str], _Located] = {}  # (R node, embedding) -> term
    for n, kinds in rt.sides["R"].labels.items():
        for k, (t, ln, cn) in kinds.items():
            try:
                term, at, start = _expression_located(t, rt.params)
            except ParseError as exc:
                raise lexer.term_error(exc, ln, cn) from None

            def filed(p: tuple[int, int], ln: int = ln, cn: int = cn) -> tuple[int, int]:
                return (ln, cn + p[1] - 1)

            written[(n, k)] = (term, {q: filed(w) for q, w in at.items()}, filed(start))
            exprs.setdefault(n, {})[k] = term

    def letter(side: str, node: str, clause: str | None) -> tuple[int, int] | None:
        """The letter of ``node``'s word that breaks ``clause``."""
        sd = rt.sides[side]
        if node not in sd.word_at:
            return sd.node_at.get(node)
        opened, close, letters = sd.word_at[node]
        k = len(rt.orbit or ())
        if clause == "length":
            return letters[k][1] if len(letters) > k else close
        if clause == "range":
            return next((at for x, at in letters if x is not None and x > dim), opened)
        if clause == "distinct":
            seen: set[int] = set()
            for x, at in letters:
                if x is not None and x in seen:
                    return at
                if x is not None:
                    seen.add(x)
        return opened

    def locate(v: Violation) -> tuple[int, int] | None:
        d = dict(v.details)
        if v.condition == "requires" and isinstance(d.get("requires"), int):
            return rt.requires_at[d["requires"]]
        side = d.get("side")
        node = (v.elements or (None,))[0]
        if v.condition == "orbit type" and rt.orbit_at is not None:
            seen: set[int] = set()
            for x, at in rt.orbit_at[1]:
                if x is not None and (x > dim or x in seen):
                    return at
                seen.add(x)  # type: ignore[arg-type]
            return rt.orbit_at[0]
        if v.condition == "orbit words" and side in rt.sides:
            return letter(side, node, v.clause)
        if v.condition == "arcs" and side in rt.sides and d.get("arc") in rt.sides[side].links:
            return rt.sides[side].link_at[rt.sides[side].links.index(d["arc"])]
        if v.condition == "hooks":
            if len(v.elements) == 2 and ("hook", v.elements[1]) in rt.at:
                return rt.at[("hook", v.elements[1])]  # the second hook of a component
            if ("hook", node) in rt.at:
                return rt.at[("hook", node)]
            if node is None:
                return rt.at.get(("side", "L"))
        if v.condition == "expressions" and "embedding" in d:
            emb = d["embedding"]
            if (node, emb) not in written or "subterm" not in d:  # an undeclared embedding
                return rt.sides["R"].key_at.get((node, emb))
            sub = d.get("subterm")
            if isinstance(sub, Term):  # the checker wrote gathers as $__g0, $__g1 …
                gathers = _gathers(written[(node, emb)][0])
                sub = sub.substitute({Param(f"__g{i}"): g for i, g in enumerate(gathers)})
            return _term_at(written[(node, emb)], sub)
        for s in [side] if side in rt.sides else list(rt.sides):
            for x in v.elements:
                if isinstance(x, str) and x in rt.sides[s].node_at:
                    return rt.sides[s].node_at[x]
        return None

    try:
        return OrbitRule(
            rt.name,
            dim,
            rt.orbit,
            left=dict(rt.sides["L"].nodes),
            right=dict(rt.sides["R"].nodes),
            left_arcs=rt.sides["L"].links,
            right_arcs=rt.sides["R"].links,
            hooks=rt.hooks,
            expressions=exprs,
            embeddings=embs,
            algebra=algebra,
            params=rt.params,
            doc=rt.doc,
            requires=rt.requires,
        )
    except (RuleError, GmapRewriteError) as exc:
        raise lexer.invalid(rt, "orbit rule", exc, locate) from None


def load_orules(
    text: str, *, algebra: Algebra | None = None, source: str | None = None
) -> dict[str, OrbitRule]:
    """Parse ``.orules`` text into ``{name: OrbitRule}`` (file order); the algebra
    defaults to :data:`~gmaprewrite.orbitrules.algebra.MODELLER_ALGEBRA`."""
    lexer = _ORulesLexer(source)
    return lexer.load(text, lambda rt, dim, embs: _build(rt, dim, embs, algebra, lexer))


def load_orules_file(path: str | Path, *, algebra: Algebra | None = None) -> dict[str, OrbitRule]:
    """Read a ``.orules`` file (see :func:`load_orules`)."""
    text, source = _read_rule_file(path)
    return load_orules(text, algebra=algebra, source=source)


def rule_to_text(rule: OrbitRule) -> str:
    """The ``.orules`` text of one rule (parsed back to an equal rule)."""
    lines = _text_head(
        rule.name,
        rule.doc,
        rule.dimension,
        rule.embeddings,
        rule.params,
        between=[
            f"  orbit {format_word(rule.orbit)}",
            *(f"  requires {p.text()}" for p in rule.requires),
        ],
    )
    lines.append(f"  hook {' '.join(rule.hooks)}")
    for side in ("L", "R"):
        lines.append(f"  {side}:")
        nodes = rule.left if side == "L" else rule.right
        for v, w in nodes.items():
            lab = rule.expressions.get(v, {}) if side == "R" else {}
            inner = "; ".join(f"{k} = {t.to_text()}" for k, t in lab.items())
            lines.append(f"    {v} {format_word(w)}" + (f" [{inner}]" if inner else ""))
        for u, v, i in rule.arcs(side):
            lines.append(f"    {u} -{i}- {v}")
    lines.append("end")
    return "\n".join(lines) + "\n"


def dump_orules(rules: Iterable[OrbitRule] | Mapping[str, OrbitRule]) -> str:
    """The ``.orules`` text of several rules."""
    rs = rules.values() if isinstance(rules, Mapping) else rules
    return "\n".join(rule_to_text(r) for r in rs)

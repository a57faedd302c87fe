r"""The rule-file format: one rule scheme or a library of them per text file.

A ``.rules`` file is a sequence of rules, optionally preceded by file-wide defaults::

    # comments run from '#' to the end of the line
    dimension 2                              # default dimension for every rule
    embedding pos: <1 2> -> point2D          # default embeddings (repeatable)
    embedding col: <0 1> -> color

    rule translate_vertex                    # a rule starts with 'rule NAME'
      doc "Translate the vertex of a by $v (paper Fig 30, 41a)."
      param v: vector2D                      # rule parameters, used as $v
      L:                                     # a side: one item per line
        a [pos = a.pos]
      R:
        a [pos = a.pos + $v]
    end

Grammar (one directive or item per line; blank lines and comments are free)::

    file      := default* rule*
    default   := "dimension" INT | "embedding" NAME ":" ORBIT "->" SORT
    rule      := "rule" NAME NL directive* "end"
    directive := "dimension" INT                 overrides the file default
               | "embedding" NAME ":" ORBIT "->" SORT
                                                 the first one replaces the defaults
               | "param" NAME ":" SORT
               | "hook" NAME+                    one node per connected component of L
               | "doc" STRING
               | "let" NAME "=" TERM             a named term, usable in labels
               | SIDE ":"                        "L:", "K:" or "R:" opens a side
               | item                            inside a side
    item      := nodes [ "[" label (";" label)* "]" ]
               | NAME ("-" INT "-" NAME)+        links: a -0- b -1- c ; a -2- a is a loop
    nodes     := NAME ("," NAME)*                declares nodes (same labels for all)
    label     := NAME "=" TERM                   embedding name = term (parser of
                                                 gmaprewrite.schemes.parser; a bare
                                                 name defined by 'let' is replaced)

K is the common part of L and R (labels kept where L and R carry the same term)
unless a ``K:`` side is written.  Labels that a modeller leaves implicit are added by
:func:`~gmaprewrite.schemes.scheme.complete_labels` (a rule may say ``complete no`` to
switch that off).

Errors are :class:`~gmaprewrite.errors.FileFormatError` with the file, line and column
of the culprit; every position in a message is a file position (a term's syntax error
names where its brackets were opened in the file).  A rule that parses but is not a
valid scheme (Def 7) is reported with every violation, each located at its culprit
(``line`` and ``column`` in its ``details``): for an ill-typed term, the offending
subterm (e.g. the name of an unknown function), inside the ``let`` that wrote it.

Examples
--------
>>> rules = load_rules('''
... rule red_face
...   dimension 2
...   embedding col: <0 1> -> color
...   L:
...     a [col = a.col]
...   R:
...     a [col = red]
... end
... ''')
>>> print(rules["red_face"])
rule red_face (dimension 2; col: ⟨0 1⟩ → color)
  L: a[col = a.col]
  K: a
  R: a[col = red]
>>> load_rules("rule x\n  L:\n    a -7 b\nend\n", source="bad.rules")
Traceback (most recent call last):
...
gmaprewrite.errors.FileFormatError: bad.rules:3:5: cannot read 'a -7 b': write a node list 'a, b [emb = term]' or links 'a -0- b'
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from ..data.algebra import Algebra
from ..data.terms import App, Position, Term
from ..errors import EmbeddingError, FileFormatError, GmapRewriteError, ParseError, Violation
from ..gmap.orbit_type import Embedding
from ..limits import clip, file_size_problem, natural, read_text_file, refuse_long_lines
from ..limits import current as current_limits
from .parser import _parse_located, window
from .scheme import RuleScheme, complete_scheme, scheme_graph
from .terms import _hint

__all__ = ["dump_rules", "load_rules", "load_rules_file", "scheme_to_text"]

_NAME = r"[A-Za-z_][A-Za-z_0-9]*"
_LINK_RE = re.compile(rf"^{_NAME}(\s*-\s*[0-9]{{1,6}}\s*-\s*{_NAME})+$")
_NAME_RE = re.compile(_NAME)
_NODES_RE = re.compile(rf"^({_NAME}(\s*,\s*{_NAME})*)\s*(\[(.*)\])?$")

_Built = TypeVar("_Built")


@dataclass
class _RuleBlock:
    """What every rule-file format reads of one ``rule NAME … end`` block."""

    name: str
    line: int
    dimension: int | None = None
    embeddings: list[Embedding] = field(default_factory=list)
    params: dict[str, str] = field(default_factory=dict)
    hooks: list[str] = field(default_factory=list)
    doc: str = ""
    sides: dict[str, Any] = field(default_factory=dict)
    #: where things are written, ``(line, column)``: ``"rule"`` (the name),
    #: ``"dimension"``, ``("side", S)``, ``("param", p)``, ``("param sort", p)``,
    #: ``("embedding", e)``, ``("hook", h)``
    at: dict[Any, tuple[int, int]] = field(default_factory=dict)


def _strip(line: str) -> str:
    out = []
    quote = None
    for ch in line:
        if quote:
            out.append(ch)
            if ch == quote:
                quote = None
        elif ch in "\"'":
            quote = ch
            out.append(ch)
        elif ch == "#":
            break
        else:
            out.append(ch)
    return "".join(out).rstrip()


def _split_top(text: str, sep: str) -> list[str]:
    out, depth, cur = [], 0, []
    for ch in text:
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        if ch == sep and depth == 0:
            out.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur))
    return out


class _RuleLexer:
    """The line-oriented skeleton of the rule-file formats (``.rules`` here, ``.orules``
    in :mod:`gmaprewrite.orbitrules.text`).

    :meth:`parse` strips comments (``#`` outside quotes), reads the file defaults
    (``dimension``, ``embedding``), the ``rule NAME … end`` blocks, the directives every
    format has (``dimension``, ``embedding``, ``param``, ``hook``, ``doc``) and the side
    headers.  A format says which sides it has (:attr:`sides`; :attr:`refused_sides`
    maps a side it rejects to the message), reads its own directives
    (:meth:`directive`) and side items (:meth:`item`), and names what a rule may hold
    in the unknown-directive error (:attr:`expected`).  Every error is a
    :class:`~gmaprewrite.errors.FileFormatError` at ``source:line:column``.
    """

    rule_type: type[_RuleBlock] = _RuleBlock
    side_type: Callable[[], Any]
    sides = "LKR"
    refused_sides: Mapping[str, str] = {}
    expected: str

    def __init__(self, source: str | None) -> None:
        self.source = source
        self.lines: list[str] = []  # the file's lines, for the snippets of term errors
        #: where the file defaults are written (``"dimension"``, ``("embedding", e)``)
        self.default_at: dict[Any, tuple[int, int]] = {}

    def error(
        self, msg: str, line: int, col: int = 1, violations: Iterable = ()
    ) -> FileFormatError:
        return FileFormatError(msg, path=self.source, line=line, column=col, violations=violations)

    def directive(self, rule: Any, word: str, rest: str, body: str, line: int, col: int) -> bool:
        """Read a directive of this format; ``False`` when ``word`` is none of them."""
        return False

    def item(self, rule: Any, side: str, body: str, line: int, col: int) -> None:
        """Read one item of ``rule.sides[side]``."""
        raise NotImplementedError

    def parse(self, text: str) -> tuple[int | None, list[Embedding], list[Any]]:
        """The file's default dimension and embeddings and its rule blocks."""
        err = self.error
        side_re = re.compile(rf"([{self.sides}{''.join(self.refused_sides)}])\s*:")
        default_dim: int | None = None
        default_embs: list[Embedding] = []
        rules: list[Any] = []
        cur: Any = None
        side: str | None = None
        explicit_embs = False
        too_big = file_size_problem(len(text), rule_file=True)  # a text given directly
        if too_big:
            raise FileFormatError(too_big, path=self.source)
        refuse_long_lines(text, self.source)
        max_size = current_limits().max_rule_size
        size = 0
        self.lines = text.splitlines()
        for lineno, raw in enumerate(self.lines, start=1):
            line = _strip(raw)
            if not line.strip():
                continue
            col = len(line) - len(line.lstrip()) + 1
            body = line.strip()
            word, _, rest = body.partition(" ")
            rest = rest.strip()
            rest_col = col + body.index(rest, len(word)) if rest else col + len(body) + 1
            if cur is None:
                if word == "rule":
                    if not re.fullmatch(_NAME, rest):
                        raise err(
                            f"rule name {clip(rest)!r} must be an identifier (letters, digits, _; "
                            "not starting with a digit)",
                            lineno,
                            rest_col,
                        )
                    cur = self.rule_type(rest, lineno)
                    size = 0
                    cur.at["rule"] = (lineno, rest_col)
                    side = None
                    explicit_embs = False
                    continue
                if word == "dimension":
                    default_dim = self.natural(rest, lineno, rest_col)
                    self.default_at["dimension"] = (lineno, rest_col)
                    continue
                if word == "embedding":
                    emb = self.embedding(rest, lineno, rest_col)
                    self.default_at[("embedding", emb.name)] = (lineno, rest_col)
                    default_embs.append(emb)
                    continue
                raise err(
                    f"expected 'rule NAME', 'dimension N' or 'embedding ...', not {clip(body)!r}",
                    lineno,
                    col,
                )
            if body == "end":
                rules.append(cur)
                cur = None
                continue
            if word == "rule":
                raise err(
                    f"rule {cur.name!r} (line {cur.line}) has no 'end'; close it with 'end' "
                    "before the next rule",
                    lineno,
                    col,
                )
            m_side = side_re.fullmatch(body)
            if m_side:
                if m_side.group(1) in self.refused_sides:
                    raise err(self.refused_sides[m_side.group(1)], lineno, col)
                side = m_side.group(1)
                if side in cur.sides:
                    first = cur.at[("side", side)][0]
                    raise err(
                        f"side {side} of rule {cur.name!r} is given twice (first at line "
                        f"{first}); write all its items under one '{side}:'",
                        lineno,
                        col,
                    )
                cur.sides[side] = self.side_type()
                cur.at[("side", side)] = (lineno, col)
                continue
            if side is not None:
                size += len(_NAME_RE.findall(body.split("[", 1)[0]))
                if size > max_size:
                    raise err(
                        f"rule {cur.name!r} names more than {max_size} nodes in its sides "
                        "(gmaprewrite.limits: max_rule_size)",
                        lineno,
                        col,
                    )
                self.item(cur, side, body, lineno, col)
            elif word == "dimension":
                cur.dimension = self.natural(rest, lineno, rest_col)
                cur.at["dimension"] = (lineno, rest_col)
            elif word == "embedding":
                if not explicit_embs:
                    cur.embeddings = []
                    explicit_embs = True
                emb = self.embedding(rest, lineno, rest_col)
                if ("embedding", emb.name) in cur.at:
                    first = cur.at[("embedding", emb.name)][0]
                    raise err(
                        f"embedding {emb.name!r} of rule {cur.name!r} is declared twice "
                        f"(first at line {first}); keep one declaration",
                        lineno,
                        rest_col,
                    )
                cur.at[("embedding", emb.name)] = (lineno, rest_col)
                cur.embeddings.append(emb)
            elif word == "param":
                self.param(cur, rest, body, lineno, col, rest_col)
            elif word == "hook":
                cur.hooks = []
                for hm in re.finditer(r"[^\s,]+", rest):
                    hcol = rest_col + hm.start()
                    if not re.fullmatch(_NAME, hm.group()):
                        raise err(
                            f"hook {hm.group()!r} is not a node name; write 'hook a' (or "
                            "'hook a b', one node of L per connected component)",
                            lineno,
                            hcol,
                        )
                    cur.hooks.append(hm.group())
                    cur.at.setdefault(("hook", hm.group()), (lineno, hcol))
            elif word == "doc":
                m = re.fullmatch(r"\"(.*)\"|'(.*)'", rest)
                if not m:
                    if rest[:1] in ("'", '"'):
                        raise err(
                            f"the documentation string opened here is not closed; end it "
                            f"with {rest[0]} on the same line",
                            lineno,
                            rest_col,
                        )
                    raise err('write the documentation between quotes: doc "..."', lineno, col)
                cur.doc = m.group(1) if m.group(1) is not None else m.group(2)
            elif not self.directive(cur, word, rest, body, lineno, col):
                raise err(
                    f"unknown directive {word!r} in rule {cur.name!r}; expected {self.expected}",
                    lineno,
                    col,
                )
        if cur is not None:
            raise err(
                f"rule {cur.name!r} (line {cur.line}) has no 'end'; close it with 'end' "
                "after its last item",
                *cur.at["rule"],
            )
        return default_dim, default_embs, rules

    def param(self, rule: Any, rest: str, body: str, line: int, col: int, rest_col: int) -> None:
        """Read ``param NAME: SORT`` (``rest`` starts at column ``rest_col``)."""
        m = re.fullmatch(rf"({_NAME})\s*:\s*({_NAME})", rest)
        if not m:
            raise self.error(
                f"write a parameter as 'param NAME: SORT' (e.g. 'param v: vector2D'), not {clip(body)!r}",
                line,
                rest_col,
            )
        name = m.group(1)
        if name in rule.params:
            first = rule.at[("param", name)][0]
            raise self.error(
                f"parameter {name!r} of rule {rule.name!r} is declared twice (first at line "
                f"{first}); keep one declaration",
                line,
                rest_col,
            )
        rule.params[name] = m.group(2)
        rule.at[("param", name)] = (line, rest_col)
        rule.at[("param sort", name)] = (line, rest_col + m.start(2))

    def load(
        self, text: str, build: Callable[[Any, int | None, list[Embedding]], _Built]
    ) -> dict[str, _Built]:
        """``{name: build(block, default dimension, default embeddings)}`` in file order."""
        default_dim, default_embs, parsed = self.parse(text)
        first: dict[str, int] = {}
        for rt in parsed:
            if rt.name in first:
                raise self.error(
                    f"rule {rt.name!r} is defined twice (first at line {first[rt.name]}); "
                    "rename one of them",
                    *rt.at["rule"],
                )
            first[rt.name] = rt.line
        return {rt.name: build(rt, default_dim, default_embs) for rt in parsed}

    def natural(self, text: str, line: int, col: int) -> int:
        n = natural(text)
        if n is None:
            raise self.error(
                f"expected a dimension (a natural number in ASCII digits), not {clip(text)!r}",
                line,
                col,
            )
        problem = current_limits().dimension_problem(n)
        if problem:
            raise self.error(problem, line, col)
        return n

    def embedding(self, text: str, line: int, col: int) -> Embedding:
        try:
            return Embedding.parse(text)
        except EmbeddingError as exc:
            raise self.error(exc.message, line, col) from None

    @staticmethod
    def links(body: str) -> list[tuple[str, str, int]] | None:
        """The links ``(u, v, i)`` of a chain ``u -i- v -j- w …``; ``None`` if ``body``
        is not one."""
        if not _LINK_RE.match(body):
            return None
        parts = re.split(r"\s*-\s*([0-9]+)\s*-\s*", body)
        return [(parts[k], parts[k + 2], int(parts[k + 1])) for k in range(0, len(parts) - 2, 2)]

    @classmethod
    def located_links(cls, body: str, col: int) -> list[tuple[str, str, int, int, int, int]] | None:
        """:meth:`links` with the columns of each link's ``u``, label and ``v`` (``body``
        starts at column ``col``)."""
        links = cls.links(body)
        if links is None:
            return None
        # a chain reads NAME INT NAME INT NAME …: the columns of those words
        spots = [col + w.start() for w in re.finditer(rf"{_NAME}|[0-9]+", body)]
        return [
            (u, v, i, spots[2 * k], spots[2 * k + 1], spots[2 * k + 2])
            for k, (u, v, i) in enumerate(links)
        ]

    def labels(
        self,
        side: Any,
        names: list[str],
        inner: str,
        open_col: int,
        line: int,
        *,
        what: str = "term",
        nested: bool = False,
        keys: dict[tuple[str, str], tuple[int, int]] | None = None,
    ) -> None:
        """Record ``side.labels[n][emb] = (text, line, col)`` for every ``emb = text`` of
        ``inner`` (the text inside the ``[`` at column ``open_col``) and node ``n``;
        ``nested``: split at the ``;`` outside brackets only.  With ``keys``, record
        there where each ``(n, emb)`` is written, and refuse a second label of ``n``
        for ``emb``."""
        offset = 0
        for part in _split_top(inner, ";") if nested else inner.split(";"):
            piece = part.strip()
            pcol = open_col + 1 + offset + (len(part) - len(part.lstrip()))
            offset += len(part) + 1
            if not piece:
                continue
            lm = re.fullmatch(rf"({_NAME})\s*=\s*(.+)", piece, flags=re.S)
            if not lm:
                raise self.error(
                    f"write a label as 'embedding = {what}', not {clip(piece)!r}", line, pcol
                )
            term_col = pcol + piece.index(lm.group(2))
            for n in names:
                if keys is not None:
                    if (n, lm.group(1)) in keys:
                        first = keys[(n, lm.group(1))][0]
                        raise self.error(
                            f"node {n} already has a {lm.group(1)} label on this side (line "
                            f"{first}); write one label per embedding",
                            line,
                            pcol,
                        )
                    keys[(n, lm.group(1))] = (line, pcol)
                side.labels.setdefault(n, {})[lm.group(1)] = (lm.group(2), line, term_col)

    def dimension(self, rt: _RuleBlock, default_dim: int | None) -> int:
        """The rule's dimension, else the file's."""
        dim = rt.dimension if rt.dimension is not None else default_dim
        if dim is None:
            raise self.error(
                f"rule {rt.name!r} has no dimension; write 'dimension N' in the rule (before "
                "its sides) or at the top of the file",
                *self.rule_at(rt),
            )
        return dim

    def rule_at(self, rt: _RuleBlock) -> tuple[int, int]:
        """Where the name of rule ``rt`` is written."""
        return rt.at.get("rule", (rt.line, 1))

    def embedding_at(self, rt: _RuleBlock, name: str) -> tuple[int, int] | None:
        """Where the embedding ``name`` that rule ``rt`` uses is declared."""
        return rt.at.get(("embedding", name)) or self.default_at.get(("embedding", name))

    def require_sides(self, rt: _RuleBlock) -> None:
        for s in ("L", "R"):
            if s not in rt.sides:
                raise self.error(
                    f"rule {rt.name!r} has no {s} side; write '{s}:' and its items",
                    *self.rule_at(rt),
                )

    def invalid(
        self,
        rt: _RuleBlock,
        what: str,
        exc: GmapRewriteError,
        locate: Callable[[Violation], tuple[int, int] | None] | None = None,
    ) -> FileFormatError:
        """The rule at ``rt`` parsed but is not a valid ``what``; every violation kept.

        ``locate`` says where a violation's culprit is written (``None``: unknown); a
        located violation gets ``line`` and ``column`` details, and the error is at the
        first located one (else at the rule's name)."""
        violations = []
        first = None
        for v in exc.violations:
            where = locate(v) if locate is not None else None
            if where is not None:
                first = first or where
                v = Violation(
                    v.condition,
                    v.message,
                    v.elements,
                    v.clause,
                    (*v.details, ("line", where[0]), ("column", where[1])),
                )
            violations.append(v)
        return self.error(
            f"rule {rt.name!r} is not a valid {what}: {exc.message}",
            *(first or self.rule_at(rt)),
            violations=violations,
        )

    def snippet(self, line: int, col: int) -> str | None:
        """Line ``line`` of the file with a caret under column ``col``."""
        if not 1 <= line <= len(self.lines):
            return None
        text, col = window(self.lines[line - 1], col)
        pad = "".join("\t" if ch == "\t" else " " for ch in text[: col - 1])
        return f"  {text}\n  {pad}^"

    def term_error(
        self, exc: ParseError, line: int, col: int, *, first_line: bool = False
    ) -> FileFormatError:
        """``exc``, raised on a term written at ``line:col`` of the file, with every
        position it names moved into the file; the snippet shows the file's line
        (``first_line``: no snippet)."""
        moved = exc.relocated(line, col)
        msg = moved.reason
        snip = None if first_line else self.snippet(moved.line, moved.column)
        return self.error(msg + (f"\n{snip}" if snip else ""), moved.line, moved.column)


def _read_rule_file(path: str | Path) -> tuple[str, str]:
    """The text of a rule file and its name for error messages."""
    p = Path(path)
    try:
        text = read_text_file(p, rule_file=True)  # limits.max_rule_file_bytes
    except OSError as exc:
        raise FileFormatError(f"cannot read the rule file: {exc.strerror}", path=str(p)) from None
    return text, str(p)


def _text_head(
    name: str,
    doc: str,
    dimension: int,
    embeddings: Iterable[Embedding],
    params: Mapping[str, str],
    between: Iterable[str] = (),
) -> list[str]:
    """The first lines of a rule's text, up to its parameters (``between`` goes after
    the embeddings)."""
    lines = [f"rule {name}"]
    if doc:
        lines.append(f'  doc "{doc}"')
    lines.append(f"  dimension {dimension}")
    for e in embeddings:
        lines.append(f"  embedding {e.name}: {e.orbit.ascii()} -> {e.sort}")
    lines.extend(between)
    for p, s in params.items():
        lines.append(f"  param {p}: {s}")
    return lines


@dataclass
class _Side:
    nodes: list[str] = field(default_factory=list)
    links: list[tuple[str, str, int]] = field(default_factory=list)
    labels: dict[str, dict[str, tuple[str, int, int]]] = field(default_factory=dict)
    node_at: dict[str, tuple[int, int]] = field(default_factory=dict)  # first mention
    link_at: list[tuple[int, int]] = field(default_factory=list)  # of each link's label
    key_at: dict[tuple[str, str], tuple[int, int]] = field(default_factory=dict)


@dataclass
class _RuleText(_RuleBlock):
    complete: bool = True
    lets: dict[str, tuple[str, int, int]] = field(default_factory=dict)


#: a term as written in the file: the term, where each of its positions is written
#: (``Term.positions()`` → ``(line, column)``) and where it starts
_Located = tuple[Term, dict[Position, tuple[int, int]], tuple[int, int]]


def _replace_lets(term: Term, lets: Mapping[str, Term]) -> Term:
    if isinstance(term, App) and not term.args and term.name in lets:
        return lets[term.name]
    kids = term.children()
    if not kids:
        return term
    return term.with_children(tuple(_replace_lets(k, lets) for k in kids))


def _read_term(
    text: str, line: int, col: int, lets: Mapping[str, _Located], rt: _RuleText, lexer: _RuleLexer
) -> _Located:
    """The term ``text`` written at ``line:col``, its names defined by ``let`` replaced
    (their subterms located at the ``let``)."""
    try:
        raw, at, start = _parse_located(text, params=rt.params)
    except ParseError as exc:
        raise lexer.term_error(exc, line, col) from None

    def filed(ln: int, cn: int) -> tuple[int, int]:
        return (line + ln - 1, col + cn - 1 if ln == 1 else cn)

    where: dict[Position, tuple[int, int]] = {}

    def walk(t: Term, p: Position) -> None:
        if isinstance(t, App) and not t.args and t.name in lets:
            _, let_at, _ = lets[t.name]
            where.update({p + q: w for q, w in let_at.items()})
            where.setdefault(p, filed(*at[p]))
            return
        if p in at:
            where[p] = filed(*at[p])
        for k, c in enumerate(t.children()):
            walk(c, (*p, k))

    walk(raw, ())
    return _replace_lets(raw, {n: t for n, (t, _, _) in lets.items()}), where, filed(*start)


def _term_at(located: _Located, sub: Term | None) -> tuple[int, int]:
    """Where ``sub`` (its first occurrence; ``None``: the whole term) is written."""
    term, where, start = located
    if sub is not None:
        for p in term.positions():
            if p in where and term.at(p) == sub:
                return where[p]
    return start


class _RulesLexer(_RuleLexer):
    """The ``.rules`` format: sides L, K, R; ``complete`` and ``let``; node lists."""

    rule_type = _RuleText
    side_type = _Side
    expected = "dimension, embedding, param, hook, doc, let, complete, 'L:', 'K:' or 'R:'"

    def directive(
        self, rule: _RuleText, word: str, rest: str, body: str, line: int, col: int
    ) -> bool:
        rest_col = col + body.index(rest, len(word)) if rest else col + len(body) + 1
        if word == "complete":
            if rest not in ("yes", "no"):
                raise self.error(
                    f"write 'complete yes' or 'complete no', not {clip(body)!r}", line, rest_col
                )
            rule.complete = rest == "yes"
        elif word == "let":
            m = re.fullmatch(rf"({_NAME})\s*=\s*(.+)", rest)
            if not m:
                raise self.error(
                    f"write a named term as 'let NAME = TERM', not {clip(body)!r}", line, rest_col
                )
            if m.group(1) in rule.lets:
                raise self.error(
                    f"{m.group(1)!r} is defined twice by 'let' (first at line "
                    f"{rule.lets[m.group(1)][1]}); give the second term another name",
                    line,
                    rest_col,
                )
            rule.lets[m.group(1)] = (m.group(2), line, rest_col + m.start(2))
        else:
            return False
        return True

    def item(self, rule: _RuleText, side: str, body: str, line: int, col: int) -> None:
        sd: _Side = rule.sides[side]
        links = self.located_links(body, col)
        if links is not None:
            for u, v, i, ucol, icol, vcol in links:
                for x, xcol in ((u, ucol), (v, vcol)):
                    if x not in sd.nodes:
                        sd.nodes.append(x)
                    sd.node_at.setdefault(x, (line, xcol))
                sd.links.append((u, v, i))
                sd.link_at.append((line, icol))
            return
        m = _NODES_RE.match(body)
        if not m:
            raise self.error(
                f"cannot read {clip(body)!r}: write a node list 'a, b [emb = term]' or links 'a -0- b'",
                line,
                col,
            )
        names = []
        for w in re.finditer(_NAME, m.group(1)):
            n = w.group()
            names.append(n)
            if n not in sd.nodes:
                sd.nodes.append(n)
            sd.node_at.setdefault(n, (line, col + w.start()))
        if m.group(3) is not None:
            self.labels(sd, names, m.group(4), col + body.index("["), line, keys=sd.key_at)


def _build(
    rt: _RuleText,
    default_dim: int | None,
    default_embs: list[Embedding],
    algebra: Algebra,
    lexer: _RulesLexer,
) -> RuleScheme:
    err = lexer.error
    dim = lexer.dimension(rt, default_dim)
    embs = rt.embeddings or list(default_embs)
    lexer.require_sides(rt)
    sig = algebra.signature
    for p, sort in rt.params.items():
        if not sig.has_sort(sort):
            raise err(
                f"parameter ${p} has the sort {sort!r}, which the algebra does not declare"
                f"{_hint(sort, sig.sorts)}; use one of its sorts ({', '.join(sig.sorts)})",
                *rt.at[("param sort", p)],
            )
    for e in embs:
        if not sig.has_sort(e.sort):
            raise err(
                f"embedding {e} has the sort {e.sort!r}, which the algebra does not declare"
                f"{_hint(e.sort, sig.sorts)}; use one of its sorts ({', '.join(sig.sorts)})",
                *(lexer.embedding_at(rt, e.name) or lexer.rule_at(rt)),
            )

    lets: dict[str, _Located] = {}
    for name, (text, line, col) in rt.lets.items():
        lets[name] = _read_term(text, line, col, lets, rt, lexer)
    written: dict[tuple[str, str, str], _Located] = {}  # (side, node, embedding) -> term
    graphs = {}
    for s, sd in rt.sides.items():
        for (u, v, i), where in zip(sd.links, sd.link_at):
            if i > dim:
                raise err(
                    f"link {u} -{i}- {v} has label {i}; links of a {dim}-rule are labelled "
                    f"0..{dim}",
                    *where,
                )
        labels: dict[str, dict[str, Term]] = {}
        for n, kinds in sd.labels.items():
            for k, (t, ln, cn) in kinds.items():
                written[(s, n, k)] = _read_term(t, ln, cn, lets, rt, lexer)
                labels.setdefault(n, {})[k] = written[(s, n, k)][0]
        try:
            graphs[s] = scheme_graph(dim, sd.nodes, sd.links, labels, params=rt.params)
        except GmapRewriteError as exc:
            raise err(f"rule {rt.name!r}, side {s}: {exc.message}", *rt.at[("side", s)]) from None

    def locate(v: Violation) -> tuple[int, int] | None:
        d = dict(v.details)
        side, emb, node = d.get("side"), d.get("embedding"), (v.elements or (None,))[0]
        if v.condition == "hooks" and ("hook", node) in rt.at:
            return rt.at[("hook", node)]
        if emb is not None and side is None:
            return lexer.embedding_at(rt, emb)
        if emb is not None and isinstance(node, str):
            if v.condition == "Def 7 labels" and (node, emb) in rt.sides[side].key_at:
                return rt.sides[side].key_at[(node, emb)]
            # a label of K left out of the file is the common label of L and R
            for s in (side, "L", "R"):
                if (s, node, emb) in written:
                    return _term_at(written[(s, node, emb)], d.get("subterm"))
        sides = [side] if side in rt.sides else list(rt.sides)
        for s in sides:
            for x in v.elements:
                if isinstance(x, str) and x in rt.sides[s].node_at:
                    return rt.sides[s].node_at[x]
        return None

    try:
        if "K" in rt.sides:
            scheme = RuleScheme(
                rt.name,
                dim,
                tuple(embs),
                graphs["L"],
                graphs["K"],
                graphs["R"],
                algebra,
                rt.params,
                tuple(rt.hooks),
                rt.doc,
            )
            return complete_scheme(scheme) if rt.complete else scheme
        return RuleScheme.from_sides(
            rt.name,
            dim,
            embs,
            graphs["L"],
            graphs["R"],
            algebra,
            params=rt.params,
            hooks=rt.hooks,
            doc=rt.doc,
            complete=rt.complete,
        )
    except GmapRewriteError as exc:
        if not exc.violations and rt.hooks and "hook" in exc.message:
            raise err(
                f"rule {rt.name!r} is not a valid rule scheme: {exc.message}",
                *rt.at[("hook", rt.hooks[0])],
            ) from None
        raise lexer.invalid(rt, "rule scheme", exc, locate) from None


def load_rules(
    text: str, *, algebra: Algebra | None = None, source: str | None = None
) -> dict[str, RuleScheme]:
    """Parse a rule file's text into ``{name: RuleScheme}`` (in file order).

    Parameters
    ----------
    algebra
        The user algebra; default the paper's (:data:`gmaprewrite.data.PAPER_ALGEBRA`).
    source
        The file name used in error messages.

    Examples
    --------
    >>> rules = load_rules('''
    ... dimension 2
    ... embedding col: <0 1> -> color
    ... rule blue_face
    ...   L:
    ...     a [col = a.col]
    ...   R:
    ...     a [col = blue]
    ... end''')
    >>> print(rules["blue_face"])
    rule blue_face (dimension 2; col: ⟨0 1⟩ → color)
      L: a[col = a.col]
      K: a
      R: a[col = blue]
    """
    if algebra is None:
        from ..data.paper import PAPER_ALGEBRA

        algebra = PAPER_ALGEBRA
    lexer = _RulesLexer(source)
    return lexer.load(text, lambda rt, dim, embs: _build(rt, dim, embs, algebra, lexer))


def load_rules_file(path: str | Path, *, algebra: Algebra | None = None) -> dict[str, RuleScheme]:
    """Read a ``.rules`` file (see :func:`load_rules`).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import LIBRARY_DIR
    >>> rules = load_rules_file(LIBRARY_DIR / "paper.rules")
    >>> list(rules)[:4]
    ['translate_vertex', 'red_face', 'propagate_color', 'fold_edge']
    >>> load_rules_file(LIBRARY_DIR / "missing.rules")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: ...missing.rules: cannot read the rule file: ...
    """
    text, source = _read_rule_file(path)
    return load_rules(text, algebra=algebra, source=source)


def _fmt_node(v: Any) -> str:
    return str(v)


def scheme_to_text(scheme: RuleScheme) -> str:
    """The rule file text of one scheme (K written explicitly, terms in ASCII).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> print(scheme_to_text(load_library()["red_face"]))
    rule red_face
      doc "Colour the face of a in red (paper Fig 41b)."
      dimension 2
      embedding col: <0 1> -> color
      hook a
      complete no
      L:
        a [col = a.col]
      K:
        a
      R:
        a [col = red]
    end
    """
    lines = _text_head(scheme.name, scheme.doc, scheme.dimension, scheme.embeddings, scheme.params)
    if scheme.hooks:
        lines.append("  hook " + " ".join(map(_fmt_node, scheme.hooks)))
    lines.append("  complete no")
    for side, G in (("L", scheme.L), ("K", scheme.K), ("R", scheme.R)):
        lines.append(f"  {side}:")
        for v, lab in G.node_items():
            if lab:
                inner = "; ".join(f"{k} = {t.to_text()}" for k, t in lab.items())
                lines.append(f"    {_fmt_node(v)} [{inner}]")
            else:
                lines.append(f"    {_fmt_node(v)}")
        for _, s, t, i, _ in G.links():
            lines.append(f"    {_fmt_node(s)} -{i}- {_fmt_node(t)}")
    lines.append("end")
    return "\n".join(lines) + "\n"


def dump_rules(schemes: Iterable[RuleScheme]) -> str:
    """A rule file holding every scheme (round-trips through :func:`load_rules`).

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> text = dump_rules([lib["red_face"], lib["fold_edge"]])
    >>> list(load_rules(text)), load_rules(text)["fold_edge"] == lib["fold_edge"]
    (['red_face', 'fold_edge'], True)
    """
    return "\n".join(scheme_to_text(s) for s in schemes)

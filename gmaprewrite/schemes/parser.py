r"""Text syntax of node-variable terms (Def 7), in the paper's notation and in ASCII.

Grammar (whitespace, including newlines, is free between tokens)::

    term      := sum
    sum       := product (("+" | "-") product)*              left-associative
    product   := unary (("*" | "/") unary)*                  left-associative
    unary     := "-" NUMBER                                  a negative number literal
               | "-" unary                                   negation  App("-", (t,))
               | primary
    primary   := NUMBER                                      Const(n, number_sort)
               | "$" NAME                                    rule parameter  Param
               | "(" term ")"
               | NAME "(" [term ("," term)*] ")"             function application  App
               | NAME ORBIT "(" node ")"                     collect  π⟨o′⟩(v)
               | NAME step+                                  node access: a.α2.α1.pos
               | NAME                                        a declared variable (Var),
                                                             else a named constant (red)
    node      := NAME ("." ALPHA | "@" DIGITS)*              a node variable and αi steps
    step      := "." ALPHA | "@" DIGITS | "." NAME           the label access .π ends it
    ALPHA     := ("α" | "a" | "alpha") DIGITS                α2, a2, alpha2 all mean α2
    ORBIT     := ("⟨" | "〈" | "<") dims ("⟩" | "〉" | ">")
    dims      := (DIGITS ("," | " ")*)*                      ⟨0 1⟩, <0,1>, <01>, <>
    NUMBER    := DIGITS ["." DIGITS] [("e" | "E") ["+" | "-"] DIGITS]
    NAME      := a Python identifier (letters include α, π …)

Resolution of names, without any context:

- ``NAME`` directly before ``.`` or ``@`` or inside a collect is a **node variable**
  (``a.pos``, ``pos⟨0 1⟩(a)``) — the node names of L;
- after a ``.``, a name of the form α\ *i*, a\ *i*, alpha\ *i* is the **neighbour**
  operator; any other name is the **embedding** read (and ends the chain);
- ``$v`` is the **rule parameter** v; its sort comes from ``params={"v": sort}`` when
  given (otherwise ``Param("v", None)``, resolved by :func:`~.terms.check_term`);
- a bare ``NAME`` elsewhere is a declared data **variable** (``variables={"x": sort}``)
  or else a **named constant**, i.e. the 0-ary application ``App("red", ())``;
- numbers are ``Const`` of sort *number_sort* (``"real"``); an integer literal gives an
  ``int``, a literal with ``.`` or an exponent a ``float``;
- inside an orbit type, a single run of several digits with no separator is read
  digit by digit, as the paper writes ⟨01⟩; write ``<10,>`` for the lone dimension 10.

``str(t)`` (paper: ``α``, ``⟨⟩``) and ``t.to_text()`` (ASCII: ``a``, ``<>``) both parse
back to ``t`` (given the same *variables* and *params*), for every term whose constants
are numbers (ints, finite floats).  Jerboa's ``e@2`` for ``e.α2`` is accepted.

Examples
--------
>>> t = parse_term("a.pos + vec(bary(pos<0 1>(a)), a.pos) / 2")
>>> print(t)
a.pos + vec(bary(pos⟨0 1⟩(a)), a.pos) / 2
>>> parse_term("mix(e.col, e.α2.col)") == parse_term("mix(e.col, e.a2.col)")
True
>>> parse_term("a.pos + $v", params={"v": "vector2D"}).args[1]
Param(name='v', sort='vector2D')
>>> parse_term("mix(e.col,\n  e.α2.col")
Traceback (most recent call last):
...
gmaprewrite.errors.ParseError: 2:11: expected ',' or ')' in the arguments of mix(…) opened at 1:4, but the text ends
    e.α2.col
            ^
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..data.signature import Sort, as_sort
from ..data.terms import App, Const, Position, Term, Var
from ..errors import ParseError, TermError
from ..gmap.orbit_type import OrbitType
from ..limits import clip
from ..limits import current as current_limits
from .terms import Collect, LabelOf, Neighbour, NodeVar, Param, is_alpha_name

__all__ = ["parse_term", "tokenize"]


@dataclass(frozen=True)
class Token:
    """A lexical token with its 1-based position."""

    kind: str  # NUMBER NAME PARAM OP LPAREN RPAREN COMMA DOT AT LANGLE RANGLE EOF
    text: str
    line: int
    column: int
    offset: int


_TOKEN_RE = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<NUMBER>[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)
  | (?P<PARAM>\$[^\W\d]\w*)
  | (?P<NAME>[^\W\d]\w*)
  | (?P<OP>[-+*/])
  | (?P<LPAREN>\()
  | (?P<RPAREN>\))
  | (?P<COMMA>,)
  | (?P<DOT>\.)
  | (?P<AT>@)
  | (?P<LANGLE>[<⟨〈〈])
  | (?P<RANGLE>[>⟩〉〉])
    """,
    re.VERBOSE,
)

_DESCRIBE = {
    "NUMBER": "a number",
    "NAME": "a name",
    "PARAM": "a parameter",
    "OP": "an operator",
    "LPAREN": "'('",
    "RPAREN": "')'",
    "COMMA": "','",
    "DOT": "'.'",
    "AT": "'@'",
    "LANGLE": "'⟨'",
    "RANGLE": "'⟩'",
    "EOF": "the end of the text",
}


def window(line: str, col: int, width: int = 100) -> tuple[str, int]:
    """At most about *width* characters of *line* around column *col* (``…`` marks a
    cut), and the column of *col* in that text: long lines are not echoed whole.

    Examples
    --------
    >>> window("short", 3)
    ('short', 3)
    >>> text, c = window("x" * 1000 + "!" + "y" * 1000, 1001)
    >>> len(text) < 120, text[c - 1]
    (True, '!')
    """
    if len(line) <= width:
        return line, col
    lo = max(0, col - 1 - width // 2)
    hi = min(len(line), lo + width)
    head = "…" if lo > 0 else ""
    return head + line[lo:hi] + ("…" if hi < len(line) else ""), col - lo + len(head)


class _Source:
    def __init__(self, text: str, source: str | None) -> None:
        self.text = text
        self.source = source
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def where(self, offset: int) -> tuple[int, int]:
        line = 0
        for k, start in enumerate(self.line_starts):
            if start <= offset:
                line = k
            else:
                break
        return line + 1, offset - self.line_starts[line] + 1

    def error(self, message: str, offset: int, related: tuple[int, ...] = ()) -> ParseError:
        """The error at ``offset``; with ``related`` offsets, ``{0}``, ``{1}`` … in
        ``message`` name their positions (see :class:`~gmaprewrite.errors.ParseError`)."""
        line, col = self.where(offset)
        start = self.line_starts[line - 1]
        end = self.text.find("\n", start)
        src_line, ccol = window(self.text[start : end if end >= 0 else len(self.text)], col)
        caret = " " * (ccol - 1) + "^"
        return ParseError(
            message,
            line=line,
            column=col,
            source=self.source,
            snippet=f"  {src_line}\n  {caret}",
            related=[self.where(o) for o in related],
        )


def tokenize(text: str, *, source: str | None = None) -> list[Token]:
    """Split *text* into tokens (the last one is ``EOF``).

    Examples
    --------
    >>> [t.kind for t in tokenize("a.α2 + $v")]
    ['NAME', 'DOT', 'NAME', 'OP', 'PARAM', 'EOF']
    """
    src = _Source(text, source)
    return _tokenize(src)


def _tokenize(src: _Source) -> list[Token]:
    out: list[Token] = []
    pos = 0
    text = src.text
    while pos < len(text):
        m = _TOKEN_RE.match(text, pos)
        if m is None:
            ch = text[pos]
            hint = ""
            if ch == "$":
                hint = "; a parameter is '$' directly followed by a name, e.g. $v"
            raise src.error(
                f"unexpected character {ch!r}{hint}; terms use names, numbers, $parameters, "
                "+ - * /, parentheses, commas, '.', and ⟨ ⟩ or < > around orbit types",
                pos,
            )
        kind = m.lastgroup
        assert kind is not None
        if kind != "ws":
            line, col = src.where(pos)
            out.append(Token(kind, m.group(), line, col, pos))
        pos = m.end()
    line, col = src.where(len(text))
    out.append(Token("EOF", "", line, col, len(text)))
    return out


class _Parser:
    def __init__(
        self,
        src: _Source,
        variables: Mapping[str, Sort],
        params: Mapping[str, Sort],
        number_sort: Sort,
    ) -> None:
        self.src = src
        self.tokens = _tokenize(src)
        self.k = 0
        self.variables = variables
        self.params = params
        self.number_sort = number_sort
        self.anchors: dict[int, int] = {}  # id(term) -> offset of the token that built it
        self.depths: dict[int, int] = {}  # id(term) -> its depth (a leaf is 1)
        self.level = 0  # recursion depth of sum() / unary minus
        self.max_nesting = current_limits().max_nesting

    # -- token helpers ------------------------------------------------------------------
    @property
    def tok(self) -> Token:
        return self.tokens[self.k]

    def peek(self, n: int = 1) -> Token:
        return self.tokens[min(self.k + n, len(self.tokens) - 1)]

    def advance(self) -> Token:
        t = self.tok
        if t.kind != "EOF":
            self.k += 1
        return t

    def describe(self, t: Token) -> str:
        if t.kind == "EOF":
            return "the text ends"
        return f"found {clip(t.text, 60)!r}"

    def error(
        self, message: str, t: Token | None = None, related: tuple[Token, ...] = ()
    ) -> ParseError:
        t = t or self.tok
        return self.src.error(message, t.offset, tuple(r.offset for r in related))

    def at(self, term: Term, tok: Token) -> Term:
        """Record that ``term`` was built at ``tok`` (see :func:`_parse_located`); refuse
        a term deeper than the nesting limit (:mod:`gmaprewrite.limits`) there."""
        self.anchors[id(term)] = tok.offset
        depth = 1 + max((self.depths.get(id(c), 1) for c in term.children()), default=0)
        if depth > self.max_nesting:
            raise self.too_deep(tok)
        self.depths[id(term)] = depth
        return term

    def too_deep(self, tok: Token) -> ParseError:
        return self.error(
            f"the term nests deeper than {self.max_nesting} levels here (brackets, signs, "
            "operators or .αi steps); gmaprewrite.limits.limits(max_nesting=...) raises the limit",
            tok,
        )

    def nest(self) -> None:
        """Enter one level of recursion (a bracket or a sign); refused past the limit."""
        self.level += 1
        if self.level > self.max_nesting:
            raise self.too_deep(self.tok)

    def expect(self, kind: str, context: str) -> Token:
        if self.tok.kind != kind:
            raise self.error(f"expected {_DESCRIBE[kind]} {context}, but {self.describe(self.tok)}")
        return self.advance()

    # -- grammar ------------------------------------------------------------------------
    def parse(self) -> Term:
        if self.tok.kind == "EOF":
            raise self.error("empty term: write a term such as a.pos or mix(a.col, b.col)")
        t = self.sum()
        if self.tok.kind != "EOF":
            raise self.error(
                f"unexpected {clip(self.tok.text, 60)!r} after the complete term "
                f"{clip(str(t), 80)}; "
                "is an operator or a comma missing?"
            )
        return t

    def sum(self) -> Term:
        self.nest()
        left = self.product()
        while self.tok.kind == "OP" and self.tok.text in "+-":
            op = self.advance()
            left = self.at(App(op.text, (left, self.product())), op)
        self.level -= 1
        return left

    def product(self) -> Term:
        left = self.unary()
        while self.tok.kind == "OP" and self.tok.text in "*/":
            op = self.advance()
            left = self.at(App(op.text, (left, self.unary())), op)
        return left

    def unary(self) -> Term:
        if self.tok.kind == "OP" and self.tok.text == "-":
            minus = self.advance()
            if self.tok.kind == "NUMBER":
                return self.at(self.number(negative=True), minus)
            self.nest()
            inner = self.unary()
            self.level -= 1
            return self.at(App("-", (inner,)), minus)
        return self.primary()

    def number(self, negative: bool = False) -> Term:
        t = self.advance()
        text = ("-" if negative else "") + t.text
        lim = current_limits()
        if len(t.text) > lim.max_digits:
            raise self.error(
                f"the number has {len(t.text)} characters, above the limit {lim.max_digits} "
                "(gmaprewrite.limits)",
                t,
            )
        value: int | float = float(text) if any(c in t.text for c in ".eE") else int(text)
        if isinstance(value, float) and not math.isfinite(value) and not lim.allow_nonfinite:
            raise self.error(
                f"the number {clip(t.text, 40)} is not a finite float (it reads as {value}); "
                "write a smaller constant",
                t,
            )
        return self.at(Const(value, self.number_sort), t)

    def no_step_on_value(self, value: Term) -> Term:
        if self.tok.kind in ("DOT", "AT"):
            raise self.error(
                f"{self.tok.text!r} follows the value {value}; only nodes have .αi and .π "
                "(write the node first, e.g. a.α2.col)"
            )
        return value

    def primary(self) -> Term:
        t = self.tok
        if t.kind == "NUMBER":
            return self.number()
        if t.kind == "PARAM":
            self.advance()
            name = t.text[1:]
            return self.at(Param(name, self.params.get(name)), t)
        if t.kind == "LPAREN":
            self.advance()
            inner = self.sum()
            if self.tok.kind != "RPAREN":
                raise self.error(
                    f"expected ')' to close the '(' opened at {{0}}, "
                    f"but {_esc(self.describe(self.tok))}",
                    related=(t,),
                )
            self.advance()
            return self.no_step_on_value(inner)
        if t.kind == "NAME":
            return self.named()
        if t.kind == "EOF":
            raise self.error("the text ends where a term was expected")
        if t.kind == "OP":
            raise self.error(
                f"the operator {t.text!r} needs a term on its left; write e.g. x {t.text} y"
            )
        raise self.error(f"expected a term, but {self.describe(t)}")

    def named(self) -> Term:
        name_tok = self.advance()
        name = name_tok.text
        nxt = self.tok
        if nxt.kind == "LPAREN":
            self.advance()
            args: list[Term] = []
            if self.tok.kind != "RPAREN":
                args.append(self.sum())
                while self.tok.kind == "COMMA":
                    self.advance()
                    args.append(self.sum())
            if self.tok.kind != "RPAREN":
                raise self.error(
                    f"expected ',' or ')' in the arguments of {name}(…) opened at "
                    f"{{0}}, but {_esc(self.describe(self.tok))}",
                    related=(nxt,),
                )
            self.advance()
            try:
                app = self.at(App(name, tuple(args)), name_tok)
            except TermError as exc:
                raise self.error(exc.message, name_tok) from None
            return self.no_step_on_value(app)
        if nxt.kind == "LANGLE":
            orbit = self.orbit()
            open_tok = self.expect("LPAREN", f"after the orbit type of the collect {name}{orbit}")
            node = self.node(context=f"the collect {name}{orbit}(…)")
            if self.tok.kind != "RPAREN":
                raise self.error(
                    f"expected ')' to close the collect {name}{orbit}( opened at "
                    f"{{0}}, but {_esc(self.describe(self.tok))}",
                    related=(open_tok,),
                )
            self.advance()
            return self.no_step_on_value(self.at(Collect(name, orbit, node), name_tok))
        if nxt.kind in ("DOT", "AT"):
            return self.access(self.at(NodeVar(name), name_tok))
        if name in self.variables:
            return self.at(Var(name, self.variables[name]), name_tok)
        return self.at(App(name, ()), name_tok)

    def orbit(self) -> OrbitType:
        open_tok = self.advance()
        parts: list[Token] = []
        separated = False
        while self.tok.kind in ("NUMBER", "COMMA"):
            tk = self.advance()
            if tk.kind == "COMMA":
                separated = True
                continue
            if not tk.text.isdigit():
                raise self.error(
                    f"{tk.text!r} is not a dimension; an orbit type lists natural numbers, "
                    "e.g. ⟨0 1⟩",
                    tk,
                )
            parts.append(tk)
        if self.tok.kind != "RANGLE":
            raise self.error(
                "expected a dimension or the closing bracket of the orbit type opened at "
                f"{{0}}, but {_esc(self.describe(self.tok))}",
                related=(open_tok,),
            )
        self.advance()
        for tk in parts:
            if not separated and len(parts) == 1:
                break  # ⟨012⟩: one digit per dimension
            if len(tk.text) > 6:  # no dimension needs more digits (the cap is far below)
                raise self.error(
                    f"an orbit-type dimension of {len(tk.text)} digits: dimensions are small "
                    "integers, e.g. ⟨0 1⟩",
                    tk,
                )
        if len(parts) == 1 and not separated and len(parts[0].text) > 1:
            return OrbitType(int(c) for c in parts[0].text)
        return OrbitType(int(p.text) for p in parts)

    def step(self, node: Term) -> Term | None:
        """One ``.αi`` / ``@i`` step on *node*; ``None`` when the next step is ``.π``."""
        if self.tok.kind == "AT":
            self.advance()
            tk = self.tok
            if tk.kind != "NUMBER" or not tk.text.isdigit():
                raise self.error(
                    f"expected a dimension after '@' (e@2 is e.α2), but {self.describe(tk)}"
                )
            self.advance()
            return self.at(Neighbour(node, int(tk.text)), tk)
        if self.tok.kind == "DOT":
            nxt = self.peek()
            if nxt.kind != "NAME":
                raise self.error(
                    f"expected αi or an embedding name after '{node}.', but {self.describe(nxt)}",
                    nxt,
                )
            i = is_alpha_name(nxt.text)
            if i is None:
                return None
            self.advance()
            self.advance()
            return self.at(Neighbour(node, i), nxt)
        return None

    def access(self, node: Term) -> Term:
        while True:
            nxt = self.step(node)
            if nxt is None:
                break
            node = nxt
        if self.tok.kind == "DOT":
            self.advance()
            emb = self.advance()
            t = self.at(LabelOf(node, emb.text), emb)
            if self.tok.kind in ("DOT", "AT"):
                raise self.error(
                    f"{t} is a label (a value), not a node: no '.' or '@' may follow it; "
                    "write the αi steps before the embedding, e.g. a.α2.col"
                )
            return t
        return node

    def node(self, context: str) -> Term:
        tk = self.tok
        if tk.kind != "NAME":
            raise self.error(
                f"expected a node (a node variable of L) as the argument of {context}, but "
                f"{self.describe(tk)}"
            )
        self.advance()
        node: Term = self.at(NodeVar(tk.text), tk)
        while True:
            nxt = self.step(node)
            if nxt is None:
                break
            node = nxt
        if self.tok.kind == "DOT":
            emb = self.peek()
            raise self.error(
                f"the argument of {context} must be a node (a node variable and .αi steps), "
                f"not the label access {node}.{emb.text}",
                emb,
            )
        return node


def _esc(text: str) -> str:
    """``text`` inside a message with ``{0}`` position fields (braces doubled)."""
    return text.replace("{", "{{").replace("}", "}}")


def _parse_located(
    text: str, *, params: Mapping[str, Sort | str] | None = None
) -> tuple[Term, dict[Position, tuple[int, int]], tuple[int, int]]:
    """``parse_term(text, params=params)``, where each position of the term (a tuple of
    child indices, :meth:`~gmaprewrite.data.terms.Term.positions`) is written in
    ``text``, and where the term starts (``(line, column)``, 1-based).

    A subterm is located at the token that builds it: a function's or a collect's
    name, an operator, the ``αi`` of a step, the embedding name of a label read, the
    node name, the number or the ``$parameter``.

    Examples
    --------
    >>> t, at, start = _parse_located("mix(a.col, a.α3.col)")
    >>> at[()], at[(1,)], at[(1, 0)], at[(1, 0, 0)], start
    ((1, 1), (1, 17), (1, 14), (1, 12), (1, 1))
    """
    ps = {k: as_sort(s) for k, s in (params or {}).items()}
    src = _Source(text, None)
    parser = _Parser(src, {}, ps, as_sort("real"))
    term = parser.parse()
    located = {}
    for p in term.positions():
        off = parser.anchors.get(id(term.at(p)))
        if off is not None:
            located[p] = src.where(off)
    return term, located, (parser.tokens[0].line, parser.tokens[0].column)


def parse_term(
    text: str,
    *,
    variables: Mapping[str, Sort | str] | None = None,
    params: Mapping[str, Sort | str] | None = None,
    number_sort: Sort | str = "real",
    source: str | None = None,
) -> Term:
    """Parse a node-variable term (grammar in the module docstring).

    Parameters
    ----------
    text
        The term, in the paper's notation or in ASCII.
    variables
        Data variables ``{name: sort}``: bare names listed here parse as ``Var``.
    params
        Rule parameter sorts ``{name: sort}`` given to ``$name`` parameters.
    number_sort
        The sort of number literals.
    source
        A file name or label used in error messages.

    Raises
    ------
    ParseError
        With the 1-based line and column, the problem and a hint.

    Examples
    --------
    >>> print(parse_term("e.a2.col"), parse_term("-x * 2", variables={"x": "real"}))
    e.α2.col -x * 2
    >>> parse_term("a..pos")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.ParseError: 1:3: expected αi or an embedding name after 'a.', but found '.'
      a..pos
        ^
    """
    if not isinstance(text, str):
        raise ParseError(f"a term text must be a str, not {type(text).__name__}", line=1, column=1)
    vs = {k: as_sort(s) for k, s in (variables or {}).items()}
    ps = {k: as_sort(s) for k, s in (params or {}).items()}
    parser = _Parser(_Source(text, source), vs, ps, as_sort(number_sort))
    return parser.parse()

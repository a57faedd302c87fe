"""Embedding expressions of orbit-variable rules: Ω_Map terms (Def 7) plus *gathers*.

The expressions of an orbit rule are the node-variable terms of
:mod:`gmaprewrite.schemes.terms` (``n0.pos``, ``bary(pos<0 1>(n0))``,
``mix(n0.col, n0.α2.col)``), evaluated **per matched dart**: node variable ``b``
stands for the copy of the hook orbit's dart x in L node b.  One constructor is added:

``gather<o′ | s>(v, t)`` (:class:`Gather`)
    the multiset of the values of the term *t* at one dart of each ⟨o′ ∩ s⟩-class of
    the orbit ⟨o′⟩(v); inside *t* the root variable of *v* stands for that dart.  It
    is the collect of Def 7 with a computed value instead of a stored label, e.g. the
    face points around a vertex, ``gather<1 2 | 1>(n0, bary(pos<0 1>(n0)))``, which
    Catmull–Clark needs.  Its value is well defined when *t* is invariant under the
    α_j, j ∈ s (checked by :func:`~gmaprewrite.orbitrules.consistency.template_violations`).

A gather unfolds, at a given match, into an ordinary Ω_Map term built with the
constructors ``bag``/``union`` of :data:`~gmaprewrite.orbitrules.algebra.MODELLER_ALGEBRA`
(:func:`expand_gathers`), so unfolded rules stay ordinary rule schemes.

The rest of this module is the symbolic machinery of the consistency checks: dart
terms as (root, α-path) pairs, the *move* of a term along a dimension of the rule's
orbit, and the canonical form of terms modulo the G-map laws (α_i² = 1, (α_iα_j)² = 1
for |i − j| ≥ 2, a label constant on its orbit) and commutative functions.

Examples
--------
>>> t = parse_expression("gather<1 2 | 1>(n0, bary(pos<0 1>(n0)))")
>>> print(t)
gather⟨1 2 | 1⟩(n0, bary(pos⟨0 1⟩(n0)))
>>> t == parse_expression(t.to_text())
True
>>> print(canonical(parse_expression("n0.α0.α2.α0.pos"), {"pos": (1, 2)}))
n0.pos
>>> print(canonical(parse_expression("center(b.pos, a.pos)"), {"pos": (1, 2)}))
center(a.pos, b.pos)
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ..data.algebra import Algebra
from ..data.multiset import Multiset
from ..data.signature import MultisetSort
from ..data.terms import App, Term, term_constructors
from ..errors import EvaluationError, ParseError, TermError, TypeCheckError
from ..gmap.orbit_type import Embedding, OrbitType
from ..schemes.parser import parse_term
from ..schemes.terms import (
    MAP_CASES,
    Collect,
    LabelOf,
    LiteralEvaluation,
    Neighbour,
    NodeVar,
    Param,
    TermChecker,
    check_term,
    evaluate_node_term,
)
from .algebra import COMMUTATIVE
from .words import coset_word, reduce_word

__all__ = [
    "EXPRESSION_CASES",
    "ExpressionChecker",
    "ExpressionEvaluation",
    "Gather",
    "GatherSpan",
    "NotExpressible",
    "build_dart",
    "canonical",
    "check_expression",
    "dart_path",
    "evaluate_expression",
    "expand_gathers",
    "expression_nodes",
    "move",
    "parse_expression",
    "rename_expression",
    "scan_gather",
]


def _fmt_orbit(o: OrbitType, style: str) -> str:
    return " ".join(map(str, o.dims))


@dataclass(frozen=True, slots=True)
class Gather(Term):
    """``gather⟨o′ | s⟩(v, t)``: the multiset of the values of *t* over the ⟨o′ ∩ s⟩-classes
    of the orbit ⟨o′⟩(v), one value per class (*t* read at a dart of the class, bound to
    the root variable of *v*).

    Examples
    --------
    >>> g = Gather(OrbitType((1, 2)), OrbitType((2,)), NodeVar("v"),
    ...            LabelOf(Neighbour(NodeVar("v"), 0), "pos"))
    >>> print(g), g.var
    gather⟨1 2 | 2⟩(v, v.α0.pos)
    (None, 'v')
    """

    orbit: OrbitType
    classes: OrbitType
    node: Term
    template: Term
    case: ClassVar[str] = "gather"

    def __post_init__(self) -> None:
        if not isinstance(self.orbit, OrbitType):
            object.__setattr__(self, "orbit", OrbitType(self.orbit))
        if not isinstance(self.classes, OrbitType):
            object.__setattr__(self, "classes", OrbitType(self.classes))
        if not isinstance(self.node, (NodeVar, Neighbour)):
            raise TermError(
                f"the node argument of a gather is {self.node!r}; it must be a node term "
                "such as n0 or n0.α2"
            )
        if not isinstance(self.template, Term):
            raise TermError(f"the template of a gather must be a term, not {self.template!r}")

    @property
    def var(self) -> str:
        """The name bound inside the template (the root variable of the node argument)."""
        return dart_path(self.node)[0]

    def children(self) -> tuple[Term, ...]:
        return (self.node, self.template)

    def with_children(self, children: tuple[Term, ...]) -> Term:
        node, template = children
        return Gather(self.orbit, self.classes, node, template)

    def _format(self, style: str) -> str:
        lo, hi = ("⟨", "⟩") if style == "paper" else ("<", ">")
        o = _fmt_orbit(self.orbit, style)
        s = _fmt_orbit(self.classes, style)
        return (
            f"gather{lo}{o} | {s}{hi}({self.node._format(style)}, {self.template._format(style)})"
        )


#: The cases of orbit-rule expressions: Ω_Map's (Def 7) and this module's (gathers).
EXPRESSION_CASES: frozenset[str] = MAP_CASES | frozenset(
    c for c, cls in term_constructors().items() if cls.__module__ == __name__
)


class NotExpressible(TermError):
    """A move or unfolding cannot be written (an L node lacks the needed dimension)."""


# -- parsing -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class GatherSpan:
    """Where a ``gather<o | s>(node, term)`` is written in a text (0-based indices):
    the ``<``, the orbit and class texts, the ``(``, the comma and the closing ``)``."""

    orbit_at: int
    orbit: str
    classes: str
    open: int
    comma: int
    close: int


def scan_gather(
    text: str, k: int, fail: Callable[[str, int], Exception] | None = None
) -> GatherSpan | None:
    """The gather written at index *k* of *text*, or ``None`` when none starts there.

    A malformed gather raises ``fail(message, index)`` (default: a :class:`ParseError`
    at column ``index + 1`` of line 1); the shared scanner of :func:`parse_expression`
    and of the ``.orules`` reader, which locates errors in the file.

    Examples
    --------
    >>> text = "1 + gather<1 2 | 1>(n0, n0.pos)"
    >>> g = scan_gather(text, 4)
    >>> g.orbit_at, g.orbit, g.classes, g.open, g.comma, g.close
    (10, '1 2 ', ' 1', 19, 22, 30)
    >>> scan_gather(text, 0) is None
    True
    """
    if fail is None:

        def fail(msg: str, i: int) -> Exception:
            return ParseError(msg, line=1, column=i + 1)

    n = len(text)
    if not text.startswith("gather", k) or (
        k > 0 and (text[k - 1].isalnum() or text[k - 1] in "_$")
    ):
        return None
    j = k + len("gather")
    while j < n and text[j].isspace():
        j += 1
    if j >= n or text[j] not in "<⟨":
        return None
    close = j + 1
    while close < n and text[close] not in ">⟩":
        close += 1
    if close >= n:
        raise fail("the orbit of a gather is not closed; end it with '>'", j)
    inner = text[j + 1 : close]
    if "|" not in inner:
        raise fail("write a gather as gather<o | s>(node, term): the orbit, '|', the classes", j)
    o_txt, s_txt = inner.split("|", 1)
    p = close + 1
    while p < n and text[p].isspace():
        p += 1
    if p >= n or text[p] != "(":
        raise fail("expected '(' after the orbit of a gather", p)
    depth, comma, q = 0, None, p
    while q < n:
        ch = text[q]
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                break
        elif ch == "," and depth == 1 and comma is None:
            comma = q
        q += 1
    if q >= n or comma is None:
        raise fail("a gather takes two arguments, gather<o | s>(node, term)", p)
    return GatherSpan(j, o_txt, s_txt, p, comma, q)


def _split_gathers(text: str, params: Mapping[str, str] | None) -> Term:
    found: dict[str, Gather] = {}
    out = []
    k = 0
    n = len(text)
    while k < n:
        g = scan_gather(text, k)
        if g is not None:
            node = parse_term(text[g.open + 1 : g.comma], params=params)
            if isinstance(node, App) and not node.args:
                node = NodeVar(node.name)
            template = _split_gathers(text[g.comma + 1 : g.close], params)
            name = f"__gather{len(found)}_{id(found) % 997}"
            found[name] = Gather(
                OrbitType.parse(g.orbit), OrbitType.parse(g.classes), node, template
            )
            out.append(f"${name}")
            k = g.close + 1
            continue
        out.append(text[k])
        k += 1
    term = parse_term("".join(out), params=params)
    if found:
        term = term.substitute({Param(name): g for name, g in found.items()})
    return term


def parse_expression(text: str, *, params: Mapping[str, str] | None = None) -> Term:
    """Parse an embedding expression: the syntax of :func:`gmaprewrite.schemes.parse_term`
    plus ``gather<o′ | s>(node, term)``.

    >>> print(parse_expression("cc_vertex(n0.pos, gather<1 2 | 1>(n0, bary(pos<0 1>(n0))), "
    ...                        "gather<1 2 | 2>(n0, bary(pos<0 2>(n0))))"))
    cc_vertex(n0.pos, gather⟨1 2 | 1⟩(n0, bary(pos⟨0 1⟩(n0))), gather⟨1 2 | 2⟩(n0, bary(pos⟨0 2⟩(n0))))
    """
    return _split_gathers(text, params)


# -- dart terms --------------------------------------------------------------------------------
def dart_path(t: Term) -> tuple[str, tuple[int, ...]]:
    """``(root variable, α-path)`` of a node term ``v.αi.αj…``."""
    path: list[int] = []
    while isinstance(t, Neighbour):
        path.append(t.i)
        t = t.node
    if not isinstance(t, NodeVar):
        raise TermError(f"{t} is not a node term")
    return t.name, tuple(reversed(path))


def build_dart(root: str, path: Iterable[int]) -> Term:
    """The node term ``root.α(p0).α(p1)…``."""
    t: Term = NodeVar(root)
    for i in path:
        t = Neighbour(t, int(i))
    return t


def _map_darts(
    term: Term, f: Callable[[str, tuple[int, ...], Term], Term], bound: frozenset[str] = frozenset()
) -> Term:
    """Rebuild *term*, replacing every maximal node term whose root is free by
    ``f(root, path, context)`` where *context* is the enclosing LabelOf/Collect/Gather."""

    def go(t: Term, bnd: frozenset[str]) -> Term:
        if isinstance(t, (LabelOf, Collect)):
            root, path = dart_path(t.node)
            if root in bnd:
                return t
            new = f(root, path, t)
            return t.with_children((new,))
        if isinstance(t, Gather):
            root, path = dart_path(t.node)
            node = t.node if root in bnd else f(root, path, t)
            template = go(t.template, bnd | {root})
            return Gather(t.orbit, t.classes, node, template)
        if isinstance(t, (NodeVar, Neighbour)):
            root, path = dart_path(t)
            return t if root in bnd else f(root, path, t)
        kids = t.children()
        if not kids:
            return t
        return t.with_children(tuple(go(c, bnd) for c in kids))

    return go(term, bound)


def expression_nodes(term: Term) -> frozenset[str]:
    """The node variables an expression reads (bound gather variables excluded)."""
    seen: set[str] = set()

    def f(root: str, path: tuple[int, ...], ctx: Term) -> Term:
        seen.add(root)
        return build_dart(root, path)

    _map_darts(term, f)
    return frozenset(seen)


def rename_expression(term: Term, mapping: Mapping[str, str]) -> Term:
    """Rename free node variables (``{"n0": "n0__3"}``), gather-bound ones untouched."""
    return _map_darts(term, lambda r, p, c: build_dart(mapping.get(r, r), p))


def move(term: Term, letters: Mapping[str, int | None]) -> Term:
    """The term read from the dart moved by one step of the hook orbit: each free node
    variable b becomes ``b.α(g_b)`` with ``g_b = letters[b]`` (the letter of b's L word
    at that position).

    Raises :class:`NotExpressible` when a variable read by the term has ``_`` there.
    """

    def f(root: str, path: tuple[int, ...], ctx: Term) -> Term:
        if root not in letters:
            return build_dart(root, path)
        g = letters[root]
        if g is None:
            raise NotExpressible(
                f"{root} has no letter at this position of its L word (it is '_'), so the "
                "expression cannot be followed along this dimension"
            )
        return build_dart(root, (g, *path))

    return _map_darts(term, f)


def move_bound(template: Term, var: str, j: int) -> Term:
    """The template of a gather with its bound variable moved along α_j."""

    def f(root: str, path: tuple[int, ...], ctx: Term) -> Term:
        return build_dart(root, (j, *path)) if root == var else build_dart(root, path)

    return _map_darts(template, f)


def canonical(
    term: Term,
    orbits: Mapping[str, Iterable[int]],
    commutative: Iterable[str] = COMMUTATIVE,
) -> Term:
    """The canonical form of *term* modulo the G-map laws and commutativity.

    A label ``v.P.π`` depends only on the coset P·W_e of π: ⟨e⟩ (*orbits* maps each
    embedding name to e); a collect ``π⟨o′⟩(v.P)`` and a gather ``gather⟨o′|s⟩(v.P, t)``
    only on P·W_{o′}; paths are reduced in the right-angled Coxeter group; the
    arguments of the *commutative* functions are sorted.
    """
    comm = frozenset(commutative)
    embs = {k: frozenset(v) for k, v in orbits.items()}

    def go(t: Term) -> Term:
        if isinstance(t, LabelOf):
            root, path = dart_path(t.node)
            dims = embs.get(t.embedding, frozenset())
            return LabelOf(build_dart(root, coset_word(path, dims)), t.embedding)
        if isinstance(t, Collect):
            root, path = dart_path(t.node)
            return Collect(t.embedding, t.orbit, build_dart(root, coset_word(path, t.orbit.dims)))
        if isinstance(t, Gather):
            root, path = dart_path(t.node)
            return Gather(
                t.orbit,
                t.classes,
                build_dart(root, coset_word(path, t.orbit.dims)),
                go(t.template),
            )
        if isinstance(t, (NodeVar, Neighbour)):
            root, path = dart_path(t)
            return build_dart(root, reduce_word(path))
        kids = t.children()
        if not kids:
            return t
        new = tuple(go(c) for c in kids)
        if isinstance(t, App) and t.name in comm:
            new = tuple(sorted(new, key=lambda x: x.to_text()))
        return t.with_children(new)

    return go(term)


# -- type checking --------------------------------------------------------------------------
def check_expression(
    term: Term,
    *,
    algebra: Algebra,
    embeddings: Iterable[Embedding],
    dimension: int,
    nodes: Iterable[Hashable],
    params: Mapping[str, str] | None = None,
    expected: str | None = None,
) -> Any:
    """The sort of an expression (Def 7 plus gathers), or a :class:`TypeCheckError`."""
    return check_term(
        term,
        signature=algebra.signature,
        embeddings=list(embeddings),
        dimension=dimension,
        nodes={str(n) for n in nodes},
        params=dict(params or {}),
        expected=expected,
        checker=ExpressionChecker,
    )


class ExpressionChecker(TermChecker):
    """The type check of expressions (:func:`check_expression`): Def 7's
    (:class:`~gmaprewrite.schemes.terms.TermChecker`) plus gathers —
    ``gather⟨o′ | s⟩(v, t)`` has the sort τ• when *v* is a node term and *t* has sort τ
    (its variable is *v*'s root), with o′, s subsets of [0, n].

    Examples
    --------
    >>> from gmaprewrite.data.paper import PAPER_SIGNATURE
    >>> pos = Embedding("pos", OrbitType((1, 2)), "point2D")
    >>> g = parse_expression("gather<1 2 | 2>(n0, n0.a0.pos)")
    >>> ExpressionChecker(g, PAPER_SIGNATURE, {"n0"}, {"pos": pos}, 2, {}).visit(g)
    MultisetSort('point2D')
    """

    cases = EXPRESSION_CASES

    def visit_gather(self, t: Gather) -> Any:
        self.visit(t.node)
        dimension = self.dimension
        if t.orbit.max_dim() > dimension or t.classes.max_dim() > dimension:
            raise TypeCheckError(
                f"in {t}: the orbits of a gather are subsets of [0, {dimension}]",
                term=self.root,
                subterm=t,
            )
        return MultisetSort(self.visit(t.template))


# -- evaluation --------------------------------------------------------------------------------
def _classes_in_orbit(
    view: Any, d: Any, orbit: Iterable[int], classes: Iterable[int]
) -> tuple[list[Any], dict[Any, tuple[Any, int] | None]]:
    """One representative dart per ⟨o′ ∩ s⟩-class of the orbit ⟨o′⟩(d) (the first one the
    breadth-first traversal of ⟨o′⟩(d) reaches, in its order), and that traversal: each dart
    of the orbit, in the order reached, mapped to the dart it was reached from and the
    dimension (``None`` for *d*; :func:`_path_in` reads a dart's path from it)."""
    dims = tuple(sorted(set(orbit)))
    inner = tuple(i for i in dims if i in set(classes))
    tree: dict[Any, tuple[Any, int] | None] = {d: None}
    order = [d]
    k = 0
    while k < len(order):
        x = order[k]
        k += 1
        for i in dims:
            y = view.alpha(x, i)
            if y not in tree:
                tree[y] = (x, i)
                order.append(y)
    reps = []
    done: set[Any] = set()
    for x in order:
        if x in done:
            continue
        reps.append(x)
        stack = [x]
        done.add(x)
        while stack:
            y = stack.pop()
            for i in inner:
                z = view.alpha(y, i)
                if z not in done:
                    done.add(z)
                    stack.append(z)
    return reps, tree


def _path_in(tree: Mapping[Any, tuple[Any, int] | None], x: Any) -> tuple[int, ...]:
    """The dimensions from the root of a traversal of :func:`_classes_in_orbit` to *x*."""
    path = []
    step = tree[x]
    while step is not None:
        x, i = step
        path.append(i)
        step = tree[x]
    return tuple(reversed(path))


def evaluate_expression(
    term: Term,
    *,
    assignment: Mapping[str, Any],
    view: Any,
    algebra: Algebra,
    params: Mapping[str, Any] | None = None,
) -> Any:
    """The value of an expression at one matched dart (Def 8 plus gathers).

    *assignment* maps each L node variable to its dart; *view* is any map with
    ``alpha``/``label``/``collect`` (:class:`~gmaprewrite.schemes.MapView`): the map
    **before** the transformation.
    """
    return ExpressionEvaluation(term, assignment, view, algebra, params).visit(term)


class ExpressionEvaluation(LiteralEvaluation):
    """The literal evaluation of an expression (Def 8 plus gathers): Ω_Map's cases are
    :class:`~gmaprewrite.schemes.terms.LiteralEvaluation`'s; a gather is the multiset
    of its template's values, one per ⟨o′ ∩ s⟩-class of the orbit ⟨o′⟩(v), the template
    read with its variable at the class's first dart (breadth-first order).  Errors
    name the whole expression.

    Examples
    --------
    >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point
    >>> class Edge:                      # darts 1 and 2 linked by α0, loops elsewhere
    ...     pos = {1: Point(0, 0), 2: Point(4, 2)}
    ...     def alpha(self, d, i): return 3 - d if i == 0 else d
    ...     def label(self, d, emb): return self.pos[d]
    ...     def collect(self, d, orbit, emb): return Multiset(self.pos.values())
    >>> g = parse_expression("gather<0 | 1 2>(a, a.pos)")
    >>> ExpressionEvaluation(g, {"a": 1}, Edge(), PAPER_ALGEBRA).visit(g)
    Multiset([Point(0, 0), Point(4, 2)])
    """

    cases = EXPRESSION_CASES

    def visit_gather(self, t: Gather) -> Multiset:
        d = self.visit(t.node)
        values = []
        for rep in _classes_in_orbit(self.view, d, t.orbit.dims, t.classes.dims)[0]:
            inner = dict(self.assignment)
            inner[t.var] = rep
            sub = ExpressionEvaluation(
                self.term, inner, self.view, self.algebra, self.pvals, self.vvals
            )
            values.append(sub.visit(t.template))
        return Multiset(values)

    def visit_other(self, t: Term) -> Any:
        raise EvaluationError(
            f"in {self.term}: {type(t).__name__} is not a term of an orbit-rule expression"
        )


def expand_gathers(
    term: Term,
    *,
    assignment: Mapping[str, Any],
    view: Any,
    algebra: Algebra,
    params: Mapping[str, Any] | None = None,
) -> Term:
    """*term* with every gather replaced by the Ω_Map term ``union(bag(t1), …)`` over
    explicit neighbour chains from the gather's node (read at the match *assignment* in
    *view*): the unfolding of a gather at a match, an ordinary term of Def 7."""
    pvals = dict(params or {})

    def go(t: Term) -> Term:
        if isinstance(t, Gather):
            d = evaluate_node_term(
                t.node, assignment=assignment, view=view, algebra=algebra, params=pvals
            )
            root, path = dart_path(t.node)
            reps, tree = _classes_in_orbit(view, d, t.orbit.dims, t.classes.dims)
            parts = []
            var = t.var
            for rep in reps:
                chain = build_dart(root, (*path, *_path_in(tree, rep)))

                def bind(r: str, p: tuple[int, ...], ctx: Term, chain: Term = chain) -> Term:
                    if r != var:
                        return build_dart(r, p)
                    cr, cp = dart_path(chain)
                    return build_dart(cr, (*cp, *p))

                tmpl = _map_darts(t.template, bind)
                parts.append(App("bag", (go(tmpl),)))
            out = parts[0]
            for p in parts[1:]:
                out = App("union", (out, p))
            return out
        kids = t.children()
        if not kids:
            return t
        return t.with_children(tuple(go(c) for c in kids))

    return go(term)

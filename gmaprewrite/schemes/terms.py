"""Node-variable terms: the term signature Ω_Map of Def 7 and its evaluation (Def 8).

Def 7 extends a user signature Ω_π = (S_π, F_π) with the sort ``Node`` and

- ``.π : Node → τ`` — the label access ``v.π`` (:class:`LabelOf`);
- ``.αi : Node → Node`` for i ∈ [0, n] — the i-neighbour ``v.αi`` (:class:`Neighbour`);
- ``π⟨o′⟩ : Node → τ•`` for every orbit type ⟨o′⟩ of dimension n — the collect
  (:class:`Collect`): the π-labels of the orbit ⟨o′⟩(v), one value per π-orbit, i.e.
  the labels of the quotient ⟨o′⟩(v)/π, as a multiset.

"Node variables are available straightaway as they are the node identifiers of the
left-hand side of the rule scheme L" (§6.3): :class:`NodeVar`.  Rule parameters, such
as the translation vector of Fig 41a, are :class:`Param` (written ``$v``).  Node terms
are subclasses of :class:`~gmaprewrite.data.terms.Term`, so they nest freely with the
data terms ``Var``, ``Const`` and ``App``: ``mix(e.col, e.α2.col)``,
``bary(pos⟨0 1⟩(a))``, ``a.α2.α1.pos``.

The only terms of sort ``Node`` are node variables and their ``.αi`` chains (no user
function returns a node), so the node argument of :class:`Neighbour`,
:class:`LabelOf` and :class:`Collect` must be a :class:`NodeVar` or a
:class:`Neighbour`; this is enforced when the term is built.

Def 8 (algebra extension by a G-map) gives the semantics: the carrier of ``Node`` is
the set of darts, ``.π`` is the labelling, ``.αi`` the i-neighbour, the collect the
multiset of quotient labels.  :func:`evaluate_node_term` implements it against any
:class:`MapView` (the G-map layer provides the real ones).

Examples
--------
>>> e = NodeVar("e")
>>> t = App("mix", (LabelOf(e, "col"), LabelOf(Neighbour(e, 2), "col")))
>>> print(t)
mix(e.col, e.α2.col)
>>> t.to_text()
'mix(e.col, e.a2.col)'
>>> print(App("bary", (Collect("pos", OrbitType((0, 1)), NodeVar("a")),)))
bary(pos⟨0 1⟩(a))
>>> sorted(node_variables(t)), is_ground(t)
(['e'], False)
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Hashable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol, runtime_checkable

from ..data.algebra import Algebra
from ..data.multiset import Multiset
from ..data.signature import MultisetSort, Signature, Sort, as_sort
from ..data.terms import DATA_CASES, App, Const, SortOf, Term, TermVisitor, Var, term_constructors
from ..errors import EvaluationError, GmapRewriteError, TermError, TypeCheckError, Violation
from ..gmap.orbit_type import Embedding, OrbitType

__all__ = [
    "MAP_CASES",
    "NODE_SORT",
    "AlgebraExtension",
    "Collect",
    "LabelOf",
    "LiteralEvaluation",
    "MapView",
    "Neighbour",
    "NodeVar",
    "Param",
    "TermChecker",
    "check_term",
    "embeddings_used",
    "evaluate_node_term",
    "is_alpha_name",
    "is_ground",
    "node_variables",
    "parameters",
    "rename_nodes",
]

#: The sort of node terms (Def 7).  A user signature may not declare it.
NODE_SORT = "Node"

_ALPHA_RE = re.compile(r"(?:α|a|alpha)(\d+)")


def is_alpha_name(name: str) -> int | None:
    """The index i when *name* reads as the neighbour operator αi (``α2``, ``a2``, ``alpha2``).

    Examples
    --------
    >>> is_alpha_name("α2"), is_alpha_name("a0"), is_alpha_name("pos")
    (2, 0, None)
    """
    m = _ALPHA_RE.fullmatch(name)
    return int(m.group(1)) if m else None


def _check_node_arg(node: object, where: str) -> None:
    if not isinstance(node, (NodeVar, Neighbour)):
        raise TermError(
            f"the node argument of {where} is {node!r}; it must be a node term: a node "
            "variable NodeVar('a') or a neighbour chain such as Neighbour(NodeVar('a'), 1)"
        )


def _check_identifier(name: object, what: str) -> None:
    if not isinstance(name, str) or not name.isidentifier():
        raise TermError(f"{what} {name!r} must be an identifier")


@dataclass(frozen=True, slots=True)
class NodeVar(Term):
    """A node variable: a node name of L, of sort ``Node`` (Def 7).

    Examples
    --------
    >>> NodeVar("a"), str(NodeVar("a"))
    (NodeVar(name='a'), 'a')
    """

    name: str
    case: ClassVar[str] = "node_var"

    def __post_init__(self) -> None:
        _check_identifier(self.name, "node variable")

    def _is_variable(self) -> bool:
        return True

    def _format(self, style: str) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Neighbour(Term):
    """``v.αi``: the unique i-neighbour of the node *v* (Def 7; Def 8: target of the i-arc).

    Examples
    --------
    >>> n = Neighbour(Neighbour(NodeVar("a"), 2), 1)
    >>> print(n), n.to_text(), n.root()
    a.α2.α1
    (None, 'a.a2.a1', NodeVar(name='a'))
    """

    node: Term
    i: int
    case: ClassVar[str] = "neighbour"

    def __post_init__(self) -> None:
        _check_node_arg(self.node, f".α{self.i}")
        if not isinstance(self.i, int) or isinstance(self.i, bool) or self.i < 0:
            raise TermError(f"neighbour index {self.i!r} must be a natural number (αi, i ≥ 0)")

    def children(self) -> tuple[Term, ...]:
        return (self.node,)

    def with_children(self, children: tuple[Term, ...]) -> Term:
        (node,) = children
        return Neighbour(node, self.i)

    def root(self) -> NodeVar:
        """The node variable the chain starts from."""
        n: Term = self
        while isinstance(n, Neighbour):
            n = n.node
        assert isinstance(n, NodeVar)
        return n

    def path(self) -> tuple[int, ...]:
        """The neighbour indices from the root outwards (``a.α2.α1`` → ``(2, 1)``)."""
        out: list[int] = []
        n: Term = self
        while isinstance(n, Neighbour):
            out.append(n.i)
            n = n.node
        return tuple(reversed(out))

    def _format(self, style: str) -> str:
        a = "α" if style == "paper" else "a"
        return f"{self.node._format(style)}.{a}{self.i}"


@dataclass(frozen=True, slots=True)
class LabelOf(Term):
    """``v.π``: the π-label of the node *v* (Def 7; Def 8: the labelling function π).

    Examples
    --------
    >>> print(LabelOf(Neighbour(NodeVar("e"), 2), "col"))
    e.α2.col
    >>> LabelOf(NodeVar("e"), "a1")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.TermError: embedding name 'a1' reads as the neighbour operator α1 in terms; rename the embedding (e.g. 'a1_')
    """

    node: Term
    embedding: str
    case: ClassVar[str] = "label_of"

    def __post_init__(self) -> None:
        _check_node_arg(self.node, f".{self.embedding}")
        _check_identifier(self.embedding, "embedding name")
        i = is_alpha_name(self.embedding)
        if i is not None:
            raise TermError(
                f"embedding name {self.embedding!r} reads as the neighbour operator α{i} in "
                f"terms; rename the embedding (e.g. '{self.embedding}_')"
            )

    def children(self) -> tuple[Term, ...]:
        return (self.node,)

    def with_children(self, children: tuple[Term, ...]) -> Term:
        (node,) = children
        return LabelOf(node, self.embedding)

    def _format(self, style: str) -> str:
        return f"{self.node._format(style)}.{self.embedding}"


def _format_orbit(orbit: OrbitType, style: str) -> str:
    dims = " ".join(map(str, orbit.dims))
    if len(orbit.dims) == 1 and orbit.dims[0] >= 10:
        dims += ","  # a lone multi-digit token would read digit by digit
    return f"⟨{dims}⟩" if style == "paper" else f"<{dims}>"


@dataclass(frozen=True, slots=True)
class Collect(Term):
    """``π⟨o′⟩(v)``: the multiset of π-labels of the orbit ⟨o′⟩(v), one per π-orbit (Def 7).

    Def 8: the labels of the quotient ⟨o′⟩(v)/π, each with multiplicity the number of
    π-orbits inside ⟨o′⟩(v) carrying it.  Its sort is τ• for π : ⟨o⟩ → τ.

    Examples
    --------
    >>> c = Collect("pos", OrbitType((0, 1)), NodeVar("a"))
    >>> print(c), c.to_text()
    pos⟨0 1⟩(a)
    (None, 'pos<0 1>(a)')
    """

    embedding: str
    orbit: OrbitType
    node: Term
    case: ClassVar[str] = "collect"

    def __post_init__(self) -> None:
        _check_identifier(self.embedding, "embedding name")
        if not isinstance(self.orbit, OrbitType):
            object.__setattr__(self, "orbit", OrbitType(self.orbit))
        _check_node_arg(self.node, f"the collect {self.embedding}{self.orbit}")

    def children(self) -> tuple[Term, ...]:
        return (self.node,)

    def with_children(self, children: tuple[Term, ...]) -> Term:
        (node,) = children
        return Collect(self.embedding, self.orbit, node)

    def _format(self, style: str) -> str:
        return f"{self.embedding}{_format_orbit(self.orbit, style)}({self.node._format(style)})"


@dataclass(frozen=True, slots=True)
class Param(Term):
    """A rule parameter ``$name`` (e.g. the translation vector of Fig 41a), given at application.

    The sort is declared with the rule (``params={"v": "vector2D"}``); *sort* here is
    optional and, when given, must agree with that declaration.

    Examples
    --------
    >>> print(Param("v", "vector2D")), Param("v")
    $v
    (None, Param(name='v', sort=None))
    """

    name: str
    sort: Sort | None = None
    case: ClassVar[str] = "param"

    def __post_init__(self) -> None:
        _check_identifier(self.name, "parameter name")
        if self.sort is not None:
            object.__setattr__(self, "sort", as_sort(self.sort))

    def _is_variable(self) -> bool:
        return True

    def _format(self, style: str) -> str:
        return f"${self.name}"


#: The cases of the terms of T_ΩMap(V_L) (Def 7): the data terms and the node terms of
#: this module (what the literal evaluation and the type check handle).
MAP_CASES: frozenset[str] = DATA_CASES | frozenset(
    c for c, cls in term_constructors().items() if cls.__module__ == __name__
)

# -- helpers ---------------------------------------------------------------------------


def node_variables(term: Term) -> frozenset[str]:
    """The names of the node variables the term reads.

    Examples
    --------
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> sorted(node_variables(parse_term("center(i.pos, k.α0.pos)")))
    ['i', 'k']
    """
    return frozenset(t.name for t in term.subterms() if isinstance(t, NodeVar))


def parameters(term: Term) -> frozenset[str]:
    """The names of the rule parameters ``$p`` the term reads.

    Examples
    --------
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> sorted(parameters(parse_term("center(i.pos, k.pos) + $w", params={"w": "vector2D"})))
    ['w']
    """
    return frozenset(t.name for t in term.subterms() if isinstance(t, Param))


def embeddings_used(term: Term) -> frozenset[str]:
    """The embedding names the term reads (by ``.π`` or by a collect ``π⟨o′⟩``).

    Examples
    --------
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> sorted(embeddings_used(parse_term("a.pos + vec(bary(pos<0 1>(a)), a.pos) / 2")))
    ['pos']
    >>> sorted(embeddings_used(parse_term("mix(e.col, e.a2.col)")))
    ['col']
    """
    return frozenset(t.embedding for t in term.subterms() if isinstance(t, (LabelOf, Collect)))


def is_ground(term: Term) -> bool:
    """Whether the term has no node variable, parameter or data variable.

    Examples
    --------
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> is_ground(parse_term("mix(red, blue)")), is_ground(parse_term("a.col"))
    (True, False)
    >>> is_ground(parse_term("$v", params={"v": "vector2D"}))
    False
    """
    return term.is_ground()


def rename_nodes(term: Term, mapping: Mapping[str, str]) -> Term:
    """Rename node variables (``{"a": "b"}``); other subterms are untouched.

    Examples
    --------
    >>> print(rename_nodes(LabelOf(Neighbour(NodeVar("a"), 0), "pos"), {"a": "z"}))
    z.α0.pos
    """
    return term.substitute({NodeVar(k): NodeVar(v) for k, v in mapping.items()})


# -- type checking (Def 7) -------------------------------------------------------------


def _embedding_table(
    embeddings: Mapping[str, Embedding] | Iterable[Embedding],
) -> dict[str, Embedding]:
    if isinstance(embeddings, Mapping):
        table = dict(embeddings)
    else:
        table = {e.name: e for e in embeddings}
    for k, e in table.items():
        if not isinstance(e, Embedding):
            raise TypeCheckError(f"embedding {k!r} is {e!r}, not an Embedding")
        if e.name != k:
            raise TypeCheckError(f"embedding registered as {k!r} is named {e.name!r}")
    return table


def _fail(term: Term, sub: Term | None, msg: str) -> TypeCheckError:
    """The error ``msg`` at ``sub`` of ``term`` (``None``: the term as a whole)."""
    where = f"in {term}: " if sub is None or sub == term else f"in {term}, at {sub}: "
    return TypeCheckError(where + msg, term=term, subterm=sub)


def _hint(name: str, known: Iterable[str]) -> str:
    m = difflib.get_close_matches(name, list(known), n=1)
    return f"; did you mean {m[0]!r}?" if m else ""


def check_term(
    term: Term,
    *,
    signature: Signature,
    embeddings: Mapping[str, Embedding] | Iterable[Embedding],
    dimension: int,
    nodes: Iterable[Hashable],
    params: Mapping[str, Sort | str] | None = None,
    expected: Sort | str | None = None,
    checker: type[TermChecker] | None = None,
) -> Sort:
    """The sort of *term* in T_ΩMap(V_L) (Def 7), or a :class:`TypeCheckError`.

    Parameters
    ----------
    term
        A term over the user signature extended by the node operators.
    signature
        The user signature Ω_π (it must not declare the sort ``Node``).
    embeddings
        The embedding operations π : ⟨o⟩ → τ available (by name, or an iterable).
    dimension
        n: the αi exist for i ∈ [0, n], collect orbits are subsets of [0, n].
    nodes
        The node names of L (the node variables); compared as strings.
    params
        The rule parameters and their sorts.
    expected
        When given, the sort the term must have (e.g. the sort of the embedding it
        labels).
    checker
        A subclass of :class:`TermChecker` handling more constructors (the orbit rules'
        gathers: :func:`gmaprewrite.orbitrules.terms.check_expression`).

    Returns
    -------
    Sort
        The sort of the term (``"Node"`` for node terms).

    Raises
    ------
    TypeCheckError
        Naming the term, the offending subterm and the fix: wrong argument sort,
        unknown function, unknown embedding, node not in L, αi with i > n, collect
        orbit of dimension > n, undeclared parameter, unexpected result sort.

    Examples
    --------
    >>> from gmaprewrite.data.paper import PAPER_SIGNATURE
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> col = Embedding("col", OrbitType((0, 1)), "color")
    >>> pos = Embedding("pos", OrbitType((1, 2)), "point2D")
    >>> env = dict(signature=PAPER_SIGNATURE, embeddings=[col, pos], dimension=2,
    ...            nodes={"a", "e"})
    >>> check_term(parse_term("mix(e.col, e.α2.col)"), **env)
    'color'
    >>> check_term(parse_term("bary(pos<0 1>(a))"), **env)
    'point2D'
    >>> check_term(parse_term("a.α3.pos"), **env)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.TypeCheckError: in a.α3.pos, at a.α3: α3 does not exist in dimension 2; use α0 … α2
    >>> check_term(parse_term("mix(e.col, b.col)"), **env)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.TypeCheckError: in mix(e.col, b.col), at b: b is not a node of L (nodes of L: a, e); node variables are the node names of the left-hand side
    """
    if not isinstance(dimension, int) or dimension < 0:
        raise TypeCheckError(f"dimension {dimension!r} must be a natural number n")
    if NODE_SORT in signature.sorts:
        raise TypeCheckError(
            f"the user signature declares the sort {NODE_SORT!r}, which Def 7 reserves for "
            "node terms; rename that sort"
        )
    table = _embedding_table(embeddings)
    for e in table.values():
        if not signature.has_sort(e.sort):
            raise TypeCheckError(
                f"embedding {e} has the sort {e.sort!r}, which the signature does not "
                f"declare{_hint(e.sort, signature.sorts)}; add it to the signature"
            )
    node_names = {str(n) for n in nodes}
    param_sorts: dict[str, Sort] = {k: as_sort(s) for k, s in (params or {}).items()}
    for k, s in param_sorts.items():
        if not signature.has_sort(s):
            raise TypeCheckError(
                f"parameter ${k} has the sort {s}, which the signature does not declare"
            )

    # node terms passed to user functions, and bare node names used as constants
    for sub in term.subterms():
        if isinstance(sub, App):
            for k, arg in enumerate(sub.args):
                if isinstance(arg, (NodeVar, Neighbour)):
                    emb = next(iter(table), "pos")
                    raise _fail(
                        term,
                        sub,
                        f"argument {k + 1} of {sub.name!r} is the node term {arg} (sort "
                        f"Node); functions take values: read a label, e.g. {arg}.{emb}",
                    )
            if not sub.args and sub.name in node_names and not signature.has_function(sub.name):
                emb = next(iter(table), "pos")
                raise _fail(
                    term,
                    sub,
                    f"{sub.name} is a node of L, not a value; read one of its labels, "
                    f"e.g. {sub.name}.{emb}",
                )

    checker = (checker or TermChecker)(term, signature, node_names, table, dimension, param_sorts)
    try:
        sort = checker.visit(term)
    except TypeCheckError as exc:
        if exc.subterm is not None:
            raise
        # sort_of's own error (a function, a variable, a constant) names no subterm: the
        # first subterm, children before parents, that fails alone is the one it met
        culprit = next(
            (s for s in _postorder(term) if s is not term and not _sorts(s, checker)),
            term,
        )
        raise TypeCheckError(exc.message, term=term, subterm=culprit) from None
    if expected is not None:
        exp = NODE_SORT if expected == NODE_SORT else as_sort(expected)
        if sort != exp:
            raise _fail(
                term,
                None,
                f"the term has sort {sort}, but {exp} is expected here"
                + ("; read a label of the node, e.g. .pos" if sort == NODE_SORT else ""),
            )
    return sort


def _postorder(term: Term) -> Iterator[Term]:
    for c in term.children():
        yield from _postorder(c)
    yield term


def _sorts(term: Term, checker: TermChecker) -> bool:
    try:
        checker.at(term).visit(term)
    except TypeCheckError:
        return False
    return True


class TermChecker(SortOf):
    """The traversal of :func:`check_term`: :class:`~gmaprewrite.data.terms.SortOf` on
    the data terms, Def 7's rules on the node terms; errors name the whole term
    (:attr:`root`) and the subterm.  Subclasses add constructors (``cases`` and a
    ``visit_<case>`` each) and are passed to :func:`check_term` as ``checker=``.

    Examples
    --------
    >>> from gmaprewrite.data.paper import PAPER_SIGNATURE
    >>> pos = Embedding("pos", OrbitType((1, 2)), "point2D")
    >>> t = LabelOf(Neighbour(NodeVar("a"), 0), "pos")
    >>> TermChecker(t, PAPER_SIGNATURE, {"a"}, {"pos": pos}, 2, {}).visit(t)
    'point2D'
    """

    cases = MAP_CASES

    def __init__(
        self,
        term: Term,
        signature: Signature,
        node_names: set[str],
        table: Mapping[str, Embedding],
        dimension: int,
        param_sorts: Mapping[str, Sort],
        root: Term | None = None,
    ) -> None:
        super().__init__(term, signature)
        self.node_names = node_names
        self.table = table
        self.dimension = dimension
        self.param_sorts = param_sorts
        self.root = term if root is None else root  # the term the errors name

    def at(self, sub: Term) -> TermChecker:
        """The same checks, on the subterm *sub* (errors still name the whole term)."""
        return type(self)(
            sub,
            self.signature,
            self.node_names,
            self.table,
            self.dimension,
            self.param_sorts,
            self.root,
        )

    def visit_node_var(self, t: NodeVar) -> Sort:
        node_names = self.node_names
        if t.name not in node_names:
            known = ", ".join(sorted(node_names)) or "none"
            raise _fail(
                self.root,
                t,
                f"{t.name} is not a node of L (nodes of L: {known}); node variables are "
                f"the node names of the left-hand side{_hint(t.name, node_names)}",
            )
        return NODE_SORT

    def visit_neighbour(self, t: Neighbour) -> Sort:
        self.visit(t.node)
        dimension = self.dimension
        if t.i > dimension:
            raise _fail(
                self.root,
                t,
                f"α{t.i} does not exist in dimension {dimension}; use α0 … α{dimension}",
            )
        return NODE_SORT

    def _embedding(self, t: LabelOf | Collect) -> Embedding:
        self.visit(t.node)
        table = self.table
        emb = table.get(t.embedding)
        if emb is None:
            known = ", ".join(sorted(table)) or "none"
            raise _fail(
                self.root,
                t,
                f"unknown embedding {t.embedding!r} (embeddings: {known})"
                f"{_hint(t.embedding, table)}; declare it, e.g. Embedding.parse("
                f"'{t.embedding}: <1 2> -> point2D')",
            )
        return emb

    def visit_label_of(self, t: LabelOf) -> Sort:
        return self._embedding(t).sort

    def visit_collect(self, t: Collect) -> Sort:
        emb = self._embedding(t)
        dimension = self.dimension
        if t.orbit.max_dim() > dimension:
            raise _fail(
                self.root,
                t,
                f"the orbit type {t.orbit} has dimension {t.orbit.max_dim()} > "
                f"{dimension}; a collect orbit is a subset of [0, {dimension}]",
            )
        return MultisetSort(emb.sort)

    def visit_param(self, t: Param) -> Sort:
        param_sorts = self.param_sorts
        s = param_sorts.get(t.name)
        if s is None:
            example = f"{str(t.sort)!r}" if t.sort is not None else "'vector2D'"
            raise _fail(
                self.root,
                t,
                f"parameter ${t.name} is not declared; declare the rule's parameters, "
                f"e.g. params={{{t.name!r}: {example}}}{_hint(t.name, param_sorts)}",
            )
        if t.sort is not None and t.sort != s:
            raise _fail(
                self.root,
                t,
                f"parameter ${t.name} is written with sort {t.sort} but declared "
                f"with sort {s}; make them agree",
            )
        return s

    def visit_other(self, t: Term) -> Sort:
        raise _fail(self.root, t, f"{type(t).__name__} is not a term of Ω_Map (Def 7)")


# -- evaluation (Def 8) ----------------------------------------------------------------


@runtime_checkable
class MapView(Protocol):
    """What term evaluation needs from a G-map (Def 8's extended algebra A_G).

    ``alpha(dart, i)``
        The i-neighbour of *dart* (the target of its unique i-arc).
    ``label(dart, embedding)``
        The *embedding*-label of *dart*, ``None`` when unlabelled (⊥).
    ``collect(dart, orbit, embedding)``
        The multiset of *embedding*-labels of the orbit ⟨orbit⟩(dart): the labels of the
        quotient G⟨o′⟩(dart)/π of the orbit graph (Def 8), one value per π-class *of that
        subgraph*.  The subgraph has only the arcs labelled in o′, so for π : ⟨o⟩ → τ
        its classes are the ⟨o ∩ o′⟩-classes: ``pos⟨0 1⟩`` of a face counts each corner
        (⟨1⟩-class) once, i.e. each vertex once unless the face meets a vertex twice.

    Darts are any hashable values; the G-map layer provides the implementations.

    Examples
    --------
    >>> from gmaprewrite.data import PAPER_ALGEBRA
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.gmap import GMap, GMapGraph
    >>> lit = GMapGraph(two_faces(), 2, (POS, COL))
    >>> fast = GMap.from_graph(two_faces(), 2, [POS, COL])
    >>> isinstance(lit, MapView), isinstance(fast, MapView)
    (True, True)
    >>> t = App("bary", (Collect("pos", OrbitType((0, 1)), NodeVar("x")),))   # barycentre of x's face
    >>> evaluate_node_term(t, assignment={"x": "a"}, view=lit, algebra=PAPER_ALGEBRA)
    Point(1, Fraction(4, 3))
    >>> evaluate_node_term(t, assignment={"x": fast.dart("a")}, view=fast, algebra=PAPER_ALGEBRA)
    Point(1, Fraction(4, 3))
    """

    def alpha(self, dart: Any, i: int) -> Any: ...

    def label(self, dart: Any, embedding: str) -> Any | None: ...

    def collect(self, dart: Any, orbit: OrbitType, embedding: str) -> Multiset: ...


@dataclass(frozen=True)
class AlgebraExtension:
    """The extended algebra A_G of a user algebra A by a G-map G (Def 8).

    Carrier of ``Node`` = the darts of the map, ``.π`` = its labelling, ``.αi`` = the
    i-neighbour, ``π⟨o′⟩`` = the multiset of the quotient labels; the user sorts and
    functions are A's.  :meth:`evaluate` is the evaluation of Def 9 under an assignment
    of the node variables.

    Examples
    --------
    >>> from gmaprewrite.data import PAPER_ALGEBRA
    >>> from gmaprewrite.examples.objects import two_faces, POS, COL
    >>> from gmaprewrite.gmap import GMapGraph
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> A_G = AlgebraExtension(GMapGraph(two_faces(), 2, (POS, COL)), PAPER_ALGEBRA)
    >>> print(A_G.evaluate(parse_term("mix(e.col, e.α2.col)"), {"e": "e"}))
    grey
    """

    view: MapView
    algebra: Algebra
    params: Mapping[str, Any] = field(default_factory=dict)

    def evaluate(self, term: Term, assignment: Mapping[str, Any]) -> Any:
        """The value of *term* with node variables read as the darts of *assignment*."""
        return evaluate_node_term(
            term,
            assignment=assignment,
            view=self.view,
            algebra=self.algebra,
            params=self.params,
        )


def evaluate_node_term(
    term: Term,
    *,
    assignment: Mapping[str, Any],
    view: MapView,
    algebra: Algebra,
    params: Mapping[str, Any] | None = None,
    variables: Mapping[Any, Any] | None = None,
) -> Any:
    """The value of *term* in the algebra A_G extended by the G-map *view* (Def 8).

    Parameters
    ----------
    term
        A term of T_ΩMap(V_L).
    assignment
        Node variable name → dart (the node part of the kernel match, Def 9).
    view
        The G-map being transformed (before the transformation).
    algebra
        The user algebra A (functions are resolved by the carriers of their arguments).
    params
        Values of the rule parameters ``$p``.
    variables
        Values of data variables :class:`~gmaprewrite.data.terms.Var`, if any.

    Raises
    ------
    EvaluationError
        When a node variable has no dart, a dart is unlabelled for an embedding read
        by ``v.π``, a parameter has no value, the view misbehaves, or a user function
        fails.

    Examples
    --------
    A one-edge map (darts 1 and 2 linked by α0, loops elsewhere), ``pos`` on ⟨1 2⟩:

    >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> class Edge:
    ...     pos = {1: Point(0, 0), 2: Point(4, 2)}
    ...     def alpha(self, d, i): return 3 - d if i == 0 else d
    ...     def label(self, d, emb): return self.pos.get(d)
    ...     def collect(self, d, orbit, emb):
    ...         return Multiset(self.pos.values() if 0 in orbit else [self.pos[d]])
    >>> t = parse_term("center(a.pos, a.α0.pos)")
    >>> evaluate_node_term(t, assignment={"a": 1}, view=Edge(), algebra=PAPER_ALGEBRA)
    Point(2, 1)
    >>> evaluate_node_term(parse_term("bary(pos<0>(a))"), assignment={"a": 2}, view=Edge(),
    ...                    algebra=PAPER_ALGEBRA)
    Point(2, 1)
    >>> Edge.pos = {1: Point(0, 0)}
    >>> evaluate_node_term(t, assignment={"a": 1}, view=Edge(), algebra=PAPER_ALGEBRA)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.EvaluationError: in center(a.pos, a.α0.pos): a.α0.pos reads the pos label of dart 2, which has none (⊥); label the pos-orbit of 2 or read another node
      - [Def 8] dart 2 is unlabelled for pos
    """
    return LiteralEvaluation(term, assignment, view, algebra, params, variables).visit(term)


class LiteralEvaluation(TermVisitor):
    """The traversal of :func:`evaluate_node_term` (Def 8): the reference every other
    evaluator of node terms (compiled, vectorised, generated, Z3) is tested against.

    Examples
    --------
    >>> from gmaprewrite.data.paper import PAPER_ALGEBRA, Point
    >>> class One:
    ...     def alpha(self, d, i): return d
    ...     def label(self, d, emb): return Point(1, 2)
    ...     def collect(self, d, orbit, emb): return Multiset([Point(1, 2)])
    >>> t = LabelOf(NodeVar("a"), "pos")
    >>> LiteralEvaluation(t, {"a": 0}, One(), PAPER_ALGEBRA).visit(t)
    Point(1, 2)
    """

    cases = MAP_CASES

    def __init__(
        self,
        term: Term,
        assignment: Mapping[str, Any],
        view: MapView,
        algebra: Algebra,
        params: Mapping[str, Any] | None = None,
        variables: Mapping[Any, Any] | None = None,
    ) -> None:
        self.term = term
        self.assignment = assignment
        self.view = view
        self.algebra = algebra
        self.pvals = params or {}
        self.vvals = variables or {}

    @staticmethod
    def _from_view(what: str, call: Any) -> Any:
        try:
            return call()
        except GmapRewriteError:
            raise
        except Exception as exc:
            raise EvaluationError(
                f"the map view failed on {what}: {type(exc).__name__}: {exc}"
            ) from exc

    def visit_node_var(self, t: NodeVar) -> Any:
        if t.name not in self.assignment:
            raise EvaluationError(
                f"in {self.term}: node variable {t.name} has no dart in the assignment; the "
                "kernel match must map every node of L used by the term"
            )
        return self.assignment[t.name]

    def visit_neighbour(self, t: Neighbour) -> Any:
        d = self.visit(t.node)
        view = self.view
        return self._from_view(f"{t} (α{t.i} of dart {d!r})", lambda: view.alpha(d, t.i))

    def visit_label_of(self, t: LabelOf) -> Any:
        d = self.visit(t.node)
        view = self.view
        v = self._from_view(f"{t} (label of dart {d!r})", lambda: view.label(d, t.embedding))
        if v is None:
            raise EvaluationError(
                f"in {self.term}: {t} reads the {t.embedding} label of dart {d!r}, which has "
                f"none (⊥); label the {t.embedding}-orbit of {d!r} or read another node",
                [Violation("Def 8", f"dart {d!r} is unlabelled for {t.embedding}", (d,))],
            )
        return v

    def visit_collect(self, t: Collect) -> Any:
        d = self.visit(t.node)
        view = self.view
        ms = self._from_view(
            f"{t} (collect at dart {d!r})", lambda: view.collect(d, t.orbit, t.embedding)
        )
        if not isinstance(ms, Multiset):
            raise EvaluationError(
                f"in {self.term}: the map view's collect returned {ms!r} for {t}; "
                "MapView.collect must return a Multiset"
            )
        return ms

    def visit_param(self, t: Param) -> Any:
        if t.name not in self.pvals:
            raise EvaluationError(
                f"in {self.term}: parameter ${t.name} has no value; pass params="
                f"{{{t.name!r}: ...}} when applying the rule"
            )
        return self.pvals[t.name]

    def visit_var(self, t: Var) -> Any:
        vvals = self.vvals
        if t in vvals:
            return vvals[t]
        if t.name in vvals:
            return vvals[t.name]
        raise EvaluationError(f"in {self.term}: variable {t.name} : {t.sort} has no value")

    def visit_const(self, t: Const) -> Any:
        return t.value

    def visit_app(self, t: App) -> Any:
        vals = tuple([self.visit(a) for a in t.args])
        try:
            return self.algebra.apply(t.name, vals)
        except EvaluationError as exc:
            raise EvaluationError(f"in {self.term}, at {t}: {exc.message}") from exc

    def visit_other(self, t: Term) -> Any:
        raise EvaluationError(f"in {self.term}: {type(t).__name__} is not a term of Ω_Map (Def 7)")

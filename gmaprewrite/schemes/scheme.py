"""Rule schemes with node variables (Def 7, paper §6.3).

A :class:`RuleScheme` is a rule ``L ← K → R`` of n-topological graphs whose node
labels are *terms* over the node variables (the node names of L): each node carries a
:class:`~gmaprewrite.category.Labels` record mapping embedding names to terms, e.g.
``Labels(pos=parse_term("a.pos + $v"))``.  Arcs are labelled by dimensions 0..n.

Construction validates everything before anything runs: L, K, R are n-topological
graphs, ``L ← K → R`` satisfies Def 1 (read on the term labels, embedding by
embedding), every label kind is a declared embedding, and every term type-checks
against the signature, the embeddings, the dimension, the nodes of L and the rule
parameters (:func:`~gmaprewrite.schemes.terms.check_term`).

:func:`scheme_graph` builds the graphs from short descriptions (text terms are parsed),
and :meth:`RuleScheme.from_sides` takes K as the common part of L and R.
:func:`complete_labels` adds the *implicit* labels a modeller leaves out (reading the
old value ``p.π`` where nothing changes) — see its docstring for the exact rules.

Examples
--------
The vertex translation of paper Fig 30 (one node, relabelled from ``a.pos`` to
``a.pos + v``):

>>> from gmaprewrite.data import PAPER_ALGEBRA
>>> from gmaprewrite.gmap.orbit_type import Embedding
>>> pos = Embedding.parse("pos: <1 2> -> point2D")
>>> L = scheme_graph(2, ["a"], [], {"a": {"pos": "a.pos"}})
>>> R = scheme_graph(2, ["a"], [], {"a": {"pos": "a.pos + $v"}}, params={"v": "vector2D"})
>>> s = RuleScheme.from_sides("translate", 2, [pos], L, R, PAPER_ALGEBRA,
...                           params={"v": "vector2D"})
>>> print(s)
rule translate (dimension 2; pos: ⟨1 2⟩ → point2D; parameters $v : vector2D)
  L: a[pos = a.pos]
  K: a
  R: a[pos = a.pos + $v]
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field

from ..category.graph import Graph
from ..category.labels import Labels, label_meet
from ..category.notation import fmt_element as _fmt
from ..category.rule import Rule, rule_violations
from ..data.algebra import Algebra
from ..data.terms import Term
from ..errors import GmapRewriteError, RuleError, TypeCheckError, Violation
from ..gmap.orbit_type import Embedding
from ..gmap.topological import orbit_classes, topological_violations
from .parser import parse_term
from .terms import LabelOf, NodeVar, check_term

__all__ = [
    "RuleScheme",
    "complete_labels",
    "complete_scheme",
    "is_scheme",
    "scheme_graph",
    "scheme_violations",
]

Node = Hashable


def scheme_graph(
    dimension: int,
    nodes: Iterable[Node],
    arcs: Iterable[tuple[Node, Node, int]],
    labels: Mapping[Node, Mapping[str, str | Term]] | None = None,
    *,
    params: Mapping[str, str] | None = None,
) -> Graph:
    """A graph scheme: nodes, undirected α-links ``(u, v, i)`` and term labels.

    Terms given as text are parsed with :func:`~gmaprewrite.schemes.parse_term`
    (``params`` gives the sorts of ``$p``).  A link ``(u, u, i)`` is an i-loop.
    Nothing is added implicitly: a rule graph only has the links it states.

    Examples
    --------
    >>> G = scheme_graph(2, ["a", "b"], [("a", "b", 0), ("a", "a", 2)],
    ...                  {"a": {"col": "a.col"}})
    >>> print(G)
    V = {a:{col: a.col}, b:⊥}; E = {a –0– b, a –2– a}
    """
    node_list = list(nodes)
    recs: dict[Node, Labels] = {}
    for v, kinds in (labels or {}).items():
        parsed = {}
        for k, t in kinds.items():
            parsed[k] = parse_term(t, params=params) if isinstance(t, str) else t
        recs[v] = Labels(parsed)
    for u, v, i in arcs:
        if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i <= dimension:
            raise RuleError(
                f"link {u!r}–{v!r} has label {i!r}; links of a {dimension}-rule are labelled "
                f"0..{dimension}"
            )
    return Graph.undirected(node_list, list(arcs), recs)


def _describe_graph(G: Graph) -> str:
    parts = []
    for v, lab in G.node_items():
        if lab:
            inner = ", ".join(f"{k} = {t}" for k, t in lab.items())
            parts.append(f"{_fmt(v)}[{inner}]")
        else:
            parts.append(_fmt(v))
    links = [f"{_fmt(s)}–{i}–{_fmt(t)}" for _, s, t, i, _ in G.links()]
    out = " ".join(parts)
    return out + (f"; {' '.join(links)}" if links else "")


def _label_violations(
    G: Graph,
    side: str,
    *,
    dimension: int,
    embeddings: Mapping[str, Embedding],
    algebra: Algebra,
    nodes: Iterable[Node],
    params: Mapping[str, str],
) -> list[Violation]:
    out = []
    node_set = set(nodes)
    for v, lab in G.node_items():
        if lab is None:
            continue
        if not isinstance(lab, Labels):
            out.append(
                Violation(
                    "Def 7 labels",
                    f"node {_fmt(v)} of {side} is labelled {lab!r}; scheme nodes carry records "
                    "embedding name → term, e.g. Labels(pos=parse_term('a.pos'))",
                    (v,),
                )
            )
            continue
        for kind, term in lab.items():
            if kind not in embeddings:
                out.append(
                    Violation(
                        "Def 7 labels",
                        f"node {_fmt(v)} of {side} has a label for {kind!r}, which is not a "
                        f"declared embedding ({', '.join(embeddings) or 'none declared'})",
                        (v,),
                        details=(("side", side), ("embedding", kind)),
                    )
                )
                continue
            if not isinstance(term, Term):
                out.append(
                    Violation(
                        "Def 7 labels",
                        f"the {kind} label of node {_fmt(v)} in {side} is {term!r}, not a term",
                        (v,),
                        details=(("side", side), ("embedding", kind)),
                    )
                )
                continue
            try:
                check_term(
                    term,
                    signature=algebra.signature,
                    embeddings=embeddings,
                    dimension=dimension,
                    nodes=node_set,
                    params=params,
                    expected=embeddings[kind].sort,
                )
            except TypeCheckError as exc:
                at = () if exc.subterm is None else (("subterm", exc.subterm),)
                out.append(
                    Violation(
                        "Def 7 terms",
                        f"the {kind} term of node {_fmt(v)} in {side} is ill-typed: {exc.message}",
                        (v,),
                        details=(("side", side), ("embedding", kind), *at),
                    )
                )
    return out


def scheme_violations(
    L: Graph,
    K: Graph,
    R: Graph,
    *,
    dimension: int,
    embeddings: Iterable[Embedding],
    algebra: Algebra,
    params: Mapping[str, str] | None = None,
) -> list[Violation]:
    """Why ``L ← K → R`` is not a rule scheme (Def 7): topology, Def 1, labels, terms.

    Examples
    --------
    >>> from gmaprewrite.data import PAPER_ALGEBRA
    >>> from gmaprewrite.examples.objects import COL
    >>> L = scheme_graph(2, ["a"], [], {"a": {"col": "a.col"}})
    >>> R = scheme_graph(2, ["a"], [], {"a": {"col": "a.pos"}})       # pos is not declared
    >>> problems = scheme_violations(L, L.unlabelled(), R, dimension=2, embeddings=[COL],
    ...                              algebra=PAPER_ALGEBRA)
    >>> print(problems[0])
    [Def 7 terms] the col term of node a in R is ill-typed: in a.pos: unknown embedding 'pos' ...
    """
    embs = {e.name: e for e in embeddings}
    out: list[Violation] = []
    for e in embs.values():
        if e.orbit.max_dim() > dimension:
            out.append(
                Violation(
                    "Def 5",
                    f"embedding {e} has an orbit beyond dimension {dimension}",
                    details=(("embedding", e.name),),
                )
            )
    for side, G in (("L", L), ("K", K), ("R", R)):
        for v in topological_violations(G, dimension):
            out.append(
                Violation(
                    v.condition,
                    f"in {side}: {v.message}",
                    v.elements,
                    v.clause,
                    (*v.details, ("side", side)),
                )
            )
    for side, G in (("L", L), ("R", R)):
        for v in G.nodes:
            if not (isinstance(v, str) and v.isidentifier()):
                out.append(
                    Violation(
                        "Def 7 node variables",
                        f"node {v!r} of {side} is not an identifier; the nodes of a scheme are "
                        "its node variables (write them like a, e1, u)",
                        (v,),
                    )
                )
    if out:
        return out
    out += rule_violations(L, K, R)
    for side, G in (("L", L), ("K", K), ("R", R)):
        out += _label_violations(
            G,
            side,
            dimension=dimension,
            embeddings=embs,
            algebra=algebra,
            nodes=L.nodes,
            params=dict(params or {}),
        )
    return out


def is_scheme(
    L: Graph,
    K: Graph,
    R: Graph,
    *,
    dimension: int,
    embeddings: Iterable[Embedding],
    algebra: Algebra,
    params: Mapping[str, str] | None = None,
) -> bool:
    """True when ``L ← K → R`` is a rule scheme (Def 7); :func:`scheme_violations` says
    why not.

    Examples
    --------
    >>> from gmaprewrite.data import PAPER_ALGEBRA
    >>> from gmaprewrite.schemes.library import load_library
    >>> s = load_library()["red_face"]
    >>> is_scheme(s.L, s.K, s.R, dimension=2, embeddings=s.embeddings, algebra=PAPER_ALGEBRA)
    True
    >>> is_scheme(s.L, s.K, s.R, dimension=2, embeddings=[], algebra=PAPER_ALGEBRA)
    False
    """
    return not scheme_violations(
        L, K, R, dimension=dimension, embeddings=embeddings, algebra=algebra, params=params
    )


@dataclass(frozen=True, repr=False)
class RuleScheme:
    """A rule scheme ``L ← K → R`` on node-variable terms (Def 7).

    Parameters
    ----------
    name
        The rule's name.
    dimension
        n: arcs are labelled 0..n.
    embeddings
        The embedding operations the terms may use (and that label the rule's nodes).
    L, K, R
        Graph schemes (node labels ``Labels`` records of terms).
    algebra
        The user algebra (its signature types the terms).
    params
        Rule parameters ``{name: sort}`` (written ``$name`` in terms).
    hooks
        One node of L per connected component, used to match from hook darts; empty
        means "the first node of each component in L's order".
    doc
        A sentence saying what the rule does.

    Raises
    ------
    RuleError
        With every violation of :func:`scheme_violations`.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> s = load_library()["fold_edge"]
    >>> s.name, s.dimension, s.params, s.hooks
    ('fold_edge', 2, {'w': 'vector2D'}, ('i',))
    >>> str(s.term("R", "u", "pos")), s.term("L", "i", "pos") is None
    ('center(i.pos, k.pos) + $w', True)
    >>> sorted(s.rule.added_nodes)
    ['u', 'v']
    """

    name: str
    dimension: int
    embeddings: tuple[Embedding, ...]
    L: Graph
    K: Graph
    R: Graph
    algebra: Algebra = field(repr=False, compare=False)
    params: Mapping[str, str] = field(default_factory=dict)
    hooks: tuple[Node, ...] = ()
    doc: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "embeddings", tuple(self.embeddings))
        object.__setattr__(self, "params", dict(self.params))
        object.__setattr__(self, "hooks", tuple(self.hooks))
        problems = scheme_violations(
            self.L,
            self.K,
            self.R,
            dimension=self.dimension,
            embeddings=self.embeddings,
            algebra=self.algebra,
            params=self.params,
        )
        for h in self.hooks:
            if not self.L.has_node(h):
                problems.append(Violation("hooks", f"hook {_fmt(h)} is not a node of L", (h,)))
        if problems:
            raise RuleError(
                f"rule scheme {self.name!r} is malformed (Def 7): {len(problems)} problem(s)",
                problems,
            )
        if not self.hooks:
            object.__setattr__(self, "hooks", tuple(_component_roots(self.L)))
        else:
            roots = _component_roots(self.L)
            comp = _components(self.L)
            covered = {comp[h] for h in self.hooks}
            missing = [r for r in roots if comp[r] not in covered]
            if missing or len(covered) != len(self.hooks):
                raise RuleError(
                    f"rule scheme {self.name!r}: give exactly one hook per connected component "
                    f"of L (components without a hook start at {', '.join(map(_fmt, missing))})"
                )

    # -- construction ----------------------------------------------------------------------
    @classmethod
    def from_sides(
        cls,
        name: str,
        dimension: int,
        embeddings: Iterable[Embedding],
        L: Graph,
        R: Graph,
        algebra: Algebra,
        *,
        params: Mapping[str, str] | None = None,
        hooks: Iterable[Node] = (),
        doc: str = "",
        complete: bool = False,
    ) -> RuleScheme:
        """The scheme whose interface K is the common part of L and R.

        K has the nodes of both sides and the links of both sides; a node keeps in K
        the embedding terms that are *syntactically equal* in L and R (the others are
        relabelled, hence unlabelled in K).  With ``complete=True`` the implicit labels
        of :func:`complete_labels` are added first.

        Examples
        --------
        >>> from gmaprewrite.data import PAPER_ALGEBRA
        >>> from gmaprewrite.examples.objects import COL
        >>> L = scheme_graph(2, ["a"], [], {"a": {"col": "a.col"}})
        >>> R = scheme_graph(2, ["a"], [], {"a": {"col": "mix(a.col, a.α2.col)"}})
        >>> print(RuleScheme.from_sides("blend", 2, [COL], L, R, PAPER_ALGEBRA).K)
        V = {a:⊥}; E = {}
        """
        embs = tuple(embeddings)
        if complete:
            L, R = complete_labels(L, R, dimension, embs)
        nodes = [v for v in L.nodes if R.has_node(v)]
        arcs = {e: L.ends(e) for e in L.arcs if R.has_arc(e) and R.ends(e) == L.ends(e)}
        nl = {v: label_meet(L.node_label(v), R.node_label(v)) for v in nodes}
        el = {e: L.arc_label(e) for e in arcs}
        K = Graph(nodes, arcs, nl, el)
        return cls(name, dimension, embs, L, K, R, algebra, params or {}, tuple(hooks), doc)

    # -- views ---------------------------------------------------------------------------------
    @property
    def rule(self) -> Rule:
        """The scheme as a :class:`~gmaprewrite.category.Rule` (labels are terms)."""
        return Rule(self.L, self.K, self.R, name=self.name)

    def embedding(self, name: str) -> Embedding:
        """The declared embedding called *name*.

        Examples
        --------
        >>> from gmaprewrite.schemes.library import load_library
        >>> print(load_library()["red_face"].embedding("col"))
        col: ⟨0 1⟩ → color
        >>> load_library()["red_face"].embedding("pos")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.GmapRewriteError: rule 'red_face' declares no embedding 'pos'
        """
        for e in self.embeddings:
            if e.name == name:
                return e
        raise GmapRewriteError(f"rule {self.name!r} declares no embedding {name!r}")

    @property
    def embeddings_by_name(self) -> dict[str, Embedding]:
        return {e.name: e for e in self.embeddings}

    def term(self, side: str, node: Node, embedding: str) -> Term | None:
        """The term labelling *node* for *embedding* in side ``"L"``, ``"K"`` or ``"R"``."""
        G = {"L": self.L, "K": self.K, "R": self.R}[side]
        lab = G.node_label(node)
        return None if lab is None else lab.get(embedding)

    def __repr__(self) -> str:
        """``load_rules(<rule file text>)[name]``: evaluates back to an equal scheme with
        ``from gmaprewrite.schemes.rulefile import load_rules`` in scope, for schemes over
        the paper's algebra (the default of :func:`load_rules`)."""
        from .rulefile import scheme_to_text

        return f"load_rules({scheme_to_text(self)!r})[{self.name!r}]"

    def __str__(self) -> str:
        head = f"rule {self.name} (dimension {self.dimension}"
        if self.embeddings:
            head += "; " + ", ".join(str(e) for e in self.embeddings)
        if self.params:
            head += "; parameters " + ", ".join(f"${k} : {s}" for k, s in self.params.items())
        head += ")"
        return "\n".join(
            [
                head,
                f"  L: {_describe_graph(self.L)}",
                f"  K: {_describe_graph(self.K)}",
                f"  R: {_describe_graph(self.R)}",
            ]
        )

    def _repr_svg_(self) -> str | None:
        """Jupyter display (drawn by :mod:`gmaprewrite.draw`, imported on demand)."""
        from gmaprewrite.draw import repr_svg

        return repr_svg(self)

    def _repr_png_(self) -> bytes | None:
        """Jupyter display as PNG (see :meth:`_repr_svg_`)."""
        from gmaprewrite.draw import repr_png

        return repr_png(self)


def _components(G: Graph) -> dict[Node, Node]:
    from ..category.unionfind import UnionFind

    uf = UnionFind(G.nodes)
    for e in G.arcs:
        s, t = G.ends(e)
        uf.union(s, t)
    first: dict[Node, Node] = {}
    out = {}
    for v in G.nodes:
        r = uf.find(v)
        first.setdefault(r, v)
        out[v] = first[r]
    return out


def _component_roots(G: Graph) -> list[Node]:
    comp = _components(G)
    return [v for v in G.nodes if comp[v] == v]


# -- implicit labels -----------------------------------------------------------------------------
def _set(labels: dict[Node, dict[str, Term]], v: Node, kind: str, term: Term) -> None:
    labels.setdefault(v, {})[kind] = term


def complete_labels(
    L: Graph, R: Graph, dimension: int, embeddings: Iterable[Embedding]
) -> tuple[Graph, Graph]:
    """Add the implicit labels a modeller leaves out, so that the scheme satisfies Def 1.

    For each embedding π: ⟨o⟩ → τ, in this order (only missing π-labels are added;
    explicit ones are never changed):

    1. a preserved node labelled in R but not in L gets ``p.π`` in L (a relabelling
       reads the old value); one labelled in L but not in R gets the same term in R
       (the value is kept);
    2. an added node w gets the π-term of the first node of its R⟨o⟩-orbit that has an
       explicit one; if there is none but the orbit holds preserved nodes, w inherits
       ``p.π`` from the first such p (in L's order), and p gets ``p.π`` in L and R —
       the added darts join an existing orbit and take its value; otherwise w stays
       unlabelled and Def 1 (2) reports it;
    3. a deleted node v gets the π-term of the first explicitly labelled node of its
       L⟨o⟩-orbit, or else ``r.π`` for the first node r of that orbit (any node of one
       orbit reads the same value; one canonical r keeps the terms syntactically equal);
    4. a preserved node p unlabelled on both sides whose L⟨o⟩-orbit is labelled while
       its R⟨o⟩-orbit is not gets ``p.π`` in L and R: it keeps its value (without it the
       propagated L would label p and the propagated R would not, breaking Def 1).

    This is what Jerboa does implicitly.  The completed scheme is an ordinary scheme:
    the checkers of Theorems 1–4 see the completed labels.

    Examples
    --------
    >>> from gmaprewrite.gmap.orbit_type import Embedding
    >>> col = Embedding.parse("col: <0 1> -> color")
    >>> L = scheme_graph(2, ["i"], [("i", "i", 2)])
    >>> R = scheme_graph(2, ["i", "u"], [("i", "u", 0), ("i", "i", 2), ("u", "u", 2)])
    >>> L2, R2 = complete_labels(L, R, 2, [col])
    >>> print(L2.node_label("i")["col"], R2.node_label("u")["col"])
    i.col i.col
    """
    embs = list(embeddings)
    lab_L: dict[Node, dict[str, Term]] = {
        v: dict(lab) for v, lab in L.node_items() if lab is not None
    }
    lab_R: dict[Node, dict[str, Term]] = {
        v: dict(lab) for v, lab in R.node_items() if lab is not None
    }
    preserved = [v for v in L.nodes if R.has_node(v)]
    order = {v: k for k, v in enumerate(L.nodes)}

    def cur(labels: dict[Node, dict[str, Term]], v: Node, kind: str) -> Term | None:
        return labels.get(v, {}).get(kind)

    for emb in embs:
        k = emb.name
        # 1. preserved nodes
        for p in preserved:
            tl, tr = cur(lab_L, p, k), cur(lab_R, p, k)
            if tr is not None and tl is None:
                _set(lab_L, p, k, LabelOf(NodeVar(str(p)), k))
            elif tl is not None and tr is None:
                _set(lab_R, p, k, tl)
        # 2. added nodes
        for cls in orbit_classes(R, emb.orbit):
            added = [w for w in _in_order(R, cls) if not L.has_node(w)]
            missing = [w for w in added if cur(lab_R, w, k) is None]
            if not missing:
                continue
            explicit = next(
                (cur(lab_R, v, k) for v in _in_order(R, cls) if cur(lab_R, v, k) is not None),
                None,
            )
            if explicit is None:
                kept = sorted((v for v in cls if L.has_node(v)), key=order.__getitem__)
                if not kept:
                    continue
                p = kept[0]
                explicit = LabelOf(NodeVar(str(p)), k)
                if cur(lab_L, p, k) is None and cur(lab_R, p, k) is None:
                    _set(lab_L, p, k, explicit)
                    _set(lab_R, p, k, explicit)
            for w in missing:
                _set(lab_R, w, k, explicit)
        # 3. deleted nodes
        for cls in orbit_classes(L, emb.orbit):
            deleted = [v for v in cls if not R.has_node(v) and cur(lab_L, v, k) is None]
            if not deleted:
                continue
            ordered = sorted(cls, key=order.__getitem__)
            explicit = next((cur(lab_L, v, k) for v in ordered if cur(lab_L, v, k)), None)
            term = explicit if explicit is not None else LabelOf(NodeVar(str(ordered[0])), k)
            for v in deleted:
                _set(lab_L, v, k, term)
        # 4. preserved nodes whose L-orbit is labelled but whose R-orbit would not be
        r_classes = {v: cls for cls in orbit_classes(R, emb.orbit) for v in cls}
        for cls in orbit_classes(L, emb.orbit):
            if not any(cur(lab_L, v, k) is not None for v in cls):
                continue
            for p in sorted((v for v in cls if R.has_node(v)), key=order.__getitem__):
                if cur(lab_L, p, k) is not None or cur(lab_R, p, k) is not None:
                    continue
                if any(cur(lab_R, w, k) is not None for w in r_classes[p]):
                    continue
                keep = LabelOf(NodeVar(str(p)), k)
                _set(lab_L, p, k, keep)
                _set(lab_R, p, k, keep)

    def rebuild(G: Graph, labels: dict[Node, dict[str, Term]]) -> Graph:
        return G.with_node_labels({v: Labels(labels.get(v, {})) for v in G.nodes})

    return rebuild(L, lab_L), rebuild(R, lab_R)


def _in_order(G: Graph, cls: Iterable[Node]) -> list[Node]:
    s = set(cls)
    return [v for v in G.nodes if v in s]


def complete_scheme(scheme: RuleScheme, embeddings: Iterable[Embedding] = ()) -> RuleScheme:
    """*scheme* over its embeddings plus *embeddings*, with the implicit labels of
    :func:`complete_labels` added; an explicit interface K is kept and receives a label
    wherever the completion put the same term on both sides of a preserved node.

    Returns *scheme* itself when nothing changes.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL
    >>> from gmaprewrite.schemes.library import load_library
    >>> s = complete_scheme(load_library()["fold_edge"], [COL])      # fold_edge only writes pos
    >>> [e.name for e in s.embeddings], str(s.term("R", "v", "col")), str(s.term("K", "i", "col"))
    (['pos', 'col'], 'i.col', 'i.col')
    >>> complete_scheme(s) is s
    True
    """
    embs = list(scheme.embeddings)
    names = {e.name for e in embs}
    for e in embeddings:
        if e.name not in names:
            embs.append(e)
            names.add(e.name)
    L2, R2 = complete_labels(scheme.L, scheme.R, scheme.dimension, embs)
    if L2 == scheme.L and R2 == scheme.R and len(embs) == len(scheme.embeddings):
        return scheme
    k_labels: dict[Node, Labels] = {}
    for p, klab in scheme.K.node_items():
        rec = dict(klab) if klab is not None else {}
        l_old, r_old = scheme.L.node_label(p) or {}, scheme.R.node_label(p) or {}
        l_new, r_new = L2.node_label(p) or {}, R2.node_label(p) or {}
        for kind, term in l_new.items():
            added = kind not in l_old or kind not in r_old
            if kind not in rec and added and r_new.get(kind) == term:
                rec[kind] = term
        k_labels[p] = Labels(rec)
    K2 = scheme.K.with_node_labels(k_labels)
    return RuleScheme(
        scheme.name,
        scheme.dimension,
        tuple(embs),
        L2,
        K2,
        R2,
        scheme.algebra,
        scheme.params,
        scheme.hooks,
        scheme.doc,
    )

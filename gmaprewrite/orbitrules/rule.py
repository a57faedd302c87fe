"""Rules with orbit variables (Poudret et al. 2008; Jerboa, Belhaouari et al. 2014).

An :class:`OrbitRule` of dimension n has an **orbit type** ⟨o⟩ = (o_0 … o_{k−1}),
distinct dimensions of [0, n] (the orbit of its hooks).  Each node of L and R carries
an **orbit word** of length k over [0, n] ∪ {_} (:mod:`.words`): the node stands for a
whole copy of the matched ⟨o⟩-orbit, whose o_p-arcs are renamed w[p] (deleted for _).
Explicit arcs ``a –i– b`` link the copies dart by dart; a loop ``a –i– a`` puts an
i-loop on every dart of the copy.  Every connected component of L has one **hook**
whose word is ⟨o⟩ itself (the identity renaming: the hook is matched to a full orbit).
R nodes carry embedding expressions (:mod:`.terms`), evaluated per matched dart; a
node without an expression for an embedding takes the value of its orbit in the result
(one expression per embedding orbit is enough, as in Jerboa).

L nodes are matched, R nodes are the result; nodes in both are preserved, nodes only
in L deleted, nodes only in R added.  Construction checks the *structure* (words of
the right length, dimensions in range, arcs between existing nodes, one hook per
component of L, expressions well typed); the *topological and embedding conditions*
are reported, not enforced, by :func:`~gmaprewrite.orbitrules.conditions.rule_violations`
— so that broken rules can be built, checked and given counterexamples.

Examples
--------
Triangulation of any face (one rule for every face size):

>>> from gmaprewrite.gmap.orbit_type import Embedding
>>> tri = OrbitRule(
...     "triangulate", 2, (0, 1),
...     left={"n0": "<0 1>"},
...     right={"n0": "<0 _>", "n1": "<_ 2>", "n2": "<1 2>"},
...     right_arcs=[("n0", "n1", 1), ("n1", "n2", 0)],
...     expressions={"n2": {"pos": "bary(pos<0 1>(n0))"}},
...     embeddings=[Embedding.parse("pos: <1 2> -> point2D")])
>>> sorted(tri.preserved), sorted(tri.added), tri.hooks
(['n0'], ['n1', 'n2'], ('n0',))
>>> print(tri)
rule triangulate (dimension 2, orbit <0 1>; pos: ⟨1 2⟩ → point2D)
  L: n0<0 1>
  R: n0<0 _> n1<_ 2> n2<1 2>[pos = bary(pos⟨0 1⟩(n0))]; n0–1–n1 n1–0–n2
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from ..category.unionfind import UnionFind
from ..data.algebra import Algebra
from ..data.terms import Term
from ..errors import GmapRewriteError, RuleError, TypeCheckError, Violation
from ..gmap.orbit_type import Embedding
from .preconditions import Precondition, as_precondition
from .terms import check_expression, parse_expression
from .words import Word, format_word, parse_word, word_dims

__all__ = ["Arc", "OrbitRule"]

#: An explicit arc ``(u, v, i)`` (undirected; ``u == v`` is a loop).
Arc = tuple[str, str, int]


def _as_word(w: Any, where: str) -> Word:
    if isinstance(w, str):
        return parse_word(w)
    try:
        return tuple(None if x is None or x == -1 or x == "_" else int(x) for x in w)
    except (TypeError, ValueError):
        raise RuleError(f"{where}: {w!r} is not an orbit word; write e.g. '<0 _ 2>'") from None


def _arcs(arcs: Iterable[Arc], side: str) -> tuple[Arc, ...]:
    out: list[Arc] = []
    seen = set()
    for a in arcs:
        try:
            u, v, i = a
        except (TypeError, ValueError):
            raise RuleError(f"an arc of {side} is {a!r}; write arcs as (u, v, i)") from None
        key = (frozenset((u, v)), i)
        if key in seen:
            continue
        seen.add(key)
        out.append((str(u), str(v), i))
    return tuple(out)


class OrbitRule:
    """A rule with orbit variables: orbit-labelled nodes, explicit arcs, hooks, expressions.

    Parameters
    ----------
    name
        The rule's name.
    dimension
        n: dimensions are 0..n.
    orbit
        The orbit type ⟨o⟩ of the hooks, an ordered tuple of distinct dimensions (or
        text ``"<0 1>"``); the words of every node have its length.
    left, right
        ``{node: word}`` for L and R (words as text ``"<0 _>"`` or tuples with
        ``None``/``-1`` for ``_``), in the order to keep.
    left_arcs, right_arcs
        Explicit undirected arcs ``(u, v, i)``.
    hooks
        One L node per connected component of L (default: the first node of each).
    expressions
        ``{R node: {embedding: term}}`` (text is parsed with
        :func:`~gmaprewrite.orbitrules.terms.parse_expression`).
    embeddings
        The embeddings the expressions define (π: ⟨e⟩ → τ).
    algebra
        The data algebra (default :data:`~gmaprewrite.orbitrules.algebra.MODELLER_ALGEBRA`).
    params
        Rule parameters ``{name: sort}`` (``$name`` in expressions).
    doc
        What the rule does.
    requires
        Pre-conditions on the matched map (:mod:`.preconditions`: ``"triangles"``,
        ``"faces K"``, ``"closed"`` … or :class:`~.preconditions.Precondition` values),
        checked before every application.

    Raises
    ------
    RuleError
        On a structural error, with every violation.
    """

    __slots__ = (
        "_engine",
        "_key",
        "algebra",
        "dimension",
        "doc",
        "embeddings",
        "expressions",
        "hooks",
        "left",
        "left_arcs",
        "name",
        "orbit",
        "params",
        "requires",
        "right",
        "right_arcs",
    )

    def __init__(
        self,
        name: str,
        dimension: int,
        orbit: Iterable[int] | str,
        *,
        left: Mapping[str, Any],
        right: Mapping[str, Any],
        left_arcs: Iterable[Arc] = (),
        right_arcs: Iterable[Arc] = (),
        hooks: Iterable[str] = (),
        expressions: Mapping[str, Mapping[str, Term | str]] | None = None,
        embeddings: Iterable[Embedding | str] = (),
        algebra: Algebra | None = None,
        params: Mapping[str, str] | None = None,
        doc: str = "",
        requires: Iterable[Precondition | str] = (),
    ) -> None:
        if algebra is None:
            from .algebra import MODELLER_ALGEBRA

            algebra = MODELLER_ALGEBRA
        problems: list[Violation] = []
        if not isinstance(dimension, int) or isinstance(dimension, bool) or dimension < 0:
            raise RuleError(
                f"rule {name!r}: the dimension must be a natural number, not {dimension!r}"
            )
        o = parse_word(orbit) if isinstance(orbit, str) else tuple(orbit)
        if any(x is None for x in o):
            raise RuleError(f"rule {name!r}: the orbit type {format_word(o)} may not contain '_'")
        o = tuple(int(x) for x in o)  # type: ignore[arg-type]
        if len(set(o)) != len(o) or any(not 0 <= x <= dimension for x in o):
            problems.append(
                Violation(
                    "orbit type",
                    f"the orbit type {format_word(o)} must list distinct dimensions of "
                    f"[0, {dimension}]",
                )
            )
        embs = tuple(Embedding.parse(e) if isinstance(e, str) else e for e in embeddings)
        pars = dict(params or {})
        reqs: list[Precondition] = []
        for k, p in enumerate(requires):
            try:
                pre = as_precondition(p)
            except RuleError as exc:
                problems.append(Violation("requires", exc.message, (), details=(("requires", k),)))
                continue
            for why in pre.problems(dimension):
                problems.append(Violation("requires", why, (), details=(("requires", k),)))
            if pre not in reqs:
                reqs.append(pre)
        L = {str(k): _as_word(w, f"L node {k}") for k, w in left.items()}
        R = {str(k): _as_word(w, f"R node {k}") for k, w in right.items()}
        la = _arcs(left_arcs, "L")
        ra = _arcs(right_arcs, "R")
        for side, nodes, arcs in (("L", L, la), ("R", R, ra)):
            for v, w in nodes.items():
                if not v.isidentifier() or "__" in v:
                    problems.append(
                        Violation(
                            "node names",
                            f"node {v!r} of {side} must be an identifier without '__' "
                            "(reserved for unfolded names)",
                            (v,),
                            details=(("side", side),),
                        )
                    )
                if len(w) != len(o):
                    problems.append(
                        Violation(
                            "orbit words",
                            f"node {v} of {side} is labelled {format_word(w)}, of length "
                            f"{len(w)}; every word of the rule has the length of the orbit "
                            f"type {format_word(o)} ({len(o)})",
                            (v,),
                            clause="length",
                            details=(("side", side),),
                        )
                    )
                letters = [x for x in w if x is not None]
                if any(not 0 <= x <= dimension for x in letters):
                    problems.append(
                        Violation(
                            "orbit words",
                            f"node {v} of {side} is labelled {format_word(w)}: letters are "
                            f"dimensions 0..{dimension} or _",
                            (v,),
                            clause="range",
                            details=(("side", side),),
                        )
                    )
                if len(set(letters)) != len(letters):
                    problems.append(
                        Violation(
                            "orbit words",
                            f"node {v} of {side} is labelled {format_word(w)}: a dimension "
                            "appears twice (each copy would have two arcs of that dimension)",
                            (v,),
                            clause="distinct",
                            details=(("side", side),),
                        )
                    )
            for u, v, i in arcs:
                for x in (u, v):
                    if x not in nodes:
                        problems.append(
                            Violation(
                                "arcs",
                                f"arc {u}–{i}–{v} of {side}: {x} is not a node of {side}",
                                (u, v),
                                details=(("side", side), ("arc", (u, v, i))),
                            )
                        )
                if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i <= dimension:
                    problems.append(
                        Violation(
                            "arcs",
                            f"arc {u}–{i}–{v} of {side}: labels are 0..{dimension}",
                            (u, v),
                            details=(("side", side), ("arc", (u, v, i))),
                        )
                    )
        if not L:
            problems.append(Violation("hooks", "L has no node: nothing can be matched"))
        # hooks: one per component of L
        uf = UnionFind(L)
        for u, v, _i in la:
            if u in L and v in L:
                uf.union(u, v)
        comps: dict[Hashable, list[str]] = {}
        for v in L:
            comps.setdefault(uf.find(v), []).append(v)
        hk = tuple(str(h) for h in hooks)
        if not hk:
            hk = tuple(c[0] for c in comps.values())
        covered: dict[Hashable, str] = {}
        for h in hk:
            if h not in L:
                problems.append(Violation("hooks", f"hook {h} is not a node of L", (h,)))
                continue
            r = uf.find(h)
            if r in covered:
                problems.append(
                    Violation(
                        "hooks",
                        f"hooks {covered[r]} and {h} are in one connected component of L; give "
                        "exactly one hook per component",
                        (covered[r], h),
                    )
                )
            covered[r] = h
        for r, members in comps.items():
            if r not in covered:
                problems.append(
                    Violation(
                        "hooks",
                        f"the component of L with {', '.join(members)} has no hook (every L node "
                        "must be connected to a hook)",
                        tuple(members),
                    )
                )
        # expressions
        exprs: dict[str, dict[str, Term]] = {}
        emb_names = {e.name: e for e in embs}
        for v, kinds in (expressions or {}).items():
            v = str(v)
            if v not in R:
                problems.append(
                    Violation(
                        "expressions",
                        f"an expression is given for {v}, which is not a node of R "
                        "(expressions label the result)",
                        (v,),
                    )
                )
                continue
            for k, t in kinds.items():
                if k not in emb_names:
                    problems.append(
                        Violation(
                            "expressions",
                            f"node {v} has an expression for {k!r}, which is not a declared "
                            f"embedding ({', '.join(emb_names) or 'none'})",
                            (v,),
                            details=(("side", "R"), ("embedding", k)),
                        )
                    )
                    continue
                try:
                    term = parse_expression(t, params=pars) if isinstance(t, str) else t
                    check_expression(
                        term,
                        algebra=algebra,
                        embeddings=embs,
                        dimension=dimension,
                        nodes=L,
                        params=pars,
                        expected=emb_names[k].sort,
                    )
                except (TypeCheckError, GmapRewriteError) as exc:
                    problems.append(
                        Violation(
                            "expressions",
                            f"the {k} expression of {v} is not a well-typed term over the L "
                            f"nodes: {exc.message}",
                            (v,),
                            details=(
                                ("side", "R"),
                                ("embedding", k),
                                ("subterm", getattr(exc, "subterm", None)),
                            ),
                        )
                    )
                    continue
                exprs.setdefault(v, {})[k] = term
        if problems:
            raise RuleError(
                f"orbit rule {name!r} is malformed: {len(problems)} problem(s)", problems
            )
        self.name = str(name)
        self.dimension = int(dimension)
        self.orbit: tuple[int, ...] = o  # type: ignore[assignment]
        self.left: dict[str, Word] = L
        self.right: dict[str, Word] = R
        self.left_arcs = la
        self.right_arcs = ra
        self.hooks: tuple[str, ...] = hk
        self.expressions: dict[str, dict[str, Term]] = exprs
        self.embeddings: tuple[Embedding, ...] = embs
        self.algebra = algebra
        self.params: dict[str, str] = pars
        self.doc = doc
        self.requires: tuple[Precondition, ...] = tuple(reqs)
        # the engine's compiled forms, per map embeddings (not part of the value)
        self._engine: dict[Any, Any] = {}
        self._key = (
            self.name,
            self.dimension,
            self.orbit,
            tuple(L.items()),
            tuple(R.items()),
            frozenset((frozenset((u, v)), i) for u, v, i in la),
            frozenset((frozenset((u, v)), i) for u, v, i in ra),
            self.hooks,
            tuple(sorted((v, k, t) for v, kk in exprs.items() for k, t in kk.items())),
            embs,
            tuple(sorted(pars.items())),
            self.requires,
        )

    def __setattr__(self, name: str, value: Any) -> None:
        if hasattr(self, "_key"):
            raise AttributeError("OrbitRule is immutable")
        object.__setattr__(self, name, value)

    # -- views ------------------------------------------------------------------------------
    @property
    def preserved(self) -> tuple[str, ...]:
        """Nodes of L and R (L's order)."""
        return tuple(v for v in self.left if v in self.right)

    @property
    def deleted(self) -> tuple[str, ...]:
        """Nodes of L only."""
        return tuple(v for v in self.left if v not in self.right)

    @property
    def added(self) -> tuple[str, ...]:
        """Nodes of R only."""
        return tuple(v for v in self.right if v not in self.left)

    def word(self, side: str, node: str) -> Word:
        """The word of *node* in side ``"L"`` or ``"R"``."""
        return (self.left if side == "L" else self.right)[node]

    def arcs(self, side: str) -> tuple[Arc, ...]:
        """The explicit arcs of side ``"L"`` or ``"R"``."""
        return self.left_arcs if side == "L" else self.right_arcs

    def explicit(self, side: str, node: str) -> dict[int, list[str]]:
        """``{i: [targets]}``: the explicit arcs at *node* (a loop targets the node itself)."""
        out: dict[int, list[str]] = {}
        for u, v, i in self.arcs(side):
            if u == node:
                out.setdefault(i, []).append(v)
            if v == node and u != node:
                out.setdefault(i, []).append(u)
        return out

    def dims(self, side: str, node: str) -> list[int]:
        """Every dimension at *node* in *side*, implicit (its word) and explicit, with
        repetitions (a repetition is an adjacency violation)."""
        out = [x for x in self.word(side, node) if x is not None]
        for i, ts in self.explicit(side, node).items():
            out += [i] * len(ts)
        return out

    def open_dims(self, node: str) -> frozenset[int]:
        """Dimensions of a preserved node that the rule does not mention (in R): its arcs
        of those dimensions are the map's and are left untouched."""
        present = word_dims(self.right[node]) | set(self.explicit("R", node))
        return frozenset(range(self.dimension + 1)) - present

    def expression(self, node: str, embedding: str) -> Term | None:
        """The expression of *node* for *embedding*, or ``None``."""
        return self.expressions.get(node, {}).get(embedding)

    def embedding(self, name: str) -> Embedding:
        for e in self.embeddings:
            if e.name == name:
                return e
        raise GmapRewriteError(f"orbit rule {self.name!r} declares no embedding {name!r}")

    # -- value semantics --------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, OrbitRule):
            return NotImplemented
        return self._key == other._key

    def __hash__(self) -> int:
        return hash(self._key)

    def __repr__(self) -> str:
        """``load_orules(<.orules text>)[name]``: evaluates back to an equal rule with
        ``from gmaprewrite.orbitrules import load_orules`` in scope (rules over the
        modeller's algebra, the default of :func:`~gmaprewrite.orbitrules.load_orules`).

        Examples
        --------
        >>> from gmaprewrite.orbitrules import load_orbit_library, load_orules
        >>> r = load_orbit_library()["triangulate"]
        >>> eval(repr(r)) == r, repr(r)[:29]
        (True, "load_orules('rule triangulate")
        """
        return f"load_orules({self.to_text()!r})[{self.name!r}]"

    def __str__(self) -> str:
        head = f"rule {self.name} (dimension {self.dimension}, orbit {format_word(self.orbit)}"
        if self.embeddings:
            head += "; " + ", ".join(str(e) for e in self.embeddings)
        if self.requires:
            head += "; requires " + ", ".join(p.text() for p in self.requires)
        if self.params:
            head += "; parameters " + ", ".join(f"${k} : {s}" for k, s in self.params.items())
        head += ")"

        def side(S: str) -> str:
            nodes = self.left if S == "L" else self.right
            parts = []
            for v, w in nodes.items():
                lab = self.expressions.get(v, {}) if S == "R" else {}
                inner = ", ".join(f"{k} = {t}" for k, t in lab.items())
                parts.append(f"{v}{format_word(w)}" + (f"[{inner}]" if inner else ""))
            links = " ".join(f"{u}–{i}–{v}" for u, v, i in self.arcs(S))
            return " ".join(parts) + (f"; {links}" if links else "")

        return "\n".join([head, f"  L: {side('L')}", f"  R: {side('R')}"])

    def to_text(self) -> str:
        """The rule in the ``.orules`` format (:mod:`.text`)."""
        from .text import rule_to_text

        return rule_to_text(self)

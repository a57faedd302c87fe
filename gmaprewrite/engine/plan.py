"""Compiled rules: a rule scheme turned, once, into a plan the engine replays (SPEC §11).

:func:`compile_rule` reads a :class:`~gmaprewrite.schemes.RuleScheme` — completed to the
map's embeddings first (:func:`~gmaprewrite.schemes.scheme.complete_scheme`, as the
literal layer does) — and records everything an application needs, so that applying it
at a hook costs O(|rule| + the orbits it touches):

``walk``
    the pattern walk: breadth first from the hook nodes over L's arcs; a *step*
    ``(u, i, v)`` discovers node v as ``αi(m(u))``, a *closing* arc (a cycle or a loop of
    L) is a check ``αi(m(u)) == m(v)``.  The kernel match (Def 9) follows; injectivity
    is one set comparison;
``deleted`` / ``added``
    L − K (darts to delete) and R − K (darts to create);
``relinks``
    for every R arc at a preserved or added node that differs from L: the new αi;
``terms``
    every distinct term of L and R (K's are L's), evaluated on the map before the
    change (Def 9), compiled per storage by :mod:`.terms`;
``mstar``
    the m* condition (Def 12, Fig 37): each L term must equal the map's label at the
    matched dart — except ``u.π`` at a node of u's own L⟨o⟩-class, which holds in any
    consistent map and is skipped;
``overlap``
    per orbit type with several L-classes, the classes whose images must lie in distinct
    map orbits (Lemma 2, checked by walking only those orbits);
``classes``
    per embedding, the R⟨o⟩-classes that carry values and what the application does to
    the result's orbit of each: ``traverse`` (some preserved node gets a new value: set
    it on the whole result orbit, Def 10 + 11), ``new`` (only created darts need the
    value: the preserved part already carries it), ``none``.  For schemes that pass
    Theorem 4 and non-overlapping matches this equals the literal extension and
    propagation (Lemmas 3–4); otherwise (``safe`` plans) every labelled class is
    traversed and two different values meeting in one result orbit are reported as a
    propagation clash, exactly where the literal propagation (Def 11) fails.

Theorem 1 is required (the store keeps exactly one i-neighbour per dart, so a rule
that can break the G-map constraints cannot be run in place); Theorem 4 is checked once
and, with ``checks=True`` (default), required.

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.examples.objects import POS, COL
>>> plan = compile_rule(load_library()["remove_edge"], [POS, COL])
>>> plan.hooks, len(plan.walk), len(plan.closes), len(plan.deleted), len(plan.added)
(('c',), 7, 1, 4, 0)
>>> [(c.emb, c.mode) for c in plan.classes]
[('col', 'traverse'), ('col', 'traverse'), ('pos', 'none'), ('pos', 'none')]
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from dataclasses import dataclass, field

from ..category.notation import fmt_element as _fmt
from ..checks.schemes import theorem4_violations
from ..checks.topological import theorem1_violations
from ..data.terms import App, Term
from ..errors import InstantiationError, RuleError, UnsafeRuleError, Violation
from ..gmap.orbit_type import Embedding
from ..gmap.topological import orbit_classes
from ..schemes.scheme import RuleScheme, complete_scheme
from ..schemes.terms import LabelOf, NodeVar, embeddings_used

__all__ = ["CompiledRule", "RClass", "compile_rule"]

Node = Hashable


@dataclass(frozen=True)
class RClass:
    """One R⟨o⟩-class of embedding *emb* that carries values.

    ``labelled`` lists ``(R index, term id)`` of its labelled nodes; ``mode`` is
    ``"traverse"``, ``"new"`` or ``"none"`` (see the module docstring); ``added`` the
    R indices of its created nodes.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> plan = compile_rule(load_library()["fold_edge"], [POS, COL])
    >>> [(c.emb, c.mode, [plan.names[k] for k in c.nodes]) for c in plan.classes]
    [('pos', 'new', ['u', 'v']), ('col', 'new', ['i', 'k', 'u', 'v'])]
    >>> plan.classes[0].term, plan.classes[0].uniform      # u and v both get term 1
    (1, True)
    """

    emb: str
    dims: tuple[int, ...]
    nodes: tuple[int, ...]
    labelled: tuple[tuple[int, int], ...]
    mode: str
    added: tuple[int, ...]
    closed: bool = False
    """Every node has all its ⟨o⟩-arcs in R: the result orbit is exactly the class."""
    accumulate: tuple[int, int] | None = None
    """``(u, t)`` when every labelled node's term is ``u.π + t`` with u in the class and
    t (extra term id) not reading π — an accumulation, used by batches."""

    @property
    def term(self) -> int:
        """The term id giving the class's value (its first labelled node's)."""
        return self.labelled[0][1]

    @property
    def uniform(self) -> bool:
        """Whether every labelled node carries the same term."""
        return self._uniform

    def __post_init__(self) -> None:
        object.__setattr__(self, "_uniform", len({t for _, t in self.labelled}) == 1)


@dataclass(frozen=True, eq=False)
class CompiledRule:
    """A rule scheme compiled for the engine (see the module docstring).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> plan = compile_rule(load_library()["fold_edge"], [POS, COL])
    >>> plan
    <CompiledRule 'fold_edge': 2 L nodes, 0 deleted, 2 added, 8 relinks, 2 terms>
    >>> plan.hooks, plan.names, plan.topological, plan.certified
    (('i',), ('i', 'k', 'u', 'v'), True, True)
    """

    scheme: RuleScheme
    n: int
    hooks: tuple[Node, ...]
    names: tuple[Node, ...]
    """R-index → node name: L nodes first (hooks, then walk order), then added nodes."""
    n_left: int
    n_added: int
    walk: tuple[tuple[int, int, int], ...]
    closes: tuple[tuple[int, int, int], ...]
    deleted: tuple[int, ...]
    added: tuple[int, ...]
    relinks: tuple[tuple[int, int, int], ...]
    """``(i, r, t)``: after the change αi(dart of r) = dart of t (t = −1: no i-arc)."""
    terms: tuple[Term, ...]
    extra_terms: tuple[Term, ...]
    """Terms compiled for batches only (the t of accumulations)."""
    l_terms: tuple[tuple[int, str, int], ...]
    mstar: tuple[tuple[int, str, int], ...]
    overlap: tuple[tuple[tuple[int, ...], tuple[tuple[int, ...], ...], tuple[str, ...]], ...]
    """``(dims, classes, embeddings)``: L-classes (node indices) that must hit distinct
    map orbits of that orbit type."""
    classes: tuple[RClass, ...]
    merging: tuple[tuple[int, ...], ...]
    """Orbit types (of the embeddings) whose orbits the rule may merge: some R-class holds
    preserved nodes of two L-classes."""
    theorem1: tuple[Violation, ...]
    theorem4: tuple[Violation, ...]
    safe: bool
    dangling: tuple[Violation, ...]
    embeddings: tuple[Embedding, ...]
    index: dict[str, int] = field(repr=False)

    @property
    def name(self) -> str:
        return self.scheme.name

    @property
    def topological(self) -> bool:
        """Whether the rule deletes, creates or relinks darts."""
        return bool(self.deleted or self.added or self.relinks)

    @property
    def certified(self) -> bool:
        """Theorems 1 and 4 hold (syntactically)."""
        return not self.theorem1 and not self.theorem4

    def node_index(self, name: Node) -> int:
        return self.index[str(name)]

    def __repr__(self) -> str:
        return (
            f"<CompiledRule {self.name!r}: {self.n_left} L nodes, {len(self.deleted)} deleted, "
            f"{self.n_added} added, {len(self.relinks)} relinks, {len(self.terms)} terms>"
        )


def _label(G, v, kind):
    lab = G.node_label(v)
    return None if lab is None else lab.get(kind)


def compile_rule(
    scheme: RuleScheme,
    embeddings: Iterable[Embedding] = (),
    *,
    checks: bool = True,
) -> CompiledRule:
    """Compile *scheme* for maps with *embeddings* (see the module docstring).

    Parameters
    ----------
    scheme
        The rule scheme.
    embeddings
        The embeddings of the maps it will run on; the scheme is completed with them
        (:func:`~gmaprewrite.schemes.scheme.complete_scheme`).
    checks
        Require Theorem 4 (default).  With ``False`` a rule failing it is compiled as a
        *safe* plan: every application searches the result orbits for propagation
        clashes and fails, leaving the map untouched, where the literal propagation
        (Def 11) fails.

    Raises
    ------
    UnsafeRuleError
        When Theorem 1 fails (always) or Theorem 4 fails (with ``checks``); the
        violations say which condition at which node.
    InstantiationError
        When the scheme cannot be completed to the embeddings.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> compile_rule(lib["red_face"], [POS, COL]).topological
    False
    >>> compile_rule(lib["remove_edge_inconsistent"], [COL])
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.UnsafeRuleError: rule 'remove_edge_inconsistent' fails Theorem 4 (embedding consistency preservation); compile it with checks=False to run it in safe mode (clashes detected per application)
    ...
    >>> compile_rule(lib["remove_edge_inconsistent"], [COL], checks=False).certified
    False
    """
    try:
        sch = complete_scheme(scheme, embeddings)
    except RuleError as exc:
        raise InstantiationError(
            f"rule {scheme.name!r} cannot be used on a map with embeddings "
            f"{', '.join(e.name for e in embeddings)}: completed with the map's embeddings it "
            "is not a rule scheme",
            exc.violations,
        ) from None
    L, R = sch.L, sch.R
    n = sch.dimension
    th1 = tuple(theorem1_violations(sch))
    if th1:
        raise UnsafeRuleError(
            f"rule {sch.name!r} fails Theorem 1 (topological consistency), so applying it "
            "in place could leave a graph that is not a G-map; the fast store cannot hold "
            "it — use the literal layer (gmaprewrite.schemes.apply_scheme)",
            th1,
        )
    th4 = tuple(theorem4_violations(sch))
    if th4 and checks:
        raise UnsafeRuleError(
            f"rule {sch.name!r} fails Theorem 4 (embedding consistency preservation); "
            "compile it with checks=False to run it in safe mode (clashes detected per "
            "application)",
            th4,
        )

    # -- node order and the walk ---------------------------------------------------------------
    order: list[Node] = list(sch.hooks)
    seen = set(order)
    walk: list[tuple[int, int, int]] = []
    closes: list[tuple[int, int, int]] = []
    idx: dict[Node, int] = {h: k for k, h in enumerate(order)}
    tree: set[tuple[Node, int, Node]] = set()
    k = 0
    while k < len(order):
        u = order[k]
        k += 1
        for e in L.out_arcs(u):
            i = L.arc_label(e)
            v = L.target(e)
            if v not in seen:
                seen.add(v)
                idx[v] = len(order)
                order.append(v)
                walk.append((idx[u], i, idx[v]))
                tree.add((v, i, u))
            elif (u, i, v) in tree:
                tree.discard((u, i, v))  # the reverse of a tree arc: implied by involution
            else:
                closes.append((idx[u], i, idx[v]))
    # close checks on arcs seen twice (u→v and v→u, both non-tree) are redundant
    uniq: list[tuple[int, int, int]] = []
    have: set[tuple[int, int, int]] = set()
    for s, i, t in closes:
        if (t, i, s) in have:
            continue
        have.add((s, i, t))
        uniq.append((s, i, t))
    closes = uniq
    missing = [v for v in L.nodes if v not in idx]
    if missing:  # pragma: no cover - RuleScheme enforces one hook per component
        raise RuleError(f"nodes {missing} of L are not reachable from the hooks")
    n_left = len(order)
    added_names = [w for w in R.nodes if not L.has_node(w)]
    names = tuple(order + added_names)
    for w in added_names:
        idx[w] = len(idx)
    index = {str(v): j for v, j in idx.items()}

    deleted = tuple(idx[v] for v in order if not R.has_node(v))
    added = tuple(idx[w] for w in added_names)

    # dangling: a deleted node lacking an arc leaves a dangling arc in every G-map
    dangling = tuple(
        Violation(
            "Def 2 dangling",
            f"node {_fmt(v)} is deleted but is not the source of an arc of every label 0..{n} in "
            "L; in a G-map its dart always has such an arc, which would dangle",
            (v,),
        )
        for v in order
        if not R.has_node(v) and {L.arc_label(e) for e in L.out_arcs(v)} != set(range(n + 1))
    )

    # -- relinks ---------------------------------------------------------------------------
    def arcs_of(G, v) -> dict[int, Node]:
        return {G.arc_label(e): G.target(e) for e in G.out_arcs(v)}

    relinks: list[tuple[int, int, int]] = []
    for w in R.nodes:
        ra = arcs_of(R, w)
        la = arcs_of(L, w) if L.has_node(w) else {}
        for i in range(n + 1):
            if i in ra:
                if la.get(i, object()) != ra[i] or not L.has_node(ra[i]) or not L.has_node(w):
                    relinks.append((i, idx[w], idx[ra[i]]))
            elif i in la:
                relinks.append((i, idx[w], -1))

    # -- terms --------------------------------------------------------------------------------
    term_ids: dict[Term, int] = {}
    terms: list[Term] = []

    def tid(t: Term) -> int:
        j = term_ids.get(t)
        if j is None:
            j = term_ids[t] = len(terms)
            terms.append(t)
        return j

    embs = sch.embeddings
    l_terms: list[tuple[int, str, int]] = []
    mstar: list[tuple[int, str, int]] = []
    for emb in embs:
        l_cls = {v: c for c in orbit_classes(L, emb.orbit) for v in c}
        for v in order:
            t = _label(L, v, emb.name)
            if t is None:
                continue
            j = tid(t)
            l_terms.append((idx[v], emb.name, j))
            trivial = (
                isinstance(t, LabelOf)
                and t.embedding == emb.name
                and isinstance(t.node, NodeVar)
                and any(str(x) == t.node.name for x in l_cls[v])
            )
            if not trivial:
                mstar.append((idx[v], emb.name, j))
    r_terms: dict[tuple[int, str], int] = {}
    for emb in embs:
        for w in R.nodes:
            t = _label(R, w, emb.name)
            if t is not None:
                r_terms[(idx[w], emb.name)] = tid(t)

    # -- overlap (Lemma 2) ----------------------------------------------------------------------
    by_orbit: dict[tuple[int, ...], list[str]] = {}
    for emb in embs:
        by_orbit.setdefault(emb.orbit.dims, []).append(emb.name)
    overlap = []
    for dims, names_ in by_orbit.items():
        cls = orbit_classes(L, dims)
        if len(cls) > 1:
            overlap.append(
                (
                    dims,
                    tuple(tuple(sorted(idx[v] for v in c)) for c in cls),
                    tuple(names_),
                )
            )

    # -- relabelling classes -----------------------------------------------------------------------
    safe = bool(th4)
    classes: list[RClass] = []
    extra: list[Term] = []
    for emb in embs:
        for c in orbit_classes(R, emb.orbit):
            members = tuple(sorted(idx[w] for w in c))
            labelled = tuple(
                (r, r_terms[(r, emb.name)]) for r in members if (r, emb.name) in r_terms
            )
            if not labelled:
                continue
            new = tuple(r for r in members if r >= n_left)
            changed = False
            for r in members:
                if r >= n_left:
                    continue
                v = names[r]
                tr = _label(R, v, emb.name)
                if tr is not None and tr != _label(L, v, emb.name):
                    changed = True
            if safe or changed:
                mode = "traverse"
            elif new:
                mode = "new"
            else:
                mode = "none"
            o = set(emb.orbit.dims)
            closed = all(o <= {R.arc_label(e) for e in R.out_arcs(names[r])} for r in members)
            acc = None
            if mode == "traverse" and len({j for _, j in labelled}) == 1:
                t = terms[labelled[0][1]]
                if (
                    isinstance(t, App)
                    and t.name == "+"
                    and len(t.args) == 2
                    and isinstance(t.args[0], LabelOf)
                    and t.args[0].embedding == emb.name
                    and isinstance(t.args[0].node, NodeVar)
                    and t.args[0].node.name in {str(names[r]) for r in members if r < n_left}
                    and emb.name not in embeddings_used(t.args[1])
                ):
                    u = index[t.args[0].node.name]
                    extra.append(t.args[1])
                    acc = (u, len(extra) - 1)
            classes.append(
                RClass(emb.name, emb.orbit.dims, members, labelled, mode, new, closed, acc)
            )

    merging = []
    for dims in by_orbit:
        l_of = {v: k for k, c in enumerate(orbit_classes(L, dims)) for v in c}
        for c in orbit_classes(R, dims):
            if len({l_of[v] for v in c if L.has_node(v)}) > 1:
                merging.append(dims)
                break

    return CompiledRule(
        scheme=sch,
        n=n,
        hooks=tuple(sch.hooks),
        names=names,
        n_left=n_left,
        n_added=len(added),
        walk=tuple(walk),
        closes=tuple(closes),
        deleted=deleted,
        added=added,
        relinks=tuple(relinks),
        terms=tuple(terms),
        extra_terms=tuple(extra),
        l_terms=tuple(l_terms),
        mstar=tuple(mstar),
        overlap=tuple(overlap),
        classes=tuple(classes),
        merging=tuple(merging),
        theorem1=th1,
        theorem4=th4,
        safe=safe,
        dangling=dangling,
        embeddings=tuple(embs),
        index=index,
    )

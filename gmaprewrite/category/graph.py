"""Partially labelled graphs (SPEC §1, paper §3.2 after Habel & Plump 2002).

A :class:`Graph` is ``G = (V, E, s, t, lV, lE)``: finite nodes and arcs with any
hashable ids, source and target maps, and *partial* labels (``None`` = ⊥).  Graphs are
immutable values: ``==`` compares the literal structure (ids included), ``hash`` is
consistent with it, and isomorphism is the separate function
:func:`gmaprewrite.category.is_isomorphic`.

Graphs in this framework are symmetric (every arc has a reverse arc with the same
label; a loop is its own reverse).  :meth:`Graph.undirected` builds such graphs from
undirected edges and :meth:`Graph.symmetry_violations` explains why a graph is not.

Examples
--------
>>> G = Graph.undirected(["a", "b", "c"], [("a", "b", 2), ("c", "c", 4)],
...                      node_labels={"a": 1, "b": 3})
>>> len(G.nodes), len(G.arcs)
(3, 3)
>>> G.node_label("a"), G.node_label("c") is None
(1, True)
>>> G.is_symmetric(), G.is_total()
(True, False)
>>> G == eval(repr(G))
True
>>> print(G)
V = {a:1, b:3, c:⊥}; E = {a –2– b, c –4– c}
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator, Mapping
from typing import Any

from ..errors import InvalidGraphError, Violation
from .labels import label_kinds, normalize_label
from .notation import fmt_element as _fmt
from .notation import fmt_label as _fmt_label

__all__ = ["Graph"]

Node = Hashable
Arc = Hashable


class Graph:
    """A finite partially labelled graph (SPEC §1).

    Parameters
    ----------
    nodes
        The node ids, in the order to keep (the order is not part of equality).
    arcs
        ``{arc_id: (source, target)}`` or an iterable of ``(arc_id, source, target)``.
    node_labels, arc_labels
        Partial labels ``{element: label}``; missing elements and ``None`` mean ⊥.
        A mapping used as a label becomes a :class:`~gmaprewrite.category.Labels`
        record (several embeddings).

    Raises
    ------
    InvalidGraphError
        When an arc end is not a node, or a label is given for a missing element.

    Examples
    --------
    >>> G = Graph(["a", "b"], {"e": ("a", "b")}, node_labels={"a": 1}, arc_labels={"e": 2})
    >>> G.ends("e"), G.node_label("a"), G.node_label("b") is None
    (('a', 'b'), 1, True)
    >>> print(G)
    V = {a:1, b:⊥}; E = {a –2→ b}
    """

    __slots__ = ("_arcs", "_el", "_hash", "_inc", "_nl", "_pos")

    def __init__(
        self,
        nodes: Iterable[Node] = (),
        arcs: Mapping[Arc, tuple[Node, Node]] | Iterable[tuple[Arc, Node, Node]] | None = None,
        node_labels: Mapping[Node, Any] | None = None,
        arc_labels: Mapping[Arc, Any] | None = None,
    ) -> None:
        nl: dict[Node, Any] = dict.fromkeys(nodes)
        arc_items: Iterable[tuple[Arc, Node, Node]]
        if arcs is None:
            arc_items = ()
        elif isinstance(arcs, Mapping):
            arc_items = ((e, st[0], st[1]) for e, st in arcs.items())
        else:
            arc_items = arcs
        ar: dict[Arc, tuple[Node, Node]] = {}
        for e, s, t in arc_items:
            if s not in nl or t not in nl:
                bad = s if s not in nl else t
                raise InvalidGraphError(
                    f"arc {e!r} has end {bad!r}, which is not a node of the graph; "
                    "add the node or fix the arc"
                )
            if e in ar:
                raise InvalidGraphError(f"arc id {e!r} is given twice; arc ids must be unique")
            ar[e] = (s, t)
        el: dict[Arc, Any] = dict.fromkeys(ar)
        if node_labels:
            for v, lab in node_labels.items():
                if v not in nl:
                    raise InvalidGraphError(
                        f"label {lab!r} given for {v!r}, which is not a node of the graph"
                    )
                nl[v] = normalize_label(lab)
        if arc_labels:
            for e, lab in arc_labels.items():
                if e not in el:
                    raise InvalidGraphError(
                        f"label {lab!r} given for {e!r}, which is not an arc of the graph"
                    )
                el[e] = normalize_label(lab)
        self._nl = nl
        self._arcs = ar
        self._el = el
        self._hash: int | None = None
        self._inc: tuple[dict[Node, list[Arc]], dict[Node, list[Arc]]] | None = None
        self._pos: tuple[dict[Node, int], dict[Arc, int]] | None = None

    # -- trusted construction -------------------------------------------------------
    @classmethod
    def _trusted(
        cls,
        nl: dict[Node, Any],
        arcs: dict[Arc, tuple[Node, Node]],
        el: dict[Arc, Any],
    ) -> Graph:
        """Build from already-validated dicts (all nodes/arcs present as keys, ⊥ = None).

        Internal fast path: the dicts are owned by the new graph afterwards.
        """
        g = object.__new__(cls)
        g._nl = nl
        g._arcs = arcs
        g._el = el
        g._hash = None
        g._inc = None
        g._pos = None
        return g

    # -- builders --------------------------------------------------------------------
    @classmethod
    def undirected(
        cls,
        nodes: Iterable[Node],
        edges: Iterable[tuple[Node, Node] | tuple[Node, Node, Any]],
        node_labels: Mapping[Node, Any] | None = None,
    ) -> Graph:
        """A symmetric graph from undirected edges ``(u, v)`` or ``(u, v, label)``.

        Each edge ``u–v`` becomes the two arcs ``(u, label, v)`` and ``(v, label, u)``;
        a loop ``u–u`` becomes the single arc ``(u, label, u)``, its own reverse (SPEC
        §1).  A repeated edge gets ids with a trailing counter.

        Examples
        --------
        >>> G = Graph.undirected("ab", [("a", "b", 0), ("a", "a", 1)])
        >>> sorted(G.arcs, key=repr)
        [('a', 0, 'b'), ('a', 1, 'a'), ('b', 0, 'a')]
        >>> sorted(Graph.undirected("ab", [("a", "b", 0), ("b", "a", 0), ("a", "b", 0)]).arcs, key=repr)
        [('a', 0, 'b'), ('a', 0, 'b', 1), ('a', 0, 'b', 2), ('b', 0, 'a'), ('b', 0, 'a', 1), ('b', 0, 'a', 2)]
        """
        nl = list(nodes)
        arcs: dict[Arc, tuple[Node, Node]] = {}
        labels: dict[Arc, Any] = {}
        # the counter last used for the edges between u and v with this label: every
        # smaller one is taken, so n repeated edges cost O(n), not O(n²)
        used: dict[tuple[Any, ...], int] = {}
        for edge in edges:
            if len(edge) == 2:
                u, v = edge  # type: ignore[misc]
                lab = None
            else:
                u, v, lab = edge  # type: ignore[misc]
            k = used.get((u, lab, v), 0)
            fwd: tuple[Any, ...] = (u, lab, v, k) if k else (u, lab, v)
            bwd: tuple[Any, ...] = (v, lab, u, k) if k else (v, lab, u)
            while fwd in arcs or bwd in arcs:
                k += 1
                fwd, bwd = (u, lab, v, k), (v, lab, u, k)
            used[(u, lab, v)] = used[(v, lab, u)] = k
            arcs[fwd] = (u, v)
            labels[fwd] = lab
            if u != v:
                arcs[bwd] = (v, u)
                labels[bwd] = lab
        return cls(nl, arcs, node_labels, labels)

    # -- access ------------------------------------------------------------------------
    @property
    def nodes(self):  # -> KeysView[Node]
        """The nodes, a read-only set-like view in construction order."""
        return self._nl.keys()

    @property
    def arcs(self):  # -> KeysView[Arc]
        """The arcs, a read-only set-like view in construction order."""
        return self._arcs.keys()

    def source(self, e: Arc) -> Node:
        """s(e)."""
        return self._arcs[e][0]

    def target(self, e: Arc) -> Node:
        """t(e)."""
        return self._arcs[e][1]

    def ends(self, e: Arc) -> tuple[Node, Node]:
        """(s(e), t(e))."""
        return self._arcs[e]

    def node_label(self, v: Node) -> Any:
        """lV(v), or ``None`` for ⊥."""
        return self._nl[v]

    def arc_label(self, e: Arc) -> Any:
        """lE(e), or ``None`` for ⊥."""
        return self._el[e]

    def label(self, x: Node | Arc, *, arc: bool = False) -> Any:
        """The label of node *x* (or arc *x* when ``arc=True``)."""
        return self._el[x] if arc else self._nl[x]

    @property
    def node_labels(self) -> dict[Node, Any]:
        """The defined node labels as a new dict ``{node: label}``."""
        return {v: lab for v, lab in self._nl.items() if lab is not None}

    @property
    def arc_labels(self) -> dict[Arc, Any]:
        """The defined arc labels as a new dict ``{arc: label}``."""
        return {e: lab for e, lab in self._el.items() if lab is not None}

    def node_items(self) -> Iterator[tuple[Node, Any]]:
        """``(node, label-or-None)`` pairs."""
        return iter(self._nl.items())

    def arc_items(self) -> Iterator[tuple[Arc, Node, Node, Any]]:
        """``(arc, source, target, label-or-None)`` tuples."""
        el = self._el
        return ((e, s, t, el[e]) for e, (s, t) in self._arcs.items())

    def has_node(self, v: Node) -> bool:
        return v in self._nl

    def has_arc(self, e: Arc) -> bool:
        return e in self._arcs

    def __len__(self) -> int:
        """Number of elements, nodes plus arcs."""
        return len(self._nl) + len(self._arcs)

    def _incidence(self) -> tuple[dict[Node, list[Arc]], dict[Node, list[Arc]]]:
        if self._inc is None:
            out: dict[Node, list[Arc]] = {v: [] for v in self._nl}
            inn: dict[Node, list[Arc]] = {v: [] for v in self._nl}
            for e, (s, t) in self._arcs.items():
                out[s].append(e)
                inn[t].append(e)
            self._inc = (out, inn)
        return self._inc

    def out_arcs(self, v: Node) -> tuple[Arc, ...]:
        """Arcs with source *v*."""
        return tuple(self._incidence()[0][v])

    def in_arcs(self, v: Node) -> tuple[Arc, ...]:
        """Arcs with target *v*."""
        return tuple(self._incidence()[1][v])

    def incident_arcs(self, v: Node) -> tuple[Arc, ...]:
        """Arcs with *v* as source or target (each once).

        Examples
        --------
        >>> from gmaprewrite.examples.teaching import fig7
        >>> G = fig7().G
        >>> G.out_arcs("c"), G.in_arcs("c"), len(G.incident_arcs("a"))      # a: its loop, to and from c
        ((('c', 4, 'a'),), (('a', 4, 'c'),), 3)
        """
        out, inn = self._incidence()
        seen = dict.fromkeys(out[v])
        seen.update(dict.fromkeys(inn[v]))
        return tuple(seen)

    # -- properties ----------------------------------------------------------------------
    def is_total(self, kinds: Iterable[Any] | None = None) -> bool:
        """True when every node and arc is labelled (SPEC §1 "totally labelled").

        With *kinds*, node labels must be records defining every one of those kinds
        (a graph with several embeddings is total when each embedding is).

        Examples
        --------
        >>> from gmaprewrite.category import Labels
        >>> G = Graph(["a"], node_labels={"a": Labels(pos=(0, 0))})
        >>> G.is_total(), G.is_total(["pos"]), G.is_total(["pos", "col"])
        (True, True, False)
        """
        if any(lab is None for lab in self._el.values()):
            return False
        if kinds is None:
            return all(lab is not None for lab in self._nl.values())
        need = set(kinds)
        return all(lab is not None and need <= set(label_kinds(lab)) for lab in self._nl.values())

    def reverse_arc(self, e: Arc) -> Arc | None:
        """An arc e' with s(e') = t(e), t(e') = s(e) and the same label, or ``None``.

        A loop is its own reverse.  With parallel arcs, the pairing is by position.

        Examples
        --------
        >>> from gmaprewrite.examples.teaching import fig7
        >>> G = fig7().G
        >>> G.reverse_arc(("c", 4, "a")), G.reverse_arc(("a", 2, "a"))      # a loop is its own reverse
        (('a', 4, 'c'), ('a', 2, 'a'))
        """
        s, t = self._arcs[e]
        if s == t:
            return e
        return self._reverse_pairing().get(e)

    def _reverse_pairing(self) -> dict[Arc, Arc]:
        groups: dict[tuple[Node, Node, Any], list[Arc]] = {}
        for e, (s, t) in self._arcs.items():
            if s != t:
                groups.setdefault((s, t, self._el[e]), []).append(e)
        pairing: dict[Arc, Arc] = {}
        for (s, t, lab), fwd in groups.items():
            bwd = groups.get((t, s, lab), [])
            for a, b in zip(fwd, bwd):
                pairing[a] = b
        return pairing

    def symmetry_violations(self) -> list[Violation]:
        """Every arc without a reverse arc of the same label (SPEC §1 symmetry).

        Examples
        --------
        >>> G = Graph(["a", "b"], {"e": ("a", "b")}, arc_labels={"e": 0})
        >>> [v.elements for v in G.symmetry_violations()]
        [('e',)]
        """
        pairing = self._reverse_pairing()
        out = []
        for e, (s, t) in self._arcs.items():
            if s != t and e not in pairing:
                lab = self._el[e]
                out.append(
                    Violation(
                        "symmetry",
                        f"arc {_fmt(e)} from {_fmt(s)} to {_fmt(t)} labelled "
                        f"{_fmt_label(lab)} has no reverse arc from {_fmt(t)} to {_fmt(s)} "
                        "with the same label; add it (graphs here are undirected)",
                        (e,),
                    )
                )
        return out

    def is_symmetric(self) -> bool:
        """True when every arc has a reverse arc with the same label (SPEC §1)."""
        return not self.symmetry_violations()

    # -- functional updates ------------------------------------------------------------------
    def with_node_labels(self, labels: Mapping[Node, Any]) -> Graph:
        """A copy where the given nodes get the given labels (``None`` = unlabel).

        Examples
        --------
        >>> G = Graph.undirected("ab", [("a", "b", 0)], {"a": 1})
        >>> print(G.with_node_labels({"a": None, "b": 2}))
        V = {a:⊥, b:2}; E = {a –0– b}
        """
        nl = dict(self._nl)
        for v, lab in labels.items():
            if v not in nl:
                raise InvalidGraphError(f"cannot label {v!r}: it is not a node of the graph")
            nl[v] = normalize_label(lab)
        return Graph._trusted(nl, dict(self._arcs), dict(self._el))

    def with_arc_labels(self, labels: Mapping[Arc, Any]) -> Graph:
        """A copy where the given arcs get the given labels (``None`` = unlabel)."""
        el = dict(self._el)
        for e, lab in labels.items():
            if e not in el:
                raise InvalidGraphError(f"cannot label {e!r}: it is not an arc of the graph")
            el[e] = normalize_label(lab)
        return Graph._trusted(dict(self._nl), dict(self._arcs), el)

    def unlabelled(self, *, nodes: bool = True, arcs: bool = False) -> Graph:
        """A copy with every node (and/or arc) label removed (Gα keeps arc labels).

        Examples
        --------
        >>> G = Graph.undirected("ab", [("a", "b", 0)], {"a": 1, "b": 3})
        >>> print(G.unlabelled())
        V = {a:⊥, b:⊥}; E = {a –0– b}
        """
        nl = dict.fromkeys(self._nl) if nodes else dict(self._nl)
        el = dict.fromkeys(self._el) if arcs else dict(self._el)
        return Graph._trusted(nl, dict(self._arcs), el)

    def _positions(self) -> tuple[dict[Node, int], dict[Arc, int]]:
        if self._pos is None:
            self._pos = (
                {v: k for k, v in enumerate(self._nl)},
                {e: k for k, e in enumerate(self._arcs)},
            )
        return self._pos

    def subgraph(self, nodes: Iterable[Node], arcs: Iterable[Arc] | None = None) -> Graph:
        """The subgraph on *nodes* with *arcs* (default: every arc between them).

        Labels are restricted and the graph's order is kept; raises when a chosen arc
        has an end outside *nodes*.  Cost O(k log k) in the size k of the subgraph once
        the graph's position and incidence indexes exist (built on first use).

        Examples
        --------
        >>> from gmaprewrite.examples.teaching import fig7
        >>> print(fig7().G.subgraph(["a", "c"]))
        V = {a:1, c:5}; E = {a –2– a, c –4– a}
        """
        keep = set(nodes)
        npos, apos = self._positions()
        missing = next((v for v in keep if v not in npos), None)
        if missing is not None:
            raise InvalidGraphError(f"{missing!r} is not a node of the graph")
        ordered = sorted(keep, key=npos.__getitem__)
        nl = {v: self._nl[v] for v in ordered}
        if arcs is None:
            out = self._incidence()[0]
            chosen = [e for v in ordered for e in out[v] if self._arcs[e][1] in nl]
        else:
            chosen = []
            for e in arcs:
                if e not in self._arcs:
                    raise InvalidGraphError(f"{e!r} is not an arc of the graph")
                s, t = self._arcs[e]
                if s not in nl or t not in nl:
                    raise InvalidGraphError(
                        f"arc {e!r} has an end outside the chosen nodes; it cannot be kept"
                    )
                chosen.append(e)
        ar = {e: self._arcs[e] for e in sorted(set(chosen), key=apos.__getitem__)}
        el = {e: self._el[e] for e in ar}
        return Graph._trusted(nl, ar, el)

    def without(self, nodes: Iterable[Node] = (), arcs: Iterable[Arc] = ()) -> Graph:
        """The graph minus the given arcs and nodes; arcs incident to removed nodes must be
        removed too (raises otherwise: that would be a dangling arc).

        Examples
        --------
        >>> from gmaprewrite.examples.teaching import fig7
        >>> print(fig7().G.without(arcs=[("a", 2, "a"), ("b", 2, "b")]))
        V = {a:1, b:3, c:5}; E = {c –4– a}
        """
        dn = set(nodes)
        da = set(arcs)
        nl = {v: lab for v, lab in self._nl.items() if v not in dn}
        ar = {}
        for e, (s, t) in self._arcs.items():
            if e in da:
                continue
            if s in dn or t in dn:
                raise InvalidGraphError(
                    f"removing node {(s if s in dn else t)!r} would leave arc {e!r} dangling"
                )
            ar[e] = (s, t)
        el = {e: self._el[e] for e in ar}
        return Graph._trusted(nl, ar, el)

    def disjoint_union(self, other: Graph) -> Graph:
        """The union of two graphs whose node ids and arc ids are disjoint (raises otherwise).

        Examples
        --------
        >>> G = Graph(["a"], node_labels={"a": 1}).disjoint_union(Graph(["b"]))
        >>> print(G)
        V = {a:1, b:⊥}; E = {}
        """
        clash = next((v for v in other._nl if v in self._nl), None)
        if clash is not None:
            raise InvalidGraphError(f"node {clash!r} is in both graphs; rename before the union")
        clash = next((e for e in other._arcs if e in self._arcs), None)
        if clash is not None:
            raise InvalidGraphError(f"arc {clash!r} is in both graphs; rename before the union")
        nl = dict(self._nl)
        nl.update(other._nl)
        ar = dict(self._arcs)
        ar.update(other._arcs)
        el = dict(self._el)
        el.update(other._el)
        return Graph._trusted(nl, ar, el)

    def is_subgraph_of(self, other: Graph) -> bool:
        """True when the inclusion ``self → other`` is a morphism (SPEC §1).

        Examples
        --------
        >>> from gmaprewrite.examples.teaching import fig7
        >>> ex = fig7()
        >>> ex.rule.L.is_subgraph_of(ex.G), ex.rule.R.is_subgraph_of(ex.G)
        (True, False)
        """
        from .labels import label_leq

        if any(v not in other._nl for v in self._nl):
            return False
        for e, st in self._arcs.items():
            if other._arcs.get(e) != st:
                return False
        return all(label_leq(lab, other._nl[v]) for v, lab in self._nl.items()) and all(
            label_leq(lab, other._el[e]) for e, lab in self._el.items()
        )

    # -- value semantics ---------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Graph):
            return NotImplemented
        if self is other:
            return True
        return self._nl == other._nl and self._arcs == other._arcs and self._el == other._el

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(
                (
                    frozenset(self._nl.items()),
                    frozenset((e, st, self._el[e]) for e, st in self._arcs.items()),
                )
            )
        return self._hash

    def __repr__(self) -> str:
        parts = [f"nodes={list(self._nl)!r}"]
        if self._arcs:
            parts.append(f"arcs={dict(self._arcs)!r}")
        nls = self.node_labels
        if nls:
            parts.append(f"node_labels={nls!r}")
        els = self.arc_labels
        if els:
            parts.append(f"arc_labels={els!r}")
        return f"Graph({', '.join(parts)})"

    def __str__(self) -> str:
        """Paper-like notation: nodes with labels, undirected pairs written ``u –l– v``."""
        vs = ", ".join(f"{_fmt(v)}:{_fmt_label(lab)}" for v, lab in self._nl.items())
        es = [
            f"{_fmt(s)} –{_fmt_label(lab)}{'–' if undirected else '→'} {_fmt(t)}"
            for _, s, t, lab, undirected in self.links()
        ]
        return f"V = {{{vs}}}; E = {{{', '.join(es)}}}"

    def links(self) -> list[tuple[Arc, Node, Node, Any, bool]]:
        """The arcs as the paper draws them: one ``(arc, s, t, label, True)`` per pair of
        reverse arcs (and per loop), ``(arc, s, t, label, False)`` for an arc without a
        reverse, in arc order.

        Examples
        --------
        >>> [l[1:] for l in Graph.undirected("ab", [("a", "b", 0), ("a", "a", 2)]).links()]
        [('a', 'b', 0, True), ('a', 'a', 2, True)]
        """
        pairing = self._reverse_pairing()
        shown: set[Arc] = set()
        out = []
        for e, (s, t) in self._arcs.items():
            if e in shown:
                continue
            shown.add(e)
            if s == t:
                out.append((e, s, t, self._el[e], True))
            elif e in pairing and pairing[e] not in shown:
                shown.add(pairing[e])
                out.append((e, s, t, self._el[e], True))
            else:
                out.append((e, s, t, self._el[e], False))
        return out

    def _repr_svg_(self) -> str | None:
        """Jupyter display (drawn by :mod:`gmaprewrite.draw`, imported on demand)."""
        from gmaprewrite.draw import repr_svg

        return repr_svg(self)

    def _repr_png_(self) -> bytes | None:
        """Jupyter display as PNG (see :meth:`_repr_svg_`)."""
        from gmaprewrite.draw import repr_png

        return repr_png(self)

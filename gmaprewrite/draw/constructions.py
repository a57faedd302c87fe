"""Pictures of the category's constructions (SPEC §1–§2), for teaching DPO.

Every graph of a picture is a panel; a morphism ``f: X → Y`` is a thick arrow from
panel X to panel Y with its name, and its node map is drawn as thin dashed arrows from
each node of X to its image in Y (one colour per morphism).  A graph keeps the places
of its images: the nodes of X sit where their images sit in Y, so what is glued,
deleted or added reads at a glance.  All the graphs of one picture share one arc style
(α-links, or labelled arcs) and one scale.

=============================== ==============================================================
object                          picture
=============================== ==============================================================
:class:`~gmaprewrite.category.Morphism`   its domain and codomain, the mapping dashed
:class:`Span`, :class:`Cospan`  ``B ← A → C``, ``B → D ← C``
:class:`~gmaprewrite.category.Square`     the four graphs; whether it commutes, is a pushout, a
                                pullback, a natural pushout, with the first reason when not
:class:`~gmaprewrite.category.Pushout`    the pushout square of ``B ← A → C``
:class:`~gmaprewrite.category.Pullback`   the pullback square of ``B → D ← C``
:class:`~gmaprewrite.category.PushoutComplement`  square (1) of a derivation: ``L ← K``, ``G ← D``
:class:`Mediation`              the universal property: a competing pair, and the mediating
                                morphism u (dashed), or the reason it does not exist
:class:`ComplementFailure`      no pushout complement: the nodes the rule deletes and the arcs
                                that would dangle highlighted in G, the reasons in place of D
:class:`PushoutFailure`         a span without pushout: the clashing labels
=============================== ==============================================================

Examples
--------
>>> from gmaprewrite.category import derive, pushout
>>> from gmaprewrite.examples.teaching import fig7
>>> ex = fig7()
>>> der = derive(ex.G, ex.rule, ex.match)
>>> po = pushout(der.k, ex.rule.r)         # square (2): H glues R to D along K
>>> [ax.get_title() for ax in draw_construction(po).axes]
['A', 'B', 'C', 'P']
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from matplotlib.patches import ConnectionPatch, FancyArrowPatch

from ..category import (
    Morphism,
    Pullback,
    Pushout,
    PushoutComplement,
    Square,
    commutation_violations,
    natural_pushout_violations,
    pullback_violations,
    pushout,
    pushout_complement,
    pushout_complement_violations,
    pushout_violations,
)
from ..category.graph import Graph
from ..errors import GmapRewriteError, NoPushoutError, Violation
from ._common import (
    DrawError,
    finish_axes,
    new_figure,
    picture_topological,
    scale_of,
)
from .graph import graph_axes, graph_layout
from .legible import movable

__all__ = [
    "ComplementFailure",
    "Cospan",
    "Mediation",
    "PushoutFailure",
    "Span",
    "complement",
    "draw_construction",
    "is_construction",
    "try_pushout",
    "universal",
]

Point = tuple[float, float]

#: Colours of the morphisms of a picture (their arrows and node maps), in order.
MORPHISM_COLOURS = ("#7b3fa0", "#1b8a5a", "#c05a00", "#2a6fb5", "#a0306a", "#5a5a5a", "#8a7a00")


# -- the objects -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Span:
    """A span ``B ←f− A −g→ C`` (two morphisms with one domain).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> ex = fig7()
    >>> Span(ex.rule.l, ex.rule.r).violations()
    []
    """

    f: Morphism
    g: Morphism

    def violations(self) -> list[Violation]:
        """Why the two morphisms are not a span (empty when they are)."""
        if self.f.dom != self.g.dom:
            return [Violation("span", "the two morphisms of a span must have one domain A")]
        return []


@dataclass(frozen=True)
class Cospan:
    """A cospan ``B −f→ D ←g− C`` (two morphisms with one codomain)."""

    f: Morphism
    g: Morphism

    def violations(self) -> list[Violation]:
        """Why the two morphisms are not a cospan (empty when they are)."""
        if self.f.cod != self.g.cod:
            return [Violation("cospan", "the two morphisms of a cospan must have one codomain D")]
        return []


@dataclass(frozen=True)
class Mediation:
    """The universal property of a pushout (pullback) tried on a competing pair.

    For a pushout, ``h: B → Q`` and ``k: C → Q``; for a pullback ``h: X → B`` and
    ``k: X → C``.  :attr:`mediating` is the unique u, or ``None`` with the
    :attr:`violations` saying why there is none.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism, pushout
    >>> A, B, C = Graph(["x"]), Graph(["b"]), Graph(["c"])
    >>> po = pushout(Morphism(A, B, {"x": "b"}), Morphism(A, C, {"x": "c"}))
    >>> Q = Graph(["p", "q"])
    >>> bad = universal(po, Morphism(B, Q, {"b": "p"}), Morphism(C, Q, {"c": "q"}))
    >>> bad.mediating is None, bad.violations[0].condition
    (True, 'cocone')
    >>> good = universal(po, po.inl, po.inr)
    >>> good.mediating.is_isomorphism(), good.violations
    (True, [])
    """

    construction: Pushout | Pullback
    h: Morphism
    k: Morphism
    mediating: Morphism | None = None
    violations: list[Violation] = field(default_factory=list)


def universal(construction: Pushout | Pullback, h: Morphism, k: Morphism) -> Mediation:
    """Try the universal property of *construction* on ``(h, k)``: a :class:`Mediation`
    holding the mediating morphism or the reasons there is none."""
    try:
        u = construction.universal(h, k)
    except GmapRewriteError as exc:
        return Mediation(construction, h, k, None, list(exc.violations))
    return Mediation(construction, h, k, u, [])


@dataclass(frozen=True)
class ComplementFailure:
    """``K −l→ L −m→ G`` without a pushout complement, with the reasons (dangling arcs,
    a non-injective match).

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism
    >>> from gmaprewrite.examples.teaching import fig7
    >>> G = fig7().G                                  # c –4– a
    >>> L, K = Graph(["c"], node_labels={"c": 5}), Graph()   # delete c alone
    >>> fail = complement(Morphism.inclusion(K, L), Morphism.inclusion(L, G))
    >>> sorted(fail.dangling_arcs()), fail.deleted_nodes()
    ([('a', 4, 'c'), ('c', 4, 'a')], ['c'])
    """

    l: Morphism  # noqa: E741  (the paper's name)
    m: Morphism
    violations: list[Violation]

    def deleted_nodes(self) -> list[Hashable]:
        """The nodes of G the rule would delete (``m(L − l(K))``)."""
        kept = {self.l.node(x) for x in self.l.dom.nodes}
        return [self.m.node(v) for v in self.m.dom.nodes if v not in kept]

    def dangling_arcs(self) -> list[Hashable]:
        """The arcs of G that deleting the nodes would leave dangling."""
        return list(
            dict.fromkeys(v.elements[2] for v in self.violations if v.condition == "dangling")
        )


def complement(l: Morphism, m: Morphism) -> PushoutComplement | ComplementFailure:  # noqa: E741
    """The natural pushout complement of ``K −l→ L −m→ G``, or a
    :class:`ComplementFailure` saying why there is none (both can be drawn)."""
    problems = pushout_complement_violations(l, m)
    if problems:
        return ComplementFailure(l, m, problems)
    return pushout_complement(l, m)


@dataclass(frozen=True)
class PushoutFailure:
    """A span ``B ← A → C`` without pushout: a class of glued elements carries two
    different labels.

    Examples
    --------
    >>> from gmaprewrite.category import Graph, Morphism
    >>> A = Graph(["x"]); B = Graph(["b"], node_labels={"b": 1}); C = Graph(["c"], node_labels={"c": 2})
    >>> fail = try_pushout(Morphism(A, B, {"x": "b"}), Morphism(A, C, {"x": "c"}))
    >>> type(fail).__name__, "1" in fail.reason and "2" in fail.reason
    ('PushoutFailure', True)
    """

    f: Morphism
    g: Morphism
    reason: str
    violations: list[Violation] = field(default_factory=list)


def try_pushout(f: Morphism, g: Morphism) -> Pushout | PushoutFailure:
    """The pushout of ``B ←f− A −g→ C``, or a :class:`PushoutFailure` with the clash."""
    try:
        return pushout(f, g)
    except NoPushoutError as exc:
        return PushoutFailure(f, g, exc.message, list(exc.violations))


# -- the diagram engine -------------------------------------------------------------------------------
@dataclass
class _Panel:
    name: str
    graph: Graph | None  # None: a text panel (the reason something does not exist)
    cell: tuple[int, int]
    text: str = ""
    highlight: tuple[Iterable[Hashable], Iterable[Hashable]] = ((), ())


@dataclass
class _Arrow:
    f: Morphism | None
    src: str
    dst: str
    label: str
    dashed: bool = False


def _spread(points: list[Hashable], centre: Point, r: float) -> dict[Hashable, Point]:
    if len(points) == 1:
        return {points[0]: centre}
    out = {}
    for k, v in enumerate(points):
        a = 2 * math.pi * k / len(points) + math.pi / 2
        out[v] = (centre[0] + r * math.cos(a), centre[1] + r * math.sin(a))
    return out


def _pull(X: Graph, f: Morphism, posY: Mapping[Hashable, Point], r: float) -> dict:
    by_image: dict[Hashable, list[Hashable]] = {}
    for x in X.nodes:
        by_image.setdefault(f.node(x), []).append(x)
    out: dict[Hashable, Point] = {}
    for y, xs in by_image.items():
        out.update(_spread(xs, posY[y], r))
    return out


def _push(Y: Graph, into: list[tuple[Morphism, Mapping[Hashable, Point]]], scale: float) -> dict:
    """Positions of Y from the images of positioned graphs; the other nodes of Y in a
    row under them (near, so that one far node does not shrink the whole picture)."""
    known: dict[Hashable, Point] = {}
    taken: set[tuple[float, float]] = set()
    for f, posX in into:
        for x in f.dom.nodes:
            y = f.node(x)
            if y in known:
                continue
            p = posX[x]
            while (round(p[0], 6), round(p[1], 6)) in taken:  # two images at one place
                p = (p[0] + 0.55 * scale, p[1] - 0.55 * scale)
            taken.add((round(p[0], 6), round(p[1], 6)))
            known[y] = p
    if not known:
        return graph_layout(Y)
    rest = [v for v in Y.nodes if v not in known]
    x0 = min(p[0] for p in known.values())
    y0 = min(p[1] for p in known.values()) - 1.2 * scale
    for k, v in enumerate(rest):
        known[v] = (x0 + k * scale, y0)
    return known


def _positions(panels: list[_Panel], arrows: list[_Arrow]) -> dict[str, dict]:
    graphs = {p.name: p.graph for p in panels if p.graph is not None}
    root = next(p.name for p in panels if p.graph is not None)
    pos = {root: graph_layout(graphs[root])}
    scale = scale_of(pos[root]) if len(pos[root]) > 1 else 1.0
    live = [a for a in arrows if a.f is not None and a.src in graphs and a.dst in graphs]
    while len(pos) < len(graphs):
        step = next((a for a in live if a.dst in pos and a.src not in pos), None)
        if step is not None:
            pos[step.src] = _pull(graphs[step.src], step.f, pos[step.dst], 0.3 * scale)
            continue
        step = next((a for a in live if a.src in pos and a.dst not in pos), None)
        if step is not None:
            into = [(a.f, pos[a.src]) for a in live if a.dst == step.dst and a.src in pos]
            pos[step.dst] = _push(graphs[step.dst], into, scale)
            continue
        name = next(n for n in graphs if n not in pos)
        pos[name] = graph_layout(graphs[name])
    return pos


def _box_point(box: Any, towards: Point, gap: float) -> Point:
    """Where the ray from the centre of *box* towards a point leaves the box (+ gap)."""
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    dx, dy = towards[0] - cx, towards[1] - cy
    if dx == dy == 0:
        return (cx, cy)
    hx, hy = (box.x1 - box.x0) / 2 + gap, (box.y1 - box.y0) / 2 + gap
    t = min(hx / abs(dx) if dx else math.inf, hy / abs(dy) if dy else math.inf)
    return (cx + t * dx, cy + t * dy)


def _diagram(
    panels: list[_Panel],
    arrows: list[_Arrow],
    *,
    title: str,
    notes: Iterable[str] = (),
    size: float | None = None,
    mappings: bool | None = None,
) -> Any:
    rows = 1 + max(p.cell[0] for p in panels)
    cols = 1 + max(p.cell[1] for p in panels)
    graphs = [p.graph for p in panels if p.graph is not None]
    if size is None:  # larger graphs, larger panels
        size = min(6.0, 2.9 + 0.12 * max((len(G.nodes) for G in graphs), default=0))
    if mappings is None:
        mappings = sum(len(G.nodes) for G in graphs) <= 60
    width = cols * size
    note_lines: list[str] = []
    for n in notes:
        note_lines += textwrap.wrap(n, max(40, int(width * 13)), subsequent_indent="   ") or [""]
    title_lines = textwrap.wrap(title, max(40, int(width * 11))) if title else []
    pos = _positions(panels, arrows)
    every = {(n, v): q for n, ps in pos.items() for v, q in ps.items()}
    scale = scale_of(every) if len(every) > 1 else 1.0
    r = 0.2 * min(scale, max(scale_of(ps) if len(ps) > 1 else scale for ps in pos.values()))
    xs = [q[0] for q in every.values()] or [0.0]
    ys = [q[1] for q in every.values()] or [0.0]
    xr = max(xs) - min(xs) + 1.2 * scale
    yr = max(ys) - min(ys) + 1.6 * scale
    cell_h = size * min(1.0, max(0.45, yr / xr))  # flat graphs: flat cells
    top_in = 0.25 + 0.22 * len(title_lines)
    bottom_in = 0.15 + 0.17 * len(note_lines)
    height = rows * cell_h + top_in + bottom_in
    fig = new_figure(width, height)
    gs = fig.add_gridspec(
        rows,
        cols,
        left=0.03,
        right=0.97,
        top=1 - top_in / height,
        bottom=bottom_in / height,
        wspace=0.45,
        hspace=0.9,
    )
    axes = {
        p.name: fig.add_subplot(gs[p.cell[0], p.cell[1]])
        for p in sorted(panels, key=lambda p: p.cell)
    }
    topo = picture_topological(graphs)
    pts: list[Point] = []
    for p in panels:
        ax = axes[p.name]
        ax.set_title(p.name, fontsize=11)
        if p.graph is None:
            continue
        nodes, arcs = p.highlight
        pts += graph_axes(
            ax,
            p.graph,
            pos[p.name],
            radius=r,
            topological=topo,
            arc_labels=not topo,
            highlight=nodes,
            highlight_arcs=arcs,
            fontsize=8,
        )
    for p in panels:
        ax = axes[p.name]
        if p.graph is None:
            ax.set_axis_off()
            ax.text(
                0.5,
                0.5,
                "\n".join(textwrap.wrap(p.text, 34)),
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=8,
                color="#a01010",
                bbox=dict(boxstyle="round,pad=0.5", facecolor="#fff3f0", edgecolor="#a01010"),
            )
        else:
            finish_axes(ax, pts or [(0.0, 0.0)], 0.35 * scale)
    for ax in axes.values():
        ax.apply_aspect()
    for k, a in enumerate(arrows):
        colour = MORPHISM_COLOURS[k % len(MORPHISM_COLOURS)]
        A, B = axes[a.src], axes[a.dst]
        ba, bb = A.get_position(), B.get_position()
        ca = ((ba.x0 + ba.x1) / 2, (ba.y0 + ba.y1) / 2)
        cb = ((bb.x0 + bb.x1) / 2, (bb.y0 + bb.y1) / 2)
        title_gap = 0.3 / height  # the panel titles sit above the boxes
        ba = type(ba).from_extents(ba.x0, ba.y0, ba.x1, ba.y1 + title_gap)
        bb = type(bb).from_extents(bb.x0, bb.y0, bb.x1, bb.y1 + title_gap)
        ca = ((ba.x0 + ba.x1) / 2, (ba.y0 + ba.y1) / 2)
        cb = ((bb.x0 + bb.x1) / 2, (bb.y0 + bb.y1) / 2)
        p0, p1 = _box_point(ba, cb, 0.012), _box_point(bb, ca, 0.012)
        fig.add_artist(
            FancyArrowPatch(
                p0,
                p1,
                transform=fig.transFigure,
                arrowstyle="-|>",
                mutation_scale=15,
                linewidth=1.6,
                linestyle=(0, (4, 3)) if a.dashed else "-",
                color=colour,
            )
        )
        mx, my = (p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2
        dx, dy = (p1[0] - p0[0]) * width, (p1[1] - p0[1]) * height  # inches
        n = math.hypot(dx, dy) or 1.0
        nx, ny = -dy / n, dx / n  # the label's side of the arrow
        if abs(nx) > abs(ny):
            ha, va = ("left" if nx > 0 else "right"), "center"
        else:
            ha, va = "center", ("bottom" if ny > 0 else "top")
        off = 0.08  # inches
        movable(
            fig.text(
                mx + nx * off / width,
                my + ny * off / height,
                a.label,
                fontsize=10,
                ha=ha,
                va=va,
                color=colour,
                fontweight="bold",
            )
        )
        if not mappings or a.f is None or a.src not in pos or a.dst not in pos:
            continue
        for x in a.f.dom.nodes:
            fig.add_artist(
                ConnectionPatch(
                    pos[a.src][x],
                    pos[a.dst][a.f.node(x)],
                    coordsA=A.transData,
                    coordsB=B.transData,
                    arrowstyle="-|>",
                    mutation_scale=7,
                    linestyle=(0, (2, 2)),
                    linewidth=0.7,
                    color=colour,
                    alpha=0.45,
                    shrinkA=6,
                    shrinkB=6,
                    zorder=0.5,
                )
            )
    if title_lines:
        fig.suptitle("\n".join(title_lines), fontsize=10, y=1 - 0.08 / height, va="top")
    if note_lines:
        fig.text(
            0.03,
            (bottom_in - 0.08) / height,
            "\n".join(note_lines),
            ha="left",
            va="top",
            fontsize=8,
            color="#222222",
            linespacing=1.35,
        )
    return fig


def _verdict(name: str, problems: list[Violation]) -> str:
    if not problems:
        return f"{name}: yes"
    more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
    return f"{name}: no — {problems[0].message}{more}"


def _square_notes(sq: Square) -> list[str]:
    commute = commutation_violations(sq)
    if commute:
        return [_verdict("commutes", commute)]
    po, pb = pushout_violations(sq), pullback_violations(sq)
    natural = natural_pushout_violations(sq) if not po and not pb else po or pb
    return [
        "commutes: yes",
        _verdict("pushout", po),
        _verdict("pullback", pb),
        _verdict("natural pushout (both)", natural),
    ]


def _square(sq: Square, names: tuple[str, str, str, str], labels: tuple[str, ...]) -> tuple:
    A, B, C, D = names
    panels = [
        _Panel(D, sq.right.cod, (1, 1)),
        _Panel(A, sq.top.dom, (0, 0)),
        _Panel(B, sq.top.cod, (0, 1)),
        _Panel(C, sq.left.cod, (1, 0)),
    ]
    t, lft, rgt, b = labels
    arrows = [
        _Arrow(sq.top, A, B, t),
        _Arrow(sq.left, A, C, lft),
        _Arrow(sq.right, B, D, rgt),
        _Arrow(sq.bottom, C, D, b),
    ]
    return panels, arrows


# -- the pictures ----------------------------------------------------------------------------------------
def is_construction(obj: Any) -> bool:
    """Whether :func:`draw_construction` draws *obj*."""
    return isinstance(
        obj,
        Morphism
        | Span
        | Cospan
        | Square
        | Pushout
        | Pullback
        | PushoutComplement
        | Mediation
        | ComplementFailure
        | PushoutFailure,
    )


def _props(f: Morphism) -> str:
    yes = {True: "yes", False: "no"}
    return (
        f"injective: {yes[f.is_injective()]}; surjective: {yes[f.is_surjective()]}; "
        f"an isomorphism: {yes[f.is_isomorphism()]}; an inclusion: {yes[f.is_inclusion()]}"
    )


def draw_construction(obj: Any, *, title: str | None = None, size: float | None = None) -> Any:
    """The Figure of a morphism, span, cospan, square, pushout, pullback, pushout
    complement, universal property or failure (see the module's table).

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.examples.teaching import fig8
    >>> ex = fig8()
    >>> der = derive(ex.G, ex.rule, ex.match)
    >>> fig = draw_construction(der.left_square())
    >>> [ax.get_title() for ax in fig.axes], fig.texts[-1].get_text().splitlines()[-1]
    (['A', 'B', 'C', 'D'], 'natural pushout (both): yes')
    >>> draw_construction(42)
    Traceback (most recent call last):
    ...
    gmaprewrite.draw._common.DrawError: no construction picture for a int
    """
    if isinstance(obj, Morphism):
        panels = [_Panel("B", obj.cod, (0, 1)), _Panel("A", obj.dom, (0, 0))]
        arrows = [_Arrow(obj, "A", "B", "f")]
        return _diagram(
            panels,
            arrows,
            title=title or f"a morphism f: A → B, f = {obj}",
            notes=[_props(obj)],
            size=size,
        )
    if isinstance(obj, Span | Cospan):
        bad = obj.violations()
        if bad:
            raise DrawError(str(bad[0]))
        if isinstance(obj, Span):
            panels = [_Panel("B", obj.f.cod, (0, 0)), _Panel("A", obj.f.dom, (0, 1))]
            panels.append(_Panel("C", obj.g.cod, (0, 2)))
            arrows = [_Arrow(obj.f, "A", "B", "f"), _Arrow(obj.g, "A", "C", "g")]
            t = "a span B ←f− A −g→ C"
        else:
            panels = [_Panel("D", obj.f.cod, (0, 1)), _Panel("B", obj.f.dom, (0, 0))]
            panels.append(_Panel("C", obj.g.dom, (0, 2)))
            arrows = [_Arrow(obj.f, "B", "D", "f"), _Arrow(obj.g, "C", "D", "g")]
            t = "a cospan B −f→ D ←g− C"
        return _diagram(panels, arrows, title=title or t, size=size)
    if isinstance(obj, Square):
        bad = obj.shape_violations()
        if bad:
            raise DrawError(str(bad[0]))
        panels, arrows = _square(obj, ("A", "B", "C", "D"), ("top", "left", "right", "bottom"))
        return _diagram(
            panels, arrows, title=title or "a square", notes=_square_notes(obj), size=size
        )
    if isinstance(obj, Pushout):
        sq = Square(obj.f, obj.g, obj.inl, obj.inr)
        panels, arrows = _square(sq, ("A", "B", "C", "P"), ("f", "g", "inl", "inr"))
        notes = [
            "P glues B and C along A: the disjoint union of B and C with f(x) and g(x) "
            "identified for every x of A; a glued class keeps the label of its labelled members.",
            *_square_notes(sq)[1:3],
        ]
        return _diagram(
            panels, arrows, title=title or "the pushout P of B ←f− A −g→ C", notes=notes, size=size
        )
    if isinstance(obj, Pullback):
        sq = Square(obj.p1, obj.p2, obj.f, obj.g)
        panels, arrows = _square(sq, ("P", "B", "C", "D"), ("p1", "p2", "f", "g"))
        notes = [
            "P has the pairs (b, c) with f(b) = g(c); a pair is labelled only when b and c "
            "carry the same label.",
            *_square_notes(sq)[1:3],
        ]
        return _diagram(
            panels, arrows, title=title or "the pullback P of B −f→ D ←g− C", notes=notes, size=size
        )
    if isinstance(obj, PushoutComplement):
        panels = [
            _Panel("G", obj.m.cod, (1, 0)),
            _Panel("L", obj.l.cod, (0, 0)),
            _Panel("K", obj.l.dom, (0, 1)),
            _Panel("D", obj.D, (1, 1)),
        ]
        arrows = [
            _Arrow(obj.l, "K", "L", "l"),
            _Arrow(obj.m, "L", "G", "m"),
            _Arrow(obj.k, "K", "D", "k"),
            _Arrow(obj.d, "D", "G", "d"),
        ]
        sq = Square(obj.k, obj.l, obj.d, obj.m)
        notes = [
            "D = G − m(L − K): the elements the rule deletes are removed; the images of the "
            "elements unlabelled in K but labelled in L lose their label (⊥).",
            *_square_notes(sq)[1:],
        ]
        return _diagram(
            panels,
            arrows,
            title=title or "the pushout complement D of K −l→ L −m→ G (square (1) of a derivation)",
            notes=notes,
            size=size,
        )
    if isinstance(obj, ComplementFailure):
        G = obj.m.cod
        panels = [
            _Panel("G", G, (1, 0), highlight=(obj.deleted_nodes(), obj.dangling_arcs())),
            _Panel("L", obj.l.cod, (0, 0)),
            _Panel("K", obj.l.dom, (0, 1)),
            _Panel(
                "D",
                None,
                (1, 1),
                text="no pushout complement: "
                + ", ".join(dict.fromkeys(v.condition for v in obj.violations)),
            ),
        ]
        arrows = [_Arrow(obj.l, "K", "L", "l"), _Arrow(obj.m, "L", "G", "m")]
        notes = [f"{v}" for v in obj.violations[:4]]
        if len(obj.violations) > 4:
            notes.append(f"... and {len(obj.violations) - 4} more")
        if obj.dangling_arcs():
            head = "no pushout complement: the deleted nodes (orange) have arcs outside the match (orange)"
        else:
            head = "no pushout complement: " + "; ".join(
                dict.fromkeys(v.condition for v in obj.violations)
            )
        return _diagram(
            panels,
            arrows,
            title=title or head,
            notes=notes,
            size=size,
        )
    if isinstance(obj, Mediation):
        return _mediation(obj, title, size)
    if isinstance(obj, PushoutFailure):
        panels = [
            _Panel("B", obj.f.cod, (0, 0)),
            _Panel("A", obj.f.dom, (0, 1)),
            _Panel("C", obj.g.cod, (0, 2)),
            _Panel("P", None, (1, 1), text=obj.reason),
        ]
        arrows = [_Arrow(obj.f, "A", "B", "f"), _Arrow(obj.g, "A", "C", "g")]
        return _diagram(
            panels,
            arrows,
            title=title or "a span B ←f− A −g→ C without pushout",
            notes=[str(v) for v in obj.violations[:3]] or [obj.reason],
            size=size,
        )
    raise DrawError(f"no construction picture for a {type(obj).__name__}")


def _mediation(obj: Mediation, title: str | None, size: float | None) -> Any:
    c = obj.construction
    u = obj.mediating
    reason = "; ".join(v.message for v in obj.violations[:2]) or "no mediating morphism"
    if isinstance(c, Pushout):
        panels = [
            _Panel("P", c.apex, (1, 1)),
            _Panel("A", c.f.dom, (0, 0)),
            _Panel("B", c.f.cod, (0, 1)),
            _Panel("C", c.g.cod, (1, 0)),
            _Panel("Q", obj.h.cod, (2, 2)),
        ]
        arrows = [
            _Arrow(c.f, "A", "B", "f"),
            _Arrow(c.g, "A", "C", "g"),
            _Arrow(c.inl, "B", "P", "inl"),
            _Arrow(c.inr, "C", "P", "inr"),
            _Arrow(obj.h, "B", "Q", "h"),
            _Arrow(obj.k, "C", "Q", "k"),
        ]
        if u is not None:
            arrows.append(_Arrow(u, "P", "Q", "u", dashed=True))
            head = "the universal property of the pushout: the mediating u: P → Q (dashed)"
            notes = [
                f"u ∘ inl = h and u ∘ inr = k, and u is the only such morphism: u = {u}"
            ]
        else:
            head = "the universal property of the pushout: no mediating u: P → Q"
            notes = [f"(h, k) is not a cocone: {reason}"]
    else:
        panels = [
            _Panel("D", c.f.cod, (2, 2)),
            _Panel("X", obj.h.dom, (0, 0)),
            _Panel("P", c.apex, (1, 1)),
            _Panel("B", c.f.dom, (1, 2)),
            _Panel("C", c.g.dom, (2, 1)),
        ]
        arrows = [
            _Arrow(obj.h, "X", "B", "h"),
            _Arrow(obj.k, "X", "C", "k"),
            _Arrow(c.p1, "P", "B", "p1"),
            _Arrow(c.p2, "P", "C", "p2"),
            _Arrow(c.f, "B", "D", "f"),
            _Arrow(c.g, "C", "D", "g"),
        ]
        if u is not None:
            arrows.insert(2, _Arrow(u, "X", "P", "u", dashed=True))
            head = "the universal property of the pullback: the mediating u: X → P (dashed)"
            notes = [f"p1 ∘ u = h and p2 ∘ u = k, and u is the only such morphism: u = {u}"]
        else:
            head = "the universal property of the pullback: no mediating u: X → P"
            notes = [f"(h, k) is not a cone: {reason}"]
    return _diagram(panels, arrows, title=title or head, notes=notes, size=size)

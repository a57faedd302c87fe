"""Partially labelled graphs drawn with their labels (SPEC §1), ⊥ shown as such.

Nodes are circles with their id, filled with their colour label when they have one;
the label is written under the node (``⊥`` when undefined).  Symmetric pairs of arcs
are drawn once, as an undirected line; an arc without a reverse gets an arrow.  Arcs
of a topological graph (labels 0..n) use the paper's code (α0 black, α1 red dashed, α2
blue double); other arc labels are written at the middle of the arc.  Parallel arcs
are curved apart, identical ones drawn once with a multiplicity ``×k``.

Examples
--------
>>> from gmaprewrite.category import Graph
>>> G = Graph.undirected("abc", [("a", "b", 2), ("b", "c", 4)], {"a": 1, "b": 7})
>>> fig = draw_graph(G, title="G")
>>> [t.get_text() for t in fig.axes[0].texts if t.get_text() in ("⊥", "7")]
['7', '⊥']
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from matplotlib.patches import Circle, FancyArrowPatch

from ..category.graph import Graph
from ._common import (
    alpha_style,
    as_graph,
    as_topological,
    colour_of,
    finish_axes,
    fmt_label,
    fmt_node,
    new_figure,
    positions_from_labels,
    scale_of,
)
from .geometry import layout_nodes, map_geometry
from .legible import movable

__all__ = ["draw_graph", "graph_axes", "graph_layout"]

Node = Hashable
Point = tuple[float, float]

#: The colour of highlighted nodes and arcs (a match, the arcs that dangle).
HIGHLIGHT = "#ff7f0e"


def graph_layout(
    G: Graph, known: Mapping[Node, Point] | None = None, seed: int = 7
) -> dict[Node, Point]:
    """Positions for the nodes of *G*: the *known* ones kept; for a topological graph
    whose darts carry positions, the middles of the darts drawn the paper's way; else a
    deterministic spring layout.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> graph_layout(fig7().G)                            # c –4– a –2– b: a path
    {'a': (0.0, 0.0), 'c': (1.0, 0.0), 'b': (2.3, 0.0)}
    >>> graph_layout(fig7().G, known={"c": (0, 1)})["c"]
    (0.0, 1.0)
    """
    known = dict(known or {})
    n = as_topological(G)
    if n is not None and not known and positions_from_labels(G):
        geo = map_geometry(G, n)
        return {d: geo.darts[d].mid for d in G.nodes}
    edges = [(s, t) for _e, s, t, _l in G.arc_items() if s != t]
    return layout_nodes(list(G.nodes), edges, known, seed=seed)


def _label_text(label: Any, col: str) -> str:
    return fmt_label(label)


def _stroke(
    ax: Any,
    p: Point,
    q: Point,
    rad: float,
    label: Any,
    topo: bool,
    directed: bool,
    shrink: float,
    zorder: float,
) -> None:
    style = (
        alpha_style(label)
        if topo
        else {"color": "#333333", "linestyle": "-", "linewidth": 1.1, "double": False}
    )
    arrow = "-|>" if directed else "-"
    kw = dict(
        connectionstyle=f"arc3,rad={rad}",
        arrowstyle=arrow,
        mutation_scale=10,
        shrinkA=0,
        shrinkB=0,
        zorder=zorder,
    )
    P, Q = _trim(p, q, shrink)
    if style["double"]:
        ax.add_patch(FancyArrowPatch(P, Q, color=style["color"], linewidth=3.4, **kw))
        ax.add_patch(
            FancyArrowPatch(
                P,
                Q,
                color="white",
                linewidth=1.3,
                **{**kw, "zorder": zorder + 0.01, "arrowstyle": "-"},
            )
        )
    else:
        ax.add_patch(
            FancyArrowPatch(
                P,
                Q,
                color=style["color"],
                linestyle=style["linestyle"],
                linewidth=style["linewidth"],
                **kw,
            )
        )


def _trim(p: Point, q: Point, r: float) -> tuple[Point, Point]:
    dx, dy = q[0] - p[0], q[1] - p[1]
    n = math.hypot(dx, dy)
    if n <= 2 * r:
        return p, q
    ux, uy = dx / n, dy / n
    return (p[0] + ux * r, p[1] + uy * r), (q[0] - ux * r, q[1] - uy * r)


def graph_axes(
    ax: Any,
    G: Graph,
    positions: Mapping[Node, Point],
    *,
    names: bool = True,
    labels: bool = True,
    arc_labels: bool | None = None,
    highlight: Iterable[Node] = (),
    highlight_arcs: Iterable[Any] = (),
    col: str = "col",
    radius: float | None = None,
    fontsize: float = 8,
    topological: bool | None = None,
) -> list[Point]:
    """Draw *G* at *positions* onto *ax*; return the points used.

    *topological* forces (or forbids) the α-link style of arcs; by default it is used
    when the graph looks like an n-topological graph (labels 0..n, 0 among them).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from gmaprewrite.examples.teaching import fig7
    >>> G, ax = fig7().G, Figure().add_subplot()
    >>> pts = graph_axes(ax, G, graph_layout(G))
    >>> sorted(t.get_text() for t in ax.texts)            # names, node labels, arc labels
    ['1', '2', '2', '3', '4', '5', 'a', 'b', 'c']
    """
    topo = as_topological(G) is not None if topological is None else topological
    if arc_labels is None:
        arc_labels = not topo
    scale = scale_of({v: positions[v] for v in G.nodes}) if len(G.nodes) > 1 else 1.0
    r = radius if radius is not None else 0.2 * scale
    hl = set(highlight)
    hl_arcs = {(G.source(e), G.target(e), G.arc_label(e)) for e in highlight_arcs if e in G.arcs}
    hl_arcs |= {(t, s, lab) for s, t, lab in hl_arcs}
    pts: list[Point] = []
    # group arcs: undirected pairs, directed leftovers, loops
    groups: dict[frozenset, dict[tuple[Node, Node, Any], int]] = {}
    for _e, s, t, lab in G.arc_items():
        key = frozenset((s, t))
        d = groups.setdefault(key, {})
        d[(s, t, lab)] = d.get((s, t, lab), 0) + 1
    loop_slots: dict[Node, int] = {}
    for key, counts in groups.items():
        ends = sorted(key, key=repr)
        strokes: list[tuple[Node, Node, Any, bool, int]] = []
        if len(ends) == 1:
            v = ends[0]
            for (_s, _t, lab), k in counts.items():
                strokes.append((v, v, lab, False, k))
        else:
            u, v = ends
            labs = list(dict.fromkeys(lab for (_s, _t, lab) in counts))
            for lab in labs:
                fwd = counts.get((u, v, lab), 0)
                bwd = counts.get((v, u, lab), 0)
                both = min(fwd, bwd)
                if both:
                    strokes.append((u, v, lab, False, both))
                if fwd > both:
                    strokes.append((u, v, lab, True, fwd - both))
                if bwd > both:
                    strokes.append((v, u, lab, True, bwd - both))
        if len(ends) == 1:
            v = ends[0]
            for _s, _t, lab, _dir, k in strokes:
                slot = loop_slots.get(v, 0)
                loop_slots[v] = slot + 1
                ang = math.radians(90 + 55 * ((slot + 1) // 2) * (1 if slot % 2 else -1))
                c = (
                    positions[v][0] + 1.55 * r * math.cos(ang),
                    positions[v][1] + 1.55 * r * math.sin(ang),
                )
                rl = 0.62 * r
                if (v, v, lab) in hl_arcs:
                    ax.add_patch(
                        Circle(c, rl, fill=False, edgecolor=HIGHLIGHT, linewidth=6, alpha=0.7, zorder=0.9)
                    )
                st = (
                    alpha_style(lab)
                    if topo
                    else {"color": "#333333", "linestyle": "-", "linewidth": 1.1, "double": False}
                )
                if st["double"]:
                    ax.add_patch(
                        Circle(c, rl, fill=False, edgecolor=st["color"], linewidth=3.0, zorder=1)
                    )
                    ax.add_patch(
                        Circle(c, rl, fill=False, edgecolor="white", linewidth=1.1, zorder=1.01)
                    )
                else:
                    ax.add_patch(
                        Circle(
                            c,
                            rl,
                            fill=False,
                            edgecolor=st["color"],
                            linestyle=st["linestyle"],
                            linewidth=st["linewidth"],
                            zorder=1,
                        )
                    )
                text = _arc_text(lab, k, arc_labels)
                if text:
                    tp = (c[0] + 1.9 * rl * math.cos(ang), c[1] + 1.9 * rl * math.sin(ang))
                    movable(
                        ax.text(
                            tp[0],
                            tp[1],
                            text,
                            fontsize=fontsize - 1,
                            ha="center",
                            va="center",
                            zorder=5,
                            color="#333333",
                        )
                    )
                pts.append((c[0] + rl * 2 * math.cos(ang), c[1] + rl * 2 * math.sin(ang)))
            continue
        m = len(strokes)
        rads = [0.0] if m == 1 else [0.35 * (j - (m - 1) / 2) for j in range(m)]
        for (s, t, lab, directed, k), rad in zip(strokes, rads):
            p, q = positions[s], positions[t]
            if (s, t, lab) in hl_arcs:
                P, Q = _trim(p, q, r)
                ax.add_patch(
                    FancyArrowPatch(
                        P,
                        Q,
                        connectionstyle=f"arc3,rad={rad}",
                        arrowstyle="-",
                        color=HIGHLIGHT,
                        linewidth=6,
                        alpha=0.7,
                        zorder=0.9,
                    )
                )
            _stroke(ax, p, q, rad, lab, topo, directed, r, zorder=1)
            text = _arc_text(lab, k, arc_labels)
            if text:
                dx, dy = q[0] - p[0], q[1] - p[1]
                mx = (p[0] + q[0]) / 2 + 0.5 * rad * dy
                my = (p[1] + q[1]) / 2 - 0.5 * rad * dx
                movable(
                    ax.text(
                        mx,
                        my,
                        text,
                        fontsize=fontsize - 1,
                        ha="center",
                        va="center",
                        zorder=5,
                        bbox=dict(
                            boxstyle="round,pad=0.15",
                            facecolor="white",
                            edgecolor="none",
                            alpha=0.85,
                        ),
                    )
                )
    for v, lab in G.node_items():
        p = positions[v]
        colour = colour_of(lab, col)
        ax.add_patch(
            Circle(
                p,
                r,
                facecolor=colour if colour is not None else "white",
                edgecolor=HIGHLIGHT if v in hl else "#222222",
                linewidth=2.2 if v in hl else 1.0,
                zorder=3,
            )
        )
        if names:
            dark = colour is not None and sum(colour) < 1.2
            name = fmt_node(v)
            ax.text(
                p[0],
                p[1],
                name,
                fontsize=fontsize,
                ha="center",
                va="center",
                zorder=4,
                color="white" if dark else "black",
                # a name wider than its node stays readable over the arcs
                bbox=None
                if len(name) <= 2
                else dict(boxstyle="round,pad=0.12", facecolor=colour or "white", edgecolor="none", alpha=0.85),
            )
        if labels:
            text = _label_text(lab, col)
            movable(
                ax.text(
                    p[0],
                    p[1] - 1.25 * r,
                    text,
                    fontsize=fontsize - 1,
                    ha="center",
                    va="top",
                    zorder=4,
                    color="#777777" if lab is None else "#1a1a1a",
                    style="italic" if lab is None else "normal",
                )
            )
        pts += [(p[0] - r, p[1] - 2.2 * r), (p[0] + r, p[1] + r)]
    return pts


def _arc_text(lab: Any, k: int, arc_labels: bool) -> str:
    text = fmt_label(lab) if arc_labels else ""
    if k > 1:
        text = f"{text} ×{k}" if text else f"×{k}"
    return text


def draw_graph(
    obj: Any,
    ax: Any = None,
    *,
    positions: Mapping[Node, Point] | None = None,
    names: bool = True,
    labels: bool = True,
    arc_labels: bool | None = None,
    highlight: Iterable[Node] = (),
    title: str | None = None,
    size: float = 4.0,
    topological: bool | None = None,
) -> Any:
    """Draw a partially labelled graph with its labels (⊥ written as ``⊥``).

    Parameters
    ----------
    positions
        ``{node: (x, y)}`` for some or all nodes (the others are laid out).
    names, labels
        Write node ids inside the nodes / node labels under them.
    arc_labels
        Write arc labels (default: yes unless the arcs are α-links, which are drawn in
        the paper's style instead).

    Returns
    -------
    The new Figure when *ax* is ``None``, else *ax*.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig8
    >>> fig = draw_graph(fig8().expected_D, title="D of Fig 8")
    >>> fig.axes[0].get_title(), "⊥" in [t.get_text() for t in fig.axes[0].texts]
    ('D of Fig 8', True)
    """
    G, _n = as_graph(obj)
    pos = graph_layout(G, positions)
    fig = None
    if ax is None:
        fig = new_figure(size, size)
        ax = fig.add_subplot(1, 1, 1)
    pts = graph_axes(
        ax,
        G,
        pos,
        names=names,
        labels=labels,
        arc_labels=arc_labels,
        highlight=highlight,
        topological=topological,
    )
    scale = scale_of(pos) if len(pos) > 1 else 1.0
    finish_axes(ax, pts or [(0.0, 0.0)], 0.15 * scale)
    if title:
        ax.set_title(title, fontsize=10)
    return fig if fig is not None else ax

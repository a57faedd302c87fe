"""Direct derivations drawn as the two DPO squares (Def 2, paper Fig 9b)::

    L ◀── K ──▶ R
    │m  (1) │   (2) │m*
    ▼       ▼       ▼
    G ◀── D ──▶ H

Every element keeps its place across the six graphs: D sits inside G, L and K at
their images in G, R at its image in H.  G-maps with positions are drawn the paper's
way (darts as segments, faces filled in G and H); other graphs as labelled graphs with
⊥ written out, so the unlabelled interface elements of K and D are visible.

Examples
--------
>>> from gmaprewrite.category import derive
>>> from gmaprewrite.examples import teaching
>>> ex = teaching.fig8()
>>> fig = draw_derivation(derive(ex.G, ex.rule, ex.match))
>>> [ax.get_title() for ax in fig.axes]
['L', 'K', 'R', 'G', 'D', 'H']
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

from ..category.graph import Graph
from ._common import (
    DrawError,
    as_topological,
    finish_axes,
    new_figure,
    picture_topological,
    positions_from_labels,
    scale_of,
)
from .geometry import MapGeometry, aligned, layout_nodes, map_geometry
from .gmap import gmap_axes
from .graph import graph_axes, graph_layout

__all__ = ["derivation_style", "draw_derivation"]

Point = tuple[float, float]


def _parts(der: Any) -> Any:
    if hasattr(der, "derivation") and not hasattr(der, "comatch"):
        der = der.derivation  # a SchemeApplication
    for a in ("rule", "match", "D", "H", "d", "h", "comatch"):
        if not hasattr(der, a):
            raise DrawError(f"cannot draw a {type(der).__name__} as a derivation (no {a!r})")
    return der


def derivation_style(der: Any, dimension: int | None = None) -> tuple[str, int | None]:
    """``("darts", n)`` for a derivation of G-maps (darts placed by their positions, or
    by a layout when they have none), else ``("graph", n-or-None)``.

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.examples.teaching import fig7
    >>> from gmaprewrite.gmap import GMapGraph
    >>> from gmaprewrite.schemes.instantiate import apply_scheme
    >>> from gmaprewrite.schemes.library import load_library
    >>> ex = fig7()
    >>> derivation_style(derive(ex.G, ex.rule, ex.match))                  # nodes and labels
    ('graph', None)
    >>> G = GMapGraph(two_faces(), 2, (POS, COL))
    >>> derivation_style(apply_scheme(load_library()["red_face"], G, {"a": "a"}))       # G-maps
    ('darts', 2)
    """
    from .display import _is_gmap_like

    der = _parts(der)
    G = der.G
    n = dimension if dimension is not None else as_topological(G)
    if (
        n is not None
        and len(G.nodes)
        and (len(positions_from_labels(G)) == len(G.nodes) or _is_gmap_like(G))
    ):
        return "darts", n
    return "graph", n


def draw_derivation(
    der: Any,
    *,
    style: str | None = None,
    dimension: int | None = None,
    names: bool = True,
    labels: bool | None = None,
    title: str | None = None,
    size: float = 3.3,
) -> Any:
    """The Figure of a direct derivation: L ← K → R over G ← D → H.

    Parameters
    ----------
    der
        A :class:`~gmaprewrite.category.Derivation` (or a scheme application, whose
        derivation is drawn).
    style
        ``"darts"`` (G-maps the paper's way) or ``"graph"``; default
        :func:`derivation_style`.
    labels
        Write node labels (graph style; default yes when there are at most 20 nodes).

    Examples
    --------
    >>> from gmaprewrite.category import derive
    >>> from gmaprewrite.examples.teaching import fig7
    >>> ex = fig7()
    >>> fig = draw_derivation(derive(ex.G, ex.rule, ex.match))
    >>> [ax.get_title() for ax in fig.axes]                # the two DPO squares
    ['L', 'K', 'R', 'G', 'D', 'H']
    """
    der = _parts(der)
    auto, n = derivation_style(der, dimension)
    style = style or auto
    if style not in ("darts", "graph"):
        raise DrawError(f"unknown derivation style {style!r}; use 'darts' or 'graph'")
    rule = der.rule
    L, K, R, G, D, H = rule.L, rule.K, rule.R, der.G, der.D, der.H
    fig = new_figure(3 * size, 2 * size)
    axes = [fig.add_subplot(2, 3, k + 1) for k in range(6)]
    graphs = (L, K, R, G, D, H)
    titles = ("L", "K", "R", "G", "D", "H")
    if style == "darts":
        if n is None:
            raise DrawError("the darts style needs a topological graph (arcs labelled 0..n)")
        _draw_darts(axes, der, n, names)
    else:
        _draw_graphs(axes, der, names, labels)
    for ax, t in zip(axes, titles):
        ax.set_title(t, fontsize=11)
    # rows as flat as the graphs (one scale for the six panels): no empty bands
    x0, x1 = axes[0].get_xlim()
    y0, y1 = axes[0].get_ylim()
    ratio = (y1 - y0) / (x1 - x0) if x1 > x0 else 1.0
    row = size * min(1.0, max(0.5, ratio))
    height = 2 * row + 1.3
    fig.set_size_inches(3 * size, height)
    fig.subplots_adjust(
        left=0.02,
        right=0.98,
        bottom=0.1 / height,
        top=1 - 0.6 / height,
        wspace=0.3,
        hspace=0.55 / (row / height) / 2 if row < size else 0.3,
    )
    _arrows(fig, axes)
    if title is None:
        name = getattr(rule, "name", None)
        title = f"direct derivation G ⇒ H by {name}" if name else "direct derivation G ⇒ H"
    fig.suptitle(title, fontsize=11)
    del graphs
    return fig


def _arrows(fig: Any, axes: list[Any]) -> None:
    def box(k: int) -> Any:
        return axes[k].get_position()

    for row in (0, 1):
        a, b, c = box(3 * row), box(3 * row + 1), box(3 * row + 2)
        y = (a.y0 + a.y1) / 2
        fig.text((a.x1 + b.x0) / 2, y, "←", fontsize=20, ha="center", va="center", color="#444")
        fig.text((b.x1 + c.x0) / 2, y, "→", fontsize=20, ha="center", va="center", color="#444")
    top, bottom = box(0), box(3)
    y = top.y0 - 0.3 * (top.y0 - bottom.y1)
    for k, name in zip(range(3), ("m", "", "m*")):
        bx = box(k)
        x = (bx.x0 + bx.x1) / 2
        fig.text(x, y, "↓", fontsize=18, ha="center", va="center", color="#444")
        if name:
            fig.text(x + 0.015, y, name, fontsize=10, ha="left", va="center", color="#444")
    a, b, c = box(0), box(1), box(2)
    ymid = y
    fig.text((a.x1 + b.x0) / 2, ymid, "(1)", fontsize=10, ha="center", va="center", color="#666")
    fig.text((b.x1 + c.x0) / 2, ymid, "(2)", fontsize=10, ha="center", va="center", color="#666")


def _pull(geo: MapGeometry, X: Graph, via: Any) -> MapGeometry:
    """The geometry of graph X whose nodes go into *geo*'s graph by the node map *via*."""
    darts = {}
    vertex = {}
    back: dict[Any, Any] = {}
    for v in X.nodes:
        w = via(v)
        if w in geo.darts:
            darts[v] = geo.darts[w]
            vertex[v] = geo.vertex[w]
            back.setdefault(w, v)
    paths = {
        (back[a], back[b], i): pts
        for (a, b, i), pts in geo.paths.items()
        if a in back and b in back
    }
    return MapGeometry(geo.dimension, darts, vertex, [], geo.scale, geo.laid_out, paths)


def _draw_darts(axes: list[Any], der: Any, n: int, names: bool) -> None:
    rule = der.rule
    G, D, H = der.G, der.D, der.H
    geoG = map_geometry(G, n)
    geoH = map_geometry(H, n)
    if geoG.free and geoH.free:  # two layouts: turn H's to match G's on the kept darts
        targets = {}
        for v in D.nodes:
            g, h = der.d.node(v), der.h.node(v)
            if g in geoG.vertex and h in geoH.vertex:
                targets[h] = geoG.vertex[g]
        geoH = aligned(geoH, targets)
    geoD = _pull(geoG, D, der.d.node)
    geoL = _pull(geoG, rule.L, der.match.node)
    geoK = _pull(geoL, rule.K, rule.l.node)
    geoR = _pull(geoH, rule.R, der.comatch.node)
    pts: list[Point] = []
    panels = (
        (rule.L, geoL, False),
        (rule.K, geoK, False),
        (rule.R, geoR, False),
        (G, geoG, True),
        (D, geoD, False),
        (H, geoH, True),
    )
    for ax, (X, geo, fill) in zip(axes, panels):
        pts += gmap_axes(
            ax, X, geo, names=names, fill=fill, fontsize=7 if len(G.nodes) <= 40 else 5
        )
    scale = max(geoG.scale, 1e-9)
    for ax in axes:
        finish_axes(ax, pts or [(0.0, 0.0)], 0.12 * scale)


def _draw_graphs(axes: list[Any], der: Any, names: bool, labels: bool | None) -> None:
    rule = der.rule
    G, D, H = der.G, der.D, der.H
    # lay G out with the arcs H adds between preserved nodes, so that they do not cross
    inv_h = {der.h.node(v): v for v in D.nodes}
    extra = []
    for _e, s, t, _l in H.arc_items():
        if s != t and s in inv_h and t in inv_h:
            extra.append((der.d.node(inv_h[s]), der.d.node(inv_h[t])))
    base = [(s, t) for _e, s, t, _l in G.arc_items() if s != t]
    known = positions_from_labels(G) if as_topological(G) is None else {}
    posG = (
        layout_nodes(list(G.nodes), base + extra, known)
        if extra and len(known) < len(G.nodes)
        else graph_layout(G)
    )
    posD = {v: posG[der.d.node(v)] for v in D.nodes}
    posL = {v: posG[der.match.node(v)] for v in rule.L.nodes}
    posK = {v: posL[rule.l.node(v)] for v in rule.K.nodes}
    knownH: dict[Hashable, Point] = {}
    for v in D.nodes:
        knownH[der.h.node(v)] = posD[v]
    for v in rule.K.nodes:  # preserved nodes: where K sits
        knownH.setdefault(der.comatch.node(rule.r.node(v)), posK[v])
    edges = [(s, t) for _e, s, t, _l in H.arc_items() if s != t]
    posH = layout_nodes(list(H.nodes), edges, knownH)
    posR = {v: posH[der.comatch.node(v)] for v in rule.R.nodes}
    positions = (posL, posK, posR, posG, posD, posH)
    graphs = (rule.L, rule.K, rule.R, G, D, H)
    allpos = {(k, v): p for k, pos in enumerate(positions) for v, p in pos.items()}
    scale = scale_of(posH | posG) if len(posH | posG) > 1 else 1.0
    r = 0.2 * scale
    if labels is None:
        labels = len(G.nodes) <= 20
    topo = picture_topological(graphs)
    pts: list[Point] = []
    for ax, X, pos in zip(axes, graphs, positions):
        pts += graph_axes(
            ax,
            X,
            pos,
            names=names,
            labels=labels,
            radius=r,
            topological=topo,
            arc_labels=not topo,
            fontsize=9.5,
        )
    for ax in axes:
        finish_axes(ax, pts or list(allpos.values()) or [(0.0, 0.0)], 0.35 * scale)

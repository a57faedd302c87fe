"""G-maps drawn as the paper draws them (Figs 12–13, 17).

Each dart is a short segment inside its face near its vertex (a dot marks the vertex
end); α0 links are black lines, α1 links red dashed lines, α2 links blue double lines
(α3 green dash-dotted); an i-loop (a dart on the i-border) is a small circle in the
i-style.  Faces are filled with their ``col`` colour; positions come from ``pos`` or a
layout.  A dart's dot is filled with its own colour label, white when it has none (⊥).

Examples
--------
>>> from gmaprewrite.examples.objects import two_faces
>>> fig = draw_gmap(two_faces(), title="Fig 12(d)")
>>> len(fig.axes)
1
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Any

from matplotlib.patches import Circle, Polygon

from ..category.graph import Graph
from ._common import (
    alpha_style,
    as_graph,
    colour_of,
    finish_axes,
    fmt_node,
    is_dim_label,
    new_figure,
)
from .geometry import MapGeometry, loop_centre, map_geometry
from .legible import movable

__all__ = ["draw_gmap", "draw_link", "draw_path", "gmap_axes"]

Dart = Hashable


def draw_link(
    ax: Any,
    p: tuple[float, float],
    q: tuple[float, float],
    i: int,
    *,
    zorder: float = 2,
    width: float = 1.0,
) -> None:
    """One i-link from *p* to *q* in the paper's style (double lines for α2).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> draw_link(ax, (0, 0), (1, 0), 1); draw_link(ax, (0, 0), (0, 1), 2)
    >>> [(line.get_color(), line.get_linestyle()) for line in ax.lines]   # α1 dashed red, α2 double blue
    [('#d62728', '--'), ('#1f4fd8', '-'), ('white', '-')]
    """
    st = alpha_style(i)
    xs, ys = (p[0], q[0]), (p[1], q[1])
    if st["double"]:
        ax.plot(
            xs, ys, color=st["color"], linewidth=3.4 * width, solid_capstyle="butt", zorder=zorder
        )
        ax.plot(
            xs,
            ys,
            color="white",
            linewidth=1.3 * width,
            solid_capstyle="butt",
            zorder=zorder + 0.01,
        )
    else:
        ax.plot(
            xs,
            ys,
            color=st["color"],
            linestyle=st["linestyle"],
            linewidth=st["linewidth"] * width,
            zorder=zorder,
        )


def draw_path(ax: Any, points: Iterable[tuple[float, float]], i: int, *, zorder: float = 2) -> None:
    """An i-link along a polyline (an α0 link following a bent edge), in the i-style.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> draw_path(ax, [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)], 0)
    >>> len(ax.lines), [float(x) for x in ax.lines[0].get_xdata()]
    (1, [0.0, 1.0, 2.0])
    """
    pts = list(points)
    st = alpha_style(i)
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    if st["double"]:
        ax.plot(xs, ys, color=st["color"], linewidth=3.4, solid_capstyle="butt", zorder=zorder)
        ax.plot(xs, ys, color="white", linewidth=1.3, solid_capstyle="butt", zorder=zorder + 0.01)
    else:
        ax.plot(
            xs,
            ys,
            color=st["color"],
            linestyle=st["linestyle"],
            linewidth=st["linewidth"],
            zorder=zorder,
        )


def draw_loop(
    ax: Any, centre: tuple[float, float], radius: float, i: int, *, zorder: float = 2
) -> None:
    """An i-loop drawn as a small circle in the i-style."""
    st = alpha_style(i)
    if st["double"]:
        ax.add_patch(
            Circle(centre, radius, fill=False, edgecolor=st["color"], linewidth=3.0, zorder=zorder)
        )
        ax.add_patch(
            Circle(
                centre, radius, fill=False, edgecolor="white", linewidth=1.1, zorder=zorder + 0.01
            )
        )
    else:
        ax.add_patch(
            Circle(
                centre,
                radius,
                fill=False,
                edgecolor=st["color"],
                linestyle=st["linestyle"],
                linewidth=st["linewidth"],
                zorder=zorder,
            )
        )


def gmap_axes(
    ax: Any,
    G: Graph,
    geo: MapGeometry,
    *,
    names: bool = True,
    loops: bool = True,
    fill: bool = True,
    highlight: Iterable[Dart] = (),
    col: str = "col",
    fontsize: float | None = None,
) -> list[tuple[float, float]]:
    """Draw the darts of *G* with the given geometry onto *ax*; return the points used.

    Darts of *G* missing from *geo* are skipped (a partial view of a larger drawing).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from gmaprewrite.draw.geometry import map_geometry
    >>> from gmaprewrite.examples.objects import two_faces
    >>> ax = Figure().add_subplot()
    >>> pts = gmap_axes(ax, two_faces(), map_geometry(two_faces(), 2))
    >>> sorted(t.get_text() for t in ax.texts) == sorted("abcdefghijklmn")
    True
    """
    pts: list[tuple[float, float]] = []
    darts = [d for d in G.nodes if d in geo.darts]
    if fontsize is None:
        fontsize = 8 if len(darts) <= 40 else 6
    present = set(darts)
    hl = set(highlight)
    tint: dict[Dart, tuple[float, float, float]] = {}
    if fill:
        for face in geo.faces:
            if not face.closed or not face.darts <= present or len(face.polygon) < 3:
                continue
            if not face.filled:
                # a face the layout cannot fill cleanly (crossings, the outer face) still
                # shows its colour: a light wash, and its darts drawn in the colour
                if face.colour is None or face.outer:
                    if face.colour is not None:
                        tint.update(dict.fromkeys(face.darts, face.colour))
                    continue
                tint.update(dict.fromkeys(face.darts, face.colour))
            colour = face.colour if face.colour is not None else (0.93, 0.93, 0.93)
            ax.add_patch(
                Polygon(
                    face.polygon,
                    closed=True,
                    facecolor=colour,
                    alpha=0.38 if face.filled else 0.16,
                    edgecolor=(0.6, 0.6, 0.6),
                    linewidth=0.6,
                    zorder=0,
                )
            )
            pts += list(face.polygon)
    r_loop = 0.03 * geo.scale
    seen: set[tuple[frozenset, int]] = set()
    for _e, s, t, lab in G.arc_items():
        if s not in present or t not in present or not is_dim_label(lab):
            continue
        key = (frozenset((s, t)), lab)
        if key in seen:
            continue
        seen.add(key)
        gs = geo.darts[s]
        if s == t:
            if not loops:
                continue
            # outside the dart, on the edge side for α2, beyond its ends for α0 / α1
            c, r_loop = loop_centre(gs, lab, geo.scale)
            draw_loop(ax, c, r_loop, lab, zorder=2)
            pts.append(c)
            continue
        gt = geo.darts[t]
        path = geo.paths.get((s, t, lab))
        if path is not None:
            draw_path(ax, path, lab)
            pts += list(path)
        else:
            draw_link(ax, gs.anchor(lab), gt.anchor(lab), lab)
    for d in darts:
        g = geo.darts[d]
        colour = colour_of(G.node_label(d), col)
        lw = 4.2 if d in hl else 3.2
        ax.plot(
            (g.start[0], g.end[0]),
            (g.start[1], g.end[1]),
            color="#ff7f0e" if d in hl else _darker(tint[d]) if d in tint else "#5a5a5a",
            linewidth=lw,
            solid_capstyle="butt",
            zorder=3,
        )
        ax.plot(
            [g.start[0]],
            [g.start[1]],
            marker="o",
            linestyle="none",
            color="#222222",
            markersize=4.2,
            markerfacecolor=colour if colour is not None else "white",
            markeredgecolor="#222222",
            markeredgewidth=0.8,
            zorder=3.5,
        )
        pts += [g.start, g.end]
        if names:
            p = g.label_point
            movable(
                ax.text(
                    p[0],
                    p[1],
                    fmt_node(d),
                    fontsize=fontsize,
                    ha="center",
                    va="center",
                    zorder=4,
                    color="#111111",
                )
            )
    return pts


def draw_gmap(
    obj: Any,
    ax: Any = None,
    *,
    names: bool = True,
    loops: bool = True,
    fill: bool = True,
    title: str | None = None,
    highlight: Iterable[Dart] = (),
    geometry: MapGeometry | None = None,
    pos: str = "pos",
    col: str = "col",
    size: float | None = None,
) -> Any:
    """Draw an n-G-map (a GMapGraph, a GMap store or a literal graph) the paper's way.

    Parameters
    ----------
    names
        Write each dart's name beside it.
    loops
        Draw i-loops (border darts) as small circles.
    fill
        Fill closed faces with their colour (light grey when they have none).
    highlight
        Darts drawn thicker in orange (e.g. a match).
    geometry
        A precomputed :class:`~gmaprewrite.draw.geometry.MapGeometry` (to draw several
        graphs with the same dart positions).

    Returns
    -------
    The new :class:`~matplotlib.figure.Figure` when *ax* is ``None``, else *ax*.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> fig = draw_gmap(two_faces(), title="Fig 12(d)", highlight=["e", "f", "g", "h"])
    >>> fig.axes[0].get_title(), len(fig.axes[0].texts)
    ('Fig 12(d)', 14)
    >>> len(draw_gmap(grid_quads(2, 1), names=False).axes[0].texts)     # a store works too
    0
    """
    G, n = as_graph(obj)
    if n is None:
        n = 2
    geo = geometry or map_geometry(G, n, pos=pos, col=col)
    fig = None
    fontsize = None
    if ax is None:
        if size is None and geo.free:
            width, height, fontsize = _free_size(geo)
        else:
            if size is None:
                size = _placed_size(geo, len(G.nodes))
            width = height = size
        fig = new_figure(width, height)
        ax = fig.add_subplot(1, 1, 1)
    pts = gmap_axes(
        ax,
        G,
        geo,
        names=names,
        loops=loops,
        fill=fill,
        highlight=highlight,
        col=col,
        fontsize=fontsize,
    )
    finish_axes(ax, pts or [(0, 0)], 0.12 * geo.scale)
    if title:
        ax.set_title(title, fontsize=10)
    return fig if fig is not None else ax


def _placed_size(geo: MapGeometry, n: int) -> float:
    """The side (inches) of the picture of a map with positions: large enough that the
    shorter darts (the 5th percentile) are 0.3 inch long, so that names sit
    at their darts; between 4.5 and 13 inches.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> _placed_size(map_geometry(two_faces(), 2), 14)
    4.5
    """
    import math

    lengths = sorted(math.dist(g.start, g.end) for g in geo.darts.values())
    pts = geo.points() or [(0.0, 0.0)]
    extent = max(
        max(p[0] for p in pts) - min(p[0] for p in pts),
        max(p[1] for p in pts) - min(p[1] for p in pts),
    )
    short = lengths[len(lengths) // 20] if lengths else 0.0
    want = 0.3 * extent / short if short > 0 else 0.0
    return round(min(13.0, max(4.5, 0.9 * n**0.5, want)), 2)


def _free_size(geo: MapGeometry) -> tuple[float, float, float]:
    """Figure width, height (inches) and font size for a laid-out map: about 1.5 inch
    per edge (2 for small maps), at most 14 inches a side; the names shrink when the
    figure cannot grow.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> w, h, font = _free_size(map_geometry(two_faces(()), 2))
    >>> 3 <= h < w <= 14, font
    (True, 8.0)
    """
    pts = geo.points() or [(0.0, 0.0)]
    for path in geo.paths.values():
        pts += list(path)
    for face in geo.faces:
        if face.filled:
            pts += list(face.polygon)
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    unit = max(geo.scale, 1e-9)
    inch = 2.0 if len(geo.darts) <= 16 else 1.5  # small maps a little larger
    want_w = inch * (max(xs) - min(xs)) / unit + 1.8
    want_h = inch * (max(ys) - min(ys)) / unit + 2.0
    k = min(1.0, 14.0 / max(want_w, want_h))
    width, height = max(3.0, want_w * k), max(2.6, want_h * k)
    return width, height, max(4.5, round(8.0 * k, 1))


def _darker(c: tuple[float, float, float]) -> tuple[float, float, float]:
    return (0.75 * c[0], 0.75 * c[1], 0.75 * c[2])


def _sub(p, q):
    return (p[0] - q[0], p[1] - q[1])


def _add(p, q):
    return (p[0] + q[0], p[1] + q[1])


def _mul(p, k):
    return (p[0] * k, p[1] * k)


def _unit(p):
    import math

    n = math.hypot(*p)
    return (p[0] / n, p[1] / n) if n else (0.0, 0.0)

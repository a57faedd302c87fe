"""Shared helpers of :mod:`gmaprewrite.draw`: inputs, values, figures (private).

Figures are plain :class:`matplotlib.figure.Figure` objects with an Agg canvas: no
pyplot, no global backend switch, no screen needed.
"""

from __future__ import annotations

import io
import math
from collections.abc import Hashable, Iterable, Mapping
from numbers import Number, Real
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..category.graph import Graph
from ..category.labels import Labels
from ..errors import EmbeddingError, GmapRewriteError
from ..limits import clip

__all__ = [
    "ALPHA_STYLES",
    "DrawError",
    "as_topological",
    "colour_of",
    "fmt_label",
    "fmt_node",
    "new_figure",
    "point_of",
    "save_figure",
]

Node = Hashable


class DrawError(GmapRewriteError, ValueError):
    """Something cannot be drawn (unknown object, unknown picture format)."""


#: The paper's graphical code (Fig 12): α0 black line, α1 red dashed line, α2 blue
#: double line; α3 (3-G-maps) green dash-dotted.  ``double`` draws two parallel lines.
ALPHA_STYLES: dict[int, dict[str, Any]] = {
    0: {"color": "black", "linestyle": "-", "linewidth": 1.1, "double": False},
    1: {"color": "#d62728", "linestyle": (0, (3.5, 2.0)), "linewidth": 1.4, "double": False},
    2: {"color": "#1f4fd8", "linestyle": "-", "linewidth": 1.0, "double": True},
    3: {"color": "#2ca02c", "linestyle": "-.", "linewidth": 1.3, "double": False},
}


def alpha_style(i: int) -> dict[str, Any]:
    """The style of an i-arc (grey dotted beyond dimension 3)."""
    return ALPHA_STYLES.get(
        i, {"color": "grey", "linestyle": ":", "linewidth": 1.2, "double": False}
    )


# -- values -------------------------------------------------------------------------------------
def _num(x: Any) -> float:
    return float(x)


def _kind(label: Any, kind: str) -> Any:
    if label is None:
        return None
    if isinstance(label, Labels):
        return label.get(kind)
    return None


def point_of(label: Any, kind: str = "pos") -> tuple[float, float] | None:
    """The 2D drawing position of a node label's *kind* value (a Point, a pair...).

    A flat label that is itself a point counts; 3D points are projected obliquely
    (x + 0.45 z, y + 0.3 z); anything else gives ``None``.
    """
    value = _kind(label, kind) if isinstance(label, Labels) else label
    coords = getattr(value, "coords", None)
    if coords is None:
        if isinstance(value, tuple) and all(isinstance(c, Real) for c in value):
            coords = value
        else:
            return None
    if not all(isinstance(c, Number) for c in coords):
        return None
    try:
        c = [_num(x) for x in coords]
    except (TypeError, ValueError):
        return None
    except OverflowError:  # an exact coordinate beyond the floats (10**400): no picture
        big = next(x for x in coords if abs(x) > 1e308)
        raise EmbeddingError(
            f"cannot draw the point {clip(str(value), 120)}: the coordinate "
            f"{clip(str(big), 40)} is beyond the floating-point range (about ±1.8e308)"
        ) from None
    if len(c) == 2:
        return (c[0], c[1])
    if len(c) == 3:
        p = (c[0] + 0.45 * c[2], c[1] + 0.3 * c[2])
        if all(map(math.isfinite, c)) and not all(map(math.isfinite, p)):
            raise EmbeddingError(  # finite coordinates whose projection overflows
                f"cannot draw the point {clip(str(value), 120)}: its oblique projection "
                "(x + 0.45 z, y + 0.3 z) is beyond the floating-point range"
            )
        return p
    return None


def colour_of(label: Any, kind: str = "col") -> tuple[float, float, float] | None:
    """The RGB triple of a node label's colour (a Color, or an (r, g, b) in [0, 1]);
    a solver's uninterpreted colour ``color#k`` gets the k-th of :data:`SYMBOLIC_COLOURS`.

    Examples
    --------
    >>> from gmaprewrite.data import YELLOW
    >>> from gmaprewrite.smt.model import Sym
    >>> colour_of(YELLOW), colour_of(Sym("color", 1)) == SYMBOLIC_COLOURS[1], colour_of(3)
    ((1.0, 1.0, 0.0), True, None)
    """
    value = _kind(label, kind) if isinstance(label, Labels) else label
    if value is None:
        return None
    if all(hasattr(value, c) for c in "rgb"):
        try:
            return (_num(value.r), _num(value.g), _num(value.b))
        except (TypeError, ValueError):
            return None
    index = getattr(value, "index", None)
    if "col" in str(getattr(value, "sort", "")) and isinstance(index, int):
        # a solver's uninterpreted colour (``color#k``): the k-th colour of a palette,
        # so that a counterexample shows the colours that make it one
        return SYMBOLIC_COLOURS[index % len(SYMBOLIC_COLOURS)]
    return None


#: Colours given to the solver's uninterpreted colour values ``color#0``, ``color#1``...
SYMBOLIC_COLOURS: tuple[tuple[float, float, float], ...] = (
    (0.95, 0.55, 0.15),
    (0.25, 0.55, 0.85),
    (0.35, 0.7, 0.3),
    (0.8, 0.3, 0.55),
    (0.6, 0.45, 0.8),
    (0.55, 0.55, 0.55),
)


#: the characters of a node (dart) name shown in a picture; a longer name is cut, saying
#: its length (a file may name its darts with 45 000 characters: 9 s of text layout)
NODE_CHARS = 60


def fmt_node(v: Any) -> str:
    """A node id as text (strings bare; cut after :data:`NODE_CHARS` characters).

    Examples
    --------
    >>> fmt_node("a"), fmt_node(("a", 2)), fmt_node("x" * 100)[-25:]
    ('a', '(a, 2)', 'xxxxxxx… (100 characters)')
    """
    if isinstance(v, str):
        return v if len(v) <= NODE_CHARS else clip(v, NODE_CHARS - 20)
    if isinstance(v, tuple):
        return "(" + ", ".join(fmt_node(x) for x in v) + ")"
    return repr(v) if not isinstance(v, int) else str(v)


def fmt_value(x: Any) -> str:
    """A value as text, never shortened (long labels are wrapped or listed by the
    pictures, not cut)."""
    return str(x)


def fmt_label(label: Any) -> str:
    """A label as the paper writes it: ``⊥`` when undefined, ``pos = …; col = …`` for a
    record (undefined kinds are simply absent)."""
    if label is None:
        return "⊥"
    if isinstance(label, Labels):
        return "; ".join(f"{k} = {fmt_value(v)}" for k, v in label.items())
    return fmt_value(label)


# -- graphs ---------------------------------------------------------------------------------------
def is_dim_label(lab: Any) -> bool:
    return isinstance(lab, int) and not isinstance(lab, bool) and 0 <= lab <= 8


def as_topological(G: Graph) -> int | None:
    """The dimension n when *G* looks like an n-topological graph (Def 3): every arc
    labelled by an integer in 0..n, with 0 among the labels and n ≤ 3; else ``None``.

    This is a drawing heuristic (the arcs of Fig 7, labelled 2 and 4, are not α-links);
    pass the dimension explicitly where it matters.  A graph without arcs gives ``None``.
    """
    labels = {lab for _, _, _, lab in G.arc_items()}
    if not labels or not all(is_dim_label(lab) for lab in labels):
        return None
    if 0 not in labels or max(labels) > 3:
        return None
    return max(labels)


def picture_topological(graphs: Iterable[Graph]) -> bool:
    """Whether the graphs of one picture are drawn with α-link arcs: their arc labels,
    all together, look like those of an n-topological graph (so that one picture never
    mixes the two arc styles, e.g. a graph whose arcs are all 1-arcs beside G-maps).

    Examples
    --------
    >>> ones = Graph.undirected("ab", [("a", "b", 1)])
    >>> zeros = Graph.undirected("ab", [("a", "b", 0)])
    >>> as_topological(ones), picture_topological([ones, zeros]), picture_topological([ones])
    (None, True, False)
    """
    labels = {lab for G in graphs for _e, _s, _t, lab in G.arc_items()}
    return bool(labels) and all(is_dim_label(x) for x in labels) and 0 in labels and max(labels) <= 3


def as_graph(obj: Any) -> tuple[Graph, int | None]:
    """``(literal graph, dimension or None)`` of a Graph, a GMapGraph or a GMap store."""
    if isinstance(obj, Graph):
        return obj, as_topological(obj)
    graph = getattr(obj, "graph", None)
    if isinstance(graph, Graph) and hasattr(obj, "dimension"):
        return graph, int(obj.dimension)
    to_graph = getattr(obj, "to_graph", None)
    if callable(to_graph) and hasattr(obj, "n"):
        return to_graph(), int(obj.n)
    raise DrawError(
        f"cannot draw a {type(obj).__name__} as a graph; give a Graph, a GMapGraph or a GMap"
    )


def positions_from_labels(G: Graph, kind: str = "pos") -> dict[Node, tuple[float, float]]:
    """The nodes whose label carries a drawable *kind* value, with its 2D position."""
    out = {}
    for v, lab in G.node_items():
        p = point_of(lab, kind)
        if p is not None:
            out[v] = p
    return out


def bounds(points: Iterable[tuple[float, float]]) -> tuple[float, float, float, float]:
    xs, ys = [], []
    for x, y in points:
        xs.append(x)
        ys.append(y)
    if not xs:
        return (0.0, 1.0, 0.0, 1.0)
    return (min(xs), max(xs), min(ys), max(ys))


def scale_of(points: Mapping[Any, tuple[float, float]]) -> float:
    """A typical distance of a drawing (for sizes of nodes, loops, offsets): the median
    distance from a point to its nearest neighbour (1 for fewer than two points)."""
    pts = list(dict.fromkeys(points.values()))
    if len(pts) < 2:
        return 1.0
    near = []
    for k, p in enumerate(pts):
        near.append(min(math.hypot(p[0] - q[0], p[1] - q[1]) for j, q in enumerate(pts) if j != k))
    near.sort()
    d = near[len(near) // 2]
    if d <= 0:
        x0, x1, y0, y1 = bounds(pts)
        span = max(x1 - x0, y1 - y0)
        return span / math.sqrt(len(pts)) if span > 0 else 1.0
    return d


# -- figures -----------------------------------------------------------------------------------------
class Picture(Figure):
    """A matplotlib Figure that shows itself in Jupyter (``_repr_png_``, ``_repr_svg_``)
    without pyplot: ``draw.figure(x)`` as the last line of a cell displays the picture.

    Examples
    --------
    >>> fig = new_figure(2, 1)
    >>> fig._repr_png_()[1:4], fig._repr_svg_().lstrip()[:5]
    (b'PNG', '<?xml')
    """

    def _repr_png_(self) -> bytes:
        return figure_bytes(self, "png", 100)

    def _repr_svg_(self) -> str:
        return figure_bytes(self, "svg").decode("utf-8")


def new_figure(width: float, height: float) -> Figure:
    """A :class:`Picture` (a Figure) with an Agg canvas (no pyplot, no screen)."""
    fig = Picture(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def finish_axes(ax: Any, points: Iterable[tuple[float, float]], margin: float) -> None:
    x0, x1, y0, y1 = bounds(list(points))
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()


_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def picture_format(path: str | Path) -> str:
    ext = Path(path).suffix.lower()
    if ext not in _FORMATS:
        raise DrawError(
            f"cannot write a picture as {ext or 'a file without extension'!r}: "
            f"use {', '.join(sorted(_FORMATS))}"
        )
    return _FORMATS[ext]


def save_figure(
    fig: Figure, dest: str | Path | Any, fmt: str | None = None, dpi: int = 100
) -> None:
    """Write *fig* to a path (format from the extension) or a binary stream."""
    if fmt is None:
        fmt = picture_format(dest)
    import matplotlib

    from .legible import declutter

    declutter(fig)

    with matplotlib.rc_context({"svg.hashsalt": "gmaprewrite", "svg.fonttype": "path"}):
        metadata = {"Date": None} if fmt in ("svg", "pdf") else {}
        if fmt == "png":
            metadata = {"Software": None}
        if hasattr(dest, "write"):
            fig.savefig(dest, format=fmt, dpi=dpi, metadata=metadata, bbox_inches="tight")
            return
        from .._files import atomic_path

        with atomic_path(dest) as tmp:  # the previous picture survives any failure
            fig.savefig(tmp, format=fmt, dpi=dpi, metadata=metadata, bbox_inches="tight")


def figure_bytes(fig: Figure, fmt: str, dpi: int = 100) -> bytes:
    buf = io.BytesIO()
    save_figure(fig, buf, fmt, dpi)
    return buf.getvalue()

"""Rules drawn as the paper draws them: L, K and R side by side, ``L ← K → R``.

Works for :class:`~gmaprewrite.category.Rule` (labels are values),
:class:`~gmaprewrite.schemes.scheme.RuleScheme` (labels are node-variable terms) and the
attribute-variable schemes of :mod:`gmaprewrite.category.variables` (Fig 10): anything
with graphs ``L``, ``K``, ``R``.  A node keeps one position in the three graphs (the
inclusions are identities on ids), so what is removed, kept and added reads at a glance.

Examples
--------
>>> from gmaprewrite.examples import teaching
>>> fig = draw_rule(teaching.fig8().rule)
>>> [ax.get_title() for ax in fig.axes]
['L', 'K', 'R']
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from typing import Any

from ..category.graph import Graph
from ..limits import clip
from ._common import (
    DrawError,
    finish_axes,
    fmt_label,
    fmt_node,
    new_figure,
    picture_topological,
    scale_of,
)
from .geometry import layout_nodes
from .graph import graph_axes

#: the characters of a rule's name and doc shown above its picture (the rest is cut and
#: its length said: a long doc is read in the rule file, not in the picture)
TITLE_CHARS = 400

__all__ = ["draw_rule", "rule_layout", "rule_sides"]

Point = tuple[float, float]

#: Ideal drawing lengths of α-links in a rule layout: α0 links (edges) longest, α1
#: (corners) and α2 (across an edge) short, so darts of a vertex cluster as in the paper.
ARC_LENGTHS: dict[Any, float] = {0: 1.5, 1: 0.8, 2: 0.8, 3: 1.0}


def rule_sides(rule: Any) -> tuple[Graph, Graph, Graph]:
    """``(L, K, R)`` of a rule or rule scheme.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> [len(G.arcs) for G in rule_sides(fig7().rule)]
    [2, 0, 2]
    >>> rule_sides(42)
    Traceback (most recent call last):
    ...
    gmaprewrite.draw._common.DrawError: cannot draw a int as a rule: it has no graphs L, K, R
    """
    try:
        L, K, R = rule.L, rule.K, rule.R
    except AttributeError:
        raise DrawError(
            f"cannot draw a {type(rule).__name__} as a rule: it has no graphs L, K, R"
        ) from None
    if not all(isinstance(x, Graph) for x in (L, K, R)):
        raise DrawError("a rule's L, K and R must be graphs")
    return L, K, R


def rule_layout(rule: Any, known: Mapping[Hashable, Point] | None = None) -> dict[Hashable, Point]:
    """One position per node id of L ∪ R (shared by L, K and R).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> rule_layout(fig7().rule)           # one position per node, shared by L, K and R
    {'a': (0.0, 0.0), 'b': (1.0, 0.0)}
    """
    L, K, R = rule_sides(rule)
    nodes = list(dict.fromkeys([*L.nodes, *R.nodes, *K.nodes]))
    edges = [
        (s, t, ARC_LENGTHS.get(lab, 1.0))
        for G in (L, R)
        for _e, s, t, lab in G.arc_items()
        if s != t
    ]
    return layout_nodes(nodes, edges, known)


def draw_rule(
    rule: Any,
    *,
    positions: Mapping[Hashable, Point] | None = None,
    names: bool = True,
    labels: bool = True,
    title: str | None = None,
    size: float | None = None,
) -> Any:
    """The Figure of a rule: three panels L, K, R with the inclusions ``L ← K → R``.

    Parameters
    ----------
    positions
        Positions for some node ids (the others are laid out).
    title
        Default: the rule's name and, for schemes, its documentation sentence.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> fig = draw_rule(load_library()["fold_edge"])
    >>> [ax.get_title() for ax in fig.axes], fig.texts[0].get_text(), fig.texts[1].get_text()
    (['L', 'K', 'R'], '←', '→')
    """
    L, K, R = rule_sides(rule)
    pos = rule_layout(rule, positions)
    n_nodes = len(pos)
    if size is None:
        size = max(3.6, 0.95 * n_nodes**0.5)
    listed = labels and _long_labels((L, K, R))
    legends = [_legend(G) for G in (L, K, R)] if listed else []
    lines = max((len(x.splitlines()) for x in legends), default=0)
    if title is None:
        name = getattr(rule, "name", None) or ""
        doc = getattr(rule, "doc", "") or ""
        # a 90 000-character doc took 15 s to lay out: the title says how long it was
        title = clip(name + (f" — {doc}" if doc else ""), TITLE_CHARS)
    title_text = _wrap(title, int(3 * size * 14)) if title else ""
    title_lines = len(title_text.splitlines())
    top_in = 0.45 + 0.2 * title_lines
    bottom_in = 0.1 + (0.125 * lines + 0.15 if lines else 0.0)
    xs = [p[0] for p in pos.values()] or [0.0]
    ys = [p[1] for p in pos.values()] or [0.0]
    spread = scale_of(pos) if len(pos) > 1 else 1.0
    flat = (max(ys) - min(ys) + 1.6 * spread) / (max(xs) - min(xs) + 1.2 * spread)
    panel_h = size * min(0.95, max(0.4, flat))  # flat rules: flat panels
    height = panel_h + top_in + bottom_in
    fig = new_figure(3 * size, height)
    axes = [fig.add_subplot(1, 3, k + 1) for k in range(3)]
    everything = {v: pos[v] for v in pos}
    scale = scale_of(everything) if len(everything) > 1 else 1.0
    r = 0.2 * scale
    all_pts: list[Point] = []
    topo = picture_topological((L, K, R))
    for ax, G, name in zip(axes, (L, K, R), "LKR"):
        pts = graph_axes(
            ax,
            G,
            pos,
            names=names,
            labels=labels and not listed,
            arc_labels=not topo,
            radius=r,
            topological=topo,
        )
        all_pts += pts
        ax.set_title(name, fontsize=11)
    for ax in axes:
        finish_axes(ax, all_pts or [(0.0, 0.0)], 0.3 * scale)
    fig.subplots_adjust(
        left=0.02, right=0.98, wspace=0.25, top=1 - top_in / height, bottom=bottom_in / height
    )
    mid = 1 - (top_in + 0.5 * panel_h) / height
    for x, arrow in ((0.345, "←"), (0.655, "→")):
        fig.text(x, mid, arrow, fontsize=22, ha="center", va="center", color="#444444")
    for ax, text in zip(axes, legends):
        ax.text(
            0.0,
            -0.1 / panel_h,
            text,
            transform=ax.transAxes,
            ha="left",
            va="top",
            fontsize=7,
            family="monospace",
            color="#1a1a1a",
            linespacing=1.25,
        )
    if title_text:
        fig.suptitle(title_text, fontsize=10, y=1 - 0.12 / height, va="top")
    return fig


#: Labels longer than this are listed under their graph instead of under their node.
LONG_LABEL = 12


def _long_labels(graphs: tuple[Graph, ...]) -> bool:
    return any(len(fmt_label(lab)) > LONG_LABEL for G in graphs for _v, lab in G.node_items())


def _legend(G: Graph, width: int = 46) -> str:
    """The node labels of *G* as lines ``a, b: label`` (one per distinct label, wrapped)."""
    import textwrap

    groups: dict[str, list[str]] = {}
    for v, lab in G.node_items():
        groups.setdefault(fmt_label(lab), []).append(fmt_node(v))
    out = []
    for text, nodes in groups.items():
        head = ", ".join(nodes) + ": "
        out += textwrap.wrap(
            head + text, width, subsequent_indent="    ", break_on_hyphens=False
        ) or [head]
    return "\n".join(out) or "(no nodes)"


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text

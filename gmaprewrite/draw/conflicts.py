"""Pictures of rule interactions: a critical pair (its witness, both matches, both
orders) and the conflict matrix of a rule set (:mod:`gmaprewrite.checks.critical_pairs`).

Examples
--------
>>> from gmaprewrite.checks.critical_pairs import critical_pairs, conflict_matrix
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> cp = critical_pairs(lib["translate_vertex"], lib["fold_edge"], 3)[0]
>>> fig = draw_critical_pair(cp)
>>> [ax.get_title() for ax in fig.axes]
['translate_vertex at {a↦i}', 'fold_edge at {i↦i}', 'translate_vertex, then fold_edge', 'fold_edge, then translate_vertex']
>>> cm = conflict_matrix(lib, 2, names=["translate_vertex", "red_face"])
>>> len(draw_conflict_matrix(cm).axes[0].texts)          # one per cell
4
"""

from __future__ import annotations

from typing import Any

from ._common import new_figure
from .gmap import draw_gmap

__all__ = ["draw_conflict_matrix", "draw_critical_pair", "draw_pair", "save_picture"]

_COLOURS = {
    "independent": (0.80, 0.93, 0.80),
    "commute": (1.00, 0.93, 0.70),
    "conflict": (0.98, 0.75, 0.72),
    "undecided": (0.85, 0.85, 0.85),
}


def draw_critical_pair(cp: Any) -> Any:
    """Four panels: the witness with the first match highlighted, with the second, and
    the results of both orders (or why an order is impossible).

    Examples
    --------
    >>> from gmaprewrite.checks.critical_pairs import critical_pairs
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib = load_library()
    >>> cp = critical_pairs(lib["fold_edge"], lib["fold_edge"], 2)[0]      # one edge split twice
    >>> draw_critical_pair(cp).axes[0].get_title()            # the hooks of the match
    'fold_edge at {i↦i}'
    """
    why = "; ".join(dict.fromkeys(str(v.clause) for v in cp.violations))
    return draw_pair(
        cp.first,
        cp.second,
        replay=cp.replay,
        title=f"{cp.first.name} × {cp.second.name}: {cp.kind}, {cp.outcome} ({why})",
    )


def draw_pair(first: Any, second: Any, *, replay: Any = None, title: str | None = None) -> Any:
    """Two scheme applications on one map (:class:`~gmaprewrite.schemes.independence.SchemeStep`)
    and both orders: four panels, the two matches highlighted, then each order's result
    (or why it is impossible).

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.gmap import GMapGraph
    >>> from gmaprewrite.schemes.independence import scheme_step
    >>> from gmaprewrite.schemes.library import load_library
    >>> lib, G = load_library(), GMapGraph(two_faces(), 2, (POS, COL))
    >>> t = scheme_step(lib["translate_vertex"], G, {"a": "e"}, {"v": Vector(1, 0)})
    >>> r = scheme_step(lib["red_face"], G, {"a": "a"})
    >>> draw_pair(t, r).axes[2].get_title()
    'translate_vertex, then red_face'
    """
    from ..schemes.independence import independence_violations
    from ..schemes.independence import replay as replay_of

    fig = new_figure(16, 4.6)
    axes = [fig.add_subplot(1, 4, k + 1) for k in range(4)]
    a, b = first, second
    rp = replay if replay is not None else replay_of(a, b)

    def at(st: Any) -> str:  # the hooks determine the match (G-map regularity)
        hooks = [h for h in st.scheme.hooks if h in st.node_map] or list(st.node_map)
        return "{" + ", ".join(f"{x}↦{st.node_map[x]}" for x in hooks) + "}"

    draw_gmap(a.G, axes[0], title=f"{a.name} at {at(a)}", highlight=a.node_map.values())
    draw_gmap(b.G, axes[1], title=f"{b.name} at {at(b)}", highlight=b.node_map.values())
    fails = list(rp.failures)
    for ax, H, sub in (
        (axes[2], rp.H12, f"{a.name}, then {b.name}"),
        (axes[3], rp.H21, f"{b.name}, then {a.name}"),
    ):
        if H is not None:
            draw_gmap(H, ax, title=sub, names=False)
        else:
            ax.set_title(sub)
            ax.axis("off")
            msg = fails.pop(0) if fails else "impossible"
            ax.text(0.5, 0.5, _wrap(msg, 34), ha="center", va="center", fontsize=9)
    if title is None:
        verdict = "independent" if not independence_violations(a, b) else "not independent"
        title = f"{a.name} × {b.name}: {verdict}, {rp.outcome}"
    fig.suptitle(title, fontsize=12, y=0.99)
    return fig


def save_picture(fig: Any, path: Any) -> Any:
    """Write a figure of this module to *path* (``.svg``, ``.png``, ``.pdf``; folders
    created); return the path.

    Examples
    --------
    >>> import os, tempfile
    >>> from gmaprewrite.checks.critical_pairs import conflict_matrix
    >>> from gmaprewrite.schemes.library import load_library
    >>> cm = conflict_matrix(load_library(), 1, names=["red_face"])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     save_picture(draw_conflict_matrix(cm), os.path.join(tmp, "m", "m.png")).name
    'm.png'
    """
    from pathlib import Path

    from . import _common

    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    _common.save_figure(fig, p)
    return p


def _wrap(text: str, width: int) -> str:
    words, lines, cur = text.split(), [], ""
    for w in words:
        if len(cur) + len(w) + 1 > width and cur:
            lines.append(cur)
            cur = w
        else:
            cur = f"{cur} {w}".strip()
    if cur:
        lines.append(cur)
    return "\n".join(lines[:12])


def draw_conflict_matrix(cm: Any) -> Any:
    """The conflict matrix as a coloured grid: green independent at the bound, yellow
    only strictly confluent critical pairs (``commute``), red a real conflict
    (``disable`` or ``diverge``), grey a pair stopped at its time-out with no real
    conflict found (undecided); each cell shows :meth:`ConflictMatrix.cell`.

    Examples
    --------
    >>> from gmaprewrite.checks.critical_pairs import conflict_matrix
    >>> from gmaprewrite.schemes.library import load_library
    >>> cm = conflict_matrix(load_library(), 2, names=["red_face", "propagate_color"])
    >>> sorted(t.get_text() for t in draw_conflict_matrix(cm).axes[0].texts)
    ['1V2C', '1V2C', '1V2C', '2C']
    """
    names = list(cm.names)
    k = len(names)
    fig = new_figure(2.2 + 0.9 * k, 1.2 + 0.6 * k)
    ax = fig.add_subplot(1, 1, 1)
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            cps = cm.entry(a, b)
            outcomes = {cp.outcome for cp in cps}
            kind = (
                "conflict"
                if outcomes - {"commute"}
                else "undecided"  # stopped at a time-out: never shown independent
                if not cm.decided(a, b)
                else "commute"
                if cps
                else "independent"
            )
            ax.add_patch(_rect((j, k - 1 - i), _COLOURS[kind]))
            ax.text(j + 0.5, k - 0.5 - i, cm.cell(a, b), ha="center", va="center", fontsize=9)
    ax.set_xlim(0, k)
    ax.set_ylim(0, k)
    ax.set_xticks([j + 0.5 for j in range(k)])
    ax.set_xticklabels(names, rotation=45, ha="right", fontsize=9)
    ax.set_yticks([k - 0.5 - i for i in range(k)])
    ax.set_yticklabels(names, fontsize=9)
    ax.set_aspect("equal")
    bound = f"maps of ≤ {cm.max_darts} darts" if cm.max_darts else "default bounds"
    ax.set_title(f"critical pairs ({bound}): D disable, V diverge, C commute", fontsize=10)
    fig.tight_layout()
    return fig


def _rect(xy: tuple[float, float], colour: tuple[float, float, float]) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle(xy, 1, 1, facecolor=colour, edgecolor="white", linewidth=2)

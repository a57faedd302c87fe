"""Legible pictures: no two texts overlap, none leaves the page, none is cut short.

Every picture of :mod:`gmaprewrite.draw` goes through :func:`declutter` before it is
shown or written: texts are plain text (``$`` is a dollar, never matplotlib math), and
the movable ones — node labels, arc labels, dart names, multiplicities — that overlap
an earlier text are moved to the nearest free place around their first position (with
a thin leader line when they end up far from it).  Titles, arrows and the names inside
nodes stay where they are.  :func:`text_violations` is the checker the tests run on
every picture of the tour and the docs: it measures the rendered text boxes with the
renderer (``get_window_extent``).

Examples
--------
>>> from gmaprewrite.draw._common import new_figure
>>> fig = new_figure(2, 1)
>>> ax = fig.add_subplot()
>>> a = ax.text(0.5, 0.5, "by $v and $w"); b = ax.text(0.5, 0.5, "by $v and $w")
>>> [v.condition for v in text_violations(fig)]
['text overlap']
>>> movable(b)
>>> declutter(fig)
>>> text_violations(fig), a.get_parse_math()
([], False)
"""

from __future__ import annotations

import math
import textwrap
from typing import Any

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.text import Text

from ..errors import Violation

__all__ = ["all_texts", "declutter", "movable", "text_violations"]

#: Pixels two text boxes must keep between them (at 100 dpi).
GAP = 4.0
_MOVABLE = "_gmaprewrite_movable"


def movable(text: Text) -> None:
    """Mark *text* as one :func:`declutter` may move (a label, not a title or a name
    inside a node)."""
    setattr(text, _MOVABLE, True)


def all_texts(fig: Any) -> list[Text]:
    """The visible, non-empty texts of *fig*: figure texts, titles, axes texts."""
    out: list[Text] = []
    sup = getattr(fig, "_suptitle", None)
    if sup is not None:
        out.append(sup)
    out += list(fig.texts)
    for ax in fig.axes:
        out += [ax.title, ax._left_title, ax._right_title]
        out += list(ax.texts)
    seen: set[int] = set()
    keep = []
    for t in out:
        if id(t) in seen or not t.get_visible() or not t.get_text().strip():
            continue
        seen.add(id(t))
        keep.append(t)
    return keep


def _box(t: Text, renderer: Any) -> np.ndarray:
    bb = t.get_window_extent(renderer)
    return np.array([bb.x0, bb.y0, bb.x1, bb.y1])


def _hits(box: np.ndarray, boxes: np.ndarray, gap: float = GAP) -> np.ndarray:
    if not len(boxes):
        return np.zeros(0, dtype=bool)
    return (
        (box[0] < boxes[:, 2] + gap)
        & (boxes[:, 0] < box[2] + gap)
        & (box[1] < boxes[:, 3] + gap)
        & (boxes[:, 1] < box[3] + gap)
    )


#: Directions tried around a label, preferred first (below, above, right, left...).
_DIRECTIONS = [
    (math.cos(math.radians(a)), math.sin(math.radians(a)))
    for a in (270, 90, 0, 180, 315, 225, 45, 135, 292.5, 247.5, 67.5, 112.5, 337.5, 202.5, 22.5, 157.5)
]


def _inside(box: np.ndarray, width: float, height: float) -> bool:
    return box[0] >= 0 and box[1] >= 0 and box[2] <= width and box[3] <= height


def declutter(fig: Any) -> None:
    """Make every text plain and move the movable texts off the others (in place)."""
    texts = all_texts(fig)
    for t in texts:
        t.set_parse_math(False)
    if not texts:
        return
    fig.draw_without_rendering()  # the final axes boxes (equal aspect is applied at draw)
    renderer = fig.canvas.get_renderer()
    width, height = fig.bbox.width, fig.bbox.height
    fixed = [t for t in texts if not getattr(t, _MOVABLE, False)]
    moving = [t for t in texts if getattr(t, _MOVABLE, False)]
    for t in fixed:  # a title wider than the picture is wrapped to fit
        box = _box(t, renderer)
        if (box[0] < 0 or box[2] > width) and " " in t.get_text():
            text = " ".join(t.get_text().split())
            chars = max(12, int(len(text) * 0.92 * width / max(box[2] - box[0], 1.0)))
            t.set_text(textwrap.fill(text, chars))
        for _ in range(6):  # still out (a small picture): a smaller font
            if _inside(_box(t, renderer), width, height) or t.get_fontsize() <= 5:
                break
            t.set_fontsize(0.88 * t.get_fontsize())
    boxes = [_box(t, renderer) for t in fixed]
    placed = np.array(boxes) if boxes else np.zeros((0, 4))
    for t in moving:
        box = _box(t, renderer)
        if not _hits(box, placed).any() and _inside(box, width, height):
            placed = np.vstack([placed, box])
            continue
        shift = _free_shift(box, placed, width, height)
        if shift is None:  # crowded: a smaller font, then anywhere free
            t.set_fontsize(max(4.0, 0.8 * t.get_fontsize()))
            box = _box(t, renderer)
            shift = _free_shift(box, placed, width, height, rings=40) or (0.0, 0.0)
        _move(t, shift, box)
        placed = np.vstack([placed, box + np.array([shift[0], shift[1], shift[0], shift[1]])])


def _free_shift(
    box: np.ndarray, placed: np.ndarray, width: float, height: float, rings: int = 14
) -> tuple[float, float] | None:
    h = box[3] - box[1]
    step = max(2.0, 0.45 * h)
    for ring in range(1, rings + 1):
        r = ring * step
        for cx, cy in _DIRECTIONS:
            dx, dy = r * cx * 1.6, r * cy
            cand = box + np.array([dx, dy, dx, dy])
            if _inside(cand, width, height) and not _hits(cand, placed).any():
                return (dx, dy)
    return None


def _move(t: Text, shift: tuple[float, float], box: np.ndarray) -> None:
    if shift == (0.0, 0.0):
        return
    tr = t.get_transform()
    x, y = t.get_unitless_position()
    X, Y = tr.transform((x, y))
    nx, ny = tr.inverted().transform((X + shift[0], Y + shift[1]))
    t.set_position((nx, ny))
    if math.hypot(*shift) > 1.6 * (box[3] - box[1]):  # far: a leader line to the old place
        cx, cy = (box[0] + box[2]) / 2 + shift[0], (box[1] + box[3]) / 2 + shift[1]
        end = tr.inverted().transform((cx, cy))
        line = Line2D(
            [x, end[0]], [y, end[1]], transform=tr, color="#999999", linewidth=0.5, zorder=3.8
        )
        ax = t.axes
        if ax is not None:
            ax.add_line(line)
        else:
            t.figure.add_artist(line)


def text_violations(fig: Any) -> list[Violation]:
    """Why the texts of *fig* are not legible: two text boxes overlapping, a text
    leaving the page, a text cut short with ``…`` (empty when every text reads).

    Examples
    --------
    >>> from gmaprewrite.draw._common import new_figure
    >>> fig = new_figure(2, 1)
    >>> _ = fig.text(0.9, 0.5, "a long sentence running off the page")
    >>> [v.condition for v in text_violations(fig)]
    ['text outside']
    """
    texts = all_texts(fig)
    if not texts:
        return []
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()
    width, height = fig.bbox.width, fig.bbox.height
    boxes = np.array([_box(t, renderer) for t in texts])
    out: list[Violation] = []
    for i, t in enumerate(texts):
        s = t.get_text()
        if s.rstrip().endswith("…"):
            out.append(Violation("text truncated", f"the text {s!r} is cut short", (s,)))
        if not _inside(boxes[i], width + 0.5, height + 0.5):
            out.append(Violation("text outside", f"the text {s!r} leaves the picture", (s,)))
        hits = np.nonzero(_hits(boxes[i], boxes[i + 1 :], gap=0.0))[0]
        for j in hits:
            o = texts[i + 1 + int(j)].get_text()
            out.append(
                Violation("text overlap", f"the texts {s!r} and {o!r} overlap", (s, o))
            )
    return out

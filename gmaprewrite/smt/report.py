"""The picture of a campaign's results: verdicts × bound and time × bound, per rule.

:func:`plot_campaign` takes the rows of a campaign (:func:`~gmaprewrite.smt.campaign.run_campaign`
or a results store's :meth:`~gmaprewrite.smt.store.ResultStore.rows`) and draws two grids
side by side, one line per rule and check, one column per bound: on the left the verdict
(``P`` proved, ``C`` counterexample, ``?`` unknown, ``E`` error, ``L`` lost), on the
right the seconds the job took, shaded on a log scale.  ``python -m
gmaprewrite.smt.campaign --store S --report-only --plot campaign.png`` draws it from a
store.

Examples
--------
>>> from gmaprewrite.smt.campaign import Row
>>> rows = [Row("lib:red_face", "topology", n, "proved", 0.01 * n) for n in (8, 12)]
>>> rows.append(Row("neg:15a", "topology", 8, "counterexample", 0.2))
>>> fig = plot_campaign(rows)
>>> [ax.get_title() for ax in fig.axes[:2]]
['verdict × bound', 'seconds × bound']
>>> grid(rows)[0]
(['red_face topology', '15a topology'], [8, 12])
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["VERDICT_LETTERS", "grid", "plot_campaign"]

#: the letter and colour of each verdict in the picture
VERDICT_LETTERS = {
    "proved": ("P", "#4caf50"),
    "counterexample": ("C", "#e53935"),
    "unknown": ("?", "#fdd835"),
    "error": ("E", "#8e24aa"),
    "lost": ("L", "#9e9e9e"),
}


def _label(row: Any) -> str:
    return f"{row.rule.split(':', 1)[-1]} {row.check}"


def grid(rows: Iterable[Any]) -> tuple[tuple[list[str], list[int]], dict[tuple[str, int], Any]]:
    """``((line labels in first-seen order, sorted bounds), {(label, bound): row})``; a
    later row of the same job replaces an earlier one."""
    labels: list[str] = []
    bounds: set[int] = set()
    cells: dict[tuple[str, int], Any] = {}
    for r in rows:
        lab = _label(r)
        if lab not in labels:
            labels.append(lab)
        bounds.add(int(r.bound))
        cells[lab, int(r.bound)] = r
    return (labels, sorted(bounds)), cells


def plot_campaign(rows: Sequence[Any] | Iterable[Any], path: str | Path | None = None) -> Any:
    """The figure of a campaign's rows (module docstring), written to *path* (PNG, SVG,
    PDF: by the extension) when given; returns the matplotlib figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    (labels, bounds), cells = grid(rows)
    h = max(2.5, 0.28 * len(labels) + 1.4)
    w = 3.2 + 0.55 * len(bounds)
    fig, (av, at) = plt.subplots(1, 2, figsize=(2 * w, h), sharey=True)
    secs = [r.seconds for r in cells.values() if r.seconds > 0]
    lo, hi = (min(secs), max(secs)) if secs else (0.001, 1.0)
    norm = LogNorm(vmin=max(lo, 1e-3), vmax=max(hi, lo * 10, 1e-2))
    cmap = plt.get_cmap("Blues")
    for (lab, bound), r in cells.items():
        y, x = labels.index(lab), bounds.index(bound)
        letter, colour = VERDICT_LETTERS.get(r.verdict, ("·", "#ffffff"))
        av.add_patch(plt.Rectangle((x - 0.5, y - 0.5), 1, 1, color=colour))
        av.text(x, y, letter, ha="center", va="center", fontsize=7)
        shade = norm(max(r.seconds, norm.vmin))
        at.add_patch(plt.Rectangle((x - 0.5, y - 0.5), 1, 1, color=cmap(0.15 + 0.7 * shade)))
        text = f"{r.seconds:.2g}" if r.seconds < 100 else f"{r.seconds:.0f}"
        at.text(x, y, text, ha="center", va="center", fontsize=6)
    for ax, title in ((av, "verdict × bound"), (at, "seconds × bound")):
        ax.set_xlim(-0.5, len(bounds) - 0.5)
        ax.set_ylim(len(labels) - 0.5, -0.5)
        ax.set_xticks(range(len(bounds)))
        ax.set_xticklabels([str(b) for b in bounds], fontsize=7)
        ax.set_xlabel("bound N (darts)", fontsize=8)
        ax.set_title(title, fontsize=9)
    av.set_yticks(range(len(labels)))
    av.set_yticklabels(labels, fontsize=7)
    key = ", ".join(f"{letter} {v}" for v, (letter, _c) in VERDICT_LETTERS.items())
    fig.text(0.01, 0.005, key, fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    if path is not None:
        fig.savefig(
            path, dpi=110, metadata={"Software": None} if str(path).endswith(".png") else None
        )
    return fig

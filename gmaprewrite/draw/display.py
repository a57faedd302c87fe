"""One entry point for every drawable object, and the notebook hooks.

:func:`figure` picks the picture for an object: a derivation (or a scheme application)
→ the two DPO squares; a rule or rule scheme → L, K, R; a quotient → G and G/π; a
G-map (GMapGraph, GMap store, or a literal graph that is one) → darts the paper's way;
any other graph → nodes and labels.  :func:`to_svg`, :func:`to_png` and :func:`save`
render it; :func:`repr_svg` / :func:`repr_png` are what ``_repr_svg_`` /
``_repr_png_`` methods return, so objects display themselves in Jupyter.

Examples
--------
>>> from gmaprewrite.examples.objects import two_faces
>>> svg = to_svg(two_faces())
>>> svg.lstrip().startswith("<?xml") and "<svg" in svg
True
>>> to_png(two_faces())[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
True
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..category.graph import Graph
from ._common import DrawError, as_topological, figure_bytes, picture_format, save_figure

__all__ = ["figure", "picture", "repr_png", "repr_svg", "save", "to_png", "to_svg"]


def _is_gmap_like(G: Graph) -> bool:
    """Every node the source of exactly one arc of each label 0..n (Def 4 (b))."""
    n = as_topological(G)
    if n is None or not len(G.nodes):
        return False
    count: dict[Any, list[int]] = {v: [0] * (n + 1) for v in G.nodes}
    for _e, s, _t, lab in G.arc_items():
        count[s][lab] += 1
    return all(c == [1] * (n + 1) for c in count.values())


def figure(obj: Any, *, width: float | None = None, **options: Any) -> Any:
    """The matplotlib Figure of *obj* (keyword options go to the drawing function);
    *width* (inches) scales the whole picture to that width, texts keeping their size
    (so a larger width reads more easily, a smaller one packs the labels tighter).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import POS, two_faces
    >>> from gmaprewrite.examples.teaching import fig7
    >>> from gmaprewrite.gmap.quotient import quotient
    >>> [ax.get_title() for ax in figure(fig7().rule).axes]
    ['L', 'K', 'R']
    >>> [ax.get_title() for ax in figure(quotient(two_faces(), POS)).axes]
    ['G', 'G/pos']
    >>> float(figure(fig7().rule, width=12).get_size_inches()[0])
    12.0
    >>> figure(42)
    Traceback (most recent call last):
    ...
    gmaprewrite.draw._common.DrawError: no picture for a int: draw graphs, G-maps, rules, rule schemes, derivations, scheme applications, quotients, morphisms, spans, squares, pushouts, pullbacks, pushout complements and their failures
    """
    from .legible import declutter

    fig = _figure(obj, **options)
    if width is not None:
        resize(fig, width)
    declutter(fig)
    return fig


def resize(fig: Any, width: float) -> None:
    """Scale *fig* to *width* inches, keeping its proportions.

    Examples
    --------
    >>> from gmaprewrite.draw._common import new_figure
    >>> fig = new_figure(4, 2); resize(fig, 8); fig.get_size_inches().tolist()
    [8.0, 4.0]
    """
    if width <= 0:
        raise DrawError(f"a picture needs a positive width, not {width}")
    w, h = fig.get_size_inches()
    fig.set_size_inches(width, h * width / w)


def _figure(obj: Any, **options: Any) -> Any:
    from ..gmap.quotient import Quotient
    from .constructions import draw_construction, is_construction
    from .derivation import draw_derivation
    from .gmap import draw_gmap
    from .graph import draw_graph
    from .quotient import draw_quotient
    from .rule import draw_rule

    if is_construction(obj):
        return draw_construction(obj, **options)
    if hasattr(obj, "comatch") or (hasattr(obj, "derivation") and hasattr(obj, "instantiation")):
        return draw_derivation(obj, **options)
    if isinstance(obj, Quotient):
        return draw_quotient(obj, **options)
    if all(isinstance(getattr(obj, a, None), Graph) for a in ("L", "K", "R")):
        return draw_rule(obj, **options)
    if isinstance(obj, Graph):
        if _is_gmap_like(obj):
            return draw_gmap(obj, **options)
        return draw_graph(obj, **options)
    if isinstance(getattr(obj, "graph", None), Graph) and hasattr(obj, "dimension"):
        return draw_gmap(obj, **options)
    if callable(getattr(obj, "to_graph", None)) and hasattr(obj, "n"):
        return draw_gmap(obj, **options)
    raise DrawError(
        f"no picture for a {type(obj).__name__}: draw graphs, G-maps, rules, rule schemes, "
        "derivations, scheme applications, quotients, morphisms, spans, squares, pushouts, "
        "pullbacks, pushout complements and their failures"
    )


def to_svg(obj: Any, **options: Any) -> str:
    """The SVG text of :func:`figure` (fonts as paths: self-contained).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> svg = to_svg(fig7().G)
    >>> svg.lstrip().startswith("<?xml"), "<svg" in svg
    (True, True)
    """
    return figure_bytes(figure(obj, **options), "svg").decode("utf-8")


def to_png(obj: Any, *, dpi: int = 100, **options: Any) -> bytes:
    """The PNG bytes of :func:`figure`.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> to_png(fig7().G, dpi=50)[1:4]
    b'PNG'
    """
    return figure_bytes(figure(obj, **options), "png", dpi)


def save(obj: Any, path: str | Path, *, dpi: int = 100, **options: Any) -> Path:
    """Write the picture of *obj* to *path* (``.svg``, ``.png`` or ``.pdf``; missing
    folders are created); return the path.

    Examples
    --------
    >>> import os, tempfile
    >>> from gmaprewrite.examples.teaching import fig7
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = save(fig7().G, os.path.join(tmp, "pictures", "fig7.png"), dpi=50)
    ...     p.name, p.read_bytes()[1:4]
    ('fig7.png', b'PNG')
    >>> save(fig7().G, "fig7.bmp")
    Traceback (most recent call last):
    ...
    gmaprewrite.draw._common.DrawError: cannot write a picture as '.bmp': use .pdf, .png, .svg
    """
    fmt = picture_format(path)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    save_figure(figure(obj, **options), p, fmt, dpi)
    return p


def repr_svg(obj: Any) -> str | None:
    """What ``obj._repr_svg_()`` returns: the SVG, or ``None`` when it cannot be drawn
    (Jupyter then falls back to the text repr).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> repr_svg(fig7().G)[:5] in ("<?xml", "<svg "), repr_svg(42) is None
    (True, True)
    """
    try:
        return to_svg(obj)
    except Exception:
        return None


def repr_png(obj: Any) -> bytes | None:
    """What ``obj._repr_png_()`` returns: the PNG bytes, or ``None``.

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> repr_png(fig7().G)[1:4], repr_png(42) is None      # what Graph._repr_png_ returns
    (b'PNG', True)
    """
    try:
        return to_png(obj)
    except Exception:
        return None


def picture(
    obj: Any,
    path: str | Path | None = None,
    *,
    on: Any = None,
    at: Any = None,
    **options: Any,
) -> Any:
    """What ``gmaprewrite.draw(obj, path)`` does (the front door's ``draw``): the picture
    of a G-map, of an application (its result), of a rule scheme (L ← K → R), or of an
    orbit rule unfolded at the hook dart(s) *at* of the map *on*; saved to *path*
    (``.svg .png .pdf``, atomically) and the path returned, or the Figure.

    Examples
    --------
    >>> import os, tempfile
    >>> import gmaprewrite as gr
    >>> M = gr.example("two_faces")
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     gr.draw(M, os.path.join(tmp, "m.svg")).read_text()[:5]
    '<?xml'
    >>> tri = gr.load_rules("modeller2d")["triangulate"]
    >>> [ax.get_title() for ax in gr.draw(tri, on=M, at="a").axes]
    ['L', 'K', 'R']
    >>> gr.draw(tri)
    Traceback (most recent call last):
    ...
    gmaprewrite.draw._common.DrawError: 'triangulate' is an orbit rule: its nodes stand for whole orbits, so it is drawn unfolded at a match: pass on=MAP and at=DART
    """
    if type(obj).__name__ == "Application" and hasattr(obj, "result"):
        obj = obj.result
    if type(obj).__name__ == "OrbitRule":
        if on is None or at is None:
            raise DrawError(
                f"{obj.name!r} is an orbit rule: its nodes stand for whole orbits, so it is "
                "drawn unfolded at a match: pass on=MAP and at=DART"
            )
        from ..gmap import GMapGraph
        from ..orbitrules import unfold

        def name(d: Any) -> Any:
            return on.name(int(d)) if isinstance(d, int) and not isinstance(d, bool) else d

        if isinstance(at, dict):
            hooks: Any = {h: name(d) for h, d in at.items()}
        elif isinstance(at, (list, tuple)):
            hooks = [name(d) for d in at]
        else:
            hooks = name(at)
        G = GMapGraph(on.to_graph(), on.n, on.embeddings)
        obj = unfold(obj, G, hooks).scheme
    elif on is not None or at is not None:
        raise DrawError("on= and at= only go with an orbit rule")
    if path is None:
        return figure(obj, **options)
    return save(obj, path, **options)

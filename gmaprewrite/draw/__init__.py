"""Pictures of graphs, G-maps, rules, derivations and quotients (matplotlib, Agg only).

Drawn as the paper draws them (§4.1, Figs 12–13): each dart a short segment inside
its face near its vertex, α0 links black, α1 red dashed, α2 blue double lines, faces
filled with their colour; rules as L, K, R side by side; derivations as the two DPO
squares L ← K → R over G ← D → H; quotients beside their G-map.  Generic partially
labelled graphs are drawn with their labels, ⊥ written as such.

No screen is needed: figures are :class:`matplotlib.figure.Figure` objects with an Agg
canvas; nothing here imports pyplot or changes matplotlib's backend.  The names below
are loaded on first use: ``import gmaprewrite.draw`` (and ``hasattr(gr, "draw")``,
``dir(gr)``, ``help(gr)``) imports neither matplotlib nor sympy; the first picture does.

=========================== ===========================================================
function                    picture
=========================== ===========================================================
:func:`draw_gmap`           a G-map (GMapGraph, GMap store or literal graph)
:func:`draw_graph`          any partially labelled graph
:func:`draw_rule`           a rule or rule scheme: L ← K → R
:func:`draw_derivation`     a direct derivation: the two DPO squares
:func:`draw_quotient`       G and its quotient G/π
:func:`draw_construction`   a morphism, span, cospan, square, pushout, pullback, pushout
                            complement, universal property (:func:`universal`) or failure
                            (:func:`complement`, :func:`try_pushout`)
:func:`text_violations`     why a picture is not legible (overlapping or cut texts)
:func:`figure`              whichever of the above fits the object
:func:`save`                write ``.svg`` / ``.png`` / ``.pdf``
:func:`to_svg`, :func:`to_png`  the picture as text / bytes
:func:`repr_svg`, :func:`repr_png`  for ``_repr_svg_`` / ``_repr_png_`` (Jupyter)
=========================== ===========================================================

Examples
--------
>>> import tempfile, os
>>> from gmaprewrite import draw
>>> from gmaprewrite.examples.objects import two_faces
>>> with tempfile.TemporaryDirectory() as tmp:
...     p = draw.save(two_faces(), os.path.join(tmp, "two_faces.svg"))
...     p.read_text()[:5]
'<?xml'
"""

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the names below are loaded on first use (__getattr__)
    from ._common import ALPHA_STYLES, DrawError
    from .constructions import (
        ComplementFailure,
        Cospan,
        Mediation,
        PushoutFailure,
        Span,
        complement,
        draw_construction,
        try_pushout,
        universal,
    )
    from .derivation import draw_derivation
    from .display import figure, picture, repr_png, repr_svg, save, to_png, to_svg
    from .geometry import DartGeometry, FaceGeometry, MapGeometry, map_geometry
    from .gmap import draw_gmap
    from .graph import draw_graph, graph_layout
    from .legible import declutter, text_violations
    from .quotient import draw_quotient
    from .rule import draw_rule

#: where each public name lives: ``import gmaprewrite.draw`` imports none of them (nor
#: matplotlib); the first use of a name imports its module (PEP 562)
_WHERE = {
    "ALPHA_STYLES": "_common",
    "DrawError": "_common",
    **dict.fromkeys(
        (
            "ComplementFailure",
            "Cospan",
            "Mediation",
            "PushoutFailure",
            "Span",
            "complement",
            "draw_construction",
            "try_pushout",
            "universal",
        ),
        "constructions",
    ),
    "draw_derivation": "derivation",
    **dict.fromkeys(
        ("figure", "picture", "repr_png", "repr_svg", "save", "to_png", "to_svg"), "display"
    ),
    **dict.fromkeys(("DartGeometry", "FaceGeometry", "MapGeometry", "map_geometry"), "geometry"),
    "draw_gmap": "gmap",
    "draw_graph": "graph",
    "graph_layout": "graph",
    "declutter": "legible",
    "text_violations": "legible",
    "draw_quotient": "quotient",
    "draw_rule": "rule",
}


#: the package's modules: ``draw.display``, ``draw._common`` … are imported on first use too
_MODULES = frozenset(
    {
        "_common",
        "conflicts",
        "constructions",
        "derivation",
        "display",
        "geometry",
        "gmap",
        "graph",
        "legible",
        "maplayout",
        "quotient",
        "rule",
    }
)


def __getattr__(name: str) -> Any:
    if name in _MODULES:  # importing it binds it here as an attribute
        return importlib.import_module(f".{name}", __name__)
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_WHERE})


__all__ = [
    "ALPHA_STYLES",
    "ComplementFailure",
    "Cospan",
    "DartGeometry",
    "DrawError",
    "FaceGeometry",
    "MapGeometry",
    "Mediation",
    "PushoutFailure",
    "Span",
    "complement",
    "declutter",
    "draw_construction",
    "draw_derivation",
    "draw_gmap",
    "draw_graph",
    "draw_quotient",
    "draw_rule",
    "figure",
    "graph_layout",
    "map_geometry",
    "picture",
    "repr_png",
    "repr_svg",
    "save",
    "text_violations",
    "to_png",
    "to_svg",
    "try_pushout",
    "universal",
]


class _DrawModule(types.ModuleType):
    """``gmaprewrite.draw`` is also the front door's verb: ``gr.draw(obj, path)`` is
    :func:`picture` (the package's functions stay its attributes)."""

    def __call__(self, obj: Any, path: Any = None, **options: Any) -> Any:
        return self.picture(obj, path, **options)


sys.modules[__name__].__class__ = _DrawModule

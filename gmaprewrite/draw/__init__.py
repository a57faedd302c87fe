"""Pictures of graphs, G-maps, rules, derivations and quotients (matplotlib, Agg only).

Drawn as the paper draws them (§4.1, Figs 12–13): each dart a short segment inside
its face near its vertex, α0 links black, α1 red dashed, α2 blue double lines, faces
filled with their colour; rules as L, K, R side by side; derivations as the two DPO
squares L ← K → R over G ← D → H; quotients beside their G-map.  Generic partially
labelled graphs are drawn with their labels, ⊥ written as such.

No screen is needed: figures are :class:`matplotlib.figure.Figure` objects with an Agg
canvas; nothing here imports pyplot or changes matplotlib's backend.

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

import sys
import types
from typing import Any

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
        return picture(obj, path, **options)


sys.modules[__name__].__class__ = _DrawModule

"""Pictures of every construction: morphisms, spans, squares, pushouts, pullbacks,
pushout complements, universal properties and the failures (issue 16)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib.image
import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.patches import ConnectionPatch, FancyArrowPatch

from gmaprewrite import draw
from gmaprewrite.category import (
    Graph,
    Morphism,
    Pullback,
    Pushout,
    PushoutComplement,
    Square,
    derive,
    pullback,
    pushout,
    pushout_complement,
)
from gmaprewrite.examples import teaching


def _fig7():
    ex = teaching.fig7()
    return ex, derive(ex.G, ex.rule, ex.match)


def _objects():
    ex, der = _fig7()
    e8 = teaching.fig8()
    d8 = derive(e8.G, e8.rule, e8.match)
    po = pushout(der.k, ex.rule.r)
    pb = pullback(ex.match, der.d)
    A, B, C = Graph(["x"]), Graph(["b"]), Graph(["c"])
    po2 = pushout(Morphism(A, B, {"x": "b"}), Morphism(A, C, {"x": "c"}))
    Q = Graph(["p", "q"])
    L, K = Graph(["c"], node_labels={"c": 5}), Graph()
    B1, C2 = Graph(["b"], node_labels={"b": 1}), Graph(["c"], node_labels={"c": 2})
    return {
        "morphism": ex.match,
        "span": draw.Span(ex.rule.l, ex.rule.r),
        "cospan": draw.Cospan(ex.match, der.d),
        "square": d8.left_square(),
        "pushout": po,
        "pullback": pb,
        "complement": pushout_complement(e8.rule.l, e8.match),
        "universal": draw.universal(po, der.h, der.comatch),
        "universal-pullback": draw.universal(pullback(ex.match, ex.match), ex.rule.l, ex.rule.l),
        "no-mediating": draw.universal(
            po2, Morphism(B, Q, {"b": "p"}), Morphism(C, Q, {"c": "q"})
        ),
        "dangling": draw.complement(Morphism.inclusion(K, L), Morphism.inclusion(L, ex.G)),
        "no-pushout": draw.try_pushout(Morphism(A, B1, {"x": "b"}), Morphism(A, C2, {"x": "c"})),
    }


OBJECTS = _objects()


@pytest.mark.parametrize("name", list(OBJECTS))
def test_every_construction_saves_as_png_and_svg(name, tmp_path):
    obj = OBJECTS[name]
    png = draw.save(obj, tmp_path / f"{name}.png")
    img = matplotlib.image.imread(png)  # decodes
    h, w = img.shape[:2]
    assert h >= 150 and w >= 300, img.shape
    assert len(np.unique(img.reshape(h * w, -1), axis=0)) > 10  # something is drawn
    svg = draw.save(obj, tmp_path / f"{name}.svg")
    root = ET.parse(svg).getroot()  # parses
    assert root.tag.endswith("svg")
    assert draw.text_violations(draw.figure(obj)) == []


def test_the_types_the_issue_names_draw():
    kinds = {type(o) for o in OBJECTS.values()}
    for t in (Morphism, Pushout, Pullback, Square, PushoutComplement):
        assert t in kinds
    assert {draw.Mediation, draw.ComplementFailure, draw.PushoutFailure} <= kinds


def _arrows(fig):
    return [a for a in fig.artists if isinstance(a, FancyArrowPatch) and not isinstance(a, ConnectionPatch)]


def _maps(fig):
    return [a for a in fig.artists if isinstance(a, ConnectionPatch)]


def test_a_morphism_is_two_graphs_and_one_dashed_arrow_per_node():
    ex, _ = _fig7()
    fig = draw.figure(ex.match)
    assert [ax.get_title() for ax in fig.axes] == ["A", "B"]
    assert len(_arrows(fig)) == 1
    maps = _maps(fig)
    assert len(maps) == len(ex.match.dom.nodes)
    assert all(m.get_linestyle() not in ("-", "solid") for m in maps)


def test_square_panels_and_verdicts():
    fig = draw.figure(OBJECTS["square"])
    assert [ax.get_title() for ax in fig.axes] == ["A", "B", "C", "D"]
    notes = fig.texts[-1].get_text()
    assert "pushout: yes" in notes and "natural pushout (both): yes" in notes
    # a pushout that is not natural: D keeps the label the rule rewrites
    K = Graph(["b"])
    R = Graph(["b"], node_labels={"b": 3})
    D = Graph(["b"], node_labels={"b": 3})
    inc = Morphism.inclusion
    fig = draw.figure(Square(inc(K, R), inc(K, D), inc(R, D), inc(D, D)))
    notes = fig.texts[-1].get_text()
    assert "pushout: yes" in notes and "natural pushout (both): no" in notes


def test_the_mediating_morphism_is_dashed_or_its_absence_explained():
    fig = draw.figure(OBJECTS["universal"])
    dashed = [a for a in _arrows(fig) if a.get_linestyle() not in ("-", "solid")]
    assert len(dashed) == 1
    assert "u ∘ inl = h" in fig.texts[-1].get_text()
    fig = draw.figure(OBJECTS["no-mediating"])
    assert not [a for a in _arrows(fig) if a.get_linestyle() not in ("-", "solid")]
    assert "not a cocone" in fig.texts[-1].get_text()
    assert "does not commute" in fig.texts[-1].get_text()


def test_dangling_failure_highlights_the_dangling_arcs_in_G():
    fail = OBJECTS["dangling"]
    assert fail.deleted_nodes() == ["c"] and len(fail.dangling_arcs()) == 2
    fig = draw.figure(fail)
    axG = next(ax for ax in fig.axes if ax.get_title() == "G")
    orange = to_rgba("#ff7f0e")
    underlays = [
        p for p in axG.patches if isinstance(p, FancyArrowPatch) and p.get_edgecolor()[:3] == orange[:3]
    ]
    assert underlays  # the c –4– a arc, drawn once for its two directions
    axD = next(ax for ax in fig.axes if ax.get_title() == "D")
    assert "dangling" in axD.texts[0].get_text()


def test_one_arc_style_across_the_graphs_of_a_picture():
    """A graph whose arcs are all 1-arcs beside G-map parts: α-styles everywhere."""
    A = Graph.undirected("ab", [("a", "b", 1)])  # only 1-arcs: not topological alone
    B = Graph.undirected("abc", [("a", "b", 1), ("b", "c", 0)])
    f = Morphism.inclusion(A, B)
    fig = draw.figure(draw.Span(f, f))
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert "0" not in texts and "1" not in texts  # no arc written as a number anywhere


def test_figures_display_inline():
    fig = draw.figure(OBJECTS["pushout"])
    assert fig._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    assert fig._repr_svg_().lstrip().startswith("<?xml")


def test_not_a_span():
    ex, _ = _fig7()
    with pytest.raises(draw.DrawError):
        draw.figure(draw.Span(ex.rule.l, ex.match))

"""Pictures: geometry of darts (paper Figs 12–13), styles, every drawing function, files."""

from __future__ import annotations

import io

import pytest
from matplotlib.patches import Polygon

from gmaprewrite import draw
from gmaprewrite.category import Graph, derive
from gmaprewrite.draw import DrawError, map_geometry
from gmaprewrite.examples import teaching
from gmaprewrite.examples.objects import COL, POS, two_faces
from gmaprewrite.gmap import GMapGraph, quotient
from gmaprewrite.schemes.instantiate import apply_scheme
from gmaprewrite.schemes.library import load_library

PNG = b"\x89PNG\r\n\x1a\n"
LIB = load_library()


def is_svg(text: str) -> bool:
    return text.lstrip().startswith("<?xml") and "<svg" in text and text.rstrip().endswith("</svg>")


def inside(p, poly) -> bool:
    """Point in polygon (ray casting)."""
    x, y = p
    n = len(poly)
    odd = False
    for k in range(n):
        (x1, y1), (x2, y2) = poly[k], poly[(k + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            odd = not odd
    return odd


# -- geometry -------------------------------------------------------------------------------------
def test_darts_sit_inside_their_face_near_their_vertex():
    G = two_faces()
    geo = map_geometry(G, 2)
    tri = [(1, 2), (0, 1), (2, 1)]
    sq = [(0, 1), (2, 1), (2, 0), (0, 0)]
    for d, g in geo.darts.items():
        poly = tri if d in "abcdef" else sq
        assert inside(g.start, poly) and inside(g.end, poly), d
        # the segment starts nearer its vertex than it ends
        vx, vy = g.vertex
        ds = (g.start[0] - vx) ** 2 + (g.start[1] - vy) ** 2
        de = (g.end[0] - vx) ** 2 + (g.end[1] - vy) ** 2
        assert ds < de, d
    # vertices from pos: B = (0, 1) is shared by c, e, g, i
    assert {geo.vertex[d] for d in "cegi"} == {(0.0, 1.0)}


def test_alpha2_partners_face_each_other_across_the_shared_edge():
    geo = map_geometry(two_faces(), 2)
    e, g = geo.darts["e"], geo.darts["g"]
    assert e.mid[1] > 1 > g.mid[1]  # the shared edge is y = 1
    assert abs(e.mid[0] - g.mid[0]) < 0.05  # nearly facing (each face shrinks on its own)
    assert e.normal == (0.0, 1.0) or e.normal[1] > 0.99  # into the triangle


def test_faces_have_their_colour_and_polygon():
    geo = map_geometry(two_faces(), 2)
    colours = sorted(f.colour for f in geo.faces)
    assert colours == [(0.0, 0.0, 1.0), (1.0, 1.0, 0.0)]
    assert sorted(len(f.polygon) for f in geo.faces) == [3, 4]


def test_layout_without_positions_is_deterministic_and_separates_darts():
    G = two_faces(())
    a, b = map_geometry(G, 2), map_geometry(G, 2)
    assert a.laid_out and a.darts == b.darts
    starts = {g.start for g in a.darts.values()}
    assert len(starts) == 14


def test_partial_graph_geometry_keeps_the_alpha0_pair_on_one_side():
    from gmaprewrite.gmap import gmap_graph

    G = gmap_graph(2, "ab", {0: ["ab"]})  # an isolated edge, no face
    geo = map_geometry(G, 2)
    na, nb = geo.darts["a"].normal, geo.darts["b"].normal
    assert na == pytest.approx(nb)


# -- the paper's graphical code -------------------------------------------------------------------------
def _lines(ax, colour):
    from matplotlib.colors import to_rgba

    want = to_rgba(colour)
    return [ln for ln in ax.lines if to_rgba(ln.get_color()) == want]


def test_gmap_uses_black_red_dashed_and_blue_double_links():
    fig = draw.draw_gmap(two_faces(), loops=False)
    ax = fig.axes[0]
    assert len(_lines(ax, "black")) == 7  # α0 pairs
    red = _lines(ax, draw.ALPHA_STYLES[1]["color"])
    assert len(red) == 7 and all(ln.get_linestyle() == "--" for ln in red)
    blue = _lines(ax, draw.ALPHA_STYLES[2]["color"])
    assert len(blue) == 2  # α2 pairs e–g, f–h, each a blue line under a white one
    assert len(_lines(ax, "white")) == 2
    fills = [p for p in ax.patches if isinstance(p, Polygon)]
    assert len(fills) == 2
    names = {t.get_text() for t in ax.texts}
    assert set("abcdefghijklmn") <= names


def test_loops_are_drawn_for_border_darts():
    from matplotlib.patches import Circle

    ax = draw.draw_gmap(two_faces()).axes[0]
    # 10 border darts carry a 2-loop: a double circle each (blue + white)
    assert len([p for p in ax.patches if isinstance(p, Circle)]) == 20


def test_graph_shows_bottom_for_unlabelled_nodes():
    ex = teaching.fig8()
    der = derive(ex.G, ex.rule, ex.match)
    texts = [t.get_text() for t in draw.draw_graph(der.D).axes[0].texts]
    assert "⊥" in texts and "1" in texts and "5" in texts
    # arcs labelled 2 and 4 are written (not α-links)
    assert "2" in texts and "4" in texts


def test_graph_of_records_and_directed_arcs():
    from gmaprewrite.category import Labels

    G = Graph(["u", "v"], {"e": ("u", "v")}, {"u": Labels(pos=(0, 1))}, {"e": "x"})
    ax = draw.draw_graph(G).axes[0]
    texts = [t.get_text() for t in ax.texts]
    assert "pos = (0, 1)" in texts and "⊥" in texts and "x" in texts


def test_rule_panels_and_scheme_labels():
    fig = draw.draw_rule(LIB["remove_edge"])
    assert [ax.get_title() for ax in fig.axes] == ["L", "K", "R"]
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    # long labels are listed under their graph (``nodes: label``), never cut short
    assert any("col = mix(e.col, g.col)" in t for t in texts)
    assert "remove_edge" in fig._suptitle.get_text()
    fig10 = draw.draw_rule(teaching.fig10().scheme)
    assert len(fig10.axes) == 3


def test_derivation_squares_in_both_styles():
    ex = teaching.fig7()
    der = derive(ex.G, ex.rule, ex.match)
    assert draw.draw_derivation(der).axes[3].get_title() == "G"
    G = GMapGraph(two_faces(), 2, (POS, COL))
    app = apply_scheme(LIB["remove_edge"], G, {k: k for k in "cdefghij"})
    from gmaprewrite.draw.derivation import derivation_style

    assert derivation_style(app)[0] == "darts"
    fig = draw.draw_derivation(app)
    assert [ax.get_title() for ax in fig.axes] == ["L", "K", "R", "G", "D", "H"]
    # H is one grey face: mix(yellow, blue)
    H_fills = [p for p in fig.axes[5].patches if isinstance(p, Polygon)]
    assert len(H_fills) == 1
    assert tuple(H_fills[0].get_facecolor()[:3]) == pytest.approx((0.5, 0.5, 0.5))
    with pytest.raises(DrawError):
        draw.draw_derivation(der, style="nope")


def test_quotient_has_one_node_per_class():
    from matplotlib.patches import Circle

    fig = draw.draw_quotient(two_faces(), POS)
    assert [ax.get_title() for ax in fig.axes] == ["G", "G/pos"]
    q = quotient(two_faces(), COL)
    fig = draw.draw_quotient(q, beside=False)
    nodes = [
        p
        for p in fig.axes[0].patches
        if isinstance(p, Circle) and p.get_facecolor()[:3] != (1.0, 1.0, 1.0)
    ]
    assert len(nodes) >= 2
    with pytest.raises(DrawError):
        draw.draw_quotient(two_faces())


def test_other_maps_store_and_3d():
    from gmaprewrite.gmap.build import cube, grid_quads

    assert draw.to_png(grid_quads(2, 1)).startswith(PNG)
    assert is_svg(draw.to_svg(cube(dim=3)))


# -- files and notebook hooks ------------------------------------------------------------------------------
def test_figure_dispatch_and_files(tmp_path):
    G = GMapGraph(two_faces(), 2, (POS, COL))
    app = apply_scheme(LIB["red_face"], G, {"a": "h"})
    for obj in (
        G,
        two_faces(),
        LIB["red_face"],
        app,
        app.derivation,
        quotient(two_faces(), COL),
        teaching.fig7().G,
    ):
        assert draw.figure(obj) is not None
    p = draw.save(G, tmp_path / "g.png")
    assert p.read_bytes().startswith(PNG)
    s = draw.save(G, tmp_path / "g.svg")
    assert is_svg(s.read_text())
    assert draw.save(G, tmp_path / "g.pdf").read_bytes().startswith(b"%PDF")
    with pytest.raises(DrawError):
        draw.save(G, tmp_path / "g.jpg")
    with pytest.raises(DrawError):
        draw.figure(object())


def test_svg_is_reproducible():
    assert draw.to_svg(two_faces()) == draw.to_svg(two_faces())


def test_repr_hooks():
    assert is_svg(draw.repr_svg(two_faces()))
    assert draw.repr_png(LIB["red_face"]).startswith(PNG)
    assert draw.repr_svg(object()) is None and draw.repr_png(object()) is None


def test_save_to_a_stream():
    from gmaprewrite.draw._common import save_figure

    buf = io.BytesIO()
    save_figure(draw.figure(two_faces()), buf, "png")
    assert buf.getvalue().startswith(PNG)


# -- legibility ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("rule", ["flip_flap", "loop_subdivision", "sew_edges"])
def test_dart_names_sit_at_their_darts_and_do_not_overlap(rule):
    """The applications the issue found illegible: every name within one dart length of
    its dart's middle, no two texts overlapping."""
    import math

    from gmaprewrite.tour import PAPER_APPLICATIONS, _attempt

    app = next(a for a in PAPER_APPLICATIONS if a.rule == rule)
    _, application, _ = _attempt(app)
    H = application.result()
    geo = map_geometry(H.graph, 2)
    fig = draw.figure(H)
    assert draw.text_violations(fig) == []
    at = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    for d in H.graph.nodes:
        g = geo.darts[d]
        assert math.dist(at[str(d)], g.mid) <= math.dist(g.start, g.end), d


def test_dollars_are_text_not_math():
    fig = draw.figure(LIB["face_stretch"])
    title = fig._suptitle
    assert "$v" in title.get_text() and not title.get_parse_math()
    texts = [t for ax in fig.axes for t in ax.texts]
    assert any("$v" in t.get_text() for t in texts)
    assert not any(t.get_parse_math() for t in texts)


def test_long_labels_are_listed_whole():
    fig = draw.figure(LIB["enlarge_triangle"])
    texts = "\n".join(t.get_text() for ax in fig.axes for t in ax.texts)
    assert "…" not in texts and "vec(bary(pos⟨0 1⟩(a)), a.pos) / 2" in texts.replace("\n    ", " ")
    assert draw.text_violations(fig) == []


def test_counterexample_colours_are_drawn():
    """Uninterpreted colours (the solver's color#0, color#1) get distinct colours."""
    from gmaprewrite.category import Labels
    from gmaprewrite.gmap import gmap_graph
    from gmaprewrite.smt.model import Sym

    G = gmap_graph(2, "abcdef", {0: ["ab", "cd", "ef"], 1: ["bc", "de", "fa"], 2: []})
    G = G.with_node_labels({d: Labels(col=Sym("color", 0 if d in "abc" else 1)) for d in "abcdef"})
    ax = draw.figure(G).axes[0]
    dots = {tuple(ln.get_markerfacecolor()[:3]) for ln in ax.lines if ln.get_marker() == "o"}
    assert len(dots) == 2 and (1.0, 1.0, 1.0) not in dots

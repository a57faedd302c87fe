"""The tour: the main job of the command line, run on the built-in examples.

``gmaprewrite tour`` walks through the paper in order and writes a self-contained
report (``report.md`` and ``report.html``, pictures in ``pictures/``) into a folder:

1. DPO rewriting of partially labelled graphs — Figs 7, 8 and the attribute-variable
   scheme of Fig 10, each derivation drawn as its two squares;
2. the SPEC §10 object (Figs 12, 13, 17): darts, orbits of e, cells, Euler
   characteristic, and its quotients along ⟨1 2⟩ and ⟨0 1⟩ (Fig 18);
3. the paper's negative examples (Figs 15, 16, 20, 22): the checker must name the
   condition the paper names, and the picture shows the broken result;
4. every rule of the example library: its consistency verdict (Theorems 1, 2, 4,
   by :mod:`gmaprewrite.checks`) and its application where the paper applies it (or on
   a built-in object that fits), with the paper's expected outcome — including the
   refusals of Figs 35, 37 and 40;
5. for the rules the checkers call unsafe, the Z3 counterexample and overlap searches
   of :mod:`gmaprewrite.smt`;
6. a table of every verdict.

Each item gets a verdict; anything unexpected is marked ``UNEXPECTED`` and makes the
command exit with code 1.  Parts of the library that are not available yet are named
as such in the report instead of failing.
"""

from __future__ import annotations

import html
import time
from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from .category import derive, is_isomorphic, natural_pushout_violations
from .errors import GmapRewriteError
from .examples import teaching

__all__ = ["EXAMPLE_OBJECTS", "PAPER_APPLICATIONS", "TourReport", "run_tour"]

OK = "ok"
#: Seconds the tour may spend in Z3 searches altogether.
SMT_BUDGET = 20.0
#: Dart bound of the tour's overlap search (Fig 40's triangle has 6 darts; the
#: preference for closed polygons needs room beside the 4 matched darts).
OVERLAP_BOUND = 16


# -- built-in objects ---------------------------------------------------------------------------------
def _two_faces() -> Any:
    from .examples.objects import COL, POS, two_faces
    from .gmap import GMapGraph

    return GMapGraph(two_faces(), 2, (POS, COL))


def _two_faces_col() -> Any:
    from .examples.objects import COL, two_faces
    from .gmap import GMapGraph

    return GMapGraph(two_faces(("col",)), 2, (COL,))


def _four_faces() -> Any:
    from .examples.objects import COL, POS, four_faces
    from .gmap import GMapGraph

    return GMapGraph(four_faces(), 2, (POS, COL))


def _two_faces_pos() -> Any:
    from .examples.objects import POS, two_faces
    from .gmap import GMapGraph

    return GMapGraph(two_faces(("pos",)), 2, (POS,))


def _four_faces_pos() -> Any:
    from .examples.objects import POS, fig27a
    from .gmap import GMapGraph

    return GMapGraph(fig27a(), 2, (POS,))


def _four_faces_col() -> Any:
    from .examples.objects import COL, fig26a
    from .gmap import GMapGraph

    return GMapGraph(fig26a(), 2, (COL,))


def _two_triangles() -> Any:
    """Two separate triangles, each with a free edge facing the other (edge sewing)."""
    from .data import Point
    from .examples.objects import POS
    from .gmap import GMapGraph, gmap_graph

    darts = [f"{t}{i}" for t in "pq" for i in range(6)]
    alpha = {
        0: [("p0", "p1"), ("p2", "p3"), ("p4", "p5"), ("q0", "q1"), ("q2", "q3"), ("q4", "q5")],
        1: [("p1", "p2"), ("p3", "p4"), ("p5", "p0"), ("q1", "q2"), ("q3", "q4"), ("q5", "q0")],
    }
    pts = {
        "p0": (0, 0), "p1": (0, 2), "p2": (0, 2), "p3": (-2, 1), "p4": (-2, 1), "p5": (0, 0),
        "q0": (2, 0), "q1": (2, 2), "q2": (2, 2), "q3": (4, 1), "q4": (4, 1), "q5": (2, 0),
    }  # fmt: skip
    G = gmap_graph(2, darts, alpha, {"pos": {d: Point(*p) for d, p in pts.items()}})
    return GMapGraph(G, 2, (POS,))


def _hexagon(pos: bool = True, col: bool = True) -> Any:
    """A yellow hexagon with exact corner positions (12 darts, all on the 2-border)."""
    from .data import YELLOW, Point
    from .gmap import GMapGraph
    from .gmap.build import polygon

    corners = [Point(2, 0), Point(1, 2), Point(-1, 2), Point(-2, 0), Point(-1, -2), Point(1, -2)]
    M = polygon(6, pos=corners if pos else None, col=YELLOW if col else None)
    return GMapGraph(M.to_graph(), 2, M.embeddings)


_SPRING_EMBEDDINGS_2D = {
    "m": ("<1 2>", "real", 1),
    "F": ("<1 2>", "vector2D", None),
    "k": ("<0 2>", "real", 1),
    "l0": ("<0 2>", "real", Fraction(1, 2)),
    "ks": ("<0 1>", "real", Fraction(1, 2)),
    "ls": ("<0 1>", "real", 1),
    "kc": ("<1>", "real", Fraction(1, 4)),
    "lc": ("<1>", "real", 1),
    "kb": ("<2>", "real", Fraction(1, 8)),
    "lb": ("<2>", "real", 2),
}


def _with_springs(M: Any, dim: int) -> Any:
    """Add the mass–spring embeddings of §9.2 (in dimension *dim*) to a store."""
    from .data import Vector
    from .gmap import GMapGraph

    for name, (orbit, sort, value) in _SPRING_EMBEDDINGS_2D.items():
        if dim == 3:
            orbit = orbit[:-1] + " 3>" if orbit != "<1 2>" else "<1 2 3>"
            sort = sort.replace("2D", "3D")
        M.add_embedding(f"{name}: {orbit} -> {sort}", storage="object")
        if value is None:
            value = Vector(0, 0) if dim == 2 else Vector(0, 0, 0)
        for d in M.representatives(M.embedding(name).orbit).tolist():
            M.set_orbit_label(d, name, value)
    return GMapGraph(M.to_graph(), M.n, M.embeddings)


def _springs() -> Any:
    """A 2 × 1 grid of unit squares with positions, masses, forces and spring data."""
    from .gmap.build import grid_quads

    return _with_springs(grid_quads(2, 1), 2)


def _springs3d() -> Any:
    """The unit cube as a 3-G-map with the 3D mass–spring embeddings."""
    from .gmap.build import cube

    return _with_springs(cube(dim=3), 3)


#: The built-in objects of ``example:NAME`` (each a function returning a GMapGraph).
EXAMPLE_OBJECTS: dict[str, Callable[[], Any]] = {
    "two_faces": _two_faces,
    "two_faces_pos": _two_faces_pos,
    "two_faces_col": _two_faces_col,
    "four_faces": _four_faces,
    "four_faces_pos": _four_faces_pos,
    "four_faces_col": _four_faces_col,
    "two_triangles": _two_triangles,
    "hexagon": _hexagon,
    "hexagon_pos": lambda: _hexagon(col=False),
    "hexagon_col": lambda: _hexagon(pos=False),
    "springs": _springs,
    "springs3d": _springs3d,
}


@dataclass(frozen=True)
class Application:
    """Where the paper applies a library rule, and what it says happens."""

    rule: str
    obj: str
    match: Mapping[Hashable, Hashable] | None  # None: the first hook dart that works
    params: Mapping[str, Any] = field(default_factory=dict)
    expect: str = "applies"  # or "refused"
    figure: str = ""
    squares: bool = False
    label: str = ""


def _v(x: Any, y: Any) -> Any:
    from .data import Vector

    return Vector(x, y)


def _applications() -> list[Application]:
    half = Fraction(1, 2)
    edge = {k: k for k in "cdefghij"}
    tri = {k: k for k in "abcdef"}
    return [
        Application("translate_vertex", "two_faces", {"a": "e"}, {"v": _v(-half, half)}, figure="Fig 21, 30"),
        Application("red_face", "two_faces", {"a": "h"}, figure="Fig 41b"),
        Application("propagate_color", "two_faces", {"a": "e"}, figure="Fig 41c"),
        Application("fold_edge", "two_faces", {"i": "i", "k": "k"}, {"w": _v(-half, 0)}, figure="Fig 19b, 23, 24b"),
        Application("remove_edge", "two_faces", edge, figure="Fig 2b, 31, 32", squares=True),
        Application("remove_edge_same_color", "two_faces", edge, expect="refused", figure="Fig 37"),
        Application("remove_edge_inconsistent", "two_faces", edge, expect="refused", figure="Fig 35"),
        Application("sew_edges", "two_triangles", {"a": "p0", "b": "p1", "c": "q0", "d": "q1"}, figure="Fig 42"),
        Application("enlarge_triangle", "two_faces", tri, figure="Fig 43"),
        Application("flip_flap", "four_faces", {"pa": "a"}, figure="Fig 44"),
        Application("face_stretch", "two_faces", {"o": "g", "q": "m"}, {"v": _v(half, 0)}, figure="Fig 38, 39", label="on the square"),
        Application("face_stretch", "two_faces", {"o": "a", "q": "d"}, {"v": _v(half, 0)}, expect="refused", figure="Fig 40", label="on the triangle (overlap)"),
        Application("loop_subdivision", "four_faces_pos", {"a": "g"}, figure="Fig 45"),
        Application("triangulate_color", "two_faces_col", tri, figure="Fig 25, 26"),
        Application("triangulate_bary", "two_faces", tri, figure="Fig 27"),
        Application("triangulate", "two_faces", tri, figure="Fig 26, 27"),
    ]  # fmt: skip


#: The applications the paper shows (rule, object, match, parameters, expected outcome).
PAPER_APPLICATIONS: list[Application] = _applications()

#: Objects tried, in order, for library rules the paper applies nowhere in particular.
_FALLBACK_OBJECTS = {
    "springs.rules": ["springs"],
    "springs3d.rules": ["springs3d"],
    "triangulation.rules": ["two_faces", "four_faces", "hexagon"],
    "paper.rules": ["two_faces", "four_faces"],
}
#: Variants of the objects above with one embedding only.
_VARIANTS = {
    "two_faces": ["two_faces", "two_faces_pos", "two_faces_col"],
    "four_faces": ["four_faces", "four_faces_pos", "four_faces_col"],
    "hexagon": ["hexagon", "hexagon_pos", "hexagon_col"],
}


# -- the report -----------------------------------------------------------------------------------------
@dataclass
class TourReport:
    """What the tour produced: the report files, the pictures, one verdict per item.

    Examples
    --------
    >>> from pathlib import Path
    >>> out = Path("tour-report")
    >>> rep = TourReport(out, out / "report.md", out / "report.html",
    ...                  verdicts={"Fig 7": OK, "Fig 35": "UNEXPECTED: the rule was applied"})
    >>> rep.failures(), rep.report.name
    ({'Fig 35': 'UNEXPECTED: the rule was applied'}, 'report.md')
    """

    folder: Path
    report: Path
    html: Path
    verdicts: dict[str, str] = field(default_factory=dict)
    pictures: list[Path] = field(default_factory=list)
    rules: dict[str, dict[str, str]] = field(default_factory=dict)
    seconds: float = 0.0

    def failures(self) -> dict[str, str]:
        """The items whose verdict is unexpected."""
        return {k: v for k, v in self.verdicts.items() if v.startswith("UNEXPECTED")}


class _Doc:
    """Markdown and HTML written side by side from the same blocks."""

    def __init__(self, report: TourReport) -> None:
        self.report = report
        self.md: list[str] = []
        self.html: list[str] = []
        self.toc: list[tuple[int, str, str]] = []  # (level, anchor, text)

    def h(self, level: int, text: str) -> None:
        self.md += ["#" * level + " " + text, ""]
        anchor = _slug(text).lower() or f"s{len(self.toc)}"
        taken = {a for _, a, _ in self.toc}
        base, k = anchor, 1
        while anchor in taken:
            k += 1
            anchor = f"{base}-{k}"
        if level > 1:
            self.toc.append((level, anchor, text))
        self.html.append(f'<h{level} id="{anchor}">{_inline(text)}</h{level}>')

    def toc_html(self) -> str:
        """The table of contents: the sections, each with its items."""
        out = ['<nav class="toc"><h2>Contents</h2><ul>']
        open_sub = False
        for level, anchor, text in self.toc:
            if level == 2:
                if open_sub:
                    out.append("</ul></li>")
                    open_sub = False
                out.append(f'<li><a href="#{anchor}">{_inline(text)}</a>')
                out.append("<ul>")
                open_sub = True
            else:
                out.append(f'<li><a href="#{anchor}">{_inline(text)}</a></li>')
        if open_sub:
            out.append("</ul></li>")
        out.append("</ul></nav>")
        return "".join(out).replace("<ul></ul>", "")

    def p(self, text: str) -> None:
        self.md += [text, ""]
        self.html.append(f"<p>{_inline(text)}</p>")

    def code(self, text: str) -> None:
        self.md += ["```", text, "```", ""]
        self.html.append(f"<pre>{html.escape(text)}</pre>")

    def picture(self, obj: Any, name: str, caption: str, **options: Any) -> Path | None:
        from . import draw

        path = self.report.folder / "pictures" / f"{name}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        try:
            draw.save(obj, path, dpi=110, **options)
        except GmapRewriteError as exc:
            self.p(f"(no picture: {exc.message})")
            return None
        self.report.pictures.append(path)
        rel = path.relative_to(self.report.folder).as_posix()
        self.md += [f"![{caption}]({rel})", "", f"*{caption}*", ""]
        self.html.append(_figure_html(rel, caption))
        return path

    def table(self, header: list[str], rows: list[list[str]]) -> None:
        self.md.append("| " + " | ".join(header) + " |")
        self.md.append("|" + "---|" * len(header))
        for r in rows:
            self.md.append("| " + " | ".join(c.replace("|", "\\|") for c in r) + " |")
        self.md.append("")
        head = "".join(f"<th>{_inline(c)}</th>" for c in header)
        body = "".join(
            "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in rows
        )
        self.html.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")


def _figure_html(rel: str, caption: str) -> str:
    """A picture scaled to the column; a click opens it at full size."""
    src, alt = html.escape(rel), html.escape(caption)
    return (
        f'<figure><a href="{src}" target="_blank" title="open at full size">'
        f'<img src="{src}" alt="{alt}"></a>'
        f"<figcaption>{_inline(caption)}</figcaption></figure>"
    )


def paper(G: Any) -> str:
    """A graph written the paper's way, terms and values by their ``str`` (``x + y``,
    ``1/2``), not their ``repr`` (``Var(name='x', sort='int')``).

    Examples
    --------
    >>> from gmaprewrite.examples import teaching
    >>> print(paper(teaching.fig10().scheme.R))
    V = {a:x, b:x + y}; E = {a –y– b}
    """
    from .category.notation import fmt_element

    def lab(x: Any) -> str:
        return "⊥" if x is None else str(x)

    vs = ", ".join(f"{fmt_element(v)}:{lab(x)}" for v, x in G.node_items())
    es = [
        f"{fmt_element(s)} –{lab(x)}{'–' if und else '→'} {fmt_element(t)}"
        for _, s, t, x, und in G.links()
    ]
    return f"V = {{{vs}}}; E = {{{', '.join(es)}}}"


def _inline(text: str) -> str:
    """Escape, then the Markdown marks the report uses: **bold**, *italic*, `code`."""
    import re

    out = html.escape(text)
    out = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", out)
    out = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<em>\1</em>", out)
    out = re.sub(r"`(.+?)`", r"<code>\1</code>", out)
    out = out.replace("UNEXPECTED", '<strong class="bad">UNEXPECTED</strong>')
    return out


_CSS = (
    "*{box-sizing:border-box}"
    "body{font-family:system-ui,sans-serif;max-width:62em;margin:0 auto;padding:1em 1.2em;"
    "line-height:1.45;color:#1a1a1a}"
    "h1{margin-top:.4em}h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:2em}"
    "pre{background:#f5f5f5;padding:.6em .8em;white-space:pre-wrap;overflow-wrap:anywhere;"
    "border-radius:4px;font-size:.88em}"
    "code{overflow-wrap:anywhere;background:#f3f3f3;padding:0 .2em;border-radius:3px}"
    "img{max-width:100%;height:auto;display:block;border:1px solid #e6e6e6;cursor:zoom-in}"
    "figure{margin:1em 0}figcaption{font-style:italic;color:#555;font-size:.92em}"
    "table{border-collapse:collapse;width:100%;font-size:.92em}"
    "td,th{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top;"
    "overflow-wrap:anywhere}"
    "th{background:#f0f0f0}p{overflow-wrap:anywhere}"
    "nav.toc{background:#fafafa;border:1px solid #e3e3e3;padding:.4em 1.2em;margin:1em 0}"
    "nav.toc h2{border:none;margin:.3em 0;font-size:1.1em}"
    "nav.toc ul{margin:.2em 0;padding-left:1.1em;list-style:none}"
    "nav.toc ul ul{font-size:.92em;columns:2 18em}"
    "strong.bad{color:#b00020}"
    "a.top{font-size:.8em;margin-left:.6em;color:#777}"
)


# -- sections ---------------------------------------------------------------------------------------------
def _dpo_section(doc: _Doc) -> None:
    report = doc.report
    doc.h(2, "1. Double-pushout rewriting of partially labelled graphs (paper §3)")
    doc.p(
        "A rule L ← K → R is applied along a match m: L → G by two natural pushouts: "
        "D is G without the image of L − K (square 1), H glues R to D along K (square 2). "
        "Labels are partial: an element unlabelled in K (⊥) is relabelled by R."
    )
    for make in (teaching.fig7, teaching.fig8):
        ex = make()
        der = derive(ex.G, ex.rule, ex.match)
        natural = not natural_pushout_violations(der.left_square()) and not (
            natural_pushout_violations(der.right_square())
        )
        as_expected = is_isomorphic(der.D, ex.expected_D) and is_isomorphic(der.H, ex.expected_H)
        verdict = OK if natural and as_expected else "UNEXPECTED: D or H differs from the paper"
        report.verdicts[ex.name] = verdict
        doc.h(3, f"{ex.name}: {ex.caption}")
        doc.code(
            "\n".join(
                [
                    f"L = {paper(ex.rule.L)}",
                    f"K = {paper(ex.rule.K)}",
                    f"R = {paper(ex.rule.R)}",
                    f"G = {paper(der.G)}",
                    f"D = {paper(der.D)}",
                    f"H = {paper(der.H)}",
                ]
            )
        )
        doc.picture(der, f"{ex.name}-squares", f"{ex.name}: L ← K → R over G ← D → H")
        _construction_pictures(doc, ex, der)
        doc.p(
            f"Both squares are natural pushouts: {natural}; D and H are the paper's: "
            f"{as_expected} → **{verdict}**"
        )
    ex = teaching.fig10()
    app = ex.scheme.apply(ex.G, {"a": "a", "b": "b"})
    inst = app.instance
    expected = ex.expected_instance
    same = all(
        is_isomorphic(a, b)
        for a, b in ((inst.L, expected.L), (inst.K, expected.K), (inst.R, expected.R))
    )
    verdict = OK if same and app.substitution == ex.sigma else "UNEXPECTED: not the Fig 8 rule"
    report.verdicts["fig10"] = verdict
    sigma = ", ".join(f"{k} ↦ {v}" for k, v in sorted(app.substitution.items()))
    doc.h(3, "fig10: a rule scheme with attribute variables (paper §3.3)")
    doc.code(
        "\n".join(
            [
                f"L = {paper(ex.scheme.L)}",
                f"K = {paper(ex.scheme.K)}",
                f"R = {paper(ex.scheme.R)}",
                f"σ = {{{sigma}}}",
                f"instance R = {paper(inst.R)}",
                f"H = {paper(app.derivation.H)}",
            ]
        )
    )
    doc.picture(ex.scheme, "fig10-scheme", "fig10: the scheme L ← K → R (labels are terms)")
    doc.p(f"The instance for σ is the Fig 8 rule: {same} → **{verdict}**")


def _construction_pictures(doc: _Doc, ex: Any, der: Any) -> None:
    """The constructions behind a derivation, each drawn (gmaprewrite.draw)."""
    from . import draw
    from .category import pushout, pushout_complement

    if ex.name == "fig7":
        doc.picture(
            pushout_complement(ex.rule.l, ex.match),
            "fig7-complement",
            "fig7, square (1): the pushout complement D of K → L → G (the loops deleted)",
        )
        doc.picture(
            draw.universal(pushout(der.k, ex.rule.r), der.h, der.comatch),
            "fig7-universal",
            "fig7, square (2): the pushout of D ← K → R, and the mediating morphism u to "
            "the derivation's H (dashed): H is that pushout",
        )
    else:
        doc.picture(
            der.left_square(),
            f"{ex.name}-natural",
            f"{ex.name}, square (1) decided: a pushout and a pullback — a natural pushout",
        )


def _object_section(doc: _Doc) -> None:
    from .examples.objects import COL, POS
    from .gmap import cell_counts, orbit, quotient
    from .gmap.topological import euler_characteristic

    report = doc.report
    M = _two_faces()
    G = M.graph
    doc.h(2, "2. The two-face object of Figs 12, 13 and 17 (SPEC §10)")
    doc.p(
        "A 2-G-map of 14 darts a…n: the yellow triangle {a…f} on top of the blue square "
        "{g…n}, glued along the edge {e, f, g, h}. Each dart is drawn as a short segment "
        "near its vertex, inside its face; α0 links are black, α1 red dashed, α2 blue "
        "double lines; a small circle is an i-loop (a dart on the border)."
    )
    doc.picture(M, "two-faces", "the SPEC §10 object (positions from pos, faces filled with col)")
    vertex = sorted(orbit(G, "e", "<1 2>").nodes)
    edge = sorted(orbit(G, "e", "<0 2>").nodes)
    counts = cell_counts(G, 2)
    chi = euler_characteristic(G, 2)
    qp, qc = quotient(G, POS), quotient(G, COL)
    facts = {
        "⟨1 2⟩(e) = {c, e, g, i}": vertex == list("cegi"),
        "⟨0 2⟩(e) = {e, f, g, h}": edge == list("efgh"),
        "cells (V, E, F) = (5, 6, 2)": tuple(counts) == (5, 6, 2),
        "V − E + F = 1 (a disk)": chi == 1,
        "G/pos has 5 nodes, G/col 2": (len(qp), len(qc)) == (5, 2),
    }
    doc.table(["fact", "holds"], [[k, "yes" if v else "**NO**"] for k, v in facts.items()])
    ok = all(facts.values())
    report.verdicts["spec-object"] = OK if ok else "UNEXPECTED: a SPEC §10 fact fails"
    doc.picture(qp, "quotient-pos", "Fig 18(a): the quotient along ⟨1 2⟩ (one node per vertex)")
    doc.picture(qc, "quotient-col", "Fig 18(b): the quotient along ⟨0 1⟩ (one node per face)")


def _negative_section(doc: _Doc) -> None:
    """The paper's negative examples: each rule reported with the condition the paper
    names, and what its application does to the SPEC §10 object."""
    from . import checks
    from .category import derivation_violations
    from .examples import negative

    report = doc.report
    doc.h(2, "3. Rules that break maps: the paper's negative examples (Figs 15, 16, 20, 22)")
    from .gmap import embedded_gmap_violations, gmap_violations

    doc.p(
        "Each rule below violates one condition of Theorem 1 or 2; the checker must name "
        "exactly that condition, and applying the rule to the object shows the damage "
        "(or the DPO step is refused, for a dangling deletion)."
    )
    for fname in ("fig15a", "fig15b", "fig16a", "fig16b", "fig20", "fig22a", "fig22b"):
        ex = getattr(negative, fname)()
        rep = checks.check_rule(ex.rule, dimension=ex.dimension, embeddings=ex.embeddings)
        named = sorted({v.condition for v in rep.violations})
        doc.h(3, f"Fig {ex.figure}: {ex.title}")
        ok = ex.condition in named and not rep.safe
        reasons = derivation_violations(ex.G, ex.rule, ex.match)
        if reasons:
            from . import draw
            from .category.derivation import as_match

            what = f"the DPO step is refused: {reasons[0]}"
            doc.picture(ex.rule, f"negative-{fname}-rule", f"Fig {ex.figure}: the rule")
            doc.picture(
                draw.complement(ex.rule.l, as_match(ex.rule.L, ex.G, ex.match)),
                f"negative-{fname}-refused",
                f"Fig {ex.figure}: no pushout complement — the arcs that would dangle, orange",
            )
        else:
            der = derive(ex.G, ex.rule, ex.match)
            broken = gmap_violations(der.H, ex.dimension)
            if not broken and ex.embeddings:
                broken = embedded_gmap_violations(der.H, ex.dimension, ex.embeddings)
            what = f"H is broken: {broken[0]}" if broken else "H is still valid here"
            doc.picture(der, f"negative-{fname}", f"Fig {ex.figure}: the derivation G ⇒ H")
        doc.p(
            f"The paper names **{ex.condition}**; the checker reports {', '.join(named) or 'nothing'}."
        )
        doc.p(what)
        report.verdicts[f"negative Fig {ex.figure}"] = (
            OK if ok else f"UNEXPECTED: the checker reports {named or 'nothing'}"
        )


def _check_verdicts(rules: Mapping[str, Any]) -> tuple[dict[str, str], Any]:
    """``({rule: verdict}, report)`` from :func:`gmaprewrite.checks.check_rules`."""
    from .checks import check_rules

    rep = check_rules(rules)
    return _per_rule(rep, rules), rep


def _per_rule(rep: Any, rules: Mapping[str, Any]) -> dict[str, str]:
    """One verdict per rule from a :class:`gmaprewrite.checks.Report`: ``safe``,
    ``safe, may overlap`` (Lemma 2 warns: each match is checked) or ``UNSAFE: …`` with
    the failed theorems."""
    out: dict[str, str] = {}
    for r in rep:
        if r.name not in rules:
            continue
        name = r.name
        failed = [v.label for v in r.verdicts if v.status == "fail"]
        warned = any(v.status == "warn" for v in r.verdicts)
        if failed:
            out[name] = "UNSAFE: " + ", ".join(failed)
        else:
            out[name] = "safe, may overlap" if warned else "safe"
    for name in rules:
        out.setdefault(name, "not in the report")
    return out


#: The rules the paper shows to be inconsistent (Fig 35); every other rule of
#: paper.rules is one the paper says is fine.
_PAPER_UNSAFE = {"remove_edge_inconsistent"}


def _attempt(app: Application) -> tuple[str, Any, str]:
    """Apply one library rule as the paper does: ``(outcome, application, detail)``."""
    from .schemes.instantiate import apply_scheme
    from .schemes.library import load_library

    lib = load_library()
    scheme = lib[app.rule]
    G = EXAMPLE_OBJECTS[app.obj]()
    try:
        a = apply_scheme(scheme, G, dict(app.match or {}), params=dict(app.params))
        a.result()
    except GmapRewriteError as exc:
        first = exc.violations[0] if exc.violations else None
        why = str(first) if first else exc.message
        return "refused", None, why
    return "applies", a, ""


def _first_fit(name: str, file: str) -> tuple[str, Any, str, str | None]:
    """Apply *name* at the first hook dart of a fitting built-in object."""
    from .schemes.instantiate import apply_scheme, match_from_hooks
    from .schemes.library import load_library

    scheme = load_library()[name]
    params = {p: _default_param(s) for p, s in scheme.params.items()}
    last = "no built-in object fits"
    first: str | None = None
    wanted = {e.name for e in scheme.embeddings}
    candidates = [
        v for o in _FALLBACK_OBJECTS.get(file, ["two_faces"]) for v in _VARIANTS.get(o, [o])
    ]
    objects = [(o, EXAMPLE_OBJECTS[o]()) for o in candidates]
    # maps with exactly the rule's embeddings first: a rule that adds darts cannot give
    # them values for embeddings it does not know
    objects.sort(key=lambda item: {e.name for e in item[1].embeddings} != wanted)
    for obj, G in objects:
        if G.dimension != scheme.dimension:
            continue
        hooks = list(scheme.hooks)
        if len(hooks) != 1:
            continue
        for d in G.darts:
            try:
                match_from_hooks(scheme, G, {hooks[0]: d})
            except GmapRewriteError:
                continue
            try:
                a = apply_scheme(scheme, G, {hooks[0]: d}, params=params)
                a.result()
            except GmapRewriteError as exc:
                if first is None:
                    first = f"on example:{obj} at {hooks[0]} = {d}: {exc.message}"
                continue
            return "applies", a, f"at {hooks[0]} = {d} on example:{obj}", obj
    return "refused", None, first or last, None


def _default_param(sort: str) -> Any:
    from .data import RED, Point, Vector

    return {
        "vector2D": Vector(Fraction(1, 2), 0),
        "vector3D": Vector(Fraction(1, 2), 0, 0),
        "point2D": Point(0, 0),
        "point3D": Point(0, 0, 0),
        "real": 1,
        "color": RED,
    }.get(sort, 1)


def _library_section(doc: _Doc) -> dict[str, str]:
    from .schemes.library import library_files, load_library_file

    report = doc.report
    doc.h(2, "4. The example library (SPEC §9)")
    files = {name: load_library_file(name) for name in library_files()}
    all_rules = {n: s for rules in files.values() for n, s in rules.items()}
    checks, _rep = _check_verdicts(all_rules)
    doc.p("Consistency verdicts (Theorems 1, 2, 4, Lemma 2) from `gmaprewrite.checks`.")
    doc.p(
        "Each rule is applied where the paper applies it, with the outcome the paper "
        "states; rules the paper applies nowhere in particular are applied at the first "
        "hook dart of a built-in object where they match."
    )
    by_rule: dict[str, list[str]] = {n: [] for n in all_rules}
    drawn_rules: set[str] = set()
    for app in PAPER_APPLICATIONS:
        outcome, a, why = _attempt(app)
        expected = outcome == app.expect
        label = f"{app.rule} {app.label}".strip()
        doc.h(3, f"{label} ({app.figure})")
        scheme = all_rules[app.rule]
        if scheme.doc:
            doc.p(scheme.doc)
        if app.rule not in drawn_rules:
            doc.picture(scheme, f"rule-{app.rule}", f"{app.rule}: L ← K → R")
            drawn_rules.add(app.rule)
        where = ", ".join(f"{k} ↦ {v}" for k, v in (app.match or {}).items())
        params = ", ".join(f"${k} = {v}" for k, v in app.params.items())
        doc.p(
            f"Match on `example:{app.obj}`: {where}" + (f"; parameters {params}" if params else "")
        )
        if a is not None:
            H = a.result()
            if app.squares:
                doc.picture(
                    a,
                    f"apply-{_slug(label)}-squares",
                    f"{label}: the instantiated rule over G ⇒ H, as two DPO squares",
                )
            else:
                doc.picture(H, f"apply-{_slug(label)}", f"{label}: the result H")
        else:
            doc.p(f"Refused: {why}")
        verdict = (
            f"{outcome} as the paper says"
            if expected
            else f"UNEXPECTED: {outcome} (the paper: {app.expect})" + (f" — {why}" if why else "")
        )
        report.verdicts[f"apply {label}"] = verdict if not expected else OK
        by_rule[app.rule].append(f"{app.figure}: {outcome}" + ("" if expected else " (UNEXPECTED)"))
        doc.p(f"**{verdict}**")
    # the other rules
    rest = [(f, n) for f, rules in files.items() for n in rules if not by_rule[n]]
    if rest:
        doc.h(3, "The other rules, each on a built-in object where it matches")
        rows = []
        first_of_file: set[str] = set()
        for f, n in rest:
            outcome, a, where, _obj = _first_fit(n, f)
            unsafe = checks[n].startswith("UNSAFE")
            expected = "refused" if unsafe else "applies"
            if outcome == expected:
                mark = "applied" if outcome == "applies" else "not applied, as the checker predicts"
            else:
                mark = f"UNEXPECTED: {'not applied' if outcome == 'refused' else 'applied'}"
            by_rule[n].append(
                f"{where}: {outcome}" if outcome == "applies" else f"not applied ({where})"
            )
            report.verdicts[f"apply {n}"] = OK if outcome == expected else f"{mark} ({where})"
            rows.append([f, n, where if outcome == "applies" else "—", mark])
            if f not in first_of_file and a is not None:
                first_of_file.add(f)
                doc.picture(all_rules[n], f"rule-{n}", f"{n}: L ← K → R")
                doc.picture(a.result(), f"apply-{n}", f"{n} applied {where}")
        doc.table(["file", "rule", "where", "outcome"], rows)
    # summary
    doc.h(3, "Every library rule")
    rows = []
    for f, rules in files.items():
        for n in rules:
            verdict = checks[n]
            report.rules[n] = {"file": f, "check": verdict, "application": "; ".join(by_rule[n])}
            rows.append([n, f, verdict, "; ".join(by_rule[n])])
    doc.table(["rule", "file", "check (Thm 1, 2, 4)", "application"], rows)
    for n in files.get("paper.rules", {}):
        unsafe = checks[n].startswith("UNSAFE")
        if unsafe != (n in _PAPER_UNSAFE):
            said = "unsafe (Fig 35)" if n in _PAPER_UNSAFE else "fine"
            report.verdicts[f"check {n}"] = f"UNEXPECTED: {checks[n]} (the paper: {said})"
        else:
            report.verdicts[f"check {n}"] = OK
    return checks


def _smt_section(doc: _Doc, checks: Mapping[str, str]) -> None:
    from .cli import save_counterexample
    from .schemes.library import load_library
    from .smt import Counterexample, find_counterexample, find_overlap

    report = doc.report
    doc.h(2, "5. Counterexamples and overlaps (Z3)")
    unsafe = [n for n, v in checks.items() if v.startswith("UNSAFE")]

    lib = load_library()
    if not unsafe:
        doc.p("No rule was found unsafe by the checkers (or the checkers are not available).")
    doc.p(
        "For each rule the checkers call unsafe, Z3 searches a G-map of at most 8 darts (or "
        "as many as the rule's L has nodes) and "
        "a match on which the application breaks; the model is replayed through the "
        "literal derivation and drawn. The face stretching scheme is searched for an "
        f"overlapping match (Lemma 2, Fig 40) on maps of at most {OVERLAP_BOUND} darts, "
        "preferring closed polygons: Z3 finds the triangle of Fig 40."
    )
    jobs = [(n, False) for n in unsafe] + [("face_stretch", True)]
    t0 = time.perf_counter()
    for name, overlap in jobs:
        title = f"{name}: overlap search (Lemma 2, Fig 40)" if overlap else name
        doc.h(3, title)
        key = f"smt {name}{' overlap' if overlap else ''}"
        if time.perf_counter() - t0 > SMT_BUDGET:
            doc.p(
                f"Skipped: the tour's Z3 budget of {SMT_BUDGET:.0f} s is spent; run "
                f"`gmaprewrite verify` on this rule."
            )
            report.verdicts[key] = "skipped (time budget)"
            continue
        if overlap:
            # find_overlap prefers separate closed polygons: the Fig 40 triangle (6
            # darts), not a degenerate digon that a plain overlap search may return
            bound = OVERLAP_BOUND
            result = find_overlap(lib[name], bound, timeout=10)
        else:
            # at least as many darts as L has nodes: a smaller map cannot match the rule
            bound = max(8, len(lib[name].L.nodes))
            result = find_counterexample(lib[name], max_darts=bound, timeout=10, method="bounded")
        doc.code(str(result))
        if isinstance(result, Counterexample):
            files = save_counterexample(result, report.folder / "pictures", _slug(key))
            for f in files:
                if f.suffix == ".png":
                    report.pictures.append(f)
                    rel = f.relative_to(report.folder).as_posix()
                    cap = f"{name}: counterexample {f.stem.rsplit('-', 1)[-1]}"
                    doc.md += [f"![{cap}]({rel})", "", f"*{cap}*", ""]
                    doc.html.append(_figure_html(rel, cap))
            report.verdicts[key] = "counterexample found, replayed"
            if overlap:
                from .gmap.topological import cell_counts

                cells = cell_counts(result.G, result.dimension)
                if (result.darts, cells) != (6, (3, 3, 1)):
                    report.verdicts[key] = (
                        f"UNEXPECTED: the overlap is found on a map of {result.darts} darts "
                        f"with cells {cells}, not on the triangle of Fig 40 (6 darts, "
                        "cells (3, 3, 1))"
                    )
                else:
                    doc.p(
                        "The map is the triangle of Fig 40: one face of three edges (6 "
                        "darts), the two matched edges sharing its top vertex."
                    )
        else:
            # every searched rule is unsafe on some small map: the paper's Fig 35 edge
            # removal, Fig 40's overlapping face stretching — not finding one is a bug
            report.verdicts[key] = (
                f"UNEXPECTED: no counterexample up to {bound} darts ({type(result).__name__})"
            )


def _slug(text: str) -> str:
    import re

    return re.sub(r"[^A-Za-z0-9_]+", "-", text).strip("-")


def run_tour(folder: str | Path = "tour-report") -> TourReport:
    """Run every section of the tour and write ``report.md`` and ``report.html`` (with
    ``pictures/``) into *folder*; return the :class:`TourReport`."""
    t0 = time.perf_counter()
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    report = TourReport(out, out / "report.md", out / "report.html")
    doc = _Doc(report)
    doc.h(1, "gmaprewrite tour")
    doc.p(
        "Bellet, Arnould & Le Gall (2017), *Constraint-preserving labeled graph "
        "transformations for topology-based geometric modeling*, run on its own examples."
    )
    _dpo_section(doc)
    _object_section(doc)
    _negative_section(doc)
    checks = _library_section(doc)
    _smt_section(doc, checks)
    doc.h(2, "6. Verdicts")
    doc.table(["item", "verdict"], [[k, v] for k, v in report.verdicts.items()])
    report.seconds = time.perf_counter() - t0
    doc.p(f"Written in {report.seconds:.1f} s.")
    report.report.write_text("\n".join(doc.md) + "\n", encoding="utf-8")
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>gmaprewrite tour</title><style>{_CSS}</style></head><body>\n"
        + "\n".join([*doc.html[:2], doc.toc_html(), *doc.html[2:]])
        + "\n</body></html>\n"
    )
    report.html.write_text(page, encoding="utf-8")
    return report

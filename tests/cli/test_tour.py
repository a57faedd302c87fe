"""End to end: ``gmaprewrite tour`` in a temporary folder."""

from __future__ import annotations

import contextlib
import re
from pathlib import Path

import pytest

from gmaprewrite.cli import main
from gmaprewrite.schemes.library import load_library
from gmaprewrite.tour import PAPER_APPLICATIONS
from tests.draw._spy import spy_on_pictures

PNG = b"\x89PNG\r\n\x1a\n"


#: The legibility problems of every picture the tour wrote: {file name: violations}.
LEGIBILITY: dict[str, list] = {}


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    import io

    folder = tmp_path_factory.mktemp("tour")
    out = io.StringIO()
    with contextlib.redirect_stdout(out), spy_on_pictures(LEGIBILITY):
        code = main(["tour", "--out", str(folder / "report")])
    return code, out.getvalue(), folder / "report"


def test_no_text_of_any_tour_picture_overlaps_another_or_is_cut(tour):
    """Measured with the renderer's text boxes (get_window_extent), picture by picture."""
    _, _, folder = tour
    pngs = {p.name for p in (folder / "pictures").glob("*.png")}
    assert pngs and pngs <= set(LEGIBILITY), sorted(pngs - set(LEGIBILITY))
    bad = {name: [str(v) for v in vs] for name, vs in LEGIBILITY.items() if vs}
    assert bad == {}


def _table(md: str, heading: str) -> list[list[str]]:
    part = md.split(heading, 1)[1]
    rows = []
    for line in part.splitlines()[1:]:
        if not line.startswith("|"):
            if rows:
                break
            continue
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        rows.append(cells)
    return rows[2:]  # header and rule line


def test_tour_prints_where_the_report_is(tour):
    code, out, folder = tour
    assert code == 0, [ln for ln in out.splitlines() if "UNEXPECTED" in ln]
    assert f"report written to {folder / 'report.md'}" in out
    assert (folder / "report.md").exists() and (folder / "report.html").exists()


def test_report_lists_every_library_rule_with_its_verdict(tour):
    _, _, folder = tour
    md = (folder / "report.md").read_text(encoding="utf-8")
    rows = _table(md, "### Every library rule")
    listed = {r[0]: r for r in rows}
    assert set(listed) == set(load_library())
    for name, (_, _file, verdict, application) in listed.items():
        assert verdict, name
        assert re.match(r"(safe|UNSAFE)", verdict), (name, verdict)
        assert application, name
    assert listed["remove_edge_inconsistent"][2].startswith("UNSAFE")
    unsafe = {n for n, r in listed.items() if r[2].startswith("UNSAFE")}
    assert unsafe == {"remove_edge_inconsistent"}


def test_every_picture_exists_and_is_a_valid_image(tour):
    _, _, folder = tour
    md = (folder / "report.md").read_text(encoding="utf-8")
    html = (folder / "report.html").read_text(encoding="utf-8")
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    srcs = re.findall(r'<img src="([^"]+)"', html)
    assert links and sorted(set(links)) == sorted(set(srcs))
    for rel in links:
        p = folder / rel
        assert p.exists(), rel
        _assert_decodes_as_a_picture(p)
    assert len(links) >= 25


def _assert_decodes_as_a_picture(p: Path) -> None:
    """The file decodes as an image of a non-trivial size, with something drawn on it."""
    if p.read_bytes()[:8] == PNG:
        import matplotlib.image
        import numpy as np

        img = matplotlib.image.imread(p)
        h, w = img.shape[:2]
        assert h >= 100 and w >= 100, (p.name, img.shape)
        flat = img.reshape(h * w, -1)
        assert len(np.unique(flat, axis=0)) > 2, f"{p.name}: a blank picture"
        return
    import xml.etree.ElementTree as ET

    root = ET.parse(p).getroot()  # raises on a broken SVG
    assert root.tag.endswith("svg"), (p.name, root.tag)

    def size(attr: str) -> float:
        text = root.get(attr, "0")
        return float(re.sub(r"[a-z%]+$", "", text))

    assert size("width") >= 100 and size("height") >= 100, (p.name, root.attrib)
    drawn = [e for e in root.iter() if e.tag.rsplit("}", 1)[-1] in ("path", "line", "use")]
    assert len(drawn) >= 5, f"{p.name}: an empty drawing"


def test_the_paper_applications_happen_as_the_paper_says(tour):
    _, _, folder = tour
    md = (folder / "report.md").read_text(encoding="utf-8")
    verdicts = {r[0]: r[1] for r in _table(md, "## 6. Verdicts")}
    for item in ("fig7", "fig8", "fig10", "spec-object"):
        assert verdicts[item] == "ok"
    for app in PAPER_APPLICATIONS:
        label = f"apply {app.rule} {app.label}".strip()
        assert verdicts[label] == "ok", (label, verdicts[label])
    for name in ("remove_edge_same_color", "remove_edge_inconsistent"):
        assert f"### {name}" in md


def test_the_report_shows_the_squares_of_the_edge_removal(tour):
    _, _, folder = tour
    assert (folder / "pictures" / "apply-remove_edge-squares.png").exists()
    assert (folder / "pictures" / "two-faces.png").exists()
    assert (folder / "pictures" / "quotient-pos.png").exists()


def test_nothing_unexpected_and_z3_finds_the_paper_counterexamples(tour):
    code, out, _ = tour
    assert code == 0 and "UNEXPECTED" not in out
    lines = {
        ln.split()[1] + (" overlap" if "overlap" in ln.split()[2] else ""): ln
        for ln in out.splitlines()
        if ln.startswith("smt ")
    }
    assert "counterexample found, replayed" in lines["remove_edge_inconsistent"]
    assert "counterexample found, replayed" in lines["face_stretch overlap"]


def test_the_overlap_counterexample_is_the_fig40_triangle(tour):
    """Lemma 2, Fig 40: face stretching matched on two edges of the triangle sharing its
    top vertex — one face of three edges, 6 darts (not a degenerate 4-dart digon)."""
    from gmaprewrite.gmap import io as gio
    from gmaprewrite.gmap.topological import cell_counts

    _, _, folder = tour
    md = (folder / "report.md").read_text(encoding="utf-8")
    part = md.split("### face_stretch: overlap search (Lemma 2, Fig 40)", 1)[1].split("\n## ", 1)[0]
    assert "a 2-G-map of 6 darts" in part and "Lemma 2 non-overlap" in part
    M = gio.read(folder / "pictures" / "smt-face_stretch-overlap-counterexample.gmap")
    G = M.to_graph()
    assert len(M) == 6 and cell_counts(G, 2) == (3, 3, 1)
    assert M.is_orientable() and not M.is_closed()  # one triangle face, its border free
    # the counterexample's positions are in the file: three vertices, three values
    assert [e.name for e in M.embeddings] == ["pos"]
    assert len({lab["pos"] for _, lab in G.node_items()}) == 3
    png = folder / "pictures" / "smt-face_stretch-overlap-counterexample-G.png"
    _assert_decodes_as_a_picture(png)


def test_default_folder(tmp_path, monkeypatch, capsys):
    from gmaprewrite.cli import build_parser

    args = build_parser().parse_args(["tour"])
    assert Path(args.out) == Path("tour-report")

"""End to end: ``gmaprewrite tour`` in a temporary folder."""

from __future__ import annotations

import contextlib
import re
import shutil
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


# -- the HTML report in a real browser --------------------------------------------------------------------
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--force-device-scale-factor=1",
]
#: Appended to a copy of the page: once everything loaded, what the test checks.
CHECK_JS = """<script>
window.addEventListener('load', function () {
  var W = document.documentElement.clientWidth;
  var imgs = Array.prototype.slice.call(document.images);
  var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); })
                   .map(function (i) { return i.getAttribute('src'); });
  var wide = Array.prototype.slice.call(document.body.querySelectorAll('*')).filter(function (e) {
    var r = e.getBoundingClientRect(); return r.width > 0 && (r.right > W + 1 || r.left < -1);
  }).map(function (e) {
    return e.tagName + ': ' + (e.getAttribute('src') || e.textContent || '').slice(0, 60);
  });
  var out = document.createElement('pre'); out.id = 'gmaprewrite-check';
  out.textContent = JSON.stringify({width: W, scrollWidth: document.documentElement.scrollWidth,
    images: imgs.length, broken: broken, wide: wide.slice(0, 20),
    toc: document.querySelectorAll('nav.toc a').length,
    enlarge: document.querySelectorAll('figure a[target=_blank] > img').length});
  document.body.appendChild(out);
});
</script>"""


def _chromium(page: Path, *extra: str, width: int = 1100, height: int = 1400):
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as profile:
        cmd = [
            CHROMIUM,
            *FLAGS,
            f"--user-data-dir={profile}",
            f"--window-size={width},{height}",
            "--virtual-time-budget=15000",
            *extra,
            page.as_uri(),
        ]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def _measure(page: Path, width: int) -> dict:
    import html as html_lib
    import json

    probe = page.with_name(f"probe-{width}-{page.name}")
    probe.write_text(
        page.read_text(encoding="utf-8").replace("</body>", CHECK_JS + "</body>"), encoding="utf-8"
    )
    run = _chromium(probe, "--dump-dom", width=width)
    m = re.search(r'<pre id="gmaprewrite-check">(.*?)</pre>', run.stdout, re.S)
    assert m, f"chromium gave no result (exit {run.returncode}): {run.stderr[-800:]}"
    return json.loads(html_lib.unescape(m.group(1)))


@pytest.mark.skipif(CHROMIUM is None, reason="no chromium on this machine (apt-get install chromium)")
def test_the_html_report_in_headless_chromium(tour):
    """Every picture loads (naturalWidth > 0), nothing is wider than the page (at a
    desktop and at a phone width), the table of contents and click-to-enlarge links
    are there; a screenshot is saved beside the report."""
    _, _, folder = tour
    n_pictures = len(re.findall(r"<img ", (folder / "report.html").read_text(encoding="utf-8")))
    for width in (1100, 420):
        got = _measure(folder / "report.html", width)
        assert got["images"] == n_pictures >= 25
        assert got["broken"] == [], got["broken"]
        assert got["wide"] == [] and got["scrollWidth"] <= got["width"], (width, got)
        assert got["toc"] >= 20 and got["enlarge"] == n_pictures
    shot = folder / "screenshot.png"
    run = _chromium(folder / "report.html", f"--screenshot={shot}")
    assert run.returncode == 0 and shot.exists(), run.stderr[-800:]
    _assert_decodes_as_a_picture(shot)


@pytest.mark.skipif(CHROMIUM is None, reason="no chromium on this machine (apt-get install chromium)")
def test_the_browser_check_sees_a_broken_image_and_a_wide_element(tmp_path):
    """The measurement itself can fail: a missing picture and a too-wide box are seen."""
    page = tmp_path / "bad.html"
    page.write_text(
        '<!DOCTYPE html><html><body><img src="missing.png">'
        '<div style="width:3000px">too wide</div></body></html>',
        encoding="utf-8",
    )
    got = _measure(page, 800)
    assert got["broken"] == ["missing.png"]
    assert any(w.startswith("DIV") for w in got["wide"]) and got["scrollWidth"] > got["width"]

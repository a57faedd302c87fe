"""Every code block of README.md, docs/*.md and docs/notebooks/*.ipynb runs (the docs cannot rot).

- ```` ```pycon ```` blocks are doctests (output checked, ELLIPSIS and NORMALIZE_WHITESPACE);
- ```` ```python ```` blocks are executed; the blocks of one page share one namespace,
  in order, in a temporary folder (pictures a page writes land there);
- ```` ```console ```` blocks: each ``$ gmaprewrite …`` line runs the command line in that
  folder; the exit code must be 0, or the one written as ``# exit N`` at the end;
- every block runs: nothing is skipped (the solver and the checkers are part of the
  library, so a page cannot pass while they are broken);
- notebooks: executed by a kernel (nbclient); the committed copies hold their outputs.

``GMAPREWRITE_UPDATE_DOC_PICTURES=1 python -m pytest tests/docs`` copies the pictures
the pages write into ``docs/pictures/`` (the images the pages show).
"""

from __future__ import annotations

import doctest
import os
import re
import shlex
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]
NOTEBOOKS = sorted((DOCS / "notebooks").glob("*.ipynb"))
FENCE = re.compile(r"^```([a-z]*)[^\n]*\n(.*?)^```\s*$", re.S | re.M)


def blocks(text: str) -> list[tuple[str, str, int]]:
    """``(language, code, line)`` of every fenced block."""
    out = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        out.append((m.group(1), m.group(2), line))
    return out


def run_page(path: Path, workdir: Path) -> int:
    """Run every block of a page; return how many ran."""
    from gmaprewrite.cli import main

    text = path.read_text(encoding="utf-8")
    globs: dict = {"__name__": f"docs_{path.stem}"}
    ran = 0
    parser = doctest.DocTestParser()
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    for lang, code, line in blocks(text):
        if lang not in ("python", "pycon", "console"):
            continue
        where = f"{path.name}:{line}"
        if lang == "python":
            exec(compile(code, where, "exec"), globs)
        elif lang == "pycon":
            test = parser.get_doctest(code, globs, where, str(path), line)
            runner = doctest.DocTestRunner(optionflags=flags)
            runner.run(test, clear_globs=False)
            globs.update(test.globs)
            assert runner.failures == 0, (
                f"{where}: {runner.failures} doctest failure(s), see output"
            )
        else:
            for cmd in code.splitlines():
                if not cmd.startswith("$ gmaprewrite"):
                    continue
                argv = cmd[2:]
                want = 0
                m = re.search(r"#\s*exit\s+(\d+)\s*$", argv)
                if m:
                    want = int(m.group(1))
                    argv = argv[: m.start()]
                args = shlex.split(argv)[1:]
                got = main(args)
                assert got == want, f"{where}: `{argv.strip()}` exited {got}, the page says {want}"
        ran += 1
    return ran


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_page_code_runs(page, tmp_path, monkeypatch, capsys):
    """Every block runs, and every picture the page writes is legible (no two texts
    overlap, none is cut short or leaves the picture: measured by the renderer)."""
    from tests.draw._spy import spy_on_pictures

    monkeypatch.chdir(tmp_path)
    found: dict = {}
    with spy_on_pictures(found):
        ran = run_page(page, tmp_path)
    bad = {name: [str(v) for v in vs] for name, vs in found.items() if vs}
    assert bad == {}, f"{page.name}: illegible pictures"
    if page.name != "index.md":
        assert ran > 0, f"{page.name} has no runnable block"
    if os.environ.get("GMAPREWRITE_UPDATE_DOC_PICTURES") and (tmp_path / "pictures").exists():
        dest = DOCS / "pictures"
        dest.mkdir(exist_ok=True)
        for f in (tmp_path / "pictures").iterdir():
            shutil.copy(f, dest / f.name)


def test_pictures_the_pages_show_exist():
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for rel in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text):
            target = (page.parent / rel).resolve()
            assert target.exists(), f"{page.name} shows {rel}, which is not in the repository"


def test_pages_link_to_existing_pages():
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for rel in re.findall(r"\]\(([^)#:]+\.(?:md|ipynb))\)", text):
            assert (page.parent / rel).exists(), f"{page.name} links to missing {rel}"


def _nbclient():
    """nbclient and a Python kernel: the test extra has them; CI must."""
    if os.environ.get("CI"):
        import nbclient
    else:  # a development venv made before the notebook packages joined the test extra
        nbclient = pytest.importorskip("nbclient", reason="pip install -e '.[test]'")
        pytest.importorskip("ipykernel", reason="pip install -e '.[test]'")
    return nbclient


def _kinds(cell) -> list[str]:
    """The kinds of output of a code cell (stream, error, image/png, text/plain...).

    Consecutive writes to one stream count once: a kernel splits a cell's printed text
    into as many stream messages as it happened to flush (timing, not content), so
    ``print(a); slow(); print(b)`` gives one or two ``stream`` outputs from run to run.
    """
    out = []
    last_stream = None
    for o in cell.get("outputs", []):
        if o["output_type"] == "stream":
            if last_stream != o.get("name"):
                out.append("stream")
            last_stream = o.get("name")
            continue
        last_stream = None
        if o["output_type"] == "error":
            out.append(o["output_type"])
        else:
            out += sorted(o.get("data", {}))
    return out


def _slim(book) -> None:
    """Keep one picture per output (PNG) so that committed notebooks stay small."""
    for cell in book.cells:
        for o in cell.get("outputs", []):
            data = o.get("data", {})
            if "image/png" in data:
                data.pop("image/svg+xml", None)


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_runs_with_its_stored_outputs(nb, tmp_path):
    """Executed by a real kernel (nbclient): every cell runs, every picture is a PNG
    drawn inline, and the committed notebook holds the outputs the run produces
    (``GMAPREWRITE_UPDATE_NOTEBOOKS=1`` writes the executed notebooks back)."""
    nbclient = _nbclient()
    import nbformat

    stored = nbformat.read(nb, as_version=4)
    book = nbformat.read(nb, as_version=4)
    client = nbclient.NotebookClient(
        book, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()  # raises CellExecutionError, naming the cell, when one fails
    _slim(book)
    fresh = [c for c in book.cells if c.cell_type == "code"]
    assert fresh and any("image/png" in _kinds(c) for c in fresh), "no picture drawn inline"
    for c in fresh:
        assert "error" not in _kinds(c)
        for o in c.outputs:
            data = o.get("data", {})
            if str(data.get("text/plain", "")).startswith(("<Figure", "<Picture")):
                assert "image/png" in data, "a figure displayed as text, not as a picture"
    if os.environ.get("GMAPREWRITE_UPDATE_NOTEBOOKS"):
        nbformat.write(book, nb)
        return
    old = [c for c in stored.cells if c.cell_type == "code"]
    assert [c.source for c in old] == [c.source for c in fresh]
    for k, (a, b) in enumerate(zip(old, fresh)):
        assert _kinds(a) == _kinds(b), (
            f"{nb.name} cell {k}: stored outputs {_kinds(a)}, a run gives {_kinds(b)}; "
            "re-run with GMAPREWRITE_UPDATE_NOTEBOOKS=1"
        )


def test_kinds_counts_one_stream_split_by_the_kernel_once():
    """The CI failure of stop 22: a run flushed two prints as one message, the stored
    notebook had two; both are one ``stream`` (stdout) followed by what comes next."""

    def out(*os):
        return {"outputs": list(os)}

    so = {"output_type": "stream", "name": "stdout", "text": "a\n"}
    se = {"output_type": "stream", "name": "stderr", "text": "w\n"}
    png = {"output_type": "display_data", "data": {"image/png": "", "text/plain": ""}}
    assert _kinds(out(so, so)) == _kinds(out(so)) == ["stream"]
    assert _kinds(out(so, se)) == ["stream", "stream"]
    assert _kinds(out(so, png, so)) == ["stream", "image/png", "text/plain", "stream"]

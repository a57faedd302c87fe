"""Every page leads with the front door: the first code block of README.md, of each
docs/*.md page and of each notebook that imports gmaprewrite imports it as ``import
gmaprewrite as gr`` and nothing else of the package (deep names stay, as the layers'
API, in later blocks)."""

from __future__ import annotations

import json
import re

import pytest

from .test_docs import NOTEBOOKS, PAGES, blocks

#: pages whose subject is outside the library's front door: the census runs the proofs/
#: package (outside the library) on the campaign runner; its first block imports those
EXEMPT = {"census.md": ["from gmaprewrite.smt.campaign import run_campaign"]}
IMPORT = re.compile(
    r"^(?:>>> |\.\.\. )?\s*(from gmaprewrite\S* import .*|import gmaprewrite\S*.*)$", re.M
)


def _first_import_block(text: str) -> list[str] | None:
    for lang, code, _line in blocks(text):
        if lang not in ("python", "pycon"):
            continue
        found = IMPORT.findall(code)
        if found:
            return [f.strip() for f in found]
    return None


@pytest.mark.parametrize("page", [p for p in PAGES if p.name not in EXEMPT], ids=lambda p: p.name)
def test_the_first_example_imports_the_front_door_only(page):
    imports = _first_import_block(page.read_text(encoding="utf-8"))
    if imports is None:
        return  # no Python example on this page (index, cli)
    assert imports == ["import gmaprewrite as gr"], (page.name, imports)


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=lambda p: p.name)
def test_the_first_notebook_cell_imports_the_front_door_only(nb):
    cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
    code = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    first = next(found for src in code if (found := IMPORT.findall(src)))
    assert [f.strip() for f in first] == ["import gmaprewrite as gr"], nb.name


@pytest.mark.parametrize("name", sorted(EXEMPT))
def test_the_exempt_pages_are_about_what_they_say(name):
    page = next(p for p in PAGES if p.name == name)
    assert _first_import_block(page.read_text(encoding="utf-8")) == EXEMPT[name]


def test_the_check_reads_imports():
    text = (
        "```pycon\n>>> from gmaprewrite.category import Graph\n>>> import gmaprewrite as gr\n```\n"
    )
    assert _first_import_block(text) == [
        "from gmaprewrite.category import Graph",
        "import gmaprewrite as gr",
    ]

"""Issue 13: no module outside ``gmaprewrite/gmap/`` reads or writes a private
attribute of the store (:class:`GMap`'s underscored slots and methods, its private
column class), generated sources included.  The raw arrays reach fast writers through
the one low-level view :meth:`GMap.lowlevel`.

The test walks the AST of every module of the package outside ``gmap/``, and of the
sources generated at run time (the engine's straight-line appliers for every library
rule scheme and for the shape plans of the library's orbit rules).  ``self.x`` / ``cls.x`` inside another class are that class's
own attributes and are not flagged.
"""

from __future__ import annotations

import ast
import contextlib
from pathlib import Path

import gmaprewrite
from gmaprewrite.data import Vector
from gmaprewrite.engine import Engine
from gmaprewrite.engine import core as core_mod
from gmaprewrite.engine import fast as fast_mod
from gmaprewrite.engine import jit as jit_mod
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.store import GMap
from gmaprewrite.orbitrules import apply, load_orbit_library
from gmaprewrite.schemes.library import load_library

from ..engine._kit import PALETTE_FLOAT, colour_faces

ROOT = Path(gmaprewrite.__file__).parent

#: The store's private members: underscored slots and class attributes (not dunders).
PRIVATE = {
    n
    for n in (*GMap.__slots__, *vars(GMap))
    if n.startswith("_") and not (n.startswith("__") and n.endswith("__"))
} | {"_Column"}


def violations(tree: ast.AST, where: str) -> list[str]:
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr in PRIVATE:
            v = node.value
            if isinstance(v, ast.Name) and v.id in ("self", "cls"):
                continue
            out.append(f"{where}:{node.lineno}: .{node.attr}")
        elif isinstance(node, ast.ImportFrom) and node.module and "gmap" in node.module:
            out += [
                f"{where}:{node.lineno}: import {a.name}" for a in node.names if a.name in PRIVATE
            ]
    return out


def test_the_private_set_is_the_stores():
    assert {"_alpha", "_alive", "_size", "_free", "_count", "_cols", "_touch"} <= PRIVATE
    assert "lowlevel" not in PRIVATE and "transaction" not in PRIVATE


def test_no_module_outside_gmap_touches_the_stores_privates():
    found = []
    for p in sorted(ROOT.rglob("*.py")):
        rel = p.relative_to(ROOT)
        if rel.parts[0] == "gmap":
            continue
        found += violations(ast.parse(p.read_text(encoding="utf-8")), str(rel))
    assert found == [], "\n".join(found)


def test_the_check_finds_a_private_access():
    tree = ast.parse("def f(M):\n    M._alpha[0, 1] = 2\n    self._size = 3\n")
    assert violations(tree, "x") == ["x:2: ._alpha"]


def generated_sources(monkeypatch) -> list[tuple[str, str]]:
    sources: list[tuple[str, str]] = []

    def capture(src, fname, *a, **k):
        sources.append((fname, src))
        return compile(src, fname, *a, **k)

    monkeypatch.setattr(fast_mod, "compile", capture, raising=False)
    bound = []  # every bound rule given a generated applier: its compiled tier's sources too
    real_build = core_mod.build_fast

    def build(b, M, helpers):
        f = real_build(b, M, helpers)
        if f is not None:
            bound.append((b, M))
        return f

    monkeypatch.setattr(core_mod, "build_fast", build)
    # the bound plans shared by every engine are cached process-wide: start from an empty
    # cache, so that the orbit rules' shape plans below are generated here even when
    # earlier tests applied the same rules (the test passed only when run first)
    monkeypatch.setattr(core_mod, "_SHARED", {})
    for rule in load_library().values():
        M = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
        with contextlib.suppress(GmapRewriteError):
            Engine(M).bind(rule)
    olib = load_orbit_library()
    for name in ("triangulate", "extrude_face", "collapse_edge", "insert_vertex", "cone_face"):
        rule = olib[name]
        params = {"v": Vector(1, 2)}
        for _ in range(3):  # generated from the second use of a shape
            M = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
            with contextlib.suppress(GmapRewriteError):
                apply(rule, M, 0, params if rule.params else None)
    for b, M in bound:  # the numba tier's wrapper and kernel (generated, not compiled here)
        g = jit_mod._KernelGen(b, M)
        with contextlib.suppress(fast_mod._NoInline):
            src = g.build()
            sources.append((f"<engine compiled tier of {b.plan.name!r}>", src))
            sources.append((f"<engine kernel of {b.plan.name!r}>", g.kernel_src))
    return sources


def test_generated_sources_touch_no_private_of_the_store(monkeypatch):
    sources = generated_sources(monkeypatch)
    kinds = {f.split(" ")[0] for f, _ in sources}
    assert "<engine" in kinds, kinds
    # orbit rules run on engine plans: their appliers are generated there too
    assert any("_unfolded" in f for f, _ in sources), [f for f, _ in sources][:5]
    # the compiled tier's sources, of rule schemes and of orbit rules' shape plans
    kernels = [f for f, _ in sources if f.startswith("<engine kernel")]
    assert any("_unfolded" in f for f in kernels) and len(kernels) > 5, kernels
    found = []
    for fname, src in sources:
        found += violations(ast.parse(src), fname)
    assert found == [], "\n".join(found[:20])

"""Shared helpers for the orbit-rule tests: literal versus direct application."""

from __future__ import annotations

from typing import Any

import numpy as np

from gmaprewrite.data.paper import Vector
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.orbitrules import apply, apply_unfolded, load_orbit_library

LIB = load_orbit_library()
#: Library rules applied at one hook orbit (2D), and rules on a whole component.
LOCAL_2D = [
    "triangulate",
    "triangulate_color",
    "cone_face",
    "extrude_face",
    "insert_vertex",
    "collapse_edge",
    "sew_a0",
    "sew_a1",
    "sew_a2",
    "unsew_a0",
    "unsew_a1",
    "unsew_a2",
]
WHOLE_2D = ["catmull_clark", "doo_sabin", "loop_subdivision", "dual", "duplicate"]
EMB = ["pos: <1 2> -> point2D", "col: <0 1> -> color"]


def params_for(rule: Any, dim: str = "2D", exact: bool = True) -> dict[str, Any] | None:
    """The rule's vector parameter (exact integers, or floats that exercise rounding)."""
    if not rule.params:
        return None
    if exact:
        return {"v": Vector(1, 2) if dim == "2D" else Vector(1, 2, 3)}
    return {"v": Vector(0.25, -1.5) if dim == "2D" else Vector(0.25, -1.5, 0.1)}


def literal(M: GMap) -> GMapGraph:
    """The literal embedded G-map of a store."""
    return GMapGraph(M.to_graph(), M.n, M.embeddings)


def both(rule: Any, M: GMap, hooks: Any, params: Any = None) -> tuple[Any, Any]:
    """Apply *rule* literally (unfold + DPO) and directly (engine) on copies of *M*.

    Returns ``(literal result or exception, direct result or exception)``; results are
    stores.  Names of darts are the literal map's node ids.
    """
    lit = unfolded_result(rule, M, hooks, params)
    D = M.copy()
    try:
        apply(rule, D, hooks, params, vectorise=False)
        direct: Any = D
    except GmapRewriteError as exc:
        direct = exc
    return lit, direct


def unfolded_result(rule: Any, M: GMap, hooks: Any, params: Any = None) -> Any:
    """The literal application (unfold + DPO) of *rule* on *M* as a store, or the
    exception."""
    G = literal(M)
    try:
        app = apply_unfolded(rule, G, _names(M, hooks), params)
        H = app.result(total=False)
        return GMap.from_graph(H.graph, H.dimension, H.embeddings)
    except GmapRewriteError as exc:
        return exc


def _names(M: GMap, hooks: Any) -> Any:
    if isinstance(hooks, dict):
        return {k: M.name(v) for k, v in hooks.items()}
    if isinstance(hooks, (list, tuple)):
        return [M.name(v) for v in hooks]
    return M.name(hooks)


def same_map(a: GMap, b: GMap) -> bool:
    """Isomorphic, values compared exactly."""
    return is_isomorphic(a.compacted()[0], b.compacted()[0])


def positions(M: GMap, scale: float = 1.0) -> set[tuple[float, ...]]:
    """The set of vertex positions, rounded."""
    out = set()
    for r in M.representatives(M.embedding("pos").orbit).tolist():
        p = M.label(r, "pos")
        out.add(tuple(round(float(c) * scale, 6) for c in p.coords))
    return out


def is_embedded(M: GMap) -> bool:
    """A valid embedded G-map (Def 4 and Def 5, every embedding total)."""
    return not M.validate()


__all__ = ["both", "is_embedded", "literal", "np", "positions", "same_map", "unfolded_result"]

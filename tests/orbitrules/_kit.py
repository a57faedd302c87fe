"""Shared helpers for the orbit-rule tests: literal versus direct application."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

import numpy as np

from gmaprewrite.data.paper import Point, Vector
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.build import cube, disjoint_union
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.orbitrules import (
    OrbitRule,
    apply,
    apply_unfolded,
    load_orbit_library,
    load_orules,
)
from gmaprewrite.orbitrules import plans as plans_mod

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


@contextlib.contextmanager
def numpy_path() -> Iterator[None]:
    """Force the numpy path of :mod:`gmaprewrite.orbitrules.engine` (no shape plans)."""
    old = plans_mod.LIMIT
    plans_mod.LIMIT = 0
    try:
        yield
    finally:
        plans_mod.LIMIT = old


def jittered(M: GMap, seed: int = 1) -> GMap:
    """Move every vertex of *M* by a normal draw (σ = 0.1, float positions); returns *M*."""
    rng = np.random.default_rng(seed)
    for r in M.representatives(M.embedding("pos").orbit).tolist():
        p = M.label(r, "pos")
        M.set_orbit_label(r, "pos", Point(*[float(c) + rng.normal() * 0.1 for c in p.coords]))
    return M


def cubes_row(k: int) -> GMap:
    """*k* unit 3-cubes in a row along x (cube c shifted by c), not sewn."""
    parts = []
    for c in range(k):
        C = cube(dim=3)
        d, _ = C.values("pos")
        C.set_values(np.arange(len(C)), "pos", d.T + np.array([float(c), 0, 0]))
        parts.append(C)
    return disjoint_union(*parts)


def sewing_pairs(M: GMap, k: int) -> list[tuple[int, int]]:
    """Hook pairs of :func:`cubes_row` (*k* cubes) sewing cube c's face x = c + 1 to
    cube c + 1's face x = c + 1 (the same flag: vertex, edge and face positions)."""
    n = 48

    def key(d: int) -> tuple[Any, ...]:
        p = M.label(d, "pos")
        q = M.label(M.alpha(d, 0), "pos")
        r = M.label(M.alpha(M.alpha(d, 1), 0), "pos")
        return (p.coords, q.coords, r.coords)

    first = next(
        d
        for d in range(n)
        if M.label(d, "pos").x == 1
        and M.label(M.alpha(d, 0), "pos").x == 1
        and M.label(M.alpha(M.alpha(d, 1), 0), "pos").x == 1
    )
    pairs = []
    for c in range(k - 1):
        a = first + n * c
        ka = key(a)
        b = next(e for e in range(n * (c + 1), n * (c + 2)) if key(e) == ka)
        pairs.append((a, b))
    return pairs


def inconsistent_rule() -> OrbitRule:
    """An orbit rule whose R node n0 keeps L's ``pos`` while n1, 0-linked to it, is new
    and unlabelled: inconsistent, so only ``unsafe=True`` applies it (and the clash found
    after the rewrite must be undone)."""
    text = (
        "dimension 2\nembedding pos: <1 2> -> point2D\n"
        "rule r\n orbit <0 2>\n L:\n  n0 <0 2>\n R:\n  n0 <_ 2> [pos = n0.pos]\n  n1 <1 2>\n"
        "  n0 -0- n1\nend"
    )
    return next(iter(load_orules(text).values()))


__all__ = [
    "both",
    "cubes_row",
    "inconsistent_rule",
    "is_embedded",
    "jittered",
    "literal",
    "np",
    "numpy_path",
    "positions",
    "same_map",
    "sewing_pairs",
    "unfolded_result",
]

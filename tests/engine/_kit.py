"""Test kit for the engine: maps with the paper's embeddings, literal comparison,
bit-exact snapshots of a store."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from gmaprewrite.data import BLUE, GREEN, RED, YELLOW, Color, Point, Vector
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.build import grid_quads, grid_triangles, polygon
from gmaprewrite.gmap.orbit_type import Embedding
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.schemes.instantiate import apply_scheme

POS = Embedding.parse("pos: <1 2> -> point2D")
COL = Embedding.parse("col: <0 1> -> color")
SPRING_EMBS = tuple(
    Embedding.parse(t)
    for t in (
        "m: <1 2> -> real",
        "F: <1 2> -> vector2D",
        "k: <0 2> -> real",
        "l0: <0 2> -> real",
        "ks: <0 1> -> real",
        "ls: <0 1> -> real",
        "kc: <1> -> real",
        "lc: <1> -> real",
        "kb: <2> -> real",
        "lb: <2> -> real",
    )
)
PALETTE_EXACT = [YELLOW, BLUE, RED, GREEN, Color(Fraction(1, 2), 0, 1)]
PALETTE_FLOAT = [
    Color(1.0, 1.0, 0.0),
    Color(0.0, 0.0, 1.0),
    Color(0.25, 0.5, 0.75),
    Color(1.0, 0.0, 0.0),
]


def snapshot(M: GMap) -> dict[str, Any]:
    """Every stored array and list, bit for bit (used slots; capacity may differ)."""
    hw = M._size
    out: dict[str, Any] = {
        "n": M.n,
        "size": hw,
        "count": M._count,
        "free": list(M._free),
        "alpha": M._alpha[:, :hw].copy(),
        "alive": M._alive[:hw].copy(),
        "names": None if M._names is None else list(M._names[:hw]),
        "index": None if M._index is None else dict(M._index),
        "cols": {},
    }
    for k, c in M._cols.items():
        data = c.data[..., :hw]
        out["cols"][k] = (
            c.codec.name if c.codec else None,
            c.mask[:hw].copy(),
            data.copy() if c.codec else list(data),
        )
    return out


def same_snapshot(a: dict[str, Any], b: dict[str, Any]) -> bool:
    if set(a) != set(b):
        return False
    for k in a:
        x, y = a[k], b[k]
        if k == "cols":
            if set(x) != set(y):
                return False
            for name in x:
                cx, cy = x[name], y[name]
                if cx[0] != cy[0] or not np.array_equal(cx[1], cy[1]):
                    return False
                if cx[0] is None:
                    if len(cx[2]) != len(cy[2]) or any(
                        (u is not v) and (u != v or type(u) is not type(v))
                        for u, v in zip(cx[2], cy[2])
                    ):
                        return False
                elif cx[2].tobytes() != cy[2].tobytes():
                    return False
        elif isinstance(x, np.ndarray):
            if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
                return False
        elif x != y:
            return False
    return True


def colour_faces(M: GMap, palette: list[Color], seed: int = 0) -> GMap:
    rng = np.random.default_rng(seed)
    if "col" not in M._cols:
        M.add_embedding(COL)
    for r in M.representatives("<0 1>").tolist():
        M.set_orbit_label(r, "col", palette[int(rng.integers(len(palette)))])
    return M


def flatten_positions(M: GMap) -> GMap:
    """A map with ``pos: point3D`` gets ``pos: point2D`` (x, y): the paper's 2D rules
    read and write 2D points, and the store refuses a 2D point in a point3D embedding."""
    e = M.embedding("pos")
    if e.sort != "point3D":
        return M
    reps = M.representatives(e.orbit).tolist()
    xy = [M.label(r, "pos").coords[:2] for r in reps]
    M.remove_embedding("pos")
    M.add_embedding(f"pos: {e.orbit.ascii()} -> point2D")
    for r, c in zip(reps, xy):
        M.set_orbit_label(r, "pos", Point(*c))
    return M


def jitter_positions(M: GMap, seed: int = 0, exact: bool = False) -> GMap:
    """Move every vertex a little (so no two vertices coincide and springs are loaded)."""
    rng = np.random.default_rng(seed)
    for r in M.representatives("<1 2>").tolist():
        p = M.label(r, "pos")
        # the point keeps its dimension (a point3D embedding holds 3D points only)
        if exact:
            q = Point(int(rng.integers(-20, 20)), Fraction(int(rng.integers(0, 7)), 2))
            xy = (q.x + round(p.x * 50), q.y + round(p.y * 50))
            q = Point(*xy, *(round(z * 50) for z in p.coords[2:]))
        else:
            q = Point(*(c + float(rng.uniform(-0.2, 0.2)) for c in p.coords))
        M.set_orbit_label(r, "pos", q)
    return M


def spring_map(M: GMap, seed: int = 0) -> GMap:
    rng = np.random.default_rng(seed)
    for e in SPRING_EMBS:
        M.add_embedding(e)
    for r in M.representatives("<1 2>").tolist():
        M.set_orbit_label(r, "m", float(rng.integers(1, 3)))
        M.set_orbit_label(r, "F", Vector(0.0, 0.0))
    for o, stiff, rest in (
        ("<0 2>", "k", "l0"),
        ("<0 1>", "ks", "ls"),
        ("<1>", "kc", "lc"),
        ("<2>", "kb", "lb"),
    ):
        for r in M.representatives(o).tolist():
            M.set_orbit_label(r, stiff, float(rng.integers(1, 4)))
            M.set_orbit_label(r, rest, float(rng.choice([0.9, 1.0, 1.1])))
    return jitter_positions(M, seed)


def small_maps(seed: int = 0, exact: bool = False) -> list[GMap]:
    pal = PALETTE_EXACT if exact else PALETTE_FLOAT
    maps = [
        polygon(3),
        polygon(4),
        polygon(5),
        grid_quads(2, 2),
        grid_quads(3, 2),
        grid_triangles(2, 2),
        grid_quads(2, 2, wrap=(True, False)),
    ]
    return [
        colour_faces(jitter_positions(M, seed + k, exact), pal, seed + k)
        for k, M in enumerate(maps)
    ]


def literal(M: GMap) -> GMapGraph:
    return GMapGraph(M.to_graph(), M.n, M.embeddings, total=False)


def literal_result(scheme, M: GMap, match: dict, params) -> GMap | GmapRewriteError:
    G = literal(M)
    try:
        app = apply_scheme(scheme, G, match, params)
    except GmapRewriteError as exc:
        return exc
    return GMap.from_graph(app.H, M.n, M.embeddings)


def isomorphic(a: GMap, b: GMap) -> bool:
    return is_isomorphic(a.compacted()[0], b.compacted()[0])

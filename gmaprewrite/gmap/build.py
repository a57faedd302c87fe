"""Constructors of fast G-maps (SPEC §11): polygons, grids, polyhedra, polygon meshes.

Every constructor is vectorised (numpy index arithmetic, no Python loop over darts),
returns a :class:`~gmaprewrite.gmap.store.GMap` and, unless told otherwise, embeds a
position ``pos`` on the vertex orbit ⟨1 … n⟩ (``point2D`` or ``point3D``, float
coordinates).  A face colour ``col`` on ⟨0 1⟩ can be added where it makes sense.

Dart numbering of a k-gon face: corner m of the face owns darts ``2m`` (at vertex m,
start of edge m) and ``2m + 1`` (at vertex m + 1, end of edge m); α0 pairs 2m–2m+1,
α1 pairs 2m+1–2m+2 (mod 2k).

Examples
--------
>>> polygon(5).cell_counts(), polygon(1).cell_counts()
((5, 5, 1), (1, 1, 1))
>>> g = grid_quads(3, 2)
>>> len(g), g.cell_counts(), g.euler_characteristic(), g.is_valid()
(48, (12, 17, 6), 1, True)
>>> c = cube()
>>> len(c), c.cell_counts(), c.is_valid()
(48, (8, 12, 6, 1), True)
>>> grid_quads(4, 3, wrap=(True, True)).euler_characteristic()
0
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import EmbeddingError, InvalidGraphError, NotAGMapError, Violation
from .orbit_type import Embedding, OrbitType
from .store import GMap, _Column

__all__ = [
    "cube",
    "disjoint_union",
    "from_faces",
    "grid_quads",
    "grid_triangles",
    "mobius",
    "pillow",
    "polygon",
    "prism",
    "tetrahedron",
    "torus",
]


def _vertex_orbit(n: int) -> OrbitType:
    return OrbitType(range(1, n + 1))


def _put_positions(M: GMap, coords: np.ndarray, name: str = "pos") -> None:
    """Store float coordinates ``coords`` (shape (darts, c)) as the vertex embedding."""
    c = coords.shape[1]
    if c not in (2, 3):
        raise EmbeddingError(f"positions have {c} coordinates; give 2 or 3")
    emb = Embedding(name, _vertex_orbit(M.n), f"point{c}D")
    M.add_embedding(emb, storage=f"point{c}D/float")
    col = M._cols[name]
    k = coords.shape[0]
    col.data[:, :k] = coords.T
    col.mask[:k] = True


def _put_face_colour(
    M: GMap, face_of_dart: np.ndarray, col: Any, n_faces: int, name: str = "col"
) -> None:
    """A colour per face: one value for all faces or a sequence of one per face."""
    emb = Embedding(name, OrbitType((0, 1)), "color")
    M.add_embedding(emb)
    if (
        isinstance(col, (list, tuple))
        and len(col) == n_faces
        and not isinstance(col[0], (int, float))
    ):
        values = list(col)
    else:
        values = None
    if values is None:
        M.set_labels(np.arange(len(face_of_dart)), name, col)
        return
    c = M._cols[name]
    if c.codec is not None and all(c.codec.try_encode(v) is not None for v in values):
        rows = np.array([c.codec.try_encode(v) for v in values], dtype=np.float64)
        c.data[:, : len(face_of_dart)] = rows[face_of_dart].T
        c.mask[: len(face_of_dart)] = True
    else:
        c.to_object()
        for d, f in enumerate(face_of_dart.tolist()):
            c.set(d, values[f])


def _new(n: int, D: int) -> GMap:
    if n < 0:
        raise NotAGMapError(f"the dimension must be ≥ 0, not {n}")
    return GMap(n, D)


def polygon(
    k: int,
    *,
    pos: str | Sequence[Any] | None = "regular",
    dim: int = 2,
    col: Any = None,
) -> GMap:
    """A single k-gon face (k ≥ 1), 2k darts, open: every dart on the 2-border.

    Parameters
    ----------
    pos
        ``"regular"`` (default): the vertices of the regular k-gon on the unit circle;
        a sequence of k values (Points, stored as given) for vertex m; ``None`` for no
        position.
    dim
        The dimension n ≥ 1 (α2 … αn are loops).
    col
        An optional face colour (embedding ``col: ⟨0 1⟩ → color``, needs n ≥ 1).

    Examples
    --------
    >>> P = polygon(3)
    >>> P.cell_counts(), P.alpha(1, 1), P.alpha(5, 1), P.label(0, "pos")
    ((3, 3, 1), 2, 0, Point(1.0, 0.0))
    >>> from gmaprewrite.data.paper import Point
    >>> polygon(2, pos=[Point(0, 0), Point(1, 0)]).label(3, "pos")
    Point(0, 0)
    """
    if k < 1:
        raise InvalidGraphError(f"a polygon has k ≥ 1 sides, not {k}")
    if dim < 1:
        raise NotAGMapError("a polygon needs dimension ≥ 1")
    D = 2 * k
    M = _new(dim, D)
    d = np.arange(D, dtype=np.int32)
    M._alpha[0, :D] = d ^ 1
    a1 = np.empty(D, dtype=np.int32)
    odd = d[1::2]
    a1[1::2] = (odd + 1) % D
    a1[0::2] = (d[0::2] - 1) % D
    M._alpha[1, :D] = a1
    vertex = np.where(d % 2 == 0, d // 2, ((d + 1) // 2) % k)
    if isinstance(pos, str):
        if pos != "regular":
            raise EmbeddingError(
                f"pos must be 'regular', a sequence of k points or None, not {pos!r}"
            )
        ang = 2 * math.pi * np.arange(k) / k
        xy = np.stack((np.cos(ang), np.sin(ang)), axis=1)
        xy[np.abs(xy) < 1e-15] = 0.0
        _put_positions(M, xy[vertex])
    elif pos is not None:
        pts = list(pos)
        if len(pts) != k:
            raise EmbeddingError(f"{len(pts)} positions given for a {k}-gon")
        first = pts[0]
        c3 = getattr(first, "dim", None) == 3 or (
            isinstance(first, (tuple, list)) and len(first) == 3
        )
        emb = Embedding("pos", _vertex_orbit(dim), "point3D" if c3 else "point2D")
        from .codecs import choose_codec

        col_ = _Column(emb, choose_codec(emb.sort, pts), M.capacity)
        M._put_column("pos", col_)
        for dd, v in enumerate(vertex.tolist()):
            col_.set(dd, pts[v])
    if col is not None:
        _put_face_colour(M, np.zeros(D, dtype=np.int64), col, 1)
    M._touch()
    return M


def _grid_positions(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.stack((x.astype(np.float64), y.astype(np.float64)), axis=1)


def grid_quads(
    w: int,
    h: int,
    *,
    pos: bool = True,
    col: Any = None,
    wrap: tuple[bool, bool] = (False, False),
    dim: int = 2,
) -> GMap:
    """A w × h grid of unit squares, 8 darts per square (8wh darts), sewn along inner edges.

    Face ``f = y·w + x`` owns darts ``8f … 8f+7``: bottom edge (0, 1), right (2, 3),
    top (4, 5), left (6, 7), counter-clockwise from corner (x, y).  ``wrap=(True, _)``
    sews the right column to the left one (a cylinder), ``(True, True)`` gives a torus;
    positions are then taken modulo the grid size so that embeddings stay consistent.

    Examples
    --------
    >>> grid_quads(2, 1).cell_counts()
    (6, 7, 2)
    >>> grid_quads(1, 1, wrap=(True, True)).cell_counts()
    (1, 2, 1)
    """
    if w < 1 or h < 1:
        raise InvalidGraphError(f"a grid needs w, h ≥ 1, not {w} × {h}")
    F = w * h
    D = 8 * F
    M = _new(dim, D)
    f = np.arange(F, dtype=np.int64)
    base = 8 * f
    d = np.arange(D, dtype=np.int64)
    M._alpha[0, :D] = d ^ 1
    a1 = np.empty(D, dtype=np.int64)
    k = d % 8
    a1[:] = np.where(k % 2 == 1, d + 1, d - 1)
    a1[k == 7] = d[k == 7] - 7
    a1[k == 0] = d[k == 0] + 7
    M._alpha[1, :D] = a1
    x = f % w
    y = f // w
    a2 = d.copy()
    # vertical neighbours: bottom of (x, y) with top of (x, y - 1)
    has_below = (y > 0) | (wrap[1] & (h > 0))
    below = ((y - 1) % h) * w + x
    src = f[has_below]
    nb = below[has_below]
    if src.size:
        a2[8 * src + 0] = 8 * nb + 5
        a2[8 * src + 1] = 8 * nb + 4
        a2[8 * nb + 5] = 8 * src + 0
        a2[8 * nb + 4] = 8 * src + 1
    has_right = (x < w - 1) | wrap[0]
    right = y * w + (x + 1) % w
    src = f[has_right]
    nb = right[has_right]
    if src.size:
        a2[8 * src + 2] = 8 * nb + 7
        a2[8 * src + 3] = 8 * nb + 6
        a2[8 * nb + 7] = 8 * src + 2
        a2[8 * nb + 6] = 8 * src + 3
    M._alpha[2, :D] = a2
    if pos:
        dx = np.array([0, 1, 1, 1, 1, 0, 0, 0])
        dy = np.array([0, 0, 0, 1, 1, 1, 1, 0])
        vx = np.repeat(x, 8) + np.tile(dx, F)
        vy = np.repeat(y, 8) + np.tile(dy, F)
        if wrap[0]:
            vx %= w
        if wrap[1]:
            vy %= h
        _put_positions(M, _grid_positions(vx, vy))
    if col is not None:
        _put_face_colour(M, np.repeat(f, 8), col, F)
    del base
    M._touch()
    return M


def torus(w: int, h: int, **kw: Any) -> GMap:
    """A closed w × h quad torus: :func:`grid_quads` with ``wrap=(True, True)``.

    Examples
    --------
    >>> torus(3, 3).is_closed(), torus(3, 3).euler_characteristic()
    (True, 0)
    """
    return grid_quads(w, h, wrap=(True, True), **kw)


def grid_triangles(
    w: int,
    h: int,
    *,
    pos: bool = True,
    col: Any = None,
    wrap: tuple[bool, bool] = (False, False),
    dim: int = 2,
) -> GMap:
    """A w × h grid of squares each cut along its diagonal: 2wh triangles, 12wh darts.

    Cell ``c = y·w + x`` owns darts ``12c … 12c+11``: the lower triangle (x, y),
    (x+1, y), (x+1, y+1) then the upper one (x, y), (x+1, y+1), (x, y+1).

    Examples
    --------
    >>> grid_triangles(2, 2).cell_counts(), grid_triangles(2, 2).is_valid()
    ((9, 16, 8), True)
    """
    if w < 1 or h < 1:
        raise InvalidGraphError(f"a grid needs w, h ≥ 1, not {w} × {h}")
    C = w * h
    D = 12 * C
    M = _new(dim, D)
    c = np.arange(C, dtype=np.int64)
    d = np.arange(D, dtype=np.int64)
    M._alpha[0, :D] = d ^ 1
    k = d % 6
    a1 = np.where(k % 2 == 1, d + 1, d - 1)
    a1[k == 5] = d[k == 5] - 5
    a1[k == 0] = d[k == 0] + 5
    M._alpha[1, :D] = a1
    a2 = d.copy()
    b = 12 * c
    # diagonal inside the cell
    a2[b + 4], a2[b + 7] = b + 7, b + 4
    a2[b + 5], a2[b + 6] = b + 6, b + 5
    x = c % w
    y = c // w
    has_below = (y > 0) | wrap[1]
    src = c[has_below]
    nb = (((y - 1) % h) * w + x)[has_below]
    if src.size:
        a2[12 * src + 0], a2[12 * nb + 9] = 12 * nb + 9, 12 * src + 0
        a2[12 * src + 1], a2[12 * nb + 8] = 12 * nb + 8, 12 * src + 1
    has_right = (x < w - 1) | wrap[0]
    src = c[has_right]
    nb = (y * w + (x + 1) % w)[has_right]
    if src.size:
        a2[12 * src + 2], a2[12 * nb + 11] = 12 * nb + 11, 12 * src + 2
        a2[12 * src + 3], a2[12 * nb + 10] = 12 * nb + 10, 12 * src + 3
    M._alpha[2, :D] = a2
    if pos:
        dx = np.array([0, 1, 1, 1, 1, 0, 0, 1, 1, 0, 0, 0])
        dy = np.array([0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 0])
        vx = np.repeat(x, 12) + np.tile(dx, C)
        vy = np.repeat(y, 12) + np.tile(dy, C)
        if wrap[0]:
            vx %= w
        if wrap[1]:
            vy %= h
        _put_positions(M, _grid_positions(vx, vy))
    if col is not None:
        _put_face_colour(M, np.repeat(np.arange(2 * C), 6), col, 2 * C)
    M._touch()
    return M


def from_faces(
    faces: Sequence[Sequence[int]] | np.ndarray,
    positions: Sequence[Sequence[float]] | np.ndarray | None = None,
    *,
    dim: int = 2,
    orientable: bool = True,
    pos_name: str = "pos",
    sizes: np.ndarray | None = None,
) -> GMap:
    """A 2-G-map (or n-G-map, volumes open) from a polygon mesh: faces as vertex lists.

    Faces are sewn along the edges they share (matched by their two end vertices);
    an edge of one face only is a border (2-loops).  The orientation of the input
    faces does not matter to a G-map, but with ``orientable=True`` (default) a mesh
    whose faces cannot be oriented consistently (a Möbius band) is refused.  With
    *sizes*, *faces* is the flat array of every face's vertices one face after the
    other and *sizes* the number of vertices of each face (what the readers build).

    Raises
    ------
    NotAGMapError
        For input that is not a manifold polygon mesh: a face with fewer than 3 vertices
        or a repeated vertex, a vertex index out of range, an edge shared by 3 or more
        faces, a vertex whose faces do not form a single fan, a non-orientable surface.
        Each violation carries ``("face", k)`` or ``("vertex", v)`` in its details
        (the readers turn them into file lines).  Nothing is returned half-built.

    Examples
    --------
    >>> M = from_faces([[0, 1, 2], [0, 2, 3]], [[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> M.cell_counts(), M.label(0, "pos")
    ((4, 5, 2), Point(0.0, 0.0))
    >>> from_faces([[0, 1, 2], [0, 1, 3], [1, 0, 4]])
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.NotAGMapError: not a manifold mesh: edge 0–1 is shared by 3 faces (0, 1, 2); a surface edge borders at most 2 faces
      - [mesh] edge 0–1 is shared by 3 faces (0, 1, 2); a surface edge borders at most 2 faces
    """
    if sizes is not None:  # faces is the flat vertex list, sizes the face lengths
        sizes = np.asarray(sizes, dtype=np.int64)
        flat = np.asarray(faces, dtype=np.int64).ravel()
        if int(sizes.sum()) != flat.size:
            raise NotAGMapError(
                f"the face sizes add up to {int(sizes.sum())}, but {flat.size} indices are given"
            )
    elif isinstance(faces, np.ndarray) and faces.ndim == 2:
        sizes = np.full(len(faces), faces.shape[1], dtype=np.int64)
        flat = faces.astype(np.int64).ravel()
    else:
        fl = [list(f) for f in faces]
        sizes = np.array([len(f) for f in fl], dtype=np.int64)
        flat = np.array([v for f in fl for v in f], dtype=np.int64)
    F = len(sizes)
    V = len(positions) if positions is not None else (int(flat.max()) + 1 if flat.size else 0)
    small = np.flatnonzero(sizes < 3)
    if small.size:
        f0 = int(small[0])
        _mesh_error(f"face {f0} has {int(sizes[f0])} vertices; a face needs at least 3", face=f0)
    if flat.size and (flat.min() < 0 or flat.max() >= V):
        bad = int(np.flatnonzero((flat < 0) | (flat >= V))[0])
        f0 = int(np.searchsorted(np.cumsum(sizes), bad, side="right"))
        _mesh_error(
            f"face {f0} uses vertex {int(flat[bad])}, but there are {V} vertices (0..{V - 1})",
            face=f0,
        )
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1])) if F else np.zeros(0, dtype=np.int64)
    face_of_corner = np.repeat(np.arange(F), sizes)
    corner_in_face = np.arange(len(flat)) - np.repeat(starts, sizes)
    nxt = flat[np.repeat(starts, sizes) + (corner_in_face + 1) % np.repeat(sizes, sizes)]
    # repeated vertex inside a face
    if flat.size:
        key = face_of_corner * max(V, 1) + flat
        srt = np.sort(key)
        dup = np.flatnonzero(srt[1:] == srt[:-1])
        if dup.size:
            k = int(srt[dup[0]])
            _mesh_error(
                f"face {k // max(V, 1)} visits vertex {k % max(V, 1)} twice; faces must be "
                "simple polygons",
                face=k // max(V, 1),
            )
    E = len(flat)  # face edges (= corners)
    D = 2 * E
    M = _new(dim, D)
    d = np.arange(D, dtype=np.int64)
    M._alpha[0, :D] = d ^ 1
    # α1: dart 2m+1 of a face with dart 2(m+1 mod k)
    fb = 2 * np.repeat(starts, sizes)  # face base per corner
    fk = np.repeat(sizes, sizes)
    odd = 2 * np.arange(E) + 1
    partner = fb + 2 * ((corner_in_face + 1) % fk)
    a1 = np.empty(D, dtype=np.int64)
    a1[odd] = partner
    a1[partner] = odd
    M._alpha[1, :D] = a1
    # α2: match face edges by their end vertices
    u, w = flat, nxt
    lo, hi = np.minimum(u, w), np.maximum(u, w)
    ekey = lo * max(V, 1) + hi
    order = np.argsort(ekey, kind="stable")
    sk = ekey[order]
    if E:
        cut = np.flatnonzero(sk[1:] != sk[:-1]) + 1
        gstart = np.concatenate(([0], cut))
        gsize = np.diff(np.concatenate((gstart, [E])))
    else:
        gstart = gsize = np.zeros(0, dtype=np.int64)
    big = np.flatnonzero(gsize > 2)
    if big.size:
        g = int(big[0])
        es = order[gstart[g] : gstart[g] + gsize[g]]
        fs = tuple(int(x) for x in face_of_corner[es])
        _mesh_error(
            f"edge {int(lo[es[0]])}–{int(hi[es[0]])} is shared by {len(fs)} faces "
            f"{fs}; a surface edge borders at most 2 faces",
            face=fs[2],
            faces=fs,
        )
    pairs = gstart[gsize == 2]
    ea, eb = order[pairs], order[pairs + 1]
    a2 = d.copy()
    same = u[ea] == u[eb]
    a0, a1_ = 2 * ea, 2 * ea + 1
    b0, b1 = 2 * eb, 2 * eb + 1
    x0 = np.where(same, b0, b1)
    x1 = np.where(same, b1, b0)
    a2[a0], a2[x0] = x0, a0
    a2[a1_], a2[x1] = x1, a1_
    M._alpha[2, :D] = a2
    M._touch()
    vtx = np.empty(D, dtype=np.int64)
    vtx[0::2] = u
    vtx[1::2] = w
    # vertex fans
    vid = M.orbit_ids((1, 2))
    pair_key = np.unique(vtx * D + vid)
    per_vertex = np.bincount(pair_key // D, minlength=V)
    bad_v = np.flatnonzero(per_vertex > 1)
    if bad_v.size:
        v0 = int(bad_v[0])
        _mesh_error(
            f"the faces around vertex {v0} do not form a single fan ({int(per_vertex[v0])} "
            "separate fans meet there); a surface vertex has one disk or half-disk around it",
            vertex=v0,
        )
    if orientable and M.orientation() is None:
        comp = M.orbit_ids(None)
        ori_bad = _non_orientable_face(M, comp, face_of_corner)
        _mesh_error(
            f"the faces cannot be oriented consistently (the component of face {ori_bad} "
            "is non-orientable, e.g. a Möbius band); pass orientable=False to accept it",
            face=ori_bad,
        )
    if positions is not None:
        P = np.asarray(positions, dtype=np.float64)
        if P.ndim != 2 or P.shape[1] not in (2, 3):
            raise EmbeddingError(f"positions must have shape (V, 2) or (V, 3), not {P.shape}")
        _put_positions(M, P[vtx], pos_name)
    return M


def _non_orientable_face(M: GMap, comp: np.ndarray, face_of_corner: np.ndarray) -> int:
    """The first face (by index) of a non-orientable component."""
    for c in M.components():
        sub, _ = _sub_map(M, c)
        if sub.orientation() is None:
            return int(face_of_corner[int(c.min()) // 2])
    return 0


def _sub_map(M: GMap, darts: np.ndarray) -> tuple[GMap, np.ndarray]:
    ds = np.sort(darts)
    new = np.full(M.high_water, -1, dtype=np.int64)
    new[ds] = np.arange(len(ds))
    S = GMap(M.n, len(ds))
    for i in range(M.n + 1):
        S._alpha[i, : len(ds)] = new[M._alpha[i, ds]]
    return S, ds


def _mesh_error(msg: str, **details: Any) -> None:
    raise NotAGMapError(
        f"not a manifold mesh: {msg}",
        [Violation("mesh", msg, tuple(details.values()), details=tuple(details.items()))],
    )


def pillow(k: int, *, dim: int = 2) -> GMap:
    """A sphere made of two k-gons sewn along their whole border (4k darts, closed).

    Examples
    --------
    >>> P = pillow(3)
    >>> P.is_closed(), P.cell_counts(), P.euler_characteristic()
    (True, (3, 3, 2), 2)
    """
    return (
        from_faces([list(range(k)), list(range(k))[::-1]], None, dim=dim)
        if k >= 3
        else _small_pillow(k, dim)
    )


def _small_pillow(k: int, dim: int) -> GMap:
    M = disjoint_union(polygon(k, pos=None, dim=dim), polygon(k, pos=None, dim=dim))
    D = 2 * k
    for d in range(D):
        M.link(2, d, D + d)
    return M


def mobius(k: int = 3, *, dim: int = 2) -> GMap:
    """A Möbius band of k ≥ 3 unit quads (8k darts), non-orientable, χ = 0.

    Vertices ``m`` (bottom) and ``k + m`` (top) at (m, 0) and (m, 1); the last quad joins
    the last column to the first one upside down.

    Examples
    --------
    >>> B = mobius(4)
    >>> B.is_orientable(), B.euler_characteristic(), B.cell_counts()
    (False, 0, (8, 12, 4))
    """
    if k < 3:
        raise InvalidGraphError(f"a Möbius band needs k ≥ 3 quads, not {k}")
    faces = [[m, m + 1, k + m + 1, k + m] for m in range(k - 1)]
    faces.append([k - 1, k, 0, 2 * k - 1])
    verts = [(float(m), 0.0) for m in range(k)] + [(float(m), 1.0) for m in range(k)]
    return from_faces(faces, np.array(verts), dim=dim, orientable=False)


def _polyhedron(verts: Sequence[Sequence[float]], faces: Sequence[Sequence[int]], dim: int) -> GMap:
    if dim < 2:
        raise NotAGMapError("a polyhedron needs dimension ≥ 2")
    return from_faces(faces, np.asarray(verts, dtype=np.float64), dim=dim)


def cube(*, dim: int = 3) -> GMap:
    """The unit cube's surface, 48 darts: 8 vertices, 12 edges, 6 faces (and, as a
    3-G-map, 1 volume with every dart on the 3-border).  Positions in {0, 1}³.

    Examples
    --------
    >>> cube(dim=2).euler_characteristic(), cube().label(0, "pos")
    (2, Point(0.0, 0.0, 0.0))
    """
    verts = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    faces = [
        [0, 2, 3, 1],  # z = 0
        [4, 5, 7, 6],  # z = 1
        [0, 1, 5, 4],  # y = 0
        [2, 6, 7, 3],  # y = 1
        [0, 4, 6, 2],  # x = 0
        [1, 3, 7, 5],  # x = 1
    ]
    return _polyhedron(verts, faces, dim)


def tetrahedron(*, dim: int = 3) -> GMap:
    """A tetrahedron's surface, 24 darts: 4 vertices, 6 edges, 4 triangles (1 volume).

    Examples
    --------
    >>> tetrahedron().cell_counts()
    (4, 6, 4, 1)
    """
    verts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    faces = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
    return _polyhedron(verts, faces, dim)


def prism(k: int, *, dim: int = 3) -> GMap:
    """A k-gonal prism's surface (k ≥ 3): 2k vertices, 3k edges, k + 2 faces, 12k darts.

    Examples
    --------
    >>> prism(5).cell_counts()
    (10, 15, 7, 1)
    """
    if k < 3:
        raise InvalidGraphError(f"a prism needs k ≥ 3 sides, not {k}")
    ang = 2 * math.pi * np.arange(k) / k
    bottom = [(math.cos(a), math.sin(a), 0.0) for a in ang]
    top = [(math.cos(a), math.sin(a), 1.0) for a in ang]
    faces = [list(range(k))[::-1], [k + m for m in range(k)]]
    faces += [[m, (m + 1) % k, k + (m + 1) % k, k + m] for m in range(k)]
    return _polyhedron(bottom + top, faces, dim)


def disjoint_union(*maps: GMap) -> GMap:
    """The disjoint union of G-maps of one dimension; darts of the k-th map follow those
    of the previous ones (in index order).  Embeddings are united (same name ⇒ same
    orbit and sort); names are kept and must not clash.

    Examples
    --------
    >>> disjoint_union(polygon(3), polygon(4)).cell_counts()
    (7, 7, 2)
    """
    if not maps:
        raise InvalidGraphError("disjoint_union needs at least one map")
    n = maps[0].n
    if any(m.n != n for m in maps):
        raise InvalidGraphError("disjoint_union: the maps have different dimensions")
    embs: dict[str, Embedding] = {}
    for m in maps:
        for e in m.embeddings:
            if embs.setdefault(e.name, e) != e:
                raise EmbeddingError(
                    f"embedding {e.name!r} is {embs[e.name]} in one map and {e} in another"
                )
    parts = [m.compacted() for m in maps]
    total = sum(len(p) for p, _ in parts)
    U = GMap(n, total)
    off = 0
    for p, _ in parts:
        k = len(p)
        a = p._alpha[:, :k]
        U._alpha[:, off : off + k] = np.where(a < 0, -1, a + off)
        off += k
    for name, e in embs.items():
        codecs = {
            p._cols[name].codec.name if p._cols[name].codec else None
            for p, _ in parts
            if name in p._cols
        }
        if len(codecs) == 1 and None not in codecs:
            src = next(p._cols[name] for p, _ in parts if name in p._cols)
            col = _Column(e, src.codec, U.capacity)
        else:
            col = _Column(e, None, U.capacity)
        U._put_column(name, col)
        off = 0
        for p, _ in parts:
            k = len(p)
            if name in p._cols:
                pc = p._cols[name]
                col.mask[off : off + k] = pc.mask[:k]
                if col.codec is not None:
                    col.data[:, off : off + k] = pc.data[:, :k]
                else:
                    for dd in range(k):
                        if pc.mask[dd]:
                            col.data[off + dd] = pc.get(dd)
            off += k
    if any(p.named for p, _ in parts):
        off = 0
        for p, _ in parts:
            if p.named:
                for dd in range(len(p)):
                    nm = p._names[dd] if p._names is not None else None
                    if nm is not None:
                        U.set_name(off + dd, nm)
            off += len(p)
    U._touch()
    return U

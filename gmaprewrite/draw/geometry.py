"""Where the darts of a G-map go on the page (the paper's Figs 12–13).

Each dart is drawn as a short segment inside its face, near its vertex, running along
its edge: the vertex position comes from the ``pos`` embedding and the face side is
found by shrinking the face towards its barycentre.  A map without any position is laid
out whole by :mod:`.maplayout` (vertices, bent edges and face centres at once, names
kept apart); one with some positions gets the missing ones by a spring layout.  The
anchors where the links attach are

- α0 (black): the ends of the two darts towards the middle of their edge,
- α1 (red dashed): the ends near the vertex, across the corner,
- α2 (blue double): the middles of the darts, across the edge.

:func:`map_geometry` works on any n-topological graph, G-maps and the partial graphs of
rules alike (missing links just give less information).

Examples
--------
>>> from gmaprewrite.examples.objects import two_faces
>>> geo = map_geometry(two_faces(), 2)
>>> geo.vertex["c"] == geo.vertex["g"] == (0.0, 1.0)   # vertex B
True
>>> a = geo.darts["a"]; a.start[1] < 2.0 and a.end[1] < a.start[1]   # inside, going down
True
>>> [len(f.darts) for f in geo.faces], [f.closed for f in geo.faces]
([6, 8], [True, True])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..category.graph import Graph
from ..errors import EmbeddingError
from ..gmap.orbit_type import OrbitType
from ..gmap.topological import orbit_representatives
from ._common import colour_of, is_dim_label, point_of

__all__ = ["DartGeometry", "FaceGeometry", "MapGeometry", "layout_nodes", "map_geometry"]

Dart = Hashable
Point = tuple[float, float]


@dataclass(frozen=True)
class DartGeometry:
    """One dart on the page: its vertex, its segment ``start → end`` and the unit normal
    pointing into its face.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> g = map_geometry(two_faces(), 2).darts["a"]       # a at vertex A = (1, 2)
    >>> g.vertex, [round(x, 2) for x in g.start], [round(x, 2) for x in g.end]
    ((1.0, 2.0), [0.9, 1.73], [0.67, 1.51])
    >>> [round(x, 2) for x in g.normal]          # into the triangle
    [0.71, -0.71]
    """

    vertex: Point
    start: Point
    end: Point
    normal: Point
    length: float = 1.0
    label: Point | None = None

    @property
    def mid(self) -> Point:
        return ((self.start[0] + self.end[0]) / 2, (self.start[1] + self.end[1]) / 2)

    @property
    def label_point(self) -> Point:
        """Where the dart's name is written: :attr:`label` when chosen (maps without
        positions, see :func:`place_labels`), else beside the middle on the face side."""
        if self.label is not None:
            return self.label
        m = self.mid
        off = 0.09 * self.length
        return (m[0] + self.normal[0] * off, m[1] + self.normal[1] * off)

    def anchor(self, i: int) -> Point:
        """Where an i-link attaches (α0: the edge end, α1: the vertex end, else the middle)."""
        if i == 0:
            return self.end
        if i == 1:
            return self.start
        return self.mid


@dataclass(frozen=True)
class FaceGeometry:
    """A ⟨0 1⟩-orbit: its darts, its polygon (vertex points in order, when the face is
    closed), its barycentre and its colour (``None`` when no dart carries one).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> tri = next(f for f in map_geometry(two_faces(), 2).faces if "a" in f.darts)
    >>> tri.polygon, tri.closed, [round(x, 3) for x in tri.centre], tri.colour
    (((1.0, 2.0), (0.0, 1.0), (2.0, 1.0)), True, [1.0, 1.333], (1.0, 1.0, 0.0))
    """

    darts: frozenset[Dart]
    polygon: tuple[Point, ...]
    closed: bool
    centre: Point
    colour: tuple[float, float, float] | None
    outer: bool = False
    filled: bool = True


@dataclass
class MapGeometry:
    """The geometry of a drawn map: per dart, per vertex point, per face.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> geo = map_geometry(two_faces(), 2)
    >>> geo.dimension, len(geo.darts), len(geo.faces), geo.vertex["e"], geo.laid_out
    (2, 14, 2, (0.0, 1.0), False)
    >>> len(geo.points())                 # two ends per dart
    42
    """

    dimension: int
    darts: dict[Dart, DartGeometry] = field(default_factory=dict)
    vertex: dict[Dart, Point] = field(default_factory=dict)
    faces: list[FaceGeometry] = field(default_factory=list)
    scale: float = 1.0
    laid_out: bool = False
    #: links drawn as polylines instead of straight lines (an α0 link along a bent
    #: edge), by ``(dart, dart, i)`` in both orders
    paths: dict[tuple[Dart, Dart, int], tuple[Point, ...]] = field(default_factory=dict)
    #: no vertex had a position: the whole map was laid out (:mod:`.maplayout`)
    free: bool = False

    def points(self) -> list[Point]:
        out = list(self.vertex.values())
        for g in self.darts.values():
            out += [g.start, g.end]
        return out


# -- small vector helpers ------------------------------------------------------------------------
def _sub(p: Point, q: Point) -> Point:
    return (p[0] - q[0], p[1] - q[1])


def _add(p: Point, q: Point) -> Point:
    return (p[0] + q[0], p[1] + q[1])


def _mul(p: Point, k: float) -> Point:
    return (p[0] * k, p[1] * k)


def _norm(p: Point) -> float:
    return math.hypot(p[0], p[1])


def _unit(p: Point) -> Point:
    n = _norm(p)
    return (p[0] / n, p[1] / n) if n > 0 else (0.0, 0.0)


def _lerp(p: Point, q: Point, t: float) -> Point:
    return (p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t)


# -- layout ---------------------------------------------------------------------------------------
def layout_nodes(
    nodes: list[Hashable],
    edges: list[tuple[Hashable, Hashable]] | list[tuple[Hashable, Hashable, float]],
    known: Mapping[Hashable, Point] | None = None,
    seed: int = 7,
) -> dict[Hashable, Point]:
    """A deterministic layout of *nodes* keeping the *known* positions fixed.

    Without known positions each connected component is laid out on its own (a path on
    a line, a cycle as a regular polygon, anything else by a seeded spring layout),
    scaled to edges of length about 1, and the components are placed side by side.

    Examples
    --------
    >>> layout_nodes(["a", "b", "c"], [("a", "b"), ("b", "c")])          # a path: on a line
    {'a': (0.0, 0.0), 'b': (1.0, 0.0), 'c': (2.0, 0.0)}
    >>> layout_nodes(["a", "b"], [("a", "b")], known={"a": (0, 0), "b": (2, 0)})
    {'a': (0.0, 0.0), 'b': (2.0, 0.0)}
    """
    import networkx as nx

    node_set = set(nodes)
    known = {v: p for v, p in (known or {}).items() if v in node_set}
    missing = [v for v in nodes if v not in known]
    if not missing:
        return {v: (float(known[v][0]), float(known[v][1])) for v in nodes}
    g = nx.Graph()
    g.add_nodes_from(nodes)
    for edge in edges:
        u, v = edge[0], edge[1]
        if u == v:
            continue
        length = float(edge[2]) if len(edge) > 2 else 1.0  # type: ignore[misc]
        if g.has_edge(u, v):
            length = min(length, g[u][v]["length"])
        g.add_edge(u, v, length=length)
    if known:
        init = {v: (float(p[0]), float(p[1])) for v, p in known.items()}
        k = _spread(init) or 1.0
        # start the free nodes near their placed neighbours, then relax
        for v in missing:
            nb = [init[w] for w in g.neighbors(v) if w in init]
            if nb:
                init[v] = (
                    sum(p[0] for p in nb) / len(nb) + 0.3 * k,
                    sum(p[1] for p in nb) / len(nb) + 0.3 * k,
                )
        pos = nx.spring_layout(
            g, pos=init or None, fixed=list(known), seed=seed, iterations=200, k=k
        )
        return {v: (float(pos[v][0]), float(pos[v][1])) for v in nodes}
    out: dict[Hashable, Point] = {}
    x_offset = 0.0
    order = {v: j for j, v in enumerate(nodes)}
    comps = sorted(nx.connected_components(g), key=lambda c: min(order[v] for v in c))
    for comp in comps:
        members = sorted(comp, key=order.__getitem__)
        sub = g.subgraph(members)
        part = _component_layout(sub, members, seed)
        xs = [p[0] for p in part.values()]
        ys = [p[1] for p in part.values()]
        dx = x_offset - min(xs)
        cy = (max(ys) + min(ys)) / 2
        for v, p in part.items():
            out[v] = (p[0] + dx, p[1] - cy)
        x_offset = max(p[0] for p in part.values()) + dx + 1.3
    return out


def _component_layout(sub: Any, members: list[Hashable], seed: int) -> dict[Hashable, Point]:
    import networkx as nx

    n = len(members)
    if n == 1:
        return {members[0]: (0.0, 0.0)}
    degrees = dict(sub.degree())
    if sub.number_of_edges() == n - 1 and max(degrees.values()) <= 2:
        end = next(v for v in members if degrees[v] == 1)
        path = [end]
        prev = None
        while len(path) < n:
            nxt = next(w for w in sub.neighbors(path[-1]) if w != prev)
            prev = path[-1]
            path.append(nxt)
        return {v: (float(j), 0.0) for j, v in enumerate(path)}
    if _is_cycle(sub):
        ring = _cycle_order(sub, members[0])
        R = 0.5 / math.sin(math.pi / n)
        return {
            v: (
                R * math.cos(2 * math.pi * j / n + math.pi / 2),
                R * math.sin(2 * math.pi * j / n + math.pi / 2),
            )
            for j, v in enumerate(ring)
        }
    if n <= 150:
        return stress_layout(sub, members)
    pos = nx.spring_layout(sub, seed=seed, iterations=300)
    lengths = sorted(
        math.hypot(pos[u][0] - pos[v][0], pos[u][1] - pos[v][1]) for u, v in sub.edges()
    )
    unit = lengths[len(lengths) // 2] if lengths and lengths[len(lengths) // 2] > 0 else 1.0
    return {v: (float(pos[v][0]) / unit, float(pos[v][1]) / unit) for v in members}


def stress_layout(g: Any, members: list[Hashable], iterations: int = 250) -> dict[Hashable, Point]:
    """Stress majorization (SMACOF) of a connected graph: graph distances (edge attribute
    ``length``, default 1) become drawing distances as far as possible.  Deterministic:
    it starts from the classical MDS embedding."""
    import networkx as nx
    import numpy as np

    n = len(members)
    index = {v: k for k, v in enumerate(members)}
    D = np.zeros((n, n))
    lengths = dict(nx.all_pairs_dijkstra_path_length(g, weight="length"))
    for u in members:
        for v, d in lengths[u].items():
            D[index[u], index[v]] = d
    # classical MDS start
    J = np.eye(n) - 1.0 / n
    B = -0.5 * J @ (D**2) @ J
    vals, vecs = np.linalg.eigh(B)
    top = np.argsort(vals)[::-1][:2]
    X = vecs[:, top] * np.sqrt(np.maximum(vals[top], 1e-9))
    X = X + 1e-3 * np.column_stack([np.cos(np.arange(n)), np.sin(np.arange(n))])
    W = np.zeros_like(D)
    mask = D > 0
    W[mask] = 1.0 / D[mask] ** 2
    V = -W.copy()
    np.fill_diagonal(V, W.sum(axis=1))
    Vp = np.linalg.pinv(V)
    for _ in range(iterations):
        diff = X[:, None, :] - X[None, :, :]
        dist = np.sqrt((diff**2).sum(axis=2))
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(dist > 1e-12, W * D / dist, 0.0)
        Bx = -ratio
        np.fill_diagonal(Bx, ratio.sum(axis=1))
        X = Vp @ (Bx @ X)
    # a canonical orientation: widest along x
    X = X - X.mean(axis=0)
    cov = X.T @ X
    _, axes = np.linalg.eigh(cov)
    X = X @ axes[:, ::-1]
    for k in range(2):  # sign fixed by the first node
        if X[0, k] < 0:
            X[:, k] = -X[:, k]
    return {v: (float(X[index[v], 0]), float(X[index[v], 1])) for v in members}


def _spread(known: Mapping[Hashable, Point]) -> float | None:
    """The spring length matching the typical distance between the fixed nodes."""
    pts = list(known.values())
    if len(pts) < 2:
        return None
    best = []
    for k, p in enumerate(pts):
        ds = [math.hypot(p[0] - q[0], p[1] - q[1]) for j, q in enumerate(pts) if j != k]
        best.append(min(ds))
    best.sort()
    d = best[len(best) // 2]
    return d if d > 0 else None


#: positions farther from the origin than this are scaled down before drawing (the page
#: transforms multiply them: 1e308 overflows to inf)
DRAWABLE = 1e100


def drawable_positions(known: Mapping[Hashable, Point]) -> dict[Hashable, Point]:
    """*known* positions ready for the page: an :class:`~gmaprewrite.errors.EmbeddingError`
    naming the dart when a position is not finite (NaN, ±inf: no picture has them);
    all scaled by one factor when some coordinate is above :data:`DRAWABLE` (the
    picture has no axes, so it is the same picture).

    Examples
    --------
    >>> drawable_positions({"a": (0.0, 1.0)})
    {'a': (0.0, 1.0)}
    >>> drawable_positions({"a": (0.0, 1.7e308), "b": (-1.7e308, 0.0)})
    {'a': (0.0, 1.0), 'b': (-1.0, 0.0)}
    >>> drawable_positions({"a": (float("-inf"), 0.5)})
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.EmbeddingError: cannot draw dart a: its position (-inf, 0.5) is not a finite point
    """
    top = 0.0
    for d, p in known.items():
        if not all(math.isfinite(c) for c in p):
            raise EmbeddingError(f"cannot draw dart {d}: its position {p} is not a finite point")
        top = max(top, abs(p[0]), abs(p[1]))
    if top <= DRAWABLE:
        return dict(known)
    return {d: (p[0] / top, p[1] / top) for d, p in known.items()}


def _is_cycle(g: Any) -> bool:
    return g.number_of_nodes() >= 3 and all(d == 2 for _, d in g.degree())


def _cycle_order(g: Any, start: Hashable) -> list[Hashable]:
    order = [start]
    prev, cur = None, start
    while True:
        nxt = next(w for w in g.neighbors(cur) if w != prev)
        if nxt == start:
            return order
        order.append(nxt)
        prev, cur = cur, nxt


# -- the geometry ------------------------------------------------------------------------------------
def _neighbours(G: Graph) -> dict[tuple[Dart, int], Dart]:
    out: dict[tuple[Dart, int], Dart] = {}
    for _e, s, t, lab in G.arc_items():
        if is_dim_label(lab):
            out.setdefault((s, lab), t)
    return out


def map_geometry(
    G: Graph,
    n: int,
    *,
    pos: str = "pos",
    col: str = "col",
    vertex_positions: Mapping[Dart, Point] | None = None,
    seed: int = 7,
) -> MapGeometry:
    """The page geometry of an n-topological graph *G* drawn the paper's way.

    Parameters
    ----------
    G
        A literal graph whose arcs are labelled 0..n (a G-map, or a part of one).
    n
        The dimension: vertices are the ⟨1 … n⟩-orbits, faces the ⟨0 1⟩-orbits.
    pos, col
        The embeddings giving vertex positions and face colours (kinds of the node
        labels).  Without any position the map is laid out by
        :func:`~.maplayout.free_geometry`; vertices missing among positioned ones are
        placed by a spring layout.
    vertex_positions
        Positions to use for some darts' vertices, overriding *pos*.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> geo = map_geometry(two_faces(), 2)
    >>> sorted({geo.vertex[d] for d in "abcdefghijklmn"})      # the positions A … E
    [(0.0, 0.0), (0.0, 1.0), (1.0, 2.0), (2.0, 0.0), (2.0, 1.0)]
    >>> map_geometry(two_faces(()), 2).laid_out               # no positions: a layout
    True
    """
    alpha = _neighbours(G)
    darts = list(G.nodes)
    vrep = orbit_representatives(G, OrbitType(range(1, n + 1))) if n >= 1 else {d: d for d in darts}
    frep = orbit_representatives(G, OrbitType((0, 1))) if n >= 1 else {d: d for d in darts}
    # vertex points
    known: dict[Dart, Point] = {}
    for d in darts:
        r = vrep[d]
        if vertex_positions and d in vertex_positions:
            known.setdefault(r, tuple(map(float, vertex_positions[d])))  # type: ignore[arg-type]
            continue
        p = point_of(G.node_label(d), pos)
        if p is not None:
            known.setdefault(r, p)
    known = drawable_positions(known)
    reps = list(dict.fromkeys(vrep[d] for d in darts))
    if darts and not known:
        from .maplayout import free_geometry

        return free_geometry(G, n, alpha, col=col)
    laid_out = len(known) < len(reps)
    if laid_out:
        edges = []
        for d in darts:
            e = alpha.get((d, 0))
            if e is not None and vrep[e] != vrep[d]:
                edges.append((vrep[d], vrep[e]))
        # darts of one face that are not joined by α0 (a partial graph) still belong
        # together; complete faces are shaped by their edges alone
        joined = {frep[d] for d in darts if alpha.get((d, 0)) not in (None, d)}
        by_face: dict[Dart, list[Dart]] = {}
        for d in darts:
            if frep[d] not in joined:
                by_face.setdefault(frep[d], []).append(vrep[d])
        for vs in by_face.values():
            vs = list(dict.fromkeys(vs))
            edges += list(itertools.pairwise(vs))
        placed = layout_nodes(reps, edges, known, seed=seed)
    else:
        placed = dict(known)
    vertex = {d: placed[vrep[d]] for d in darts}
    # a typical edge length
    lengths = []
    for d in darts:
        e = alpha.get((d, 0))
        if e is not None and e != d:
            ln = _norm(_sub(vertex[e], vertex[d]))
            if ln > 1e-9:
                lengths.append(ln)
    if lengths:
        lengths.sort()
        scale = lengths[len(lengths) // 2]
    else:
        xs = [p[0] for p in vertex.values()] or [0.0]
        ys = [p[1] for p in vertex.values()] or [0.0]
        span = max(max(xs) - min(xs), max(ys) - min(ys))
        scale = span / max(1.0, math.sqrt(len(reps))) if span > 0 else 1.0
    # faces
    members: dict[Dart, list[Dart]] = {}
    for d in darts:
        members.setdefault(frep[d], []).append(d)
    faces: list[FaceGeometry] = []
    centre_of: dict[Dart, Point] = {}
    for _r, ds in members.items():
        pts = list(dict.fromkeys(vertex[d] for d in ds))
        c = (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))
        polygon, closed = _face_polygon(ds[0], alpha, vertex, len(ds))
        colour = None
        for d in ds:
            colour = colour_of(G.node_label(d), col)
            if colour is not None:
                break
        if len(pts) < 3 or _flat(pts):
            c = None  # degenerate: decided per dart below
        face = FaceGeometry(frozenset(ds), tuple(polygon), closed, c or pts[0], colour)
        faces.append(face)
        for d in ds:
            if c is not None:
                centre_of[d] = c
    # darts
    geo: dict[Dart, DartGeometry] = {}
    for k, d in enumerate(darts):
        P = vertex[d]
        e = alpha.get((d, 0))
        Q = vertex[e] if e is not None and e != d else None
        if Q is None or _norm(_sub(Q, P)) < 1e-9 * max(scale, 1e-9):
            Q = _fallback_end(d, P, alpha, vertex, scale, k)
        edge = _sub(Q, P)
        L = _norm(edge)
        left = (-edge[1] / L, edge[0] / L)
        c = centre_of.get(d)
        if c is None:
            # no 2D face: put the dart on the left of P→Q, its α0 partner on the same side
            partner = e if e is not None and e != d else None
            if partner is not None and _order_key(partner) < _order_key(d):
                left = (-left[0], -left[1])
            c = _add(_lerp(P, Q, 0.5), _mul(left, 0.5 * L))
        side = left if (c[0] - P[0]) * left[0] + (c[1] - P[1]) * left[1] >= 0 else _mul(left, -1)
        shift = 0.13 * min(L, scale)
        Ps = _toward(P, c, shift)
        Qs = _toward(Q, c, shift)
        start = _lerp(Ps, Qs, 0.12)
        end = _lerp(Ps, Qs, 0.40)
        geo[d] = DartGeometry(P, start, end, side, min(L, scale))
    _separate(geo)
    return MapGeometry(n, geo, vertex, faces, scale, laid_out)


def _separate(geo: dict[Dart, DartGeometry]) -> None:
    """Darts drawn on the same spot (a face folded onto itself, two vertices at one
    position) are staggered along their normals so that each stays visible."""
    spots: dict[tuple[float, ...], list[Dart]] = {}
    for d, g in geo.items():
        key = tuple(round(x, 6) for x in (*g.start, *g.end))
        spots.setdefault(key, []).append(d)
    for ds in spots.values():
        for k, d in enumerate(ds[1:], start=1):
            g = geo[d]
            off = _mul(g.normal, 0.09 * g.length * k)
            geo[d] = DartGeometry(
                g.vertex, _add(g.start, off), _add(g.end, off), g.normal, g.length, g.label
            )


#: Where a dart's name may go, tried in order: (along the normal, along the dart) from
#: the dart's middle, in units of the dart's edge length.
LABEL_SPOTS: tuple[tuple[float, float], ...] = (
    (0.09, 0.0),
    (0.09, 0.12),
    (0.09, -0.12),
    (0.16, 0.0),
    (0.15, 0.18),
    (0.15, -0.18),
    (-0.09, 0.0),
    (-0.09, 0.14),
    (-0.16, 0.0),
    (-0.1, 0.24),
    (-0.1, -0.2),
    (0.03, 0.27),
    (0.24, 0.0),
    (0.22, 0.2),
    (0.22, -0.2),
    (0.32, 0.0),
)


def loop_centre(g: DartGeometry, i: int, scale: float) -> tuple[Point, float]:
    """Where the small circle of an i-loop on a dart is drawn, and its radius: beyond
    the dart's end (α0), before its start (α1), off its middle away from the face (α2
    and up)."""
    r = min(0.03 * scale, 0.12 * g.length)
    if i == 0:
        return _add(g.end, _mul(_unit(_sub(g.end, g.start)), r * 1.3)), r
    if i == 1:
        return _add(g.start, _mul(_unit(_sub(g.start, g.end)), r * 1.3)), r
    return _add(g.anchor(i), _mul(g.normal, -(r * 1.25 + 0.01 * scale) * (i - 1))), r


def place_labels(
    geo: MapGeometry,
    alpha: Mapping[tuple[Dart, int], Dart] | None = None,
    gap: float = 0.17,
    clearance: float = 0.06,
) -> None:
    """Choose a spot for each dart's name (:attr:`DartGeometry.label`), greedily in
    dart order: the first of :data:`LABEL_SPOTS` at least ``gap × scale`` from the names
    already placed (wider names need more room sideways), ``clearance × scale`` from
    every dart segment and nearer its own dart than any other, else the spot that
    comes closest.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> geo = map_geometry(two_faces(()), 2)           # no positions: labels are placed
    >>> pts = [g.label for g in geo.darts.values()]
    >>> min(math.dist(p, q) for p in pts for q in pts if p != q) > 0.12 * geo.scale
    True
    """
    from ._common import fmt_node

    s = geo.scale
    cell = 0.5 * s  # every threshold is shorter: look at the neighbouring cells only
    items = list(geo.darts.items())
    grid: dict[tuple[int, int], list[tuple[str, int, Any]]] = {}

    def key(p: Point) -> tuple[int, int]:
        return (math.floor(p[0] / cell), math.floor(p[1] / cell))

    def register(kind: str, index: int, item: Any, a: Point, b: Point) -> None:
        (x0, y0), (x1, y1) = key(a), key(b)
        for x in range(min(x0, x1), max(x0, x1) + 1):
            for y in range(min(y0, y1), max(y0, y1) + 1):
                grid.setdefault((x, y), []).append((kind, index, item))

    def near(p: Point) -> list[tuple[str, int, Any]]:
        x, y = key(p)
        out: dict[tuple[str, int], tuple[str, int, Any]] = {}
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for entry in grid.get((x + dx, y + dy), ()):
                    out.setdefault((entry[0], entry[1]), entry)
        return [out[k] for k in sorted(out)]

    segs = [(g.start, g.end) for _, g in items]
    for j, (a_, b_) in enumerate(segs):
        register("dart", j, (a_, b_), a_, b_)
    # what else is drawn: links (kept clear by half the clearance) and loop circles
    count = 0
    for d, g in items:
        for i in range(geo.dimension + 1):
            e = alpha.get((d, i)) if alpha is not None else None
            if e is None or e not in geo.darts:
                continue
            if e == d:
                c, r = loop_centre(g, i, s)
                register("other", count, (c, c, r + 0.5 * clearance * s), c, c)
                count += 1
            elif _order_key(d) < _order_key(e):
                path = geo.paths.get((d, e, i))
                pts = list(path) if path else [g.anchor(i), geo.darts[e].anchor(i)]
                for p, q in itertools.pairwise(pts):
                    register("other", count, (p, q, 0.5 * clearance * s), p, q)
                    count += 1
    for j, (d, g) in enumerate(items):
        width = max(1.0, 0.55 * len(fmt_node(d)))
        u = _unit(_sub(g.end, g.start))
        m = g.mid
        L = g.length
        best, best_score = None, -math.inf
        for k, (a, b) in enumerate(LABEL_SPOTS):
            p = _add(m, _add(_mul(g.normal, a * L), _mul(u, b * L)))
            score = 1.0
            own = _segment_distance(p, *segs[j])
            for kind, i, item in near(p):
                if kind == "label":
                    q, w = item
                    dx = (p[0] - q[0]) / (0.5 * (width + w))
                    score = min(score, math.hypot(dx, p[1] - q[1]) / (gap * s))
                elif kind == "dart":
                    dist = _segment_distance(p, *item)
                    need = clearance * s if i == j else max(clearance * s, 1.3 * own)
                    score = min(score, dist / need)
                else:
                    a_, b_, need = item
                    score = min(score, _segment_distance(p, a_, b_) / need)
            score -= 0.002 * k
            if score > best_score:
                best, best_score = p, score
            if score >= 1.0 - 0.002 * k:
                break
        assert best is not None
        register("label", j, (best, width), best, best)
        geo.darts[d] = DartGeometry(g.vertex, g.start, g.end, g.normal, g.length, best)


def _segment_distance(p: Point, a: Point, b: Point) -> float:
    ab = _sub(b, a)
    den = ab[0] ** 2 + ab[1] ** 2
    t = (
        0.0
        if den == 0
        else max(0.0, min(1.0, ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / den))
    )
    return _norm(_sub(p, _add(a, _mul(ab, t))))


def aligned(geo: MapGeometry, targets: Mapping[Dart, Point]) -> MapGeometry:
    """*geo* turned (maybe mirrored), scaled and shifted so that the vertices of the
    darts in *targets* come as near as possible to the given points (least squares):
    two layouts of related maps (G and H of a derivation) drawn alike.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import two_faces
    >>> geo = map_geometry(two_faces(()), 2)
    >>> flipped = {d: (-x, y) for d, (x, y) in geo.vertex.items()}
    >>> back = aligned(geo, flipped)
    >>> all(math.dist(back.vertex[d], flipped[d]) < 1e-9 for d in geo.vertex)
    True
    """
    import numpy as np

    ds = [d for d in geo.vertex if d in targets]
    src = np.array([geo.vertex[d] for d in ds], dtype=float).reshape(-1, 2)
    dst = np.array([targets[d] for d in ds], dtype=float).reshape(-1, 2)
    if not len(ds):
        return geo
    cs, ct = src.mean(axis=0), dst.mean(axis=0)
    A, B = src - cs, dst - ct
    spread = float((A**2).sum())
    if spread < 1e-12:
        R, k = np.eye(2), 1.0
    else:
        U, S, Vt = np.linalg.svd(A.T @ B)
        R = (U @ Vt).T  # orthogonal: a turn or a mirror, whichever fits best
        k = min(2.0, max(0.5, float(S.sum()) / spread))

    def f(p: Point) -> Point:
        q = k * (R @ (np.asarray(p, dtype=float) - cs)) + ct
        return (float(q[0]), float(q[1]))

    def turn(v: Point) -> Point:
        q = R @ np.asarray(v, dtype=float)
        return (float(q[0]), float(q[1]))

    darts = {
        d: DartGeometry(
            f(g.vertex),
            f(g.start),
            f(g.end),
            turn(g.normal),
            g.length * k,
            None if g.label is None else f(g.label),
        )
        for d, g in geo.darts.items()
    }
    faces = [
        FaceGeometry(
            fc.darts,
            tuple(f(p) for p in fc.polygon),
            fc.closed,
            f(fc.centre),
            fc.colour,
            fc.outer,
            fc.filled,
        )
        for fc in geo.faces
    ]
    paths = {key: tuple(f(p) for p in pts) for key, pts in geo.paths.items()}
    vertex = {d: f(p) for d, p in geo.vertex.items()}
    return MapGeometry(
        geo.dimension, darts, vertex, faces, geo.scale * k, geo.laid_out, paths, geo.free
    )


def _order_key(d: Dart) -> tuple[str, str]:
    return (type(d).__name__, repr(d))


def _flat(pts: list[Point]) -> bool:
    """True when the points are (nearly) on one line."""
    if len(pts) < 3:
        return True
    p0 = pts[0]
    far = max(pts, key=lambda p: _norm(_sub(p, p0)))
    u = _sub(far, p0)
    ln = _norm(u)
    if ln == 0:
        return True
    return all(abs(u[0] * (p[1] - p0[1]) - u[1] * (p[0] - p0[0])) / ln < 1e-6 * ln for p in pts)


def _toward(p: Point, c: Point, dist: float) -> Point:
    v = _sub(c, p)
    n = _norm(v)
    if n == 0:
        return p
    return _add(p, _mul(v, min(dist, 0.35 * n) / n))


def _fallback_end(
    d: Dart,
    P: Point,
    alpha: Mapping[tuple[Dart, int], Dart],
    vertex: Mapping[Dart, Point],
    scale: float,
    k: int,
) -> Point:
    """An edge direction for a dart without a proper α0 partner (a free dart, a 0-loop):
    half-way between the edges of its α1-neighbour's, else a fixed angle."""
    d1 = alpha.get((d, 1))
    if d1 is not None and d1 != d:
        e1 = alpha.get((d1, 0))
        if e1 is not None and e1 != d1:
            u = _unit(_sub(vertex[e1], P))
            if u != (0.0, 0.0):
                ang = math.atan2(u[1], u[0]) + math.radians(70)
                return (P[0] + 0.5 * scale * math.cos(ang), P[1] + 0.5 * scale * math.sin(ang))
    ang = math.radians(-30 + 67 * k)
    return (P[0] + 0.5 * scale * math.cos(ang), P[1] + 0.5 * scale * math.sin(ang))


def _face_polygon(
    d: Dart, alpha: Mapping[tuple[Dart, int], Dart], vertex: Mapping[Dart, Point], size: int
) -> tuple[list[Point], bool]:
    """The vertex points met walking α0, α1, α0, … from *d* (closed when the walk comes
    back to *d*)."""
    pts = [vertex[d]]
    x = d
    for step in range(2 * size + 2):
        i = step % 2
        y = alpha.get((x, i))
        if y is None:
            return pts, False
        if y == d and i == 1:
            return _dedupe(pts), True
        if y == x and i == 1:
            return pts, False
        if vertex[y] != pts[-1]:
            pts.append(vertex[y])
        x = y
    return pts, False


def _dedupe(pts: list[Point]) -> list[Point]:
    out = [p for k, p in enumerate(pts) if k == 0 or p != pts[k - 1]]
    if len(out) > 1 and out[0] == out[-1]:
        out.pop()
    return out

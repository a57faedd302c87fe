"""Overlap enforcement = what the analysis proves (issue 15 item 3).

``apply_checked`` refuses an overlapping kernel match only when the overlap brings
different terms into one orbit (:func:`overlap_consequences`).  On random maps every
overlapping match of the library rules is sorted: each refused one fails under
``unchecked=True`` or, failing that, in the free algebra at the same match (the
overlap is harmful for some values: proven, not guessed); each accepted one gives an
embedded G-map.
"""

from __future__ import annotations

import dataclasses
import random

from gmaprewrite.category import find_matches
from gmaprewrite.checks import apply_checked, match_violations
from gmaprewrite.checks.overlap import as_kernel_match, match_overlap_violations
from gmaprewrite.checks.schemes import completed_scheme, labelled_embeddings
from gmaprewrite.data import BLUE, RED, Point, Vector
from gmaprewrite.errors import GmapRewriteError, InstantiationError
from gmaprewrite.examples.objects import COL, POS
from gmaprewrite.gmap import GMapGraph, embedded_gmap_violations
from gmaprewrite.gmap.build import from_faces
from gmaprewrite.gmap.topological import gmap_graph, orbit_representatives
from gmaprewrite.schemes.instantiate import apply_scheme
from gmaprewrite.schemes.library import load_library
from proofs._common import Free, free_algebra, free_labels, random_gmap_alpha

LIB = load_library()
PARAM = {"vector2D": Vector(1, 2), "point2D": Point(3, 1)}
SCHEMES = [
    s
    for s in LIB.values()
    if s.dimension == 2
    and len(s.L.nodes) <= 12
    and {e.name for e in s.embeddings} <= {"pos", "col"}
    and all(str(t) in PARAM for t in s.params.values())
]


def _pillow() -> GMapGraph:
    """Two triangles glued along their three edges (a sphere): flipping an edge joins a
    vertex to itself, the two opposite corners P and R being one vertex."""
    M = from_faces([[0, 1, 2], [0, 2, 1]], [(0.0, 0.0), (2.0, 0.0), (1.0, 2.0)], dim=2)
    return GMapGraph(M.to_graph(), 2, M.embeddings)


def _flip_matches(G: GMapGraph):
    s = LIB["flip_flap"]
    out = []
    for m in find_matches(s.L.unlabelled(), G.graph):
        out.append(m)
    return s, out


def test_edge_flip_on_the_pillow_is_applied_where_it_is_valid() -> None:
    G = _pillow()
    s, ms = _flip_matches(G)
    assert ms
    for m in ms:
        assert match_overlap_violations(s, G, m)  # P and R: one vertex of the map
        assert match_violations(s, G, m) == []  # ... carrying one term: harmless
        ca = apply_checked(s, G, m)
        assert ca.checked and ca.ok
        assert embedded_gmap_violations(ca.H, 2, G.embeddings) == []
        # and what unchecked does agrees
        assert apply_checked(s, G, m, unchecked=True).broken == ()


def test_face_stretch_on_the_triangle_is_still_refused() -> None:
    from gmaprewrite.examples.negative import fig40

    ex = fig40()
    assert [v.elements for v in match_violations(ex.rule, ex.gmap(), ex.match)] == [("o", "r")]


# -- random maps --------------------------------------------------------------------------------
def _random_map(rng: random.Random) -> GMapGraph:
    k = rng.randint(6, 12)
    alpha = random_gmap_alpha(rng, 2, k, rng.randint(4, 14))
    pairs = {i: [(u, v) for u, v in alpha[i].items() if u <= v] for i in range(3)}
    bare = gmap_graph(2, list(range(k)), pairs)
    vert = orbit_representatives(bare, POS.orbit)
    face = orbit_representatives(bare, COL.orbit)
    palette = [RED, BLUE]
    vpos = {r: Point(rng.randint(0, 3), rng.randint(0, 3)) for r in set(vert.values())}
    fcol = {r: rng.choice(palette) for r in set(face.values())}
    labels = {
        "pos": {d: vpos[vert[d]] for d in range(k)},
        "col": {d: fcol[face[d]] for d in range(k)},
    }
    G = gmap_graph(2, list(range(k)), pairs, labels)
    return GMapGraph(G, 2, (POS, COL))


def _params(s) -> dict:
    return {k: PARAM[str(t)] for k, t in s.params.items()}


def _fails(s, G: GMapGraph, m) -> bool:
    try:
        ca = apply_checked(s, G, m, _params(s), unchecked=True)
    except GmapRewriteError:
        return True
    return bool(ca.broken)


def _fails_free(s, G: GMapGraph, m) -> bool:
    """The same match in the free algebra: free generators per orbit, free functions."""
    embs = tuple(G.embeddings)
    F = GMapGraph(free_labels(G.graph.unlabelled(), embs), 2, embs)
    free = dataclasses.replace(s, algebra=free_algebra(s.algebra.signature))
    params = {k: Free(str(v), f"${k}") for k, v in s.params.items()}
    try:
        app = apply_scheme(free, F, m.node_map, params)
    except InstantiationError as exc:
        return not any(v.condition == "Def 12 m*" for v in exc.violations)
    return bool(embedded_gmap_violations(app.H, 2, embs))


def test_refused_overlaps_are_harmful_and_accepted_ones_valid() -> None:
    rng = random.Random(1509)
    counts = dict.fromkeys(
        [
            "refused, fails unchecked",
            "refused, fails in the free algebra",
            "accepted",
            "accepted, a labelled embedding overlaps",
        ],
        0,
    )
    for _ in range(30):
        G = _random_map(rng)
        for s in SCHEMES:
            for m in find_matches(s.L.unlabelled(), G.graph, limit=40):
                if not match_overlap_violations(s, G, m):
                    continue
                mv = match_violations(s, G, m)
                if any(v.condition == "dangling" for v in mv):
                    continue
                if mv:
                    if _fails(s, G, m):
                        counts["refused, fails unchecked"] += 1
                    else:
                        assert _fails_free(s, G, m), (s.name, m)
                        counts["refused, fails in the free algebra"] += 1
                else:
                    counts["accepted"] += 1
                    embs = labelled_embeddings(completed_scheme(s, G.embeddings)[0])
                    if match_overlap_violations(s, G, m, embs):
                        counts["accepted, a labelled embedding overlaps"] += 1
                    try:
                        ca = apply_checked(s, G, m, _params(s))
                    except InstantiationError as exc:
                        # no extended match m* (Fig 37) is not an overlap failure
                        assert any(v.condition == "Def 12 m*" for v in exc.violations), exc
                        continue
                    assert ca.ok, (s.name, m, ca.broken)
    print(counts)
    assert counts["refused, fails unchecked"] > 0
    assert counts["accepted, a labelled embedding overlaps"] > 0


def test_a_refused_overlap_valid_by_coincidence_fails_in_the_free_algebra() -> None:
    from gmaprewrite.examples.negative import fig40

    ex = fig40()
    s, G = ex.rule, ex.gmap()
    m = as_kernel_match(s, G, ex.match)
    zero = {"v": Vector(0, 0)}  # p.pos - $v = q.pos + $v here: valid by coincidence
    assert apply_checked(s, G, m, zero, unchecked=True).broken == ()
    assert match_violations(s, G, m) and _fails_free(s, G, m)

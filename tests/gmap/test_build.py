"""Constructors: cell counts, validity, positions, mesh refusals, speed."""

from __future__ import annotations

import numpy as np
import pytest

from gmaprewrite.data.paper import BLUE, RED, YELLOW, Point
from gmaprewrite.errors import EmbeddingError, InvalidGraphError, NotAGMapError
from gmaprewrite.gmap.build import (
    cube,
    disjoint_union,
    from_faces,
    grid_quads,
    grid_triangles,
    mobius,
    pillow,
    polygon,
    prism,
    tetrahedron,
    torus,
)

CASES = [
    # (map, darts, cell counts, euler, closed, orientable)
    (lambda: polygon(1), 2, (1, 1, 1), 1, False, True),
    (lambda: polygon(2), 4, (2, 2, 1), 1, False, True),
    (lambda: polygon(6), 12, (6, 6, 1), 1, False, True),
    (lambda: polygon(4, dim=3), 8, (4, 4, 1, 1), None, False, True),
    (lambda: grid_quads(3, 2), 48, (12, 17, 6), 1, False, True),
    (lambda: grid_quads(1, 1), 8, (4, 4, 1), 1, False, True),
    (lambda: grid_quads(4, 1, wrap=(True, False)), 32, (8, 12, 4), 0, False, True),
    (lambda: torus(3, 4), 96, (12, 24, 12), 0, True, True),
    (lambda: torus(1, 1), 8, (1, 2, 1), 0, True, True),
    (lambda: grid_triangles(2, 3), 72, (12, 23, 12), 1, False, True),
    (lambda: grid_triangles(3, 3, wrap=(True, True)), 108, (9, 27, 18), 0, True, True),
    (lambda: mobius(3), 24, (6, 9, 3), 0, False, False),
    (lambda: pillow(5), 20, (5, 5, 2), 2, True, True),
    (lambda: pillow(1), 4, (1, 1, 2), 2, True, True),
    (lambda: cube(), 48, (8, 12, 6, 1), None, False, True),
    (lambda: cube(dim=2), 48, (8, 12, 6), 2, True, True),
    (lambda: tetrahedron(), 24, (4, 6, 4, 1), None, False, True),
    (lambda: tetrahedron(dim=2), 24, (4, 6, 4), 2, True, True),
    (lambda: prism(3), 36, (6, 9, 5, 1), None, False, True),
    (lambda: prism(6, dim=2), 72, (12, 18, 8), 2, True, True),
]


@pytest.mark.parametrize("make, darts, counts, euler, closed, orientable", CASES)
def test_constructor_cell_counts(make, darts, counts, euler, closed, orientable):
    M = make()
    assert len(M) == darts
    assert M.cell_counts() == counts
    if euler is not None:
        assert M.euler_characteristic() == euler
    assert M.is_closed() == closed
    assert M.is_orientable() == orientable
    assert M.validate() == []


def test_cube_has_one_volume_all_on_the_3_border():
    C = cube()
    assert C.cell_counts()[3] == 1 and C.border_darts(3).size == 48


def test_grid_positions_are_the_vertex_coordinates():
    M = grid_quads(2, 2)
    reps = M.representatives("<1 2>").tolist()
    coords = sorted(M.label(r, "pos").coords for r in reps)
    assert coords == sorted((float(x), float(y)) for x in range(3) for y in range(3))
    assert M.label(8 * 3 + 4, "pos") == Point(2.0, 2.0)  # face (1, 1), dart 4 at (x+1, y+1)


def test_triangle_grid_positions_and_faces():
    M = grid_triangles(1, 1)
    faces = [sorted(M.label(d, "pos").coords for d in f.tolist()[::2]) for f in M.cells(2)]
    assert sorted(map(tuple, faces)) == sorted(
        [((0.0, 0.0), (1.0, 0.0), (1.0, 1.0)), ((0.0, 0.0), (0.0, 1.0), (1.0, 1.0))]
    )


def test_polygon_with_given_points_and_colour():
    pts = [Point(0, 0), Point(2, 0), Point(1, 1)]
    P = polygon(3, pos=pts, col=YELLOW)
    assert P.storage() == {"pos": "point2D/int", "col": "color/int"}
    assert [P.label(2 * m, "pos") for m in range(3)] == pts
    assert P.label(5, "col") == YELLOW and P.validate() == []
    with pytest.raises(EmbeddingError, match="2 positions given for a 3-gon"):
        polygon(3, pos=pts[:2])
    with pytest.raises(InvalidGraphError):
        polygon(0)


def test_grid_face_colours_one_per_face():
    M = grid_quads(2, 1, col=[RED, BLUE])
    assert M.label(0, "col") == RED and M.label(8, "col") == BLUE and M.validate() == []


def test_from_faces_refuses_non_manifold_input():
    with pytest.raises(NotAGMapError, match="shared by 3 faces"):
        from_faces([[0, 1, 2], [0, 1, 3], [1, 0, 4]])
    bowtie = [[0, 1, 2], [0, 3, 4]]  # two triangles meeting at vertex 0 only
    with pytest.raises(NotAGMapError, match="around vertex 0 do not form a single fan") as ei:
        from_faces(bowtie)
    assert dict(ei.value.violations[0].details) == {"vertex": 0}
    with pytest.raises(NotAGMapError, match="visits vertex 1 twice"):
        from_faces([[0, 1, 2, 1]])
    with pytest.raises(NotAGMapError, match="at least 3"):
        from_faces([[0, 1]])
    with pytest.raises(NotAGMapError, match="uses vertex 7"):
        from_faces([[0, 1, 7]], np.zeros((3, 2)))
    mobius = [[0, 1, 4, 3], [1, 2, 5, 4], [2, 3, 0, 5]]
    with pytest.raises(NotAGMapError, match="cannot be oriented"):
        from_faces(mobius)
    assert from_faces(mobius, orientable=False).validate() == []


def test_from_faces_accepts_any_face_orientation():
    same = from_faces([[0, 1, 2], [0, 1, 3]], orientable=True)  # both run 0→1
    assert same.cell_counts() == (4, 5, 2) and same.validate() == [] and same.is_orientable()


def test_disjoint_union():
    U = disjoint_union(polygon(3), grid_quads(1, 1), polygon(2, pos=None))
    assert len(U) == 6 + 8 + 4 and U.component_count() == 3
    assert U.label(6, "pos") == Point(0.0, 0.0) and U.label(14, "pos") is None
    assert U.validate(total=False) == []
    with pytest.raises(InvalidGraphError):
        disjoint_union(polygon(3), cube())


def test_a_million_dart_grid_has_the_cells_of_a_grid():
    """At the size the benchmarks use (its build time is measured in
    ``benchmarks/bench_gmap.py``, not asserted here): a w × h grid has (w+1)(h+1)
    vertices, w(h+1) + h(w+1) edges and w·h faces."""
    w, h = 354, 353
    M = grid_quads(w, h, col=YELLOW)
    assert len(M) == 8 * w * h > 999_000
    assert M.cell_counts() == ((w + 1) * (h + 1), w * (h + 1) + h * (w + 1), w * h)

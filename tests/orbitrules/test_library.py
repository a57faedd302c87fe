"""The modeller's library on several inputs: valid embedded G-maps, expected counts,
expected positions and colours (issue 9, must-show 2)."""

from fractions import Fraction

import numpy as np
import pytest

from gmaprewrite.data.meshes import sample_path
from gmaprewrite.data.paper import BLUE, RED, YELLOW, Color, Point, Vector, mix
from gmaprewrite.gmap.build import cube, disjoint_union, grid_quads, polygon
from gmaprewrite.gmap.io import read
from gmaprewrite.gmap.store import GMap
from gmaprewrite.orbitrules import apply, apply_everywhere

from ._kit import LIB, cubes_row, is_embedded, positions, sewing_pairs


def off():
    return read(sample_path("tetrahedron.off"))


INPUTS = {
    "triangle": lambda: polygon(3),
    "quad": lambda: polygon(4),
    "pentagon": lambda: polygon(5),
    "grid": lambda: grid_quads(3, 2),
    "cube": lambda: cube(dim=2),
    "off": off,
}


def counts(M):
    return M.cell_counts()


def face_size(M, d):
    return len(M.orbit(d, (0, 1))) // 2


def sum_face_sizes(M):
    return len(M) // 2


# -- face operations: one rule for every face size ----------------------------------------------
@pytest.mark.parametrize("inp", sorted(INPUTS))
@pytest.mark.parametrize("name", ["triangulate", "triangulate_color", "cone_face"])
def test_triangulations_and_cones(name, inp):
    M = INPUTS[inp]()
    if name == "triangulate_color":
        M.add_embedding("col: <0 1> -> color")
        for k, r in enumerate(M.representatives((0, 1)).tolist()):
            M.set_orbit_label(r, "col", [RED, BLUE, YELLOW][k % 3])
    V, E, F = counts(M)
    k = face_size(M, 0)
    face = M.orbit(0, (0, 1)).tolist()
    corners = {tuple(float(c) for c in M.label(d, "pos").coords) for d in face}
    centre = Point(*np.mean(sorted(corners), axis=0))
    dim = M.embedding("pos").sort[-2:]
    params = (
        {"v": Vector(0, 0) if dim == "2D" else Vector(0, 0, 1)} if name == "cone_face" else None
    )
    app = apply(LIB[name], M, 0, params)
    assert counts(M) == (V + 1, E + k, F + k - 1)
    assert is_embedded(M)
    apex = app.darts["n2"][0]
    want = centre if name != "cone_face" or dim == "2D" else centre + Vector(0, 0, 1)
    got = M.label(int(apex), "pos")
    assert np.allclose([float(c) for c in got.coords], [float(c) for c in want.coords])


def test_triangulate_color_mixes_with_the_neighbour():
    M = grid_quads(2, 1)
    M.add_embedding("col: <0 1> -> color")
    M.set_orbit_label(0, "col", RED)
    M.set_orbit_label(8, "col", BLUE)
    app = apply(LIB["triangulate_color"], M, 0)
    cols = {M.label(int(d), "col") for d in app.darts["n2"]}
    assert cols == {RED, mix(RED, BLUE)}  # three border edges keep red, the shared one mixes
    assert is_embedded(M)


@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_extrude_face(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    k = face_size(M, 0)
    dim = M.embedding("pos").sort[-2:]
    v = Vector(Fraction(1, 2), 0) if dim == "2D" else Vector(0, 0, 2)
    old = M.label(0, "pos")
    app = apply(LIB["extrude_face"], M, 0, {"v": v})
    assert counts(M) == (V + k, E + 2 * k, F + k)
    assert is_embedded(M)
    assert M.label(int(app.darts["n4"][0]), "pos") == old + v


# -- edges and vertices ----------------------------------------------------------------------
@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_insert_vertex(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    a, b = M.label(0, "pos"), M.label(M.alpha(0, 0), "pos")
    app = apply(LIB["insert_vertex"], M, 0)
    assert counts(M) == (V + 1, E + 1, F)
    assert is_embedded(M)
    mid = M.label(int(app.darts["n1"][0]), "pos")
    assert np.allclose(
        [float(c) for c in mid.coords],
        [(float(x) + float(y)) / 2 for x, y in zip(a.coords, b.coords)],
    )


@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_collapse_edge(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    chi = M.euler_characteristic()
    apply(LIB["collapse_edge"], M, 0)
    assert counts(M) == (V - 1, E - 1, F)
    assert M.euler_characteristic() == chi
    assert is_embedded(M)


def test_collapse_edge_meets_in_the_middle():
    M = grid_quads(3, 3)
    # the bottom edge of the central square (face 4, darts 32, 33): both ends inside
    app = apply(LIB["collapse_edge"], M, 32)
    p = M.label(int(app.darts["n1"][0]), "pos")
    assert p == Point(1.5, 1.0)
    assert counts(M) == (15, 23, 9) and is_embedded(M)


def test_collapsing_an_edge_between_two_border_vertices_pinches():
    """In a 2×1 grid the middle edge joins two border vertices: contracting it pinches
    the disk, and a G-map keeps the two sides of the pinch as two vertices."""
    M = grid_quads(2, 1)
    apply(LIB["collapse_edge"], M, 2)
    assert counts(M) == (6, 6, 2) and is_embedded(M)


# -- whole components ------------------------------------------------------------------------------
def test_catmull_clark_on_a_cube():
    M = cube(dim=2)
    apply(LIB["catmull_clark"], M, 0)
    assert counts(M) == (26, 48, 24)  # 26 vertices, 48 edges, 24 quads
    assert all(face_size(M, int(r)) == 4 for r in M.representatives((0, 1)))
    assert is_embedded(M)
    pts = positions(M, 72)
    assert (16.0, 16.0, 16.0) in pts  # corner: 2/9
    assert (9.0, 9.0, 36.0) in pts  # edge point (1/8, 1/8, 1/2)
    assert (36.0, 36.0, 0.0) in pts  # face point


@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_catmull_clark_counts(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    S = sum_face_sizes(M)
    apply(LIB["catmull_clark"], M, 0)
    assert counts(M) == (V + E + F, 2 * E + S, S)
    assert is_embedded(M)


@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_doo_sabin_counts(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    S = sum_face_sizes(M)
    chi = M.euler_characteristic()
    apply(LIB["doo_sabin"], M, 0)
    assert counts(M)[0] == S and counts(M)[2] == F + E + V
    assert M.euler_characteristic() == chi
    assert is_embedded(M)


def test_doo_sabin_points():
    M = polygon(4, pos=[Point(0, 0), Point(4, 0), Point(4, 4), Point(0, 4)])
    apply(LIB["doo_sabin"], M, 0)
    # corner (0, 0): (v + two edge midpoints + centre) / 4
    assert Point(1, 1) in {M.label(int(r), "pos") for r in M.representatives((1, 2))}


@pytest.mark.parametrize("inp", ["triangle", "off", "tri_grid"])
def test_loop_subdivision_of_triangle_meshes(inp):
    from gmaprewrite.gmap.build import grid_triangles

    M = grid_triangles(2, 2) if inp == "tri_grid" else INPUTS[inp]()
    V, E, F = counts(M)
    apply(LIB["loop_subdivision"], M, 0)
    assert counts(M) == (V + E, 2 * E + 3 * F, 4 * F)
    assert all(face_size(M, int(r)) == 3 for r in M.representatives((0, 1)))
    assert is_embedded(M)


def test_loop_weights_on_the_tetrahedron():
    M = off()
    apply(LIB["loop_subdivision"], M, 0)
    pts = positions(M, 16)
    assert (3.0, 3.0, 3.0) in pts  # old vertex (0,0,0): β = 3/16 on three unit neighbours
    assert (6.0, 2.0, 2.0) in pts  # edge (0,0,0)-(1,0,0): 3/8 ends + 1/8 opposite


@pytest.mark.parametrize("inp", ["cube", "off"])
def test_dual_of_closed_surfaces(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    apply(LIB["dual"], M, 0)
    assert counts(M) == (F, E, V)
    assert is_embedded(M)


def test_dual_twice_is_the_same_topology():
    from gmaprewrite.gmap.store import is_isomorphic

    M = cube(dim=2)
    apply(LIB["dual"], M, 0)
    apply(LIB["dual"], M, 0)
    A, B = M.copy(), cube(dim=2)
    A.remove_embedding("pos")
    B.remove_embedding("pos")
    assert is_isomorphic(A.compacted()[0], B)


@pytest.mark.parametrize("inp", sorted(INPUTS))
def test_duplicate(inp):
    M = INPUTS[inp]()
    V, E, F = counts(M)
    dim = M.embedding("pos").sort[-2:]
    v = Vector(10, 0) if dim == "2D" else Vector(10, 0, 0)
    apply(LIB["duplicate"], M, 0, {"v": v})
    assert counts(M) == (2 * V, 2 * E, 2 * F)
    assert M.component_count() == 2 and is_embedded(M)


# -- sewing -------------------------------------------------------------------------------------------
def two_polygons(k=4, shift=(3, 0)):
    A, B = polygon(k), polygon(k)
    d, _ = B.values("pos")
    B.set_values(np.arange(len(B)), "pos", d.T + np.array(shift))
    return disjoint_union(A, B)


def test_sew_and_unsew_a2():
    M = two_polygons()
    V, E, F = counts(M)
    a, b = M.label(0, "pos"), M.label(9, "pos")  # (1, 0) and (3, 1)
    apply(LIB["sew_a2"], M, [0, 9])  # edge 0–1 of the first square with edge 9–8 of the second
    assert counts(M) == (V - 2, E - 1, F) and is_embedded(M)
    assert M.label(0, "pos") == M.label(9, "pos") == Point(2.0, 0.5)
    assert (a, b) == (Point(1.0, 0.0), Point(3.0, 1.0))
    apply(LIB["unsew_a2"], M, 0)
    assert counts(M) == (V, E, F) and is_embedded(M)


def test_sew_a2_requires_border_edges_and_isomorphic_orbits():
    from gmaprewrite.errors import MatchError

    M = grid_quads(2, 1)
    with pytest.raises(MatchError):
        apply(LIB["sew_a2"], M, [2, 9])  # inner edge: not 2-free


def edges(k=2):
    """k isolated edges (α0-pairs, every other α a loop) with positions."""
    M = GMap(2, 2 * k, embeddings=["pos: <1 2> -> point2D", "col: <0 1> -> color"])
    for e in range(k):
        M.link(0, 2 * e, 2 * e + 1)
        M.set_label(2 * e, "pos", Point(e, 0))
        M.set_label(2 * e + 1, "pos", Point(e, 1))
        M.set_labels([2 * e, 2 * e + 1], "col", [RED, BLUE][e % 2])
    return M


def test_sew_and_unsew_a1():
    M = edges()
    apply(LIB["sew_a1"], M, [1, 3])
    assert counts(M) == (3, 2, 1) and is_embedded(M)
    assert M.label(1, "pos") == Point(Fraction(1, 2), 1)
    assert M.label(0, "col") == mix(RED, BLUE)
    apply(LIB["unsew_a1"], M, 1)
    assert counts(M) == (4, 2, 2) and is_embedded(M)


def test_sew_and_unsew_a0():
    M = GMap(2, 2, embeddings=["pos: <1 2> -> point2D", "col: <0 1> -> color"])
    M.set_label(0, "pos", Point(0, 0))
    M.set_label(1, "pos", Point(1, 0))
    M.set_label(0, "col", RED)
    M.set_label(1, "col", BLUE)
    apply(LIB["sew_a0"], M, [0, 1])
    assert counts(M) == (2, 1, 1) and is_embedded(M) and M.label(0, "col") == mix(RED, BLUE)
    apply(LIB["unsew_a0"], M, 0)
    assert counts(M) == (2, 2, 2) and is_embedded(M)


# -- 3D --------------------------------------------------------------------------------------------------
def test_sew_and_unsew_a3():
    M = cubes_row(2)
    [(a, b)] = sewing_pairs(M, 2)
    apply(LIB["sew_a3_3d"], M, [a, b])
    assert counts(M) == (12, 20, 11, 2) and is_embedded(M)
    apply(LIB["unsew_a3_3d"], M, a)
    assert counts(M) == (16, 24, 12, 2) and is_embedded(M)


@pytest.mark.parametrize("i", [0, 1, 2])
def test_sew_and_unsew_lower_dimensions_in_3d(i):
    # two squares in a 3-G-map, sewn along α_i where the darts are i-free
    A = polygon(4, dim=3)
    B = polygon(4, dim=3)
    d, _ = B.values("pos")
    B.set_values(np.arange(len(B)), "pos", d.T + np.array([2.0, 0]))
    M = disjoint_union(A, B)
    if i in (0, 1):
        M.unlink(i, 0)  # open the first square at dart 0 …
        M.unlink(i, 8)  # … and the second at dart 8 (α3 loops: <3> and <2 3> orbits match)
    before = counts(M)
    apply(LIB[f"sew_a{i}_3d"], M, [0, 8])
    assert is_embedded(M) and counts(M) != before
    apply(LIB[f"unsew_a{i}_3d"], M, 0)
    assert is_embedded(M) and counts(M) == before


def test_menger_step_on_a_cube():
    M = cube(dim=3)
    apply(LIB["menger"], M, 0)
    assert counts(M) == (64, 144, 96, 20)  # 20 cubes
    assert len(M) == 960 and is_embedded(M)
    assert all(len(M.orbit(int(r), (0, 1, 2))) == 48 for r in M.representatives((0, 1, 2)))
    assert positions(M, 3) == {
        (float(i), float(j), float(k)) for i in range(4) for j in range(4) for k in range(4)
    }


def test_menger_matches_the_example_it_was_folded_from():
    from gmaprewrite.gmap.store import is_isomorphic
    from gmaprewrite.orbitrules.library.generate import menger_example

    M = cube(dim=3)
    apply(LIB["menger"], M, 0)
    A, B = M.compacted()[0], menger_example()
    A.remove_embedding("pos")
    B.remove_embedding("pos")
    assert is_isomorphic(A, B)


def test_menger_twice():
    """Level 2 in one application: the hook orbit ⟨0 1 2 3⟩ is the whole sponge, and
    the faces the 20 cubes share are subdivided alike on both sides."""
    M = cube(dim=3)
    apply(LIB["menger"], M, 0)
    apply(LIB["menger"], M, 0)
    assert counts(M)[3] == 400 and len(M) == 400 * 48 and is_embedded(M)
    assert M.component_count() == 1
    assert positions(M, 9) == {
        (float(i), float(j), float(k))
        for i in range(10)
        for j in range(10)
        for k in range(10)
        if _menger_point(i, j, k)
    }


def _menger_point(i, j, k):
    """Whether the lattice point (i, j, k)/9 is a vertex of the level-2 sponge."""

    def cells(c):  # the level-2 cells touching coordinate c in one axis
        return [x for x in (c - 1, c) if 0 <= x < 9]

    for a in cells(i):
        for b in cells(j):
            for c in cells(k):
                lv1 = [a // 3, b // 3, c // 3].count(1)
                lv2 = [a % 3, b % 3, c % 3].count(1)
                if lv1 <= 1 and lv2 <= 1:
                    return True
    return False


def test_menger_on_a_volume_sewn_to_another():
    """The sewn face of two cubes is subdivided alike on both sides: still sewn."""
    M = cubes_row(2)
    apply(LIB["sew_a3_3d"], M, list(sewing_pairs(M, 2)[0]))
    apply(LIB["menger"], M, 0)
    assert counts(M)[3] == 40 and M.component_count() == 1 and is_embedded(M)


@pytest.mark.parametrize(
    "name, params, want",
    [
        ("extrude_3d", {"v": Vector(0, 0, -1)}, (12, 20, 11, 2)),
        ("cone_3d", {"v": Vector(0, 0, -1)}, (9, 16, 10, 2)),
        ("insert_vertex_3d", None, (9, 13, 6, 1)),
        ("triangulate_3d", None, (9, 16, 9, 1)),
        ("dual_3d", None, (1, 6, 12, 8)),
        ("duplicate_3d", {"v": Vector(3, 0, 0)}, (16, 24, 12, 2)),
    ],
)
def test_3d_operations_on_a_cube(name, params, want):
    M = cube(dim=3)
    apply(LIB[name], M, 0, params)
    assert counts(M) == want and is_embedded(M)


def test_colour_and_value_types_are_preserved():
    M = grid_quads(2, 2, col=Color(1, 0, 0))
    apply_everywhere(LIB["triangulate"], M)
    assert counts(M) == (9 + 4, 12 + 16, 16) and is_embedded(M)
    assert {M.label(int(r), "col") for r in M.representatives((0, 1))} == {Color(1, 0, 0)}
